// SPDX-License-Identifier: GPL-3.0-or-later
// 2D affine maps and the SVG transform-list grammar (private header).
#pragma once

#include <dcurves/export.h>

#include <dcurves/format/document.h>
#include <dcurves/core/result.h>

#include <string_view>

namespace dcurves::detail {

// The SVG matrix [a c e; b d f; 0 0 1]: p -> (a x + c y + e, b x + d y + f).
struct DCURVES_TEST_API Affine {
  double a = 1, b = 0, c = 0, d = 1, e = 0, f = 0;

  Vec2 apply(const Vec2& p) const { return {a * p.x + c * p.y + e, b * p.x + d * p.y + f}; }
  double det() const { return a * d - b * c; }
  bool operator==(const Affine&) const = default;

  static Affine translate(double tx, double ty) { return {1, 0, 0, 1, tx, ty}; }
  static Affine scale(double sx, double sy) { return {sx, 0, 0, sy, 0, 0}; }
  // Counter-clockwise on a y-up page, i.e. clockwise on screen (SVG rotate()).
  static Affine rotate(double degrees);
};

// l * r maps p to l(r(p)): r is applied first.
DCURVES_TEST_API Affine operator*(const Affine& l, const Affine& r);

// The value of a `transform` attribute (SVG 1.1 / SVG 2 grammar):
// matrix(a b c d e f), translate(x [y]), scale(x [y]), rotate(a [cx cy]),
// skewX(a), skewY(a), separated by comma-wsp; "A B" is A * B. Empty or
// whitespace-only is the identity. Errors: Parse, "transform: ... at
// character N" with N the 0-based offset in s.
DCURVES_TEST_API Result<Affine> parse_transform(std::string_view s);

}  // namespace dcurves::detail
