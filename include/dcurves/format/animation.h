// SPDX-License-Identifier: GPL-3.0-or-later
// Keyframe animation of diffusion curves (thesis ch. 3 §4, Fig. 3.10:
// "keyframing is easily performed via linear interpolation of geometry and
// attributes"). An Animation is a list of keyframes, each a set of curves at a
// time; curves are matched across keyframes by id; frame_at() resolves any
// time to an ordinary Document. File syntax: spec/format.md §17 "Animation".
#pragma once

#include <dcurves/export.h>
#include <dcurves/format/document.h>
#include <dcurves/core/result.h>
#include <dcurves/format/svg.h>

#include <string>
#include <string_view>
#include <vector>

namespace dcurves {

// The version of files with keyframe groups: a 1.0 reader rejects
// dcv:keyframe, so animations need the minor version 1.1 (spec §2.1 rule 5).
inline constexpr const char* kAnimationFormatVersion = "1.1";

// How the interpolation weight w runs over a keyframe interval as a function
// of the local time u in [0,1]: Hold w = 0 (the value jumps at the next
// keyframe), Linear w = u, CubicBezier w = y(s) where x(s) = u for the cubic
// Bézier (0,0),(x1,y1),(x2,y2),(1,1), as CSS cubic-bezier() / SMIL keySplines.
struct Easing {
  enum Kind { Hold, Linear, CubicBezier };
  Kind kind = Linear;
  double x1 = 0, y1 = 0, x2 = 1, y2 = 1;  // CubicBezier only; x1, x2 in [0,1]
  bool operator==(const Easing&) const = default;
};

// The weight at local time u (clamped to [0,1]). CubicBezier solves x(s) = u
// by Newton's method, falling back to bisection; |x(s) - u| < 1e-12. The
// result may leave [0,1] when y1 or y2 does (overshoot).
DCURVES_API double ease(const Easing& e, double u);
// Grammar (spec "Animation"): "hold" | "linear" | "cubic-bezier(x1 y1 x2 y2)"
// (the four numbers separated by comma-wsp). Parse or Invalid errors.
DCURVES_API Result<Easing> parse_easing(std::string_view text);
// The text parse_easing() reads back; numbers exact (the shortest text that
// reads back as the same double) or, with precision >= 0, rounded to that
// many decimals.
DCURVES_API std::string format_easing(const Easing& e, int precision = -1);

struct Keyframe {
  double time = 0;          // seconds
  Easing easing;            // over the interval to the next keyframe
  std::vector<Curve> curves;
  bool operator==(const Keyframe&) const = default;
};

struct Animation {
  Canvas canvas;
  DiffusionSpace space = DiffusionSpace::Srgb;
  std::vector<Keyframe> keyframes;  // >= 1, times strictly increasing
  bool operator==(const Animation&) const = default;
};

// >= 1 keyframe, finite strictly increasing times, valid easings, and every
// keyframe's curves valid as a Document (validate()). First violation.
DCURVES_API Status validate(const Animation& anim, const Limits& limits = {});

// The animation as a Document at time t. Exact at keyframe times (and before
// the first / after the last): the curves are bitwise the keyframe's. Between
// keyframes A (t_a) and B (t_b), with w = ease(A.easing, (t - t_a)/(t_b - t_a)):
//  - a curve in both is interpolated: control points (1-w)·a + w·b, stop
//    positions and values likewise (stops matched by index when the counts
//    agree, else both resampled at the union of positions; segments matched by
//    index when the counts agree, else both split at the union of their
//    joints' arc-length fractions);
//  - a curve in only one keeps its geometry and fades its contrast: each side
//    moves towards the mean of the two sides, reaching it at the keyframe
//    where the curve is absent;
//  - stops, colours and fades use w clamped to [0,1]; geometry uses w as is.
// Order: A's curves in A's order, then B's new curves in B's order.
DCURVES_API Document frame_at(const Animation& anim, double t);
// The keyframe's curves as a Document (canvas and space of the animation).
DCURVES_API Document keyframe_document(const Animation& anim, std::size_t k);

// Reads a file of format 1.1 (keyframe groups, spec "Animation"). A file
// without keyframe groups reads as one keyframe at time 0 (linear easing).
DCURVES_API Result<Animation> read_animation(std::string_view text, const SvgReadOptions& opt = {});
DCURVES_API Result<Animation> read_animation_file(const std::string& path, SvgReadOptions opt = {});

// Deterministic like write_svg(); always writes keyframe groups (even for one
// keyframe) with dcv:version="1.1"; write(read(write(a))) == write(a).
DCURVES_API std::string write_animation(const Animation& anim, const SvgWriteOptions& opt = {});
DCURVES_API Status write_animation_file(const Animation& anim, const std::string& path,
                                        const SvgWriteOptions& opt = {});

}  // namespace dcurves
