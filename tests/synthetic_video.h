// SPDX-License-Identifier: GPL-3.0-or-later
// Synthetic clips with a known motion, shared by the video simplification's
// tests (tests/test_video_simplify.cpp) and its measures
// (bench/quality_video.cpp).
#pragma once

#include <dcurves/core/image.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

namespace dcurves::testing {

// A smooth background (periods 25–80 px) with a lattice of small bright and
// dark spots (radius 0.8–5 px, one per 16-px cell, anti-aliased): the thin
// features the filter removes, and the larger ones it keeps. Values ~0–1.
inline float spots(double x, double y) {
  double s = 0.5 + 0.12 * std::sin(x * 0.079 + 0.3) + 0.1 * std::sin(y * 0.11 - x * 0.05) +
             0.08 * std::sin((x + y) * 0.21 + 1.0);
  const double cx = std::floor(x / 16), cy = std::floor(y / 16);
  unsigned hsh = unsigned(long(cx) * 73856093L ^ long(cy) * 19349663L);
  auto rnd = [&]() {
    hsh = hsh * 1664525u + 1013904223u;
    return (hsh >> 8) / double(1u << 24);
  };
  const double ox = cx * 16 + 3 + 10 * rnd(), oy = cy * 16 + 3 + 10 * rnd(), r = 0.8 + 4.2 * rnd();
  const double sign = rnd() < 0.5 ? -1 : 1;
  s += sign * 0.35 * std::clamp(r + 0.5 - std::hypot(x - ox, y - oy), 0.0, 1.0);
  return float(s);
}

// Frame t: pixel (x, y) shows spots(where(x, y, t)) (as R = g, G = 0.8·g + 0.1,
// B = 1 − g), plus Gaussian noise σ (0–1) seeded by t.
template <class Where>
Image spots_frame(int w, int h, int t, Where where, double noise) {
  Image im;
  im.width = w, im.height = h;
  im.rgb.resize(std::size_t(w) * h * 3);
  std::mt19937 rng(7919u + unsigned(t));
  std::normal_distribution<float> n(0.f, float(noise > 0 ? noise : 1e-9));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double u, v;
      where(x, y, t, &u, &v);
      const float g = spots(u, v);
      float* p = im.pixel(y, x);
      const float e0 = noise > 0 ? n(rng) : 0.f, e1 = noise > 0 ? n(rng) : 0.f, e2 = noise > 0 ? n(rng) : 0.f;
      p[0] = g + e0, p[1] = 0.8f * g + 0.1f + e1, p[2] = 1.f - g + e2;
    }
  return im;
}

// Bilinear lookup of channel c at (x, y), clamped to the image.
inline float bilinear(const Image& im, double x, double y, int c) {
  x = std::clamp(x, 0.0, im.width - 1.0), y = std::clamp(y, 0.0, im.height - 1.0);
  const int x0 = std::min(int(x), im.width - 2), y0 = std::min(int(y), im.height - 2);
  const double fx = x - x0, fy = y - y0;
  auto v = [&](int i, int j) { return double(im.pixel(j, i)[c]); };
  return float((v(x0, y0) * (1 - fx) + v(x0 + 1, y0) * fx) * (1 - fy) +
               (v(x0, y0 + 1) * (1 - fx) + v(x0 + 1, y0 + 1) * fx) * fy);
}

// Pearson correlation of two equally long sequences.
inline double correlation(const std::vector<float>& a, const std::vector<float>& b) {
  double ma = 0, mb = 0;
  for (std::size_t k = 0; k < a.size(); ++k) ma += a[k], mb += b[k];
  ma /= double(a.size()), mb /= double(b.size());
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t k = 0; k < a.size(); ++k)
    sab += (a[k] - ma) * (b[k] - mb), saa += (a[k] - ma) * (a[k] - ma), sbb += (b[k] - mb) * (b[k] - mb);
  return sab / std::sqrt(saa * sbb);
}

// A static spots background and a side×side square of another texture
// crossing it left to right at `speed` px a frame, its left edge at
// x0 + speed·t, centred vertically (the video watercolor's disocclusions).
inline Image occluder_frame(int w, int h, int t, int side, double speed, double x0) {
  Image im = spots_frame(w, h, 0, [](double x, double y, int, double* u, double* v) { *u = x, *v = y; }, 0);
  const double left = x0 + speed * t;
  const int top = h / 2 - side / 2;
  for (int y = std::max(0, top); y < std::min(h, top + side); ++y)
    for (int x = std::max(0, int(std::ceil(left))); x < std::min(w, int(std::ceil(left)) + side); ++x) {
      const float g = spots(x - left + 300, y - top + 300);
      float* p = im.pixel(y, x);
      p[0] = 0.2f + 0.5f * g, p[1] = 0.9f - 0.3f * g, p[2] = 0.3f;
    }
  return im;
}

// True where pixel (x, y) of occluder_frame(w, h, t, …) shows background
// that the square covered within the last `age` frames (and covers no more).
inline bool uncovered(int w, int h, long t, int side, double speed, double x0, int age, int x, int y) {
  (void)w;
  const int top = h / 2 - side / 2;
  if (y < top || y >= top + side) return false;
  const int now = int(std::ceil(x0 + speed * double(t)));
  const int then = int(std::ceil(x0 + speed * double(std::max(0L, t - age))));
  return x >= then && x < now;
}

}  // namespace dcurves::testing
