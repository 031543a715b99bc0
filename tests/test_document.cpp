// SPDX-License-Identifier: GPL-3.0-or-later
// Document invariants (validate) and stop interpolation semantics.
#include <dcurves/format/document.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace dcurves;

namespace {

Curve line_curve(std::string id = "a") {
  Curve c;
  c.id = std::move(id);
  c.points = {{0, 0}, {1, 0}, {2, 0}, {3, 0}};
  c.left = {{0, Rgb(1, 0, 0)}};
  c.right = {{0, Rgb(0, 0, 1)}};
  return c;
}

Document one_curve_doc() {
  Document d;
  d.canvas = {100, 50};
  d.curves.push_back(line_curve());
  return d;
}

std::string first_error(const Document& d, const Limits& l = {}) {
  Status st = validate(d, l);
  return st ? std::string() : st.error().message;
}

}  // namespace

TEST(Interpolation, LinearBetweenStops) {
  Curve c = line_curve();
  c.left = {{0.2, Rgb(0, 0, 0)}, {0.6, Rgb(1, 0.5, 0)}};
  EXPECT_NEAR(c.left_color(0.4).r, 0.5, 1e-12);
  EXPECT_NEAR(c.left_color(0.4).g, 0.25, 1e-12);
}

TEST(Interpolation, ConstantBeyondEnds) {
  Curve c = line_curve();
  c.right = {{0.2, Rgb(0.1, 0.2, 0.3)}, {0.6, Rgb(0.9, 0.8, 0.7)}};
  EXPECT_EQ(c.right_color(0.0), Rgb(0.1, 0.2, 0.3));
  EXPECT_EQ(c.right_color(1.0), Rgb(0.9, 0.8, 0.7));
}

TEST(Interpolation, EqualPositionsMakeAStepLaterWins) {
  Curve c = line_curve();
  c.left = {{0, Rgb(0)}, {0.5, Rgb(0.2)}, {0.5, Rgb(0.8)}, {1, Rgb(1)}};
  EXPECT_NEAR(c.left_color(0.25).r, 0.1, 1e-12);
  EXPECT_NEAR(c.left_color(0.5).r, 0.8, 1e-12);
  EXPECT_NEAR(c.left_color(0.75).r, 0.9, 1e-12);
}

TEST(Interpolation, BlurDefaultsToZeroAndInterpolates) {
  Curve c = line_curve();
  EXPECT_EQ(c.blur_sigma(0.3), 0.0);
  c.blur = {{0, 0}, {1, 10}};
  EXPECT_NEAR(c.blur_sigma(0.3), 3.0, 1e-12);
}

TEST(Canvas, PixelSizeRoundsUp) {
  Canvas c{100.25, 50};
  EXPECT_EQ(c.pixel_width(), 101);
  EXPECT_EQ(c.pixel_height(), 50);
}

TEST(Validate, AcceptsAMinimalDocument) { EXPECT_EQ(first_error(one_curve_doc()), ""); }

TEST(Validate, RejectsBadCanvas) {
  Document d = one_curve_doc();
  d.canvas.width = 0;
  EXPECT_NE(first_error(d).find("canvas"), std::string::npos);
  d.canvas.width = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(first_error(d).find("canvas"), std::string::npos);
}

TEST(Validate, EnforcesCanvasLimit) {
  Document d = one_curve_doc();
  d.canvas = {70000, 10};
  Status st = validate(d);
  ASSERT_FALSE(st);
  EXPECT_EQ(st.error().code, ErrorCode::Limit);
}

TEST(Validate, EnforcesCurveLimit) {
  Document d = one_curve_doc();
  d.curves.push_back(line_curve("b"));
  Limits l;
  l.max_curves = 1;
  Status st = validate(d, l);
  ASSERT_FALSE(st);
  EXPECT_EQ(st.error().code, ErrorCode::Limit);
}

TEST(Validate, EnforcesStopLimit) {
  Document d = one_curve_doc();
  d.curves[0].left = {{0, Rgb(0)}, {0.5, Rgb(0)}, {1, Rgb(0)}};
  Limits l;
  l.max_stops_per_curve = 2;
  Status st = validate(d, l);
  ASSERT_FALSE(st);
  EXPECT_EQ(st.error().code, ErrorCode::Limit);
}

TEST(Validate, RejectsDuplicateIds) {
  Document d = one_curve_doc();
  d.curves.push_back(line_curve("a"));
  EXPECT_NE(first_error(d).find("duplicate id 'a'"), std::string::npos);
}

TEST(Validate, RejectsPointCountNot3nPlus1) {
  Document d = one_curve_doc();
  d.curves[0].points.push_back({4, 0});
  EXPECT_NE(first_error(d).find("3n+1"), std::string::npos);
}

TEST(Validate, RejectsNonFinitePoints) {
  Document d = one_curve_doc();
  d.curves[0].points[1].x = std::numeric_limits<double>::infinity();
  EXPECT_NE(first_error(d).find("finite"), std::string::npos);
}

TEST(Validate, EnforcesCoordinateLimit) {
  Document d = one_curve_doc();
  d.curves[0].points[2].y = -2e7;
  Status st = validate(d);
  ASSERT_FALSE(st);
  EXPECT_EQ(st.error().code, ErrorCode::Limit);
}

TEST(Validate, RejectsOpenClosedCurve) {
  Document d = one_curve_doc();
  d.curves[0].closed = true;
  EXPECT_NE(first_error(d).find("closed"), std::string::npos);
}

TEST(Validate, RejectsMissingSide) {
  Document d = one_curve_doc();
  d.curves[0].right.clear();
  EXPECT_NE(first_error(d).find("right colour stop"), std::string::npos);
}

TEST(Validate, RejectsUnsortedAndOutOfRangeStops) {
  Document d = one_curve_doc();
  d.curves[0].left = {{0.6, Rgb(0)}, {0.4, Rgb(0)}};
  EXPECT_NE(first_error(d).find("not sorted"), std::string::npos);
  d.curves[0].left = {{1.5, Rgb(0)}};
  EXPECT_NE(first_error(d).find("outside [0,1]"), std::string::npos);
}

TEST(Validate, RejectsColourOutOfRangeAndNaN) {
  Document d = one_curve_doc();
  d.curves[0].left[0].color.g = 1.5;
  EXPECT_NE(first_error(d).find("colour component"), std::string::npos);
  d.curves[0].left[0].color.g = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(first_error(d).find("colour component"), std::string::npos);
}

TEST(Validate, RejectsNegativeBlurAndLifetime) {
  Document d = one_curve_doc();
  d.curves[0].blur = {{0, -1}};
  EXPECT_NE(first_error(d).find("blur"), std::string::npos);
  d.curves[0].blur.clear();
  d.curves[0].lifetime = -2;
  EXPECT_NE(first_error(d).find("lifetime"), std::string::npos);
}

TEST(NormalizeStops, SortsStablyAndClamps) {
  Curve c = line_curve();
  c.left = {{0.7, Rgb(0.7)}, {-0.2, Rgb(0.1)}, {0.7, Rgb(0.8)}, {1.3, Rgb(1)}};
  normalize_stops(c);
  ASSERT_EQ(c.left.size(), 4u);
  EXPECT_EQ(c.left[0].pos, 0.0);
  EXPECT_EQ(c.left[1].color, Rgb(0.7));  // stable: file order kept at equal positions
  EXPECT_EQ(c.left[2].color, Rgb(0.8));
  EXPECT_EQ(c.left[3].pos, 1.0);
}
