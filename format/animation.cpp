// SPDX-License-Identifier: GPL-3.0-or-later
// Keyframe interpolation (thesis ch. 3 §4: linear interpolation of geometry
// and attributes between keyframes, Fig. 3.10), easing and validation. The
// reader and writer of the file syntax live in svg_reader.cpp/svg_writer.cpp.
#include <dcurves/format/animation.h>
#include <dcurves/format/geometry.h>

#include "number.h"

#include <glm/common.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <type_traits>

namespace dcurves {

namespace {

// x(s) or y(s) of the easing Bézier (0, p1, p2, 1), in Horner form.
double bez(double p1, double p2, double s) {
  const double c = 3 * p1, b = 3 * (p2 - p1) - c, a = 1 - c - b;
  return ((a * s + b) * s + c) * s;
}
double bez_slope(double p1, double p2, double s) {
  const double c = 3 * p1, b = 3 * (p2 - p1) - c, a = 1 - c - b;
  return (3 * a * s + 2 * b) * s + c;
}

// The parameter s in [0,1] with x(s) = u (x is monotone since x1, x2 in [0,1]).
double solve_x(double x1, double x2, double u) {
  constexpr double kEps = 1e-12;
  double s = u;
  for (int i = 0; i < 8; ++i) {
    const double e = bez(x1, x2, s) - u;
    if (std::fabs(e) < kEps) return s;
    const double d = bez_slope(x1, x2, s);
    if (std::fabs(d) < 1e-9) break;
    s -= e / d;
    if (s < 0 || s > 1) break;
  }
  double lo = 0, hi = 1;
  s = u;
  for (int i = 0; i < 200; ++i) {
    const double x = bez(x1, x2, s);
    if (std::fabs(x - u) < kEps) break;
    (x < u ? lo : hi) = s;
    s = 0.5 * (lo + hi);
  }
  return s;
}

double lerp(double a, double b, double w) { return (1 - w) * a + w * b; }
Vec2 lerp(const Vec2& a, const Vec2& b, double w) { return (1 - w) * a + w * b; }
Rgb lerp(const Rgb& a, const Rgb& b, double w) {
  return glm::clamp((1 - w) * a + w * b, Rgb(0), Rgb(1));
}

// --- Stops -----------------------------------------------------------------

template <class Stop>
auto value_of(const Stop& s) {
  if constexpr (std::is_same_v<Stop, ColorStop>) return s.color;
  else return s.sigma;
}
template <class Stop, class V>
Stop make_stop(double pos, const V& v) {
  Stop s;
  s.pos = pos;
  if constexpr (std::is_same_v<Stop, ColorStop>) s.color = v;
  else s.sigma = std::max(0.0, v);
  return s;
}

// The value of sorted stops at s from the left (`after` false: the earliest
// stop at s wins) or from the right (`after` true: the latest wins, as
// Curve's interpolation does, spec §8).
template <class Stop>
auto value_at(const std::vector<Stop>& st, double s, bool after) {
  auto it = after ? std::upper_bound(st.begin(), st.end(), s,
                                     [](double v, const Stop& x) { return v < x.pos; })
                  : std::lower_bound(st.begin(), st.end(), s,
                                     [](const Stop& x, double v) { return x.pos < v; });
  if (it == st.begin()) return value_of(st.front());
  if (it == st.end()) return value_of(st.back());
  const Stop& a = *(it - 1);
  const Stop& b = *it;
  if (!after && b.pos == s) return value_of(b);
  const double span = b.pos - a.pos;
  return value_of(a) + (value_of(b) - value_of(a)) * (span > 0 ? (s - a.pos) / span : 1.0);
}

// A position of the union of two stop lists; `step` when either list has
// two or more stops there (the value jumps: sampled as two stops).
struct Knot {
  double pos;
  bool step;
};

template <class Stop>
std::vector<Knot> union_knots(const std::vector<Stop>& a, const std::vector<Stop>& b) {
  std::map<double, int> mult;  // position -> larger multiplicity of a and b
  for (const auto* list : {&a, &b}) {
    std::map<double, int> m;
    for (const Stop& s : *list) ++m[s.pos];
    for (const auto& [p, n] : m) mult[p] = std::max(mult[p], n);
  }
  std::vector<Knot> k;
  for (const auto& [p, n] : mult) k.push_back({p, n > 1});
  return k;
}

// The stops resampled at the knots: one stop per knot, two at a step (the
// value before, then the value after). The function is unchanged.
template <class Stop>
std::vector<Stop> sample(const std::vector<Stop>& st, const std::vector<Knot>& knots) {
  std::vector<Stop> out;
  for (const Knot& k : knots) {
    if (k.step) out.push_back(make_stop<Stop>(k.pos, value_at(st, k.pos, false)));
    out.push_back(make_stop<Stop>(k.pos, value_at(st, k.pos, true)));
  }
  return out;
}

// Stops of equal count interpolated index by index (positions and values).
template <class Stop>
std::vector<Stop> lerp_by_index(const std::vector<Stop>& a, const std::vector<Stop>& b, double w) {
  std::vector<Stop> out;
  out.reserve(a.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    out.push_back(make_stop<Stop>(std::clamp(lerp(a[i].pos, b[i].pos, w), 0.0, 1.0),
                                  lerp(value_of(a[i]), value_of(b[i]), w)));
  return out;
}

// Matched by index when the counts agree, else both resampled at the union of
// their positions first (spec "Animation", rule 5).
template <class Stop>
std::vector<Stop> lerp_stops(const std::vector<Stop>& a, const std::vector<Stop>& b, double w) {
  if (a.size() == b.size()) return lerp_by_index(a, b, w);
  const std::vector<Knot> k = union_knots(a, b);
  return lerp_by_index(sample(a, k), sample(b, k), w);
}

// --- Geometry --------------------------------------------------------------

// Arc-length fractions of the joints 0..n (uniform i/n for a curve of length 0).
std::vector<double> joint_fractions(const Curve& c, const ArcLength& al) {
  const std::size_t n = c.segment_count();
  std::vector<double> f(n + 1);
  for (std::size_t i = 0; i <= n; ++i)
    f[i] = al.total() > 0 ? al.fraction({i == n ? n - 1 : i, i == n ? 1.0 : 0.0})
                          : double(i) / double(n);
  f.front() = 0;
  f.back() = 1;
  return f;
}

// The curve with its segment i split at the arc-length fractions cuts[i]
// (sorted, inside the segment's span); every cut adds exactly one segment.
Curve split_at(const Curve& c, const ArcLength& al, const std::vector<std::vector<double>>& cuts) {
  Curve out = c;
  out.points.assign(1, c.points.front());
  const std::size_t n = c.segment_count();
  for (std::size_t i = 0; i < n; ++i) {
    Cubic rest = c.segment(i);
    double done = 0;  // parameter of rest's start on segment i
    for (double f : cuts[i]) {
      double t;
      if (al.total() > 0) {
        const CurveParam p = al.param(f);
        t = p.segment < i ? 0.0 : p.segment > i ? 1.0 : p.t;
      } else {
        t = std::clamp(f * double(n) - double(i), 0.0, 1.0);
      }
      const double local = done < 1 ? std::clamp((t - done) / (1 - done), 0.0, 1.0) : 0.0;
      auto [head, tail] = bezier_split(rest, local);
      out.points.insert(out.points.end(), head.begin() + 1, head.end());
      rest = tail;
      done = std::max(done, t);
    }
    out.points.insert(out.points.end(), rest.begin() + 1, rest.end());
  }
  return out;
}

// a and b with equal segment counts: both split at the joints of the other
// that are not (within 1e-7 of the length) joints of their own.
std::pair<Curve, Curve> match_segments(const Curve& a, const Curve& b) {
  const ArcLength la(a), lb(b);
  const std::vector<double> fa = joint_fractions(a, la), fb = joint_fractions(b, lb);
  std::vector<std::vector<double>> ca(a.segment_count()), cb(b.segment_count());
  constexpr double kSame = 1e-7;
  // Interior joints only (the ends always match); i, j: next joint of a, b.
  const std::size_t na = fa.size() - 1, nb = fb.size() - 1;
  std::size_t i = 1, j = 1;
  while (i < na || j < nb) {
    if (i < na && j < nb && std::fabs(fa[i] - fb[j]) < kSame) {
      ++i, ++j;
    } else if (j == nb || (i < na && fa[i] < fb[j])) {
      cb[j - 1].push_back(fa[i++]);  // a's joint i falls in b's segment j-1
    } else {
      ca[i - 1].push_back(fb[j++]);
    }
  }
  return {split_at(a, la, ca), split_at(b, lb, cb)};
}

Curve interpolate(const Curve& a, const Curve& b, double w, double wc) {
  Curve out;
  out.id = a.id;
  if (a.segment_count() == b.segment_count()) {
    out.points.resize(a.points.size());
    for (std::size_t k = 0; k < a.points.size(); ++k) out.points[k] = lerp(a.points[k], b.points[k], w);
  } else {
    auto [sa, sb] = match_segments(a, b);
    out.points.resize(sa.points.size());
    for (std::size_t k = 0; k < sa.points.size(); ++k) out.points[k] = lerp(sa.points[k], sb.points[k], w);
  }
  out.closed = a.closed && b.closed;
  out.left = lerp_stops(a.left, b.left, wc);
  out.right = lerp_stops(a.right, b.right, wc);
  if (!a.blur.empty() || !b.blur.empty()) {
    const std::vector<BlurStop> zero{BlurStop{}};  // no blur stops: sigma 0
    out.blur = lerp_stops(a.blur.empty() ? zero : a.blur, b.blur.empty() ? zero : b.blur, wc);
  }
  if (a.lifetime && b.lifetime) out.lifetime = lerp(*a.lifetime, *b.lifetime, wc);
  else out.lifetime = wc < 0.5 ? a.lifetime : b.lifetime;
  return out;
}

// The curve with its contrast scaled by f in [0,1]: each side becomes
// mean + f·(side − mean), mean = (left + right)/2, at the union of the two
// sides' stop positions.
Curve fade(const Curve& c, double f) {
  Curve out = c;
  const std::vector<Knot> k = union_knots(c.left, c.right);
  const std::vector<ColorStop> l = sample(c.left, k), r = sample(c.right, k);
  out.left.clear();
  out.right.clear();
  for (std::size_t i = 0; i < l.size(); ++i) {
    const Rgb mean = 0.5 * (l[i].color + r[i].color);
    out.left.push_back({l[i].pos, lerp(mean, l[i].color, f)});
    out.right.push_back({r[i].pos, lerp(mean, r[i].color, f)});
  }
  return out;
}

std::string time_name(double t) { return detail::format_shortest(t); }

}  // namespace

double ease(const Easing& e, double u) {
  u = std::clamp(u, 0.0, 1.0);
  switch (e.kind) {
    case Easing::Hold: return u < 1 ? 0.0 : 1.0;
    case Easing::Linear: return u;
    case Easing::CubicBezier:
      if (u == 0 || u == 1) return u;
      return bez(e.y1, e.y2, solve_x(e.x1, e.x2, u));
  }
  return u;
}

Result<Easing> parse_easing(std::string_view text) {
  std::size_t b = 0, end = text.size();
  while (b < end && detail::is_xml_space(text[b])) ++b;
  while (end > b && detail::is_xml_space(text[end - 1])) --end;
  const std::string_view s = text.substr(b, end - b);
  if (s == "linear") return Easing{Easing::Linear};
  if (s == "hold") return Easing{Easing::Hold};
  constexpr std::string_view kHead = "cubic-bezier(";
  std::string quoted = "'";  // (appended, not "'" + ...: GCC 12's -Wrestrict false positive)
  quoted.append(s).append("'");
  const Error bad = make_error(ErrorCode::Parse, quoted + " is not linear, hold or cubic-bezier(x1 y1 x2 y2)");
  if (s.substr(0, kHead.size()) != kHead || s.back() != ')') return bad;
  const std::string_view args = s.substr(kHead.size(), s.size() - kHead.size() - 1);
  double v[4];
  std::size_t pos = 0;
  detail::skip_space(args, pos);
  for (int i = 0; i < 4; ++i) {
    if (i > 0) detail::skip_comma_space(args, pos);
    if (!detail::parse_number(args, pos, v[i])) return bad;
  }
  detail::skip_space(args, pos);
  if (pos != args.size()) return bad;
  if (v[0] < 0 || v[0] > 1 || v[2] < 0 || v[2] > 1)
    return make_error(ErrorCode::Invalid, quoted + ": x1 and x2 must be in [0,1]");
  return Easing{Easing::CubicBezier, v[0], v[1], v[2], v[3]};
}

std::string format_easing(const Easing& e, int precision) {
  switch (e.kind) {
    case Easing::Hold: return "hold";
    case Easing::Linear: return "linear";
    case Easing::CubicBezier: break;
  }
  std::string s = "cubic-bezier(";
  const double v[4] = {e.x1, e.y1, e.x2, e.y2};
  for (int i = 0; i < 4; ++i) {
    if (i > 0) s += ' ';
    detail::append_number(s, v[i], precision);
  }
  return s + ")";
}

Status validate(const Animation& anim, const Limits& limits) {
  if (anim.keyframes.empty()) return make_error(ErrorCode::Invalid, "an animation needs at least one keyframe");
  for (std::size_t k = 0; k < anim.keyframes.size(); ++k) {
    const Keyframe& kf = anim.keyframes[k];
    const std::string name = "keyframe " + std::to_string(k) + " (time " + time_name(kf.time) + ")";
    if (!std::isfinite(kf.time)) return make_error(ErrorCode::Invalid, name + ": time is not finite");
    if (k > 0 && !(kf.time > anim.keyframes[k - 1].time))
      return make_error(ErrorCode::Invalid, name + ": keyframe times must increase (the previous is " +
                                                time_name(anim.keyframes[k - 1].time) + ")");
    const Easing& e = kf.easing;
    if (e.kind == Easing::CubicBezier &&
        (!std::isfinite(e.y1) || !std::isfinite(e.y2) || !(e.x1 >= 0 && e.x1 <= 1) ||
         !(e.x2 >= 0 && e.x2 <= 1)))
      return make_error(ErrorCode::Invalid,
                        name + ": cubic-bezier easing needs x1, x2 in [0,1] and finite y1, y2");
    if (Status st = validate(keyframe_document(anim, k), limits); !st)
      return make_error(st.error().code, name + ": " + st.error().message);
  }
  return Ok{};
}

Document keyframe_document(const Animation& anim, std::size_t k) {
  Document d;
  d.canvas = anim.canvas;
  d.space = anim.space;
  d.curves = anim.keyframes[k].curves;
  return d;
}

Document frame_at(const Animation& anim, double t) {
  const std::vector<Keyframe>& kf = anim.keyframes;
  if (!(t > kf.front().time)) return keyframe_document(anim, 0);
  if (t >= kf.back().time) return keyframe_document(anim, kf.size() - 1);
  // The interval [t_i, t_{i+1}) holding t.
  const std::size_t i = std::size_t(std::upper_bound(kf.begin(), kf.end(), t,
                                                     [](double v, const Keyframe& k) { return v < k.time; }) -
                                    kf.begin()) - 1;
  const Keyframe& a = kf[i];
  const Keyframe& b = kf[i + 1];
  if (t == a.time || a.easing.kind == Easing::Hold) return keyframe_document(anim, i);
  const double w = ease(a.easing, (t - a.time) / (b.time - a.time));
  const double wc = std::clamp(w, 0.0, 1.0);
  std::map<std::string_view, const Curve*> in_a, in_b;
  for (const Curve& c : a.curves) in_a[c.id] = &c;
  for (const Curve& c : b.curves) in_b[c.id] = &c;
  Document d;
  d.canvas = anim.canvas;
  d.space = anim.space;
  for (const Curve& c : a.curves) {
    auto it = in_b.find(c.id);
    d.curves.push_back(it != in_b.end() ? interpolate(c, *it->second, w, wc) : fade(c, 1 - wc));
  }
  for (const Curve& c : b.curves)
    if (!in_a.count(c.id)) d.curves.push_back(fade(c, wc));
  return d;
}

}  // namespace dcurves
