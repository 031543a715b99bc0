// SPDX-License-Identifier: GPL-3.0-or-later
// Potrace-style curve fitting (Selinger 2003, "Potrace: a polygon-based
// tracing algorithm"; thesis ch. 3 §3.3) for open and closed point chains:
// optimal polygon (fewest segments, then least penalty), vertex adjustment,
// corner detection (alphamax), cubic Béziers, and curve optimization
// (opttolerance). Written for this project: libpotrace only traces closed
// bitmap boundaries and cannot fit open edge chains.
#pragma once

#include <dcurves/export.h>
#include <dcurves/format/document.h>  // Vec2
#include <dcurves/core/result.h>

#include <vector>

namespace dcurves {

// Options with potrace's defaults (potrace_param_t).
struct FitOptions {
  double alphamax = 1.0;      // corner threshold: smaller keeps more corners (potrace -a)
  bool opticurve = true;      // join Bézier segments where possible (potrace -n turns off)
  double opttolerance = 0.2;  // allowed error of the join, pixels (potrace -O)
  // Half-side of the L∞ box around every point that a straight segment must
  // meet (potrace: 1/2, for points on the pixel lattice). Sub-pixel input
  // (edge points) can ask for less: the curve then follows the points more
  // closely, with more segments. > 0.
  double tolerance = 0.5;
};

// A fitted curve: cubic Bézier control points, 3n+1 of them, joints shared
// (Curve::points's layout); for a closed chain the last point equals the first.
// Straight pieces (corner lines) have their controls at 1/3 and 2/3.
struct FittedCurve {
  std::vector<Vec2> points;
  bool closed = false;
  int corners = 0;  // polygon vertices kept as corners (alpha >= alphamax)
};

// Fits one chain. `chain` holds the points of a pixel chain in order: for an
// open chain consecutive points are 8-neighbours (pixel centres); for a closed
// chain the last point connects back to the first (it need not be repeated; a
// repeated first point is dropped). Closed chains may also be potrace's
// boundary paths (lattice corners, unit axis steps).
//
// Open chains keep their end points exactly: points.front() == chain.front()
// and points.back() == chain.back(). A subpath counts as straight when some
// line meets the closed L-infinity box of half-side 1/2 around each of its
// points (tested exactly), its steps do not use all four axis directions, and
// no step points backwards (vectorize/fit.cpp documents the details).
// Repeated consecutive points are ignored; any other input of at least 2
// finite points (|x|, |y| <= 1e7) gives a finite curve. Work is O(n L) for a
// chain of n points whose longest straight subpath has L points (L is capped
// at 1024 points; longer straight runs get extra, collinear vertices).
//
// Errors (ErrorCode::Argument): fewer than 2 points, non-finite or too large
// coordinates, non-finite alphamax, negative or non-finite opttolerance.
DCURVES_API Result<FittedCurve> fit_chain(const std::vector<Vec2>& chain, bool closed,
                                          const FitOptions& options = {});

}  // namespace dcurves
