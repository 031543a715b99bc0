// SPDX-License-Identifier: GPL-3.0-or-later
// Video watercolor (include/dcurves/convert/watercolor.h, thesis Part III
// ch. 4 §1 and ch. 6 §2): each part against its formula or a brute-force
// evaluation, then the streaming filter on clips with a known motion.
#include <dcurves/convert/watercolor.h>

#include "synthetic_video.h"
#include "watercolor_parts.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

namespace dcurves::watercolor {
namespace {

using dcurves::testing::spots_frame;

Image flat(int w, int h, float r, float g, float b) {
  Image im{w, h, std::vector<float>(std::size_t(w) * h * 3)};
  for (std::size_t k = 0; k < im.rgb.size(); k += 3) im.rgb[k] = r, im.rgb[k + 1] = g, im.rgb[k + 2] = b;
  return im;
}

MotionField constant_motion(int w, int h, float dx, float dy) {
  MotionField m{w, h, std::vector<float>(2 * std::size_t(w) * h)};
  for (std::size_t k = 0; k < m.uv.size(); k += 2) m.uv[k] = dx, m.uv[k + 1] = dy;
  return m;
}

using dcurves::testing::correlation;

double rms(const std::vector<float>& a) {
  double s = 0;
  for (float v : a) s += double(v) * v;
  return std::sqrt(s / double(a.size()));
}

TEST(WatercolorComposite, MatchesTheFormulaAndClampsTheDensity) {
  Image im = flat(4, 1, 0.2f, 0.5f, 0.9f);
  const std::vector<float> d{1.0f, 1.5f, 0.4f, 3.0f};
  ASSERT_TRUE(composite_pigment(im, d));
  for (int x = 0; x < 4; ++x) {
    const float dd = std::min(2.f, d[x]);
    const float c[3] = {0.2f, 0.5f, 0.9f};
    for (int ch = 0; ch < 3; ++ch)
      EXPECT_NEAR(im.pixel(0, x)[ch], c[ch] * (1 - (1 - c[ch]) * (dd - 1)), 1e-6) << x << " " << ch;
  }
  EXPECT_FALSE(composite_pigment(im, {1.f}));
}

TEST(WatercolorTexture, GradientNoiseIsPeriodicStandardisedAndSeeded) {
  auto a = gradient_noise(64, 16, 3, 0.5, 7), b = gradient_noise(64, 16, 3, 0.5, 7), c = gradient_noise(64, 16, 3, 0.5, 8);
  ASSERT_TRUE(a && b && c);
  EXPECT_EQ(a->v, b->v);
  EXPECT_LT(std::abs(correlation(a->v, c->v)), 0.3);
  double mean = std::accumulate(a->v.begin(), a->v.end(), 0.0) / double(a->v.size());
  EXPECT_NEAR(mean, 0, 1e-5);
  EXPECT_NEAR(rms(a->v), 1, 1e-4);
  // Across the wrap the texture is as smooth as inside: the mean squared
  // step from column 63 to column 0 is like that between neighbours inside.
  double wrap = 0, inside = 0;
  for (int y = 0; y < 64; ++y) {
    wrap += std::pow(a->v[y * 64] - a->v[y * 64 + 63], 2);
    inside += std::pow(a->v[y * 64 + 32] - a->v[y * 64 + 31], 2);
  }
  EXPECT_LT(wrap, 2.5 * inside);
  EXPECT_FALSE(gradient_noise(60, 16, 3, 0.5, 1));
  EXPECT_FALSE(gradient_noise(64, 1, 3, 0.5, 1));
}

TEST(WatercolorTexture, PeriodicComponentRemovesTheSeams) {
  // A texture with a strong ramp: its border-to-border jump is the ramp.
  const int W = 96, H = 64;
  auto noise = gradient_noise(96 * 2, 12, 2, 0.5, 3);
  ASSERT_TRUE(noise);
  Image im{W, H, std::vector<float>(std::size_t(W) * H * 3)};
  std::vector<float> n(std::size_t(W) * H);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      n[y * W + x] = noise->v[y * 192 + x];
      const float v = 0.5f + 0.05f * n[y * W + x] + 0.004f * x + 0.002f * y;
      float* p = im.pixel(y, x);
      p[0] = p[1] = p[2] = v;
    }
  auto T = periodic_texture(im);
  ASSERT_TRUE(T);
  double seam = 0, inside = 0;
  for (int y = 0; y < H; ++y) {
    seam += std::pow(T->v[y * W] - T->v[y * W + W - 1], 2);
    inside += std::pow(T->v[y * W + 40] - T->v[y * W + 39], 2);
  }
  for (int x = 0; x < W; ++x) seam += std::pow(T->v[x] - T->v[(H - 1) * W + x], 2);
  EXPECT_LT(seam / (W + H), 3 * inside / H);
  EXPECT_GT(correlation(T->v, n), 0.9);  // the noise is what remains
  EXPECT_FALSE(periodic_texture(flat(8, 8, 0.3f, 0.3f, 0.3f)));
  EXPECT_FALSE(periodic_texture(flat(1, 8, 0.3f, 0.3f, 0.3f)));
}

TEST(WatercolorTexture, AutocorrelationMatchesItsDefinition) {
  auto T = gradient_noise(32, 8, 2, 0.5, 11);
  ASSERT_TRUE(T);
  const GreyTexture r = autocorrelation(*T);
  for (auto [dx, dy] : {std::pair{0, 0}, {1, 0}, {3, 2}, {31, 5}, {16, 16}}) {
    double s = 0, s0 = 0;
    for (int y = 0; y < 32; ++y)
      for (int x = 0; x < 32; ++x) {
        s += T->v[y * 32 + x] * T->v[((y + dy) % 32) * 32 + (x + dx) % 32];
        s0 += T->v[y * 32 + x] * T->v[y * 32 + x];
      }
    EXPECT_NEAR(r.v[dy * 32 + dx], s / s0, 1e-4) << dx << "," << dy;
  }
}

TEST(WatercolorTexture, BilinearSamplesKeepUnitVariance) {
  auto T = gradient_noise(64, 4, 2, 0.5, 5);
  ASSERT_TRUE(T);
  const std::vector<float> inv = bilinear_inv_std(autocorrelation(*T));
  EXPECT_NEAR(inv[0], 1, 1e-5);
  for (auto [fx, fy] : {std::pair{0.5f, 0.5f}, {0.25f, 0.75f}, {0.0625f, 0.5f}}) {
    std::vector<float> s;
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x) s.push_back(sample_standardized(*T, inv, x + fx, y + fy));
    EXPECT_NEAR(rms(s), 1, 1e-3) << fx << "," << fy;
  }
}

TEST(WatercolorAdvection, ATranslationIsExactUpToTheBorders) {
  // u(x,t) = u(x + v, t−1) with u(·,0) = x gives x + t·v; where x + v leaves
  // the frame the footnote's linear extrapolation keeps it exact.
  const int W = 20, H = 12;
  Field u = identity_field(W, H);
  const MotionField v = constant_motion(W, H, 2.5f, -1.25f);
  for (int t = 1; t <= 3; ++t) {
    Field next;
    advect(u, v, &next, 1);
    u = std::move(next);
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const float* p = u.uv.data() + 2 * (y * W + x);
        ASSERT_NEAR(p[0], x + 2.5f * t, 1e-4) << x << "," << y << " t " << t;
        ASSERT_NEAR(p[1], y - 1.25f * t, 1e-4) << x << "," << y << " t " << t;
      }
  }
}

TEST(WatercolorAdvection, ZoomIsExactAndItsDistortionIsAnalytic) {
  // v(x) = (k − 1)(x − c): one step maps u = x to x + v(x) = c + k(x − c),
  // F = k·Id, λ = k², ξ' = √2·max(k, 1/k).
  const int W = 17, H = 13;
  const float k = 1.3f, cx = 8, cy = 6;
  MotionField v{W, H, std::vector<float>(2 * W * H)};
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) v.uv[2 * (y * W + x)] = (k - 1) * (x - cx), v.uv[2 * (y * W + x) + 1] = (k - 1) * (y - cy);
  Field u;
  advect(identity_field(W, H), v, &u, 2);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      ASSERT_NEAR(u.uv[2 * (y * W + x)], cx + k * (x - cx), 1e-4);
      ASSERT_NEAR(u.uv[2 * (y * W + x) + 1], cy + k * (y - cy), 1e-4);
    }
  std::vector<float> xi;
  distortion(u, &xi, 1);
  const float expect = (std::sqrt(2.f) * k - std::sqrt(2.f)) / (5 - std::sqrt(2.f));
  for (float e : xi) ASSERT_NEAR(e, expect, 1e-4);
}

TEST(WatercolorDistortion, CauchyGreenMeasure) {
  const float c = std::cos(0.7f), s = std::sin(0.7f);
  EXPECT_NEAR(distortion_of(c, -s, s, c), 0, 1e-5);  // a rotation is no distortion
  EXPECT_NEAR(distortion_of(2, 0, 0, 0.5f), (std::sqrt(8.f) - std::sqrt(2.f)) / (5 - std::sqrt(2.f)), 1e-5);
  EXPECT_NEAR(distortion_of(0.5f, 0, 0, 0.5f), distortion_of(2, 0, 0, 2), 1e-5);  // compression = stretch
  // A shear [[1, 1], [0, 1]]: λ = (3 ± √5)/2, the two σ² are λ₁ and 1/λ₂ = λ₁.
  const float l1 = (3 + std::sqrt(5.f)) / 2;
  EXPECT_NEAR(distortion_of(1, 1, 0, 1), (std::sqrt(2 * l1) - std::sqrt(2.f)) / (5 - std::sqrt(2.f)), 1e-5);
  EXPECT_EQ(distortion_of(1, 1, 1, 1), 1.f);  // singular
  EXPECT_EQ(distortion_of(10, 0, 0, 10), 1.f);  // beyond ξmax
}

TEST(WatercolorWeights, FollowSection24) {
  EXPECT_FLOAT_EQ(forward_weight(0.3f, 0.1f, 0), 1);  // regeneration: the forward layer only
  EXPECT_NEAR(forward_weight(0.f, 0.f, 0.5f), 0.5f, 1e-6);
  EXPECT_NEAR(forward_weight(0.f, 0.f, 0.25f), std::pow(std::cos(M_PI / 8), 2), 1e-6);
  // The less distorted layer gets more weight: g_f = (1 − (ξ_f − ξ_r))/2.
  EXPECT_GT(forward_weight(0.1f, 0.6f, 0.5f), 0.7f);
  EXPECT_NEAR(forward_weight(0.1f, 0.6f, 0.5f), 0.75f, 1e-6);
  EXPECT_EQ(forward_weight(1, 0, 0.5f), 0.f);
  EXPECT_EQ(phase_of(3, 7, 30), 26);
  EXPECT_EQ(phase_of(37, 7, 30), 0);
}

// The spots texture moving by (1.5, 0.5) px a frame: pixel x of frame t
// shows scene point x − t·(1.5, 0.5), which frame t−1 shows at x − (1.5, 0.5).
struct Pan {
  void operator()(int x, int y, int t, double* u, double* v) const { *u = x - 1.5 * t, *v = y - 0.5 * t; }
};

std::vector<Image> pan_clip(int w, int h, int frames) {
  std::vector<Image> clip;
  for (int t = 0; t < frames; ++t) clip.push_back(spots_frame(w, h, t, Pan{}, 0));
  return clip;
}

// The watercolor of the pan along its exact motion: backward (−1.5, −0.5),
// forward (1.5, 0.5).
std::vector<WatercolorFrame> along_pan(const std::vector<Image>& clip, const WatercolorOptions& o) {
  const int W = clip[0].width, H = clip[0].height;
  auto w = WatercolorVideo::create(W, H, o);
  EXPECT_TRUE(w);
  const MotionField b = constant_motion(W, H, -1.5f, -0.5f), f = constant_motion(W, H, 1.5f, 0.5f);
  std::vector<WatercolorFrame> out;
  for (const Image& im : clip) EXPECT_TRUE(w->push(im, b, f, &out));
  EXPECT_TRUE(w->finish(&out));
  return out;
}

TEST(WatercolorVideo, StreamingEqualsOneShotAndMemoryIsBounded) {
  const auto clip = pan_clip(64, 48, 23);
  WatercolorOptions o;
  o.tau = {4, 6};
  auto one = watercolor_video(clip, o);
  ASSERT_TRUE(one);
  ASSERT_EQ(one->size(), clip.size());
  auto w = WatercolorVideo::create(64, 48, o);
  ASSERT_TRUE(w);
  std::vector<WatercolorFrame> out;
  long most = 0;
  for (const Image& f : clip) {
    ASSERT_TRUE(w->push(f, &out));
    most = std::max(most, w->fields_held());
  }
  ASSERT_TRUE(w->finish(&out));
  ASSERT_EQ(out.size(), clip.size());
  for (std::size_t t = 0; t < clip.size(); ++t) EXPECT_EQ(out[t].image.rgb, (*one)[t].rgb) << t;
  // At most max τ + 1 frames with two flows each, the reverse fields of
  // Σ τ frames and the forward layers, and as many spare buffers kept for
  // reuse (every buffer taken is given back: the pools do not grow).
  EXPECT_LE(most, 2 * (3 * (6 + 1) + (4 + 6) + 2));
  EXPECT_FALSE(w->finish(&out));
  EXPECT_FALSE(w->push(clip[0], &out));
}

TEST(WatercolorVideo, ThePigmentFollowsAnExactMotion) {
  // Exact motion of the pan: backward (−1.5, −0.5), forward (1.5, 0.5).
  const int W = 96, H = 64, N = 40;
  const auto clip = pan_clip(W, H, N);
  WatercolorOptions o;
  o.keep_layers = true;
  const std::vector<WatercolorFrame> out = along_pan(clip, o);
  ASSERT_EQ(out.size(), std::size_t(N));
  double worst = 1;
  for (int t = 0; t + 1 < N; ++t) {
    // Frame t+1 at x shows what frame t showed at x + b: compare inside.
    std::vector<float> a, c;
    for (int y = 4; y < H - 4; ++y)
      for (int x = 4; x < W - 4; ++x) {
        c.push_back(out[t + 1].pigment[y * W + x]);
        const float sx = x - 1.5f, sy = y - 0.5f;
        const int x0 = int(std::floor(sx)), y0 = int(std::floor(sy));
        const float ax = sx - x0, ay = sy - y0;
        auto P = [&](int i, int j) { return out[t].pigment[j * W + i]; };
        a.push_back((1 - ay) * ((1 - ax) * P(x0, y0) + ax * P(x0 + 1, y0)) + ay * ((1 - ax) * P(x0, y0 + 1) + ax * P(x0 + 1, y0 + 1)));
      }
    worst = std::min(worst, correlation(a, c));
  }
  EXPECT_GT(worst, 0.9);
  // A translation does not distort: the displayed ξ stays 0.
  double most = 0;
  for (const auto& fr : out) most = std::max(most, double(*std::max_element(fr.distortion.begin(), fr.distortion.end())));
  EXPECT_LT(most, 1e-3);
}

TEST(WatercolorVideo, NormalisedContrastIsConstant) {
  const int W = 192, H = 128, N = 61;
  const auto clip = pan_clip(W, H, N);
  for (bool normalize : {true, false}) {
    WatercolorOptions o;
    o.keep_layers = true;
    o.normalize_contrast = normalize;
    // A fine texture (cells of 8 texels): the frame holds many of them, so
    // its RMS measures the blend, not which part of the texture is in view.
    o.pigment_texture = *gradient_noise(128, 8, 1, 0.5, 3);
    const std::vector<WatercolorFrame> out = along_pan(clip, o);
    std::vector<double> c;
    for (const auto& fr : out) c.push_back(rms(fr.pigment));
    const double mean = std::accumulate(c.begin(), c.end(), 0.0) / double(c.size());
    double dev = 0;
    for (double v : c) dev = std::max(dev, std::abs(v / mean - 1));
    if (normalize)
      EXPECT_LT(dev, 0.05) << "mean RMS " << mean;
    else
      EXPECT_GT(dev, 0.1) << "the plain blend's contrast dips between regenerations";
  }
}

TEST(WatercolorVideo, BaselinesBehaveAsDefined) {
  const int W = 48, H = 32;
  const auto clip = pan_clip(W, H, 5);
  for (Advection a : {Advection::ShowerDoor, Advection::EveryFrame}) {
    WatercolorOptions o;
    o.advection = a;
    o.keep_layers = true;
    auto w = WatercolorVideo::create(W, H, o);
    ASSERT_TRUE(w);
    std::vector<WatercolorFrame> out;
    for (const Image& im : clip) ASSERT_TRUE(w->push(im, &out));
    ASSERT_EQ(out.size(), clip.size()) << "no latency without reverse layers";
    ASSERT_TRUE(w->finish(&out));
    for (std::size_t t = 1; t < out.size(); ++t) {
      if (a == Advection::ShowerDoor)
        EXPECT_EQ(out[t].pigment, out[0].pigment);
      else
        EXPECT_LT(std::abs(correlation(out[t].pigment, out[t - 1].pigment)), 0.5);
    }
  }
}

TEST(WatercolorVideo, BidirectionalIsLessDistortedAtDisocclusions) {
  const int W = 128, H = 64, N = 40;
  std::vector<Image> clip;
  for (int t = 0; t < N; ++t) clip.push_back(dcurves::testing::occluder_frame(W, H, t, 24, 2, 10));
  double mean[2] = {0, 0};
  int k = 0;
  for (Advection a : {Advection::Bidirectional, Advection::MaxBecker}) {
    WatercolorOptions o;
    o.advection = a;
    o.keep_layers = true;
    o.threads = 2;
    auto w = WatercolorVideo::create(W, H, o);
    ASSERT_TRUE(w);
    std::vector<WatercolorFrame> out;
    for (const Image& im : clip) ASSERT_TRUE(w->push(im, &out));
    ASSERT_TRUE(w->finish(&out));
    ASSERT_EQ(out.size(), clip.size());
    // The background uncovered within the last 10 frames.
    double s = 0;
    long n = 0;
    for (int t = 10; t < N; ++t)
      for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x)
          if (dcurves::testing::uncovered(W, H, t, 24, 2, 10, 10, x, y)) s += out[t].distortion[y * W + x], ++n;
    ASSERT_GT(n, 0);
    mean[k++] = s / double(n);
  }
  EXPECT_LT(mean[0], 0.8 * mean[1]) << "bidirectional " << mean[0] << ", Max & Becker " << mean[1];
}

TEST(WatercolorVideo, RejectsBadArguments) {
  WatercolorOptions o;
  o.tau = {1};
  EXPECT_FALSE(WatercolorVideo::create(8, 8, o));
  o.tau = {};
  EXPECT_FALSE(WatercolorVideo::create(8, 8, o));
  o.tau = {2, 3, 4, 5, 6};
  EXPECT_FALSE(WatercolorVideo::create(8, 8, o));
  o = {};
  o.scale = 0;
  EXPECT_FALSE(WatercolorVideo::create(8, 8, o));
  o = {};
  o.pigment_texture = GreyTexture{3, 3, std::vector<float>(4)};
  EXPECT_FALSE(WatercolorVideo::create(8, 8, o));
  EXPECT_FALSE(WatercolorVideo::create(0, 8, {}));
  auto w = WatercolorVideo::create(8, 8, {});
  ASSERT_TRUE(w);
  std::vector<WatercolorFrame> out;
  EXPECT_FALSE(w->push(flat(9, 8, 0, 0, 0), &out));
  const MotionField m = constant_motion(8, 8, 0, 0);
  ASSERT_TRUE(w->push(flat(8, 8, 0.5f, 0.5f, 0.5f), &out));
  EXPECT_FALSE(w->push(flat(8, 8, 0.5f, 0.5f, 0.5f), m, m, &out)) << "flow, then exact motion";
  auto x = WatercolorVideo::create(8, 8, {});
  ASSERT_TRUE(x->push(flat(8, 8, 0.5f, 0.5f, 0.5f), m, MotionField{}, &out));
  EXPECT_FALSE(x->push(flat(8, 8, 0.5f, 0.5f, 0.5f), m, m, &out)) << "frame 0 had no forward motion";
}

}  // namespace
}  // namespace dcurves::watercolor
