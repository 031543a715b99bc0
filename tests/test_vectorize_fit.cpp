// SPDX-License-Identifier: GPL-3.0-or-later
// fit_chain (vectorize/fit.cpp): Potrace-style fitting of open and closed
// chains, checked against the real potrace program on binary images, on
// synthetic edge chains, and on degenerate and random input.
#include <dcurves/vectorize/fit.h>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cctype>
#include <functional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "testing.h"

namespace dcurves {
namespace {

namespace dt = dcurves::testing;

constexpr double kPi = 3.14159265358979323846;

// --- curve helpers ----------------------------------------------------------

int segments(const FittedCurve& c) { return static_cast<int>(c.points.size() - 1) / 3; }

Vec2 bez(const std::vector<Vec2>& p, std::size_t k, double t) {
  const double s = 1 - t;
  return s * s * s * p[3 * k] + 3 * s * s * t * p[3 * k + 1] + 3 * s * t * t * p[3 * k + 2] +
         t * t * t * p[3 * k + 3];
}

// A dense polyline through a 3n+1 Bézier point list (about `step` px apart).
std::vector<Vec2> sample(const std::vector<Vec2>& p, double step = 0.1) {
  std::vector<Vec2> out{p[0]};
  for (std::size_t k = 0; 3 * k + 3 < p.size(); ++k) {
    const double len = glm::distance(p[3 * k], p[3 * k + 1]) +
                       glm::distance(p[3 * k + 1], p[3 * k + 2]) +
                       glm::distance(p[3 * k + 2], p[3 * k + 3]);
    const int n = std::max(4, static_cast<int>(std::ceil(len / step)));
    for (int i = 1; i <= n; ++i) out.push_back(bez(p, k, static_cast<double>(i) / n));
  }
  return out;
}

double dist_to_segment(const Vec2& q, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double l2 = glm::dot(ab, ab);
  const double t = l2 > 0 ? std::clamp(glm::dot(q - a, ab) / l2, 0.0, 1.0) : 0.0;
  return glm::distance(q, a + t * ab);
}

double dist_to_polylines(const Vec2& q, const std::vector<std::vector<Vec2>>& lines) {
  double best = 1e300;
  for (const auto& l : lines) {
    if (l.size() == 1) best = std::min(best, glm::distance(q, l[0]));
    for (std::size_t i = 0; i + 1 < l.size(); ++i)
      best = std::min(best, dist_to_segment(q, l[i], l[i + 1]));
  }
  return best;
}

// max over points q of a of the distance from q to b; *where = that q.
double directed_hausdorff(const std::vector<std::vector<Vec2>>& a,
                          const std::vector<std::vector<Vec2>>& b, Vec2* where = nullptr) {
  double worst = 0;
  for (const auto& l : a)
    for (const Vec2& q : l) {
      const double d = dist_to_polylines(q, b);
      if (d > worst) {
        worst = d;
        if (where) *where = q;
      }
    }
  return worst;
}

bool all_finite(const FittedCurve& c) {
  for (const Vec2& p : c.points)
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return false;
  return true;
}

// --- bitmaps, boundary tracing, potrace ---------------------------------------

struct Bitmap {
  int w = 0, h = 0;
  std::vector<std::uint8_t> px;  // 1 = black
  bool black(int c, int r) const {
    return c >= 0 && r >= 0 && c < w && r < h && px[static_cast<std::size_t>(r) * w + c];
  }
};

// Pixel (c, r) is black when its centre (c + 1/2, r + 1/2) is inside.
Bitmap rasterize(int w, int h, const std::function<bool(double, double)>& inside) {
  Bitmap bm{w, h, std::vector<std::uint8_t>(static_cast<std::size_t>(w) * h, 0)};
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) bm.px[static_cast<std::size_t>(r) * w + c] = inside(c + 0.5, r + 0.5);
  return bm;
}

bool in_polygon(const std::vector<Vec2>& poly, double x, double y) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec2 &a = poly[i], &b = poly[j];
    if ((a.y > y) != (b.y > y) && x < (b.x - a.x) * (y - a.y) / (b.y - a.y) + a.x) in = !in;
  }
  return in;
}

void write_pbm(const dt::fs::path& path, const Bitmap& bm) {
  std::ostringstream s;
  s << "P1\n" << bm.w << " " << bm.h << "\n";
  for (int r = 0; r < bm.h; ++r) {
    for (int c = 0; c < bm.w; ++c) s << (bm.black(c, r) ? "1 " : "0 ");
    s << "\n";
  }
  dt::write_text(path, s.str());
}

// Closed boundary paths on the pixel-corner lattice (unit axis steps, every
// lattice point listed), black on the walker's right (y down); at an ambiguous
// (diagonal) vertex the path keeps the black pixels together, like potrace's
// -z black.
std::vector<std::vector<Vec2>> trace_boundaries(const Bitmap& bm) {
  std::vector<std::uint8_t> used(static_cast<std::size_t>(bm.w) * bm.h, 0);
  std::vector<std::vector<Vec2>> paths;
  auto pixel_at = [&](int vx, int vy, int dx, int dy, int sx, int sy) {
    // Pixel whose centre is v + d/2 + side/2.
    const double cx = vx + 0.5 * dx + 0.5 * sx, cy = vy + 0.5 * dy + 0.5 * sy;
    return bm.black(static_cast<int>(std::floor(cx)), static_cast<int>(std::floor(cy)));
  };
  for (int r = 0; r < bm.h; ++r)
    for (int c = 0; c < bm.w; ++c) {
      if (!bm.black(c, r) || bm.black(c, r - 1) || used[static_cast<std::size_t>(r) * bm.w + c])
        continue;
      std::vector<Vec2> path;
      int x = c, y = r, dx = 1, dy = 0;
      do {
        path.emplace_back(x, y);
        if (dx == 1 && dy == 0) used[static_cast<std::size_t>(y) * bm.w + x] = 1;
        x += dx;
        y += dy;
        const int lx = dy, ly = -dx;   // left of the heading
        const int rx = -dy, ry = dx;   // right of the heading
        if (pixel_at(x, y, dx, dy, lx, ly)) {
          dx = lx, dy = ly;  // black ahead-left: turn left
        } else if (!pixel_at(x, y, dx, dy, rx, ry)) {
          dx = rx, dy = ry;  // white ahead-right: turn right
        }
      } while (!(x == c && y == r && dx == 1 && dy == 0));
      paths.push_back(std::move(path));
    }
  return paths;
}

struct PotraceOutput {
  std::vector<std::vector<Vec2>> curves;  // 3n+1 Bézier points each, pixel coords
  int segments = 0;
};

// Parses potrace's SVG: one <g transform="translate(tx,ty) scale(sx,sy)"> with
// <path d="..."> elements of M/m, C/c, L/l, Z/z commands.
PotraceOutput parse_potrace_svg(const std::string& svg) {
  PotraceOutput out;
  double tx = 0, ty = 0, sx = 1, sy = 1;
  const auto tp = svg.find("translate(");
  if (tp != std::string::npos) std::sscanf(svg.c_str() + tp, "translate(%lf,%lf)", &tx, &ty);
  const auto sp = svg.find("scale(");
  if (sp != std::string::npos) std::sscanf(svg.c_str() + sp, "scale(%lf,%lf)", &sx, &sy);
  auto map = [&](Vec2 p) { return Vec2(tx + sx * p.x, ty + sy * p.y); };
  std::size_t pos = 0;
  while ((pos = svg.find(" d=\"", pos)) != std::string::npos) {
    pos += 4;
    const std::size_t end = svg.find('"', pos);
    const std::string d = svg.substr(pos, end - pos);
    pos = end;
    std::size_t i = 0;
    char cmd = 0;
    Vec2 cur(0, 0), start(0, 0);
    std::vector<Vec2>* curve = nullptr;
    auto skip = [&] {
      while (i < d.size() && (d[i] == ' ' || d[i] == ',' || d[i] == '\n' || d[i] == '\r' || d[i] == '\t')) ++i;
    };
    auto number = [&] {
      skip();
      char* e = nullptr;
      const double v = std::strtod(d.c_str() + i, &e);
      i = static_cast<std::size_t>(e - d.c_str());
      return v;
    };
    auto close = [&] {
      if (curve && glm::distance(cur, start) > 1e-9) {
        curve->push_back(map(cur + (start - cur) / 3.0));
        curve->push_back(map(cur + 2.0 * (start - cur) / 3.0));
        curve->push_back(map(start));
        ++out.segments;
      }
      cur = start;
    };
    for (;;) {
      skip();
      if (i >= d.size()) break;
      if (std::isalpha(static_cast<unsigned char>(d[i]))) cmd = d[i++];
      const bool rel = std::islower(static_cast<unsigned char>(cmd));
      const Vec2 base = rel ? cur : Vec2(0, 0);
      switch (std::tolower(static_cast<unsigned char>(cmd))) {
        case 'm': {
          const double x = number(), y = number();
          cur = base + Vec2(x, y);
          start = cur;
          out.curves.push_back({map(cur)});
          curve = &out.curves.back();
          cmd = rel ? 'l' : 'L';
          break;
        }
        case 'l': {
          const double x = number(), y = number();
          const Vec2 p = base + Vec2(x, y);
          curve->push_back(map(cur + (p - cur) / 3.0));
          curve->push_back(map(cur + 2.0 * (p - cur) / 3.0));
          curve->push_back(map(p));
          cur = p;
          ++out.segments;
          break;
        }
        case 'c': {
          Vec2 q[3];
          for (auto& v : q) {
            const double x = number(), y = number();
            v = base + Vec2(x, y);
          }
          for (const auto& v : q) curve->push_back(map(v));
          cur = q[2];
          ++out.segments;
          break;
        }
        case 'z':
          close();
          break;
        default:
          ADD_FAILURE() << "unexpected path command " << cmd;
          return out;
      }
    }
  }
  return out;
}

// Traces `bm` with potrace (-a 1 -O 0.2, its defaults) and with our boundary
// tracer + fit_chain, and compares the curves.
void compare_with_potrace(const std::string& name, const Bitmap& bm) {
  if (!dt::have_program("potrace")) GTEST_SKIP() << "potrace is not installed";
  const auto dir = dt::temp_dir();
  write_pbm(dir / "in.pbm", bm);
  std::string log;
  const int rc = dt::run_command("potrace -b svg -z black -t 0 -a 1 -O 0.2 -u 100 -o " +
                                     dt::quote((dir / "out.svg").string()) + " " +
                                     dt::quote((dir / "in.pbm").string()),
                                 &log);
  ASSERT_EQ(rc, 0) << log;
  const PotraceOutput ref = parse_potrace_svg(dt::read_text(dir / "out.svg"));
  ASSERT_FALSE(ref.curves.empty());

  const auto paths = trace_boundaries(bm);
  std::vector<std::vector<Vec2>> ours, theirs;
  int our_segments = 0;
  for (const auto& path : paths) {
    auto fc = fit_chain(path, true);
    ASSERT_TRUE(fc.ok()) << fc.error().to_string();
    ASSERT_TRUE(fc->closed);
    EXPECT_EQ(fc->points.front(), fc->points.back());
    our_segments += segments(*fc);
    ours.push_back(sample(fc->points));
  }
  for (const auto& c : ref.curves) theirs.push_back(sample(c));
  EXPECT_EQ(ours.size(), theirs.size());
  Vec2 w1(0, 0), w2(0, 0);
  const double h1 = directed_hausdorff(ours, theirs, &w1), h2 = directed_hausdorff(theirs, ours, &w2);
  const double h = std::max(h1, h2);
  const Vec2 at = h1 >= h2 ? w1 : w2;
  std::printf("[ potrace ] %-8s hausdorff %.3f px (at %.1f,%.1f), segments ours %d potrace %d\n",
              name.c_str(), h, at.x, at.y, our_segments, ref.segments);
  EXPECT_LE(h, 1.0) << name;
  EXPECT_LE(our_segments, 1.5 * ref.segments) << name;
}

TEST(FitPotrace, Disc) {
  compare_with_potrace("disc", rasterize(64, 64, [](double x, double y) {
                         return (x - 32) * (x - 32) + (y - 31) * (y - 31) <= 20.3 * 20.3;
                       }));
}

TEST(FitPotrace, Square) {
  compare_with_potrace("square", rasterize(64, 64, [](double x, double y) {
                         return x >= 14 && x < 46 && y >= 18 && y < 50;
                       }));
}

TEST(FitPotrace, RotatedRectangle) {
  compare_with_potrace("rotrect", rasterize(80, 64, [](double x, double y) {
                         const double a = 30 * kPi / 180, dx = x - 40, dy = y - 32;
                         const double u = std::cos(a) * dx + std::sin(a) * dy;
                         const double v = -std::sin(a) * dx + std::cos(a) * dy;
                         return std::abs(u) <= 24 && std::abs(v) <= 11;
                       }));
}

TEST(FitPotrace, LShape) {
  const std::vector<Vec2> poly{{10, 10}, {52, 10}, {52, 25}, {27, 25}, {27, 55}, {10, 55}};
  compare_with_potrace("lshape", rasterize(64, 64, [&](double x, double y) {
                         return in_polygon(poly, x, y);
                       }));
}

TEST(FitPotrace, RingWithHole) {
  compare_with_potrace("ring", rasterize(64, 64, [](double x, double y) {
                         const double r2 = (x - 32) * (x - 32) + (y - 32) * (y - 32);
                         return r2 <= 26.0 * 26.0 && r2 >= 13.0 * 13.0;
                       }));
}

TEST(FitPotrace, Star) {
  std::vector<Vec2> star;
  for (int i = 0; i < 10; ++i) {
    const double a = -kPi / 2 + i * kPi / 5, r = i % 2 ? 13 : 32;
    star.emplace_back(40 + r * std::cos(a), 42 + r * std::sin(a));
  }
  compare_with_potrace("star", rasterize(80, 80, [&](double x, double y) {
                         return in_polygon(star, x, y);
                       }));
}

// --- open chains ------------------------------------------------------------

// An 8-connected digital line (Bresenham) from a to b.
std::vector<Vec2> digital_line(glm::ivec2 a, glm::ivec2 b) {
  std::vector<Vec2> out;
  const int dx = std::abs(b.x - a.x), dy = -std::abs(b.y - a.y);
  const int sx = a.x < b.x ? 1 : -1, sy = a.y < b.y ? 1 : -1;
  int err = dx + dy;
  for (glm::ivec2 p = a;;) {
    out.emplace_back(p.x, p.y);
    if (p == b) break;
    const int e2 = 2 * err;
    if (e2 >= dy) err += dy, p.x += sx;
    if (e2 <= dx) err += dx, p.y += sy;
  }
  return out;
}

// Pixel centres of a digitized arc, as a thin 8-connected chain.
std::vector<Vec2> digital_arc(Vec2 c, double r, double a0, double a1) {
  std::vector<Vec2> px;
  for (int i = 0; i <= 20000; ++i) {
    const double a = a0 + (a1 - a0) * i / 20000.0;
    const Vec2 p(std::round(c.x + r * std::cos(a)), std::round(c.y + r * std::sin(a)));
    if (px.empty() || p != px.back()) px.push_back(p);
  }
  std::vector<Vec2> thin;  // drop the corner pixel of 4-connected turns
  for (std::size_t i = 0; i < px.size(); ++i) {
    if (!thin.empty() && i + 1 < px.size() && std::abs(px[i + 1].x - thin.back().x) <= 1 &&
        std::abs(px[i + 1].y - thin.back().y) <= 1)
      continue;
    thin.push_back(px[i]);
  }
  return thin;
}

TEST(FitOpen, DigitalStraightLineIsOneSegment) {
  const auto chain = digital_line({3, 5}, {61, 23});
  ASSERT_GT(chain.size(), 50u);
  const auto fc = fit_chain(chain, false);
  ASSERT_TRUE(fc.ok());
  EXPECT_FALSE(fc->closed);
  EXPECT_EQ(segments(*fc), 1);
  EXPECT_EQ(fc->points.front(), chain.front());
  EXPECT_EQ(fc->points.back(), chain.back());
  EXPECT_EQ(fc->corners, 0);
}

TEST(FitOpen, DigitizedArcFollowsTrueArc) {
  const Vec2 c(50, 50);
  const double r = 30;
  const auto chain = digital_arc(c, r, 0, 2 * kPi / 3);
  const auto fc = fit_chain(chain, false);
  ASSERT_TRUE(fc.ok());
  EXPECT_EQ(fc->points.front(), chain.front());
  EXPECT_EQ(fc->points.back(), chain.back());
  double worst = 0;
  for (const Vec2& p : sample(fc->points)) worst = std::max(worst, std::abs(glm::distance(p, c) - r));
  // The chain's end pixels themselves are up to ~0.7 px off the true arc.
  EXPECT_LE(worst, 0.8);
  // ... and the curve covers the whole arc.
  std::vector<Vec2> truth;
  for (int i = 0; i <= 400; ++i) {
    const double a = 2 * kPi / 3 * i / 400.0;
    truth.push_back(c + r * Vec2(std::cos(a), std::sin(a)));
  }
  EXPECT_LE(directed_hausdorff({truth}, {sample(fc->points)}), 1.0);
  EXPECT_LE(segments(*fc), 4);
  EXPECT_EQ(fc->corners, 0);
  std::printf("[ arc ] %zu points -> %d segments, max deviation %.3f px\n", chain.size(),
              segments(*fc), worst);
}

// Sub-pixel input (points exactly on a circle, 1 px apart): the fitted curve
// stays within about the tolerance of the circle, and a smaller tolerance
// follows it more closely.
TEST(FitOpen, ToleranceBoundsTheDeviationOfSubpixelPoints) {
  const Vec2 c(60, 60);
  const double r = 40;
  std::vector<Vec2> chain;
  for (int i = 0; i <= 120; ++i) {
    const double a = kPi * i / 120.0;  // arc length π·40/120 ≈ 1.05 px per step
    chain.push_back(c + r * Vec2(std::cos(a), std::sin(a)));
  }
  double prev = 1e9;
  for (double tol : {0.5, 0.25, 0.1}) {
    FitOptions o;
    o.tolerance = tol;
    o.opttolerance = 0.4 * tol;
    const auto fc = fit_chain(chain, false, o);
    ASSERT_TRUE(fc.ok());
    double worst = 0;
    for (const Vec2& p : sample(fc->points)) worst = std::max(worst, std::abs(glm::distance(p, c) - r));
    // The box is L∞: up to √2·tol away along a diagonal.
    EXPECT_LE(worst, 1.5 * tol) << "tolerance " << tol;
    EXPECT_LT(worst, prev) << "tolerance " << tol;
    prev = worst;
  }
  FitOptions bad;
  bad.tolerance = 0;
  EXPECT_FALSE(fit_chain(chain, false, bad).ok());
}

TEST(FitOpen, SharpCornerIsKept) {
  std::vector<Vec2> chain;
  for (int x = 0; x <= 20; ++x) chain.emplace_back(x, 0);
  for (int y = 1; y <= 20; ++y) chain.emplace_back(20, y);
  const auto fc = fit_chain(chain, false);
  ASSERT_TRUE(fc.ok());
  EXPECT_GE(fc->corners, 1);
  double best = 1e9;
  for (const Vec2& p : sample(fc->points)) best = std::min(best, glm::distance(p, Vec2(20, 0)));
  EXPECT_LE(best, 1.0);
  EXPECT_EQ(fc->points.front(), chain.front());
  EXPECT_EQ(fc->points.back(), chain.back());
}

TEST(FitOpen, AlphamaxZeroMakesEveryJointACorner) {
  const auto chain = digital_arc({50, 50}, 30, 0, 2 * kPi / 3);
  FitOptions opt;
  opt.alphamax = 0;
  const auto fc = fit_chain(chain, false, opt);
  ASSERT_TRUE(fc.ok());
  EXPECT_GE(fc->corners, 3);
  EXPECT_EQ(fc->corners, segments(*fc) - 1);  // every joint
  for (int k = 0; k < segments(*fc); ++k) {  // and every segment straight
    const Vec2 a = fc->points[3 * k], b = fc->points[3 * k + 3];
    EXPECT_LT(dist_to_segment(fc->points[3 * k + 1], a, b), 1e-9);
    EXPECT_LT(dist_to_segment(fc->points[3 * k + 2], a, b), 1e-9);
  }
}

TEST(FitOpen, LargeAlphamaxMakesSmoothCurve) {
  std::vector<Vec2> chain;  // a square-ish spiral: sharp turns everywhere
  for (int x = 0; x <= 20; ++x) chain.emplace_back(x, 0);
  for (int y = 1; y <= 20; ++y) chain.emplace_back(20, y);
  for (int x = 19; x >= 5; --x) chain.emplace_back(x, 20);
  FitOptions opt;
  opt.alphamax = 1.3334;
  const auto fc = fit_chain(chain, false, opt);
  ASSERT_TRUE(fc.ok());
  EXPECT_EQ(fc->corners, 0);
  EXPECT_GE(segments(*fc), 2);
  for (int k = 1; k < segments(*fc); ++k) {  // G1 at every joint
    const Vec2 in = fc->points[3 * k] - fc->points[3 * k - 1];
    const Vec2 out = fc->points[3 * k + 1] - fc->points[3 * k];
    EXPECT_NEAR(in.x * out.y - in.y * out.x, 0.0, 1e-6 * glm::length(in) * glm::length(out));
    EXPECT_GT(glm::dot(in, out), 0.0);
  }
  // The default alphamax keeps the two right angles as corners.
  const auto sharp = fit_chain(chain, false);
  ASSERT_TRUE(sharp.ok());
  EXPECT_EQ(sharp->corners, 2);
}

TEST(FitOpen, OpticurveReducesSegments) {
  const auto arc = digital_arc({60, 60}, 45, 0.2, 2.6);
  FitOptions off;
  off.opticurve = false;
  const auto a = fit_chain(arc, false), b = fit_chain(arc, false, off);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_GT(segments(*b), segments(*a));
  // Closed lattice paths too.
  const auto paths = trace_boundaries(rasterize(64, 64, [](double x, double y) {
    return (x - 32) * (x - 32) + (y - 32) * (y - 32) <= 25.0 * 25.0;
  }));
  ASSERT_EQ(paths.size(), 1u);
  const auto c = fit_chain(paths[0], true), d = fit_chain(paths[0], true, off);
  ASSERT_TRUE(c.ok() && d.ok());
  EXPECT_GE(segments(*d), segments(*c));
  EXPECT_GT(segments(*d), segments(*c));
}

// --- degenerate input, layout -------------------------------------------------

TEST(FitDegenerate, TooFewPointsIsArgumentError) {
  for (std::size_t n : {0u, 1u}) {
    const auto fc = fit_chain(std::vector<Vec2>(n, Vec2(3, 4)), false);
    ASSERT_FALSE(fc.ok());
    EXPECT_EQ(fc.error().code, ErrorCode::Argument);
    EXPECT_FALSE(fit_chain(std::vector<Vec2>(n, Vec2(3, 4)), true).ok());
  }
}

TEST(FitDegenerate, BadValuesAreArgumentErrors) {
  const std::vector<Vec2> ok{{0, 0}, {1, 1}, {2, 2}};
  FitOptions bad;
  bad.alphamax = std::nan("");
  EXPECT_EQ(fit_chain(ok, false, bad).error().code, ErrorCode::Argument);
  bad = {};
  bad.opttolerance = -1;
  EXPECT_EQ(fit_chain(ok, false, bad).error().code, ErrorCode::Argument);
  const std::vector<Vec2> inf{{0, 0}, {INFINITY, 1}};
  EXPECT_EQ(fit_chain(inf, false).error().code, ErrorCode::Argument);
}

TEST(FitDegenerate, TwoPointsAreOneStraightSegment) {
  const Vec2 a(1, 2), b(7, 5);
  const auto fc = fit_chain({a, b}, false);
  ASSERT_TRUE(fc.ok());
  ASSERT_EQ(fc->points.size(), 4u);
  EXPECT_EQ(fc->points[0], a);
  EXPECT_NEAR(glm::distance(fc->points[1], a + (b - a) / 3.0), 0, 1e-12);
  EXPECT_NEAR(glm::distance(fc->points[2], a + 2.0 * (b - a) / 3.0), 0, 1e-12);
  EXPECT_EQ(fc->points[3], b);
}

TEST(FitDegenerate, DuplicatesAreIgnored) {
  const auto arc = digital_arc({20, 20}, 15, 0, 2.0);
  std::vector<Vec2> dup;
  for (const Vec2& p : arc)
    for (int k = 0; k < 3; ++k) dup.push_back(p);
  const auto a = fit_chain(arc, false), b = fit_chain(dup, false);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->points, b->points);
  // All points identical: a degenerate but valid curve.
  const auto same = fit_chain(std::vector<Vec2>(5, Vec2(2, 3)), false);
  ASSERT_TRUE(same.ok());
  EXPECT_EQ(same->points.size(), 4u);
  // A closed chain that repeats its first point at the end.
  auto closed = trace_boundaries(rasterize(20, 20, [](double x, double y) {
    return (x - 10) * (x - 10) + (y - 10) * (y - 10) < 49;
  }))[0];
  const auto c1 = fit_chain(closed, true);
  closed.push_back(closed.front());
  const auto c2 = fit_chain(closed, true);
  ASSERT_TRUE(c1.ok() && c2.ok());
  EXPECT_EQ(c1->points, c2->points);
}

TEST(FitDegenerate, ClosedTriangleOfThreePoints) {
  const auto fc = fit_chain({{0, 0}, {4, 0}, {0, 3}}, true);
  ASSERT_TRUE(fc.ok());
  EXPECT_TRUE(fc->closed);
  EXPECT_EQ(fc->points.size() % 3, 1u);
  EXPECT_EQ(fc->points.front(), fc->points.back());
  EXPECT_TRUE(all_finite(*fc));
  const auto two = fit_chain({{0, 0}, {4, 0}}, true);
  ASSERT_TRUE(two.ok());
  EXPECT_EQ(two->points.front(), two->points.back());
}

TEST(FitDegenerate, CollinearChains) {
  std::vector<Vec2> line;
  for (int i = 0; i < 40; ++i) line.emplace_back(i, 2 * i);  // not 8-connected, collinear
  const auto fc = fit_chain(line, false);
  ASSERT_TRUE(fc.ok());
  EXPECT_EQ(segments(*fc), 1);
  // A chain that runs out and back along itself.
  std::vector<Vec2> spur;
  for (int i = 0; i <= 15; ++i) spur.emplace_back(i, 0);
  for (int i = 14; i >= 0; --i) spur.emplace_back(i, 0);
  const auto s = fit_chain(spur, false);
  ASSERT_TRUE(s.ok());
  EXPECT_TRUE(all_finite(*s));
  double far = 0;  // the curve still reaches the spur's tip
  for (const Vec2& p : sample(s->points)) far = std::max(far, p.x);
  EXPECT_GE(far, 14.0);
  const auto cs = fit_chain(spur, true);
  ASSERT_TRUE(cs.ok());
  EXPECT_TRUE(all_finite(*cs));
}

TEST(FitLayout, PointsAre3nPlus1AndClosedCurvesClose) {
  const auto arc = digital_arc({30, 30}, 20, 0, 4.0);
  const auto open = fit_chain(arc, false);
  ASSERT_TRUE(open.ok());
  EXPECT_EQ(open->points.size() % 3, 1u);
  EXPECT_GE(open->points.size(), 4u);
  EXPECT_EQ(open->points.front(), arc.front());
  EXPECT_EQ(open->points.back(), arc.back());
  const auto ring = digital_arc({30, 30}, 20, 0, 2 * kPi);
  std::vector<Vec2> loop(ring.begin(), ring.end() - 1);
  const auto closed = fit_chain(loop, true);
  ASSERT_TRUE(closed.ok());
  EXPECT_TRUE(closed->closed);
  EXPECT_EQ(closed->points.size() % 3, 1u);
  EXPECT_EQ(closed->points.front(), closed->points.back());
  double worst = 0;  // an 8-connected closed chain works too
  for (const Vec2& p : sample(closed->points))
    worst = std::max(worst, std::abs(glm::distance(p, Vec2(30, 30)) - 20));
  EXPECT_LE(worst, 1.0);
}

TEST(FitRandom, SmallChainsNeverFailOrProduceNaN) {
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> len(2, 14), step(-1, 1), coin(0, 1), coord(-4, 4);
  std::uniform_real_distribution<double> real(-3, 3);
  const double alphas[] = {0.0, 0.5, 1.0, 1.3334, 2.0};
  for (int iter = 0; iter < 3000; ++iter) {
    std::vector<Vec2> chain;
    const int n = len(rng), kind = iter % 3;
    Vec2 p(0, 0);
    for (int i = 0; i < n; ++i) {
      if (kind == 0) p += Vec2(step(rng), step(rng));  // 8-connected walk (with repeats)
      else if (kind == 1) p = Vec2(coord(rng), coord(rng));
      else p = Vec2(real(rng), real(rng));
      chain.push_back(p);
    }
    FitOptions opt;
    opt.alphamax = alphas[iter % 5];
    opt.opticurve = coin(rng);
    const bool closed = coin(rng);
    const auto fc = fit_chain(chain, closed, opt);
    ASSERT_TRUE(fc.ok()) << fc.error().to_string();
    ASSERT_TRUE(all_finite(*fc)) << "iteration " << iter;
    ASSERT_EQ(fc->points.size() % 3, 1u);
    ASSERT_GE(fc->points.size(), 4u);
    if (closed) ASSERT_EQ(fc->points.front(), fc->points.back());
    else {
      ASSERT_EQ(fc->points.front(), chain.front());
      ASSERT_EQ(fc->points.back(), chain.back());
    }
  }
}

TEST(FitRandom, LongChainsStayFast) {
  // A long random walk and a long straight line: bounded work, finite output.
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> step(-1, 1);
  std::vector<Vec2> walk{{0, 0}};
  for (int i = 0; i < 4000; ++i) walk.push_back(walk.back() + Vec2(1, step(rng)));
  const auto a = fit_chain(walk, false);
  ASSERT_TRUE(a.ok());
  EXPECT_TRUE(all_finite(*a));
  const auto line = digital_line({0, 0}, {3000, 1100});
  const auto b = fit_chain(line, false);
  ASSERT_TRUE(b.ok());
  EXPECT_TRUE(all_finite(*b));
  EXPECT_LE(segments(*b), 3);
  EXPECT_EQ(b->points.back(), line.back());
}

}  // namespace
}  // namespace dcurves
