// SPDX-License-Identifier: GPL-3.0-or-later
// Solid textures and the object-space infinite zoom (thesis Part III ch. 5
// §2.1–2.2; include/dcurves/scene/solid.h).
#include <dcurves/image/image_io.h>
#include <dcurves/scene/solid.h>

#include <gtest/gtest.h>

#include "solid_sample.h"
#include "testing.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace {

using dcurves::scene::dynamic_sample;
using dcurves::scene::Mapping;
using dcurves::scene::SolidTexture;
using dcurves::scene::zoom_cycle;

SolidTexture noise() { return *dcurves::scene::solid_noise(32, 8, 2, 0.5, 3); }

TEST(ZoomCycle, WeightsAreTheThesisLinearBlend) {
  for (float s : {0.0f, 0.25f, 0.5f, 0.75f, 0.999f}) {
    const auto c = zoom_cycle(std::exp2(3.0f + s));
    EXPECT_EQ(c.k, 3);
    EXPECT_NEAR(c.s, s, 1e-5);
    EXPECT_NEAR(c.alpha[0], s / 2, 1e-5);
    EXPECT_NEAR(c.alpha[1], 0.5 - s / 6, 1e-5);
    EXPECT_NEAR(c.alpha[2], 1.0 / 3 - s / 6, 1e-5);
    EXPECT_NEAR(c.alpha[3], 1.0 / 6 - s / 6, 1e-5);
    EXPECT_NEAR(c.alpha[0] + c.alpha[1] + c.alpha[2] + c.alpha[3], 1.0, 1e-6);
    EXPECT_FLOAT_EQ(c.rate, 1.0f / 8);
  }
  // Below 1 the cycle index is negative; an exact power of two starts a cycle.
  EXPECT_EQ(zoom_cycle(0.3f).k, -2);
  EXPECT_EQ(zoom_cycle(4.0f).k, 2);
  EXPECT_EQ(zoom_cycle(4.0f).s, 0.0f);
}

// The first octave appears at the start of a cycle, the last is gone at its
// end, and each octave's weight at the end is the next one's at the start.
TEST(ZoomCycle, WeightsJoinAcrossCycles) {
  const auto start = zoom_cycle(2.0f);
  const auto end = zoom_cycle(std::nextafter(2.0f, 0.0f));
  EXPECT_EQ(start.alpha[0], 0.0f);
  EXPECT_NEAR(end.alpha[3], 0.0f, 1e-6);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(end.alpha[i], start.alpha[i + 1], 1e-6);
}

// Doubling the depth is halving the texture coordinates (one zoom cycle).
TEST(DynamicTexture, DoublingTheDepthHalvesTheCoordinates) {
  const SolidTexture t = noise();
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-3.0f, 3.0f), zd(1.0f, 2.0f);
  for (int n = 0; n < 200; ++n) {
    const glm::vec3 q(u(rng), u(rng), u(rng));
    const float z = zd(rng);
    EXPECT_NEAR(dynamic_sample(t, q, 2 * z), dynamic_sample(t, 0.5f * q, z), 1e-5);
    EXPECT_NEAR(dynamic_sample(t, q, 8 * z), dynamic_sample(t, 0.125f * q, z), 1e-5);
  }
}

// No popping (§2.2): through s = 1 → 0 the value changes as little as at
// any other step of the same size, where blending without the octave shift
// jumps.
TEST(DynamicTexture, NoPoppingThroughACycleBoundary) {
  const SolidTexture t = noise();
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(-3.0f, 3.0f);
  double worst_cross = 0, worst_inside = 0, worst_unshifted = 0;
  const float eps = 1e-3f;
  for (int n = 0; n < 300; ++n) {
    const glm::vec3 q(u(rng), u(rng), u(rng));
    const float z = 4.0f;
    worst_cross = std::max(worst_cross, double(std::fabs(dynamic_sample(t, q, z * (1 + eps)) -
                                                         dynamic_sample(t, q, z * (1 - eps)))));
    worst_inside = std::max(worst_inside, double(std::fabs(dynamic_sample(t, q, 1.5f * z * (1 + eps)) -
                                                          dynamic_sample(t, q, 1.5f * z * (1 - eps)))));
    // The same weights without the octave shift: k kept at 1 past z = 4.
    const auto a = zoom_cycle(z * (1 - eps)), b = zoom_cycle(z * (1 + eps));
    float va = 0, vb = 0;
    for (int i = 0; i < 4; ++i) {
      const float r = std::ldexp(1.0f, i) * a.rate;
      va += a.alpha[i] * t.sample(r * q);
      vb += b.alpha[i] * t.sample(r * q);
    }
    worst_unshifted = std::max(worst_unshifted, double(std::fabs(va - vb)));
  }
  EXPECT_LT(worst_cross, 3 * worst_inside + 1e-4);
  EXPECT_LT(worst_cross, 0.02);
  EXPECT_GT(worst_unshifted, 0.2);  // what the shift prevents
}

// A fixed mapping does not depend on the depth.
TEST(DynamicTexture, FixedMappingIgnoresTheDepth) {
  const SolidTexture t = noise();
  const glm::vec3 q(0.3f, 1.7f, -0.4f);
  const float v = dynamic_sample(t, q, 1.0f, Mapping::Fixed);
  for (float z : {0.1f, 3.0f, 77.0f}) EXPECT_EQ(dynamic_sample(t, q, z, Mapping::Fixed), v);
  EXPECT_EQ(dynamic_sample(t, q, 1.0f, Mapping::InfiniteZoom), v);
}

// The renderer's fast lookup (16-bit quads, SSE2 lanes per octave) against
// the reference four trilinear lookups, at any coordinate (negative, far
// from the origin: the 64-bit fallback) and zoom cycle.
TEST(DynamicTexture, FastLookupEqualsTheReference) {
  const SolidTexture t = *dcurves::scene::solid_noise(32, 8, 3, 0.5, 4);
  const auto quads = dcurves::scene::detail::make_quads(t);
  const auto [lo, hi] = std::minmax_element(t.v.begin(), t.v.end());
  const float step = (*hi - *lo) / 65535.0f;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-4.0f, 4.0f), zd(-3.0f, 8.0f);
  double worst = 0;
  for (int n = 0; n < 20000; ++n) {
    const float far = n % 100 == 0 ? 3e6f : 1.0f;
    const glm::vec3 q(u(rng) * far, u(rng), u(rng));
    const auto zc = zoom_cycle(std::exp2(zd(rng)));
    const float want = dcurves::scene::detail::dynamic(t, q, zc);
    const float got = dcurves::scene::detail::dynamic(quads, q, zc);
    worst = std::max(worst, double(std::fabs(got - want)));
  }
  EXPECT_LT(worst, step + 1e-5);  // half a step of rounding each way, and float rounding
  EXPECT_GT(worst, 0.0);          // it is a second implementation
}

TEST(SolidTexture, TrilinearHitsTexelCentresAndWraps) {
  SolidTexture t;
  t.size = 4;
  t.v.resize(64);
  for (int i = 0; i < 64; ++i) t.v[i] = float(i);
  for (int z = 0; z < 4; ++z)
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 4; ++x) {
        const glm::vec3 q((x + 0.5f) / 4, (y + 0.5f) / 4, (z + 0.5f) / 4);
        EXPECT_FLOAT_EQ(t.sample(q), t.v[(z * 4 + y) * 4 + x]);
        EXPECT_FLOAT_EQ(t.sample(q + glm::vec3(3.0f, -2.0f, 1.0f)), t.v[(z * 4 + y) * 4 + x]);
      }
  // Halfway between texels 1 and 2 along x, and across the wrap (3 → 0).
  EXPECT_FLOAT_EQ(t.sample({2.0f / 4, 0.5f / 4, 0.5f / 4}), 1.5f);
  EXPECT_FLOAT_EQ(t.sample({0.0f, 0.5f / 4, 0.5f / 4}), 1.5f);
}

TEST(SolidTexture, NoiseIsStandardisedAndSeamless) {
  const SolidTexture t = *dcurves::scene::solid_noise(32, 8, 2, 0.5, 9);
  double s = 0, s2 = 0;
  for (float v : t.v) s += v, s2 += double(v) * v;
  const double n = double(t.v.size());
  EXPECT_NEAR(s / n, 0.0, 1e-4);
  EXPECT_NEAR(std::sqrt(s2 / n), 1.0, 1e-3);
  // Neighbour differences across the period's faces are like inside.
  double inside = 0, across = 0;
  for (int z = 0; z < 32; ++z)
    for (int y = 0; y < 32; ++y) {
      const float* row = t.v.data() + (z * 32 + y) * 32;
      inside += std::fabs(row[16] - row[15]);
      across += std::fabs(row[0] - row[31]);
    }
  EXPECT_LT(across, 1.5 * inside);
  EXPECT_GT(across, 0.5 * inside);
  EXPECT_FALSE(dcurves::scene::solid_noise(24, 8, 2, 0.5, 1));  // not a power of two
  EXPECT_FALSE(dcurves::scene::solid_noise(32, 4, 4, 0.5, 1));  // cells below one texel
}

// The equaliser makes the dynamic values uniform: a tone t inks 1 − t.
TEST(Equalizer, MakesTheDynamicValuesUniform) {
  const SolidTexture t = dcurves::scene::solid_hatching(32, 4);
  const auto eq = dcurves::scene::equalizer(t, Mapping::InfiniteZoom, 1 << 15, 5);
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> f(20000);
  for (float& x : f) x = eq(dynamic_sample(t, {u(rng) * 5, u(rng) * 5, u(rng) * 5}, std::exp2(4 * u(rng))));
  std::sort(f.begin(), f.end());
  double ks = 0;
  for (std::size_t i = 0; i < f.size(); ++i) ks = std::max(ks, std::fabs(double(f[i]) - double(i) / f.size()));
  EXPECT_LT(ks, 0.03);
}

TEST(SolidTexture, ThresholdStructures) {
  // Hatching: 1 on the planes x + y + z = m/lines, falling linearly.
  const SolidTexture h = dcurves::scene::solid_hatching(64, 4);
  EXPECT_NEAR(h.sample({0.125f, 0.0f, 0.0f}), h.sample({0.0f, 0.125f, 0.0f}), 1e-5);
  EXPECT_GT(h.sample({0.25f, 0.0f, 0.0f}), 0.9f);   // on a plane (u = 1)
  EXPECT_LT(h.sample({0.125f, 0.0f, 0.0f}), 0.55f); // halfway between planes
  // Stipple: values in [0, 1], peaks of 1 near the points.
  const SolidTexture s = dcurves::scene::solid_stipple(32, 4, 1);
  const auto [lo, hi] = std::minmax_element(s.v.begin(), s.v.end());
  EXPECT_GE(*lo, 0.0f);
  EXPECT_LE(*hi, 1.0f);
  EXPECT_GT(*hi, 0.85f);
  // Checker: 0 and 1 alternate by cube.
  const SolidTexture c = dcurves::scene::solid_checker(16, 4);
  EXPECT_EQ(c.sample({0.1f, 0.1f, 0.1f}), 0.0f);
  EXPECT_EQ(c.sample({0.35f, 0.1f, 0.1f}), 1.0f);
  EXPECT_EQ(c.sample({0.35f, 0.35f, 0.1f}), 0.0f);
}

TEST(SolidTexture, ReadsAVolumeFromSlices) {
  const auto dir = dcurves::testing::temp_dir();
  for (int z = 0; z < 8; ++z) {
    dcurves::Image img;
    img.width = img.height = 8;
    img.rgb.assign(8 * 8 * 3, 0.0f);
    for (int i = 0; i < 64; ++i)
      for (int ch = 0; ch < 3; ++ch) img.rgb[3 * i + ch] = float((z * 64 + i) % 256) / 255.0f;
    char name[32];
    std::snprintf(name, sizeof name, "s%02d.png", z);
    ASSERT_TRUE(dcurves::write_image(img, (dir / name).string()));
  }
  auto t = dcurves::scene::read_solid_texture((dir / "s%02d.png").string());
  ASSERT_TRUE(t) << t.error().to_string();
  ASSERT_EQ(t->size, 8);
  for (int z = 0; z < 8; ++z)
    for (int i = 0; i < 64; ++i) EXPECT_NEAR(t->v[z * 64 + i], float((z * 64 + i) % 256) / 255.0f, 1e-5);
  // One slice too few.
  std::filesystem::remove(dir / "s07.png");
  auto short_stack = dcurves::scene::read_solid_texture((dir / "s%02d.png").string());
  ASSERT_FALSE(short_stack);
  EXPECT_EQ(short_stack.error().code, dcurves::ErrorCode::Invalid);
}

}  // namespace
