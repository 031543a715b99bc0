// SPDX-License-Identifier: GPL-3.0-or-later
// The vectorizer's stages on their own: CIE L*a*b* conversion, pixel-chain
// tracing, Douglas–Peucker, and colour sampling along a curve.
#include "attributes.h"
#include <dcurves/vectorize/chains.h>
#include "lab.h"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <random>

namespace dcurves::vectorize_detail {
using namespace chains;
namespace {

// Reference values: CIE L*a*b* (D65) of sRGB primaries, as published by
// Bruce Lindbloom's calculator and colormine.org (rounded to 0.01).
TEST(Lab, KnownColours) {
  struct Case {
    glm::dvec3 rgb, lab;
  };
  const Case cases[] = {
      {{1, 1, 1}, {100.0, 0.0, 0.0}},
      {{0, 0, 0}, {0.0, 0.0, 0.0}},
      {{1, 0, 0}, {53.24, 80.09, 67.20}},
      {{0, 1, 0}, {87.73, -86.18, 83.18}},
      {{0, 0, 1}, {32.30, 79.19, -107.86}},
      {{0.5, 0.5, 0.5}, {53.39, 0.0, 0.0}},
  };
  for (const Case& c : cases) {
    const glm::dvec3 lab = srgb_to_lab(c.rgb);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(lab[k], c.lab[k], 0.02) << "rgb " << c.rgb.r << "," << c.rgb.g << "," << c.rgb.b;
  }
}

TEST(Lab, RoundTrip) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 1000; ++i) {
    const glm::dvec3 c{u(rng), u(rng), u(rng)};
    const glm::dvec3 back = lab_to_srgb(srgb_to_lab(c));
    for (int k = 0; k < 3; ++k) ASSERT_NEAR(back[k], c[k], 1e-9);
  }
}

struct Mask {
  int w, h;
  std::vector<std::uint8_t> m;
  Mask(int w_, int h_) : w(w_), h(h_), m(std::size_t(w_) * h_, 0) {}
  void set(int x, int y) { m[std::size_t(y) * w + x] = 1; }
};

bool adjacent(const Pixel& a, const Pixel& b) {
  return std::max(std::abs(a.x - b.x), std::abs(a.y - b.y)) == 1;
}

void expect_connected(const Chain& c) {
  for (std::size_t i = 1; i < c.pixels.size(); ++i)
    EXPECT_TRUE(adjacent(c.pixels[i - 1], c.pixels[i])) << "gap at " << i;
  if (c.closed) {
    EXPECT_TRUE(adjacent(c.pixels.front(), c.pixels.back()));
  }
}

TEST(Chains, StraightLineIsOneOpenChain) {
  Mask m(40, 20);
  for (int x = 5; x < 35; ++x) m.set(x, 10);
  auto chains = trace_chains(m.m.data(), m.w, m.h, 5);
  ASSERT_EQ(chains.size(), 1u);
  EXPECT_FALSE(chains[0].closed);
  EXPECT_EQ(chains[0].pixels.size(), 30u);
  const Pixel a = chains[0].pixels.front(), b = chains[0].pixels.back();
  EXPECT_EQ(std::min(a.x, b.x), 5);
  EXPECT_EQ(std::max(a.x, b.x), 34);
  expect_connected(chains[0]);
}

TEST(Chains, StaircaseIsThinnedToOneChain) {
  // A 4-connected staircase (as Canny leaves): every step has a redundant
  // corner pixel; thinning must leave one 8-connected chain.
  Mask m(40, 40);
  for (int k = 0; k < 25; ++k) {
    m.set(5 + k, 5 + k);
    m.set(6 + k, 5 + k);
  }
  auto chains = trace_chains(m.m.data(), m.w, m.h, 5);
  ASSERT_EQ(chains.size(), 1u);
  EXPECT_GE(chains[0].pixels.size(), 24u);
  expect_connected(chains[0]);
}

TEST(Chains, JunctionSplitsAndIsShared) {
  // A T: a horizontal bar and a vertical stem meeting at (20, 10).
  Mask m(41, 41);
  for (int x = 5; x <= 35; ++x) m.set(x, 10);
  for (int y = 11; y <= 35; ++y) m.set(20, y);
  auto chains = trace_chains(m.m.data(), m.w, m.h, 3);
  ASSERT_EQ(chains.size(), 3u);
  // Each chain ends at the junction or one pixel from it (the thinned
  // junction may be any pixel of its 8-neighbourhood).
  for (const Chain& c : chains) {
    expect_connected(c);
    EXPECT_FALSE(c.closed);
    auto near_junction = [](const Pixel& p) { return std::abs(p.x - 20) <= 1 && std::abs(p.y - 10) <= 1; };
    EXPECT_TRUE(near_junction(c.pixels.front()) || near_junction(c.pixels.back()));
  }
  std::size_t total = 0;
  for (const Chain& c : chains) total += c.pixels.size();
  EXPECT_GE(total, 31u + 25u);  // every pixel in some chain (junction counted more than once)
}

TEST(Chains, RingIsOneClosedChain) {
  Mask m(60, 60);
  // A digital circle of radius 20: 8-connected after thinning.
  for (int a = 0; a < 2000; ++a) {
    const double t = 2 * M_PI * a / 2000;
    m.set(static_cast<int>(std::lround(30 + 20 * std::cos(t))), static_cast<int>(std::lround(30 + 20 * std::sin(t))));
  }
  auto chains = trace_chains(m.m.data(), m.w, m.h, 5);
  ASSERT_EQ(chains.size(), 1u);
  EXPECT_TRUE(chains[0].closed);
  EXPECT_GE(chains[0].pixels.size(), 100u);  // 2π·20 ≈ 126 with diagonal steps fewer
  expect_connected(chains[0]);
}

TEST(Chains, DespeckleDropsShortChains) {
  Mask m(40, 40);
  for (int x = 5; x < 9; ++x) m.set(x, 5);    // 4 px
  for (int x = 5; x < 10; ++x) m.set(x, 20);  // 5 px
  ChainStats st;
  auto chains = trace_chains(m.m.data(), m.w, m.h, 5, &st);
  ASSERT_EQ(chains.size(), 1u);
  EXPECT_EQ(chains[0].pixels.size(), 5u);
  EXPECT_EQ(st.dropped_short, 1u);
}

TEST(Chains, EmptyAndFullBorders) {
  Mask m(10, 10);
  EXPECT_TRUE(trace_chains(m.m.data(), m.w, m.h, 1).empty());
  for (int x = 0; x < 10; ++x) m.set(x, 0);  // along the image border
  auto chains = trace_chains(m.m.data(), m.w, m.h, 1);
  ASSERT_EQ(chains.size(), 1u);
  EXPECT_EQ(chains[0].pixels.size(), 10u);
}

TEST(DouglasPeucker, KeepsCornersOnly) {
  // y = |x − 10| sampled at integers: only the ends and the apex survive.
  std::vector<double> y(21);
  for (int x = 0; x <= 20; ++x) y[x] = std::abs(x - 10);
  auto dev = [&](std::size_t k, std::size_t i, std::size_t j) {
    const double t = double(k - i) / double(j - i);
    return std::fabs(y[i] * (1 - t) + y[j] * t - y[k]);
  };
  EXPECT_EQ(douglas_peucker(21, 0.5, dev), (std::vector<std::size_t>{0, 10, 20}));
  // A tolerance above the apex's deviation (10) keeps the ends only.
  EXPECT_EQ(douglas_peucker(21, 10.5, dev), (std::vector<std::size_t>{0, 20}));
  EXPECT_EQ(douglas_peucker(1, 1, dev), (std::vector<std::size_t>{0}));
}

// A vertical curve on a half red / half blue image: walking down (+y), the
// left hand is +x (document.h: left normal (ty, −tx)), the blue half.
TEST(Attributes, SidesOfATwoColourImage) {
  Image img;
  img.width = 64;
  img.height = 64;
  img.rgb.assign(64 * 64 * 3, 0.f);
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j) {
      float* p = img.pixel(i, j);
      if (j < 32) p[0] = 1;  // red on the left of the picture
      else p[2] = 1;         // blue on the right
    }
  Curve c;
  c.points = {{32, 4}, {32, 20}, {32, 40}, {32, 60}};
  AttributeSource src;
  src.photo = &img;
  SampleOptions o;
  sample_attributes(c, src, o, false, {});
  ASSERT_FALSE(c.left.empty());
  ASSERT_FALSE(c.right.empty());
  for (const ColorStop& s : c.left) EXPECT_NEAR(glm::length(s.color - Rgb(0, 0, 1)), 0, 1e-6);
  for (const ColorStop& s : c.right) EXPECT_NEAR(glm::length(s.color - Rgb(1, 0, 0)), 0, 1e-6);
  EXPECT_EQ(c.left.size(), 2u);  // constant colour: the two end stops only
  EXPECT_EQ(c.left.front().pos, 0);
  EXPECT_EQ(c.left.back().pos, 1);
}

TEST(Attributes, OutliersAreRejectedAndGradientsKept) {
  // Left side (x < 32 when walking up): a horizontal ramp along the curve
  // from black to white, with isolated white specks; right side grey.
  Image img;
  img.width = 64;
  img.height = 128;
  img.rgb.assign(std::size_t(64) * 128 * 3, 0.5f);
  for (int i = 0; i < 128; ++i)
    for (int j = 0; j < 32; ++j) {
      float* p = img.pixel(i, j);
      const float v = i / 127.0f;
      p[0] = p[1] = p[2] = v;
      if (i % 16 == 5) p[0] = p[1] = p[2] = (v < 0.5f ? 1.0f : 0.0f);  // speck rows
    }
  Curve c;  // walking up (−y): the left hand is −x
  c.points = {{32, 124}, {32, 90}, {32, 40}, {32, 4}};
  AttributeSource src;
  src.photo = &img;
  SampleOptions o;
  o.color_tolerance = 3;
  sample_attributes(c, src, o, false, {});
  // Every left stop is close to the ramp value at its height (specks gone).
  for (const ColorStop& s : c.left) {
    const double y = 124 - s.pos * 120;  // arc-length fraction → canvas y
    const double want = std::clamp((y - 0.5) / 127.0, 0.0, 1.0);
    EXPECT_NEAR(s.color.r, want, 0.06) << "stop at " << s.pos;
  }
  EXPECT_GE(c.left.size(), 2u);
  for (const ColorStop& s : c.right) EXPECT_NEAR(s.color.g, 0.5, 1e-6);
}

TEST(Attributes, RaysStopBeforeAnotherEdge) {
  // A thin 3 px stripe of green between two curves; beyond it, red. With
  // obstacles the left samples of the first curve stay inside the stripe.
  Image img;
  img.width = 64;
  img.height = 64;
  img.rgb.assign(64 * 64 * 3, 0.f);
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j) {
      float* p = img.pixel(i, j);
      if (j >= 30 && j < 34) p[1] = 1;
      else p[0] = 1;
    }
  std::vector<std::int32_t> owner(64 * 64, -1);
  for (int i = 0; i < 64; ++i) owner[i * 64 + 30] = 0, owner[i * 64 + 34] = 1;
  Curve c;  // at x = 30, walking down: left = +x = into the stripe
  c.points = {{30, 4}, {30, 20}, {30, 40}, {30, 60}};
  AttributeSource src;
  src.photo = &img;
  src.owner = owner.data();
  src.self = 0;
  SampleOptions o;
  o.min_offset = 6;  // would reach the red beyond the stripe
  sample_attributes(c, src, o, false, {});
  for (const ColorStop& s : c.left) EXPECT_GT(s.color.g, 0.9) << s.color.r;
  src.owner = nullptr;
  sample_attributes(c, src, o, false, {});
  for (const ColorStop& s : c.left) EXPECT_GT(s.color.r, 0.9);
}

}  // namespace
}  // namespace dcurves::vectorize_detail
