// SPDX-License-Identifier: GPL-3.0-or-later
#include "attributes.h"

#include "lab.h"

#include <dcurves/format/geometry.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace dcurves::vectorize_detail {

namespace {

// Bilinear sample of the photo at canvas point p (pixel centres at +0.5),
// clamped to the image.
Rgb sample_photo(const AttributeSource& src, const Vec2& p) {
  const Image& img = *src.photo;
  const double x = std::clamp(p.x * src.to_photo_x - 0.5, 0.0, img.width - 1.0);
  const double y = std::clamp(p.y * src.to_photo_y - 0.5, 0.0, img.height - 1.0);
  const int x0 = std::min(static_cast<int>(x), img.width - 1), y0 = std::min(static_cast<int>(y), img.height - 1);
  const int x1 = std::min(x0 + 1, img.width - 1), y1 = std::min(y0 + 1, img.height - 1);
  const double fx = x - x0, fy = y - y0;
  Rgb out{0, 0, 0};
  for (int c = 0; c < 3; ++c) {
    const double a = img.pixel(y0, x0)[c], b = img.pixel(y0, x1)[c];
    const double d = img.pixel(y1, x0)[c], e = img.pixel(y1, x1)[c];
    out[c] = (a * (1 - fx) + b * fx) * (1 - fy) + (d * (1 - fx) + e * fx) * fy;
  }
  return out;
}

// Distance along the ray p + t·n, t in [1, d], at which another curve's
// edge is met (d when none).
double free_distance(const AttributeSource& src, const Vec2& p, const Vec2& n, double d) {
  if (!src.owner) return d;
  const Image& img = *src.photo;
  for (double t = 1.0; t <= d; t += 0.5) {
    const Vec2 q = p + t * n;
    const int x = static_cast<int>(std::floor(q.x * src.to_photo_x));
    const int y = static_cast<int>(std::floor(q.y * src.to_photo_y));
    if (x < 0 || y < 0 || x >= img.width || y >= img.height) return std::max(1.0, t - 0.5);
    const std::int32_t o = src.owner[static_cast<std::size_t>(y) * img.width + x];
    if (o >= 0 && o != src.self) return std::max(1.0, 0.5 * t);
  }
  return d;
}

struct Side {
  std::vector<glm::dvec3> lab;
  std::vector<Rgb> rgb;
};

// Outliers (§3.2): a sample deviates from the mean of the other inlier
// samples in its window by more than k standard deviations (and the floor)
// in L*, a* or b*. Repeated until nothing changes (at most 4 passes), so
// that two adjacent outliers do not hide each other by inflating the
// deviation. Returns the inlier mask.
std::vector<bool> inliers(const std::vector<glm::dvec3>& lab, const SampleOptions& o) {
  const std::size_t n = lab.size();
  std::vector<bool> in(n, true);
  const int half = std::max(1, o.outlier_window / 2);
  if (n < 3) return in;
  for (int pass = 0; pass < 4; ++pass) {
    std::vector<bool> next(n, true);
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t a = k >= std::size_t(half) ? k - half : 0, b = std::min(n - 1, k + half);
      glm::dvec3 sum{0}, sq{0};
      int m = 0;
      for (std::size_t i = a; i <= b; ++i) {
        if (i == k || !in[i]) continue;
        sum += lab[i];
        sq += lab[i] * lab[i];
        ++m;
      }
      if (m < 2) continue;
      const glm::dvec3 mean = sum / double(m);
      const glm::dvec3 var = glm::max(sq / double(m) - mean * mean, glm::dvec3(0));
      for (int c = 0; c < 3; ++c) {
        const double dev = std::fabs(lab[k][c] - mean[c]);
        if (dev > o.outlier_sigmas * std::sqrt(var[c]) && dev > o.outlier_floor) next[k] = false;
      }
    }
    if (std::none_of(next.begin(), next.end(), [](bool v) { return v; })) break;
    const bool same = next == in;
    in = std::move(next);
    if (same) break;
  }
  return in;
}

// The inlier mean over each sample's window (the value a stop takes).
std::vector<Rgb> smoothed(const std::vector<Rgb>& rgb, const std::vector<bool>& in, int window) {
  const std::size_t n = rgb.size();
  const int half = std::max(0, window / 2);
  std::vector<Rgb> out(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t a = k >= std::size_t(half) ? k - half : 0, b = std::min(n - 1, k + half);
    Rgb sum{0};
    int m = 0;
    for (std::size_t i = a; i <= b; ++i)
      if (in[i]) sum += rgb[i], ++m;
    out[k] = m ? sum / double(m) : rgb[k];
  }
  return out;
}

std::vector<ColorStop> color_stops(const std::vector<double>& s, const Side& side,
                                   const SampleOptions& o) {
  const std::vector<bool> in = inliers(side.lab, o);
  // Keep the inliers only; their window means are the candidate stops.
  const std::vector<Rgb> value = smoothed(side.rgb, in, o.outlier_window);
  std::vector<std::size_t> idx;
  for (std::size_t k = 0; k < s.size(); ++k)
    if (in[k]) idx.push_back(k);
  std::vector<glm::dvec3> lab(idx.size());
  for (std::size_t k = 0; k < idx.size(); ++k) lab[k] = srgb_to_lab(value[idx[k]]);
  // Deviation: ΔE between a sample and the stops' interpolation, which the
  // renderer does on sRGB-encoded values (spec §8).
  auto dev = [&](std::size_t k, std::size_t i, std::size_t j) {
    const double si = s[idx[i]], sj = s[idx[j]], sk = s[idx[k]];
    const double t = sj > si ? (sk - si) / (sj - si) : 0;
    const Rgb c = value[idx[i]] * (1 - t) + value[idx[j]] * t;
    return glm::length(srgb_to_lab(c) - lab[k]);
  };
  const std::vector<std::size_t> keep = douglas_peucker(idx.size(), o.color_tolerance, dev);
  std::vector<ColorStop> stops;
  for (std::size_t k : keep) {
    ColorStop st;
    st.pos = s[idx[k]];
    st.color = glm::clamp(value[idx[k]], Rgb(0), Rgb(1));
    stops.push_back(st);
  }
  // The first and last stops cover the whole curve (constant beyond them).
  stops.front().pos = 0;
  stops.back().pos = 1;
  if (stops.size() == 1) stops.push_back(ColorStop{1, stops.front().color});
  return stops;
}

}  // namespace

std::vector<std::size_t> douglas_peucker(
    std::size_t n, double tolerance,
    const std::function<double(std::size_t, std::size_t, std::size_t)>& deviation) {
  std::vector<std::size_t> out;
  if (n == 0) return out;
  if (n == 1) return {0};
  std::vector<bool> keep(n, false);
  keep[0] = keep[n - 1] = true;
  // Iterative (explicit stack): chains may have thousands of samples.
  std::vector<std::pair<std::size_t, std::size_t>> stack{{0, n - 1}};
  while (!stack.empty()) {
    auto [i, j] = stack.back();
    stack.pop_back();
    if (j <= i + 1) continue;
    double worst = -1;
    std::size_t at = i;
    for (std::size_t k = i + 1; k < j; ++k) {
      const double d = deviation(k, i, j);
      if (d > worst) worst = d, at = k;
    }
    if (worst > tolerance) {
      keep[at] = true;
      stack.push_back({i, at});
      stack.push_back({at, j});
    }
  }
  for (std::size_t k = 0; k < n; ++k)
    if (keep[k]) out.push_back(k);
  return out;
}

void sample_attributes(Curve& c, const AttributeSource& src, const SampleOptions& o,
                       bool with_blur, const std::function<double(double)>& blur_of) {
  const ArcLength arc(c);
  const double len = arc.total();
  const std::size_t n =
      std::max<std::size_t>(2, static_cast<std::size_t>(std::ceil(len / std::max(0.05, o.spacing))) + 1);
  std::vector<double> s(n), sig(n);
  Side left, right;
  left.rgb.resize(n), right.rgb.resize(n), left.lab.resize(n), right.lab.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    s[k] = double(k) / double(n - 1);
    const CurveParam cp = arc.param(s[k]);
    const Cubic seg = c.segment(cp.segment);
    const Vec2 p = bezier_point(seg, cp.t);
    Vec2 d = bezier_derivative(seg, cp.t);
    if (glm::length(d) < 1e-12) d = seg[3] - seg[0];
    if (glm::length(d) < 1e-12) d = Vec2(1, 0);
    const Vec2 tan = glm::normalize(d);
    const Vec2 nl(tan.y, -tan.x);  // left normal, y-down canvas (document.h)
    const double sigma = src.sigma_at ? src.sigma_at(p) : o.fixed_sigma;
    sig[k] = sigma;
    // 3σ of the edge's blur (§3.3), σ = 0 for a sharp edge, floored.
    const double blur = blur_of ? blur_of(sigma) : sigma;
    const double off = std::max(o.min_offset, o.offset_factor * blur);
    const double dl = free_distance(src, p, nl, off), dr = free_distance(src, p, -nl, off);
    left.rgb[k] = sample_photo(src, p + dl * nl);
    right.rgb[k] = sample_photo(src, p - dr * nl);
    left.lab[k] = srgb_to_lab(left.rgb[k]);
    right.lab[k] = srgb_to_lab(right.rgb[k]);
  }
  c.left = color_stops(s, left, o);
  c.right = color_stops(s, right, o);
  if (with_blur) {
    std::vector<double> b(n);
    for (std::size_t k = 0; k < n; ++k) b[k] = blur_of ? blur_of(sig[k]) : sig[k];
    // Median over the outlier window, then Douglas–Peucker on σ.
    std::vector<double> med(n);
    const int half = std::max(0, o.outlier_window / 2);
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t a = k >= std::size_t(half) ? k - half : 0, e = std::min(n - 1, k + half);
      std::vector<double> w(b.begin() + a, b.begin() + e + 1);
      std::nth_element(w.begin(), w.begin() + w.size() / 2, w.end());
      med[k] = w[w.size() / 2];
    }
    auto dev = [&](std::size_t k, std::size_t i, std::size_t j) {
      const double t = s[j] > s[i] ? (s[k] - s[i]) / (s[j] - s[i]) : 0;
      return std::fabs(med[i] * (1 - t) + med[j] * t - med[k]);
    };
    c.blur.clear();
    const std::vector<std::size_t> keep = douglas_peucker(n, o.blur_tolerance, dev);
    bool any = false;
    for (std::size_t k : keep) {
      c.blur.push_back(BlurStop{s[k], std::max(0.0, med[k])});
      any = any || med[k] > 0;
    }
    if (!any) c.blur.clear();  // sharp everywhere: no attribute (spec §7.4)
  }
}

}  // namespace dcurves::vectorize_detail
