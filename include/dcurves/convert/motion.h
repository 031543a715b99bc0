// SPDX-License-Identifier: GPL-3.0-or-later
// Exact motion fields of diffusion-curve animations (thesis Part III ch. 6
// §2.1: advect along the known motion instead of optical flow). The motion is
// known on the curves (curves are matched by id): each curve's displacement
// d = p_to − p_at, output px, is diffused as if it were its colour (the same
// on both sides) by the raster renderer (ch. 3 §2.2), without blur.
//
// Along a curve present in both documents with the same number of control
// points, d at Bézier parameter (segment, t) is the Bézier of the control
// points' displacements, sampled at 16 parameters per segment (fewer on very
// long curves: at most Limits::max_stops_per_curve stops) and put at their
// arc-length fractions of `at`'s curve; otherwise both curves are sampled at
// the same arc-length fractions (16 per segment of the one with more). A curve
// present only in `at` has d = 0; one only in `to` is ignored. The colour
// stops interpolate d linearly in arc length between samples.
//
// Encoding: about the middle m of the range of d over all curves (per axis),
// R = ½ + (dx − mx)/(2M), G = ½ + (dy − my)/(2M), B unused, 2M = 1.25 × the
// larger axis's range. M < 1e-7 px (a translation, or no motion): d = m
// everywhere, no solve. Tolerance: 0.002 px / 2M, clamped to [1e-6, 1e-3]
// (the multigrid's estimated max error, channel units, times 2M: 0.002 px;
// measured against the direct solver, up to 0.005 px for 2M = 1250 px).
// Accuracy of the method: the colour sources at offset o from a curve hold
// the curve's value, so an affine motion A is off by up to about
// o·|A − I| (a 2 % zoom, o = 3 px: 0.07 px) inside closed curves; beyond
// the outermost curves the image border's Neumann condition applies.
#pragma once

#include <dcurves/convert/watercolor.h>
#include <dcurves/core/result.h>
#include <dcurves/export.h>
#include <dcurves/format/document.h>
#include <dcurves/raster/render.h>

namespace dcurves {

// The motion from document `at` to document `to` (two frames of one animation, e.g. frame_at(anim,t) and frame_at(anim,t±dt)):
// MotionField of the render size of `at` under `options` (output_size), uv = where each pixel of `at`'s render is in `to`'s render, output pixels.
// Options used: width/height/scale/viewport/offset/threads/solver/progress;
// blur and preview are off, tolerance as above. Errors: those of validate()
// for either document, Argument if their canvases differ, and the
// renderer's.
DCURVES_API Result<MotionField> render_motion(const Document& at, const Document& to, const RenderOptions& options = {});

// The same with a Renderer kept between calls: its buffers, and the previous
// solution as the next solve's start (frames rendered in sequence).
class DCURVES_API MotionRenderer {
 public:
  Result<MotionField> render(const Document& at, const Document& to, const RenderOptions& options = {});
  // The last solve's statistics (zeros after a call that needed none).
  const RenderStats& stats() const { return solved_ ? renderer_.stats() : none_; }

 private:
  Result<MotionField> run(const Document& at, const Document& to, const RenderOptions& options);
  Renderer renderer_;
  RenderStats none_;
  bool solved_ = false;
};

}  // namespace dcurves
