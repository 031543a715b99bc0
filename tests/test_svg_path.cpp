// SPDX-License-Identifier: GPL-3.0-or-later
// The path-data grammar and its conversion to cubics (format/svg_path.h).
#include "svg_path.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace dcurves::detail {
namespace {

constexpr std::size_t kMany = 1000000;

std::vector<PathPiece> parse(std::string_view d, const Affine& m = {}) {
  auto r = parse_path_data(d, m, kMany);
  EXPECT_TRUE(r.ok()) << d << ": " << (r.ok() ? "" : r.error().message);
  return r.ok() ? *r : std::vector<PathPiece>{};
}

Error parse_error(std::string_view d, std::size_t max_segments = kMany) {
  auto r = parse_path_data(d, Affine{}, max_segments);
  EXPECT_FALSE(r.ok()) << d;
  return r.ok() ? Error{} : r.error();
}

void expect_points(const PathPiece& p, const std::vector<Vec2>& want, double tol = 1e-12) {
  ASSERT_EQ(p.points.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_NEAR(p.points[i].x, want[i].x, tol) << "point " << i;
    EXPECT_NEAR(p.points[i].y, want[i].y, tol) << "point " << i;
  }
}

// The cubic of a straight line from a to b.
std::vector<Vec2> line(Vec2 a, Vec2 b) { return {a, a + (b - a) / 3.0, a + (b - a) * (2.0 / 3.0), b}; }

std::vector<Vec2> concat(std::vector<Vec2> a, const std::vector<Vec2>& b) {
  a.insert(a.end(), b.begin() + 1, b.end());
  return a;
}

Vec2 bez(const PathPiece& p, std::size_t seg, double t) {
  const Vec2* q = &p.points[3 * seg];
  double u = 1 - t;
  return u * u * u * q[0] + 3 * u * u * t * q[1] + 3 * u * t * t * q[2] + t * t * t * q[3];
}

TEST(SvgPath, EmptyIsNoPieces) {
  EXPECT_TRUE(parse("").empty());
  EXPECT_TRUE(parse("  \n\t").empty());
}

TEST(SvgPath, MoveAndLineAbsolute) {
  auto p = parse("M 10 20 L 40 50");
  ASSERT_EQ(p.size(), 1u);
  expect_points(p[0], line({10, 20}, {40, 50}));
  EXPECT_FALSE(p[0].closed);
}

TEST(SvgPath, MoveAndLineRelative) {
  auto p = parse("m 10 20 l 30 30 l -30 0");
  ASSERT_EQ(p.size(), 1u);
  expect_points(p[0], concat(line({10, 20}, {40, 50}), line({40, 50}, {10, 50})));
}

TEST(SvgPath, HorizontalAndVertical) {
  auto p = parse("M 1 2 H 30 V 40 h -10 v -5");
  ASSERT_EQ(p.size(), 1u);
  std::vector<Vec2> want = line({1, 2}, {30, 2});
  want = concat(want, line({30, 2}, {30, 40}));
  want = concat(want, line({30, 40}, {20, 40}));
  want = concat(want, line({20, 40}, {20, 35}));
  expect_points(p[0], want);
}

TEST(SvgPath, CubicAbsoluteAndRelative) {
  auto a = parse("M 0 0 C 10 20 30 40 50 60");
  expect_points(a[0], {{0, 0}, {10, 20}, {30, 40}, {50, 60}});
  // Relative controls are relative to the segment's start point.
  auto r = parse("M 5 5 c 10 20 30 40 50 60 c 1 1 2 2 3 3");
  expect_points(r[0], {{5, 5}, {15, 25}, {35, 45}, {55, 65}, {56, 66}, {57, 67}, {58, 68}});
}

TEST(SvgPath, SmoothCubicReflectsAfterCubic) {
  auto p = parse("M 0 0 C 10 10 20 10 30 0 S 50 -10 60 0");
  // First control of S: 2*(30,0) - (20,10) = (40,-10).
  expect_points(p[0], {{0, 0}, {10, 10}, {20, 10}, {30, 0}, {40, -10}, {50, -10}, {60, 0}});
  auto r = parse("M 0 0 C 10 10 20 10 30 0 s 20 -10 30 0 s 20 10 30 0");
  // Second s reflects the first s's second control (50,-10) about (60,0).
  expect_points(r[0], {{0, 0}, {10, 10}, {20, 10}, {30, 0}, {40, -10}, {50, -10}, {60, 0},
                       {70, 10}, {80, 10}, {90, 0}});
}

TEST(SvgPath, SmoothCubicWithoutPreviousCubicUsesCurrentPoint) {
  auto p = parse("M 0 0 L 30 0 S 50 -10 60 0");
  ASSERT_EQ(p[0].points.size(), 7u);
  EXPECT_EQ(p[0].points[4], Vec2(30, 0));
  // A quadratic before S does not count either.
  auto q = parse("M 0 0 Q 10 10 30 0 S 50 -10 60 0");
  EXPECT_EQ(q[0].points[4], Vec2(30, 0));
}

TEST(SvgPath, QuadraticIsDegreeElevated) {
  auto p = parse("M 0 0 Q 30 60 60 0");
  expect_points(p[0], {{0, 0}, {20, 40}, {40, 40}, {60, 0}});
  auto r = parse("M 10 10 q 30 60 60 0");
  expect_points(r[0], {{10, 10}, {30, 50}, {50, 50}, {70, 10}});
}

TEST(SvgPath, SmoothQuadraticReflection) {
  // T after Q: control 2*(60,0) - (30,60) = (90,-60).
  auto p = parse("M 0 0 Q 30 60 60 0 T 120 0");
  expect_points(p[0], {{0, 0}, {20, 40}, {40, 40}, {60, 0}, {80, -40}, {100, -40}, {120, 0}});
  // t after T keeps reflecting: control 2*(120,0) - (90,-60) = (150,60).
  auto r = parse("M 0 0 Q 30 60 60 0 t 60 0 t 60 0");
  ASSERT_EQ(r[0].points.size(), 10u);
  EXPECT_NEAR(r[0].points[7].x, 120 + (150 - 120) * 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(r[0].points[7].y, 40, 1e-12);
}

TEST(SvgPath, SmoothQuadraticWithoutPreviousQuadraticIsALine) {
  auto p = parse("M 0 0 C 10 10 20 10 30 0 T 60 0");
  // Control = current point (30,0): the cubic is a straight line.
  expect_points(p[0], {{0, 0}, {10, 10}, {20, 10}, {30, 0}, {30, 0}, {40, 0}, {60, 0}});
}

TEST(SvgPath, ImplicitRepeatsAfterMoveAreLines) {
  auto a = parse("M 0 0 10 10 20 0");
  expect_points(a[0], concat(line({0, 0}, {10, 10}), line({10, 10}, {20, 0})));
  auto r = parse("m 1 1 10 10 10 -10");
  expect_points(r[0], concat(line({1, 1}, {11, 11}), line({11, 11}, {21, 1})));
}

TEST(SvgPath, ImplicitRepeatsOfOtherCommands) {
  auto l = parse("M 0 0 L 1 1 2 2, 3 3");
  EXPECT_EQ(l[0].points.size(), 10u);
  EXPECT_EQ(l[0].points.back(), Vec2(3, 3));
  auto h = parse("M 0 0 h 1 2 3");
  EXPECT_EQ(h[0].points.back(), Vec2(6, 0));
  auto c = parse("M 0 0 c 1 1 2 2 3 3 1 1 2 2 3 3");
  EXPECT_EQ(c[0].points.back(), Vec2(6, 6));
}

TEST(SvgPath, CompactNumbers) {
  auto p = parse("M.5.5L1-2");
  expect_points(p[0], line({0.5, 0.5}, {1, -2}));
  auto e = parse("M1e-3 1E+2l-.5e1,+2");
  expect_points(e[0], line({0.001, 100}, {0.001 - 5, 102}));
  auto s = parse("M0,0L10,10,20,0");
  EXPECT_EQ(s[0].points.size(), 7u);
}

TEST(SvgPath, ArcFlagsPackedWithoutSeparators) {
  auto a = parse("M0 0a1 1 0 00 1 1");
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0].points.back(), Vec2(1, 1));
  auto b = parse("M0 0a1,1,0,0,1,1,1");
  EXPECT_EQ(b[0].points.back(), Vec2(1, 1));
  auto c = parse("M0 0a1 1 0 011 1");  // flags 0 and 1 then "1 1"
  EXPECT_EQ(c[0].points.back(), Vec2(1, 1));
  // Same geometry whichever way the flags are written.
  ASSERT_EQ(b[0].points.size(), c[0].points.size());
  for (std::size_t i = 0; i < b[0].points.size(); ++i) EXPECT_EQ(b[0].points[i], c[0].points[i]);
}

// Arcs: every sampled point must lie on the ellipse (rx, ry, phi) around one
// of the two centres through the endpoints (computed here independently),
// and the swept angle must match the flags.
struct ArcCase {
  double rx, ry, phi;
  bool large, sweep;
};

void check_arc(Vec2 p0, Vec2 p1, ArcCase a, double* swept_out = nullptr) {
  std::string d = "M " + std::to_string(p0.x) + " " + std::to_string(p0.y) + " A " +
                  std::to_string(a.rx) + " " + std::to_string(a.ry) + " " + std::to_string(a.phi) +
                  " " + (a.large ? "1" : "0") + " " + (a.sweep ? "1" : "0") + " " +
                  std::to_string(p1.x) + " " + std::to_string(p1.y);
  auto pieces = parse(d);
  ASSERT_EQ(pieces.size(), 1u);
  const PathPiece& p = pieces[0];
  EXPECT_EQ(p.points.front(), p0);
  EXPECT_EQ(p.points.back(), p1);
  const double phi = a.phi * std::numbers::pi / 180;
  // To the unit-circle frame: rotate by -phi, scale by 1/rx, 1/ry.
  auto to_unit = [&](Vec2 q) {
    return Vec2{(std::cos(phi) * q.x + std::sin(phi) * q.y) / a.rx,
                (-std::sin(phi) * q.x + std::cos(phi) * q.y) / a.ry};
  };
  Vec2 u0 = to_unit(p0), u1 = to_unit(p1);
  Vec2 mid = (u0 + u1) / 2.0, chord = u1 - u0;
  double half = glm::length(chord) / 2;
  ASSERT_LT(half, 1.0) << "test case must not need radius scaling";
  Vec2 n = Vec2{-chord.y, chord.x} / glm::length(chord);
  double h = std::sqrt(1 - half * half);
  Vec2 centres[2] = {mid + h * n, mid - h * n};
  int which = -1;
  for (int k = 0; k < 2 && which < 0; ++k) {
    bool all = true;
    for (std::size_t s = 0; s < p.points.size() / 3 && all; ++s)
      for (double t = 0; t <= 1.0; t += 0.125)
        all = all && std::fabs(glm::length(to_unit(bez(p, s, t)) - centres[k]) - 1) < 1e-3;
    if (all) which = k;
  }
  ASSERT_GE(which, 0) << d << ": points are not on the ellipse";
  double swept = 0;
  Vec2 c = centres[which];
  double prev = std::atan2(u0.y - c.y, u0.x - c.x);
  for (std::size_t s = 0; s < p.points.size() / 3; ++s)
    for (double t = 1.0 / 16; t <= 1.0 + 1e-12; t += 1.0 / 16) {
      Vec2 q = to_unit(bez(p, s, t)) - c;
      double ang = std::atan2(q.y, q.x);
      double step = std::remainder(ang - prev, 2 * std::numbers::pi);
      swept += step;
      prev = ang;
    }
  // The unit frame has the same orientation when rx, ry > 0: the sign of the
  // angle is the sweep flag (positive angle direction), its size the large flag.
  EXPECT_EQ(swept > 0, a.sweep) << d;
  EXPECT_EQ(std::fabs(swept) > std::numbers::pi, a.large) << d;
  std::size_t want_pieces =
      static_cast<std::size_t>(std::ceil(std::fabs(swept) / (std::numbers::pi / 2) - 1e-5));
  EXPECT_EQ(p.points.size(), 3 * want_pieces + 1) << d << ": pieces of <= 90 degrees";
  if (swept_out) *swept_out = swept;
}

TEST(SvgPath, ArcAllFourFlagCombinations) {
  for (bool large : {false, true})
    for (bool sweep : {false, true}) {
      SCOPED_TRACE(std::string("large ") + (large ? "1" : "0") + " sweep " + (sweep ? "1" : "0"));
      check_arc({10, 20}, {40, 35}, {30, 20, 0, large, sweep});
    }
}

TEST(SvgPath, ArcRotatedEllipse) {
  for (bool large : {false, true})
    for (bool sweep : {false, true}) check_arc({0, 0}, {25, 10}, {40, 15, 30, large, sweep});
  check_arc({0, 0}, {25, 10}, {40, 15, -120, true, false});
}

TEST(SvgPath, ArcRelativeEndpoint) {
  auto a = parse("M 10 10 a 20 20 0 0 1 40 0");
  auto b = parse("M 10 10 A 20 20 0 0 1 50 10");
  ASSERT_EQ(a[0].points.size(), b[0].points.size());
  for (std::size_t i = 0; i < a[0].points.size(); ++i) EXPECT_EQ(a[0].points[i], b[0].points[i]);
}

TEST(SvgPath, ArcRadiiScaledUpWhenTooSmall) {
  // Radius 1 cannot span 10: scaled to 5, a half circle centred at (5,0).
  auto p = parse("M 0 0 A 1 1 0 0 1 10 0");
  ASSERT_EQ(p[0].points.size(), 7u);  // two quarter circles
  EXPECT_NEAR(p[0].points[3].x, 5, 1e-9);
  EXPECT_NEAR(p[0].points[3].y, -5, 1e-9);  // sweep 1 from angle pi to 2pi (y down)
  for (double t = 0; t <= 1; t += 0.1)
    EXPECT_NEAR(glm::length(bez(p[0], 0, t) - Vec2(5, 0)), 5, 5e-3);
  // Quarter-circle cubic constant k = 4/3 tan(pi/8) times the radius.
  const double k = 4.0 / 3.0 * std::tan(std::numbers::pi / 8) * 5;
  EXPECT_NEAR(p[0].points[1].x, 0, 1e-9);
  EXPECT_NEAR(p[0].points[1].y, -k, 1e-9);
}

TEST(SvgPath, ArcNegativeRadiiUseAbsoluteValue) {
  auto a = parse("M 0 0 A -20 -10 0 0 1 10 5");
  auto b = parse("M 0 0 A 20 10 0 0 1 10 5");
  ASSERT_EQ(a[0].points.size(), b[0].points.size());
  for (std::size_t i = 0; i < a[0].points.size(); ++i) EXPECT_EQ(a[0].points[i], b[0].points[i]);
}

TEST(SvgPath, ArcZeroRadiusIsALine) {
  expect_points(parse("M 0 0 A 0 5 0 0 1 9 3")[0], line({0, 0}, {9, 3}));
  expect_points(parse("M 0 0 A 5 0 0 1 0 9 3")[0], line({0, 0}, {9, 3}));
}

TEST(SvgPath, ArcWithEqualEndpointsIsOmitted) {
  auto p = parse("M 0 0 L 5 0 A 5 5 0 1 1 5 0");
  ASSERT_EQ(p.size(), 1u);
  expect_points(p[0], line({0, 0}, {5, 0}));
  EXPECT_TRUE(parse("M 5 0 A 5 5 0 1 1 5 0").empty());
}

TEST(SvgPath, CloseAddsALineBack) {
  auto p = parse("M 0 0 L 10 0 L 10 10 Z");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_TRUE(p[0].closed);
  std::vector<Vec2> want = concat(line({0, 0}, {10, 0}), line({10, 0}, {10, 10}));
  expect_points(p[0], concat(want, line({10, 10}, {0, 0})));
}

TEST(SvgPath, CloseAtStartAddsNothing) {
  auto p = parse("M 0 0 L 10 0 L 0 0 z");
  EXPECT_TRUE(p[0].closed);
  EXPECT_EQ(p[0].points.size(), 7u);
}

TEST(SvgPath, CloseWithinToleranceSnapsLastPoint) {
  auto p = parse("M 0 0 L 10 0 L 0 0.0000004 Z");
  ASSERT_EQ(p[0].points.size(), 7u);
  EXPECT_EQ(p[0].points.back(), p[0].points.front());
}

TEST(SvgPath, CloseToleranceIsInTargetSpace) {
  // 4e-7 user units become 4e-6 canvas pixels under scale(10): a line is added.
  auto p = parse("M 0 0 L 10 0 L 0 0.0000004 Z", Affine::scale(10, 10));
  EXPECT_EQ(p[0].points.size(), 10u);
  EXPECT_EQ(p[0].points.back(), Vec2(0, 0));
}

TEST(SvgPath, CommandAfterCloseStartsAtSubpathStart) {
  auto p = parse("M 10 10 L 20 10 L 20 20 Z l 5 5");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_TRUE(p[0].closed);
  EXPECT_FALSE(p[1].closed);
  expect_points(p[1], line({10, 10}, {15, 15}));
  // A relative moveto after Z is relative to the subpath start.
  auto m = parse("M 10 10 L 20 10 z m 5 5 l 1 0");
  ASSERT_EQ(m.size(), 2u);
  expect_points(m[1], line({15, 15}, {16, 15}));
}

TEST(SvgPath, SubpathsWithoutSegmentsAreDropped) {
  auto p = parse("M 0 0 M 5 5 L 6 6 M 9 9 Z M 7 7");
  ASSERT_EQ(p.size(), 1u);
  expect_points(p[0], line({5, 5}, {6, 6}));
}

TEST(SvgPath, TransformMapsEveryPoint) {
  Affine m = Affine::translate(1, 2) * Affine::scale(2, 3);
  auto p = parse("M 1 1 Q 2 2 3 1", m);
  auto q = parse("M 1 1 Q 2 2 3 1");
  ASSERT_EQ(p[0].points.size(), q[0].points.size());
  for (std::size_t i = 0; i < p[0].points.size(); ++i)
    EXPECT_EQ(p[0].points[i], m.apply(q[0].points[i]));
}

struct ErrorCase {
  const char* d;
  const char* message;
};

TEST(SvgPath, SyntaxErrorsReportTheOffset) {
  const ErrorCase cases[] = {
      {"L 1 2", "path data: path data must start with M or m at character 0"},
      {"  10 20", "path data: path data must start with M or m at character 2"},
      {"M 10 20 L 30", "path data: expected a number at character 12"},
      {"M 10 20 L 30 40 50", "path data: expected a number at character 18"},
      {"M 1 2 X 3", "path data: unknown command 'X' at character 6"},
      {"M 1 2 L 3 4 Z 5", "path data: unknown command '5' at character 14"},
      {"M 1 2 A 1 1 0 2 0 3 3", "path data: expected an arc flag (0 or 1) at character 14"},
      {"M 1 2 A 1 1 0 0 x 3 3", "path data: expected an arc flag (0 or 1) at character 16"},
      {"M 1 2 L 3 4,", "path data: expected a number at character 12"},
      {"M 1 2 L 3 4, L 5 6", "path data: expected a number at character 13"},
      {"M 1,,2", "path data: expected a number at character 4"},
      {"M 1e999 0", "path data: expected a number at character 2"},
      {"M 1 2 C 1 2 3", "path data: expected a number at character 13"},
      {"M 1 2 L 3 4 L 5 6 L 7 8 X", "path data: unknown command 'X' at character 24"},
  };
  for (const ErrorCase& c : cases) {
    Error e = parse_error(c.d);
    EXPECT_EQ(e.code, ErrorCode::Parse) << c.d;
    EXPECT_EQ(e.message, c.message) << c.d;
  }
}

TEST(SvgPath, SegmentLimit) {
  Error e = parse_error("M 0 0 L 1 1 L 2 2 L 3 3", 2);
  EXPECT_EQ(e.code, ErrorCode::Limit);
  EXPECT_NE(e.message.find("more than 2 segments"), std::string::npos) << e.message;
  // The limit is per subpath.
  EXPECT_TRUE(parse_path_data("M 0 0 L 1 1 L 2 2 M 5 5 L 6 6 L 7 7", Affine{}, 2).ok());
  // Arcs count each of their pieces.
  EXPECT_FALSE(parse_path_data("M 0 0 A 5 5 0 1 1 0 1", Affine{}, 2).ok());
}

}  // namespace
}  // namespace dcurves::detail

// Found by fuzz_svg_path: an arc from a point near the double range made the
// centre parameterisation NaN (undefined float-to-int cast). It degrades to a
// straight segment with finite end points.
TEST(SvgPath, ArcFromHugeCoordinatesStaysFinite) {
  using namespace dcurves::detail;
  auto r = parse_path_data("M922e222\r\r02 A 160 110 0 0 1 96,192 A 16\r\r\r+2 0 0 0 5 5", Affine{}, 1000);
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  ASSERT_FALSE(r->empty());
  for (const PathPiece& p : *r)
    for (const dcurves::Vec2& q : p.points) {
      EXPECT_TRUE(std::isfinite(q.x) && std::isfinite(q.y));
    }
}
