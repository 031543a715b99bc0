// SPDX-License-Identifier: GPL-3.0-or-later
// The FEM mesh (thesis ch. 3 §5.2): validity, side duplication, the analytic
// circle and annulus, free ends, degenerate input, random curve soups, the
// text format, and FEM against the multigrid renderer. Pixels come from a
// small barycentric sampler local to this test (the real rasterizer is
// mesh/raster_mesh.cpp).
#include "mesh_soup.h"
#include "test_raster_util.h"
#include "testing.h"

#include <dcurves/format/geometry.h>
#include <dcurves/format/io.h>
#include <dcurves/mesh/mesh.h>
#include <dcurves/image/image_io.h>
#include <dcurves/raster/render.h>

#include <gtest/gtest.h>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <cmath>
#include <cstdio>
#include <ctime>
#include <random>

using namespace dcurves;
using namespace dcurves::rtest;

namespace {

// Sanitized builds (CI's ASan + UBSan pass) run CGAL about 9x slower.
#if defined(__SANITIZE_ADDRESS__)
constexpr double kSlowdown = 10;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr double kSlowdown = 10;
#else
constexpr double kSlowdown = 1;
#endif
#else
constexpr double kSlowdown = 1;
#endif

const Rgb kRed(0.9, 0.1, 0.1), kBlue(0.1, 0.2, 0.8);

// CPU seconds of the calling thread (build_mesh runs on it alone): the
// runaway guards below measure work, not the load of a shared machine.
double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}
double seconds_since(double t0) { return cpu_now() - t0; }

// Every triangle positive with area > 1e-12, every vertex inside the canvas
// (± 1e-9), areas summing to the canvas area, values finite.
::testing::AssertionResult valid(const Mesh& m) {
  const double W = m.canvas.width, H = m.canvas.height;
  if (m.colors.size() != m.positions.size() || m.sigma.size() != m.positions.size())
    return ::testing::AssertionFailure() << "array sizes differ";
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    const Vec2 p = m.positions[v];
    if (!(p.x >= -1e-9 && p.x <= W + 1e-9 && p.y >= -1e-9 && p.y <= H + 1e-9))
      return ::testing::AssertionFailure() << "vertex " << v << " outside: " << p.x << "," << p.y;
    const Rgb c = m.colors[v];
    if (!std::isfinite(c.r) || !std::isfinite(c.g) || !std::isfinite(c.b) || !std::isfinite(m.sigma[v]))
      return ::testing::AssertionFailure() << "vertex " << v << " not finite";
  }
  double sum = 0, minarea = 1e300;
  for (const auto& t : m.triangles) {
    for (auto i : t)
      if (i >= m.positions.size()) return ::testing::AssertionFailure() << "index out of range";
    const Vec2 a = m.positions[t[0]], b = m.positions[t[1]], c = m.positions[t[2]];
    const double area = 0.5 * ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
    minarea = std::min(minarea, area);
    if (!(area > 1e-12))
      return ::testing::AssertionFailure() << "triangle area " << area << " at " << a.x << "," << a.y;
    sum += area;
  }
  if (std::fabs(sum - W * H) > 1e-9 * W * H)
    return ::testing::AssertionFailure() << "areas sum to " << sum << ", canvas " << W * H;
  return ::testing::AssertionSuccess();
}

// Point location by a uniform grid of triangle buckets.
class Sampler {
 public:
  explicit Sampler(const Mesh& m) : m_(m) {
    const double W = m.canvas.width, H = m.canvas.height;
    cell_ = std::max(0.5, std::sqrt(W * H / std::max<std::size_t>(1, m.triangles.size())) * 2);
    nx_ = int(std::ceil(W / cell_)) + 1;
    ny_ = int(std::ceil(H / cell_)) + 1;
    b_.resize(std::size_t(nx_) * ny_);
    for (std::uint32_t k = 0; k < m.triangles.size(); ++k) {
      const auto& t = m.triangles[k];
      Vec2 lo(1e300), hi(-1e300);
      for (auto i : t) lo = glm::min(lo, m.positions[i]), hi = glm::max(hi, m.positions[i]);
      for (int i = cy(lo.y); i <= cy(hi.y); ++i)
        for (int j = cx(lo.x); j <= cx(hi.x); ++j) b_[std::size_t(i) * nx_ + j].push_back(k);
    }
  }
  // Colour at (x, y), and sigma in *sigma; false if no triangle holds it.
  bool at(double x, double y, Rgb& out, double* sigma = nullptr) const {
    for (std::uint32_t k : b_[std::size_t(cy(y)) * nx_ + cx(x)]) {
      const auto& t = m_.triangles[k];
      const Vec2 a = m_.positions[t[0]], b = m_.positions[t[1]], c = m_.positions[t[2]];
      const double d = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
      const double l1 = ((x - a.x) * (c.y - a.y) - (y - a.y) * (c.x - a.x)) / d;
      const double l2 = ((b.x - a.x) * (y - a.y) - (b.y - a.y) * (x - a.x)) / d;
      const double l0 = 1 - l1 - l2;
      const double eps = -1e-9;
      if (l0 >= eps && l1 >= eps && l2 >= eps) {
        out = l0 * m_.colors[t[0]] + l1 * m_.colors[t[1]] + l2 * m_.colors[t[2]];
        if (sigma) *sigma = l0 * m_.sigma[t[0]] + l1 * m_.sigma[t[1]] + l2 * m_.sigma[t[2]];
        return true;
      }
    }
    return false;
  }
  Image raster(int w) const {
    Image img;
    img.width = w;
    img.height = std::max(1, int(std::lround(w * m_.canvas.height / m_.canvas.width)));
    img.rgb.assign(std::size_t(img.width) * img.height * 3, 0.f);
    const double sx = m_.canvas.width / img.width, sy = m_.canvas.height / img.height;
    for (int i = 0; i < img.height; ++i)
      for (int j = 0; j < img.width; ++j) {
        Rgb c(0);
        at((j + 0.5) * sx, (i + 0.5) * sy, c);
        for (int ch = 0; ch < 3; ++ch) img.pixel(i, j)[ch] = float(c[ch]);
      }
    return img;
  }

 private:
  int cx(double x) const { return std::clamp(int(x / cell_), 0, nx_ - 1); }
  int cy(double y) const { return std::clamp(int(y / cell_), 0, ny_ - 1); }
  const Mesh& m_;
  double cell_;
  int nx_, ny_;
  std::vector<std::vector<std::uint32_t>> b_;
};

Mesh build_ok(const Document& d, const MeshOptions& o = {}) {
  auto r = build_mesh(d, o);
  EXPECT_TRUE(r.ok()) << r.error().to_string();
  return r.ok() ? std::move(*r) : Mesh{};
}

}  // namespace

// A closed circle: every pixel at least 1/2 px from the curve is exactly the
// side colour (no offset d: the Dirichlet values sit on the curve).
TEST(MeshExact, CircleInsideAndOutside) {
  const Vec2 c(128, 128);
  const double R = 60;
  Document d = doc_of(256, 256, {circle(c, R, kBlue, kRed)});
  Mesh m = build_ok(d);
  ASSERT_TRUE(valid(m));
  Sampler s(m);
  double worst = 0, worst_far = 0;
  for (int i = 0; i < 256; ++i)
    for (int j = 0; j < 256; ++j) {
      const double r = std::hypot(j + 0.5 - c.x, i + 0.5 - c.y);
      if (std::fabs(r - R) < 0.5) continue;
      const Rgb want = r < R ? kRed : kBlue;
      Rgb got;
      ASSERT_TRUE(s.at(j + 0.5, i + 0.5, got));
      for (int ch = 0; ch < 3; ++ch) {
        worst = std::max(worst, std::fabs(got[ch] - want[ch]));
        if (std::fabs(r - R) >= 3) worst_far = std::max(worst_far, std::fabs(got[ch] - want[ch]));
      }
    }
  EXPECT_LE(worst, 1.0 / 255) << "max error " << worst * 255 << "/255";
  std::printf("circle: %zu vertices, %zu triangles; max error %.4f/255 (>= 0.5 px), %.4f/255 (>= 3 px)\n",
              m.positions.size(), m.triangles.size(), worst * 255, worst_far * 255);
  (void)write_image(s.raster(512), (dcurves::testing::temp_dir() / "circle.png").string());
}

// Two concentric circles, one grey each on both sides: between the curves
// the solution is a + (b - a) ln(r/r1)/ln(r2/r1) with r1, r2 the curve radii.
TEST(MeshExact, ConcentricCirclesAreLogarithmic) {
  const Vec2 c(256, 256);
  const double R1 = 40, R2 = 240, a = 0.2, b = 0.8;
  Document d = doc_of(512, 512, {circle(c, R1, Rgb(a), Rgb(a)), circle(c, R2, Rgb(b), Rgb(b))});
  Mesh m = build_ok(d);
  ASSERT_TRUE(valid(m));
  Sampler s(m);
  double worst = 0;
  for (int i = 0; i < 512; ++i)
    for (int j = 0; j < 512; ++j) {
      const double r = std::hypot(j + 0.5 - c.x, i + 0.5 - c.y);
      Rgb got;
      ASSERT_TRUE(s.at(j + 0.5, i + 0.5, got));
      double want;
      if (r < R1 - 0.5) want = a;
      else if (r > R2 + 0.5) want = b;
      else if (r > R1 + 0.5 && r < R2 - 0.5) want = a + (b - a) * std::log(r / R1) / std::log(R2 / R1);
      else continue;
      worst = std::max(worst, std::fabs(got[1] - want));
    }
  EXPECT_LE(worst, 2.0 / 255) << "max error " << worst * 255 << "/255";
  std::printf("annulus: %zu vertices, %zu triangles; max error %.4f/255\n", m.positions.size(),
              m.triangles.size(), worst * 255);
  (void)write_image(s.raster(512), (dcurves::testing::temp_dir() / "annulus.png").string());
}

// An open curve: the jump holds along it up to ~3 px from each end, fades out
// around the free end without leaking, and nothing overshoots (the free-end
// vertex is solved, the maximum principle holds).
TEST(MeshSides, FreeEndFadesWithoutLeakOrSpike) {
  // Rightward curve: its left (y smaller, up on screen) is red.
  Document d = doc_of(128, 128, {line({30, 64}, {98, 64}, kRed, kBlue)});
  Mesh m = build_ok(d);
  ASSERT_TRUE(valid(m));
  Sampler s(m);
  double along = 0;
  for (double x = 33; x <= 95; x += 0.25) {
    Rgb up, down;
    ASSERT_TRUE(s.at(x, 63.5, up));
    ASSERT_TRUE(s.at(x, 64.5, down));
    along = std::max({along, std::fabs(up.r - kRed.r) / 0.8, std::fabs(down.r - kBlue.r) / 0.8});
  }
  // Within 1/2 px of the curve and >= 3 px from an end: within 12% of the
  // jump of the side colour (the continuous solution near a slit tip drifts
  // by (angle seen from the tip) / 2pi, 2.7% here; the rest is the grading).
  EXPECT_LE(along, 0.12) << "leak: " << along;
  // No spike anywhere: every value between the two colours.
  double over = 0;
  for (std::size_t v = 0; v < m.colors.size(); ++v)
    for (int ch = 0; ch < 3; ++ch) {
      const double lo = std::min(kRed[ch], kBlue[ch]), hi = std::max(kRed[ch], kBlue[ch]);
      over = std::max({over, lo - m.colors[v][ch], m.colors[v][ch] - hi});
    }
  EXPECT_LE(over, 1e-9);
  // Ahead of the tip, on the curve's line, the two sides meet half-way.
  Rgb ahead;
  ASSERT_TRUE(s.at(98.5, 64, ahead));
  EXPECT_NEAR(ahead.r, 0.5 * (kRed.r + kBlue.r), 0.05);
  std::printf("free end: max drift %.3f of the jump >= 3 px from the ends, %.4f ahead of the tip\n", along,
              ahead.r);
  (void)write_image(s.raster(512), (dcurves::testing::temp_dir() / "free_end.png").string());
}

// A curve from border to border splits the canvas exactly; one touching the
// border keeps its jump up to it.
TEST(MeshSides, CurvesTouchingTheBorder) {
  Document d = doc_of(100, 80, {line({50, 0}, {50, 80}, kRed, kBlue), line({0, 20}, {30, 20}, Rgb(0, 1, 0), Rgb(1, 1, 0))});
  Mesh m = build_ok(d);
  ASSERT_TRUE(valid(m));
  Sampler s(m);
  Rgb c;
  // Downward curve: its left is +x... left normal of (0, 1) is (1, 0).
  ASSERT_TRUE(s.at(50.5, 60, c));
  EXPECT_NEAR(c.r, kRed.r, 1e-6);
  ASSERT_TRUE(s.at(49.5, 60, c));  // the left half also sees the second curve
  EXPECT_NEAR(c.r, kBlue.r, 0.02);
  ASSERT_TRUE(s.at(50.5, 79.9, c));
  EXPECT_NEAR(c.r, kRed.r, 1e-6);
  // Rightward from the left border: left (up) green, right (down) yellow.
  ASSERT_TRUE(s.at(0.2, 19.5, c));
  EXPECT_NEAR(c.r, 0, 0.02);
  ASSERT_TRUE(s.at(0.2, 20.5, c));
  EXPECT_NEAR(c.r, 1, 0.02);
}

// Crossing curves: every sector at the crossing is fixed to the mean of its
// two bounding sides; away from it each side keeps its own colour.
TEST(MeshSides, CrossingsAndOverlaps) {
  Document d = doc_of(128, 128, {line({10, 64}, {118, 64}, kRed, kBlue), line({64, 10}, {64, 118}, Rgb(0, 1, 0), Rgb(1, 1, 0)),
                                 line({20, 20}, {108, 108}, Rgb(1), Rgb(0)), line({30, 64}, {90, 64}, kBlue, kRed)});
  Mesh m = build_ok(d);
  ASSERT_TRUE(valid(m));
  Sampler s(m);
  Rgb c;
  // The overlapping later curve (reversed colours, same direction) wins on [30, 90].
  ASSERT_TRUE(s.at(40, 63.8, c));
  EXPECT_NEAR(c.b, kBlue.b, 0.03);
  ASSERT_TRUE(s.at(15, 63.8, c));
  EXPECT_NEAR(c.r, kRed.r, 0.05);
  for (const Rgb& col : m.colors)
    for (int ch = 0; ch < 3; ++ch) {
      EXPECT_GE(col[ch], -1e-9);
      EXPECT_LE(col[ch], 1 + 1e-9);
    }
}

// No curves: one coarse mesh, 0 everywhere.
TEST(MeshDegenerate, NoCurvesIsBlack) {
  Document d = doc_of(40, 30, {});
  Mesh m = build_ok(d);
  ASSERT_TRUE(valid(m));
  for (const Rgb& c : m.colors) EXPECT_EQ(c, Rgb(0));
}

// Zero-length segments, duplicate points, curves partly or wholly outside,
// curves on the border: valid meshes, no error.
TEST(MeshDegenerate, DegenerateInput) {
  Curve zero = line({20, 20}, {20, 20}, kRed, kBlue);
  Curve dup;  // a cubic with repeated control points and a zero-length segment
  dup.points = {{10, 10}, {10, 10}, {40, 40}, {40, 40}, {40, 40}, {40, 40}, {40, 40}, {60, 10}, {60, 10}, {60, 10}};
  dup.left = {{0, kRed}};
  dup.right = {{0, kBlue}};
  Document d = doc_of(80, 60, {zero, dup, line({-50, 30}, {150, 35}, Rgb(0, 1, 0), Rgb(1, 0, 1)),
                               line({-50, -10}, {-10, -50}, kRed, kBlue), line({0, 0}, {80, 0}, kRed, kBlue),
                               line({80, 60}, {80, 0}, kRed, kBlue), line({10, 50}, {70, 50}, kRed, kBlue),
                               line({10, 50}, {70, 50}, kBlue, kRed), circle({40, 30}, 1e-4, kRed, kBlue)});
  Mesh m = build_ok(d);
  ASSERT_TRUE(valid(m));
  // The curve on the top border: its inside (right of a rightward curve) is blue.
  Sampler s(m);
  Rgb c;
  ASSERT_TRUE(s.at(40, 0.05, c));
  EXPECT_NEAR(c.b, kBlue.b, 0.02);
}

TEST(MeshDegenerate, BadOptionsAndCanvas) {
  Document d = doc_of(40, 30, {});
  MeshOptions o;
  o.flatten_tolerance = 0;
  EXPECT_EQ(build_mesh(d, o).error().code, ErrorCode::Argument);
  o = {};
  o.shape_bound = 0.3;
  EXPECT_EQ(build_mesh(d, o).error().code, ErrorCode::Argument);
  d.canvas.width = 0;
  EXPECT_EQ(build_mesh(d).error().code, ErrorCode::Argument);
}

// The size field: fine near curves, coarse far away.
TEST(MeshBuild, FineNearCurvesCoarseElsewhere) {
  Document d = doc_of(512, 512, {line({50, 256}, {200, 256}, kRed, kBlue)});
  const MeshOptions o;
  Mesh m = build_ok(d, o);
  ASSERT_TRUE(valid(m));
  double near_max = 0, far_max = 0;
  for (const auto& t : m.triangles) {
    const Vec2 c = (m.positions[t[0]] + m.positions[t[1]] + m.positions[t[2]]) / 3.0;
    double e = 0;
    for (int k = 0; k < 3; ++k) e = std::max(e, glm::length(m.positions[t[k]] - m.positions[t[(k + 1) % 3]]));
    const double dist = c.x < 50 ? glm::length(c - Vec2(50, 256)) : c.x > 200 ? glm::length(c - Vec2(200, 256)) : std::fabs(c.y - 256);
    if (dist < 2) near_max = std::max(near_max, e);
    if (dist > 200) far_max = std::max(far_max, e);
  }
  // near_curve_edge plus the size field's grid resolution (one cell).
  EXPECT_LE(near_max, 2 * o.near_curve_edge * 1.01);
  EXPECT_GE(far_max, 16);
  EXPECT_LE(far_max, 512.0 / 16 * 1.01);
  std::printf("size: %zu triangles, longest edge near the curve %.2f, far %.2f\n", m.triangles.size(), near_max,
              far_max);
}

// 200 random curve soups: never an error, never slow (under 5 s each; the
// slowest takes ~0.2 s in Release, ~1.7 s under ASan), always valid.
TEST(MeshFuzz, RandomCurveSoups) {
  // DCURVES_FUZZ_SEED / DCURVES_FUZZ_CASES widen the search by hand.
  const char* seed = std::getenv("DCURVES_FUZZ_SEED");
  const char* ncases = std::getenv("DCURVES_FUZZ_CASES");
  std::mt19937 rng(seed ? unsigned(std::atoi(seed)) : 12345u);
  std::uniform_real_distribution<double> u(0, 1);
  double slowest = 0;
  const int cases = ncases ? std::atoi(ncases) : 200;
  for (int cs = 0; cs < cases; ++cs) {
    const double W = 16 + 300 * u(rng), H = 16 + 300 * u(rng);
    std::vector<Curve> curves;
    const int n = int(u(rng) * 25);
    std::vector<Vec2> pool;
    auto pt = [&]() -> Vec2 {
      const double r = u(rng);
      if (!pool.empty() && r < 0.15) return pool[std::size_t(u(rng) * pool.size())];  // duplicate
      Vec2 p(-0.2 * W + 1.4 * W * u(rng), -0.2 * H + 1.4 * H * u(rng));
      if (r < 0.25) p.x = u(rng) < 0.5 ? 0 : W;  // on the border
      else if (r < 0.3) p.y = u(rng) < 0.5 ? 0 : H;
      else if (r < 0.35) p = glm::round(p);
      pool.push_back(p);
      return p;
    };
    for (int k = 0; k < n; ++k) {
      Curve c;
      const int segs = 1 + int(u(rng) * 4);
      c.points.push_back(pt());
      for (int sgi = 0; sgi < segs; ++sgi) {
        if (u(rng) < 0.1) {  // zero-length segment
          for (int q = 0; q < 3; ++q) c.points.push_back(c.points.back());
        } else {
          for (int q = 0; q < 3; ++q) c.points.push_back(pt());
        }
      }
      if (u(rng) < 0.2) {
        c.points.back() = c.points.front();
        c.closed = true;
      }
      c.left = {{0, Rgb(u(rng), u(rng), u(rng))}, {1, Rgb(u(rng), u(rng), u(rng))}};
      c.right = {{0, Rgb(u(rng), u(rng), u(rng))}};
      c.blur = {{0, 3 * u(rng)}};
      curves.push_back(c);
    }
    Document d = doc_of(W, H, curves);
    const double t0 = cpu_now();
    auto r = build_mesh(d);
    const double sec = seconds_since(t0);
    slowest = std::max(slowest, sec);
    ASSERT_TRUE(r.ok()) << "case " << cs << ": " << r.error().to_string();
    EXPECT_TRUE(valid(*r)) << "case " << cs;
    EXPECT_LT(sec, 5.0 * kSlowdown) << "case " << cs;
    for (const Rgb& c : r->colors)
      for (int ch = 0; ch < 3; ++ch) {
        ASSERT_GE(c[ch], -1e-6) << "case " << cs;
        ASSERT_LE(c[ch], 1 + 1e-6) << "case " << cs;
      }
  }
  std::printf("random soups: slowest case %.3f s\n", slowest);
}

// Stress (issue: robustness): soups of thousands of curves with coincident,
// reversed, near-parallel (shifted or turned by 1e-10..0.1), tangent and
// collinear-overlapping pieces, fans crossing at tiny angles and curves
// ending on or just off other curves (tests/mesh_soup.h). The fast kernel
// breaks a mesher precondition on every such soup, so this runs the exact
// rebuild; CI runs it under ASan too. Each must give a valid mesh with
// colours inside the range of the curves' colours.
void expect_soup_meshes(const Document& d, const char* what) {
  auto r = build_mesh(d);
  ASSERT_TRUE(r.ok()) << what << ": " << r.error().to_string();
  EXPECT_TRUE(valid(*r)) << what;
  for (const Rgb& c : r->colors)
    for (int ch = 0; ch < 3; ++ch) {
      ASSERT_GE(c[ch], -1e-6) << what;
      ASSERT_LE(c[ch], 1 + 1e-6) << what;
    }
  EXPECT_GT(r->triangles.size(), d.curves.size()) << what;
}

TEST(MeshStress, ThousandsOfLocalCurves) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(0, 1);
  // Extents up to 4% of the diagonal: ~40 000 vertices after the crossings,
  // the density of the largest 2008 files.
  const Document d = soup::make_soup(1024, 768, 2500, [&] { return u(rng); }, 0.04);
  expect_soup_meshes(d, "2500 local curves");
}

TEST(MeshStress, CurvesSpanningTheCanvas) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  const Document d = soup::make_soup(512, 512, 150, [&] { return u(rng); });
  expect_soup_meshes(d, "150 spanning curves");
}

TEST(MeshStress, SmallSoupsOfEveryKind) {
  // The fuzz target's sizes (tests/fuzz/fuzz_mesh_soup.cpp), 30 seeds.
  for (unsigned seed = 0; seed < 30; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0, 1);
    const double W = 8 + 200 * u(rng), H = 8 + 190 * u(rng);
    const Document d = soup::make_soup(W, H, 1 + std::size_t(24 * u(rng)), [&] { return u(rng); });
    expect_soup_meshes(d, ("seed " + std::to_string(seed)).c_str());
  }
}

// Crossings count against max_constraint_points: these 150 lines spanning
// the canvas cross 5 436 times (counted pairwise), over a limit of 2 000
// that their 300 end points alone are well under.
TEST(MeshLimit, CrossingsCountAsConstraintPoints) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Curve> lines;
  for (int k = 0; k < 150; ++k)
    lines.push_back(line({0, 512 * u(rng)}, {512, 512 * u(rng)}, kRed, kBlue));
  const Document d = doc_of(512, 512, lines);
  MeshOptions o;
  o.max_constraint_points = 2000;
  auto r = build_mesh(d, o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Limit) << r.error().to_string();
  EXPECT_NE(r.error().message.find("cross"), std::string::npos) << r.error().message;
  // The same lines are meshed under the default limit.
  auto ok = build_mesh(d);
  ASSERT_TRUE(ok.ok()) << ok.error().to_string();
  EXPECT_TRUE(valid(*ok));
}

// The size guard: more clipped constraint points than max_constraint_points
// is a Limit error before any triangulation (a curve of 10^6 segments used
// to run past 120 s and 7 GB); the bound itself is admitted.
TEST(MeshLimit, ConstraintPoints) {
  Curve c;
  c.points.push_back({1, 1});
  for (int k = 1; k <= 1000000; ++k) {  // a zig-zag of straight segments
    const Vec2 p(1 + 510.0 * k / 1000000, k % 2 ? 300.0 : 10.0);
    const Vec2 q = c.points.back();
    c.points.insert(c.points.end(), {q + (p - q) / 3.0, q + (p - q) * (2.0 / 3.0), p});
  }
  c.left = {{0, kRed}};
  c.right = {{0, kBlue}};
  const double t0 = cpu_now();
  auto r = build_mesh(doc_of(512, 512, {c}));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Limit) << r.error().to_string();
  EXPECT_NE(r.error().message.find("constraint points"), std::string::npos) << r.error().message;
  EXPECT_LT(seconds_since(t0), 5.0 * kSlowdown);
  // A closed square of straight segments flattens to its 4 corners and the
  // closing point: limit 5 builds, 4 refuses.
  Curve sq = line({8, 8}, {56, 8}, kRed, kBlue);
  for (Vec2 p : {Vec2(56, 56), Vec2(8, 56), Vec2(8, 8)}) {
    const Vec2 q = sq.points.back();
    sq.points.insert(sq.points.end(), {q + (p - q) / 3.0, q + (p - q) * (2.0 / 3.0), p});
  }
  sq.closed = true;
  const Document one = doc_of(64, 64, {sq});
  MeshOptions o;
  o.max_constraint_points = 5;
  auto ok = build_mesh(one, o);
  EXPECT_TRUE(ok.ok()) << ok.error().to_string();
  o.max_constraint_points = 4;
  auto lim = build_mesh(one, o);
  ASSERT_FALSE(lim.ok());
  EXPECT_EQ(lim.error().code, ErrorCode::Limit);
}

TEST(MeshText, RoundTrip) {
  Document d = doc_of(64, 48, {circle({32, 24}, 15, kBlue, kRed, 2), line({0, 5}, {64, 40}, Rgb(0.3), Rgb(0.7))});
  Mesh m = build_ok(d);
  const std::string t = write_mesh_text(m);
  EXPECT_EQ(t.rfind("dcurves-mesh 1\ncanvas 64 48\nvertices ", 0), 0u);
  auto back = read_mesh_text(t);
  ASSERT_TRUE(back.ok()) << back.error().to_string();
  ASSERT_EQ(back->positions.size(), m.positions.size());
  ASSERT_EQ(back->triangles, m.triangles);
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    EXPECT_NEAR(back->positions[v].x, m.positions[v].x, 5e-7);
    EXPECT_NEAR(back->colors[v].g, m.colors[v].g, 5e-7);
    EXPECT_NEAR(back->sigma[v], m.sigma[v], 5e-6);
  }
  EXPECT_EQ(write_mesh_text(*back), t);  // deterministic, a fixed point
}

// Any finite number survives the writer (fuzz_mesh_text found a 1e127 and a
// 2e-7 canvas written as 0, which the reader then rejected): vertex values in
// fixed point, the canvas exactly.
TEST(MeshText, ExtremeNumbersRoundTrip) {
  const std::string in = "dcurves-mesh 1\ncanvas 4.888e127 1e-3\nvertices 3\n-1.7e308 0 0 0 0 3e38\n"
                         "1e300 1 1e-9 -2.5 1 0\n0 1e-7 0.1234564 7 7 1e-30\ntriangles 1\n0 1 2\n";
  auto m = read_mesh_text(in);
  ASSERT_TRUE(m.ok()) << m.error().to_string();
  const std::string t = write_mesh_text(*m);
  auto back = read_mesh_text(t);
  ASSERT_TRUE(back.ok()) << back.error().to_string() << "\n" << t;
  EXPECT_EQ(back->canvas.width, m->canvas.width);
  EXPECT_EQ(back->canvas.height, 1e-3);
  auto tiny = read_mesh_text("dcurves-mesh 1\ncanvas .000000204457261 4\nvertices 0\ntriangles 0\n");
  ASSERT_TRUE(tiny.ok()) << tiny.error().to_string();
  auto tiny_back = read_mesh_text(write_mesh_text(*tiny));
  ASSERT_TRUE(tiny_back.ok()) << tiny_back.error().to_string();
  EXPECT_EQ(tiny_back->canvas.width, 2.04457261e-7);
  EXPECT_EQ(back->positions[0].x, -1.7e308);
  EXPECT_EQ(back->positions[1].x, 1e300);
  EXPECT_FLOAT_EQ(back->sigma[0], 3e38f);
  EXPECT_EQ(back->positions[2].y, 0);  // below 6 decimals
  EXPECT_EQ(back->colors[2].r, 0.123456);
  EXPECT_EQ(write_mesh_text(*back), t);
}

TEST(MeshText, ReaderErrors) {
  struct Case {
    const char* text;
    ErrorCode code;
    int line;
  };
  const Case cases[] = {
      {"", ErrorCode::Parse, 1},
      {"dcurves-mesh 2\n", ErrorCode::Unsupported, 1},
      {"dcurves-mesh 1\ncanvas 0 5\n", ErrorCode::Invalid, 2},
      {"dcurves-mesh 1\ncanvas 4 4\nvertices 99999999999\n", ErrorCode::Limit, 3},
      {"dcurves-mesh 1\ncanvas 4 4\nvertices 1\n0 0 nan 0 0 0\n", ErrorCode::Parse, 4},
      {"dcurves-mesh 1\ncanvas 4 4\nvertices 1\n0 0 0 0 0\n", ErrorCode::Parse, 4},
      {"dcurves-mesh 1\ncanvas 4 4\nvertices 1\n0 0 0 0 0 -1\n", ErrorCode::Invalid, 4},
      {"dcurves-mesh 1\ncanvas 4 4\nvertices 1\n0 0 0 0 0 1e39\n", ErrorCode::Parse, 4},  // sigma: a float
      {"dcurves-mesh 1\ncanvas 4 4\nvertices 1\n0 0 0 0 0 0\ntriangles 1\n0 0 1\n", ErrorCode::Invalid, 6},
      {"dcurves-mesh 1\ncanvas 4 4\nvertices 2\n0 0 0 0 0 0\n", ErrorCode::Parse, 5},
      {"dcurves-mesh 1\ncanvas 4 4\nvertices 0\ntriangles 0\nextra\n", ErrorCode::Parse, 5},
  };
  for (const Case& c : cases) {
    auto r = read_mesh_text(c.text, "m.txt");
    ASSERT_FALSE(r.ok()) << c.text;
    EXPECT_EQ(r.error().code, c.code) << c.text << " -> " << r.error().to_string();
    EXPECT_EQ(r.error().line, c.line) << c.text << " -> " << r.error().to_string();
    EXPECT_EQ(r.error().file, "m.txt");
  }
  auto ok = read_mesh_text("# comment\ndcurves-mesh 1\r\ncanvas 4 4\nvertices 3\n0 0 0 0 0 0\n4 0 1 1 1 0\n0 4 .5 .5 .5 1e-3\n\ntriangles 1\n0 1 2\n");
  ASSERT_TRUE(ok.ok()) << ok.error().to_string();
  EXPECT_EQ(ok->triangles.size(), 1u);
}

// Pixels of a W-wide raster of `doc` within `r` output px of a curve (each
// cubic sampled every 1/4 output px; a disc marked around each sample).
static std::vector<char> near_curves(const Document& doc, int W, int H, double r) {
  std::vector<char> m(std::size_t(W) * H, 0);
  const double s = W / doc.canvas.width;
  const int ir = int(std::ceil(r));
  for (const Curve& cv : doc.curves)
    for (std::size_t i = 0; i < cv.segment_count(); ++i) {
      const auto c = cv.segment(i);
      const double len = s * (glm::length(c[1] - c[0]) + glm::length(c[2] - c[1]) + glm::length(c[3] - c[2]));
      const int n = std::min(1 << 20, 1 + int(4 * len));
      for (int k = 0; k <= n; ++k) {
        const Vec2 p = bezier_point(c, double(k) / n) * s;
        for (int di = -ir; di <= ir; ++di)
          for (int dj = -ir; dj <= ir; ++dj) {
            const int i0 = int(std::floor(p.y)) + di, j0 = int(std::floor(p.x)) + dj;
            if (i0 < 0 || j0 < 0 || i0 >= H || j0 >= W) continue;
            if (std::hypot(j0 + 0.5 - p.x, i0 + 0.5 - p.y) <= r) m[std::size_t(i0) * W + j0] = 1;
          }
      }
    }
  return m;
}

// The solve against the multigrid renderer, both sharp (no blur) at 512 px
// wide, on every peer file; the pixels are point-sampled from the mesh by
// this test's own sampler, not by mesh/raster_mesh.cpp.
//
// The two models differ by design. The raster renderer (thesis §2.2.1,
// spec/format.md §14.1) puts each side's colour sources d output px beside
// the curve and bridges the 2d px gap with the gradient constraint; the FEM
// fixes the colours on the curve itself. They agree as d -> 0, so the check
// uses d = 1 output px, the raster renderer's closest approximation of
// exact Dirichlet values on the curve; the default d = 3 is reported too.
// Figures (Release, this mesh: PSNR at d = 1 / d = 3):
//   zephyr 30.8 / 27.6, lady_bug 37.3 / 35.7, poivron 37.9 / 37.2,
//   face 34.6 / 33.4, fish 37.8 / 36.1 dB.
// Where they still differ at d = 1 (the "near" share printed below: most
// of the squared error lies within 2 px of a curve):
//  - every sharp curve: a step at the curve in the FEM, a 2d px ramp
//    between the source rows in the raster, and the point-sampled step
//    lands a pixel either way along the curve;
//  - thin shapes (zephyr's eyebrows and iris rings, curves closer than 2d):
//    the raster's sources of one curve fall on or past its neighbour and the
//    stencil test drops them, so the thin band takes a mix of colours; the
//    FEM keeps each side exact;
//  - crossings, T-junctions and free ends: the FEM fixes a crossing to the
//    mean of the facing sides and lets the jump fade out around a free end
//    (sqrt singularity); the raster's sources stop short of the tip;
//  - between close curves the d px offset moves the boundary values and
//    with them the whole smooth region in between (zephyr's hood folds),
//    which is why zephyr gains 3 dB from d = 3 to d = 1.
// Blur is not in this test: MeshPeer.RenderFemMatchesMultigrid in
// test_mesh_outputs.cpp compares the blurred renders.
TEST(MeshPeer, SolveMatchesMultigrid) {
  auto dir = dcurves::testing::peer_samples_dir();
  if (dir.empty()) GTEST_SKIP() << "peer samples (../shared/peer-samples/orzan2008) absent";
  const auto out = dcurves::testing::temp_dir();
  for (const char* name : {"zephyr.xml", "lady_bug.xml", "poivron.xml", "face.xml", "fish.xml"}) {
    auto doc = load_document((dir / name).string());
    ASSERT_TRUE(doc.ok()) << doc.error().to_string();
    const double t0 = cpu_now();
    auto r = build_mesh(*doc);
    const double sec = seconds_since(t0);
    ASSERT_TRUE(r.ok()) << r.error().to_string();
    const Mesh& m = *r;
    ASSERT_TRUE(valid(m)) << name;
    Sampler s(m);
    const Image fe = s.raster(512);
    const std::vector<char> near = near_curves(*doc, fe.width, fe.height, 2);
    double p[2], near_share = 0, p_away = 0;
    for (int k = 0; k < 2; ++k) {
      RenderOptions o;
      o.blur = false;
      o.width = 512;
      o.offset = k == 0 ? 1 : 3;
      auto mg = render(*doc, o);
      ASSERT_TRUE(mg.ok()) << mg.error().to_string();
      ASSERT_EQ(fe.height, mg->height);
      p[k] = psnr(fe, *mg);
      if (k == 0) {
        const std::string diff = write_diff(fe, *mg, out, name, 10);
        EXPECT_GE(p[0], 30.0) << name << " diff: " << diff;
        double e_near = 0, e_away = 0;
        std::size_t n_away = 0;
        for (std::size_t q = 0; q < near.size(); ++q) {
          double e = 0;
          for (int c = 0; c < 3; ++c) {
            const double d = std::clamp(double(fe.rgb[3 * q + c]), 0.0, 1.0) -
                             std::clamp(double(mg->rgb[3 * q + c]), 0.0, 1.0);
            e += d * d;
          }
          (near[q] ? e_near : e_away) += e;
          n_away += !near[q];
        }
        near_share = e_near / std::max(1e-300, e_near + e_away);
        p_away = e_away > 0 ? 10 * std::log10(3.0 * double(n_away) / e_away) : 200;
      }
    }
    std::size_t n_near = 0;
    for (char c : near) n_near += c;
    std::printf("%s: %zu curves, %zu vertices, %zu triangles, build+solve %.1f ms; PSNR vs multigrid "
                "%.2f dB (d = 1), %.2f dB (d = 3); d = 1: %.0f%% of the squared error on the %.0f%% of "
                "pixels within 2 px of a curve, %.2f dB elsewhere\n",
                name, doc->curves.size(), m.positions.size(), m.triangles.size(), sec * 1e3, p[0], p[1],
                100 * near_share, 100.0 * double(n_near) / double(near.size()), p_away);
  }
}

// A 2008 file of 2,112 curves crossing at many tiny angles (a subset of a
// 3,906-curve file) crashed the mesher: the fast kernel's rounded midpoint
// of a constrained edge fell outside both faces of the edge. Now a valid
// mesh, rebuilt with exact constructions, that matches the multigrid solve
// like the other peer files (sharp, 512 px, d = 1; measured 35.2 dB).
TEST(MeshPeer, CrossingCurvesFile) {
  const auto file =
      dcurves::testing::source_dir().parent_path() / "shared/peer-samples/orzan2008-crash/mesh-crash.xml";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << file << " absent";
  auto doc = load_document(file.string());
  ASSERT_TRUE(doc.ok()) << doc.error().to_string();
  const double t0 = cpu_now();
  auto r = build_mesh(*doc);
  const double sec = seconds_since(t0);
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  ASSERT_TRUE(valid(*r));
  const Image fe = Sampler(*r).raster(512);
  RenderOptions o;
  o.blur = false;
  o.width = 512;
  o.offset = 1;
  auto mg = render(*doc, o);
  ASSERT_TRUE(mg.ok()) << mg.error().to_string();
  ASSERT_EQ(fe.height, mg->height);
  const double p = psnr(fe, *mg);
  write_diff(fe, *mg, dcurves::testing::temp_dir(), "mesh-crash.xml", 10);
  std::printf("mesh-crash.xml: %zu curves, %zu vertices, %zu triangles, build+solve %.1f ms; PSNR vs multigrid "
              "%.2f dB (d = 1)\n",
              doc->curves.size(), r->positions.size(), r->triangles.size(), sec * 1e3, p);
  EXPECT_GE(p, 30.0);
}
