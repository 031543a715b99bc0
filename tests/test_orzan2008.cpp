// SPDX-License-Identifier: GPL-3.0-or-later
// The 2008 <curve_set> importer and exporter: the format's quirks on small
// synthetic files, every error path, and the five real peer files (read from
// testing::peer_samples_dir(), skipped when absent).
#include <dcurves/format/geometry.h>
#include <dcurves/format/orzan2008.h>

#include "testing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>

namespace dcurves {
namespace {

// ---------------------------------------------------------------- helpers

// A horizontal line on canvas row 10: segment 0 spans columns 0..10, segment 1
// columns 10..40, so globalID 10 is arc-length fraction 0.25.
const char* kTwoSegments =
    "   <control_point x=\"10\" y=\"0\" />\n"
    "   <control_point x=\"10\" y=\"3.3333333333333335\" />\n"
    "   <control_point x=\"10\" y=\"6.666666666666667\" />\n"
    "   <control_point x=\"10\" y=\"10\" />\n"
    "   <control_point x=\"10\" y=\"20\" />\n"
    "   <control_point x=\"10\" y=\"30\" />\n"
    "   <control_point x=\"10\" y=\"40\" />\n";
const char* kLeft = "   <left_color R=\"10\" G=\"20\" B=\"30\" globalID=\"0\" />\n";
const char* kRight = "   <right_color R=\"200\" G=\"100\" B=\"50\" globalID=\"0\" />\n";

std::string curve_xml(const std::string& points = kTwoSegments, const std::string& left = kLeft,
                      const std::string& right = kRight, const std::string& blur = "",
                      const std::string& attrs = " lifetime=\"13\"") {
  return " <curve nb_control_points=\"7\" nb_left_colors=\"1\" nb_right_colors=\"1\""
         " nb_blur_points=\"0\"" +
         attrs + " >\n  <control_points_set>\n" + points + "  </control_points_set>\n" +
         "  <left_colors_set>\n" + left + "  </left_colors_set>\n  <right_colors_set>\n" + right +
         "  </right_colors_set>\n  <blur_points_set>\n" + blur +
         "  </blur_points_set>\n </curve>\n";
}

std::string file_xml(const std::string& curves, const std::string& size =
                                                    "image_width=\"100\" image_height=\"50\"") {
  return "<!DOCTYPE CurveSetXML>\n<curve_set " + size + " nb_curves=\"1\" >\n" + curves +
         "</curve_set>\n";
}

Result<Document> read(const std::string& text, const Limits& limits = {}) {
  Orzan2008ReadOptions o;
  o.source_name = "mem.xml";
  o.limits = limits;
  return read_orzan2008(text, o);
}

// Declares Document `d` = read(...); the test stops when that fails.
#define READ_OK(d, ...) \
  Document d; \
  { \
    auto r_ = read(__VA_ARGS__); \
    ASSERT_TRUE(r_.ok()) << r_.error().to_string(); \
    d = std::move(*r_); \
  }

// 1-based line and column of the first occurrence of `needle` in `text`.
std::pair<int, int> where(const std::string& text, const std::string& needle) {
  std::size_t at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << needle;
  int line = 1, col = 1;
  for (std::size_t i = 0; i < at; ++i) {
    if (text[i] == '\n') ++line, col = 1;
    else ++col;
  }
  return {line, col};
}

// Expects an error with `code` located at the start of `needle` whose message
// contains `message`.
void expect_error(const std::string& text, ErrorCode code, const std::string& needle,
                  const std::string& message, const Limits& limits = {}) {
  auto r = read(text, limits);
  ASSERT_FALSE(r.ok());
  const Error& e = r.error();
  EXPECT_EQ(e.code, code) << e.to_string();
  EXPECT_EQ(e.file, "mem.xml");
  auto [line, col] = where(text, needle);
  EXPECT_EQ(e.line, line) << e.to_string();
  EXPECT_EQ(e.column, col) << e.to_string();
  EXPECT_NE(e.message.find(message), std::string::npos) << e.to_string();
}

// ---------------------------------------------------------------- mapping

TEST(Orzan2008, CanvasIsImageWidthByImageHeight) {
  READ_OK(d, file_xml(curve_xml()));
  EXPECT_EQ(d.canvas.width, 100);
  EXPECT_EQ(d.canvas.height, 50);
}

TEST(Orzan2008, XIsTheRowAndYTheColumn) {
  READ_OK(d, file_xml(curve_xml()));
  ASSERT_EQ(d.curves.size(), 1u);
  const Curve& c = d.curves[0];
  ASSERT_EQ(c.points.size(), 7u);
  EXPECT_EQ(c.points[0], Vec2(0, 10));
  EXPECT_EQ(c.points[6], Vec2(40, 10));
}

TEST(Orzan2008, AttributeBIsRedAndRIsBlue) {
  READ_OK(d, file_xml(curve_xml()));
  const Curve& c = d.curves[0];
  EXPECT_EQ(c.left[0].color, Rgb(30, 20, 10) / 255.0);
  EXPECT_EQ(c.right[0].color, Rgb(50, 100, 200) / 255.0);
}

TEST(Orzan2008, BlurLifetimeAndIds) {
  std::string blur = "   <best_scale value=\"4\" globalID=\"0\" />\n"
                     "   <best_scale value=\"2\" globalID=\"20\" />\n";
  READ_OK(d, file_xml(curve_xml(kTwoSegments, kLeft, kRight, blur) +
                                curve_xml(kTwoSegments, kLeft, kRight, "", "")));
  ASSERT_EQ(d.curves.size(), 2u);
  EXPECT_EQ(d.curves[0].id, "c0");
  EXPECT_EQ(d.curves[1].id, "c1");
  ASSERT_EQ(d.curves[0].blur.size(), 2u);
  EXPECT_EQ(d.curves[0].blur[0], (BlurStop{0, 4}));
  EXPECT_EQ(d.curves[0].blur[1], (BlurStop{1, 2}));
  EXPECT_EQ(d.curves[0].lifetime, 13.0);
  EXPECT_TRUE(d.curves[1].blur.empty());
  EXPECT_FALSE(d.curves[1].lifetime.has_value());
}

TEST(Orzan2008, GlobalIdBecomesArcLengthFraction) {
  std::string left = "   <left_color R=\"0\" G=\"0\" B=\"0\" globalID=\"10\" />\n"
                     "   <left_color R=\"0\" G=\"0\" B=\"0\" globalID=\"15\" />\n";
  READ_OK(d, file_xml(curve_xml(kTwoSegments, left)));
  const Curve& c = d.curves[0];
  EXPECT_NEAR(c.left[0].pos, 10.0 / 40, 1e-12);            // end of segment 0
  EXPECT_NEAR(c.left[1].pos, (10.0 + 15.0) / 40, 1e-12);   // middle of segment 1
}

// ---------------------------------------------------------------- quirks

std::string lefts(std::initializer_list<std::pair<int, const char*>> stops) {
  std::string s;
  for (auto [red, id] : stops)
    s += "   <left_color R=\"0\" G=\"0\" B=\"" + std::to_string(red) + "\" globalID=\"" + id +
         "\" />\n";
  return s;
}

TEST(Orzan2008, UnsortedIdsAreSorted) {
  READ_OK(d, file_xml(curve_xml(kTwoSegments, lefts({{1, "20"}, {2, "0"}, {3, "10"}}))));
  const Curve& c = d.curves[0];
  ASSERT_EQ(c.left.size(), 3u);
  EXPECT_EQ(c.left[0].color.r * 255, 2);
  EXPECT_EQ(c.left[1].color.r * 255, 3);
  EXPECT_EQ(c.left[2].color.r * 255, 1);
  EXPECT_EQ(c.left[0].pos, 0);
  EXPECT_NEAR(c.left[1].pos, 0.25, 1e-12);
  EXPECT_EQ(c.left[2].pos, 1);
}

TEST(Orzan2008, DuplicateIdsKeepFileOrderAsAStep) {
  READ_OK(d, file_xml(curve_xml(kTwoSegments, lefts({{9, "10"}, {0, "0"}, {200, "10"}}))));
  const Curve& c = d.curves[0];
  ASSERT_EQ(c.left.size(), 3u);
  EXPECT_EQ(c.left[1].color.r * 255, 9);
  EXPECT_EQ(c.left[2].color.r * 255, 200);
  EXPECT_EQ(c.left[1].pos, c.left[2].pos);
  EXPECT_NEAR(c.left_color(0.25).r * 255, 200, 1e-9);  // the later stop wins
  EXPECT_NEAR(c.left_color(0.2499).r * 255, 9 * 0.2499 / 0.25, 1e-6);
}

TEST(Orzan2008, OutOfRangeIdsAreClamped) {
  // 10 x segments = 20; 29 is not "far" above it (<= 1.5x), so it is clamped.
  READ_OK(d, file_xml(curve_xml(kTwoSegments, lefts({{1, "-5"}, {2, "10"}, {3, "29"}}))));
  const Curve& c = d.curves[0];
  EXPECT_EQ(c.left[0].pos, 0);
  EXPECT_NEAR(c.left[1].pos, 0.25, 1e-12);
  EXPECT_EQ(c.left[2].pos, 1);
}

TEST(Orzan2008, LargeScaleIdsAreNormalisedByTheLargest) {
  // The curve's largest id (blur's 1000) is > 1.5 x 20: every id is scaled by
  // 20/1000, so 500 -> 10 -> fraction 0.25.
  std::string blur = "   <best_scale value=\"1\" globalID=\"0\" />\n"
                     "   <best_scale value=\"1\" globalID=\"1000\" />\n";
  READ_OK(d, file_xml(curve_xml(kTwoSegments, lefts({{1, "0"}, {2, "500"}}), kRight, blur)));
  const Curve& c = d.curves[0];
  EXPECT_NEAR(c.left[1].pos, 0.25, 1e-12);
  EXPECT_EQ(c.blur[1].pos, 1);
}

TEST(Orzan2008, NormalisationThresholdIsOneAndAHalfTimes) {
  // Largest 30 = 1.5 x 20: not normalised (15 stays g = 1.5 -> 25/40).
  READ_OK(at, file_xml(curve_xml(kTwoSegments, lefts({{1, "15"}, {2, "30"}}))));
  EXPECT_NEAR(at.curves[0].left[0].pos, 25.0 / 40, 1e-12);
  // Largest 31: normalised (15 -> 15 x 20/31).
  READ_OK(above, file_xml(curve_xml(kTwoSegments, lefts({{1, "15"}, {2, "31"}}))));
  double g = 15.0 * 20 / 31 / 10;  // < 1: in segment 0 (10 of the 40 pixels)
  EXPECT_NEAR(above.curves[0].left[0].pos, g * 10 / 40, 1e-12);
}

TEST(Orzan2008, RepeatedFirstPointClosesTheCurve) {
  std::string pts = "   <control_point x=\"0\" y=\"0\" />\n"
                    "   <control_point x=\"0\" y=\"10\" />\n"
                    "   <control_point x=\"10\" y=\"10\" />\n"
                    "   <control_point x=\"0.0000000000001\" y=\"0\" />\n";
  READ_OK(d, file_xml(curve_xml(pts)));
  EXPECT_TRUE(d.curves[0].closed);
  EXPECT_EQ(d.curves[0].points.back(), d.curves[0].points.front());  // made exact
}

TEST(Orzan2008, DistinctEndsAreOpen) {
  std::string pts = "   <control_point x=\"0\" y=\"0\" />\n"
                    "   <control_point x=\"0\" y=\"10\" />\n"
                    "   <control_point x=\"10\" y=\"10\" />\n"
                    "   <control_point x=\"0.001\" y=\"0\" />\n";
  READ_OK(d, file_xml(curve_xml(pts)));
  EXPECT_FALSE(d.curves[0].closed);
  EXPECT_EQ(d.curves[0].points.back(), Vec2(0, 0.001));
}

TEST(Orzan2008, CountAttributesAreIgnored) {
  // curve_xml() claims 7 points and one stop per side; give 4 and 2.
  std::string pts = "   <control_point x=\"0\" y=\"0\" />\n"
                    "   <control_point x=\"0\" y=\"1\" />\n"
                    "   <control_point x=\"0\" y=\"2\" />\n"
                    "   <control_point x=\"0\" y=\"3\" />\n";
  READ_OK(d, file_xml(curve_xml(pts, lefts({{1, "0"}, {2, "10"}})) +
                                curve_xml()));  // nb_curves says 1
  ASSERT_EQ(d.curves.size(), 2u);
  EXPECT_EQ(d.curves[0].points.size(), 4u);
  EXPECT_EQ(d.curves[0].left.size(), 2u);
}

// ---------------------------------------------------------------- errors

TEST(Orzan2008Errors, MalformedXml) {
  std::string t = "<curve_set image_width=\"1\" image_height=\"1\">\n <curve>\n</curve_set>\n";
  auto r = read(t);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Parse);
  EXPECT_EQ(r.error().file, "mem.xml");
  EXPECT_EQ(r.error().line, 3);
}

TEST(Orzan2008Errors, WrongRootElement) {
  std::string t = "<?xml version=\"1.0\"?>\n<svg width=\"1\"/>\n";
  expect_error(t, ErrorCode::Invalid, "<svg", "expected <curve_set>");
}

TEST(Orzan2008Errors, EmptyInput) {
  auto r = read("");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Parse);
}

TEST(Orzan2008Errors, MissingImageWidth) {
  std::string t = file_xml(curve_xml(), "image_height=\"50\"");
  expect_error(t, ErrorCode::Invalid, "<curve_set", "no attribute image_width");
}

TEST(Orzan2008Errors, MalformedImageHeight) {
  std::string t = file_xml(curve_xml(), "image_width=\"100\" image_height=\"5O\"");
  expect_error(t, ErrorCode::Parse, "<curve_set", "image_height=\"5O\" is not a number");
}

TEST(Orzan2008Errors, NonPositiveCanvas) {
  std::string t = file_xml(curve_xml(), "image_width=\"0\" image_height=\"50\"");
  expect_error(t, ErrorCode::Invalid, "<curve_set", "must be positive");
}

TEST(Orzan2008Errors, CanvasOverLimit) {
  Limits lim;
  lim.max_canvas_side = 64;
  expect_error(file_xml(curve_xml()), ErrorCode::Limit, "<curve_set", "exceeds the limits", lim);
}

TEST(Orzan2008Errors, MalformedControlPoint) {
  std::string pts = kTwoSegments;
  pts.replace(pts.find("y=\"20\""), 6, "y=\"2.0.0\"");
  std::string t = file_xml(curve_xml(pts));
  expect_error(t, ErrorCode::Parse, "<control_point x=\"10\" y=\"2.0.0\"",
               "<control_point> attribute y=\"2.0.0\" is not a number");
}

TEST(Orzan2008Errors, ControlPointWithoutY) {
  std::string pts = kTwoSegments;
  pts.replace(pts.find("y=\"20\""), 6, "");
  std::string t = file_xml(curve_xml(pts));
  expect_error(t, ErrorCode::Invalid, "<control_point x=\"10\"  />", "has no attribute y");
}

TEST(Orzan2008Errors, FewerThanFourPoints) {
  std::string pts = "   <control_point x=\"0\" y=\"0\" />\n   <control_point x=\"0\" y=\"1\" />\n"
                    "   <control_point x=\"0\" y=\"2\" />\n";
  std::string t = file_xml(curve_xml() + curve_xml(pts));
  // The second <curve>.
  std::size_t second = t.find("<curve ", t.find("<curve ") + 1);
  auto r = read(t);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Invalid);
  auto [line, col] = where(t.substr(0, second) + "@", "@");
  EXPECT_EQ(r.error().line, line);
  EXPECT_EQ(r.error().column, col);
  EXPECT_NE(r.error().message.find("3 control points, needs at least 4"), std::string::npos);
}

TEST(Orzan2008Errors, PointCountNotThreeKPlusOne) {
  std::string pts = std::string(kTwoSegments).substr(0, std::string(kTwoSegments).rfind("   <"));
  expect_error(file_xml(curve_xml(pts)), ErrorCode::Invalid, "<curve ", "needs 3k+1");
}

TEST(Orzan2008Errors, NoLeftColour) {
  expect_error(file_xml(curve_xml(kTwoSegments, "")), ErrorCode::Invalid, "<curve ",
               "curve has no <left_color>");
}

TEST(Orzan2008Errors, NoRightColour) {
  expect_error(file_xml(curve_xml(kTwoSegments, kLeft, "")), ErrorCode::Invalid, "<curve ",
               "curve has no <right_color>");
}

TEST(Orzan2008Errors, ColourOutOfRange) {
  std::string left = "   <left_color R=\"0\" G=\"256\" B=\"0\" globalID=\"0\" />\n";
  std::string t = file_xml(curve_xml(kTwoSegments, left));
  expect_error(t, ErrorCode::Invalid, "<left_color ", "G is outside 0..255");
}

TEST(Orzan2008Errors, MalformedColour) {
  std::string right = "   <right_color R=\"x\" G=\"0\" B=\"0\" globalID=\"0\" />\n";
  std::string t = file_xml(curve_xml(kTwoSegments, kLeft, right));
  expect_error(t, ErrorCode::Parse, "<right_color ", "R=\"x\" is not a number");
}

TEST(Orzan2008Errors, MissingGlobalId) {
  std::string left = "   <left_color R=\"0\" G=\"0\" B=\"0\" />\n";
  std::string t = file_xml(curve_xml(kTwoSegments, left));
  expect_error(t, ErrorCode::Invalid, "<left_color ", "no attribute globalID");
}

TEST(Orzan2008Errors, NegativeBlur) {
  std::string blur = "   <best_scale value=\"-1\" globalID=\"0\" />\n";
  std::string t = file_xml(curve_xml(kTwoSegments, kLeft, kRight, blur));
  expect_error(t, ErrorCode::Invalid, "<best_scale", "value is negative");
}

TEST(Orzan2008Errors, MalformedBlurPosition) {
  std::string blur = "   <best_scale value=\"1\" globalID=\"1,5\" />\n";
  std::string t = file_xml(curve_xml(kTwoSegments, kLeft, kRight, blur));
  expect_error(t, ErrorCode::Parse, "<best_scale", "globalID=\"1,5\" is not a number");
}

TEST(Orzan2008Errors, MalformedLifetime) {
  std::string t = file_xml(curve_xml(kTwoSegments, kLeft, kRight, "", " lifetime=\"long\""));
  expect_error(t, ErrorCode::Parse, "<curve ", "lifetime=\"long\" is not a number");
}

TEST(Orzan2008Errors, NegativeLifetime) {
  std::string t = file_xml(curve_xml(kTwoSegments, kLeft, kRight, "", " lifetime=\"-2\""));
  expect_error(t, ErrorCode::Invalid, "<curve ", "lifetime is negative");
}

TEST(Orzan2008Errors, TooManyCurves) {
  Limits lim;
  lim.max_curves = 1;
  std::string t = file_xml(curve_xml() + curve_xml());
  std::size_t second = t.find("<curve ", t.find("<curve ") + 1);
  auto r = read(t, lim);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Limit);
  auto [line, col] = where(t.substr(0, second) + "@", "@");
  EXPECT_EQ(r.error().line, line);
  EXPECT_EQ(r.error().column, col);
}

TEST(Orzan2008Errors, TooManySegments) {
  Limits lim;
  lim.max_segments_per_curve = 1;
  // The fifth point would start a second segment.
  expect_error(file_xml(curve_xml()), ErrorCode::Limit, "<control_point x=\"10\" y=\"20\"",
               "more than 1 segments", lim);
}

TEST(Orzan2008Errors, TooManyStops) {
  Limits lim;
  lim.max_stops_per_curve = 1;
  std::string t = file_xml(curve_xml(kTwoSegments, lefts({{1, "0"}, {2, "10"}})));
  expect_error(t, ErrorCode::Limit, "<left_color R=\"0\" G=\"0\" B=\"2\"", "more than 1 <left_color>",
               lim);
}

// Between 4e153 (its squares still finite) and 5e153 the arc length of the
// position conversion once hung; now the point is refused before any length.
TEST(Orzan2008Errors, CoordinateBeyondTheLimitIsRefusedAtOnce) {
  testing::within(std::chrono::seconds(10), "read_orzan2008 of huge coordinates", [] {
    for (const char* x : {"5e153", "1e160", "10000000.5", "-1e300"}) {
      std::string pts = kTwoSegments;
      pts.replace(pts.find("x=\"10\" y=\"20\""), 13, "x=\"" + std::string(x) + "\" y=\"20\"");
      expect_error(file_xml(curve_xml(pts)), ErrorCode::Limit,
                   "<control_point x=\"" + std::string(x) + "\"",
                   "lies beyond the coordinate limit of 10000000 px");
    }
    // At the limit: accepted.
    std::string pts = kTwoSegments;
    pts.replace(pts.find("x=\"10\" y=\"20\""), 13, "x=\"10000000\" y=\"20\"");
    EXPECT_TRUE(read(file_xml(curve_xml(pts))).ok());
  });
}

TEST(Orzan2008Errors, BlurBeyondTheLimit) {
  std::string blur = "   <best_scale value=\"1e24\" globalID=\"0\" />\n";
  auto r = read(file_xml(curve_xml(kTwoSegments, kLeft, kRight, blur)));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Limit) << r.error().to_string();
  EXPECT_NE(r.error().message.find("blur 1e+24 px exceeds the limit of 10000000 px"), std::string::npos)
      << r.error().message;
}

TEST(Orzan2008Errors, InputOverByteLimit) {
  Limits lim;
  lim.max_file_bytes = 100;
  auto r = read(file_xml(curve_xml()), lim);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Limit);
}

TEST(Orzan2008Errors, MissingFile) {
  auto r = read_orzan2008_file("/nonexistent/dir/x.xml");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Io);
  EXPECT_EQ(r.error().file, "/nonexistent/dir/x.xml");
}

// ---------------------------------------------------------------- writer

void expect_same(const Document& a, const Document& b, double pos_tol) {
  EXPECT_EQ(a.canvas, b.canvas);
  ASSERT_EQ(a.curves.size(), b.curves.size());
  for (std::size_t i = 0; i < a.curves.size(); ++i) {
    const Curve& p = a.curves[i];
    const Curve& q = b.curves[i];
    SCOPED_TRACE("curve " + std::to_string(i));
    EXPECT_EQ(p.id, q.id);
    EXPECT_EQ(p.closed, q.closed);
    ASSERT_EQ(p.points.size(), q.points.size());
    for (std::size_t k = 0; k < p.points.size(); ++k) {
      EXPECT_NEAR(p.points[k].x, q.points[k].x, 1e-9);
      EXPECT_NEAR(p.points[k].y, q.points[k].y, 1e-9);
    }
    for (auto side : {&Curve::left, &Curve::right}) {
      ASSERT_EQ((p.*side).size(), (q.*side).size());
      for (std::size_t k = 0; k < (p.*side).size(); ++k) {
        EXPECT_NEAR((p.*side)[k].pos, (q.*side)[k].pos, pos_tol);
        for (int c = 0; c < 3; ++c)
          EXPECT_NEAR((p.*side)[k].color[c], (q.*side)[k].color[c], 1.0 / 255);
      }
    }
    ASSERT_EQ(p.blur.size(), q.blur.size());
    for (std::size_t k = 0; k < p.blur.size(); ++k) {
      EXPECT_NEAR(p.blur[k].pos, q.blur[k].pos, pos_tol);
      EXPECT_NEAR(p.blur[k].sigma, q.blur[k].sigma, 1e-6);
    }
    EXPECT_EQ(p.lifetime, q.lifetime);
  }
}

TEST(Orzan2008Writer, SwapsAxesAndChannelsBack) {
  READ_OK(d, file_xml(curve_xml()));
  std::string w = write_orzan2008(d);
  EXPECT_NE(w.find("image_width=\"100\" image_height=\"50\" nb_curves=\"1\""), std::string::npos);
  EXPECT_NE(w.find("<control_point x=\"10\" y=\"40\" />"), std::string::npos) << w;
  EXPECT_NE(w.find("<left_color R=\"10\" G=\"20\" B=\"30\" globalID=\"0\" />"), std::string::npos)
      << w;
  EXPECT_NE(w.find("nb_control_points=\"7\" nb_left_colors=\"1\" nb_right_colors=\"1\" "
                   "nb_blur_points=\"0\" lifetime=\"13\""),
            std::string::npos)
      << w;
}

TEST(Orzan2008Writer, FractionsBecomeGlobalIds) {
  READ_OK(d, file_xml(curve_xml()));
  d.curves[0].left = {{0.25, Rgb(0)}, {0.625, Rgb(1)}};  // g = 1 and g = 1.5
  d.curves[0].blur = {{1.0, 3.5}};
  std::string w = write_orzan2008(d);
  EXPECT_NE(w.find("globalID=\"10\""), std::string::npos) << w;
  EXPECT_NE(w.find("globalID=\"15\""), std::string::npos) << w;
  EXPECT_NE(w.find("<best_scale value=\"3.5\" globalID=\"20\" />"), std::string::npos) << w;
}

TEST(Orzan2008Writer, RoundTrips) {
  READ_OK(d, file_xml(curve_xml() + curve_xml(kTwoSegments, kLeft, kRight, "", "")));
  d.curves[0].left = {{0, Rgb(0.2, 0.4, 0.6)}, {0.3, Rgb(1, 0, 0)}, {0.3, Rgb(0, 1, 0)}};
  d.curves[0].blur = {{0, 1}, {0.7, 2.25}};
  d.canvas = {640.5, 480};
  READ_OK(back, write_orzan2008(d));
  expect_same(d, back, 1e-6);
  EXPECT_FALSE(back.curves[1].lifetime.has_value());  // an absent lifetime stays absent
  EXPECT_TRUE(back.curves[1].blur.empty());
}

TEST(Orzan2008Writer, FileIsWrittenAtomically) {
  READ_OK(d, file_xml(curve_xml()));
  auto path = (testing::temp_dir() / "out.xml").string();
  ASSERT_TRUE(write_orzan2008_file(d, path).ok());
  auto back = read_orzan2008_file(path);
  ASSERT_TRUE(back.ok()) << back.error().to_string();
  expect_same(d, *back, 1e-6);
  auto bad = write_orzan2008_file(d, "/nonexistent/dir/out.xml");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().code, ErrorCode::Io);
}

// ---------------------------------------------------------------- peer files

#define PEER_DIR_OR_SKIP(dir) \
  const testing::fs::path dir = testing::peer_samples_dir(); \
  if (dir.empty()) \
    GTEST_SKIP() << "peer samples absent (../shared/peer-samples/orzan2008 or " \
                    "$DCURVES_PEER_SAMPLES): real 2008 files not tested"

// Declares Document `d` read from peer file `name`; the test stops when that fails.
#define LOAD_PEER(d, dir, name) \
  Document d; \
  { \
    auto r_ = read_orzan2008_file(((dir) / (name)).string()); \
    ASSERT_TRUE(r_.ok()) << r_.error().to_string(); \
    d = std::move(*r_); \
  }

struct PeerFile {
  const char* name;
  double width, height;
  std::size_t curves, closed;
};
// Canvas and curve counts from the README table; closed counts from the
// files (curves whose last control point repeats the first).
constexpr PeerFile kPeers[] = {{"zephyr.xml", 512, 512, 87, 10},
                               {"lady_bug.xml", 512, 512, 71, 5},
                               {"poivron.xml", 512, 512, 38, 4},
                               {"face.xml", 512, 512, 33, 14},
                               {"fish.xml", 695, 462, 1220, 7}};

TEST(Orzan2008Peer, LoadWithTheirCanvasAndCurveCounts) {
  PEER_DIR_OR_SKIP(dir);
  for (const PeerFile& f : kPeers) {
    SCOPED_TRACE(f.name);
    LOAD_PEER(d, dir, f.name);
    EXPECT_EQ(d.canvas, (Canvas{f.width, f.height}));
    EXPECT_EQ(d.curves.size(), f.curves);
    std::size_t closed = 0;
    for (const Curve& c : d.curves) closed += c.closed;
    EXPECT_EQ(closed, f.closed);
    ASSERT_FALSE(d.curves.empty());
    EXPECT_EQ(d.curves.back().id, "c" + std::to_string(f.curves - 1));
  }
}

TEST(Orzan2008Peer, ControlPointsLieOnTheCanvas) {
  // face.xml and zephyr.xml are hand drawn past the canvas edge (face: 20 of
  // 33 curves reach beyond +10%), so only the other three are checked. fish's
  // columns reach 693 > 1.1 x 462: the width is image_width.
  PEER_DIR_OR_SKIP(dir);
  for (const char* name : {"lady_bug.xml", "poivron.xml", "fish.xml"}) {
    SCOPED_TRACE(name);
    LOAD_PEER(d, dir, name);
    double mx = 0.1 * d.canvas.width, my = 0.1 * d.canvas.height, max_x = 0;
    for (const Curve& c : d.curves)
      for (const Vec2& p : c.points) {
        EXPECT_GE(p.x, -mx);
        EXPECT_LE(p.x, d.canvas.width + mx);
        EXPECT_GE(p.y, -my);
        EXPECT_LE(p.y, d.canvas.height + my);
        max_x = std::max(max_x, p.x);
      }
    if (std::string(name) == "fish.xml") {
      EXPECT_GT(max_x, 1.1 * d.canvas.height);
    }
  }
}

// Signed area of a closed curve in canvas coordinates (y down), from a dense
// polygon. For a walker on the y-down canvas, area > 0 is a clockwise loop,
// whose interior lies on the right: the square (0,0) (1,0) (1,1) (0,1) has
// area +1 and its first edge's left normal (ty, -tx) = (0, -1) points out.
double signed_area(const Curve& c) {
  double a = 0;
  Vec2 prev = c.points.front();
  for (std::size_t s = 0; s < c.segment_count(); ++s)
    for (int k = 1; k <= 64; ++k) {
      Vec2 p = bezier_point(c.segment(s), k / 64.0);
      a += prev.x * p.y - p.x * prev.y;
      prev = p;
    }
  return 0.5 * a;
}

Vec2 centroid(const Curve& c) {
  Vec2 sum(0);
  for (const Vec2& p : c.points) sum += p;
  return sum / static_cast<double>(c.points.size());
}

// Mean colour of one side's stops.
Rgb mean(const std::vector<ColorStop>& stops) {
  Rgb s(0);
  for (const ColorStop& st : stops) s += st.color;
  return s / static_cast<double>(stops.size());
}
Rgb inside(const Curve& c) { return mean(signed_area(c) > 0 ? c.right : c.left); }
Rgb outside(const Curve& c) { return mean(signed_area(c) > 0 ? c.left : c.right); }
double luma(const Rgb& c) { return (c.r + c.g + c.b) / 3; }

// The face's pupils: small closed curves, black inside, blue iris outside.
std::vector<const Curve*> pupils(const Document& d) {
  std::vector<const Curve*> out;
  for (const Curve& c : d.curves)
    if (c.closed && std::abs(signed_area(c)) < 2000 && luma(inside(c)) < 0.05) out.push_back(&c);
  return out;
}

TEST(Orzan2008Peer, FacePupilsAreBlackInsideABlueIris) {
  PEER_DIR_OR_SKIP(dir);
  LOAD_PEER(d, dir, "face.xml");
  auto ps = pupils(d);
  ASSERT_EQ(ps.size(), 2u);
  for (const Curve* p : ps) {
    SCOPED_TRACE(p->id);
    EXPECT_GT(std::abs(signed_area(*p)), 300);  // not the tiny highlights
    Rgb iris = outside(*p);
    EXPECT_GT(iris.b, iris.r + 0.3);  // blue: R/B swap undone
  }
}

TEST(Orzan2008Peer, FaceIsUpright) {
  // The pupils sit above the lips (red inside) on the y-down canvas.
  PEER_DIR_OR_SKIP(dir);
  LOAD_PEER(d, dir, "face.xml");
  const Curve* lips = nullptr;
  for (const Curve& c : d.curves) {
    Rgb in = c.closed ? inside(c) : Rgb(0);
    if (in.r > 0.4 && in.g < 0.15 && in.b < 0.15) lips = &c;
  }
  ASSERT_NE(lips, nullptr);
  auto ps = pupils(d);
  ASSERT_EQ(ps.size(), 2u);
  for (const Curve* p : ps) EXPECT_LT(centroid(*p).y + 200, centroid(*lips).y);
  // The eyes are side by side, the mouth between them.
  double left = std::min(centroid(*ps[0]).x, centroid(*ps[1]).x);
  double right = std::max(centroid(*ps[0]).x, centroid(*ps[1]).x);
  EXPECT_GT(right - left, 200);
  EXPECT_GT(centroid(*lips).x, left);
  EXPECT_LT(centroid(*lips).x, right);
}

TEST(Orzan2008Peer, LadyBugSpotsAreDarkInsideRed) {
  PEER_DIR_OR_SKIP(dir);
  LOAD_PEER(d, dir, "lady_bug.xml");
  int spots = 0;
  for (const Curve& c : d.curves) {
    if (!c.closed) continue;
    Rgb out = outside(c);
    if (!(out.r > 0.6 && out.g < 0.4 && out.b < 0.25)) continue;  // red around it; R > B
    ++spots;
    EXPECT_LT(luma(inside(c)), luma(out) - 0.05) << c.id;
  }
  EXPECT_GE(spots, 2);
}

TEST(Orzan2008Peer, LadyBugRedIsOnTheRight) {
  // The red shell fills the right half of the picture, the bug's black head
  // and the blue-grey leaves the left (looked at in a debug rendering). The
  // vertical sense is checked on the face.
  PEER_DIR_OR_SKIP(dir);
  LOAD_PEER(d, dir, "lady_bug.xml");
  Vec2 sum(0);
  int n = 0;
  for (const Curve& c : d.curves) {
    ArcLength al(c);
    for (auto side : {&c.left, &c.right})
      for (const ColorStop& s : *side)
        if (s.color.r > 0.6 && s.color.g < 0.4 && s.color.b < 0.25) {
          CurveParam p = al.param(s.pos);
          sum += bezier_point(c.segment(p.segment), p.t);
          ++n;
        }
  }
  ASSERT_GT(n, 20);
  // Measured: 32 red stops, centroid column 313.6 (mirrored: 198.4).
  EXPECT_GT(sum.x / n, 0.55 * d.canvas.width);
}

TEST(Orzan2008Peer, WriterRoundTrips) {
  PEER_DIR_OR_SKIP(dir);
  for (const PeerFile& f : kPeers) {
    SCOPED_TRACE(f.name);
    LOAD_PEER(d, dir, f.name);
    auto back = read(write_orzan2008(d));
    ASSERT_TRUE(back.ok()) << back.error().to_string();
    expect_same(d, *back, 1e-6);
  }
}

}  // namespace
}  // namespace dcurves
