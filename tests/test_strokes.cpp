// SPDX-License-Identifier: GPL-3.0-or-later
// Stroke files for intrinsic images (include/dcurves/format/strokes.h,
// spec/strokes.md): kinds, inheritance, transforms, the canvas, groups,
// fixed values, errors, warnings, limits, shapes, flattening, the writer's
// round trip, and the pixel coverage, checked analytically, against a
// brute-force second implementation and against rsvg-convert.
#include <dcurves/format/io.h>
#include <dcurves/format/strokes.h>
#include <dcurves/format/svg.h>

#include "svg_color.h"
#include "svg_values.h"

#include "testing.h"

#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <iterator>
#include <cmath>
#include <random>
#include <set>

namespace dcurves {
namespace {

namespace fs = std::filesystem;

constexpr const char* kHead = "<svg xmlns='http://www.w3.org/2000/svg' xmlns:dcv='urn:dcurves:diffusion-curves'";

// A stroke file: root attributes, then body lines (line 2 onwards).
std::string doc(const std::string& root_attrs, const std::string& body) {
  return std::string(kHead) + " " + root_attrs + ">\n" + body + "\n</svg>\n";
}
std::string body_doc(const std::string& body) { return doc("width='100' height='50'", body); }

StrokeSet read(const std::string& text, std::vector<ReadWarning>* warnings = nullptr,
               const StrokeReadOptions& opt = {}) {
  auto r = read_strokes(text, opt, warnings);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().to_string()) << "\n" << text;
  return r.ok() ? *r : StrokeSet{};
}

// Checks the code, the line and a substring of the message.
void expect_error(const std::string& text, ErrorCode code, int line, const std::string& part,
                  const StrokeReadOptions& opt = {}) {
  auto r = read_strokes(text, opt);
  ASSERT_FALSE(r.ok()) << text;
  EXPECT_EQ(error_code_name(r.error().code), std::string(error_code_name(code))) << r.error().to_string();
  EXPECT_EQ(r.error().line, line) << r.error().to_string();
  EXPECT_NE(r.error().message.find(part), std::string::npos) << r.error().message;
}

std::array<float, 3> rgb(int r, int g, int b) {
  return {static_cast<float>(r / 255.0), static_cast<float>(g / 255.0), static_cast<float>(b / 255.0)};
}

void expect_same(const StrokeSet& a, const StrokeSet& b) {
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  ASSERT_EQ(a.groups.size(), b.groups.size());
  for (std::size_t g = 0; g < a.groups.size(); ++g) {
    EXPECT_EQ(a.groups[g].kind, b.groups[g].kind) << g;
    EXPECT_EQ(a.groups[g].color, b.groups[g].color) << g;
    EXPECT_EQ(a.groups[g].value, b.groups[g].value) << g;
  }
  ASSERT_EQ(a.strokes.size(), b.strokes.size());
  for (std::size_t k = 0; k < a.strokes.size(); ++k) {
    const Stroke &s = a.strokes[k], &t = b.strokes[k];
    EXPECT_EQ(s.kind, t.kind) << k;
    EXPECT_EQ(s.group, t.group) << k;
    EXPECT_EQ(s.width, t.width) << k;
    EXPECT_EQ(s.filled, t.filled) << k;
    EXPECT_TRUE(s.polylines == t.polylines) << k;
    EXPECT_TRUE(s.fill_polygons == t.fill_polygons) << k;
  }
}

// ---- reading ----------------------------------------------------------------

TEST(Strokes, KindsByAttribute) {
  StrokeSet s = read(body_doc(
      "<path d='M 0 0 L 10 0' dcv:constraint='reflectance'/>\n"
      "<path d='M 0 5 L 10 5' dcv:constraint='illumination'/>\n"
      "<path d='M 0 9 L 10 9' dcv:constraint=' fixed '/>"));
  ASSERT_EQ(s.strokes.size(), 3u);
  EXPECT_EQ(s.strokes[0].kind, StrokeKind::ConstantReflectance);
  EXPECT_EQ(s.strokes[1].kind, StrokeKind::ConstantIllumination);
  EXPECT_EQ(s.strokes[2].kind, StrokeKind::FixedIllumination);
  ASSERT_EQ(s.groups.size(), 3u);  // same colour (black), three kinds
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(s.strokes[std::size_t(k)].group, k);
    EXPECT_EQ(s.groups[std::size_t(k)].kind, s.strokes[std::size_t(k)].kind);
  }
  EXPECT_EQ(s.width, 100);
  EXPECT_EQ(s.height, 50);
}

TEST(Strokes, NamespaceFoundByUriNotPrefix) {
  StrokeSet s = read(
      "<svg xmlns='http://www.w3.org/2000/svg' xmlns:q='urn:dcurves:diffusion-curves' xmlns:dcv='urn:other' "
      "width='10' height='10'>\n"
      "<path d='M 0 0 L 1 0' q:constraint='illumination'/>\n"
      "<path d='M 0 0 L 1 0' dcv:constraint='illumination'/>\n</svg>");
  ASSERT_EQ(s.strokes.size(), 1u);  // the second's dcv: is another namespace
  EXPECT_EQ(s.strokes[0].kind, StrokeKind::ConstantIllumination);
}

TEST(Strokes, KindsByClass) {
  StrokeSet s = read(body_doc(
      "<path class='mine dcv-illumination' d='M 0 0 L 10 0'/>\n"
      "<path class='dcv-fixed' d='M 0 5 L 10 5'/>\n"
      "<path class=' dcv-reflectance other' d='M 0 9 L 10 9'/>\n"
      "<path class='dcv-fixed' dcv:constraint='illumination' d='M 0 9 L 10 9'/>"));
  ASSERT_EQ(s.strokes.size(), 4u);
  EXPECT_EQ(s.strokes[0].kind, StrokeKind::ConstantIllumination);
  EXPECT_EQ(s.strokes[1].kind, StrokeKind::FixedIllumination);
  EXPECT_EQ(s.strokes[2].kind, StrokeKind::ConstantReflectance);
  EXPECT_EQ(s.strokes[3].kind, StrokeKind::ConstantIllumination);  // the attribute beats the class
}

TEST(Strokes, TwoConstraintClassesAreInvalid) {
  expect_error(body_doc("<path class='dcv-fixed dcv-reflectance' d='M 0 0 L 1 0'/>"), ErrorCode::Invalid, 2,
               "two constraints");
}

TEST(Strokes, InheritanceThroughGroups) {
  StrokeSet s = read(body_doc(
      "<g dcv:constraint='fixed' dcv:illumination='0.5' stroke='#ff0000' stroke-width='3'>\n"
      "  <g style='stroke-width: 5'>\n"
      "    <path d='M 0 0 L 10 0'/>\n"                                   // everything inherited
      "    <path d='M 0 0 L 10 0' class='dcv-illumination' stroke='inherit'/>\n"  // nearest kind wins
      "  </g>\n"
      "  <path d='M 0 0 L 10 0' stroke='#00ff00' style='stroke:#0000ff'/>\n"     // style beats attribute
      "</g>\n"
      "<g class='dcv-reflectance'><a><path d='M 0 0 L 10 0'/></a></g>"));
  ASSERT_EQ(s.strokes.size(), 4u);
  const Stroke &a = s.strokes[0], &b = s.strokes[1], &c = s.strokes[2], &d = s.strokes[3];
  EXPECT_EQ(a.kind, StrokeKind::FixedIllumination);
  EXPECT_EQ(a.width, 5);
  EXPECT_EQ(s.groups[std::size_t(a.group)].color, rgb(255, 0, 0));
  EXPECT_EQ(s.groups[std::size_t(a.group)].value, (std::array<float, 3>{0.5f, 0.5f, 0.5f}));
  EXPECT_EQ(b.kind, StrokeKind::ConstantIllumination);
  EXPECT_EQ(s.groups[std::size_t(b.group)].color, rgb(255, 0, 0));
  EXPECT_EQ(c.width, 3);
  EXPECT_EQ(s.groups[std::size_t(c.group)].color, rgb(0, 0, 255));
  EXPECT_EQ(d.kind, StrokeKind::ConstantReflectance);
  EXPECT_EQ(d.width, 1);  // the default
}

TEST(Strokes, TransformsMapPointsAndScaleTheWidth) {
  StrokeSet s = read(body_doc(
      "<g transform='translate(10 20)'>\n"
      "  <path transform='scale(2)' stroke-width='3' d='M 1 1 L 4 1' dcv:constraint='illumination'/>\n"
      "  <path transform='scale(2 8)' stroke-width='1' d='M 0 0 L 1 0' dcv:constraint='illumination'/>\n"
      "  <path transform='rotate(90)' stroke-width='2' d='M 0 0 L 1 0' dcv:constraint='illumination'/>\n"
      "</g>"));
  ASSERT_EQ(s.strokes.size(), 3u);
  EXPECT_EQ(s.strokes[0].width, 6);
  EXPECT_EQ(s.strokes[0].polylines, (std::vector<std::vector<Vec2>>{{{12, 22}, {18, 22}}}));
  EXPECT_EQ(s.strokes[1].width, 4);  // √|det| = √16
  EXPECT_DOUBLE_EQ(s.strokes[2].width, 2);
  ASSERT_EQ(s.strokes[2].polylines.at(0).size(), 2u);
  EXPECT_NEAR(s.strokes[2].polylines[0][1].x, 10, 1e-12);
  EXPECT_NEAR(s.strokes[2].polylines[0][1].y, 21, 1e-12);
}

TEST(Strokes, ViewBoxGivesTheCanvasAndItsOrigin) {
  StrokeSet s = read(doc("width='210mm' height='105mm' viewBox='10 20 200 100'",
                         "<path d='M 10 20 L 110 70' stroke-width='4' dcv:constraint='fixed'/>"));
  EXPECT_EQ(s.width, 200);
  EXPECT_EQ(s.height, 100);
  ASSERT_EQ(s.strokes.size(), 1u);
  EXPECT_EQ(s.strokes[0].polylines, (std::vector<std::vector<Vec2>>{{{0, 0}, {100, 50}}}));
  EXPECT_EQ(s.strokes[0].width, 4);  // user units: width/height only size the picture
}

TEST(Strokes, CanvasFromWidthAndHeight) {
  StrokeSet s = read(doc("width='96px' height='1in'", ""));
  EXPECT_EQ(s.width, 96);
  EXPECT_EQ(s.height, 96);
  expect_error(doc("width='100'", ""), ErrorCode::Invalid, 1, "no canvas size");
  expect_error(doc("width='100%' height='100%'", ""), ErrorCode::Invalid, 1, "attribute width");
  expect_error(doc("width='0' height='10'", ""), ErrorCode::Invalid, 1, "must be > 0");
  expect_error(doc("viewBox='0 0 0 10'", ""), ErrorCode::Invalid, 1, "viewBox");
  expect_error(doc("viewBox='0 0 10'", ""), ErrorCode::Parse, 1, "viewBox");
}

TEST(Strokes, GroupedByKindAndColour) {
  StrokeSet s = read(body_doc(
      "<g dcv:constraint='reflectance'>\n"
      "  <path d='M 0 0 L 1 0' stroke='#f00'/>\n"
      "  <path d='M 0 0 L 1 0' stroke='red'/>\n"
      "  <path d='M 0 0 L 1 0' style='stroke: RGB(255, 0, 0)'/>\n"
      "  <path d='M 0 0 L 1 0' stroke='url(#gradient) #ff0000'/>\n"
      "  <path d='M 0 0 L 1 0' stroke='#fe0000'/>\n"
      "  <path d='M 0 0 L 1 0' stroke='none'/>\n"
      "  <path d='M 0 0 L 1 0'/>\n"
      "  <path d='M 0 0 L 1 0' stroke='currentColor' color='lime'/>\n"
      "  <path d='M 0 0 L 1 0' stroke='#00ff00' dcv:constraint='illumination'/>\n"
      "</g>"));
  ASSERT_EQ(s.strokes.size(), 9u);
  std::vector<int> groups;
  for (const Stroke& t : s.strokes) groups.push_back(t.group);
  EXPECT_EQ(groups, (std::vector<int>{0, 0, 0, 0, 1, 2, 2, 3, 4}));
  ASSERT_EQ(s.groups.size(), 5u);
  EXPECT_EQ(s.groups[0].color, rgb(255, 0, 0));
  EXPECT_EQ(s.groups[1].color, rgb(254, 0, 0));
  EXPECT_EQ(s.groups[2].color, rgb(0, 0, 0));  // none and absent: black
  EXPECT_EQ(s.groups[3].color, rgb(0, 255, 0));
  EXPECT_EQ(s.groups[4].kind, StrokeKind::ConstantIllumination);  // same colour, another kind
}

TEST(Strokes, FixedValues) {
  StrokeSet s = read(body_doc(
      "<g dcv:constraint='fixed'>\n"
      "  <path d='M 0 0 L 1 0'/>\n"
      "  <path d='M 0 0 L 1 0' dcv:illumination='0.25'/>\n"
      "  <path d='M 0 0 L 1 0' dcv:illumination='1, 0.5 2'/>\n"
      "  <path d='M 0 0 L 1 0' dcv:illumination='1'/>\n"
      "</g>\n"
      "<path d='M 0 0 L 1 0' dcv:constraint='illumination' dcv:illumination='0.25'/>"));
  ASSERT_EQ(s.strokes.size(), 5u);
  ASSERT_EQ(s.groups.size(), 4u);
  EXPECT_EQ(s.strokes[3].group, 0);  // 1 is the default
  EXPECT_EQ(s.groups[0].value, (std::array<float, 3>{1, 1, 1}));
  EXPECT_EQ(s.groups[1].value, (std::array<float, 3>{0.25f, 0.25f, 0.25f}));
  EXPECT_EQ(s.groups[2].value, (std::array<float, 3>{1, 0.5f, 2}));
  EXPECT_EQ(s.groups[3].kind, StrokeKind::ConstantIllumination);
}

TEST(Strokes, BadConstraintAndValuesAreInvalid) {
  expect_error(body_doc("<path d='M 0 0 L 1 0'/>\n<path d='M 0 0 L 1 0' dcv:constraint='shadow'/>"),
               ErrorCode::Invalid, 3, "'shadow' is not reflectance, illumination or fixed");
  expect_error(body_doc("<g dcv:constraint='Fixed'/>"), ErrorCode::Invalid, 2, "is not reflectance");
  for (const char* v : {"-1", "1 2", "1 2 3 4", "abc", "1e39", "nan", ""})
    expect_error(body_doc("<path d='M 0 0 L 1 0' dcv:constraint='fixed' dcv:illumination='" + std::string(v) + "'/>"),
                 ErrorCode::Invalid, 2, "dcv:illumination");
}

TEST(Strokes, BadSvgValuesAreErrors) {
  const std::string p = "<path dcv:constraint='fixed' ";
  expect_error(body_doc(p + "d='M 0 0 L 1 0' stroke='#12'/>"), ErrorCode::Parse, 2, "stroke:");
  expect_error(body_doc("<g stroke='bluish'>\n" + p + "d='M 0 0 L 1 0'/></g>"), ErrorCode::Parse, 2, "stroke:");
  expect_error(body_doc(p + "d='M 0 0 L 1 0' stroke='url(#g)'/>"), ErrorCode::Invalid, 2, "paint server");
  expect_error(body_doc(p + "d='M 0 0 L 1 0' stroke-width='-1'/>"), ErrorCode::Invalid, 2, "stroke-width");
  expect_error(body_doc(p + "d='M 0 0 L 1 0' stroke-width='2%'/>"), ErrorCode::Invalid, 2, "stroke-width");
  expect_error(body_doc(p + "d='M 0 0 L nan 0'/>"), ErrorCode::Parse, 2, "attribute d: path data");
  expect_error(body_doc(p + "d='M 0 0 L 1e999 0'/>"), ErrorCode::Parse, 2, "attribute d");
  expect_error(body_doc(p + "d='M 0 0 L 1e305 0' transform='scale(1e5)'/>"), ErrorCode::Invalid, 2, "overflows");
  expect_error(body_doc(p + "d='M 0 0 L 1 0' transform='scale(2'/>"), ErrorCode::Parse, 2, "transform");
  expect_error(body_doc("<polyline dcv:constraint='fixed' points='0 0 1'/>"), ErrorCode::Parse, 2, "points");
  expect_error(body_doc("<circle dcv:constraint='fixed' r='-1'/>"), ErrorCode::Invalid, 2, "negative");
  expect_error(body_doc("<rect dcv:constraint='fixed' width='-1' height='2'/>"), ErrorCode::Invalid, 2, "negative");
  expect_error(body_doc("<path"), ErrorCode::Parse, 3, "XML");
  expect_error("<svg width='1' height='1'/>", ErrorCode::Parse, 1, "not an SVG file");
}

TEST(Strokes, SkippedElementsWarn) {
  std::vector<ReadWarning> w;
  StrokeSet s = read(body_doc(
      "<path d='M 0 0 L 1 0'/>\n"                                        // no constraint
      "<path d='M 0 0 L 1 0' dcv:constraint='fixed' stroke-width='0'/>\n"  // covers nothing
      "<path d='M 0 0' dcv:constraint='fixed'/>\n"                       // no segment
      "<circle r='0' dcv:constraint='fixed'/>\n"                         // disabled
      "<path d='M 0 0 L 1 0' dcv:constraint='fixed' transform='scale(0)'/>\n"
      "<path d='M 0 0 L 1 0' dcv:constraint='fixed' dcv:colour='red'/>\n"  // kept, attribute ignored
      "<g style='display:none'><path d='M 0 0 L 1 0' dcv:constraint='fixed'/></g>\n"  // hidden: silent
      "<defs><path d='M 0 0 L 1 0' dcv:constraint='fixed'/></defs>\n"
      "<image href='photo.png' width='100' height='50'/>"),
      &w);
  EXPECT_EQ(s.strokes.size(), 1u);
  ASSERT_EQ(w.size(), 6u);
  for (int k = 0; k < 6; ++k) EXPECT_EQ(w[std::size_t(k)].line, k + 2) << w[std::size_t(k)].to_string();
  EXPECT_NE(w[0].message.find("has no constraint"), std::string::npos) << w[0].message;
  EXPECT_NE(w[1].message.find("width is 0"), std::string::npos) << w[1].message;
  EXPECT_NE(w[2].message.find("draws nothing"), std::string::npos) << w[2].message;
  EXPECT_NE(w[3].message.find("draws nothing"), std::string::npos) << w[3].message;
  EXPECT_NE(w[4].message.find("singular"), std::string::npos) << w[4].message;
  EXPECT_NE(w[5].message.find("dcv:colour"), std::string::npos) << w[5].message;
}

TEST(Strokes, Limits) {
  const std::string two = body_doc(
      "<path d='M 0 0 L 1 0' dcv:constraint='fixed'/>\n<path d='M 0 0 L 1 0 L 2 0' dcv:constraint='fixed'/>");
  StrokeReadOptions o;
  o.max_strokes = 2;
  EXPECT_EQ(read(two, nullptr, o).strokes.size(), 2u);
  o.max_strokes = 1;
  expect_error(two, ErrorCode::Limit, 3, "more than 1 strokes", o);
  o = {};
  o.max_points = 5;  // 2 + 3
  EXPECT_EQ(read(two, nullptr, o).strokes.size(), 2u);
  o.max_points = 4;
  expect_error(two, ErrorCode::Limit, 3, "flattened points", o);
  o.max_points = 2;  // a curve needing many points is refused before they are made
  expect_error(body_doc("<path d='M 0 0 C 0 100 100 100 100 0' dcv:constraint='fixed'/>"), ErrorCode::Limit, 2,
               "flattened points", o);
  o = {};
  o.max_canvas = 99;
  expect_error(two, ErrorCode::Limit, 1, "canvas 100x50", o);
  expect_error(body_doc("<path d='M 0 0 L 2e7 0' dcv:constraint='fixed'/>"), ErrorCode::Limit, 2, "coordinate limit");
  expect_error(body_doc("<path d='M 0 0 L 1 0' stroke-width='2e7' dcv:constraint='fixed'/>"), ErrorCode::Limit, 2,
               "brush width");
  std::string deep;
  for (int k = 0; k < 300; ++k) deep += "<g>";
  for (int k = 0; k < 300; ++k) deep += "</g>";
  expect_error(body_doc(deep), ErrorCode::Limit, 2, "nested deeper");
}

TEST(Strokes, BasicShapes) {
  StrokeSet s = read(body_doc(
      "<g dcv:constraint='illumination' fill='none'>\n"
      "<rect x='1' y='2' width='10' height='5'/>\n"
      "<rect x='1' y='2' width='10' height='6' rx='20' fill='black'/>\n"
      "<circle cx='50' cy='25' r='10' fill='#123'/>\n"
      "<ellipse cx='50' cy='25' rx='20' ry='5'/>\n"
      "<line x1='1' y1='1' x2='9' y2='3'/>\n"
      "<polyline points='0,0 10,0 10,10' fill='red'/>\n"
      "<polygon points='0,0 10,0 10,10' fill='red'/>\n"
      "</g>"));
  ASSERT_EQ(s.strokes.size(), 7u);
  const std::vector<Vec2> rect{{1, 2}, {11, 2}, {11, 7}, {1, 7}, {1, 2}};
  EXPECT_EQ(s.strokes[0].polylines, std::vector<std::vector<Vec2>>{rect});
  EXPECT_FALSE(s.strokes[0].filled);
  // rx clamped to half the width, ry = rx clamped to half the height: a stadium.
  const Stroke& round = s.strokes[1];
  ASSERT_TRUE(round.filled);
  ASSERT_EQ(round.fill_polygons.size(), 1u);
  EXPECT_EQ(round.fill_polygons[0].size() + 1, round.polylines[0].size());
  for (const Vec2& p : round.polylines[0]) {
    const double u = (p.x - 6) / 5, v = (p.y - 5) / 3;
    EXPECT_NEAR(u * u + v * v, 1, 0.02) << p.x << "," << p.y;  // the ellipse 5×3 around (6, 5)
  }
  for (const Stroke* c : {&s.strokes[2], &s.strokes[3]}) {
    const double rx = c == &s.strokes[2] ? 10 : 20, ry = c == &s.strokes[2] ? 10 : 5;
    ASSERT_EQ(c->polylines.size(), 1u);
    EXPECT_EQ(c->polylines[0].front(), Vec2(50 + rx, 25));
    EXPECT_EQ(c->polylines[0].back(), c->polylines[0].front());
    for (const Vec2& p : c->polylines[0]) {
      const double r = std::hypot((p.x - 50) / rx, (p.y - 25) / ry);
      EXPECT_NEAR(r, 1, 3e-4) << p.x << "," << p.y;  // the cubic arcs' own error
    }
  }
  EXPECT_TRUE(s.strokes[2].filled);
  EXPECT_FALSE(s.strokes[3].filled);
  EXPECT_EQ(s.strokes[4].polylines, (std::vector<std::vector<Vec2>>{{{1, 1}, {9, 3}}}));
  EXPECT_FALSE(s.strokes[5].filled);  // open: never filled
  EXPECT_EQ(s.strokes[5].polylines, (std::vector<std::vector<Vec2>>{{{0, 0}, {10, 0}, {10, 10}}}));
  EXPECT_TRUE(s.strokes[6].filled);
  EXPECT_EQ(s.strokes[6].fill_polygons, (std::vector<std::vector<Vec2>>{{{0, 0}, {10, 0}, {10, 10}}}));
  EXPECT_EQ(s.strokes[6].polylines, (std::vector<std::vector<Vec2>>{{{0, 0}, {10, 0}, {10, 10}, {0, 0}}}));
}

TEST(Strokes, FillByDefaultAsInSvg) {
  // fill's initial value is black: a closed subpath without fill='none' is
  // filled, an open one never is.
  StrokeSet s = read(body_doc(
      "<path d='M 0 0 L 10 0 L 10 10 Z M 20 20 L 30 20 L 30 30' dcv:constraint='fixed'/>\n"
      "<path d='M 0 0 L 10 0 L 10 10 Z' fill='transparent' dcv:constraint='fixed'/>"));
  ASSERT_EQ(s.strokes.size(), 2u);
  EXPECT_TRUE(s.strokes[0].filled);
  EXPECT_EQ(s.strokes[0].polylines.size(), 2u);
  EXPECT_EQ(s.strokes[0].fill_polygons, (std::vector<std::vector<Vec2>>{{{0, 0}, {10, 0}, {10, 10}}}));
  EXPECT_FALSE(s.strokes[1].filled);
}

// Distance from p to segment ab.
double segment_distance(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 d = b - a;
  const double l2 = d.x * d.x + d.y * d.y;
  const double t = l2 > 0 ? std::clamp(((p.x - a.x) * d.x + (p.y - a.y) * d.y) / l2, 0.0, 1.0) : 0;
  return std::hypot(p.x - a.x - t * d.x, p.y - a.y - t * d.y);
}

double polyline_distance(Vec2 p, const std::vector<Vec2>& line) {
  double d = line.size() == 1 ? std::hypot(p.x - line[0].x, p.y - line[0].y) : 1e300;
  for (std::size_t i = 1; i < line.size(); ++i) d = std::min(d, segment_distance(p, line[i - 1], line[i]));
  return d;
}

TEST(Strokes, CurvesFlattenWithinTolerance) {
  for (const char* d : {"M 0 0 C 0 80 100 80 100 0", "M 10 40 Q 50 -30 90 40", "M 10 25 A 30 20 0 1 1 90 25",
                        "M 0 0 C 100 50 0 50 100 0"}) {
    StrokeSet s = read(body_doc("<path d='" + std::string(d) + "' dcv:constraint='fixed'/>"));
    ASSERT_EQ(s.strokes.size(), 1u);
    const std::vector<Vec2>& line = s.strokes[0].polylines.at(0);
    // The same curve sampled densely (flattened 1000 times finer, by scaling
    // it up): every sample is within 0.05 of the polyline, every vertex of
    // the polyline on the curve.
    std::vector<Vec2> samples;
    {
      StrokeSet big = read(doc("width='100000' height='50000'",
                               "<path transform='scale(1000)' d='" + std::string(d) + "' dcv:constraint='fixed'/>"));
      for (const Vec2& p : big.strokes.at(0).polylines.at(0)) samples.push_back(p / 1000.0);
    }
    ASSERT_GT(samples.size(), 10 * line.size()) << d;
    double worst = 0;
    for (const Vec2& p : samples) worst = std::max(worst, polyline_distance(p, line));
    EXPECT_LE(worst, 0.05) << d;
    EXPECT_GT(worst, 0.005) << d << ": far more points than the tolerance needs";
    double off = 0;
    for (const Vec2& p : line) off = std::max(off, polyline_distance(p, samples));
    EXPECT_LE(off, 0.05 / 1000 + 1e-9) << d;
  }
}

TEST(Strokes, ZeroLengthPathsAreDots) {
  StrokeSet s = read(body_doc(
      "<path d='M 5 6 L 5 6' stroke-width='3' dcv:constraint='fixed'/>\n"
      "<line x1='7' y1='8' x2='7' y2='8' dcv:constraint='fixed'/>\n"
      "<path d='M 1 1 L 2 2 M 4 4 l 0 0' dcv:constraint='fixed'/>"));
  ASSERT_EQ(s.strokes.size(), 3u);
  EXPECT_EQ(s.strokes[0].polylines, (std::vector<std::vector<Vec2>>{{{5, 6}}}));
  EXPECT_EQ(s.strokes[1].polylines, (std::vector<std::vector<Vec2>>{{{7, 8}}}));
  EXPECT_EQ(s.strokes[2].polylines, (std::vector<std::vector<Vec2>>{{{1, 1}, {2, 2}}, {{4, 4}}}));
}

TEST(Strokes, NamedColoursMatchRsvg) {
  // Every CSS name, drawn by rsvg-convert (an independent colour parser)
  // as a 1-px rect, against detail::named_color.
  if (!testing::have_program("rsvg-convert")) GTEST_SKIP() << "rsvg-convert not installed";
  const char* names[] = {"aliceblue", "black", "darkgoldenrod", "gray", "grey", "green", "lime", "maroon", "olive",
                         "purple", "rebeccapurple", "silver", "teal", "whitesmoke", "yellowgreen", "LightSlateGray"};
  std::string svg = "<svg xmlns='http://www.w3.org/2000/svg' width='" + std::to_string(std::size(names)) +
                    "' height='1'>";
  for (std::size_t k = 0; k < std::size(names); ++k)
    svg += "<rect x='" + std::to_string(k) + "' width='1' height='1' fill='" + names[k] + "'/>";
  svg += "</svg>";
  const fs::path dir = testing::temp_dir();
  testing::write_text(dir / "n.svg", svg);
  std::string log;
  ASSERT_EQ(testing::run_command("rsvg-convert -o " + testing::quote((dir / "n.png").string()) + " " +
                                     testing::quote((dir / "n.svg").string()),
                                 &log),
            0)
      << log;
  auto in = OIIO::ImageInput::open((dir / "n.png").string());
  ASSERT_TRUE(in);
  const int nch = in->spec().nchannels;
  std::vector<unsigned char> px(std::size(names) * std::size_t(nch));
  ASSERT_TRUE(in->read_image(0, 0, 0, nch, OIIO::TypeDesc::UINT8, px.data()));
  for (std::size_t k = 0; k < std::size(names); ++k) {
    auto c = detail::named_color(names[k]);
    ASSERT_TRUE(c) << names[k];
    for (int i = 0; i < 3; ++i) EXPECT_EQ(std::lround((*c)[i] * 255), px[k * std::size_t(nch) + std::size_t(i)]) << names[k];
  }
  EXPECT_FALSE(detail::named_color("bluish"));
  EXPECT_FALSE(detail::named_color(""));
}

TEST(Strokes, ReadsFilesAndGzipData) {
  const fs::path dir = testing::temp_dir();
  const std::string text = body_doc("<path d='M 0 0 L 1 0' dcv:constraint='fixed'/>\n<path d='M 0 0 L 1 0'/>");
  testing::write_text(dir / "s.svgz", gzip(text));
  std::vector<ReadWarning> w;
  auto r = read_strokes_file((dir / "s.svgz").string(), {}, &w);
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  EXPECT_EQ(r->strokes.size(), 1u);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].file, (dir / "s.svgz").string());
  EXPECT_EQ(w[0].line, 3);
  testing::write_text(dir / "bad.svg", body_doc("<path d='M 0 0 L 1 0' dcv:constraint='nope'/>"));
  r = read_strokes_file((dir / "bad.svg").string());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().file, (dir / "bad.svg").string());
  EXPECT_EQ(r.error().line, 2);
  EXPECT_EQ(read_strokes_file((dir / "missing.svg").string()).error().code, ErrorCode::Io);
}

TEST(Strokes, SpecExample) {
  // spec/strokes.md §11, read as the spec says: five groups.
  const std::string spec = testing::read_text(testing::source_dir() / "spec" / "strokes.md");
  const std::size_t at = spec.find("## 11. Example");
  ASSERT_NE(at, std::string::npos);
  const std::size_t b = spec.find("```xml\n", at), e = spec.find("```", b + 7);
  ASSERT_NE(e, std::string::npos);
  std::vector<ReadWarning> w;
  StrokeSet s = read(spec.substr(b + 7, e - b - 7), &w);
  EXPECT_TRUE(w.empty());
  EXPECT_EQ(s.width, 800);
  ASSERT_EQ(s.strokes.size(), 6u);
  ASSERT_EQ(s.groups.size(), 5u);
  EXPECT_EQ(s.groups[0].kind, StrokeKind::FixedIllumination);
  EXPECT_EQ(s.groups[0].color, rgb(255, 255, 255));
  EXPECT_EQ(s.strokes[1].group, s.strokes[2].group);
  EXPECT_EQ(s.groups[3].kind, StrokeKind::ConstantIllumination);
  EXPECT_TRUE(s.strokes[4].filled);
  EXPECT_EQ(s.groups[4].value, (std::array<float, 3>{0.9f, 0.85f, 0.8f}));
}

// ---- writing ----------------------------------------------------------------

TEST(Strokes, WriteReadRoundTrip) {
  const std::string file = doc("width='300' height='200' viewBox='5 5 120 80'",
                               "<g dcv:constraint='fixed' dcv:illumination='0.8 0.7 0.123456789' stroke='#804020'>\n"
                               "  <path d='M 10 10 C 20 40 60 -10 90 30' stroke-width='2.5' fill='none'/>\n"
                               "  <circle cx='60' cy='40' r='12.3' stroke-width='0.7'/>\n"
                               "</g>\n"
                               "<path d='M 30 30 L 30 30' class='dcv-reflectance' stroke='rgb(10%, 20%, 30%)'/>\n"
                               "<path d='M 0 0 L 10 0 L 10 10 Z M 2 2 L 4 2 L 4 4 Z M 50 50 L 60 50' fill='red' "
                               "dcv:constraint='illumination' transform='rotate(17) scale(1.1)'/>\n"
                               "<path d='M 40 40 L 50 60' dcv:constraint='fixed' dcv:illumination='0.8 0.7 0.123456789' "
                               "stroke='#804020'/>");
  StrokeSet a = read(file);
  ASSERT_EQ(a.strokes.size(), 5u);
  ASSERT_EQ(a.groups.size(), 3u);
  EXPECT_EQ(a.strokes[4].group, 0);  // a run of group 0 after the others: document order is kept
  const std::string text = write_strokes(a);
  std::vector<ReadWarning> w;
  StrokeSet b = read(text, &w);
  EXPECT_TRUE(w.empty()) << w.at(0).to_string();
  expect_same(a, b);
  EXPECT_EQ(write_strokes(b), text);
  EXPECT_NE(text.find("xmlns:dcv=\"urn:dcurves:diffusion-curves\""), std::string::npos);
  EXPECT_NE(text.find("stroke-linecap=\"round\""), std::string::npos);
  EXPECT_NE(text.find("stroke-linejoin=\"round\""), std::string::npos);
}

TEST(Strokes, WriteReadRoundTripOfScriptedStrokes) {
  StrokeSet a;
  a.width = 640.5;
  a.height = 480.25;
  a.groups = {{StrokeKind::FixedIllumination, {0.1f, 0.2f, 0.3f}, {1, 1, 1}},
              {StrokeKind::ConstantReflectance, {1, 0, 0}, {1, 1, 1}},
              {StrokeKind::FixedIllumination, {0.1f, 0.2f, 0.3f}, {0.3f, 0.3f, 0.3f}}};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-50, 700);
  for (int k = 0; k < 12; ++k) {
    Stroke s;
    s.group = k % 3;
    s.kind = a.groups[std::size_t(s.group)].kind;
    s.width = 0.1 + std::abs(u(rng)) / 37;
    for (int l = 0; l < 1 + k % 3; ++l) {
      std::vector<Vec2> line;
      for (int i = 0; i < 1 + (k + l) % 4; ++i) line.push_back({u(rng), u(rng)});
      s.polylines.push_back(line);
    }
    if (k % 4 == 1) {
      std::vector<Vec2> poly{{u(rng), u(rng)}, {u(rng), u(rng)}, {u(rng), u(rng)}};
      s.fill_polygons.push_back(poly);
      poly.push_back(poly.front());
      s.polylines.push_back(poly);
      s.filled = true;
    }
    a.strokes.push_back(s);
  }
  StrokeSet b = read(write_strokes(a));
  expect_same(a, b);
}

// ---- coverage ---------------------------------------------------------------

StrokeSet one_stroke(double w, double h, std::vector<std::vector<Vec2>> lines, double width) {
  StrokeSet s;
  s.width = w;
  s.height = h;
  s.groups.push_back({});
  Stroke t;
  t.polylines = std::move(lines);
  t.width = width;
  s.strokes.push_back(t);
  return s;
}

std::vector<std::uint32_t> pixels(std::initializer_list<std::array<int, 3>> rows, int width) {
  std::vector<std::uint32_t> out;
  for (const auto& [i, j0, j1] : rows)
    for (int j = j0; j <= j1; ++j) out.push_back(std::uint32_t(i * width + j));
  return out;
}

TEST(StrokesCoverage, HorizontalLine) {
  // Centres (j+½, i+½) within 2 of the segment (10.3, 20.3)–(30.7, 20.3):
  // rows 18..21 (|i + ½ − 20.3| <= 2); in each, the band [10.3, 30.7]
  // widened by the end discs' √(4 − dy²): dy = 1.8 → 0.87, 0.8 → 1.83,
  // 0.2 → 1.99, 1.2 → 1.6.
  auto c = cover_strokes(one_stroke(64, 48, {{{10.3, 20.3}, {30.7, 20.3}}}, 4), 64, 48);
  ASSERT_TRUE(c.ok()) << c.error().to_string();
  ASSERT_EQ(c->pixels.size(), 1u);
  EXPECT_EQ(c->pixels[0], pixels({{18, 9, 31}, {19, 8, 32}, {20, 8, 32}, {21, 9, 31}}, 64));
  EXPECT_EQ(c->scale_x, 1);
  EXPECT_EQ(c->scale_y, 1);
}

TEST(StrokesCoverage, Dot) {
  // The disc of radius 1.5 around (5.2, 5.7): rows 4..6 (dy = 1.2, 0.2, 0.8),
  // half-widths 0.9, 1.49, 1.27 around x = 5.2.
  auto c = cover_strokes(one_stroke(16, 12, {{{5.2, 5.7}}}, 3), 16, 12);
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c->pixels[0], pixels({{4, 4, 5}, {5, 4, 6}, {6, 4, 5}}, 16));
}

TEST(StrokesCoverage, FilledPolygonsEvenOdd) {
  // A 10×8 square at (2.2, 3.1) with a 4×2 hole at (5.2, 6.1); an outline
  // 0.01 wide (touching no centre) so only the fill counts.
  StrokeSet s = one_stroke(20, 16, {{{2.2, 3.1}}}, 0.01);
  s.strokes[0].filled = true;
  s.strokes[0].fill_polygons = {{{2.2, 3.1}, {12.2, 3.1}, {12.2, 11.1}, {2.2, 11.1}},
                                {{5.2, 6.1}, {9.2, 6.1}, {9.2, 8.1}, {5.2, 8.1}}};
  auto c = cover_strokes(s, 20, 16);
  ASSERT_TRUE(c.ok());
  // Centres x in (2.2, 12.2): j = 2..11; y in (3.1, 11.1): i = 3..10; the
  // hole: j = 5..8, i = 6..7.
  EXPECT_EQ(c->pixels[0], pixels({{3, 2, 11}, {4, 2, 11}, {5, 2, 11}, {6, 2, 4}, {6, 9, 11}, {7, 2, 4}, {7, 9, 11},
                                  {8, 2, 11}, {9, 2, 11}, {10, 2, 11}},
                                 20));
}

// Even-odd inside test by ray crossing (a second implementation).
bool inside(Vec2 p, const std::vector<std::vector<Vec2>>& polys) {
  bool in = false;
  for (const auto& poly : polys)
    for (std::size_t k = 0, m = poly.size() - 1; k < poly.size(); m = k++) {
      const Vec2 a = poly[k], b = poly[m];
      if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) in = !in;
    }
  return in;
}

TEST(StrokesCoverage, MatchesBruteForce) {
  // Random polylines, dots and filled triangles on a scaled canvas against a
  // per-pixel distance and crossing test; centres within 1e-9 of a boundary
  // may go either way.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(-10, 90), uy(-10, 70), uw(0.2, 9);
  StrokeSet s;
  s.width = 80;
  s.height = 60;
  s.groups.resize(3);
  for (int k = 0; k < 30; ++k) {
    Stroke t;
    t.group = k % 3;
    t.width = uw(rng);
    std::vector<Vec2> line;
    for (int i = 0; i < 1 + k % 5; ++i) line.push_back({ux(rng), uy(rng)});
    t.polylines.push_back(line);
    if (k % 4 == 0) {
      t.filled = true;
      t.fill_polygons.push_back({{ux(rng), uy(rng)}, {ux(rng), uy(rng)}, {ux(rng), uy(rng)}, {ux(rng), uy(rng)}});
    }
    s.strokes.push_back(t);
  }
  const int w = 200, h = 150;  // scale 2.5
  auto c = cover_strokes(s, w, h);
  ASSERT_TRUE(c.ok());
  std::size_t covered = 0;
  for (int g = 0; g < 3; ++g) {
    const std::set<std::uint32_t> got(c->pixels[std::size_t(g)].begin(), c->pixels[std::size_t(g)].end());
    EXPECT_TRUE(std::is_sorted(c->pixels[std::size_t(g)].begin(), c->pixels[std::size_t(g)].end()));
    EXPECT_EQ(got.size(), c->pixels[std::size_t(g)].size());  // no repeats
    covered += got.size();
    for (int i = 0; i < h; ++i)
      for (int j = 0; j < w; ++j) {
        const Vec2 p{(j + 0.5) / 2.5, (i + 0.5) / 2.5};
        bool in = false, tie = false;
        for (const Stroke& t : s.strokes) {
          if (t.group != g) continue;
          const double d = polyline_distance(p, t.polylines[0]) - t.width / 2;
          in |= d <= 0;
          tie |= std::abs(d) < 1e-9;
          if (t.filled) in |= inside(p, t.fill_polygons);
        }
        if (!tie) {
          EXPECT_EQ(got.count(std::uint32_t(i * w + j)) == 1, in) << "group " << g << " pixel " << i << "," << j;
        }
      }
  }
  EXPECT_GT(covered, std::size_t(w * h / 4));
}

TEST(StrokesCoverage, ScaledCanvas) {
  // The canvas 32×24 on a 64×48 image: the horizontal line of HorizontalLine
  // at half its size covers the same pixels.
  auto c = cover_strokes(one_stroke(32, 24, {{{5.15, 10.15}, {15.35, 10.15}}}, 2), 64, 48);
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c->scale_x, 2);
  EXPECT_EQ(c->scale_y, 2);
  EXPECT_EQ(c->pixels[0], pixels({{18, 9, 31}, {19, 8, 32}, {20, 8, 32}, {21, 9, 31}}, 64));
}

TEST(StrokesCoverage, AspectRatioWithinOnePercent) {
  const StrokeSet s = one_stroke(100, 50, {{{10, 10}}}, 4);
  EXPECT_TRUE(cover_strokes(s, 200, 100).ok());
  EXPECT_TRUE(cover_strokes(s, 201, 100).ok());  // 0.5 %
  auto r = cover_strokes(s, 203, 100);           // 1.5 %
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Argument);
  EXPECT_NE(r.error().message.find("aspect ratio"), std::string::npos) << r.error().message;
  EXPECT_FALSE(cover_strokes(s, 100, 100).ok());
  EXPECT_FALSE(cover_strokes(s, 0, 100).ok());
}

TEST(StrokesCoverage, StrokesOutsideCoverNothing) {
  StrokeSet s = one_stroke(100, 50, {{{-30, -30}, {-10, -40}}, {{200, 20}}}, 10);
  s.groups.push_back({});
  Stroke t;
  t.group = 1;
  t.width = 2;
  t.polylines = {{{-1e6, 25.3}, {1e6, 25.3}}};  // crosses the whole image
  s.strokes.push_back(t);
  auto c = cover_strokes(s, 100, 50);
  ASSERT_TRUE(c.ok());
  EXPECT_TRUE(c->pixels[0].empty());
  EXPECT_EQ(c->pixels[1], pixels({{24, 0, 99}, {25, 0, 99}}, 100));
}

TEST(StrokesCoverage, BadSetsAreArgumentErrors) {
  StrokeSet s = one_stroke(100, 50, {{{1, 1}}}, 2);
  s.strokes[0].group = 1;
  EXPECT_EQ(cover_strokes(s, 100, 50).error().code, ErrorCode::Argument);
  s = one_stroke(100, 50, {{{1, std::nan("")}}}, 2);
  EXPECT_EQ(cover_strokes(s, 100, 50).error().code, ErrorCode::Argument);
  s = one_stroke(100, 50, {{{1, 1}}}, 0);
  EXPECT_EQ(cover_strokes(s, 100, 50).error().code, ErrorCode::Argument);
}

// rsvg-convert's coverage of `set` in opaque black on white at w×h (1 −
// grey), or empty when it fails.
std::vector<float> rsvg_coverage(const StrokeSet& set, int w, int h, const fs::path& dir) {
  testing::write_text(dir / "s.svg", write_strokes(set));
  const std::string png = (dir / "s.png").string();
  std::string log;
  if (testing::run_command("rsvg-convert -w " + std::to_string(w) + " -h " + std::to_string(h) +
                               " -b white -o " + testing::quote(png) + " " + testing::quote((dir / "s.svg").string()),
                           &log) != 0) {
    ADD_FAILURE() << log;
    return {};
  }
  auto in = OIIO::ImageInput::open(png);
  if (!in || in->spec().width != w || in->spec().height != h) return {};
  const int nch = in->spec().nchannels;
  std::vector<float> px(std::size_t(w) * std::size_t(h) * std::size_t(nch));
  in->read_image(0, 0, 0, nch, OIIO::TypeDesc::FLOAT, px.data());
  std::vector<float> cov(std::size_t(w) * std::size_t(h));
  for (std::size_t k = 0; k < cov.size(); ++k) cov[k] = 1 - px[k * std::size_t(nch)];
  return cov;
}

// Pixels rsvg covers >= 75 % are ours, pixels it covers < 25 % are not
// (anti-aliasing decides between: a centre just inside a straight edge has
// ~50 % coverage); each group drawn alone in black.
void expect_like_rsvg(const StrokeSet& set, int w, int h) {
  auto c = cover_strokes(set, w, h);
  ASSERT_TRUE(c.ok()) << c.error().to_string();
  const fs::path dir = testing::temp_dir();
  for (std::size_t g = 0; g < set.groups.size(); ++g) {
    StrokeSet one;
    one.width = set.width;
    one.height = set.height;
    one.groups = {set.groups[g]};
    one.groups[0].color = {0, 0, 0};
    for (Stroke s : set.strokes)
      if (s.group == int(g)) {
        s.group = 0;
        one.strokes.push_back(s);
      }
    const std::vector<float> cov = rsvg_coverage(one, w, h, dir);
    ASSERT_EQ(cov.size(), std::size_t(w) * std::size_t(h));
    const std::set<std::uint32_t> ours(c->pixels[g].begin(), c->pixels[g].end());
    std::size_t solid = 0, bad = 0;
    for (std::uint32_t k = 0; k < cov.size(); ++k) {
      const bool in = ours.count(k) == 1;
      solid += cov[k] >= 0.75f;
      if ((cov[k] >= 0.75f && !in) || (cov[k] < 0.25f && in)) {
        if (++bad <= 10)
          ADD_FAILURE() << "group " << g << " pixel " << k / std::uint32_t(w) << "," << k % std::uint32_t(w)
                        << ": rsvg coverage " << cov[k] << ", ours " << in;
      }
    }
    EXPECT_EQ(bad, 0u) << "group " << g;
    EXPECT_GT(solid, 50u) << "group " << g;  // the comparison is not vacuous
  }
}

const std::string kDrawing = doc(
    "width='160' height='120' viewBox='-10 -5 160 120'",
    "<g dcv:constraint='reflectance' stroke='black' fill='none' style='stroke-linecap:round'\n"
    "   stroke-linejoin='round'>\n"
    "  <path d='M 0 10 C 30 -10 60 60 100 20 S 130 80 140 100' stroke-width='6'/>\n"
    "  <path d='M 5 100 Q 40 60 70 105' stroke-width='2.5'/>\n"
    "  <polyline points='110,5 130,25 115,40' stroke-width='4'/>\n"
    "  <path d='M 20 60 L 20 60' stroke-width='9'/>\n"
    "</g>\n"
    "<g dcv:constraint='fixed' stroke='#ffffff' fill='black' transform='translate(3 4) rotate(10)'\n"
    "   stroke-linecap='round' stroke-linejoin='round'>\n"
    "  <circle cx='60' cy='70' r='14' stroke-width='3'/>\n"
    "  <rect x='90' y='50' width='30' height='20' rx='6' stroke-width='1.5'/>\n"
    "  <path d='M 10 20 h 30 v 25 h -30 Z M 18 28 h 14 v 9 h -14 Z' fill-rule='evenodd' stroke-width='1'/>\n"
    "</g>");

TEST(StrokesCoverage, MatchesRsvgConvert) {
  if (!testing::have_program("rsvg-convert")) GTEST_SKIP() << "rsvg-convert not installed";
  StrokeSet s = read(kDrawing);
  ASSERT_EQ(s.groups.size(), 2u);
  expect_like_rsvg(s, 160, 120);
}

TEST(StrokesCoverage, MatchesRsvgConvertOnAScaledCanvas) {
  if (!testing::have_program("rsvg-convert")) GTEST_SKIP() << "rsvg-convert not installed";
  StrokeSet s = read(kDrawing);
  expect_like_rsvg(s, 400, 300);  // scale 2.5
}

TEST(StrokesCoverage, ReaderMatchesRsvgConvertOnTheOriginalFile) {
  // The hand-written file itself (viewBox origin, transforms, shapes, arcs
  // as rsvg reads them), all strokes black and round (the brush's shape):
  // rsvg draws the union of both groups.
  if (!testing::have_program("rsvg-convert")) GTEST_SKIP() << "rsvg-convert not installed";
  std::string file = kDrawing;
  file.replace(file.find("stroke='#ffffff'"), 16, "stroke='#000000'");
  const fs::path dir = testing::temp_dir();
  testing::write_text(dir / "o.svg", file);
  std::string log;
  ASSERT_EQ(testing::run_command("rsvg-convert -b white -o " + testing::quote((dir / "o.png").string()) + " " +
                                     testing::quote((dir / "o.svg").string()),
                                 &log),
            0)
      << log;
  auto in = OIIO::ImageInput::open((dir / "o.png").string());
  ASSERT_TRUE(in);
  ASSERT_EQ(in->spec().width, 160);
  const int nch = in->spec().nchannels;
  std::vector<float> px(160 * 120 * std::size_t(nch));
  in->read_image(0, 0, 0, nch, OIIO::TypeDesc::FLOAT, px.data());
  StrokeSet s = read(file);
  auto c = cover_strokes(s, 160, 120);
  ASSERT_TRUE(c.ok());
  std::set<std::uint32_t> ours;
  for (const auto& g : c->pixels) ours.insert(g.begin(), g.end());
  std::size_t bad = 0;
  for (std::uint32_t k = 0; k < 160 * 120; ++k) {
    const float cov = 1 - px[k * std::size_t(nch)];
    if ((cov >= 0.75f && !ours.count(k)) || (cov < 0.25f && ours.count(k)))
      if (++bad <= 10) ADD_FAILURE() << "pixel " << k / 160 << "," << k % 160 << ": rsvg coverage " << cov;
  }
  EXPECT_EQ(bad, 0u);
  EXPECT_GT(ours.size(), 2000u);
}

}  // namespace
}  // namespace dcurves
