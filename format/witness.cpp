// SPDX-License-Identifier: GPL-3.0-or-later
// The orientation witness dcv:witness (spec §5.6).
#include "witness.h"

#include "number.h"

#include <dcurves/format/geometry.h>

#include <algorithm>
#include <cmath>

namespace dcurves::detail {

namespace {

// 5-point Gauss-Legendre on [0, 1]: exact for the degree-8 polynomials
// integrated below (cubic × cubic × derivative).
constexpr double kNodes[5] = {0.04691007703066800, 0.23076534494715845, 0.5,
                              0.76923465505284155, 0.95308992296933200};
constexpr double kWeights[5] = {0.11846344252809454, 0.23931433524968324, 0.28444444444444444,
                                0.23931433524968324, 0.11846344252809454};

// 8-point Gauss-Legendre on [0, 1], for the arc length.
constexpr double kNodes8[8] = {0.019855071751231856, 0.10166676129318664, 0.2372337950418355,
                               0.4082826787521751,   0.5917173212478249,  0.7627662049581645,
                               0.8983332387068134,   0.9801449282487681};
constexpr double kWeights8[8] = {0.05061426814518813, 0.11119051722668724, 0.15685332293894363,
                                 0.18134189168918100, 0.18134189168918100, 0.15685332293894363,
                                 0.11119051722668724, 0.05061426814518813};

double cross(const Vec2& p, const Vec2& q) { return p.x * q.y - p.y * q.x; }
double dot(const Vec2& p, const Vec2& q) { return p.x * q.x + p.y * q.y; }

}  // namespace

void WitnessSum::add(const std::vector<Vec2>& pts) {
  if (pts.size() < 4) return;
  const Vec2 p0 = pts.front();
  const std::size_t n = (pts.size() - 1) / 3;
  // Length by a fixed 8-point rule, not bezier_length()'s adaptive one: the
  // witness needs 1e-3, reading must stay cheap (one pass per curve), and
  // the same points give the same bits either way.
  double len = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Cubic seg = {pts[3 * i], pts[3 * i + 1], pts[3 * i + 2], pts[3 * i + 3]};
    for (int k = 0; k < 8; ++k) {
      const Vec2 dq = bezier_derivative(seg, kNodes8[k]);
      len += kWeights8[k] * std::sqrt(dot(dq, dq));
    }
  }
  const Vec2 chord = pts[3 * n] - p0;
  const double c = std::hypot(chord.x, chord.y);
  const bool frame = len > 0 && c >= kWitnessMinChord * len;
  const Vec2 e = frame ? chord / c : Vec2(1, 0);
  double area = 0, moment = 0;
  for (std::size_t i = 0; i < n; ++i) {
    // Relative to the subpath's start: the chord back to it adds no area.
    const Cubic seg = {pts[3 * i] - p0, pts[3 * i + 1] - p0, pts[3 * i + 2] - p0, pts[3 * i + 3] - p0};
    for (int k = 0; k < 5; ++k) {
      const Vec2 q = bezier_point(seg, kNodes[k]), dq = bezier_derivative(seg, kNodes[k]);
      area += kWeights[k] * 0.5 * cross(q, dq);
      if (frame) moment += kWeights[k] * cross(e, q) * (dot(q, e) - 0.5 * c) * dot(dq, e);
    }
  }
  length_ += len;
  area_ += area;
  moment_ += moment;
}

Witness WitnessSum::result() const {
  if (!(length_ > 0)) return {};
  const double l2 = length_ * length_;
  Witness w{area_ / l2, moment_ / (l2 * length_)};
  // Finite and in [-1, 1] (|a| <= 1/pi, |b| <= 1/4 in exact arithmetic).
  for (double* v : {&w.a, &w.b})
    if (!std::isfinite(*v)) *v = 0;
    else *v = std::clamp(*v, -1.0, 1.0);
  return w;
}

Witness witness_of(const std::vector<Vec2>& points) {
  WitnessSum s;
  s.add(points);
  return s.result();
}

std::string format_witness(const Witness& w) {
  // A fixed resolution: rounding noise (1e-17 for a value that is 0 in
  // exact arithmetic) is written as 0 on every platform.
  return format_number(w.a, 6) + " " + format_number(w.b, 6);
}

Result<Witness> parse_witness(std::string_view s) {
  std::size_t pos = 0;
  double v[2];
  skip_space(s, pos);
  for (int i = 0; i < 2; ++i) {
    if (i > 0) skip_comma_space(s, pos);
    if (!parse_number(s, pos, v[i]))
      return make_error(ErrorCode::Parse, "expected two numbers (a b) at character " + std::to_string(pos));
  }
  skip_space(s, pos);
  if (pos != s.size())
    return make_error(ErrorCode::Parse, "unexpected text after two numbers at character " + std::to_string(pos));
  for (double x : v)
    if (!(std::fabs(x) <= 1))
      return make_error(ErrorCode::Invalid, "values must be in [-1, 1], not " + message_number(x));
  return Witness{v[0], v[1]};
}

WitnessVerdict compare_witness(const Witness& stored, const Witness& now) {
  enum Part { Unknown, Same, Flipped, Changed };
  auto part = [](double s, double n) {
    const double m = std::max(std::fabs(s), std::fabs(n));
    if (m < kWitnessThreshold) return Unknown;
    if (std::fabs(std::fabs(s) - std::fabs(n)) > kWitnessTolerance * m) return Changed;
    return (s > 0) == (n > 0) ? Same : Flipped;
  };
  const Part pa = part(stored.a, now.a), pb = part(stored.b, now.b);
  if (pa == Changed || pb == Changed) return WitnessVerdict::Edited;
  if (pa == Unknown && pb == Unknown) return WitnessVerdict::Undecidable;
  // A mirror flips a and b, a reverse flips a only. With one value unknown
  // no reverse is assumed (spec §5.6 rule 4).
  const bool mirror = pb != Unknown ? pb == Flipped : pa == Flipped;
  const bool reverse = pa != Unknown && pb != Unknown && (pa == Flipped) != (pb == Flipped);
  if (mirror) return reverse ? WitnessVerdict::MirroredReversed : WitnessVerdict::Mirrored;
  return reverse ? WitnessVerdict::Reversed : WitnessVerdict::Unchanged;
}

}  // namespace dcurves::detail
