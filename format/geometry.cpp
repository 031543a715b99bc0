// SPDX-License-Identifier: GPL-3.0-or-later
// Cubic Bézier evaluation (de Casteljau) and arc-length parameterisation.
// Stop positions are arc-length fractions (thesis ch. 3 §2.1 places colour and
// blur control points along the curve; dcurves measures them by arc length).
#include <dcurves/format/geometry.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

namespace dcurves {

namespace {

Vec2 lerp(const Vec2& a, const Vec2& b, double t) { return a + (b - a) * t; }

// 10-point Gauss-Legendre nodes (positive half) and weights on [-1, 1].
constexpr double kNode[5] = {0.1488743389816312, 0.4333953941292472, 0.6794095682990244,
                             0.8650633666889845, 0.9739065285171717};
constexpr double kWeight[5] = {0.2955242247147529, 0.2692667193099963, 0.2190863625159820,
                               0.1494513491505806, 0.0666713443086881};

// Speed |B'(u)| from the derivative's quadratic control points d0, d1, d2,
// held divided by a power of two (exact) so that the squares in the norm
// cannot overflow: any finite control points give a finite speed unless the
// speed itself exceeds the largest double.
struct Speed {
  Vec2 d0, d1, d2;
  double scale = 1;  // true speed = scale * |d(u)|
  explicit Speed(const Cubic& c)
      : d0(3.0 * (c[1] - c[0])), d1(3.0 * (c[2] - c[1])), d2(3.0 * (c[3] - c[2])) {
    double m = 0;
    for (const Vec2& d : {d0, d1, d2}) m = std::max({m, std::abs(d.x), std::abs(d.y)});
    if (m > 0x1p500 || (m > 0 && m < 0x1p-500)) {  // rescale only where squares leave range
      int e = 0;
      std::frexp(m, &e);
      scale = std::ldexp(1.0, e);
      for (Vec2* d : {&d0, &d1, &d2}) *d = *d / scale;
    }
  }
  double operator()(double u) const {
    double v = 1 - u;
    return scale * glm::length(d0 * (v * v) + d1 * (2 * v * u) + d2 * (u * u));
  }
  // 10-point Gauss-Legendre estimate of the length on [a, b].
  double gauss(double a, double b) const {
    double h = 0.5 * (b - a), m = 0.5 * (a + b), s = 0;
    for (int i = 0; i < 5; ++i)
      s += kWeight[i] * ((*this)(m - h * kNode[i]) + (*this)(m + h * kNode[i]));
    return s * h;
  }
  // Interior local minima of the speed on (0, 1), at most 2: the sign
  // changes from - to + of (|B'|^2)'/2 = v.v' (a cubic in u), bracketed on a
  // grid of 1/16 and bisected. Near a (near-)cusp the speed dips to ~0 and
  // is not smooth enough for Gauss-Legendre there; with the minimum as an
  // end point of the intervals, adaptive refinement needs a few levels
  // instead of ~40. Two sign changes within one grid cell are missed (the
  // quadrature stays correct, only slower).
  int minima(double out[2]) const {
    const Vec2 A = d0 - 2.0 * d1 + d2, B = 2.0 * (d1 - d0), C = d0;  // v(u) = A u^2 + B u + C
    auto g = [&](double u) {
      const Vec2 v = (A * u + B) * u + C, dv = 2.0 * A * u + B;
      return glm::dot(v, dv);
    };
    auto dg = [&](double u) {  // g' = |v'|^2 + v.v''
      const Vec2 v = (A * u + B) * u + C, dv = 2.0 * A * u + B;
      return glm::dot(dv, dv) + 2.0 * glm::dot(v, A);
    };
    int n = 0;
    double u0 = 0, g0 = g(0);
    for (int k = 1; k <= 16 && n < 2; ++k) {
      const double u1 = k / 16.0, g1 = g(u1);
      if (g0 < 0 && g1 >= 0) {
        // Newton inside the bracket, bisection where a step leaves it.
        double lo = u0, hi = u1, u = 0.5 * (lo + hi);
        for (int it = 0; it < 60 && hi - lo > 1e-15; ++it) {
          const double gu = g(u);
          if (gu == 0) break;
          (gu < 0 ? lo : hi) = u;
          const double d = dg(u), next = d > 0 ? u - gu / d : lo - 1;
          const double step = std::abs(next - u);
          u = next > lo && next < hi ? next : 0.5 * (lo + hi);
          if (step <= 1e-16) break;
        }
        if (u > 0 && u < 1) out[n++] = u;
      }
      u0 = u1, g0 = g1;
    }
    return n;
  }
  // The control polygon's length (an upper bound of the arc length).
  double polygon(const Cubic& c) const {
    if (scale == 1)
      return glm::length(c[1] - c[0]) + glm::length(c[2] - c[1]) + glm::length(c[3] - c[2]);
    return (glm::length(d0) + glm::length(d1) + glm::length(d2)) / 3 * scale;
  }
};

// Adaptive Gauss-Legendre: accept when the two halves agree with the whole to
// within tol (halved per level). Bounded work whatever the input: depth <= 50
// and at most kMaxSplits subdivisions per call; a non-finite estimate (a
// speed beyond the largest double, NaN input) is returned as it is. With
// `leaves`, each accepted interval is recorded as (its start, `before` + the
// length of [a0, start)), in order.
constexpr int kMaxSplits = 1 << 16;
using Leaves = std::vector<std::pair<double, double>>;
double adapt(const Speed& sp, double a, double b, double whole, double tol, int depth, int& splits,
             Leaves* leaves = nullptr, double before = 0) {
  double m = 0.5 * (a + b);
  double l = sp.gauss(a, m), r = sp.gauss(m, b);
  double diff = std::abs(l + r - whole);
  if (depth >= 50 || !(diff > tol) || diff <= 1e-15 * std::abs(whole) || ++splits > kMaxSplits) {
    if (leaves) leaves->push_back({a, before});
    return l + r;
  }
  double left = adapt(sp, a, m, l, 0.5 * tol, depth + 1, splits, leaves, before);
  return left + adapt(sp, m, b, r, 0.5 * tol, depth + 1, splits, leaves, before + left);
}

// Length on [a, b] with tolerance tol per unit of parameter, the interval
// cut at the speed's interior minima; with `leaves`, the accepted intervals
// are recorded (adapt).
double integrate(const Speed& sp, double a, double b, double tol, Leaves* leaves = nullptr) {
  double cut[4], mins[2];
  int n = 0;
  cut[n++] = a;
  for (int k = 0, m = sp.minima(mins); k < m; ++k)
    if (mins[k] > a && mins[k] < b) cut[n++] = mins[k];
  cut[n++] = b;
  double len = 0;
  for (int k = 0; k + 1 < n; ++k) {
    const double p = cut[k], q = cut[k + 1], t = tol * (q - p);
    int splits = 0;
    len += adapt(sp, p, q, sp.gauss(p, q), t, 0, splits, leaves, len);
  }
  return len;
}

// Length of c on [a, b], 0 <= a <= b <= 1. The tolerance is relative to the
// control polygon's length, so a degenerate cubic (all points equal) returns
// 0 without any division.
double length_between(const Cubic& c, double a, double b) {
  Speed sp(c);
  double poly = sp.polygon(c);
  if (poly == 0 || b <= a) return 0;
  return integrate(sp, a, b, 1e-12 * poly);
}

}  // namespace

Vec2 bezier_point(const Cubic& c, double t) {
  Vec2 a = lerp(c[0], c[1], t), b = lerp(c[1], c[2], t), d = lerp(c[2], c[3], t);
  Vec2 e = lerp(a, b, t), f = lerp(b, d, t);
  return lerp(e, f, t);
}

Vec2 bezier_derivative(const Cubic& c, double t) {
  // B'(t) = 3 * quadratic Bézier of the control-point differences.
  Vec2 d0 = c[1] - c[0], d1 = c[2] - c[1], d2 = c[3] - c[2];
  return 3.0 * lerp(lerp(d0, d1, t), lerp(d1, d2, t), t);
}

std::pair<Cubic, Cubic> bezier_split(const Cubic& c, double t) {
  Vec2 a = lerp(c[0], c[1], t), b = lerp(c[1], c[2], t), d = lerp(c[2], c[3], t);
  Vec2 e = lerp(a, b, t), f = lerp(b, d, t);
  Vec2 p = lerp(e, f, t);
  return {Cubic{c[0], a, e, p}, Cubic{p, f, d, c[3]}};
}

double bezier_length(const Cubic& c, double t) {
  return length_between(c, 0.0, std::clamp(t, 0.0, 1.0));
}

// Each segment's length is integrated once (the same adaptive rule as
// bezier_length) and its accepted intervals are kept: fraction() then
// integrates only from the start of the interval holding t, which on an
// accepted interval is one level of Gauss-Legendre. Same tolerance, a
// fraction of the work where a curve has many stops (the 2008 reader).
constexpr std::size_t kMaxLeaves = 8;

ArcLength::ArcLength(const Curve& c) {
  const std::size_t n = c.segment_count();
  segs_.reserve(n);
  cum_.reserve(n + 1);
  leaf_begin_.reserve(n + 1);
  cum_.push_back(0);
  for (std::size_t i = 0; i < n; ++i) {
    segs_.push_back(c.segment(i));
    leaf_begin_.push_back(static_cast<std::uint32_t>(leaves_.size()));
    const Cubic& s = segs_.back();
    Speed sp(s);
    const double poly = sp.polygon(s);
    double len = 0;
    if (poly != 0) {
      const std::size_t at = leaves_.size();
      len = integrate(sp, 0, 1, 1e-12 * poly, &leaves_);
      // Memory stays within ~2x segs_: a segment needing more intervals
      // (near a cusp) keeps one, and fraction() integrates it from 0.
      if (leaves_.size() - at > kMaxLeaves) leaves_.resize(at + 1);
    }
    cum_.push_back(cum_.back() + len);
  }
  leaf_begin_.push_back(static_cast<std::uint32_t>(leaves_.size()));
  total_ = cum_.back();
}

double ArcLength::fraction(CurveParam p) const {
  if (!(total_ > 0)) return 0;
  if (p.segment >= segs_.size()) return 1;
  const std::size_t i = p.segment;
  const double t = std::clamp(p.t, 0.0, 1.0);
  double len = 0;
  if (t >= 1) {
    len = cum_[i + 1] - cum_[i];
  } else if (t > 0 && leaf_begin_[i] < leaf_begin_[i + 1]) {
    // The last interval starting at or before t; its end (or the segment's).
    const auto first = leaves_.begin() + leaf_begin_[i], last = leaves_.begin() + leaf_begin_[i + 1];
    auto it = std::upper_bound(first, last, t, [](double v, const std::pair<double, double>& l) {
      return v < l.first;
    });
    --it;  // first->first == 0 <= t
    const double end_len = it + 1 < last ? (it + 1)->second : cum_[i + 1] - cum_[i];
    // Clamped to the interval's own length: monotone across its end.
    len = std::min(it->second + length_between(segs_[i], it->first, t), end_len);
  }
  double s = (cum_[i] + len) / total_;
  return std::min(s, 1.0);
}

CurveParam ArcLength::param(double s) const {
  if (!(total_ > 0) || !(s > 0)) return {0, 0};
  const std::size_t n = segs_.size();
  if (s >= 1) return {n - 1, 1};
  const double target = s * total_;
  // First segment whose end lies beyond the target (skips zero-length ones).
  auto it = std::upper_bound(cum_.begin() + 1, cum_.end(), target);
  if (it == cum_.end()) return {n - 1, 1};
  const std::size_t i = static_cast<std::size_t>(it - cum_.begin()) - 1;
  const Cubic& c = segs_[i];
  const double r = target - cum_[i];        // length wanted inside segment i
  const double seg_len = cum_[i + 1] - cum_[i];  // > 0 here
  const double tol = 1e-12 * total_;
  Speed sp(c);
  // Solve L(t) = r on [lo, hi]: Newton steps, bisection when a step leaves
  // the bracket. L is advanced incrementally from the last evaluated t.
  double lo = 0, hi = 1;
  double t = r / seg_len, t_prev = 0, len = 0;
  for (int iter = 0; iter < 100; ++iter) {
    len += t >= t_prev ? length_between(c, t_prev, t) : -length_between(c, t, t_prev);
    t_prev = t;
    double f = len - r;
    if (std::abs(f) <= tol) break;
    (f < 0 ? lo : hi) = t;
    if (hi - lo <= 1e-16) break;
    double speed = sp(t);
    double next = speed > 0 ? t - f / speed : lo - 1;
    t = (next > lo && next < hi) ? next : 0.5 * (lo + hi);
  }
  return {i, t_prev};
}

double ArcLength::fraction_from_global(double g) const {
  const std::size_t n = segs_.size();
  if (n == 0 || !(g > 0)) return fraction({0, 0});
  if (g >= static_cast<double>(n)) return fraction({n - 1, 1});
  double seg = std::floor(g);
  return fraction({static_cast<std::size_t>(seg), g - seg});
}

double ArcLength::global_from_fraction(double s) const {
  CurveParam p = param(s);
  return static_cast<double>(p.segment) + p.t;
}

}  // namespace dcurves
