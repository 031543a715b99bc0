// SPDX-License-Identifier: GPL-3.0-or-later
// Exact motion fields of animations (thesis Part III ch. 6 §2.1): each case
// checks render_motion() against something computed independently (the
// analytic motion, a dense polyline's arc length, the renderer's colours).
#include <dcurves/convert/motion.h>
#include <dcurves/format/animation.h>
#include <dcurves/format/geometry.h>
#include <dcurves/raster/render.h>

#include "motion_samples.h"
#include "test_raster_util.h"
#include "testing.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <tuple>
#include <utility>

namespace dcurves {
namespace {

using rtest::circle;
using rtest::doc_of;
using rtest::line;

const Rgb kGrey{0.5, 0.5, 0.5};

Curve rectangle(Vec2 a, Vec2 b) {
  const Vec2 c[5] = {a, {b.x, a.y}, b, {a.x, b.y}, a};
  Curve r;
  r.points = {a};
  for (int k = 0; k < 4; ++k) {
    r.points.push_back(c[k] + (c[k + 1] - c[k]) / 3.0);
    r.points.push_back(c[k] + (c[k + 1] - c[k]) * (2.0 / 3.0));
    r.points.push_back(c[k + 1]);
  }
  r.closed = true;
  r.left = r.right = {{0, kGrey}};
  return r;
}

// Every control point mapped by p -> o + A(p - o).
Document mapped(Document d, Vec2 o, double a, double b, double c, double e) {
  for (Curve& cv : d.curves)
    for (Vec2& p : cv.points) p = o + Vec2(a * (p.x - o.x) + b * (p.y - o.y), c * (p.x - o.x) + e * (p.y - o.y));
  return d;
}

Vec2 uv_at(const MotionField& f, int i, int j) {
  const std::size_t k = std::size_t(i) * f.width + j;
  return {f.uv[2 * k], f.uv[2 * k + 1]};
}

// Points along a curve, 64 per segment (Bézier evaluation only).
std::vector<Vec2> curve_points(const Curve& c) {
  std::vector<Vec2> out;
  for (std::size_t s = 0; s < c.segment_count(); ++s)
    for (int k = 0; k < 64; ++k) out.push_back(bezier_point(c.segment(s), k / 64.0));
  return out;
}

// Bilinear lookup, pixel centres at integer coordinates, clamped to the image.
void bilinear(const Image& im, double x, double y, float out[3]) {
  x = std::clamp(x, 0.0, im.width - 1.0);
  y = std::clamp(y, 0.0, im.height - 1.0);
  const int j = std::min(int(x), im.width - 2), i = std::min(int(y), im.height - 2);
  const double fx = x - j, fy = y - i;
  for (int c = 0; c < 3; ++c)
    out[c] = float((1 - fy) * ((1 - fx) * im.pixel(i, j)[c] + fx * im.pixel(i, j + 1)[c]) +
                   fy * ((1 - fx) * im.pixel(i + 1, j)[c] + fx * im.pixel(i + 1, j + 1)[c]));
}

Animation sunrise() {
  return read_animation_file((testing::source_dir() / "samples" / "animation" / "sunrise.svg").string()).value();
}

TEST(Motion, TranslationIsUniformInOutputPixels) {
  const Document at = doc_of(96, 64, {circle({40, 30}, 14, kGrey, kGrey), line({10, 50}, {86, 44}, kGrey, kGrey),
                                      rectangle({60, 10}, {84, 36})});
  struct Case {
    Vec2 d;  // canvas px
    RenderOptions o;
    double sx, sy;  // output px per canvas px
  };
  std::vector<Case> cases(3);
  cases[0].d = {3.5, -2.25};
  cases[0].o.scale = 2;
  cases[0].sx = cases[0].sy = 2;
  cases[1].d = {3.5, -2.25};
  cases[1].o.viewport = Viewport{16, 8, 64, 48};
  cases[1].o.width = 101;  // 101 x round(75.75) = 76
  cases[1].sx = 101 / 64.0;
  cases[1].sy = 76 / 48.0;
  cases[2].d = {400, -300};  // a tight tolerance: 2M·tolerance = 0.002 px
  cases[2].o.scale = 2;
  cases[2].sx = cases[2].sy = 2;
  for (const Case& c : cases) {
    Document to = at;
    for (Curve& cv : to.curves)
      for (Vec2& p : cv.points) p += c.d;
    MotionRenderer mr;
    auto f = mr.render(at, to, c.o);
    ASSERT_TRUE(f.ok()) << f.error().to_string();
    EXPECT_EQ(mr.stats().cycles, 0);  // a constant: no solve
    const auto sz = output_size(at, c.o).value();
    ASSERT_EQ(f->width, sz.width);
    ASSERT_EQ(f->height, sz.height);
    const Vec2 want(c.d.x * c.sx, c.d.y * c.sy);
    double err = 0;
    for (int i = 0; i < f->height; ++i)
      for (int j = 0; j < f->width; ++j) err = std::max(err, glm::length(uv_at(*f, i, j) - want));
    std::printf("translation (%g, %g) px, %dx%d: %d cycles, max error %.2e px\n", want.x, want.y, f->width,
                f->height, mr.stats().cycles, err);
    EXPECT_LT(err, 0.02);
  }
}

// An affine motion about the canvas centre: the field is linear, hence
// harmonic, so inside the curves it is exact but for the colour sources'
// offset o (they hold the curve's value o px away): error <= |A - I|·o.
void check_affine(const Document& at, double a, double b, double c, double e, double offset, bool (*inside)(Vec2),
                  const char* what) {
  const Vec2 o{at.canvas.width / 2, at.canvas.height / 2};
  const Document to = mapped(at, o, a, b, c, e);
  RenderOptions ro;
  ro.offset = offset;
  auto f = render_motion(at, to, ro);
  ASSERT_TRUE(f.ok()) << f.error().to_string();
  auto exact = [&](Vec2 q) { return Vec2(a * (q.x - o.x) + b * (q.y - o.y), c * (q.x - o.x) + e * (q.y - o.y)) - (q - o); };
  const double grad = std::max({std::abs(a - 1), std::abs(b), std::abs(c), std::abs(e - 1)}) * std::sqrt(2.0);
  double on = 0, in = 0;
  for (const Curve& cv : at.curves)
    for (Vec2 p : curve_points(cv)) {
      const int i = int(p.y), j = int(p.x);
      on = std::max(on, glm::length(uv_at(*f, i, j) - exact({j + 0.5, i + 0.5})));
    }
  for (int i = 0; i < f->height; ++i)
    for (int j = 0; j < f->width; ++j)
      if (inside({j + 0.5, i + 0.5})) in = std::max(in, glm::length(uv_at(*f, i, j) - exact({j + 0.5, i + 0.5})));
  std::printf("%s, offset %g: |A-I| %.3f, max error on the curves %.3f px, inside %.3f px\n", what, offset, grad, on,
              in);
  EXPECT_LT(on, grad * (offset + 1) + 0.01) << what;
  EXPECT_LT(in, grad * offset + 0.01) << what;
}

TEST(Motion, ZoomOfACircleIsAffineInside) {
  const Document at = doc_of(128, 128, {circle({64, 64}, 40, kGrey, kGrey)});
  for (double offset : {1.0, 3.0})
    check_affine(at, 1.02, 0, 0, 1.02, offset, [](Vec2 q) { return glm::length(q - Vec2(64, 64)) < 38; },
                 "zoom 2 %");
}

TEST(Motion, RotationOfARectangleIsAffineInside) {
  const Document at = doc_of(128, 96, {rectangle({24, 20}, {104, 76})});
  const double t = 2 * std::numbers::pi / 180;
  for (double offset : {1.0, 3.0})
    check_affine(at, std::cos(t), -std::sin(t), std::sin(t), std::cos(t), offset,
                 [](Vec2 q) { return q.x > 26 && q.x < 102 && q.y > 22 && q.y < 74; }, "rotation 2°");
}

// The multigrid's tolerance (2M·tolerance = 0.002 px) against the direct
// solver's exact solution of the same discrete system: the sunrise, and a
// large differential motion (2M = 1250 px, tolerance 1.6e-6).
TEST(Motion, MultigridMatchesTheDirectSolver) {
  const Animation an = sunrise();
  const Document s0 = frame_at(an, 0.75), s1 = frame_at(an, 0.85);
  const Document at = doc_of(96, 64, {circle({30, 32}, 12, kGrey, kGrey), rectangle({60, 12}, {84, 52})});
  Document to = at;
  for (Vec2& p : to.curves[1].points) p += Vec2(250, -200);
  const std::pair<const Document*, const Document*> pairs[] = {{&s0, &s1}, {&at, &to}};
  for (auto [a, b] : pairs) {
    RenderOptions o;
    o.scale = a == &at ? 2 : 1;
    MotionRenderer mr;
    auto f = mr.render(*a, *b, o);
    ASSERT_TRUE(f.ok()) << f.error().to_string();
    EXPECT_TRUE(mr.stats().converged);
    o.solver = Solver::Direct;
    auto g = render_motion(*a, *b, o);
    ASSERT_TRUE(g.ok()) << g.error().to_string();
    double m = 0, big = 0;
    for (std::size_t q = 0; q < f->uv.size(); ++q) {
      m = std::max(m, double(std::abs(f->uv[q] - g->uv[q])));
      big = std::max(big, double(std::abs(g->uv[q])));
    }
    std::printf("%dx%d, |uv| up to %.1f px, %d cycles: max |multigrid - direct| %.4f px\n", f->width, f->height, big,
                mr.stats().cycles, m);
    EXPECT_LT(m, 0.01);
  }
}

TEST(Motion, IdenticalDocumentsGiveZeroWithoutSolve) {
  const Animation an = sunrise();
  const Document at = frame_at(an, 1.0);
  MotionRenderer mr;
  auto f = mr.render(at, at);
  ASSERT_TRUE(f.ok()) << f.error().to_string();
  EXPECT_EQ(f->width, 256);
  EXPECT_EQ(f->height, 160);
  ASSERT_EQ(f->uv.size(), 2u * 256 * 160);
  for (float v : f->uv) ASSERT_EQ(v, 0.f);
  EXPECT_EQ(mr.stats().cycles, 0);
  EXPECT_EQ(mr.stats().sources, 0u);
}

// Arc length of a dense polyline (independent of ArcLength).
struct Polyline {
  std::vector<Vec2> p;
  std::vector<double> s;  // cumulative length
  explicit Polyline(const Curve& c) {
    for (std::size_t i = 0; i < c.segment_count(); ++i)
      for (int k = 0; k < 4096; ++k) p.push_back(bezier_point(c.segment(i), k / 4096.0));
    p.push_back(c.points.back());
    s.assign(1, 0);
    for (std::size_t k = 1; k < p.size(); ++k) s.push_back(s.back() + glm::length(p[k] - p[k - 1]));
  }
  Vec2 at(double f) const {
    const double L = f * s.back();
    const std::size_t k = std::clamp<std::size_t>(std::upper_bound(s.begin(), s.end(), L) - s.begin(), 1, s.size() - 1);
    const double u = (L - s[k - 1]) / std::max(1e-300, s[k] - s[k - 1]);
    return p[k - 1] + (p[k] - p[k - 1]) * u;
  }
};

TEST(Motion, DifferentSegmentCountsFollowArcLength) {
  const Animation an = sunrise();
  Document at = keyframe_document(an, 1), to = keyframe_document(an, 2);  // 1.5 s and 3 s
  auto hill = [](Document& d) {
    std::erase_if(d.curves, [](const Curve& c) { return c.id != "hill"; });
    return d.curves.at(0);
  };
  const Curve ha = hill(at), hb = hill(to);
  ASSERT_NE(ha.segment_count(), hb.segment_count());
  const auto samples = motion_detail::curve_motion(ha, &hb, 65536);
  ASSERT_GE(samples.size(), 16 * hb.segment_count());
  const Polyline pa(ha), pb(hb);
  double err = 0;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    if (k) {
      ASSERT_GT(samples[k].pos, samples[k - 1].pos);
    }
    err = std::max(err, glm::length(samples[k].d - (pb.at(samples[k].pos) - pa.at(samples[k].pos))));
  }
  std::printf("hill samples: %zu, max error %.2e px\n", samples.size(), err);
  EXPECT_LT(err, 1e-3);

  auto f = render_motion(at, to);
  ASSERT_TRUE(f.ok()) << f.error().to_string();
  for (float v : f->uv) ASSERT_TRUE(std::isfinite(v));
  // On the curve's pixels: the displacement of the nearest point (o = 3 px
  // and |∇d| ≲ 0.15 here, so within ~0.5 px).
  double on = 0;
  for (int k = 0; k <= 2000; ++k) {
    const double s = k / 2000.0;
    const Vec2 p = pa.at(s);
    const int i = int(p.y), j = int(p.x);
    if (j < 4 || j >= f->width - 4) continue;
    on = std::max(on, glm::length(uv_at(*f, i, j) - (pb.at(s) - p)));
  }
  std::printf("hill: max error on the curve %.3f px\n", on);
  EXPECT_LT(on, 0.5);
}

TEST(Motion, CurveOnlyInOneDocumentDoesNotMove) {
  const Document at = doc_of(128, 96, {circle({40, 48}, 16, kGrey, kGrey)});
  Document to = at;
  to.curves[0].id = "other";  // absent from `to`: d = 0
  auto f = render_motion(at, to);
  ASSERT_TRUE(f.ok()) << f.error().to_string();
  for (float v : f->uv) ASSERT_EQ(v, 0.f);

  // Beside a moving curve: still pinned to 0 at its own pixels.
  Document at2 = doc_of(128, 96, {circle({40, 48}, 16, kGrey, kGrey), line({90, 10}, {90, 86}, kGrey, kGrey)});
  Document to2 = at2;
  to2.curves[0].id = "other";
  for (Vec2& p : to2.curves[1].points) p += Vec2(6, 0);
  auto g = render_motion(at2, to2);
  ASSERT_TRUE(g.ok()) << g.error().to_string();
  double near = 0;
  for (Vec2 p : curve_points(at2.curves[0])) near = std::max(near, glm::length(uv_at(*g, int(p.y), int(p.x))));
  std::printf("lone curve beside a 6 px motion: max |uv| on it %.3f px\n", near);
  EXPECT_LT(near, 0.3);
  EXPECT_NEAR(uv_at(*g, 48, 90).x, 6, 0.05);
  // A curve only in `to` is ignored.
  to2.curves.push_back(circle({100, 20}, 8, kGrey, kGrey));
  to2.curves.back().id = "new";
  auto h = render_motion(at2, to2);
  ASSERT_TRUE(h.ok());
  EXPECT_EQ(h->uv, g->uv);
}

// Mean abs colour error near the sun between the render of `at` and that of
// `to` warped backwards by the field (to(x + uv(x)), bilinear), and unwarped.
std::pair<double, double> warp_errors(const Document& at, const Document& to, const MotionField& f) {
  const Image ia = render(at).value(), ib = render(to).value();
  const Curve* sun = nullptr;
  for (const Curve& c : at.curves)
    if (c.id == "sun") sun = &c;
  if (!sun) return {-1, -1};
  Vec2 ctr{0, 0};  // the sun's centre and radius at `at`: its control points' mean
  for (std::size_t k = 0; k + 1 < sun->points.size(); ++k) ctr += sun->points[k];
  ctr /= double(sun->points.size() - 1);
  const double R = glm::length(sun->points[0] - ctr) + 8;
  double warped = 0, plain = 0, n = 0;
  for (int i = 0; i < ia.height; ++i)
    for (int j = 0; j < ia.width; ++j) {
      if (glm::length(Vec2(j + 0.5, i + 0.5) - ctr) > R) continue;
      const Vec2 d = uv_at(f, i, j);
      float w[3];
      bilinear(ib, j + d.x, i + d.y, w);
      for (int c = 0; c < 3; ++c) {
        warped += std::abs(w[c] - ia.pixel(i, j)[c]);
        plain += std::abs(ib.pixel(i, j)[c] - ia.pixel(i, j)[c]);
      }
      n += 3;
    }
  return {warped / n, plain / n};
}

TEST(Motion, BackwardWarpOfTheNextFrameMatchesThisFrame) {
  const Animation an = sunrise();
  const double t = 0.75, dt = 0.1;
  const Document at = frame_at(an, t);
  Document to = frame_at(an, t + dt);
  auto f = render_motion(at, to);
  ASSERT_TRUE(f.ok()) << f.error().to_string();
  float moved = 0;
  for (float v : f->uv) moved = std::max(moved, std::abs(v));
  EXPECT_GT(moved, 4);
  // The frames as they are: the colours change too (the sky brightens).
  auto [warped, plain] = warp_errors(at, to, *f);
  std::printf("sunrise t=%g dt=%g: motion up to %.2f px; mean abs error near the sun: warped %.4f, unwarped %.4f\n",
              t, dt, moved, warped, plain);
  EXPECT_LT(warped * 1.5, plain);
  // `to`'s geometry with `at`'s colours and blur: only the motion differs.
  for (Curve& c : to.curves)
    for (const Curve& a : at.curves)
      if (a.id == c.id) {
        c.left = a.left;
        c.right = a.right;
        c.blur = a.blur;
      }
  std::tie(warped, plain) = warp_errors(at, to, *f);
  std::printf("  colours held: warped %.4f, unwarped %.4f\n", warped, plain);
  EXPECT_LT(warped * 10, plain);
}

TEST(Motion, WarmStartedSequenceMatchesOneShot) {
  const Animation an = sunrise();
  MotionRenderer mr;
  for (int k = 0; k < 3; ++k) {
    const double t = 0.5 + 0.1 * k;
    const Document at = frame_at(an, t), to = frame_at(an, t + 0.1);
    auto a = mr.render(at, to);
    auto b = render_motion(at, to);
    ASSERT_TRUE(a.ok() && b.ok());
    double m = 0;
    for (std::size_t q = 0; q < a->uv.size(); ++q) m = std::max(m, double(std::abs(a->uv[q] - b->uv[q])));
    std::printf("frame %d: warm %d cycles (estimate %.1e, converged %d), max difference to one-shot %.2e px\n", k,
                mr.stats().cycles, mr.stats().error_estimate, int(mr.stats().converged), m);
    EXPECT_TRUE(mr.stats().converged);
    EXPECT_LT(m, 0.01);
  }
}

TEST(Motion, Errors) {
  Document at = doc_of(64, 64, {circle({32, 32}, 10, kGrey, kGrey)});
  Document to = at;
  to.canvas.width = 65;
  auto f = render_motion(at, to);
  ASSERT_FALSE(f.ok());
  EXPECT_EQ(f.error().code, ErrorCode::Argument);
  to = at;
  to.curves[0].left.clear();
  f = render_motion(at, to);
  ASSERT_FALSE(f.ok());
  EXPECT_EQ(f.error().code, ErrorCode::Invalid);
  RenderOptions o;
  o.scale = -1;
  f = render_motion(at, at, o);
  ASSERT_FALSE(f.ok());
  EXPECT_EQ(f.error().code, ErrorCode::Argument);
}

}  // namespace
}  // namespace dcurves
