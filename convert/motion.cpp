// SPDX-License-Identifier: GPL-3.0-or-later
// Exact motion fields by diffusing the curves' displacements (thesis Part III
// ch. 6 §2.1; the solver: ch. 3 §2.2). Header: include/dcurves/convert/motion.h.
#include <dcurves/convert/motion.h>
#include <dcurves/format/geometry.h>

#include "motion_samples.h"

#include <glm/common.hpp>

#include <algorithm>
#include <cmath>
#include <new>
#include <string_view>
#include <unordered_map>

namespace dcurves {

namespace motion_detail {

namespace {
constexpr std::size_t kPerSegment = 16;

Vec2 point_at(const Curve& c, CurveParam p) { return bezier_point(c.segment(p.segment), p.t); }
}  // namespace

std::vector<MotionSample> curve_motion(const Curve& at, const Curve* to, std::size_t max_samples) {
  if (!to || at.segment_count() == 0 || to->segment_count() == 0) return {MotionSample{0, {0, 0}}};
  max_samples = std::max<std::size_t>(2, max_samples);
  const ArcLength la(at);
  std::vector<MotionSample> out;
  auto push = [&](double pos, Vec2 d) {
    pos = std::clamp(pos, 0.0, 1.0);
    if (!out.empty() && pos <= out.back().pos)
      out.back().d = d;  // a zero-length piece: the later sample wins
    else
      out.push_back({pos, d});
  };
  const std::size_t n = at.segment_count();
  const std::size_t per = std::min(kPerSegment, (max_samples - 1) / n);
  if (to->points.size() == at.points.size() && per >= 1) {
    // Bézier curves are linear in their control points: d(i, t) is the
    // Bézier of the control points' displacements.
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t k = 0; k < per; ++k) {
        const CurveParam p{i, double(k) / double(per)};
        push(la.fraction(p), point_at(*to, p) - point_at(at, p));
      }
    push(1, to->points.back() - at.points.back());
    return out;
  }
  const ArcLength lb(*to);
  const std::size_t m =
      std::clamp(kPerSegment * std::max(n, to->segment_count()) + 1, std::size_t(2), max_samples);
  for (std::size_t k = 0; k < m; ++k) {
    const double s = double(k) / double(m - 1);
    push(s, point_at(*to, lb.param(s)) - point_at(at, la.param(s)));
  }
  return out;
}

}  // namespace motion_detail

Result<MotionField> MotionRenderer::render(const Document& at, const Document& to, const RenderOptions& options) {
  solved_ = false;
  try {
    return run(at, to, options);
  } catch (const std::bad_alloc&) {
    return make_error(ErrorCode::Memory, "render_motion: out of memory");
  }
}

Result<MotionField> MotionRenderer::run(const Document& at, const Document& to, const RenderOptions& options) {
  if (Status s = validate(at); !s) return s.error();
  if (Status s = validate(to); !s) return s.error();
  if (!(at.canvas == to.canvas))
    return make_error(ErrorCode::Argument, "render_motion: the two documents' canvases differ");
  auto sz = output_size(at, options);
  if (!sz) return sz.error();
  const int W = sz->width, H = sz->height;
  const Viewport r = options.viewport ? *options.viewport : Viewport{0, 0, at.canvas.width, at.canvas.height};
  const double sx = W / r.width, sy = H / r.height;  // output px per canvas px

  std::unordered_map<std::string_view, const Curve*> in_to;
  for (const Curve& c : to.curves) in_to.emplace(c.id, &c);
  std::vector<std::vector<motion_detail::MotionSample>> samples(at.curves.size());
  Vec2 lo{0, 0}, hi{0, 0};  // the range of d (0 when no curve)
  bool any = false;
  const std::size_t max_stops = Limits{}.max_stops_per_curve;
  for (std::size_t i = 0; i < at.curves.size(); ++i) {
    auto it = in_to.find(at.curves[i].id);
    samples[i] = motion_detail::curve_motion(at.curves[i], it == in_to.end() ? nullptr : it->second, max_stops);
    for (auto& s : samples[i]) {
      s.d = {s.d.x * sx, s.d.y * sy};
      lo = any ? glm::min(lo, s.d) : s.d;
      hi = any ? glm::max(hi, s.d) : s.d;
      any = true;
    }
  }
  // Encoded about the middle of the range: a translation needs no solve (a
  // constant is the diffusion of constant values), and 2M is the range.
  const Vec2 mid = (lo + hi) * 0.5;
  const double M = 1.25 * std::max(hi.x - lo.x, hi.y - lo.y) / 2;  // channels in [0.1, 0.9]
  if (!std::isfinite(M) || !std::isfinite(mid.x) || !std::isfinite(mid.y))
    return make_error(ErrorCode::Argument, "render_motion: the displacement is not finite");
  MotionField f;
  f.width = W;
  f.height = H;
  if (M < 1e-7) {  // within 1e-7 px of a translation (rounding of the samples)
    f.uv.resize(std::size_t(W) * H * 2);
    for (std::size_t p = 0; p < std::size_t(W) * H; ++p) {
      f.uv[2 * p] = float(mid.x);
      f.uv[2 * p + 1] = float(mid.y);
    }
    return f;
  }

  Document md;
  md.canvas = at.canvas;
  md.space = DiffusionSpace::Srgb;
  md.curves.reserve(at.curves.size());
  for (std::size_t i = 0; i < at.curves.size(); ++i) {
    const Curve& c = at.curves[i];
    Curve m;
    m.id = c.id;
    m.points = c.points;
    m.closed = c.closed;
    m.left.reserve(samples[i].size());
    for (const auto& s : samples[i]) {
      const Vec2 e = 0.5 + (s.d - mid) / (2 * M);
      m.left.push_back({s.pos, Rgb(e.x, e.y, 0.5)});
    }
    m.right = m.left;
    md.curves.push_back(std::move(m));
  }
  RenderOptions ro = options;
  ro.blur = false;
  ro.preview = false;
  ro.background = Rgb(0.5, 0.5, 0.5);  // no colour source: the middle of the range
  ro.tolerance = std::clamp(0.002 / (2 * M), 1e-6, 1e-3);
  auto img = renderer_.render(md, ro);
  if (!img) return img.error();
  solved_ = true;
  f.uv.resize(std::size_t(W) * H * 2);
  const float k = float(2 * M);
  for (std::size_t p = 0; p < std::size_t(W) * H; ++p) {
    f.uv[2 * p] = float(mid.x) + (img->rgb[3 * p] - 0.5f) * k;
    f.uv[2 * p + 1] = float(mid.y) + (img->rgb[3 * p + 1] - 0.5f) * k;
  }
  return f;
}

Result<MotionField> render_motion(const Document& at, const Document& to, const RenderOptions& options) {
  return MotionRenderer().render(at, to, options);
}

}  // namespace dcurves
