// SPDX-License-Identifier: GPL-3.0-or-later
// Scale-space structure extraction (thesis ch. 2 §3.1): Di Zenzo + Canny on
// synthetic edges, lifetime ordering, best scale (Fig. 2.7), the contrast
// correction of §3.3 on the kept gradients, dragged edges, bad inputs and a
// real photo.
#include "gradient.h"
#include "testing.h"

#include <dcurves/image/image_io.h>
#include <dcurves/raster/render.h>
#include <dcurves/structure/structure.h>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <vector>

using namespace dcurves;

namespace {

// An image from f(x, y, rgb) evaluated at the pixel centres (j + .5, i + .5).
Image make(int w, int h, const std::function<void(double, double, float*)>& f) {
  Image img;
  img.width = w;
  img.height = h;
  img.rgb.resize(std::size_t(w) * h * 3);
  for (int i = 0; i < h; ++i)
    for (int j = 0; j < w; ++j) f(j + 0.5, i + 0.5, img.pixel(i, j));
  return img;
}

void fill(float* p, double r, double g, double b) {
  p[0] = float(r), p[1] = float(g), p[2] = float(b);
}

// Φ, the unit normal CDF.
double Phi(double t) { return 0.5 * std::erfc(-t / std::sqrt(2.0)); }

// A vertical step of amplitude amp[c] at x = x0, blurred by σ_b (point
// samples of base + amp·Φ((x − x0)/σ_b)); σ_b = 0: sharp.
Image blurred_step(int w, int h, double x0, double sb, const double base[3], const double amp[3]) {
  return make(w, h, [&](double x, double, float* p) {
    const double t = sb > 0 ? Phi((x - x0) / sb) : (x > x0 ? 1.0 : 0.0);
    for (int c = 0; c < 3; ++c) p[c] = float(base[c] + amp[c] * t);
  });
}

std::size_t count(const std::vector<std::uint8_t>& m) {
  std::size_t n = 0;
  for (auto v : m) n += v != 0;
  return n;
}

Structure extract(const Image& img, const StructureOptions& o = {}) {
  auto s = extract_structure(img, o);
  EXPECT_TRUE(s.ok()) << (s.ok() ? "" : s.error().to_string());
  return s.ok() ? std::move(s).value() : Structure{};
}

double luma(const double c[3]) { return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]; }

// Every row has an edge pixel whose centre is within 1 px of x = x0, and no
// edge pixel lies farther.
void expect_vertical_edge_at(const Structure& s, double x0) {
  ASSERT_EQ(s.edges.size(), std::size_t(s.width) * s.height);
  for (int i = 0; i < s.height; ++i) {
    int near = 0;
    for (int j = 0; j < s.width; ++j) {
      if (!s.edges[std::size_t(i) * s.width + j]) continue;
      EXPECT_LE(std::abs(j + 0.5 - x0), 1.0) << "stray edge at row " << i << " column " << j;
      ++near;
    }
    EXPECT_GE(near, 1) << "no edge on row " << i;
  }
}

}  // namespace

TEST(StructureCanny, GreyStepAtTheRightColumnAndNothingElse) {
  const double base[3] = {0.2, 0.2, 0.2}, amp[3] = {0.6, 0.6, 0.6};
  const Structure s = extract(blurred_step(64, 40, 37.0, 0, base, amp));
  expect_vertical_edge_at(s, 37.0);
  // Normals point towards the bright side (+x).
  for (std::size_t p = 0; p < s.edges.size(); ++p)
    if (s.edges[p]) {
      EXPECT_NEAR(s.normal[2 * p], 1.0, 1e-3);
      EXPECT_NEAR(s.normal[2 * p + 1], 0.0, 1e-3);
    }
}

TEST(StructureCanny, IsoluminantColourStepIsFound) {
  // Equal Rec. 709 luma on both sides: a luminance gradient is zero.
  const double left[3] = {0.6, 0.4, 0.5};
  const double right[3] = {0.2, (luma(left) - 0.2126 * 0.2 - 0.0722 * 0.5) / 0.7152, 0.5};
  ASSERT_NEAR(luma(left), luma(right), 1e-9);
  const double amp[3] = {right[0] - left[0], right[1] - left[1], right[2] - left[2]};
  const Structure s = extract(blurred_step(64, 40, 29.0, 0, left, amp));
  expect_vertical_edge_at(s, 29.0);
  // The sign falls back to the dominant channel (R decreases along +x), so
  // the normal points to −x, the same way on every pixel.
  for (std::size_t p = 0; p < s.edges.size(); ++p)
    if (s.edges[p]) {
      EXPECT_NEAR(s.normal[2 * p], -1.0, 1e-3);
    }
}

TEST(StructureCanny, DiagonalEdge) {
  // Bright where y < x − 10 (a 45° staircase step).
  const Image img = make(80, 60, [](double x, double y, float* p) {
    const double v = y < x - 10 ? 0.85 : 0.15;
    fill(p, v, v, v);
  });
  const Structure s = extract(img);
  ASSERT_GT(count(s.edges), 40u);
  const double n0 = 1 / std::sqrt(2.0);
  std::vector<int> per_row(img.height, 0);
  // Away from the borders, where the reflected image makes a wedge.
  for (int i = 5; i < img.height - 5; ++i)
    for (int j = 5; j < img.width - 5; ++j) {
      const std::size_t p = std::size_t(i) * img.width + j;
      if (!s.edges[p]) continue;
      // Distance of the pixel centre to the line y = x − 10.
      const double d = std::abs((j + 0.5) - (i + 0.5) - 10) / std::sqrt(2.0);
      EXPECT_LE(d, 1.5) << "stray edge at " << i << "," << j;
      ++per_row[i];
      // Normal towards the bright side, (1, −1)/√2, within ~10°.
      EXPECT_GT(s.normal[2 * p] * n0 - s.normal[2 * p + 1] * n0, std::cos(10 * M_PI / 180))
          << i << "," << j;
    }
  for (int i = 5; i < img.height - 5; ++i) EXPECT_GE(per_row[i], 1) << "gap on row " << i;
}

TEST(StructureDiZenzo, AnalyticTensorOfALinearRamp) {
  // R = a·x, G = b·y, B = c·(x + y): ∇R = (a, 0), ∇G = (0, b), ∇B = (c, c).
  const double a = 0.004, b = -0.003, c = 0.002;
  const double gxx = a * a + c * c, gyy = b * b + c * c, gxy = c * c;
  const double lam = 0.5 * (gxx + gyy + std::sqrt((gxx - gyy) * (gxx - gyy) + 4 * gxy * gxy));
  const double th = 0.5 * std::atan2(2 * gxy, gxx - gyy);
  // Luma derivative along (cos θ, sin θ) decides the sign.
  double nx = std::cos(th), ny = std::sin(th);
  const double dl = 0.2126 * a * nx + 0.7152 * b * ny + 0.0722 * c * (nx + ny);
  if (dl < 0) nx = -nx, ny = -ny;

  const float gx[3] = {float(a), 0.f, float(c)}, gy[3] = {0.f, float(b), float(c)};
  const auto dz = structure_detail::di_zenzo(gx, gy);
  EXPECT_NEAR(dz.magnitude, std::sqrt(lam), 1e-6);
  EXPECT_NEAR(dz.nx, nx, 1e-5);
  EXPECT_NEAR(dz.ny, ny, 1e-5);

  // The scale space measures the same gradient in the interior (a Gaussian
  // keeps linear functions; the 5-tap difference is exact on them).
  const Image img = make(48, 40, [&](double x, double y, float* p) {
    fill(p, 0.3 + a * x, 0.5 + b * y, 0.2 + c * (x + y));
  });
  std::vector<float> dx, dy;
  structure_detail::gradient_at_scale(img, 3.0, &dx, &dy);
  for (int i = 15; i < 25; i += 3)
    for (int j = 15; j < 33; j += 4) {
      const std::size_t p = 3 * (std::size_t(i) * img.width + j);
      EXPECT_NEAR(dx[p + 0], a, 2e-6);
      EXPECT_NEAR(dy[p + 0], 0, 2e-6);
      EXPECT_NEAR(dx[p + 1], 0, 2e-6);
      EXPECT_NEAR(dy[p + 1], b, 2e-6);
      EXPECT_NEAR(dx[p + 2], c, 2e-6);
      EXPECT_NEAR(dy[p + 2], c, 2e-6);
      const auto d2 = structure_detail::di_zenzo(&dx[p], &dy[p]);
      EXPECT_NEAR(d2.magnitude, std::sqrt(lam), 1e-5);
      EXPECT_NEAR(d2.nx, nx, 1e-3);
      EXPECT_NEAR(d2.ny, ny, 1e-3);
    }
}

// Texture: a checker of 3-px squares (0.2 / 0.8, mean 0.5) on a 0.5 ground,
// x in [16, 82); a step 0.5 → 0.95 at x = 176, far (> σ_N/Δσ = 31.5 px) from
// the texture. Returns the mean lifetimes of the texture's and the step's
// edge pixels.
static void texture_and_step_lifetimes(const StructureOptions& o, double* tex, double* step) {
  const Image img = make(240, 96, [](double x, double y, float* p) {
    double v = 0.5;
    if (x >= 16 && x < 82 && y >= 15 && y < 81)
      v = ((int(x) / 3 + int(y) / 3) % 2) ? 0.8 : 0.2;
    if (x >= 176) v = 0.95;
    fill(p, v, v, v);
  });
  const Structure s = extract(img, o);
  *tex = *step = 0;
  int ntex = 0, nstep = 0;
  for (int i = 0; i < img.height; ++i)
    for (int j = 0; j < img.width; ++j) {
      const std::size_t p = std::size_t(i) * img.width + j;
      if (!s.edges[p]) continue;
      EXPECT_GE(s.lifetime[p], 1);
      EXPECT_LE(s.lifetime[p], o.scales);
      if (j < 100) *tex += s.lifetime[p], ++ntex;
      if (std::abs(j + 0.5 - 176) <= 1) *step += s.lifetime[p], ++nstep;
    }
  ASSERT_GT(ntex, 200) << "the texture must have finest-scale edges";
  ASSERT_GE(nstep, img.height);
  *tex /= ntex;
  *step /= nstep;
}

TEST(StructureLifetime, LargeStepOutlivesFineTexture) {
  double tex = 0, step = 0;
  texture_and_step_lifetimes({}, &tex, &step);
  EXPECT_GE(step, 29.0) << "an isolated step lives through (almost) every scale";
  EXPECT_LE(tex, 6.0) << "fine texture dies within a few scales";
}

TEST(StructureLifetime, ThesisProjectionWithoutLinkStep) {
  // link_step = 0: the labelled distance transform and ‖P − p‖ < σ/Δσ only.
  StructureOptions o;
  o.link_step = 0;
  double tex = 0, step = 0;
  texture_and_step_lifetimes(o, &tex, &step);
  EXPECT_GE(step, 29.0);
  EXPECT_LE(tex, 8.0);
}

TEST(StructureBestScale, RecoversTheBlurOfAStep) {
  // Thesis Fig. 2.7: the first maximum of √σ·|∇I| is at the σ of the blur.
  const double base[3] = {0.2, 0.2, 0.2}, amp[3] = {0.6, 0.6, 0.6};
  for (double sb : {2.0, 4.0, 6.0}) {
    const Structure s = extract(blurred_step(192, 8, 96.5, sb, base, amp));
    double sum = 0;
    int n = 0;
    for (std::size_t p = 0; p < s.edges.size(); ++p)
      if (s.edges[p]) {
        EXPECT_NEAR(s.best_scale[p], sb, 0.5) << "σ_b " << sb << " at pixel " << p;
        sum += s.best_scale[p], ++n;
      }
    ASSERT_GE(n, 8) << "σ_b " << sb;
    EXPECT_NEAR(sum / n, sb, 0.25) << "σ_b " << sb;
  }
}

TEST(StructureBestScale, SharpStepPeaksAtTheFinestScale) {
  const double base[3] = {0.1, 0.3, 0.2}, amp[3] = {0.7, 0.4, 0.5};
  const Structure s = extract(blurred_step(96, 8, 48.0, 0, base, amp));
  ASSERT_GT(count(s.edges), 0u);
  for (std::size_t p = 0; p < s.edges.size(); ++p)
    if (s.edges[p]) {
      EXPECT_NEAR(s.best_scale[p], 1.0, 0.25);
    }
}

TEST(StructureGradients, ContrastCorrectionRecoversTheAmplitude) {
  // §3.3: for a step of amplitude A blurred by B, I_x at scale B on the edge
  // is A / (2B√π), so 2·B·√π·I_x ≈ A. Per channel, with signs.
  const double base[3] = {0.5, 0.2, 0.7}, amp[3] = {0.4, 0.25, -0.3};
  StructureOptions o;
  o.keep_gradients = true;
  for (double sb : {2.0, 3.0, 5.0}) {
    const Structure s = extract(blurred_step(192, 8, 96.5, sb, base, amp), o);
    ASSERT_EQ(s.gradients.size(), 6 * s.edges.size());
    int n = 0;
    for (std::size_t p = 0; p < s.edges.size(); ++p) {
      if (!s.edges[p]) continue;
      ++n;
      const double k = 2 * s.best_scale[p] * std::sqrt(M_PI);
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(k * s.gradients[6 * p + 2 * c], amp[c], 0.05 * std::abs(amp[c]))
            << "σ_b " << sb << " channel " << c;
        EXPECT_NEAR(s.gradients[6 * p + 2 * c + 1], 0.0, 1e-4);
      }
    }
    ASSERT_GE(n, 8);
  }
}

TEST(StructureDrag, BlurryLowContrastEdgeBornAtACoarseScaleIsDragged) {
  // A step of 0.1 blurred by σ_b = 8: E at σ₁ is ≈ 0.1/8 < canny_low, but
  // E_σ = 0.1·σ/√(64 + σ²) passes canny_high = 0.06 from σ = 6 on (case (c),
  // Fig. 2.6), before its best scale.
  const double base[3] = {0.45, 0.45, 0.45}, amp[3] = {0.1, 0.1, 0.1};
  const Image img = blurred_step(256, 8, 128.5, 8.0, base, amp);
  StructureOptions o;
  o.keep_scales = true;
  const Structure s = extract(img, o);
  ASSERT_EQ(s.scale_edges.size(), 30u);
  EXPECT_EQ(count(s.scale_edges[0]), 0u) << "not an edge at the finest scale";
  ASSERT_GT(count(s.edges), 0u) << "dragged down to the finest mask";
  for (std::size_t p = 0; p < s.edges.size(); ++p) {
    if (!s.edges[p]) continue;
    EXPECT_LE(std::abs(int(p % s.width) + 0.5 - 128.5), 1.0);
    EXPECT_GT(s.birth[p], 0);
    EXPECT_TRUE(s.scale_edges[s.birth[p]][p]) << "born where its scale has an edge";
    EXPECT_EQ(s.lifetime[p], 30.f);
    EXPECT_NEAR(s.best_scale[p], 8.0, 0.8);
  }
}

TEST(StructureScales, KeptMasksAndProgress) {
  const double base[3] = {0.2, 0.2, 0.2}, amp[3] = {0.6, 0.6, 0.6};
  StructureOptions o;
  o.scales = 7;
  o.keep_scales = true;
  std::vector<double> calls;
  auto r = extract_structure(blurred_step(50, 20, 25.0, 0, base, amp), o,
                             [&](double f) { calls.push_back(f); });
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->sigmas.size(), 7u);
  EXPECT_DOUBLE_EQ(r->sigmas[6], 1.0 + 6 * 0.4);
  ASSERT_EQ(r->scale_edges.size(), 7u);
  for (const auto& m : r->scale_edges) {
    ASSERT_EQ(m.size(), 50u * 20u);
    EXPECT_GE(count(m), 20u);  // the step at every scale
  }
  // The finest Canny mask is part of C*_σ₁.
  for (std::size_t p = 0; p < r->edges.size(); ++p)
    if (r->scale_edges[0][p]) {
      EXPECT_TRUE(r->edges[p]);
    }
  ASSERT_EQ(calls.size(), 7u);
  for (std::size_t k = 0; k < calls.size(); ++k) EXPECT_DOUBLE_EQ(calls[k], (k + 1) / 7.0);
  EXPECT_TRUE(r->gradients.empty()) << "only with keep_gradients";
}

TEST(StructureErrors, BadInputsAreArgumentErrors) {
  const double base[3] = {0.2, 0.2, 0.2}, amp[3] = {0.6, 0.6, 0.6};
  const Image good = blurred_step(16, 16, 8.0, 0, base, amp);
  auto code = [](const Image& img, const StructureOptions& o) {
    auto r = extract_structure(img, o);
    return r.ok() ? ErrorCode::Ok : r.error().code;
  };
  EXPECT_EQ(code(Image{}, {}), ErrorCode::Argument);
  Image short_rgb = good;
  short_rgb.rgb.pop_back();
  EXPECT_EQ(code(short_rgb, {}), ErrorCode::Argument);
  StructureOptions o;
  o.scales = 0;
  EXPECT_EQ(code(good, o), ErrorCode::Argument);
  o.scales = -3;
  EXPECT_EQ(code(good, o), ErrorCode::Argument);
  o = {};
  o.sigma0 = -1;
  EXPECT_EQ(code(good, o), ErrorCode::Argument);
  o.sigma0 = 0;
  EXPECT_EQ(code(good, o), ErrorCode::Argument);
  o = {};
  o.delta_sigma = -0.4;
  EXPECT_EQ(code(good, o), ErrorCode::Argument);
  o.delta_sigma = std::nan("");
  EXPECT_EQ(code(good, o), ErrorCode::Argument);
  o = {};
  o.canny_low = 0.5, o.canny_high = 0.1;
  EXPECT_EQ(code(good, o), ErrorCode::Argument);
  o = {};
  o.canny_gamma = 2;
  EXPECT_EQ(code(good, o), ErrorCode::Argument);
  o = {};
  o.threads = -1;
  EXPECT_EQ(code(good, o), ErrorCode::Argument);
  EXPECT_EQ(code(good, {}), ErrorCode::Ok);
  o = {};
  o.link_step = INFINITY;
  EXPECT_EQ(code(good, o), ErrorCode::Argument);
  // Degenerate but valid sizes, and non-finite pixels (zeroed after the
  // first blur, no crash).
  Image bad = good;
  bad.pixel(3, 4)[1] = std::nanf("");
  bad.pixel(9, 9)[0] = INFINITY;
  EXPECT_EQ(code(bad, {}), ErrorCode::Ok);
  EXPECT_EQ(code(blurred_step(1, 1, 0.5, 0, base, amp), {}), ErrorCode::Ok);
  EXPECT_EQ(code(blurred_step(3, 2, 1.5, 0, base, amp), {}), ErrorCode::Ok);
}

TEST(StructureScales, ThreadCountDoesNotChangeTheResult) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(0, 1);
  const Image img = make(97, 61, [&](double x, double y, float* p) {
    const double v = (x - 40) * (x - 40) + (y - 30) * (y - 30) < 400 ? 0.8 : 0.3;
    fill(p, v + 0.1 * U(rng), v * 0.5 + 0.1 * U(rng), 0.4);
  });
  StructureOptions o;
  o.keep_gradients = true;
  o.threads = 1;
  const Structure a = extract(img, o);
  o.threads = 2;
  const Structure b = extract(img, o);
  ASSERT_GT(count(a.edges), 50u);
  EXPECT_EQ(a.edges, b.edges);
  EXPECT_EQ(a.lifetime, b.lifetime);
  EXPECT_EQ(a.best_scale, b.best_scale);
  EXPECT_EQ(a.normal, b.normal);
  EXPECT_EQ(a.gradients, b.gradients);
}

TEST(StructurePhoto, FruitsHasSensibleEdgesLifetimesAndScales) {
  const auto dir = dcurves::testing::opencv_data_dir();
  if (dir.empty() || !std::filesystem::exists(dir / "fruits.jpg"))
    GTEST_SKIP() << "fruits.jpg not found (scripts/setup fetches the opencv data)";
  auto img = read_image((dir / "fruits.jpg").string());
  ASSERT_TRUE(img.ok()) << img.error().to_string();
  StructureOptions o;
  auto r = extract_structure(*img, o);
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  const Structure& s = *r;
  const std::size_t n = count(s.edges);
  EXPECT_GT(n, s.edges.size() / 100) << "edges";
  EXPECT_LT(n, s.edges.size() / 4) << "edges";
  const double lo = s.sigmas.front(), hi = s.sigmas.back();
  std::size_t old = 0;
  for (std::size_t p = 0; p < s.edges.size(); ++p) {
    if (!s.edges[p]) {
      ASSERT_EQ(s.lifetime[p], 0.f);
      continue;
    }
    ASSERT_GE(s.lifetime[p], 1.f);
    ASSERT_LE(s.lifetime[p], float(o.scales));
    ASSERT_GE(s.best_scale[p], lo);
    ASSERT_LE(s.best_scale[p], hi + 1e-4);
    const double nn = std::hypot(s.normal[2 * p], s.normal[2 * p + 1]);
    ASSERT_NEAR(nn, 1.0, 1e-4);
    old += s.lifetime[p] >= o.scales;
  }
  // Big structures (fruit outlines) live through every scale, texture does not.
  EXPECT_GT(old, n / 20);
  EXPECT_LT(old, n);
}
