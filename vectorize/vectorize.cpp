// SPDX-License-Identifier: GPL-3.0-or-later
// Photo → diffusion curves (thesis ch. 3 §3.3) and colour sampling along
// given curves (ch. 3 §3.2). See include/dcurves/vectorize/vectorize.h.
#include <dcurves/vectorize/vectorize.h>
#include <dcurves/format/memory.h>

#include "attributes.h"
#include <dcurves/vectorize/chains.h>

#include <dcurves/core/parallel.h>
#include <dcurves/format/geometry.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <optional>
#include <string>

namespace dcurves {

namespace {

using namespace vectorize_detail;
using namespace chains;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

Status check_photo(const Image& photo) {
  if (photo.width <= 0 || photo.height <= 0 ||
      photo.rgb.size() != std::size_t(photo.width) * photo.height * 3)
    return make_error(ErrorCode::Argument, "the photo is empty or its buffer has the wrong size");
  return Ok{};
}

Status check_sample(const SampleOptions& o) {
  if (!(o.spacing > 0) || !(o.offset_factor >= 0) || !(o.min_offset > 0) || o.outlier_window < 1 ||
      !(o.outlier_sigmas > 0) || !(o.outlier_floor >= 0) || !(o.color_tolerance >= 0) ||
      !(o.blur_tolerance >= 0) || !(o.fixed_sigma >= 0))
    return make_error(ErrorCode::Argument,
                      "sample options: spacing, min_offset and outlier_sigmas must be > 0, "
                      "outlier_window >= 1, the others >= 0");
  return Ok{};
}

// For every pixel, the index (y·W + x) of the nearest edge pixel: a
// distance transform with nearest-pixel labels (OpenCV).
std::vector<int> nearest_edge(const std::vector<std::uint8_t>& mask, int w, int h,
                              std::vector<float>* distance) {
  cv::Mat src(h, w, CV_8UC1);
  for (int i = 0; i < h; ++i)
    for (int j = 0; j < w; ++j) src.at<std::uint8_t>(i, j) = mask[std::size_t(i) * w + j] ? 0 : 255;
  cv::Mat dist, labels;
  cv::distanceTransform(src, dist, labels, cv::DIST_L2, cv::DIST_MASK_5, cv::DIST_LABEL_PIXEL);
  // Labels number the zero pixels 1..K in raster order.
  std::vector<int> where(1, -1);
  for (int i = 0; i < h; ++i)
    for (int j = 0; j < w; ++j)
      if (!src.at<std::uint8_t>(i, j)) where.push_back(i * w + j);
  std::vector<int> out(std::size_t(w) * h, -1);
  if (distance) distance->assign(std::size_t(w) * h, 0.f);
  if (where.size() == 1) return out;  // no edge at all
  for (int i = 0; i < h; ++i)
    for (int j = 0; j < w; ++j) {
      const int l = labels.at<int>(i, j);
      out[std::size_t(i) * w + j] = l > 0 && l < static_cast<int>(where.size()) ? where[l] : -1;
      if (distance) (*distance)[std::size_t(i) * w + j] = dist.at<float>(i, j);
    }
  return out;
}

// Blur attribute from a best scale (§3.1.3): the best scale of a step
// blurred by σ_b ≥ σ₁ is σ_b; a step blurred by less peaks at the finest
// scale σ₁, where σ_b is not resolved: it gets `sharp` (the optics,
// demosaicing and compression of a photo leave about half a pixel).
double blur_from_best_scale(double b, const StructureOptions& so, double sharp) {
  return b > so.sigma0 + 0.5 * so.delta_sigma ? b : sharp;
}

}  // namespace

Result<Document> vectorize(const Image& photo, const VectorizeOptions& o, const ProgressFn& progress,
                           VectorizeStats* stats_out) {
  if (Status s = check_photo(photo); !s) return s.error();
  if (Status m = check_memory(estimate_bytes(kVectorizeBytesPerPixel, photo.width, photo.height), photo.width,
                              photo.height, "vectorize");
      !m)
    return m.error();
  if (Status s = check_sample(o.sample); !s) return s.error();
  if (o.color_fit.iterations < 0 || o.color_fit.iterations > 1000 ||
      !(o.color_fit.regularization >= 0) || !(o.color_fit.offset >= 0))
    return make_error(ErrorCode::Argument,
                      "color fit: iterations must be in [0, 1000], regularization and offset >= 0");
  if (o.despeckle < 0 || !(o.min_lifetime >= 0) || !(o.sharp_blur >= 0))
    return make_error(ErrorCode::Argument, "despeckle, min_lifetime and sharp_blur must be >= 0");
  if (!(o.fit.alphamax >= 0) || !(o.fit.opttolerance >= 0) || !(o.fit.tolerance > 0))
    return make_error(ErrorCode::Argument,
                      "alphamax and opttolerance must be >= 0, the fit tolerance > 0");
  VectorizeStats st;
  const int w = photo.width, h = photo.height;

  // 1. Structure (ch. 2 §3.1).
  auto t0 = Clock::now();
  const bool fit = o.color_fit.iterations > 0;
  const double share = fit ? 0.55 : 1.0;  // of the progress before the colour fit
  auto structure = extract_structure(photo, o.structure, [&](double f) {
    if (progress) progress(share * 0.7 * f);
  });
  if (!structure) return structure.error();
  const Structure& S = *structure;
  st.seconds_structure = seconds_since(t0);

  // 2. Pixel chains of the finest-scale edges, split at junctions.
  t0 = Clock::now();
  ChainStats cs;
  std::vector<Chain> chains = trace_chains(S.edges.data(), w, h, std::max(1, o.despeckle), &cs);
  st.edge_pixels = cs.pixels;
  st.dropped_short = cs.dropped_short;
  st.chains = chains.size() + cs.dropped_short;
  // Lifetime of a chain: the median of its pixels' (§3.1.2).
  std::vector<double> life(chains.size());
  std::vector<std::uint8_t> chain_mask(std::size_t(w) * h, 0);
  std::vector<std::int32_t> owner(std::size_t(w) * h, -1);
  std::vector<std::size_t> kept;
  for (std::size_t c = 0; c < chains.size(); ++c) {
    std::vector<float> l;
    for (const Pixel& p : chains[c].pixels) l.push_back(S.lifetime[std::size_t(p.y) * w + p.x]);
    std::nth_element(l.begin(), l.begin() + l.size() / 2, l.end());
    life[c] = l[l.size() / 2];
    if (life[c] < o.min_lifetime) {
      ++st.dropped_lifetime;
      continue;
    }
    kept.push_back(c);
    for (const Pixel& p : chains[c].pixels) {
      chain_mask[std::size_t(p.y) * w + p.x] = 1;
      owner[std::size_t(p.y) * w + p.x] = static_cast<std::int32_t>(c);
    }
  }
  // Best scale near any point: that of the nearest kept edge pixel. Pixels
  // where thinning moved the line have no best scale of their own; use the
  // structure's nearest edge pixel for those.
  std::vector<float> best(S.best_scale);
  {
    std::vector<std::uint8_t> has(std::size_t(w) * h, 0);
    for (std::size_t i = 0; i < has.size(); ++i) has[i] = S.edges[i] && S.best_scale[i] > 0;
    const std::vector<int> near_any = nearest_edge(has, w, h, nullptr);
    for (std::size_t i = 0; i < best.size(); ++i)
      if (chain_mask[i] && !(best[i] > 0) && near_any[i] >= 0) best[i] = S.best_scale[near_any[i]];
  }
  const std::vector<int> near = nearest_edge(chain_mask, w, h, nullptr);
  st.seconds_chains = seconds_since(t0);
  if (progress) progress(share * 0.75);

  // 3–4. Fit each chain, then sample its attributes (in parallel).
  t0 = Clock::now();
  std::vector<std::optional<Curve>> curves(kept.size());
  std::vector<double> fit_seconds(kept.size(), 0.0);
  const double sigma_floor = o.structure.sigma0;
  AttributeSource base;
  base.photo = &photo;
  base.owner = owner.data();
  base.sigma_at = [&](const Vec2& p) {
    const int x = std::clamp(static_cast<int>(std::floor(p.x)), 0, w - 1);
    const int y = std::clamp(static_cast<int>(std::floor(p.y)), 0, h - 1);
    const int e = near[std::size_t(y) * w + x];
    const double b = e >= 0 ? best[e] : 0.0;
    return b > 0 ? b : sigma_floor;
  };
  auto blur_of = [&](double b) { return blur_from_best_scale(b, o.structure, o.sharp_blur); };
  std::atomic<std::size_t> done{0};
  std::mutex progress_mutex;
  dcurves::parallel_for(kept.size(), 8, [&](std::size_t k0, std::size_t k1) {
    for (std::size_t k = k0; k < k1; ++k) {
      const Chain& ch = chains[kept[k]];
      std::vector<Vec2> pts;
      pts.reserve(ch.pixels.size());
      for (const Pixel& p : ch.pixels) {
        const std::size_t i = std::size_t(p.y) * w + p.x;
        if (o.subpixel && S.edges[i]) pts.emplace_back(S.position[2 * i], S.position[2 * i + 1]);
        else pts.emplace_back(p.x + 0.5, p.y + 0.5);
      }
      auto fitted = fit_chain(pts, ch.closed, o.fit);
      if (!fitted || fitted->points.size() < 4) continue;
      Curve c;
      c.points = std::move(fitted->points);
      c.closed = fitted->closed;
      c.lifetime = life[kept[k]];
      if (ArcLength(c).total() < 1e-9) continue;
      AttributeSource src = base;
      src.self = static_cast<std::int32_t>(kept[k]);
      sample_attributes(c, src, o.sample, o.blur, blur_of);
      curves[k] = std::move(c);
      const std::size_t d = ++done;
      if (progress && (d % 64) == 0) {
        std::lock_guard<std::mutex> lk(progress_mutex);
        progress(share * (0.75 + 0.25 * double(d) / double(kept.size())));
      }
    }
  });
  st.seconds_attributes = seconds_since(t0);

  Document doc;
  doc.canvas.width = w;
  doc.canvas.height = h;
  for (auto& c : curves) {
    if (!c) continue;
    c->id = "c" + std::to_string(doc.curves.size() + 1);
    st.control_points += c->points.size();
    doc.curves.push_back(std::move(*c));
  }
  st.curves = doc.curves.size();
  if (Status v = validate(doc); !v)
    return make_error(ErrorCode::Internal, "vectorize produced an invalid document: " + v.error().message);
  if (fit) {
    t0 = Clock::now();
    auto fitted = fit_colors(doc, photo, o.color_fit, &st.color_fit, [&](double f) {
      if (progress) progress(share + (1 - share) * f);
    });
    if (!fitted) return fitted.error();
    doc = std::move(*fitted);
    st.seconds_color_fit = seconds_since(t0);
  }
  if (progress) progress(1.0);
  if (stats_out) *stats_out = st;
  return doc;
}

Result<Document> sample_colors(const Document& in, const Image& photo, const SampleColorsOptions& o,
                               const ProgressFn& progress) {
  if (Status s = check_photo(photo); !s) return s.error();
  if (Status m = check_memory(estimate_bytes(kVectorizeBytesPerPixel, photo.width, photo.height), photo.width,
                              photo.height, "sample-colors");
      !m)
    return m.error();
  if (Status s = check_sample(o.sample); !s) return s.error();
  if (Status v = validate(in); !v) return v.error();
  const int w = photo.width, h = photo.height;
  AttributeSource base;
  base.photo = &photo;
  base.to_photo_x = w / in.canvas.width;
  base.to_photo_y = h / in.canvas.height;

  // Obstacles: every curve drawn into the photo's pixel grid (dense samples).
  std::vector<std::int32_t> owner(std::size_t(w) * h, -1);
  for (std::size_t ci = 0; ci < in.curves.size(); ++ci) {
    const Curve& c = in.curves[ci];
    const ArcLength arc(c);
    const double px = arc.total() * std::max(base.to_photo_x, base.to_photo_y);
    const std::size_t n = std::max<std::size_t>(2, static_cast<std::size_t>(std::ceil(px * 2)) + 1);
    if (n > (std::size_t(1) << 26)) continue;  // absurdly long: no obstacle map for it
    for (std::size_t k = 0; k < n; ++k) {
      const CurveParam cp = arc.param(double(k) / double(n - 1));
      const Vec2 p = bezier_point(c.segment(cp.segment), cp.t);
      const int x = static_cast<int>(std::floor(p.x * base.to_photo_x));
      const int y = static_cast<int>(std::floor(p.y * base.to_photo_y));
      if (x >= 0 && y >= 0 && x < w && y < h) owner[std::size_t(y) * w + x] = static_cast<std::int32_t>(ci);
    }
  }
  base.owner = owner.data();

  // Blur from the photo's scale space: the best scale of the nearest edge
  // pixel within 3 px of the curve, else the options' fixed σ.
  std::vector<float> best;
  std::vector<int> near;
  std::vector<float> dist;
  if (o.measure_blur) {
    auto s = extract_structure(photo, o.structure, [&](double f) {
      if (progress) progress(0.4 * f);
    });
    if (!s) return s.error();
    best = s->best_scale;
    std::vector<std::uint8_t> has(best.size());
    for (std::size_t i = 0; i < has.size(); ++i) has[i] = s->edges[i] && best[i] > 0;
    near = nearest_edge(has, w, h, &dist);
  }
  const double fixed = o.sample.fixed_sigma;
  base.sigma_at = [&](const Vec2& p) {
    if (near.empty()) return fixed;
    const int x = std::clamp(static_cast<int>(std::floor(p.x * base.to_photo_x)), 0, w - 1);
    const int y = std::clamp(static_cast<int>(std::floor(p.y * base.to_photo_y)), 0, h - 1);
    const std::size_t i = std::size_t(y) * w + x;
    if (near[i] < 0 || dist[i] > 3) return fixed;
    // σ in canvas px.
    return double(best[near[i]]) / std::max(base.to_photo_x, base.to_photo_y);
  };
  auto blur_of = [&](double b) {
    return blur_from_best_scale(b * std::max(base.to_photo_x, base.to_photo_y), o.structure,
                                o.sharp_blur) /
           std::max(base.to_photo_x, base.to_photo_y);
  };
  Document out = in;
  out.preview.reset();  // the old preview no longer matches the colours
  dcurves::parallel_for(out.curves.size(), 4, [&](std::size_t k0, std::size_t k1) {
    for (std::size_t k = k0; k < k1; ++k) {
      AttributeSource src = base;
      src.self = static_cast<std::int32_t>(k);
      sample_attributes(out.curves[k], src, o.sample, o.measure_blur, blur_of);
    }
  });
  if (Status v = validate(out); !v)
    return make_error(ErrorCode::Internal, "sample_colors produced an invalid document: " + v.error().message);
  if (o.color_fit.iterations > 0) {
    if (progress) progress(0.5);
    auto fitted = fit_colors(out, photo, o.color_fit, nullptr, [&](double f) {
      if (progress) progress(0.5 + 0.5 * f);
    });
    if (!fitted) return fitted.error();
    out = std::move(*fitted);
  }
  if (progress) progress(1.0);
  return out;
}

}  // namespace dcurves
