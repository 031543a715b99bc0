// SPDX-License-Identifier: GPL-3.0-or-later
// The dcurves SVG reader (include/dcurves/format/svg.h): root attributes,
// namespaces, curves, ids, subpath splitting, previews, limits and errors.
#include <dcurves/format/animation.h>
#include <dcurves/format/io.h>
#include <dcurves/format/svg.h>
#include <dcurves/raster/render.h>

#include "number.h"
#include "witness.h"

#include "testing.h"

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <functional>

namespace dcurves {
namespace {

constexpr const char* kHead =
    "<svg xmlns='http://www.w3.org/2000/svg' xmlns:dcv='urn:dcurves:diffusion-curves'";

// A document: root attributes, then body lines (line 2 onwards).
std::string doc(const std::string& root_attrs, const std::string& body) {
  return std::string(kHead) + " " + root_attrs + ">\n" + body + "\n</svg>\n";
}
std::string body_doc(const std::string& body) { return doc("width='100' height='50'", body); }

const std::string kCurveAttrs = "dcv:left='0 #ff0000' dcv:right='0 #0000ff'";
std::string curve(const std::string& extra = "", const std::string& d = "M 0 0 L 10 0") {
  return "<path d='" + d + "' " + kCurveAttrs + (extra.empty() ? "" : " " + extra) + "/>";
}

Document read(const std::string& text, const SvgReadOptions& opt = {}) {
  auto r = read_svg(text, opt);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().to_string()) << "\n" << text;
  return r.ok() ? *r : Document{};
}

// Checks code, location and the exact message (or a substring with '~' first).
void expect_error(const std::string& text, ErrorCode code, int line, int column,
                  const std::string& message, const SvgReadOptions& opt = {}) {
  auto r = read_svg(text, opt);
  ASSERT_FALSE(r.ok()) << text;
  const Error& e = r.error();
  EXPECT_EQ(error_code_name(e.code), std::string(error_code_name(code))) << e.to_string();
  EXPECT_EQ(e.file, opt.source_name);
  EXPECT_EQ(e.line, line) << e.to_string();
  EXPECT_EQ(e.column, column) << e.to_string();
  if (!message.empty() && message[0] == '~')
    EXPECT_NE(e.message.find(message.substr(1)), std::string::npos) << e.message;
  else
    EXPECT_EQ(e.message, message);
}

TEST(SvgReader, MinimalDocument) {
  Document d = read(body_doc(curve()));
  EXPECT_EQ(d.canvas.width, 100);
  EXPECT_EQ(d.canvas.height, 50);
  EXPECT_EQ(d.space, DiffusionSpace::Srgb);
  ASSERT_EQ(d.curves.size(), 1u);
  const Curve& c = d.curves[0];
  EXPECT_EQ(c.id, "c0");
  EXPECT_EQ(c.points.size(), 4u);
  EXPECT_FALSE(c.closed);
  EXPECT_EQ(c.left, (std::vector<ColorStop>{{0, {1, 0, 0}}}));
  EXPECT_EQ(c.right, (std::vector<ColorStop>{{0, {0, 0, 1}}}));
  EXPECT_TRUE(c.blur.empty());
  EXPECT_FALSE(c.lifetime.has_value());
  EXPECT_FALSE(d.preview.has_value());
}

TEST(SvgReader, AllCurveAttributes) {
  Document d = read(body_doc(
      "<path d='M 0 0 L 10 0 L 10 10 Z' dcv:id='edge-1' dcv:blur='0 0;1 2.5' dcv:lifetime='13' "
      "dcv:left='0 #ff0000;0.5 color(srgb 0.5 0.5 0.5);1 rgb(0,255,0)' dcv:right='0 #00f'/>"));
  ASSERT_EQ(d.curves.size(), 1u);
  const Curve& c = d.curves[0];
  EXPECT_EQ(c.id, "edge-1");
  EXPECT_TRUE(c.closed);
  EXPECT_EQ(c.points.front(), c.points.back());
  ASSERT_EQ(c.left.size(), 3u);
  EXPECT_EQ(c.left[1].color, Rgb(0.5));
  EXPECT_EQ(c.blur, (std::vector<BlurStop>{{0, 0}, {1, 2.5}}));
  EXPECT_EQ(c.lifetime, 13.0);
}

TEST(SvgReader, NotSvg) {
  expect_error("<svg width='1' height='1'/>", ErrorCode::Parse, 1, 1,
               "not an SVG file (the root must be <svg> in the namespace http://www.w3.org/2000/svg)");
  expect_error("<?xml version='1.0'?>\n<html xmlns='http://www.w3.org/2000/svg'/>", ErrorCode::Parse,
               2, 1, "~not an SVG file");
}

TEST(SvgReader, MalformedXml) {
  expect_error(std::string(kHead) + ">\n<path d='M 0 0'>\n</svg>", ErrorCode::Parse, 3, 3,
               "~XML: ");
}

TEST(SvgReader, LengthUnits) {
  struct Case {
    const char* w;
    double px;
  } cases[] = {{"10", 10},          {"10px", 10},         {" 2in ", 192},  {"2.54cm", 96},
               {"25.4mm", 96},      {"72pt", 96},         {"6pc", 96},     {"1e2", 100}};
  for (const Case& c : cases) {
    Document d = read(doc(std::string("width='") + c.w + "' height='10'", ""));
    EXPECT_NEAR(d.canvas.width, c.px, 1e-12) << c.w;
  }
}

TEST(SvgReader, LengthErrors) {
  expect_error(doc("width='50%' height='10'", ""), ErrorCode::Unsupported, 1, 1,
               "attribute width: unit '%' is not supported (use px, in, cm, mm, pt or pc)");
  expect_error(doc("width='10' height='3em'", ""), ErrorCode::Unsupported, 1, 1,
               "attribute height: unit 'em' is not supported (use px, in, cm, mm, pt or pc)");
  expect_error(doc("width='10furlong' height='3'", ""), ErrorCode::Parse, 1, 1,
               "attribute width: unknown unit 'furlong'");
  expect_error(doc("width='1e999' height='3'", ""), ErrorCode::Parse, 1, 1,
               "attribute width: expected a length (a number with an optional unit)");
  expect_error(doc("width='0' height='3'", ""), ErrorCode::Invalid, 1, 1, "attribute width: must be > 0");
  expect_error(doc("width='-4' height='3'", ""), ErrorCode::Invalid, 1, 1, "attribute width: must be > 0");
}

TEST(SvgReader, SizeNeedsWidthHeightOrViewBox) {
  expect_error(doc("", ""), ErrorCode::Invalid, 1, 1, "the root <svg> needs width or a viewBox");
  expect_error(doc("width='3'", ""), ErrorCode::Invalid, 1, 1, "the root <svg> needs height or a viewBox");
  Document d = read(doc("height='20' viewBox='0 0 10 10'", ""));
  EXPECT_EQ(d.canvas.width, 10);
  EXPECT_EQ(d.canvas.height, 20);
}

TEST(SvgReader, ViewBoxErrors) {
  expect_error(doc("viewBox='0 0 10'", ""), ErrorCode::Parse, 1, 1,
               "attribute viewBox: expected 4 numbers (min-x min-y width height)");
  expect_error(doc("viewBox='0 0 10 10 1'", ""), ErrorCode::Parse, 1, 1,
               "attribute viewBox: unexpected text after 4 numbers");
  expect_error(doc("viewBox='0 0 10 0'", ""), ErrorCode::Invalid, 1, 1,
               "attribute viewBox: width and height must be > 0");
}

TEST(SvgReader, Version) {
  EXPECT_EQ(read(doc("width='1' height='1' dcv:version='1.0'", "")).canvas.width, 1);
  EXPECT_EQ(read(doc("width='1' height='1' dcv:version='1.7'", "")).canvas.width, 1);
  expect_error(doc("width='1' height='1' dcv:version='2.0'", ""), ErrorCode::Unsupported, 1, 1,
               "format version 2.0 is not supported (this reader implements 1.0)");
  expect_error(doc("width='1' height='1' dcv:version='1'", ""), ErrorCode::Parse, 1, 1,
               "attribute dcv:version: '1' is not a version M.N");
  expect_error(doc("width='1' height='1' dcv:version='1.x'", ""), ErrorCode::Parse, 1, 1,
               "attribute dcv:version: '1.x' is not a version M.N");
}

TEST(SvgReader, Space) {
  EXPECT_EQ(read(doc("width='1' height='1' dcv:space='srgb'", "")).space, DiffusionSpace::Srgb);
  EXPECT_EQ(read(doc("width='1' height='1' dcv:space='linear-srgb'", "")).space,
            DiffusionSpace::LinearSrgb);
  EXPECT_EQ(read(doc("width='1' height='1' dcv:space='oklab'", "")).space, DiffusionSpace::Oklab);
  expect_error(doc("width='1' height='1' dcv:space='cmyk'", ""), ErrorCode::Invalid, 1, 1,
               "attribute dcv:space: 'cmyk' is not srgb, linear-srgb or oklab");
}

TEST(SvgReader, UnknownAttributeInOurNamespace) {
  expect_error(body_doc("<g>\n  " + curve("dcv:lefty='1'") + "</g>"), ErrorCode::Invalid, 3, 3,
               "unknown attribute dcv:lefty in the namespace urn:dcurves:diffusion-curves");
  // Even where nothing is read (inside <defs>).
  expect_error(body_doc("<defs><rect dcv:colour='1'/></defs>"), ErrorCode::Invalid, 2, 7,
               "~unknown attribute dcv:colour");
}

TEST(SvgReader, MisplacedAttribute) {
  expect_error(body_doc("<g dcv:left='0 #000'/>"), ErrorCode::Invalid, 2, 1,
               "attribute dcv:left is not allowed on <g>");
  expect_error(body_doc(curve("dcv:version='1.0'")), ErrorCode::Invalid, 2, 1,
               "attribute dcv:version is not allowed on <path>");
  expect_error(body_doc("<f:path xmlns:f='urn:x' d='M 0 0 L 1 1' " + kCurveAttrs + "/>"),
               ErrorCode::Invalid, 2, 1, "attribute dcv:left is not allowed on <f:path>");
}

TEST(SvgReader, AttributeTwiceUnderTwoPrefixes) {
  expect_error(doc("xmlns:x='urn:dcurves:diffusion-curves' width='1' height='1'",
                   curve("x:left='0 #000'")),
               ErrorCode::Invalid, 2, 1, "attribute x:left given twice");
}

TEST(SvgReader, NamespaceFoundByUriWithAnyPrefix) {
  std::string text =
      "<svg xmlns='http://www.w3.org/2000/svg' xmlns:q7z='urn:dcurves:diffusion-curves' "
      "width='10' height='10' q7z:space='oklab'>\n"
      "<path d='M 0 0 L 1 1' q7z:left='0 #fff' q7z:right='0 #000' q7z:id='a'/>\n</svg>";
  Document d = read(text);
  EXPECT_EQ(d.space, DiffusionSpace::Oklab);
  ASSERT_EQ(d.curves.size(), 1u);
  EXPECT_EQ(d.curves[0].id, "a");
  // Bound on the element itself.
  Document e = read(doc("width='10' height='10'",
                        "<path xmlns:k='urn:dcurves:diffusion-curves' d='M 0 0 L 1 1' "
                        "k:left='0 #fff' k:right='0 #000'/>"));
  EXPECT_EQ(e.curves.size(), 1u);
}

TEST(SvgReader, PrefixBoundToAnotherUriIsNotOurs) {
  std::string text =
      "<svg xmlns='http://www.w3.org/2000/svg' xmlns:dcv='urn:example:other' width='10' "
      "height='10' dcv:version='9.9' dcv:bogus='1'>\n"
      "<path d='M 0 0 L 1 1' dcv:left='0 #fff' dcv:right='0 #000'/>\n</svg>";
  Document d = read(text);
  EXPECT_TRUE(d.curves.empty());  // an ordinary path: its attributes are not ours
  // A rebinding on an inner element hides ours there.
  Document e = read(body_doc("<g xmlns:dcv='urn:example:other'>" + curve() + "</g>" + curve()));
  EXPECT_EQ(e.curves.size(), 1u);
}

TEST(SvgReader, InkscapeLikeFile) {
  std::string text = R"(<?xml version="1.0" encoding="UTF-8" standalone="no"?>
<!-- Created with Inkscape (http://www.inkscape.org/) -->
<svg
   xmlns:dc="http://purl.org/dc/elements/1.1/"
   xmlns:cc="http://creativecommons.org/ns#"
   xmlns:rdf="http://www.w3.org/1999/02/22-rdf-syntax-ns#"
   xmlns:svg="http://www.w3.org/2000/svg"
   xmlns="http://www.w3.org/2000/svg"
   xmlns:sodipodi="http://sodipodi.sourceforge.net/DTD/sodipodi-0.dtd"
   xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape"
   xmlns:ns1="urn:dcurves:diffusion-curves"
   width="210mm" height="297mm" viewBox="0 0 210 297" version="1.1" id="svg8"
   inkscape:version="0.92.4" sodipodi:docname="drawing.svg" ns1:version="1.0">
  <sodipodi:namedview id="base" pagecolor="#ffffff" inkscape:zoom="0.35"/>
  <metadata id="metadata5">
    <rdf:RDF><cc:Work rdf:about=""><dc:format>image/svg+xml</dc:format><dc:title>t</dc:title></cc:Work></rdf:RDF>
  </metadata>
  <g inkscape:label="Layer 1" inkscape:groupmode="layer" id="layer1" ns1:layer="base">
    <svg:path style="fill:none;stroke:#000000" d="m 10,10 c 20,0 40,20 60,20" id="path815"
       ns1:left="0 #ff0000" ns1:right="0 #00ff00" inkscape:connector-curvature="0"/>
    <path d="M 5,5 H 20" id="ordinary"/>
  </g>
</svg>)";
  Document d = read(text);
  ASSERT_EQ(d.curves.size(), 1u);
  EXPECT_EQ(d.curves[0].id, "path815");
  EXPECT_NEAR(d.canvas.width, 210 * 96 / 25.4, 1e-9);
  const double s = 96 / 25.4;
  EXPECT_NEAR(d.curves[0].points[0].x, 10 * s, 1e-9);
  EXPECT_NEAR(d.curves[0].points[3].y, 30 * s, 1e-9);
}

TEST(SvgReader, OnlyOneSideIsInvalid) {
  expect_error(body_doc("<path d='M 0 0 L 1 1' dcv:left='0 #000'/>"), ErrorCode::Invalid, 2, 1,
               "a diffusion curve needs both dcv:left and dcv:right (dcv:right is missing)");
  expect_error(body_doc("\n  <path d='M 0 0 L 1 1' dcv:right='0 #000'/>"), ErrorCode::Invalid, 3, 3,
               "a diffusion curve needs both dcv:left and dcv:right (dcv:left is missing)");
}

TEST(SvgReader, OrdinaryAndHiddenPathsAreIgnored) {
  std::string body = "<path d='M 0 0 L 5 5'/>\n";
  for (const char* hide : {"defs", "symbol", "clipPath", "mask", "pattern", "marker"})
    body += std::string("<") + hide + ">" + curve() + "</" + hide + ">\n";
  body += "<use href='#x'/><rect width='3' height='3'/>\n";
  body += "<svg width='5' height='5'><rect width='1' height='1'/></svg>\n";
  Document d = read(body_doc(body));
  EXPECT_TRUE(d.curves.empty());
}

TEST(SvgReader, GroupsAnchorsAndSwitchesAreTraversed) {
  Document d = read(body_doc("<g>" + curve() + "<a>" + curve() + "</a><switch>" + curve() +
                             curve() + "</switch></g>"));
  EXPECT_EQ(d.curves.size(), 4u);
}

TEST(SvgReader, NestedSvgWithCurvesIsUnsupported) {
  expect_error(body_doc("<svg width='5' height='5'>\n<g>" + curve() + "</g></svg>"),
               ErrorCode::Unsupported, 3, 4, "diffusion curves inside a nested <svg> are not supported");
}

TEST(SvgReader, Ids) {
  Document d = read(body_doc(curve("dcv:id='mine' id='svgid'") + curve("id='svgid2'") + curve()));
  ASSERT_EQ(d.curves.size(), 3u);
  EXPECT_EQ(d.curves[0].id, "mine");
  EXPECT_EQ(d.curves[1].id, "svgid2");
  EXPECT_EQ(d.curves[2].id, "c2");
}

TEST(SvgReader, BadIds) {
  expect_error(body_doc(curve("dcv:id='a b'")), ErrorCode::Invalid, 2, 1,
               "attribute dcv:id: 'a b' is not an id ([A-Za-z0-9_.:-]+)");
  expect_error(body_doc(curve("id='x/y'")), ErrorCode::Invalid, 2, 1,
               "attribute id: 'x/y' is not a curve id ([A-Za-z0-9_.:-]+); set dcv:id");
}

TEST(SvgReader, DuplicateIdsNameBoth) {
  expect_error(body_doc(curve("dcv:id='x'") + "\n  " + curve("id='x'")), ErrorCode::Invalid, 3, 3,
               "duplicate curve id 'x' (first used by the element at line 2, column 1)");
  // A generated id may collide too.
  expect_error(body_doc(curve("dcv:id='c1'") + "\n" + curve()), ErrorCode::Invalid, 3, 1,
               "duplicate curve id 'c1' (first used by the element at line 2, column 1)");
}

TEST(SvgReader, EditorDuplicateTakesItsSvgId) {
  // Inkscape's Duplicate: same dcv:id, fresh SVG id on the copy.
  Document d = read(body_doc(curve("dcv:id='s' id='path1'") + curve("dcv:id='s' id='path2'")));
  ASSERT_EQ(d.curves.size(), 2u);
  EXPECT_EQ(d.curves[0].id, "s");
  EXPECT_EQ(d.curves[1].id, "path2");
  // No SVG id on the copy, or one that is taken too: still a duplicate.
  expect_error(body_doc(curve("dcv:id='s' id='p'") + "\n" + curve("dcv:id='s'")),
               ErrorCode::Invalid, 3, 1,
               "duplicate curve id 's' (first used by the element at line 2, column 1)");
  expect_error(body_doc(curve("dcv:id='s'") + "\n" + curve("dcv:id='s' id='s'")),
               ErrorCode::Invalid, 3, 1,
               "duplicate curve id 's' (first used by the element at line 2, column 1)");
}

TEST(SvgReader, KeyframeElementsPointToTheKeyframeGroups) {
  expect_error(body_doc(curve() + "\n <dcv:keyframes/>"), ErrorCode::Unsupported, 3, 2,
               "<dcv:keyframes> elements are not part of the format: keyframes are "
               "<g dcv:keyframe=\"TIME\"> groups (spec §17)");
  expect_error(body_doc("<g><keyframe xmlns='urn:dcurves:diffusion-curves'/></g>"),
               ErrorCode::Unsupported, 2, 4,
               "<dcv:keyframe> elements are not part of the format: keyframes are "
               "<g dcv:keyframe=\"TIME\"> groups (spec §17)");
  expect_error(body_doc("<dcv:frame/>"), ErrorCode::Invalid, 2, 1,
               "unknown element <dcv:frame> in the namespace urn:dcurves:diffusion-curves");
}

TEST(SvgReader, LayerIsAccepted) {
  Document d = read(body_doc("<g dcv:layer='background'>" + curve() + "</g>"));
  EXPECT_EQ(d.curves.size(), 1u);
}

TEST(SvgReader, PathDataErrorIsLocated) {
  expect_error(body_doc("<g>\n    " + curve("", "M 10 20 L 30 40 L 50") + "</g>"),
               ErrorCode::Parse, 3, 5, "attribute d: path data: expected a number at character 20");
}

TEST(SvgReader, NoSegments) {
  expect_error(body_doc(curve("", "M 10 20")), ErrorCode::Invalid, 2, 1, "path has no segments");
  expect_error(body_doc("<path " + kCurveAttrs + "/>"), ErrorCode::Invalid, 2, 1, "path has no segments");
}

TEST(SvgReader, StopErrors) {
  auto path = [](const std::string& left, const std::string& rest = "dcv:right='0 #000'") {
    return "<path d='M 0 0 L 1 0' dcv:left='" + left + "' " + rest + "/>";
  };
  expect_error(body_doc(path("0.5 #000;0.2 #fff")), ErrorCode::Invalid, 2, 1,
               "attribute dcv:left: stops not sorted: position 0.2 after 0.5");
  expect_error(body_doc(path("2 #000")), ErrorCode::Invalid, 2, 1,
               "attribute dcv:left: stop position 2 is outside [0,1]");
  expect_error(body_doc(path("0 #00")), ErrorCode::Parse, 2, 1,
               "attribute dcv:left: expected 3 or 6 hexadecimal digits after '#' at character 3");
  expect_error(body_doc(path("0 color(srgb 2 0 0)")), ErrorCode::Invalid, 2, 1,
               "attribute dcv:left: color(srgb) component 2 is outside [0,1]");
  expect_error(body_doc(path("0 #000", "dcv:right='0 rgb(300,0,0)'")), ErrorCode::Invalid, 2, 1,
               "attribute dcv:right: rgb() component 300 is outside [0,255]");
  expect_error(body_doc(path("0 #000", "dcv:right='0 #000' dcv:blur='0 -2'")), ErrorCode::Invalid, 2, 1,
               "attribute dcv:blur: blur sigma -2 is negative");
  expect_error(body_doc(path("0 #000", "dcv:right='0 #000' dcv:lifetime='x'")), ErrorCode::Parse, 2, 1,
               "attribute dcv:lifetime: expected a number");
  expect_error(body_doc(path("0 #000", "dcv:right='0 #000' dcv:lifetime='-1'")), ErrorCode::Invalid, 2,
               1, "attribute dcv:lifetime: must be >= 0");
  expect_error(body_doc(path("0 #000", "dcv:right='0 #000' dcv:lifetime='1e999'")), ErrorCode::Parse, 2,
               1, "attribute dcv:lifetime: expected a number");
}

TEST(SvgReader, CoordinateOverflowIsInvalid) {
  expect_error(body_doc(curve("transform='matrix(1e300 0 0 1e-300 0 0)'", "M 0 0 L 1e300 0")), ErrorCode::Invalid, 2, 1,
               "attribute d: a coordinate overflows after the transform");
}

// Multiple subpaths: one curve each; stops are fractions of the whole path.
TEST(SvgReader, SubpathsSplitIntoCurves) {
  Document d = read(body_doc(
      "<path dcv:id='p' d='M 0 0 L 10 0 M 0 10 L 30 10 M 7 7 M 0 20 L 0 30 Z' "
      "dcv:left='0 #000000;0.5 #ffffff;1 #000000' dcv:right='0 #ff0000' dcv:blur='0 0;1 10' "
      "dcv:lifetime='3'/>"));
  ASSERT_EQ(d.curves.size(), 3u);
  EXPECT_EQ(d.curves[0].id, "p");
  EXPECT_EQ(d.curves[1].id, "p.2");
  EXPECT_EQ(d.curves[2].id, "p.3");
  EXPECT_FALSE(d.curves[1].closed);
  EXPECT_TRUE(d.curves[2].closed);
  for (const Curve& c : d.curves) EXPECT_EQ(c.lifetime, 3.0);
  // Lengths 10, 30, 20 (closed: 10 + 10): intervals [0,1/6], [1/6,2/3], [2/3,1].
  // Whole reading: left black -> white at 0.5 -> black; blur 0 -> 10.
  auto whole_left = [](double s) { return s <= 0.5 ? Rgb(2 * s) : Rgb(2 - 2 * s); };
  const double lo[3] = {0, 1.0 / 6, 2.0 / 3}, hi[3] = {1.0 / 6, 2.0 / 3, 1};
  for (int k = 0; k < 3; ++k)
    for (double u = 0; u <= 1.0 + 1e-12; u += 0.125) {
      double s = lo[k] + u * (hi[k] - lo[k]);
      Rgb got = d.curves[k].left_color(u), want = whole_left(s);
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(got[j], want[j], 1e-9) << "piece " << k << " u " << u;
      EXPECT_NEAR(d.curves[k].blur_sigma(u), 10 * s, 1e-9);
      EXPECT_EQ(d.curves[k].right_color(u), Rgb(1, 0, 0));
    }
  // The interior stop at 0.5 is kept in the second piece at (0.5 - 1/6) / (1/2).
  ASSERT_EQ(d.curves[1].left.size(), 3u);
  EXPECT_NEAR(d.curves[1].left[1].pos, 2.0 / 3, 1e-12);
  EXPECT_EQ(d.curves[1].left[1].color, Rgb(1));
}

TEST(SvgReader, SubpathSplitWorkedExample) {
  // spec/format.md §16.5.
  Document d = read(doc("width='400' height='100'",
                        "<path dcv:id='X' d='M 0,0 H 100 M 0,50 H 300' "
                        "dcv:left='0 #000000;0.5 #ffffff' dcv:right='0 #808080'/>"));
  // Shown rounded, as in the spec (the exact writer shows the arc-length
  // quadrature's last bits: 0.33333333333333326).
  SvgWriteOptions rounded;
  rounded.coord_precision = 4;
  rounded.attr_precision = 6;
  std::string w = write_svg(d, rounded);
  EXPECT_NE(w.find("dcv:id=\"X\" d=\"M 0,0 C 33.3333,0 66.6667,0 100,0\" "
                   "dcv:left=\"0 #000000;1 color(srgb 0.5 0.5 0.5)\" "
                   "dcv:right=\"0 #808080;1 #808080\""),
            std::string::npos) << w;
  EXPECT_NE(w.find("dcv:id=\"X.2\" d=\"M 0,50 C 100,50 200,50 300,50\" "
                   "dcv:left=\"0 color(srgb 0.5 0.5 0.5);0.333333 #ffffff;1 #ffffff\" "
                   "dcv:right=\"0 #808080;1 #808080\""),
            std::string::npos) << w;
}

TEST(SvgReader, SubpathSplitKeepsSteps) {
  // A step exactly at the joint: the first piece ends black, the second starts white.
  Document d = read(body_doc(
      "<path d='M 0 0 L 10 0 M 0 5 L 10 5' dcv:left='0 #000;0.5 #000;0.5 #fff;1 #fff' "
      "dcv:right='0 #000'/>"));
  ASSERT_EQ(d.curves.size(), 2u);
  EXPECT_EQ(d.curves[0].left_color(1), Rgb(0));
  EXPECT_EQ(d.curves[1].left_color(0), Rgb(1));
}

TEST(SvgReader, Preview) {
  // "iVBORw0KGgo=" is the PNG signature's first 8 bytes.
  Document d = read(body_doc(
      "<image dcv:role='preview' xmlns:xl='http://www.w3.org/1999/xlink' "
      "xl:href='data:image/png;base64,iVBORw0KGgo='/><image href='other.png'/>"));
  ASSERT_TRUE(d.preview.has_value());
  EXPECT_EQ(d.preview->mime, "image/png");
  EXPECT_EQ(d.preview->data, (std::vector<std::uint8_t>{0x89, 'P', 'N', 'G', 13, 10, 26, 10}));
  Document j = read(body_doc("<image dcv:role='preview' href='data:image/jpeg;base64,/9j/4A=='/>"));
  ASSERT_TRUE(j.preview.has_value());
  EXPECT_EQ(j.preview->mime, "image/jpeg");
  EXPECT_EQ(j.preview->data.size(), 4u);
}

TEST(SvgReader, PreviewErrors) {
  expect_error(body_doc("<image dcv:role='preview' href='data:image/png;base64,iV*='/>"),
               ErrorCode::Parse, 2, 1, "attribute href: bad base64 data");
  expect_error(body_doc("<image dcv:role='preview' href='data:image/gif;base64,R0lG'/>"),
               ErrorCode::Unsupported, 2, 1,
               "attribute href: the preview must be a data:image/png;base64 or data:image/jpeg;base64 URI");
  expect_error(body_doc("<image dcv:role='thumbnail' href='x.png'/>"), ErrorCode::Invalid, 2, 1,
               "attribute dcv:role: 'thumbnail' is not 'preview'");
  expect_error(body_doc("<image dcv:role='preview'/>"), ErrorCode::Invalid, 2, 1,
               "the preview image has no href");
  expect_error(body_doc("<image dcv:role='preview' href='data:image/png;base64,iVBORw0KGgo='/>\n"
                        "<image dcv:role='preview' href='data:image/png;base64,iVBORw0KGgo='/>"),
               ErrorCode::Invalid, 3, 1, "more than one preview image");
}

TEST(SvgReader, CurveLimit) {
  SvgReadOptions opt;
  opt.limits.max_curves = 2;
  EXPECT_TRUE(read_svg(body_doc(curve() + curve()), opt).ok());
  expect_error(body_doc(curve() + curve() + "\n" + curve()), ErrorCode::Limit, 3, 1,
               "more than 2 curves (the limit)", opt);
  // Split subpaths count as curves.
  expect_error(body_doc("<path d='M 0 0 L 1 1 M 2 2 L 3 3 M 4 4 L 5 5' " + kCurveAttrs + "/>"),
               ErrorCode::Limit, 2, 1, "more than 2 curves (the limit)", opt);
}

TEST(SvgReader, CanvasLimit) {
  expect_error(doc("width='70000' height='10'", ""), ErrorCode::Limit, 1, 1,
               "canvas 70000x10 exceeds the limits (65536 per side, 268435456 pixels)");
  expect_error(doc("width='20000' height='20000'", ""), ErrorCode::Limit, 1, 1, "~exceeds the limits");
  expect_error(doc("viewBox='0 0 1e9 1'", ""), ErrorCode::Limit, 1, 1, "~exceeds the limits");
}

TEST(SvgReader, FileSizeLimit) {
  SvgReadOptions opt;
  opt.limits.max_file_bytes = 100;
  std::string text = body_doc(curve() + curve());
  ASSERT_GT(text.size(), 100u);
  auto r = read_svg(text, opt);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Limit);
  EXPECT_EQ(r.error().message, "file is larger than the limit of 100 bytes");
}

TEST(SvgReader, StopAndSegmentLimits) {
  SvgReadOptions opt;
  opt.limits.max_stops_per_curve = 2;
  opt.limits.max_segments_per_curve = 2;
  expect_error(body_doc(curve("dcv:blur='0 0;0.5 1;1 2'")), ErrorCode::Limit, 2, 1,
               "attribute dcv:blur: more than 2 stops (the limit)", opt);
  expect_error(body_doc(curve("", "M 0 0 L 1 0 L 2 0 L 3 0")), ErrorCode::Limit, 2, 1,
               "~attribute d: path data: a subpath has more than 2 segments", opt);
}

// Two subpaths make split() measure their arc lengths; a 1e160 segment once
// sent that measurement into 2^50 subdivisions. The limit comes first now.
TEST(SvgReader, CoordinateBeyondTheLimitIsRefusedAtOnce) {
  testing::within(std::chrono::seconds(10), "read_svg of huge coordinates", [] {
    for (const char* d : {"M 0,0 L 1,1 M 1e160,0 L 0,0", "M 0,0 L 1,1 M 5e153,0 L 0,0",
                          "M 0,0 L 10000000.5,0", "M 0,0 L 0,-2e7"})
      expect_error(body_doc(curve("", d)), ErrorCode::Limit, 2, 1,
                   "attribute d: a control point lies beyond the coordinate limit of 10000000 px "
                   "(after the transform)");
    // The limit applies after the transform; the default allows 1e7.
    expect_error(body_doc("<g transform='scale(10)'>" + curve("", "M 0,0 L 2e6,0") + "</g>"),
                 ErrorCode::Limit, 2, 26, "~beyond the coordinate limit");
    EXPECT_EQ(read(body_doc(curve("", "M 0,0 L 1,1 M 1e7,0 L 0,0"))).curves.size(), 2u);
  });
}

TEST(SvgReader, BlurBeyondTheLimit) {
  auto r = read_svg(body_doc(curve("dcv:blur='0 0;1 1e24'")));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Limit);
  EXPECT_EQ(r.error().message, "curve 0 ('c0'): blur 1e+24 px exceeds the limit of 10000000 px");
  // The limit is on canvas pixels: a scaled group scales the blur too.
  EXPECT_FALSE(read_svg(body_doc("<g transform='scale(4)'>" + curve("dcv:blur='0 3e6'") + "</g>")).ok());
  EXPECT_TRUE(read_svg(body_doc(curve("dcv:blur='0 1e7'"))).ok());
}

TEST(SvgReader, DeepNestingIsALimit) {
  std::string open, close;
  for (int i = 0; i < 300; ++i) open += "<g>", close += "</g>";
  expect_error(body_doc(open + close), ErrorCode::Limit, 2, 1 + 3 * 255,
               "elements are nested deeper than 256 levels");
}

TEST(SvgReader, SourceNameInErrors) {
  SvgReadOptions opt;
  opt.source_name = "drawing.svg";
  expect_error(body_doc(curve("dcv:left='x'")), ErrorCode::Invalid, 2, 1, "~given twice", opt);
}

TEST(SvgReader, ReadFile) {
  auto dir = testing::temp_dir();
  std::string path = (dir / "a.svg").string();
  testing::write_text(path, body_doc("\n" + curve("dcv:left='0 #zzzzzz'")));
  auto r = read_svg_file(path);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().file, path);
  EXPECT_EQ(r.error().line, 3);
  testing::write_text(path, body_doc(curve()));
  auto ok = read_svg_file(path);
  ASSERT_TRUE(ok.ok()) << ok.error().to_string();
  EXPECT_EQ(ok->curves.size(), 1u);
  auto missing = read_svg_file((dir / "none.svg").string());
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, ErrorCode::Io);
}


// ---- The orientation witness dcv:witness (spec §5.6) ----------------------

// Four curves on a 200 x 100 canvas: a bent arc (a and b both decided), an S
// (a = 0, b decides), a closed ring (b = 0, a decides) and a straight line
// (undecidable). Colours differ along the arc so that a reverse shows.
Document witness_doc() {
  Document d;
  d.canvas = {200, 100};
  Curve arc;
  arc.id = "arc";
  arc.points = {{20, 80}, {30, 20}, {100, 30}, {140, 70}};
  arc.left = {{0, {1, 0, 0}}, {1, {1, 1, 0}}};
  arc.right = {{0, {0, 0, 1}}, {0.3, {0, 0.5, 1}}};
  arc.blur = {{0, 0}, {1, 2}};
  Curve s;
  s.id = "s";
  s.points = {{150, 90}, {150, 40}, {190, 60}, {190, 10}};
  s.left = {{0, {1, 0.5, 0}}};
  s.right = {{0, {0, 0.5, 0.5}}};
  Curve ring;
  ring.id = "ring";
  ring.points = {{60, 50}, {60, 35}, {90, 35}, {90, 50}, {90, 65}, {60, 65}, {60, 50}};
  ring.closed = true;
  ring.left = {{0, {1, 1, 1}}};
  ring.right = {{0, {0.2, 0.2, 0.2}}};
  Curve line;
  line.id = "line";
  line.points = {{10, 10}, {40, 10}, {70, 10}, {100, 10}};
  line.left = {{0, {0, 1, 0}}};
  line.right = {{0, {1, 0, 1}}};
  d.curves = {arc, s, ring, line};
  return d;
}

// Rewrites every point "x,y" of the d attributes of our writer's output
// (absolute "M x,y C x,y ... [Z]") as an editor that bakes a transform into
// d would: dcv:left and dcv:right stay as they are. `only`: one curve's id.
std::string map_d(std::string text, const std::function<Vec2(Vec2)>& f, const std::string& only = "") {
  std::size_t at = 0;
  while ((at = text.find(" d=\"", at)) != std::string::npos) {
    const std::size_t b = at + 4, e = text.find('"', b);
    const std::size_t tag = text.rfind('<', at);
    if (!only.empty() && text.substr(tag, at - tag).find("dcv:id=\"" + only + "\"") == std::string::npos) {
      at = e;
      continue;
    }
    std::string out, tok;
    std::string d = text.substr(b, e - b) + " ";
    for (char c : d) {
      if (c != ' ') {
        tok += c;
        continue;
      }
      if (!out.empty()) out += ' ';
      const std::size_t comma = tok.find(',');
      if (comma == std::string::npos) {
        out += tok;
      } else {
        Vec2 p;
        std::from_chars(tok.data(), tok.data() + comma, p.x);
        std::from_chars(tok.data() + comma + 1, tok.data() + tok.size(), p.y);
        p = f(p);
        out += detail::format_shortest(p.x) + "," + detail::format_shortest(p.y);
      }
      tok.clear();
    }
    text.replace(b, e - b, out);
    at = b + out.size();
  }
  return text;
}

// Path ▸ Reverse on one curve's d: the points in the opposite order.
std::string reverse_d(std::string text, const std::string& id) {
  const std::size_t tag = text.find("dcv:id=\"" + id + "\"");
  const std::size_t b = text.find(" d=\"", tag) + 4, e = text.find('"', b);
  std::vector<std::string> pts;
  std::string d = text.substr(b, e - b), tok;
  const bool closed = d.ends_with(" Z");
  for (char c : d + " ")
    if (c == ' ') {
      if (tok.find(',') != std::string::npos) pts.push_back(tok);
      tok.clear();
    } else {
      tok += c;
    }
  std::string out = "M " + pts.back() + " C";
  for (std::size_t i = pts.size() - 1; i-- > 0;) out += " " + pts[i];
  if (closed) out += " Z";
  text.replace(b, e - b, out);
  return text;
}

Document read_warned(const std::string& text, std::vector<ReadWarning>& warnings) {
  SvgReadOptions opt;
  opt.warnings = &warnings;
  auto r = read_svg(text, opt);
  EXPECT_TRUE(r.ok()) << r.error().to_string();
  return r.ok() ? *r : Document{};
}

std::vector<std::string> warned_ids(const std::vector<ReadWarning>& warnings) {
  std::vector<std::string> ids;
  for (const ReadWarning& w : warnings) {
    EXPECT_NE(w.message.find("spec §5.6"), std::string::npos) << w.message;
    EXPECT_GT(w.line, 0);
    const std::size_t b = w.message.find('\'') + 1;
    ids.push_back(w.message.substr(b, w.message.find('\'', b) - b));
  }
  return ids;
}

template <class Stops>
Stops reversed(Stops v) {
  std::reverse(v.begin(), v.end());
  for (auto& s : v) s.pos = 1 - s.pos;
  return v;
}

TEST(SvgWitness, ValuesAndInvariances) {
  const Document d = witness_doc();
  const detail::Witness arc = detail::witness_of(d.curves[0].points);
  const detail::Witness s = detail::witness_of(d.curves[1].points);
  const detail::Witness ring = detail::witness_of(d.curves[2].points);
  const detail::Witness line = detail::witness_of(d.curves[3].points);
  EXPECT_GT(std::fabs(arc.a), 0.05);
  EXPECT_GT(std::fabs(arc.b), 1e-3);
  EXPECT_NEAR(s.a, 0, 1e-12);  // point-symmetric: no area between S and chord
  EXPECT_GT(std::fabs(s.b), 1e-3);
  EXPECT_GT(std::fabs(ring.a), 0.05);
  EXPECT_EQ(ring.b, 0);  // closed: no chord frame
  EXPECT_NEAR(line.a, 0, 1e-15);
  EXPECT_NEAR(line.b, 0, 1e-15);
  // Rotation, translation and uniform scale keep both; a mirror negates
  // both; a reverse negates a only.
  auto mapped = [&](auto f) {
    std::vector<Vec2> p = d.curves[0].points;
    for (Vec2& q : p) q = f(q);
    return detail::witness_of(p);
  };
  const double c = std::cos(0.7), sn = std::sin(0.7);
  const detail::Witness rot = mapped([&](Vec2 q) { return Vec2(3 * (c * q.x - sn * q.y) + 5, 3 * (sn * q.x + c * q.y) - 7); });
  EXPECT_NEAR(rot.a, arc.a, 1e-12);
  EXPECT_NEAR(rot.b, arc.b, 1e-12);
  const detail::Witness mir = mapped([](Vec2 q) { return Vec2(200 - q.x, q.y); });
  EXPECT_NEAR(mir.a, -arc.a, 1e-12);
  EXPECT_NEAR(mir.b, -arc.b, 1e-12);
  std::vector<Vec2> rev(d.curves[0].points.rbegin(), d.curves[0].points.rend());
  EXPECT_NEAR(detail::witness_of(rev).a, -arc.a, 1e-12);
  EXPECT_NEAR(detail::witness_of(rev).b, arc.b, 1e-12);
  using V = detail::WitnessVerdict;
  EXPECT_EQ(detail::compare_witness(arc, arc), V::Unchanged);
  EXPECT_EQ(detail::compare_witness(arc, mir), V::Mirrored);
  EXPECT_EQ(detail::compare_witness(arc, detail::witness_of(rev)), V::Reversed);
  EXPECT_EQ(detail::compare_witness(arc, {arc.a, -arc.b}), V::MirroredReversed);
  EXPECT_EQ(detail::compare_witness(arc, {-arc.a * 1.2, -arc.b}), V::Edited);
  EXPECT_EQ(detail::compare_witness(line, line), V::Undecidable);
  EXPECT_EQ(detail::compare_witness({0, 0}, {5e-4, -5e-4}), V::Undecidable);
  EXPECT_EQ(detail::compare_witness(s, {0, -s.b}), V::Mirrored);
  EXPECT_EQ(detail::compare_witness(ring, {-ring.a, 0}), V::Mirrored);
}

TEST(SvgWitness, OwnOutputReadsBackUnchanged) {
  const Document d = witness_doc();
  const std::string text = write_svg(d);
  EXPECT_NE(text.find("dcv:version=\"1.2\""), std::string::npos);
  EXPECT_NE(text.find("dcv:witness=\"0 0\""), std::string::npos) << text;  // the line
  std::vector<ReadWarning> w;
  EXPECT_EQ(read_warned(text, w), d);
  EXPECT_TRUE(w.empty());
}

// Inkscape's object-flip-horizontal on paths: x -> W - x in every d, sides
// untouched. The reader swaps the sides back on every curve it can decide.
TEST(SvgWitness, MirroredDSwapsSidesBack) {
  const Document d = witness_doc();
  const std::string text = map_d(write_svg(d), [](Vec2 p) { return Vec2(200 - p.x, p.y); });
  std::vector<ReadWarning> w;
  const Document m = read_warned(text, w);
  ASSERT_EQ(m.curves.size(), 4u);
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE(d.curves[i].id);
    EXPECT_EQ(m.curves[i].left, d.curves[i].right);
    EXPECT_EQ(m.curves[i].right, d.curves[i].left);
    EXPECT_EQ(m.curves[i].blur, d.curves[i].blur);  // a mirror keeps positions
    EXPECT_EQ(m.curves[i].points.front(), Vec2(200 - d.curves[i].points.front().x, d.curves[i].points.front().y));
  }
  EXPECT_EQ(warned_ids(w), (std::vector<std::string>{"arc", "s", "ring"}));
  EXPECT_NE(w[0].message.find("mirrored"), std::string::npos) << w[0].message;
  EXPECT_EQ(w[0].to_string().find("<memory>:"), 0u) << w[0].to_string();
  EXPECT_NE(w[0].to_string().find(": warning: curve 'arc'"), std::string::npos) << w[0].to_string();
}

// The independent check: the picture of the mirrored file is the original
// picture flipped left to right; without the repair it is not.
TEST(SvgWitness, MirroredRenderIsTheFlippedOriginal) {
  Document d = witness_doc();
  d.curves.pop_back();  // the undecidable line stays inside out by design
  const std::string text = map_d(write_svg(d), [](Vec2 p) { return Vec2(200 - p.x, p.y); });
  std::vector<ReadWarning> w;
  const Document m = read_warned(text, w);
  SvgWriteOptions old;
  old.witness = false;
  auto unrepaired = read_svg(map_d(write_svg(d, old), [](Vec2 p) { return Vec2(200 - p.x, p.y); }));
  ASSERT_TRUE(unrepaired.ok());
  auto a = render(d), b = render(m), c = render(*unrepaired);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  auto mean_diff = [&](const Image& x) {
    double sum = 0;
    for (int i = 0; i < a->height; ++i)
      for (int j = 0; j < a->width; ++j)
        for (int k = 0; k < 3; ++k) sum += std::fabs(a->pixel(i, a->width - 1 - j)[k] - x.pixel(i, j)[k]);
    return sum / (3.0 * a->width * a->height);
  };
  EXPECT_LT(mean_diff(*b), 0.01);
  EXPECT_GT(mean_diff(*c), 0.05);  // inside out: the check can tell
}

// Rotations (90 and 180 degrees about a point) and a uniform scale baked
// into d keep the orientation: nothing is swapped.
TEST(SvgWitness, RotatedDKeepsSides) {
  const Document d = witness_doc();
  const std::function<Vec2(Vec2)> maps[] = {
      [](Vec2 p) { return Vec2(100 - (p.y - 50), 50 + (p.x - 100)); },  // 90° about (100, 50)
      [](Vec2 p) { return Vec2(200 - p.x, 100 - p.y); },                // 180° about (100, 50)
      [](Vec2 p) { return Vec2(0.5 * p.x + 3, 0.5 * p.y + 1); },        // uniform scale
  };
  for (const auto& f : maps) {
    std::vector<ReadWarning> w;
    const Document r = read_warned(map_d(write_svg(d), f), w);
    ASSERT_EQ(r.curves.size(), 4u);
    for (std::size_t i = 0; i < 4; ++i) {
      EXPECT_EQ(r.curves[i].left, d.curves[i].left) << d.curves[i].id;
      EXPECT_EQ(r.curves[i].right, d.curves[i].right) << d.curves[i].id;
    }
    EXPECT_TRUE(w.empty());
  }
}

// A mirror stored as a transform (Inkscape's flip of a group) leaves d and
// its witness alone: swapped once, by spec §5.3 rule 2. A mirror in d under a
// mirroring transform is two mirrors: no swap at all.
TEST(SvgWitness, MirrorTransformIsNotSwappedTwice) {
  const Document d = witness_doc();
  const std::string group = "<g fill=\"none\"";
  std::string text = write_svg(d);
  ASSERT_NE(text.find(group), std::string::npos);
  const std::string flipped = std::string(text).replace(text.find(group), group.size(),
                                                        "<g transform=\"matrix(-1,0,0,1,200,0)\" fill=\"none\"");
  std::vector<ReadWarning> w;
  const Document t = read_warned(flipped, w);
  EXPECT_TRUE(w.empty());
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(t.curves[i].left, d.curves[i].right) << d.curves[i].id;
    EXPECT_EQ(t.curves[i].right, d.curves[i].left) << d.curves[i].id;
  }
  const Document both = read_warned(map_d(flipped, [](Vec2 p) { return Vec2(200 - p.x, p.y); }), w);
  EXPECT_EQ(warned_ids(w), (std::vector<std::string>{"arc", "s", "ring"}));
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(both.curves[i].left, d.curves[i].left) << d.curves[i].id;
    EXPECT_EQ(both.curves[i].right, d.curves[i].right) << d.curves[i].id;
    for (std::size_t k = 0; k < d.curves[i].points.size(); ++k) {
      EXPECT_NEAR(both.curves[i].points[k].x, d.curves[i].points[k].x, 1e-12);
      EXPECT_NEAR(both.curves[i].points[k].y, d.curves[i].points[k].y, 1e-12);
    }
  }
}

// A node moved by hand: the magnitudes change, the witness is stale and
// nothing is swapped, even when the edit also mirrors.
TEST(SvgWitness, EditedCurveIsNotSwapped) {
  const Document d = witness_doc();
  auto move_node = [](Vec2 p) { return p == Vec2(100, 30) ? Vec2(100, 5) : p; };
  std::vector<ReadWarning> w;
  Document r = read_warned(map_d(write_svg(d), move_node, "arc"), w);
  EXPECT_EQ(r.curves[0].left, d.curves[0].left);
  EXPECT_TRUE(w.empty());
  r = read_warned(map_d(map_d(write_svg(d), move_node, "arc"), [](Vec2 p) { return Vec2(200 - p.x, p.y); }), w);
  EXPECT_EQ(r.curves[0].left, d.curves[0].left);  // edited: cannot tell any more
  EXPECT_EQ(warned_ids(w), (std::vector<std::string>{"s", "ring"}));
}

// A straight curve has no orientation to witness (a = b = 0): its mirror
// is not detected (spec §5.6 rule 3).
TEST(SvgWitness, StraightCurveCannotBeTold) {
  const Document d = witness_doc();
  std::vector<ReadWarning> w;
  const Document r = read_warned(map_d(write_svg(d), [](Vec2 p) { return Vec2(200 - p.x, p.y); }, "line"), w);
  EXPECT_EQ(r.curves[3].left, d.curves[3].left);
  EXPECT_EQ(r.curves[3].right, d.curves[3].right);
  EXPECT_TRUE(w.empty());
}

// Path ▸ Reverse: sides swapped and positions reversed, which is the same
// picture; the arc tells a reverse from a mirror by b.
TEST(SvgWitness, ReversedDIsUndone) {
  const Document d = witness_doc();
  std::vector<ReadWarning> w;
  const Document r = read_warned(reverse_d(write_svg(d), "arc"), w);
  const Curve& c = r.curves[0];
  EXPECT_EQ(c.points.front(), d.curves[0].points.back());
  EXPECT_EQ(c.left, reversed(d.curves[0].right));
  EXPECT_EQ(c.right, reversed(d.curves[0].left));
  EXPECT_EQ(c.blur, reversed(d.curves[0].blur));
  for (double s : {0.0, 0.2, 0.5, 0.9}) {
    const Rgb diff = c.left_color(1 - s) - d.curves[0].right_color(s);
    EXPECT_LT(std::fabs(diff.x) + std::fabs(diff.y) + std::fabs(diff.z), 1e-12) << s;
    EXPECT_NEAR(c.blur_sigma(1 - s), d.curves[0].blur_sigma(s), 1e-12);
  }
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].message.find("reversed"), std::string::npos) << w[0].message;
  // Reversed and mirrored: positions reversed, sides kept.
  const Document rm = read_warned(
      map_d(reverse_d(write_svg(d), "arc"), [](Vec2 p) { return Vec2(200 - p.x, p.y); }, "arc"), w);
  EXPECT_EQ(rm.curves[0].left, reversed(d.curves[0].left));
  EXPECT_EQ(rm.curves[0].right, reversed(d.curves[0].right));
}

// Files without dcv:witness (older files, hand-written samples) read as
// before: a baked mirror there is not detected, and no warning is given.
TEST(SvgWitness, FilesWithoutWitnessAreUnchanged) {
  const Document d = witness_doc();
  SvgWriteOptions old;
  old.witness = false;
  const std::string text = write_svg(d, old);
  EXPECT_EQ(text.find("witness"), std::string::npos);
  EXPECT_NE(text.find("dcv:version=\"1.0\""), std::string::npos);
  std::vector<ReadWarning> w;
  const Document r = read_warned(map_d(text, [](Vec2 p) { return Vec2(200 - p.x, p.y); }), w);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(r.curves[i].left, d.curves[i].left);
  EXPECT_TRUE(w.empty());
  for (const auto& e : std::filesystem::directory_iterator(testing::source_dir() / "samples")) {
    if (e.path().extension() != ".svg") continue;
    SvgReadOptions opt;
    opt.warnings = &w;
    auto plain = read_svg_file(e.path().string());
    auto warned = read_svg_file(e.path().string(), opt);
    if (!plain.ok()) continue;  // an animation sample
    ASSERT_TRUE(warned.ok()) << e.path();
    EXPECT_EQ(*warned, *plain) << e.path();
  }
  EXPECT_TRUE(w.empty());
}

// Real curves (the 2008 peer files, converted): read as they come, no
// warning; written by our writer and mirrored in d, every curve the witness
// can decide is swapped back and none is taken for an edit or a reverse.
TEST(SvgWitness, PeerFilesNoFalseAlarms) {
  const auto dir = testing::peer_samples_dir();
  if (dir.empty()) GTEST_SKIP() << "../shared/peer-samples/orzan2008 not found";
  for (const char* name : {"fish.xml", "zephyr.xml", "lady_bug.xml"}) {
    SCOPED_TRACE(name);
    std::vector<ReadWarning> w;
    auto doc = load_document((dir / name).string(), {}, &w);
    ASSERT_TRUE(doc.ok()) << doc.error().to_string();
    EXPECT_TRUE(w.empty());
    const std::string text = write_svg(*doc);
    EXPECT_EQ(read_warned(text, w), *doc);
    EXPECT_TRUE(w.empty());
    const Document m = read_warned(map_d(text, [&](Vec2 p) { return Vec2(doc->canvas.width - p.x, p.y); }), w);
    std::size_t decidable = 0;
    for (std::size_t i = 0; i < doc->curves.size(); ++i) {
      const detail::Witness wi = detail::witness_of(doc->curves[i].points);
      const bool told = std::max(std::fabs(wi.a), std::fabs(wi.b)) >= 1e-3;
      decidable += told;
      EXPECT_EQ(m.curves[i].left, told ? doc->curves[i].right : doc->curves[i].left) << doc->curves[i].id;
    }
    EXPECT_EQ(w.size(), decidable);
    for (const ReadWarning& x : w) EXPECT_NE(x.message.find("mirrored (d"), std::string::npos) << x.message;
    // Measured: a real curve is either clearly decidable or straight to
    // 1e-6 (fish: 594 of 1220 decidable, the rest straight lines; zephyr
    // and lady_bug: all): no curve sits near the threshold.
    std::size_t straight = 0;
    for (const Curve& c : doc->curves) {
      const detail::Witness wi = detail::witness_of(c.points);
      straight += std::max(std::fabs(wi.a), std::fabs(wi.b)) < 1e-6;
    }
    EXPECT_EQ(decidable + straight, doc->curves.size());
  }
}

// Malformed values are errors located like every attribute's (spec §5.6
// rule 5); the witness is allowed on <path> only.
TEST(SvgWitness, MalformedValuesAreErrors) {
  expect_error(body_doc(curve("dcv:witness='0.1'")), ErrorCode::Parse, 2, 1,
               "attribute dcv:witness: expected two numbers (a b) at character 3");
  expect_error(body_doc(curve("dcv:witness='0.1 0.2 0.3'")), ErrorCode::Parse, 2, 1,
               "attribute dcv:witness: unexpected text after two numbers at character 8");
  expect_error(body_doc(curve("dcv:witness='0.1 x'")), ErrorCode::Parse, 2, 1, "~expected two numbers");
  expect_error(body_doc(curve("dcv:witness=''")), ErrorCode::Parse, 2, 1, "~expected two numbers");
  expect_error(body_doc(curve("dcv:witness='2 0'")), ErrorCode::Invalid, 2, 1,
               "attribute dcv:witness: values must be in [-1, 1], not 2");
  expect_error(body_doc(curve("dcv:witness='0 1e999'")), ErrorCode::Parse, 2, 1, "~expected two numbers");
  expect_error(body_doc("<g dcv:witness='0 0'>" + curve() + "</g>"), ErrorCode::Invalid, 2, 1,
               "~dcv:witness is not allowed on <g>");
  // Whitespace and a comma are fine; the line's witness is 0 0.
  std::vector<ReadWarning> w;
  EXPECT_EQ(read_warned(body_doc(curve("dcv:witness=' 0 , -0 '")), w).curves.size(), 1u);
  EXPECT_TRUE(w.empty());
}

// Animations carry witnesses in every keyframe and are repaired alike.
TEST(SvgWitness, AnimationKeyframes) {
  Animation a;
  a.canvas = {200, 100};
  Document d = witness_doc();
  a.keyframes.push_back(Keyframe{0, Easing{}, d.curves});
  a.keyframes.push_back(Keyframe{1, Easing{}, d.curves});
  const std::string text = write_animation(a);
  EXPECT_NE(text.find("dcv:version=\"1.2\""), std::string::npos);
  std::vector<ReadWarning> w;
  SvgReadOptions opt;
  opt.warnings = &w;
  auto r = read_animation(map_d(text, [](Vec2 p) { return Vec2(200 - p.x, p.y); }), opt);
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  EXPECT_EQ(w.size(), 6u);
  for (const Keyframe& k : r->keyframes) EXPECT_EQ(k.curves[0].left, d.curves[0].right);
  SvgWriteOptions old;
  old.witness = false;
  EXPECT_NE(write_animation(a, old).find("dcv:version=\"1.1\""), std::string::npos);
}

}  // namespace
}  // namespace dcurves
