// SPDX-License-Identifier: GPL-3.0-or-later
// Helpers shared by the raster tests: documents built in code, image
// comparison, diff images.
#pragma once

#include <dcurves/format/document.h>
#include <dcurves/image/image_io.h>
#include <dcurves/raster/render.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

namespace dcurves::rtest {

inline Curve line(Vec2 a, Vec2 b, Rgb left, Rgb right, double sigma = 0) {
  Curve c;
  c.points = {a, a + (b - a) / 3.0, a + (b - a) * (2.0 / 3.0), b};
  c.left = {{0, left}};
  c.right = {{0, right}};
  if (sigma > 0) c.blur = {{0, sigma}};
  return c;
}

// A circle as 4 cubics, clockwise on the y-down canvas: its left normal
// points outwards, so `left` is the outside colour.
inline Curve circle(Vec2 c, double r, Rgb outside, Rgb inside, double sigma = 0) {
  const double k = 0.5522847498307936 * r;
  Curve cv;
  cv.points = {c + Vec2(r, 0),  c + Vec2(r, k),   c + Vec2(k, r),   c + Vec2(0, r),
               c + Vec2(-k, r), c + Vec2(-r, k),  c + Vec2(-r, 0),  c + Vec2(-r, -k),
               c + Vec2(-k, -r), c + Vec2(0, -r), c + Vec2(k, -r),  c + Vec2(r, -k),
               c + Vec2(r, 0)};
  cv.closed = true;
  cv.left = {{0, outside}};
  cv.right = {{0, inside}};
  if (sigma > 0) cv.blur = {{0, sigma}};
  return cv;
}

inline Document doc_of(double w, double h, std::vector<Curve> curves) {
  Document d;
  d.canvas = {w, h};
  d.curves = std::move(curves);
  for (std::size_t i = 0; i < d.curves.size(); ++i) d.curves[i].id = "c" + std::to_string(i);
  return d;
}

inline double max_diff(const Image& a, const Image& b) {
  double m = 0;
  for (std::size_t k = 0; k < a.rgb.size(); ++k) m = std::max(m, double(std::fabs(a.rgb[k] - b.rgb[k])));
  return m;
}

inline double psnr(const Image& a, const Image& b) {
  double s = 0;
  for (std::size_t k = 0; k < a.rgb.size(); ++k) {
    const double d = std::clamp(double(a.rgb[k]), 0.0, 1.0) - std::clamp(double(b.rgb[k]), 0.0, 1.0);
    s += d * d;
  }
  s /= double(a.rgb.size());
  return s > 0 ? 10 * std::log10(1.0 / s) : 200.0;
}

// 2x2 box downsampling.
inline Image downsample2(const Image& a) {
  Image o;
  o.width = a.width / 2;
  o.height = a.height / 2;
  o.rgb.resize(std::size_t(o.width) * o.height * 3);
  for (int i = 0; i < o.height; ++i)
    for (int j = 0; j < o.width; ++j)
      for (int c = 0; c < 3; ++c)
        o.pixel(i, j)[c] = 0.25f * (a.pixel(2 * i, 2 * j)[c] + a.pixel(2 * i, 2 * j + 1)[c] +
                                    a.pixel(2 * i + 1, 2 * j)[c] + a.pixel(2 * i + 1, 2 * j + 1)[c]);
  return o;
}

// |a - b| amplified, written as PNG; returns the path.
inline std::string write_diff(const Image& a, const Image& b, const std::filesystem::path& dir,
                              const std::string& name, double gain = 10) {
  Image d = a;
  for (std::size_t k = 0; k < d.rgb.size(); ++k) d.rgb[k] = float(std::fabs(a.rgb[k] - b.rgb[k]) * gain);
  const std::string p = (dir / (name + "-diff.png")).string();
  (void)write_image(d, p);
  (void)write_image(a, (dir / (name + "-a.png")).string());
  (void)write_image(b, (dir / (name + "-b.png")).string());
  return p;
}

}  // namespace dcurves::rtest
