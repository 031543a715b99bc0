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
#include <dcurves/format/result.h>

#include <vector>

namespace dcurves {

// Options with potrace's defaults (potrace_param_t).
struct FitOptions {
  double alphamax = 1.0;      // corner threshold: smaller keeps more corners (potrace -a)
  bool opticurve = true;      // join Bézier segments where possible (potrace -n turns off)
  double opttolerance = 0.2;  // allowed error of the join, pixels (potrace -O)
};

// A fitted curve: cubic Bézier control points, 3n+1 of them, joints shared
// (Curve::points's layout); for a closed chain the last point equals the first.
struct FittedCurve {
  std::vector<Vec2> points;
  bool closed = false;
  int corners = 0;  // joints that are corners (alphamax test), for tests/stats
};

// Fits one chain. `chain` holds the points of a pixel chain in order: for an
// open chain consecutive points are 8-neighbours (pixel centres); for a closed
// chain the last point connects back to the first (it is not repeated).
// Closed chains may also be potrace's boundary paths (lattice corners, unit
// axis steps). Chains of fewer than 2 points are an Argument error.
DCURVES_API Result<FittedCurve> fit_chain(const std::vector<Vec2>& chain, bool closed,
                                          const FitOptions& options = {});

}  // namespace dcurves
