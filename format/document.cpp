// SPDX-License-Identifier: GPL-3.0-or-later
// Document invariants and attribute interpolation (thesis ch. 3 §2.1: colour
// and blur control points are linearly interpolated along the curve).
#include <dcurves/format/document.h>

#include "number.h"

#include <algorithm>
#include <cmath>
#include <set>

namespace dcurves {

const char* diffusion_space_name(DiffusionSpace s) {
  switch (s) {
    case DiffusionSpace::Srgb: return "srgb";
    case DiffusionSpace::LinearSrgb: return "linear-srgb";
    case DiffusionSpace::Oklab: return "oklab";
  }
  return "srgb";
}

namespace {

// Linear interpolation over sorted stops; the later of two stops at one
// position wins there (a step).
template <class Stop, class Get>
auto interpolate(const std::vector<Stop>& stops, double s, Get get) -> decltype(get(stops[0])) {
  if (s < stops.front().pos) return get(stops.front());
  // First stop with pos > s.
  auto it = std::upper_bound(stops.begin(), stops.end(), s,
                             [](double v, const Stop& st) { return v < st.pos; });
  if (it == stops.end()) return get(stops.back());
  const Stop& b = *it;
  const Stop& a = *(it - 1);
  double span = b.pos - a.pos;
  double u = span > 0 ? (s - a.pos) / span : 1.0;
  return get(a) + (get(b) - get(a)) * u;
}

bool finite(const Vec2& v) { return std::isfinite(v.x) && std::isfinite(v.y); }

std::string curve_name(const Curve& c, std::size_t index) {
  return "curve " + std::to_string(index) + (c.id.empty() ? "" : " ('" + c.id + "')");
}

template <class Stop>
Status check_stops(const std::vector<Stop>& stops, const char* what, const std::string& name,
                   const Limits& limits) {
  if (stops.size() > limits.max_stops_per_curve)
    return make_error(ErrorCode::Limit, name + ": " + std::to_string(stops.size()) + " " + what +
                                            " stops exceed the limit of " +
                                            std::to_string(limits.max_stops_per_curve));
  double prev = 0;
  for (std::size_t i = 0; i < stops.size(); ++i) {
    double p = stops[i].pos;
    if (!std::isfinite(p) || p < 0 || p > 1)
      return make_error(ErrorCode::Invalid, name + ": " + what + " stop " + std::to_string(i) +
                                                " position is outside [0,1]");
    if (p < prev)
      return make_error(ErrorCode::Invalid,
                        name + ": " + what + " stops are not sorted by position");
    prev = p;
  }
  return Ok{};
}

}  // namespace

Rgb Curve::left_color(double s) const {
  if (left.empty()) return Rgb(0);
  return interpolate(left, s, [](const ColorStop& c) { return c.color; });
}
Rgb Curve::right_color(double s) const {
  if (right.empty()) return Rgb(0);
  return interpolate(right, s, [](const ColorStop& c) { return c.color; });
}
double Curve::blur_sigma(double s) const {
  if (blur.empty()) return 0;
  return interpolate(blur, s, [](const BlurStop& b) { return b.sigma; });
}

int Canvas::pixel_width() const { return static_cast<int>(std::ceil(width - 1e-9)); }
int Canvas::pixel_height() const { return static_cast<int>(std::ceil(height - 1e-9)); }

Status validate(const Document& doc, const Limits& limits) {
  const Canvas& cv = doc.canvas;
  if (!std::isfinite(cv.width) || !std::isfinite(cv.height) || cv.width <= 0 || cv.height <= 0)
    return make_error(ErrorCode::Invalid, "canvas width and height must be positive numbers");
  if (cv.width > limits.max_canvas_side || cv.height > limits.max_canvas_side ||
      cv.width * cv.height > limits.max_canvas_pixels)
    return make_error(ErrorCode::Limit, "canvas " + message_number(cv.width) + "x" +
                                            message_number(cv.height) + " exceeds the limits (" +
                                            message_number(limits.max_canvas_side) + " per side, " +
                                            message_number(limits.max_canvas_pixels) + " pixels)");
  if (doc.curves.size() > limits.max_curves)
    return make_error(ErrorCode::Limit, std::to_string(doc.curves.size()) +
                                            " curves exceed the limit of " +
                                            std::to_string(limits.max_curves));
  std::set<std::string> ids;
  for (std::size_t i = 0; i < doc.curves.size(); ++i) {
    const Curve& c = doc.curves[i];
    const std::string name = curve_name(c, i);
    if (c.id.empty()) return make_error(ErrorCode::Invalid, name + ": empty id");
    if (!ids.insert(c.id).second)
      return make_error(ErrorCode::Invalid, name + ": duplicate id '" + c.id + "'");
    if (c.points.size() < 4 || (c.points.size() - 1) % 3 != 0)
      return make_error(ErrorCode::Invalid,
                        name + ": needs 3n+1 control points (n >= 1), has " +
                            std::to_string(c.points.size()));
    if (c.segment_count() > limits.max_segments_per_curve)
      return make_error(ErrorCode::Limit, name + ": " + std::to_string(c.segment_count()) +
                                              " segments exceed the limit of " +
                                              std::to_string(limits.max_segments_per_curve));
    for (const Vec2& p : c.points)
      if (!finite(p))
        return make_error(ErrorCode::Invalid, name + ": control point is not a finite number");
      else if (std::abs(p.x) > limits.max_coordinate || std::abs(p.y) > limits.max_coordinate)
        return make_error(ErrorCode::Limit, name + ": control point lies beyond the coordinate limit of " +
                                                message_number(limits.max_coordinate) + " px");
    if (c.closed && c.points.front() != c.points.back())
      return make_error(ErrorCode::Invalid, name + ": closed, but its last point is not its first");
    if (c.left.empty() || c.right.empty())
      return make_error(ErrorCode::Invalid, name + ": needs at least one left and one right colour stop");
    for (const auto* side : {&c.left, &c.right})
      for (const ColorStop& s : *side)
        for (int k = 0; k < 3; ++k)
          if (!std::isfinite(s.color[k]) || s.color[k] < 0 || s.color[k] > 1)
            return make_error(ErrorCode::Invalid, name + ": colour component outside [0,1]");
    if (auto st = check_stops(c.left, "left", name, limits); !st) return st;
    if (auto st = check_stops(c.right, "right", name, limits); !st) return st;
    if (auto st = check_stops(c.blur, "blur", name, limits); !st) return st;
    for (const BlurStop& b : c.blur)
      if (!std::isfinite(b.sigma) || b.sigma < 0)
        return make_error(ErrorCode::Invalid, name + ": blur must be a finite number >= 0");
      else if (b.sigma > limits.max_blur)
        return make_error(ErrorCode::Limit, name + ": blur " + detail::format_shortest(b.sigma) +
                                                " px exceeds the limit of " +
                                                detail::format_shortest(limits.max_blur) + " px");
    if (c.lifetime && (!std::isfinite(*c.lifetime) || *c.lifetime < 0))
      return make_error(ErrorCode::Invalid, name + ": lifetime must be a finite number >= 0");
  }
  if (doc.preview && doc.preview->data.empty())
    return make_error(ErrorCode::Invalid, "preview image is empty");
  return Ok{};
}

void normalize_stops(Curve& c) {
  auto fix = [](auto& stops) {
    for (auto& s : stops) s.pos = std::isfinite(s.pos) ? std::clamp(s.pos, 0.0, 1.0) : 0.0;
    std::stable_sort(stops.begin(), stops.end(),
                     [](const auto& a, const auto& b) { return a.pos < b.pos; });
  };
  fix(c.left);
  fix(c.right);
  fix(c.blur);
}

}  // namespace dcurves
