// SPDX-License-Identifier: GPL-3.0-or-later
// Bézier evaluation and arc length, checked against independent references:
// closed forms for straight lines, dense polylines otherwise.
#include <dcurves/format/geometry.h>

#include "testing.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace dcurves {
namespace {

// Length of c on [0, t] as a polyline through `n` evenly spaced parameters.
double polyline_length(const Cubic& c, int n, double t = 1.0) {
  double len = 0;
  Vec2 prev = c[0];
  for (int i = 1; i <= n; ++i) {
    // Bernstein form, independent of the de Casteljau code under test.
    double u = t * i / n, v = 1 - u;
    Vec2 p = v * v * v * c[0] + 3 * v * v * u * c[1] + 3 * v * u * u * c[2] + u * u * u * c[3];
    len += std::hypot(p.x - prev.x, p.y - prev.y);
    prev = p;
  }
  return len;
}

Curve curve_of(std::vector<Vec2> pts) {
  Curve c;
  c.id = "c";
  c.points = std::move(pts);
  return c;
}

Cubic random_cubic(std::mt19937& rng) {
  std::uniform_real_distribution<double> d(-100, 100);
  return {Vec2(d(rng), d(rng)), Vec2(d(rng), d(rng)), Vec2(d(rng), d(rng)), Vec2(d(rng), d(rng))};
}

TEST(Bezier, PointMatchesBernsteinForm) {
  std::mt19937 rng(1);
  for (int k = 0; k < 50; ++k) {
    Cubic c = random_cubic(rng);
    for (double t : {0.0, 0.1, 0.37, 0.5, 0.9, 1.0}) {
      double v = 1 - t;
      Vec2 want = v * v * v * c[0] + 3 * v * v * t * c[1] + 3 * v * t * t * c[2] + t * t * t * c[3];
      Vec2 got = bezier_point(c, t);
      EXPECT_NEAR(got.x, want.x, 1e-11);
      EXPECT_NEAR(got.y, want.y, 1e-11);
    }
  }
}

TEST(Bezier, DerivativeMatchesCentralDifference) {
  std::mt19937 rng(2);
  const double h = 1e-5;
  for (int k = 0; k < 50; ++k) {
    Cubic c = random_cubic(rng);
    for (double t : {0.1, 0.5, 0.83}) {
      Vec2 fd = (bezier_point(c, t + h) - bezier_point(c, t - h)) / (2 * h);
      Vec2 d = bezier_derivative(c, t);
      EXPECT_NEAR(d.x, fd.x, 1e-5);
      EXPECT_NEAR(d.y, fd.y, 1e-5);
    }
  }
}

TEST(Bezier, SplitHalvesTraceTheOriginal) {
  std::mt19937 rng(3);
  for (int k = 0; k < 20; ++k) {
    Cubic c = random_cubic(rng);
    const double s = 0.3;
    auto [a, b] = bezier_split(c, s);
    EXPECT_EQ(a[0], c[0]);
    EXPECT_EQ(b[3], c[3]);
    EXPECT_EQ(a[3], b[0]);
    for (double u : {0.0, 0.25, 0.5, 1.0}) {
      Vec2 pa = bezier_point(a, u), pc = bezier_point(c, s * u);
      Vec2 pb = bezier_point(b, u), pd = bezier_point(c, s + (1 - s) * u);
      EXPECT_NEAR(pa.x, pc.x, 1e-10);
      EXPECT_NEAR(pa.y, pc.y, 1e-10);
      EXPECT_NEAR(pb.x, pd.x, 1e-10);
      EXPECT_NEAR(pb.y, pd.y, 1e-10);
    }
  }
}

TEST(BezierLength, StraightLineIsExact) {
  // Uniform and non-uniform parameterisations of the 3-4-5 segment.
  Cubic uniform{Vec2(0, 0), Vec2(1, 4.0 / 3), Vec2(2, 8.0 / 3), Vec2(3, 4)};
  Cubic clustered{Vec2(0, 0), Vec2(0, 0), Vec2(0.3, 0.4), Vec2(3, 4)};
  for (const Cubic& c : {uniform, clustered}) {
    EXPECT_NEAR(bezier_length(c), 5.0, 5e-15 * 5);
    // On a line the length of [0,t] is the distance from the start.
    for (double t : {0.1, 0.5, 0.77}) {
      Vec2 p = bezier_point(c, t);
      EXPECT_NEAR(bezier_length(c, t), std::hypot(p.x, p.y), 1e-12);
    }
  }
}

TEST(BezierLength, QuarterCircleApproximationMatchesDensePolyline) {
  const double k = 0.5522847498307936, r = 100;
  Cubic c{Vec2(r, 0), Vec2(r, k * r), Vec2(k * r, r), Vec2(0, r)};
  double ref = polyline_length(c, 1000000);
  EXPECT_NEAR(bezier_length(c) / ref, 1.0, 1e-10);
  // And close to the true quarter circle (the approximation is within 0.03%).
  EXPECT_NEAR(bezier_length(c) / (M_PI * r / 2), 1.0, 3e-4);
}

TEST(BezierLength, RandomCubicsMatchDensePolylines) {
  std::mt19937 rng(4);
  for (int k = 0; k < 100; ++k) {
    Cubic c = random_cubic(rng);
    double ref = polyline_length(c, 200000);
    EXPECT_NEAR(bezier_length(c) / ref, 1.0, 1e-6) << "cubic " << k;
    double ref_half = polyline_length(c, 200000, 0.6);
    EXPECT_NEAR(bezier_length(c, 0.6) / ref_half, 1.0, 1e-6) << "cubic " << k;
  }
}

TEST(BezierLength, CuspMatchesDensePolyline) {
  // B'(0.5) = 0: the speed has a kink there, the hard case for quadrature.
  Cubic c{Vec2(0, 0), Vec2(100, 100), Vec2(0, 100), Vec2(100, 0)};
  ASSERT_NEAR(glm::length(bezier_derivative(c, 0.5)), 0.0, 1e-12);
  EXPECT_NEAR(bezier_length(c) / polyline_length(c, 1000000), 1.0, 1e-9);
}

TEST(BezierLength, NearCuspsAndPartialLengthsMatchDensePolylines) {
  // The cusp above with its speed minimum lifted by eps (P2 moved): the
  // speed is smooth but nearly singular; its minimum cuts the quadrature
  // interval. Whole lengths, lengths up to t, and the fraction table of
  // ArcLength against polylines of 10^6 chords (the chord error is ~1e-11
  // here: the curvature stays below ~1/eps only on ~eps of the length).
  for (double eps : {1e-1, 1e-3, 1e-5}) {
    Cubic c{Vec2(0, 0), Vec2(100, 100), Vec2(0, 100 - 100 * eps), Vec2(100, 0)};
    const double whole = polyline_length(c, 1000000);
    EXPECT_NEAR(bezier_length(c) / whole, 1.0, 1e-9) << eps;
    const ArcLength al(curve_of({c[0], c[1], c[2], c[3]}));
    for (double t : {0.1, 0.4999, 0.5, 0.5001, 0.73}) {
      const double part = polyline_length(c, 1000000, t);
      EXPECT_NEAR(bezier_length(c, t) / part, 1.0, 1e-9) << eps << " " << t;
      EXPECT_NEAR(al.fraction({0, t}), part / whole, 1e-9) << eps << " " << t;
    }
  }
}

TEST(BezierLength, SplitHalvesAddUp) {
  std::mt19937 rng(5);
  for (int k = 0; k < 100; ++k) {
    Cubic c = random_cubic(rng);
    double s = 0.05 + 0.9 * (k / 100.0);
    auto [a, b] = bezier_split(c, s);
    double whole = bezier_length(c);
    EXPECT_NEAR((bezier_length(a) + bezier_length(b)) / whole, 1.0, 1e-9);
    EXPECT_NEAR(bezier_length(a) / bezier_length(c, s), 1.0, 1e-9);
  }
}

TEST(BezierLength, DegenerateIsZero) {
  Cubic point{Vec2(5, 5), Vec2(5, 5), Vec2(5, 5), Vec2(5, 5)};
  EXPECT_EQ(bezier_length(point), 0.0);
  EXPECT_EQ(bezier_length(point, 0.5), 0.0);
}

// Coordinates whose squares overflow (|d| > 1.3e154) once sent the adaptive
// quadrature into 2^50 subdivisions (NaN estimates never met the tolerance).
TEST(BezierLength, HugeCoordinatesAreMeasuredQuickly) {
  testing::within(std::chrono::seconds(10), "bezier_length of huge cubics", [] {
    const Cubic line{Vec2(0, 0), Vec2(1e160 / 3, 0), Vec2(2e160 / 3, 0), Vec2(1e160, 0)};
    EXPECT_NEAR(bezier_length(line) / 1e160, 1.0, 1e-12);
    std::mt19937 rng(11);
    for (int n = 0; n < 20; ++n) {
      Cubic c = random_cubic(rng);
      for (Vec2& p : c) p *= 0x1p600;  // ~4e180
      const double ref = polyline_length(c, 20000);
      EXPECT_NEAR(bezier_length(c) / ref, 1.0, 1e-6) << n;
    }
  });
}

// Squares of tiny differences underflowed to 0: such a curve measured 0.
TEST(BezierLength, TinyCoordinatesAreMeasured) {
  std::mt19937 rng(12);
  for (int n = 0; n < 20; ++n) {
    Cubic c = random_cubic(rng);
    for (Vec2& p : c) p *= 0x1p-600;  // ~2.4e-179
    const double ref = polyline_length(c, 20000);
    ASSERT_GT(ref, 0);
    EXPECT_NEAR(bezier_length(c) / ref, 1.0, 1e-6) << n;
  }
}

TEST(BezierLength, NonFiniteInputReturnsAtOnce) {
  testing::within(std::chrono::seconds(10), "bezier_length of non-finite cubics", [] {
    const double nan = std::nan(""), inf = INFINITY;
    EXPECT_FALSE(std::isfinite(bezier_length({Vec2(0, 0), Vec2(nan, 0), Vec2(1, 1), Vec2(2, 2)})));
    EXPECT_FALSE(std::isfinite(bezier_length({Vec2(0, 0), Vec2(inf, 0), Vec2(1, 1), Vec2(2, 2)})));
    // Beyond the largest double: differences overflow.
    EXPECT_FALSE(std::isfinite(
        bezier_length({Vec2(-1.7e308, 0), Vec2(1.7e308, 0), Vec2(-1.7e308, 0), Vec2(1.7e308, 0)})));
  });
}

// The input: two subpaths, one of them 1e160 long (read_svg's split()
// measures both before the coordinate limit was checked).
TEST(ArcLength, HugeSegmentIsMeasuredQuickly) {
  testing::within(std::chrono::seconds(10), "ArcLength of a 1e160 segment", [] {
    ArcLength al(curve_of({Vec2(1e160, 0), Vec2(2e160 / 3, 0), Vec2(1e160 / 3, 0), Vec2(0, 0)}));
    EXPECT_NEAR(al.total() / 1e160, 1.0, 1e-12);
    EXPECT_NEAR(al.fraction({0, 0.5}), 0.5, 1e-9);
    EXPECT_NEAR(al.param(0.25).t, 0.25, 1e-9);
  });
}

TEST(ArcLength, TotalIsTheSumOfSegments) {
  std::mt19937 rng(6);
  Cubic a = random_cubic(rng), b = random_cubic(rng);
  b[0] = a[3];
  ArcLength al(curve_of({a[0], a[1], a[2], a[3], b[1], b[2], b[3]}));
  EXPECT_NEAR(al.total(), bezier_length(a) + bezier_length(b), 1e-12 * al.total());
  EXPECT_NEAR(al.fraction({1, 0}), bezier_length(a) / al.total(), 1e-14);
  EXPECT_EQ(al.fraction({0, 0}), 0.0);
  EXPECT_EQ(al.fraction({1, 1}), 1.0);
  EXPECT_EQ(al.fraction({0, 1}), al.fraction({1, 0}));  // joints agree exactly
}

TEST(ArcLength, ParamOnALineIsExact) {
  // Non-uniform line: the point at fraction s is s of the way along.
  ArcLength al(curve_of({Vec2(0, 0), Vec2(0, 0), Vec2(0.3, 0.4), Vec2(3, 4)}));
  Cubic c{Vec2(0, 0), Vec2(0, 0), Vec2(0.3, 0.4), Vec2(3, 4)};
  for (double s : {0.01, 0.2, 0.5, 0.9, 0.999}) {
    CurveParam p = al.param(s);
    Vec2 q = bezier_point(c, p.t);
    EXPECT_NEAR(std::hypot(q.x, q.y), 5 * s, 5e-9) << s;
  }
}

TEST(ArcLength, FractionOfParamIsIdentity) {
  std::mt19937 rng(7);
  std::vector<Vec2> pts{Vec2(0, 0)};
  for (int k = 0; k < 5; ++k) {
    Cubic c = random_cubic(rng);
    pts.insert(pts.end(), {c[1], c[2], c[3]});
  }
  ArcLength al(curve_of(pts));
  for (int i = 0; i <= 1000; ++i) {
    double s = i / 1000.0;
    EXPECT_NEAR(al.fraction(al.param(s)), s, 1e-9) << s;
  }
}

TEST(ArcLength, ParamOfFractionIsIdentity) {
  std::mt19937 rng(8);
  Cubic a = random_cubic(rng), b = random_cubic(rng);
  b[0] = a[3];
  ArcLength al(curve_of({a[0], a[1], a[2], a[3], b[1], b[2], b[3]}));
  for (int i = 0; i <= 200; ++i) {
    double g = 2.0 * i / 200;
    // Compare arc lengths (parameters are ill-conditioned where the speed is low).
    EXPECT_NEAR(al.fraction_from_global(al.global_from_fraction(al.fraction_from_global(g))),
                al.fraction_from_global(g), 1e-9)
        << g;
  }
  EXPECT_EQ(al.global_from_fraction(0), 0.0);
  EXPECT_EQ(al.global_from_fraction(1), 2.0);
  EXPECT_EQ(al.fraction_from_global(2), 1.0);
  EXPECT_EQ(al.fraction_from_global(-1), 0.0);  // clamped
  EXPECT_EQ(al.fraction_from_global(7), 1.0);   // clamped
}

TEST(ArcLength, FractionIsMonotone) {
  std::mt19937 rng(9);
  std::vector<Vec2> pts{Vec2(0, 0)};
  for (int k = 0; k < 4; ++k) {
    Cubic c = random_cubic(rng);
    pts.insert(pts.end(), {c[1], c[2], c[3]});
  }
  ArcLength al(curve_of(pts));
  double prev_f = 0, prev_g = 0;
  for (int i = 0; i <= 4000; ++i) {
    double g = 4.0 * i / 4000;
    double f = al.fraction_from_global(g);
    EXPECT_GE(f, prev_f) << g;
    prev_f = f;
    double back = al.global_from_fraction(i / 4000.0);
    EXPECT_GE(back, prev_g) << i;
    prev_g = back;
  }
}

TEST(ArcLength, ZeroLengthCurve) {
  ArcLength al(curve_of({Vec2(3, 3), Vec2(3, 3), Vec2(3, 3), Vec2(3, 3), Vec2(3, 3),
                         Vec2(3, 3), Vec2(3, 3)}));
  EXPECT_EQ(al.total(), 0.0);
  EXPECT_EQ(al.fraction({1, 0.5}), 0.0);
  EXPECT_EQ(al.fraction_from_global(2), 0.0);
  CurveParam p = al.param(0.7);
  EXPECT_EQ(p.segment, 0u);
  EXPECT_EQ(p.t, 0.0);
  EXPECT_EQ(al.global_from_fraction(0.7), 0.0);
}

TEST(ArcLength, DegenerateMiddleSegmentIsSkipped) {
  // Segment 1 is a single repeated point: it occupies no arc length.
  ArcLength al(curve_of({Vec2(0, 0), Vec2(1, 0), Vec2(2, 0), Vec2(3, 0), Vec2(3, 0), Vec2(3, 0),
                         Vec2(3, 0), Vec2(4, 0), Vec2(5, 0), Vec2(6, 0)}));
  EXPECT_NEAR(al.total(), 6.0, 1e-13);
  EXPECT_NEAR(al.fraction_from_global(1.0), 0.5, 1e-14);
  EXPECT_NEAR(al.fraction_from_global(1.5), 0.5, 1e-14);
  EXPECT_NEAR(al.fraction_from_global(2.5), 0.75, 1e-14);
  CurveParam p = al.param(0.75);
  EXPECT_EQ(p.segment, 2u);
  EXPECT_NEAR(p.t, 0.5, 1e-9);
  EXPECT_TRUE(std::isfinite(al.global_from_fraction(0.5)));
}

TEST(ArcLength, EmptyCurve) {
  ArcLength al(curve_of({}));
  EXPECT_EQ(al.total(), 0.0);
  EXPECT_EQ(al.fraction_from_global(0.5), 0.0);
  EXPECT_EQ(al.global_from_fraction(0.5), 0.0);
}

}  // namespace
}  // namespace dcurves
