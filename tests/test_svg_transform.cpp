// SPDX-License-Identifier: GPL-3.0-or-later
// The transform-list grammar (format/svg_transform.h) and how the reader
// composes transforms: nested groups, viewBox + preserveAspectRatio,
// mirrors (sides swap) and blur scaling.
#include "svg_transform.h"

#include <dcurves/format/svg.h>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace dcurves::detail {
namespace {

Affine parse(std::string_view s) {
  auto r = parse_transform(s);
  EXPECT_TRUE(r.ok()) << s << ": " << (r.ok() ? "" : r.error().message);
  return r.ok() ? *r : Affine{};
}

void expect_affine(const Affine& m, const Affine& want, double tol = 1e-12) {
  EXPECT_NEAR(m.a, want.a, tol);
  EXPECT_NEAR(m.b, want.b, tol);
  EXPECT_NEAR(m.c, want.c, tol);
  EXPECT_NEAR(m.d, want.d, tol);
  EXPECT_NEAR(m.e, want.e, tol);
  EXPECT_NEAR(m.f, want.f, tol);
}

TEST(SvgTransform, EmptyIsIdentity) {
  EXPECT_EQ(parse(""), Affine{});
  EXPECT_EQ(parse("  \n "), Affine{});
}

TEST(SvgTransform, Matrix) {
  EXPECT_EQ(parse("matrix(1 2 3 4 5 6)"), (Affine{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(parse("matrix( 1,2, 3 ,4,5,6 )"), (Affine{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(parse("matrix(1 2 3 4 5 6)").apply({1, 1}), Vec2(1 + 3 + 5, 2 + 4 + 6));
}

TEST(SvgTransform, Translate) {
  EXPECT_EQ(parse("translate(3 4)").apply({1, 1}), Vec2(4, 5));
  EXPECT_EQ(parse("translate(3)").apply({1, 1}), Vec2(4, 1));
}

TEST(SvgTransform, Scale) {
  EXPECT_EQ(parse("scale(2 3)").apply({1, 1}), Vec2(2, 3));
  EXPECT_EQ(parse("scale(2)").apply({1, 1}), Vec2(2, 2));
}

TEST(SvgTransform, Rotate) {
  // rotate(90) maps x to y on the y-down canvas (clockwise on screen), exactly.
  EXPECT_EQ(parse("rotate(90)").apply({1, 0}), Vec2(0, 1));
  EXPECT_EQ(parse("rotate(-270)").apply({1, 0}), Vec2(0, 1));
  EXPECT_EQ(parse("rotate(180)").apply({1, 2}), Vec2(-1, -2));
  Vec2 p = parse("rotate(30)").apply({1, 0});
  EXPECT_NEAR(p.x, std::cos(std::numbers::pi / 6), 1e-15);
  EXPECT_NEAR(p.y, 0.5, 1e-15);
  // Around a centre: the centre is fixed.
  EXPECT_EQ(parse("rotate(90 10 10)").apply({10, 10}), Vec2(10, 10));
  EXPECT_EQ(parse("rotate(90, 10, 10)").apply({11, 10}), Vec2(10, 11));
}

TEST(SvgTransform, Skew) {
  Vec2 x = parse("skewX(45)").apply({0, 2});
  EXPECT_NEAR(x.x, 2, 1e-12);
  EXPECT_NEAR(x.y, 2, 1e-12);
  Vec2 y = parse("skewY(45)").apply({2, 0});
  EXPECT_NEAR(y.x, 2, 1e-12);
  EXPECT_NEAR(y.y, 2, 1e-12);
}

TEST(SvgTransform, ListAppliesRightmostFirst) {
  // translate then scale: p -> translate(scale(p)).
  EXPECT_EQ(parse("translate(10 0) scale(2)").apply({1, 1}), Vec2(12, 2));
  EXPECT_EQ(parse("scale(2),translate(10 0)").apply({1, 1}), Vec2(22, 2));
  EXPECT_EQ(parse("scale(2)translate(10 0)").apply({1, 1}), Vec2(22, 2));
  expect_affine(parse("translate(1 2) rotate(90) scale(3)"),
                Affine::translate(1, 2) * Affine::rotate(90) * Affine::scale(3, 3));
}

TEST(SvgTransform, Errors) {
  struct Case {
    const char* s;
    const char* message;
  } cases[] = {
      {"scale", "transform: expected '(' at character 5"},
      {"scale(", "transform: expected a number at character 6"},
      {"scale(1", "transform: expected ')' at character 7"},
      {"scale()", "transform: wrong number of arguments to scale at character 6"},
      {"rotate(1 2)", "transform: wrong number of arguments to rotate at character 10"},
      {"matrix(1 2 3 4 5)", "transform: wrong number of arguments to matrix at character 16"},
      {"translate(1 2 3)", "transform: too many arguments to translate at character 14"},
      {"skewX(1,)", "transform: expected a number at character 8"},
      {"spin(3)", "transform: expected matrix, translate, scale, rotate, skewX or skewY at character 0"},
      {"scale(2),", "transform: expected a transform after ',' at character 9"},
      {"scale(1e999)", "transform: expected a number at character 6"},
  };
  for (const Case& c : cases) {
    auto r = parse_transform(c.s);
    ASSERT_FALSE(r.ok()) << c.s;
    EXPECT_EQ(r.error().code, ErrorCode::Parse) << c.s;
    EXPECT_EQ(r.error().message, c.message) << c.s;
  }
}

// --- The reader's composition of transforms -------------------------------

std::string svg(const std::string& root_attrs, const std::string& body) {
  return "<svg xmlns='http://www.w3.org/2000/svg' xmlns:dcv='urn:dcurves:diffusion-curves' " +
         root_attrs + ">" + body + "</svg>";
}

const char* kCurve = "dcv:left='0 #ff0000' dcv:right='0 #0000ff'";

Document read(const std::string& text) {
  auto r = read_svg(text);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().to_string());
  return r.ok() ? *r : Document{};
}

Vec2 first_point(const std::string& root_attrs, const std::string& body) {
  Document d = read(svg(root_attrs, body));
  return d.curves.empty() ? Vec2(NAN, NAN) : d.curves[0].points[0];
}

std::string path_at(double x, double y, const std::string& extra = "") {
  return "<path d='M " + std::to_string(x) + " " + std::to_string(y) + " l 1 0' " + kCurve + " " +
         extra + "/>";
}

TEST(SvgReaderTransform, PathTransform) {
  EXPECT_EQ(first_point("width='100' height='100'", path_at(1, 2, "transform='translate(10 20)'")),
            Vec2(11, 22));
}

TEST(SvgReaderTransform, NestedGroupsComposeAncestorFirst) {
  // outer scale(2) applied last: ((1,2) + (10,20)) * 2.
  std::string body = "<g transform='scale(2)'><g transform='translate(10 20)'>" + path_at(1, 2) +
                     "</g></g>";
  EXPECT_EQ(first_point("width='100' height='100'", body), Vec2(22, 44));
  std::string swapped = "<g transform='translate(10 20)'><g transform='scale(2)'>" + path_at(1, 2) +
                        "</g></g>";
  EXPECT_EQ(first_point("width='100' height='100'", swapped), Vec2(12, 24));
  std::string with_a = "<a transform='translate(1 1)'><switch transform='scale(3)'>" +
                       path_at(1, 2, "transform='translate(1 0)'") + "</switch></a>";
  EXPECT_EQ(first_point("width='100' height='100'", with_a), Vec2(7, 7));
}

TEST(SvgReaderTransform, ViewBoxScalesToCanvas) {
  Document d = read(svg("width='200' height='100' viewBox='0 0 100 50'", path_at(10, 20)));
  EXPECT_EQ(d.canvas.width, 200);
  EXPECT_EQ(d.canvas.height, 100);
  EXPECT_EQ(d.curves[0].points[0], Vec2(20, 40));
  EXPECT_EQ(d.curves[0].points[3], Vec2(22, 40));
}

TEST(SvgReaderTransform, ViewBoxOffsetIsSubtracted) {
  EXPECT_EQ(first_point("width='100' height='100' viewBox='10 20 100 100'", path_at(10, 20)),
            Vec2(0, 0));
}

TEST(SvgReaderTransform, SizeDefaultsToViewBox) {
  Document d = read(svg("viewBox='5 5 300 200'", path_at(5, 5)));
  EXPECT_EQ(d.canvas.width, 300);
  EXPECT_EQ(d.canvas.height, 200);
  EXPECT_EQ(d.curves[0].points[0], Vec2(0, 0));
}

TEST(SvgReaderTransform, PreserveAspectRatioVariants) {
  // viewBox 100x50 into a 200x200 viewport: meet scales by 2 (100 px spare in
  // y), slice by 4 (-200 px spare in x), none by (2, 4).
  const std::string vb = "width='200' height='200' viewBox='0 0 100 50' ";
  struct Case {
    const char* par;
    Vec2 origin;  // where (0,0) lands
    Vec2 unit;    // where (1,1) lands
  } cases[] = {
      {"", {0, 50}, {2, 52}},  // default xMidYMid meet
      {"preserveAspectRatio='xMidYMid meet'", {0, 50}, {2, 52}},
      {"preserveAspectRatio='xMinYMin'", {0, 0}, {2, 2}},
      {"preserveAspectRatio='xMaxYMax meet'", {0, 100}, {2, 102}},
      {"preserveAspectRatio='xMidYMid slice'", {-100, 0}, {-96, 4}},
      {"preserveAspectRatio='xMinYMax slice'", {0, 0}, {4, 4}},
      {"preserveAspectRatio='xMaxYMin slice'", {-200, 0}, {-196, 4}},
      {"preserveAspectRatio='none'", {0, 0}, {2, 4}},
      {"preserveAspectRatio='defer xMinYMid'", {0, 50}, {2, 52}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.par);
    Document d = read(svg(vb + c.par, "<path d='M 0 0 L 1 1' " + std::string(kCurve) + "/>"));
    ASSERT_EQ(d.curves.size(), 1u);
    EXPECT_EQ(d.curves[0].points[0], c.origin);
    EXPECT_EQ(d.curves[0].points[3], c.unit);
  }
}

TEST(SvgReaderTransform, BadPreserveAspectRatio) {
  auto r = read_svg(svg("width='2' height='2' viewBox='0 0 1 1' preserveAspectRatio='xMidYMed'",
                        ""));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Parse);
  EXPECT_NE(r.error().message.find("preserveAspectRatio"), std::string::npos);
}

TEST(SvgReaderTransform, MirrorSwapsSides) {
  Document d = read(svg("width='100' height='100'",
                        "<g transform='scale(-1 1)'>" + path_at(-10, 10) + "</g>" + path_at(10, 10)));
  ASSERT_EQ(d.curves.size(), 2u);
  EXPECT_EQ(d.curves[0].left[0].color, Rgb(0, 0, 1));
  EXPECT_EQ(d.curves[0].right[0].color, Rgb(1, 0, 0));
  EXPECT_EQ(d.curves[1].left[0].color, Rgb(1, 0, 0));
  // Two mirrors make a rotation: no swap.
  Document r = read(svg("width='100' height='100'",
                        "<g transform='scale(-1 1)'>" + path_at(-10, -10, "transform='scale(1 -1)'") +
                            "</g>"));
  EXPECT_EQ(r.curves[0].left[0].color, Rgb(1, 0, 0));
}

TEST(SvgReaderTransform, BlurScalesWithSqrtDeterminant) {
  Document d = read(svg("width='400' height='400' viewBox='0 0 100 100'",
                        "<g transform='scale(2 8)'>" + path_at(1, 1, "dcv:blur='0 1;1 3' dcv:lifetime='5'") +
                            "</g>"));
  ASSERT_EQ(d.curves.size(), 1u);
  // Total scale (8, 32): sqrt(256) = 16.
  EXPECT_DOUBLE_EQ(d.curves[0].blur[0].sigma, 16);
  EXPECT_DOUBLE_EQ(d.curves[0].blur[1].sigma, 48);
  // The lifetime is a scale-space count, not a length: unchanged.
  EXPECT_EQ(d.curves[0].lifetime, 5.0);
}

TEST(SvgReaderTransform, SingularTransformIsInvalid) {
  auto r = read_svg(svg("width='100' height='100'",
                        "\n<path d='M 0 0 L 1 1' transform='scale(0 1)' " + std::string(kCurve) + "/>"));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Invalid);
  EXPECT_EQ(r.error().line, 2);
  EXPECT_EQ(r.error().column, 1);
  EXPECT_NE(r.error().message.find("singular"), std::string::npos);
}

TEST(SvgReaderTransform, BadTransformNamesTheAttribute) {
  auto r = read_svg(svg("width='100' height='100'", "<g transform='scale(1'>" + path_at(0, 0) + "</g>"));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Parse);
  EXPECT_EQ(r.error().message, "attribute transform: transform: expected ')' at character 7");
}

}  // namespace
}  // namespace dcurves::detail
