// SPDX-License-Identifier: GPL-3.0-or-later
// Cubic Bézier evaluation and arc-length parameterisation of a curve.
// Stop positions in dcurves are arc-length fractions (spec §Stops); these
// helpers convert between (segment, t) and fractions.
#pragma once

#include <dcurves/export.h>
#include <dcurves/format/document.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace dcurves {

using Cubic = std::array<Vec2, 4>;

DCURVES_API Vec2 bezier_point(const Cubic& c, double t);
DCURVES_API Vec2 bezier_derivative(const Cubic& c, double t);
// Splits c at t into [0,t] and [t,1].
DCURVES_API std::pair<Cubic, Cubic> bezier_split(const Cubic& c, double t);
// Arc length of c on [0,t] (adaptive Gauss-Legendre, relative error < 1e-9).
DCURVES_API double bezier_length(const Cubic& c, double t = 1.0);

// Where along a curve: segment index and local parameter t in [0,1].
struct CurveParam {
  std::size_t segment = 0;
  double t = 0;
};

// Arc-length table of a whole curve. Built once, then O(log n) queries.
class DCURVES_API ArcLength {
 public:
  explicit ArcLength(const Curve& c);
  double total() const { return total_; }
  // Arc-length fraction in [0,1] of parameter (segment, t). A zero-length
  // curve maps everything to 0.
  double fraction(CurveParam p) const;
  // Inverse of fraction(): the parameter whose fraction is s (clamped to
  // [0,1]); accurate to 1e-9 of the total length.
  CurveParam param(double s) const;
  // The "global parameter" g = segment + t in [0, n] (the 2008 format's
  // position divided by 10) and back.
  double fraction_from_global(double g) const;
  double global_from_fraction(double s) const;

 private:
  std::vector<Cubic> segs_;
  std::vector<double> cum_;  // cum_[i] = length of segments [0, i)
  // The adaptive quadrature's accepted intervals: (start t, length of the
  // segment before it); segment i owns leaves_[leaf_begin_[i], leaf_begin_[i + 1]).
  std::vector<std::pair<double, double>> leaves_;
  std::vector<std::uint32_t> leaf_begin_;
  double total_ = 0;
};

}  // namespace dcurves
