// SPDX-License-Identifier: GPL-3.0-or-later
// The SVG path-data grammar (SVG 1.1 and SVG 2 BNF) converted to cubic
// Béziers (private header).
#pragma once

#include <dcurves/export.h>

#include "svg_transform.h"

#include <dcurves/format/document.h>
#include <dcurves/core/result.h>

#include <cstddef>
#include <string_view>
#include <vector>

namespace dcurves::detail {

// One subpath as cubic Béziers in the target space: 3n+1 points, n >= 1.
struct PathPiece {
  std::vector<Vec2> points;
  bool closed = false;  // ended by Z; then points.back() == points.front()
};

// Parses `d` (every command of SVG 1.1/2, absolute and relative, implicit
// repeats, compact numbers and packed arc flags) and maps every control
// point through `to_target`. Conversions, all exact except arcs:
//   L/H/V -> cubic with controls at 1/3 and 2/3;  Q/T -> degree elevation;
//   A -> SVG appendix F.6.5 centre form, radii scaled up per F.6.6, rx or
//        ry = 0 -> a line, equal endpoints -> omitted, pieces of <= 90 degrees
//        each approximated with k = 4/3 tan(theta/4);
//   Z -> a line back to the subpath start when the mapped current point is
//        more than 1e-6 from it, then the last point is set to the first.
// A drawing command after Z starts a new subpath at the previous start.
// Subpaths with no segment are dropped. Errors: Parse "path data: <what> at
// character N" (N the 0-based offset in d; nothing of a bad d is returned);
// Limit when a subpath has more than max_segments segments.
DCURVES_TEST_API Result<std::vector<PathPiece>> parse_path_data(std::string_view d, const Affine& to_target,
                                               std::size_t max_segments);

}  // namespace dcurves::detail
