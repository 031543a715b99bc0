// SPDX-License-Identifier: GPL-3.0-or-later
// Detail removal and shape abstraction (thesis ch. 2 §3.3, §4.1, §4.2, §4.4):
// edge chains → step gradient field with contrast correction → Poisson
// solve → re-blur. Header: include/dcurves/convert/abstract.h.
#include <dcurves/convert/abstract.h>
#include <dcurves/raster/render.h>
#include <dcurves/format/memory.h>

#include <dcurves/vectorize/chains.h>
#include "convert_util.h"

#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <numbers>
#include <numeric>

namespace dcurves {

using convert_detail::check_mask;
using convert_detail::Clock;
using convert_detail::seconds_since;
using convert_detail::ThreadScope;
using chains::Chain;
using chains::trace_chains;

namespace {

// One point of a chain's polyline.
struct Node {
  double x = 0, y = 0;           // where the edge is drawn (finest or last-scale position)
  std::array<float, 3> a{};      // step amplitude per channel, towards the polyline's left normal
  bool keep = true;              // passes the (local) level
  float sigma = 0;               // re-blur σ of this edge point
};

// Adds the crossings of segment p→q with the links between pixel centres to
// the link differences gx (u(i,j+1) − u(i,j)) and gy (u(i+1,j) − u(i,j)).
// The left normal of the segment is N = (−dy, dx) (y down); the value on the
// N side minus the other is the amplitude, interpolated along the segment.
// Half-open intervals along each axis make a polyline through a link line
// count once (and a touch not at all).
void rasterize(const Node& p, const Node& q, int w, int h, std::vector<float>& gx,
               std::vector<float>& gy) {
  const double dx = q.x - p.x, dy = q.y - p.y;
  // Horizontal links: the lines y = i + ½ between centres (j+½) and (j+1½).
  if (dy != 0) {
    const double y0 = std::min(p.y, q.y), y1 = std::max(p.y, q.y);
    const double sign = dy > 0 ? -1.0 : 1.0;  // sign of N.x = −dy
    for (int i = std::max(0, int(std::ceil(y0 - 0.5))); i < h; ++i) {
      const double yc = i + 0.5;
      if (yc >= y1) break;
      if (yc < y0) continue;
      const double t = (yc - p.y) / dy;
      const double x = p.x + t * dx;
      const int j = int(std::floor(x - 0.5));
      if (j < 0 || j >= w - 1) continue;
      float* g = gx.data() + 3 * (std::size_t(i) * w + j);
      for (int c = 0; c < 3; ++c) g[c] += float(sign * ((1 - t) * p.a[c] + t * q.a[c]));
    }
  }
  // Vertical links: the lines x = j + ½.
  if (dx != 0) {
    const double x0 = std::min(p.x, q.x), x1 = std::max(p.x, q.x);
    const double sign = dx > 0 ? 1.0 : -1.0;  // sign of N.y = dx
    for (int j = std::max(0, int(std::ceil(x0 - 0.5))); j < w; ++j) {
      const double xc = j + 0.5;
      if (xc >= x1) break;
      if (xc < x0) continue;
      const double t = (xc - p.x) / dx;
      const double y = p.y + t * dy;
      const int i = int(std::floor(y - 0.5));
      if (i < 0 || i >= h - 1) continue;
      float* g = gy.data() + 3 * (std::size_t(i) * w + j);
      for (int c = 0; c < 3; ++c) g[c] += float(sign * ((1 - t) * p.a[c] + t * q.a[c]));
    }
  }
}

Status check_options(const Image& photo, const AbstractOptions& o) {
  if (photo.width <= 0 || photo.height <= 0 ||
      photo.rgb.size() != std::size_t(photo.width) * photo.height * 3)
    return make_error(ErrorCode::Argument, "abstract: empty or malformed image");
  if (!(o.level >= 0) || !std::isfinite(o.level))
    return make_error(ErrorCode::Argument, "abstract: level must be >= 0");
  if (!(o.anchor >= 0) || !std::isfinite(o.anchor))
    return make_error(ErrorCode::Argument, "abstract: anchor must be >= 0");
  if (!(o.sharp_blur >= 0) || !std::isfinite(o.sharp_blur))
    return make_error(ErrorCode::Argument, "abstract: sharp_blur must be >= 0");
  if (o.despeckle < 1) return make_error(ErrorCode::Argument, "abstract: despeckle must be >= 1");
  if (!(o.shape_max_jump > 0) || !std::isfinite(o.shape_max_jump))
    return make_error(ErrorCode::Argument, "abstract: shape_max_jump must be > 0");
  if (o.threads < 0) return make_error(ErrorCode::Argument, "abstract: threads must be >= 0");
  return check_mask(o.mask, photo.width, photo.height, "abstract");
}

}  // namespace

Result<Image> abstract_structure(const Image& photo, const Structure& S, const AbstractOptions& o,
                                 AbstractStats* stats) {
  if (Status s = check_options(photo, o); !s) return s.error();
  if (Status m = check_memory(estimate_bytes(kAbstractBytesPerPixel, photo.width, photo.height), photo.width,
                              photo.height, "abstract");
      !m)
    return m.error();
  const int w = photo.width, h = photo.height;
  const std::size_t npx = std::size_t(w) * h;
  const bool shape = o.mode == AbstractMode::Shape;
  if (S.width != w || S.height != h || S.edges.size() != npx)
    return make_error(ErrorCode::Argument, "abstract: the structure is not of this image's size");
  if (S.gradients.size() != 6 * npx)
    return make_error(ErrorCode::Argument, "abstract: the structure lacks gradients (keep_gradients)");
  if (shape && S.projection.size() != 2 * npx)
    return make_error(ErrorCode::Argument,
                      "abstract: shape mode needs the structure's projections (keep_projections)");
  ThreadScope threads(o.threads);
  AbstractStats st;
  auto t0 = Clock::now();
  const bool masked = !o.mask.empty();
  const double sigma1 = S.sigmas.empty() ? 1.0 : S.sigmas.front();

  // 1. Chains of the finest mask (one trace for every level).
  std::vector<Chain> chains = trace_chains(S.edges.data(), w, h, o.despeckle);
  st.chains = chains.size();
  for (std::size_t p = 0; p < npx; ++p) st.edge_pixels += S.edges[p] != 0;

  // 2. The step gradient field w of the kept segments (§3.3).
  std::vector<float> gx(3 * npx, 0.f), gy(3 * npx, 0.f);
  std::vector<float> sig_sum(npx, 0.f), sig_wt(npx, 0.f);  // re-blur σ splats
  const double k_corr = 2 * std::sqrt(std::numbers::pi);
  std::vector<Node> nodes;
  for (const Chain& ch : chains) {
    const std::size_t n = ch.pixels.size();
    if (n < 2) continue;
    nodes.assign(n, Node{});
    for (std::size_t k = 0; k < n; ++k) {
      const auto& px = ch.pixels[k];
      const std::size_t p = std::size_t(px.y) * w + px.x;
      Node& nd = nodes[k];
      if (shape) {
        nd.x = S.projection[2 * p];
        nd.y = S.projection[2 * p + 1];
      } else {
        nd.x = S.position[2 * p];
        nd.y = S.position[2 * p + 1];
      }
      // Orientation: the chain's left normal at the finest scale against the
      // edge normal n (towards increasing intensity).
      const auto& a = ch.pixels[k > 0 ? k - 1 : (ch.closed ? n - 1 : 0)];
      const auto& b = ch.pixels[k + 1 < n ? k + 1 : (ch.closed ? 0 : n - 1)];
      const double tx = b.x - a.x, ty = b.y - a.y;
      const double nx = S.normal[2 * p], ny = S.normal[2 * p + 1];
      const double side = (-ty * nx + tx * ny) >= 0 ? 1.0 : -1.0;
      const double B = S.best_scale[p];
      const double corr = o.contrast_correction ? k_corr * B : 1.0;
      const float* g = S.gradients.data() + 6 * p;
      for (int c = 0; c < 3; ++c)
        nd.a[c] = float(side * corr * (g[2 * c] * nx + g[2 * c + 1] * ny));
      const double thr = masked ? o.level * (1.0 - o.mask[p]) : o.level;
      nd.keep = o.level <= 0 || S.lifetime[p] >= thr;
      nd.sigma = float(B > sigma1 + 1e-3 ? B : o.sharp_blur);
    }
    // Shape mode: many finest pixels project onto few coarse ones, back and
    // forth; a 5-point moving average along the chain (not across jumps)
    // straightens the polyline so it crosses each link once.
    if (shape && n >= 5) {
      std::vector<double> sx(n), sy(n);
      for (std::size_t k = 0; k < n; ++k) {
        double ax = 0, ay = 0;
        int cnt = 0;
        for (int d = -2; d <= 2; ++d) {
          const long long kk = (long long)k + d;
          std::size_t q;
          if (ch.closed) q = std::size_t((kk + (long long)n) % (long long)n);
          else if (kk < 0 || kk >= (long long)n) continue;
          else q = std::size_t(kk);
          if (std::hypot(nodes[q].x - nodes[k].x, nodes[q].y - nodes[k].y) > o.shape_max_jump) continue;
          ax += nodes[q].x, ay += nodes[q].y, ++cnt;
        }
        sx[k] = ax / cnt, sy[k] = ay / cnt;
      }
      for (std::size_t k = 0; k < n; ++k) nodes[k].x = sx[k], nodes[k].y = sy[k];
    }
    // Open chains ending within 2.5 px of the border are carried to it, so
    // that the step does not leak round the end.
    const std::size_t m = ch.closed ? n : n - 1;  // segments
    auto emit = [&](const Node& p, const Node& q) { rasterize(p, q, w, h, gx, gy); };
    auto to_border = [&](const Node& e) {
      Node b = e;
      const double dl = e.x, dr = w - e.x, dt = e.y, db = h - e.y;
      const double d = std::min({dl, dr, dt, db});
      if (d > 2.5) return false;
      if (d == dl) b.x = -0.01;
      else if (d == dr) b.x = w + 0.01;
      else if (d == dt) b.y = -0.01;
      else b.y = h + 0.01;
      emit(e, b);
      return true;
    };
    for (std::size_t k = 0; k < m; ++k) {
      const Node& p = nodes[k];
      const Node& q = nodes[(k + 1) % n];
      ++st.total_segments;
      if (!p.keep || !q.keep) continue;
      if (shape && std::hypot(q.x - p.x, q.y - p.y) > o.shape_max_jump) continue;
      ++st.kept_segments;
      emit(p, q);
    }
    if (!ch.closed) {
      // The border extension goes outwards from each end; for the first
      // point the segment runs end → border with reversed direction, so
      // flip its amplitude to keep the same side.
      if (nodes.front().keep) {
        Node f = nodes.front();
        for (float& v : f.a) v = -v;
        to_border(f);
      }
      if (nodes.back().keep) to_border(nodes.back());
    }
    for (const Node& nd : nodes) {
      if (!nd.keep) continue;
      const int x = std::clamp(int(nd.x), 0, w - 1), y = std::clamp(int(nd.y), 0, h - 1);
      sig_sum[std::size_t(y) * w + x] += nd.sigma;
      sig_wt[std::size_t(y) * w + x] += 1.f;
    }
  }
  for (std::size_t k = 0; k < 3 * npx; ++k) st.gradient_energy += double(gx[k]) * gx[k] + double(gy[k]) * gy[k];

  // 3. Local control (§4.4): blend with the input's own differences.
  if (masked) {
    for (int i = 0; i < h; ++i)
      for (int j = 0; j < w; ++j) {
        const std::size_t p = std::size_t(i) * w + j;
        const float* u = photo.rgb.data() + 3 * p;
        if (j < w - 1) {
          const float m = 0.5f * (o.mask[p] + o.mask[p + 1]);
          for (int c = 0; c < 3; ++c) gx[3 * p + c] = m * (u[3 + c] - u[c]) + (1 - m) * gx[3 * p + c];
        }
        if (i < h - 1) {
          const float m = 0.5f * (o.mask[p] + o.mask[p + w]);
          const float* d = u + 3 * std::size_t(w);
          for (int c = 0; c < 3; ++c) gy[3 * p + c] = m * (d[c] - u[c]) + (1 - m) * gy[3 * p + c];
        }
      }
  }
  st.seconds_field = seconds_since(t0);

  // 4. Poisson solve, each channel's mean set to the input's.
  t0 = Clock::now();
  double sum[3] = {0, 0, 0};
  for (std::size_t p = 0; p < npx; ++p)
    for (int c = 0; c < 3; ++c) sum[c] += photo.rgb[3 * p + c];
  const float mean[3] = {float(sum[0] / npx), float(sum[1] / npx), float(sum[2] / npx)};
  Image coarse;
  if (o.anchor > 0) {
    // The input at the coarsest scale σ_N (reflective borders, as the scale space).
    const double sN = S.sigmas.empty() ? 1.0 : S.sigmas.back();
    coarse = photo;
    cv::Mat m(h, w, CV_32FC3, coarse.rgb.data());
    cv::GaussianBlur(m, m, cv::Size(0, 0), sN, sN, cv::BORDER_REFLECT);
  }
  auto img = solve_poisson(w, h, gx, gy, mean, o.anchor > 0 ? &coarse : nullptr,
                           o.anchor > 0 ? 1.0 / (o.anchor * o.anchor) : 0.0);
  if (!img) return img.error();
  st.seconds_solve = seconds_since(t0);

  // 5. Re-blur (§3.3, Fig. 2.8e): σ of the nearby edges by normalized
  // convolution, faded out where no edge is near (nothing to blur there).
  t0 = Clock::now();
  if (o.reblur) {
    cv::Mat num(h, w, CV_32F, sig_sum.data()), den(h, w, CV_32F, sig_wt.data());
    cv::Mat sn, sd;
    cv::GaussianBlur(num, sn, cv::Size(0, 0), 3.0, 3.0, cv::BORDER_REFLECT);
    cv::GaussianBlur(den, sd, cv::Size(0, 0), 3.0, 3.0, cv::BORDER_REFLECT);
    std::vector<float> sigma(npx, 0.f);
    for (int i = 0; i < h; ++i) {
      const float* a = sn.ptr<float>(i);
      const float* b = sd.ptr<float>(i);
      for (int j = 0; j < w; ++j) {
        const std::size_t p = std::size_t(i) * w + j;
        float s = b[j] > 1e-6f ? a[j] / b[j] : 0.f;
        if (masked) s *= 1.f - o.mask[p];
        sigma[p] = std::max(0.f, s);
      }
    }
    if (Status s = apply_blur(*img, sigma, o.threads); !s) return s.error();
  }
  st.seconds_blur = seconds_since(t0);
  if (o.match_histogram)
    if (Status s = match_histogram(*img, photo); !s) return s.error();
  if (stats) {
    const double sec = stats->seconds_structure;
    *stats = st;
    stats->seconds_structure = sec;
  }
  return img;
}

Result<Image> abstract_image(const Image& photo, const AbstractOptions& o, const ProgressFn& progress,
                             AbstractStats* stats) {
  if (Status s = check_options(photo, o); !s) return s.error();
  if (Status m = check_memory(estimate_bytes(kAbstractBytesPerPixel, photo.width, photo.height), photo.width,
                              photo.height, "abstract");
      !m)
    return m.error();
  StructureOptions so = o.structure;
  so.keep_gradients = true;
  so.keep_projections = so.keep_projections || o.mode == AbstractMode::Shape;
  so.threads = o.threads;
  const auto t0 = Clock::now();
  auto S = extract_structure(photo, so, progress);
  if (!S) return S.error();
  const double sec = seconds_since(t0);
  if (stats) stats->seconds_structure = sec;
  return abstract_structure(photo, *S, o, stats);
}

Status match_histogram(Image& img, const Image& ref) {
  const std::size_t n = std::size_t(img.width) * img.height, m = std::size_t(ref.width) * ref.height;
  if (n == 0 || m == 0 || img.rgb.size() != 3 * n || ref.rgb.size() != 3 * m)
    return make_error(ErrorCode::Argument, "match_histogram: empty or malformed image");
  std::vector<float> q(m);
  std::vector<std::uint32_t> order(n);
  for (int c = 0; c < 3; ++c) {
    for (std::size_t k = 0; k < m; ++k) q[k] = ref.rgb[3 * k + c];
    std::sort(q.begin(), q.end());
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
      return img.rgb[3 * a + c] < img.rgb[3 * b + c];
    });
    for (std::size_t r = 0; r < n; ++r) {
      const std::size_t k = n > 1 ? (r * (m - 1)) / (n - 1) : 0;
      img.rgb[3 * std::size_t(order[r]) + c] = q[k];
    }
  }
  return Ok{};
}

}  // namespace dcurves
