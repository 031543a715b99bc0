// SPDX-License-Identifier: GPL-3.0-or-later
// The orientation witness dcv:witness (spec §5.6, private header): two
// numbers a path's writer records about its own `d` so that a reader can
// tell when another editor mirrored or reversed the geometry without
// swapping dcv:left and dcv:right.
#pragma once

#include <dcurves/export.h>
#include <dcurves/core/result.h>
#include <dcurves/core/vec2.h>

#include <string>
#include <string_view>
#include <vector>

namespace dcurves::detail {

// a = signed area of the loop (subpath, then its chord back to the start)
//     over L^2, summed over the subpaths;
// b = sum over the subpaths of ∫ v (u - c/2) du over L^3, in each subpath's
//     chord frame (u along the chord of length c, v across it); 0 for a
//     subpath whose chord is below kWitnessMinChord · its length.
// L is the total arc length. Both are invariant under translation, rotation
// and uniform scale; a mirror negates a and b, a reverse negates a only.
struct Witness {
  double a = 0, b = 0;
  bool operator==(const Witness&) const = default;
};

inline constexpr double kWitnessMinChord = 0.01;  // closed-ish: b not defined
inline constexpr double kWitnessThreshold = 1e-3;  // |value| below: undecidable
inline constexpr double kWitnessTolerance = 0.05;  // relative, on magnitudes

// Accumulates the subpaths of one path (cubic Bézier control points, 3n+1).
class DCURVES_TEST_API WitnessSum {
 public:
  void add(const std::vector<Vec2>& points);
  Witness result() const;

 private:
  double length_ = 0, area_ = 0, moment_ = 0;
};

DCURVES_TEST_API Witness witness_of(const std::vector<Vec2>& points);

// "a b", each with 6 decimals, trailing zeros removed ("0.115724", "0").
DCURVES_TEST_API std::string format_witness(const Witness& w);
// Grammar: *wsp number 1*wsp... (comma-wsp) number *wsp; each |value| <= 1.
// Errors: Parse (not two numbers), Invalid (out of range).
DCURVES_TEST_API Result<Witness> parse_witness(std::string_view s);

// What happened to the geometry since the witness was written (spec §5.6).
enum class WitnessVerdict {
  Unchanged,         // no mirror, no reverse
  Mirrored,          // swap the sides
  Reversed,          // swap the sides, reverse the stops (s -> 1 - s)
  MirroredReversed,  // reverse the stops
  Edited,            // a magnitude changed: the shape was edited, no check
  Undecidable,       // both values below the threshold (a straight curve)
};
DCURVES_TEST_API WitnessVerdict compare_witness(const Witness& stored, const Witness& now);

}  // namespace dcurves::detail
