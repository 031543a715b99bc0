// SPDX-License-Identifier: GPL-3.0-or-later
// Least-squares colour stops for the raster renderer (an extension of the
// colour sampling of thesis ch. 3 §3.2–3.3): keeps a document's geometry and
// blur and moves its left/right colour stops so that its render comes as
// close as possible to a target image.
//
// The render is linear in the stop colours: colour sources are averages of
// interpolated stops, jumps g = ±(cl − cr) are interpolated stops, the
// diffusion (ch. 3 §2.2.2), the edge anti-aliasing and the blur of §2.2.3
// (for a fixed blur map) are linear maps. So the fit minimises, per channel,
//   E(c) = ‖R c − y‖² + μ ‖c − c₀‖²
// (R the render at the target's size, y the target, c₀ the given colours,
// μ = regularization per stop) by conjugate gradients on the normal
// equations: each step renders a search direction (R p) and back-propagates
// a residual (Rᵀ r: the blur, then one solve of the same system, λ =
// A⁻¹ r, then the sources' and jumps' derivatives gathered onto the stops).
// The step length is the exact line minimum along p computed from R p, so E
// never increases even where Rᵀ is approximate (the blur's adjoint is taken
// as the blur itself: a Gaussian is symmetric, the per-pixel blend nearly).
// Colours are clamped to [0,1] at the end; if that makes E larger than the
// given colours' E, the given colours are kept.
#pragma once

#include <dcurves/export.h>
#include <dcurves/format/document.h>
#include <dcurves/core/result.h>
#include <dcurves/raster/render.h>

#include <functional>

namespace dcurves {

struct ColorFitOptions {
  int iterations = 16;          // conjugate-gradient steps, 0..1000 (0: colours unchanged)
  // μ: cost of moving one stop by 1 (per channel, squared), in units of one
  // pixel's squared error. Keeps stops that the render barely sees (sources
  // dropped by the stencil test) near their sampled colour.
  double regularization = 0.5;
  double offset = 3;            // the render's colour-source distance (RenderOptions::offset)
  bool blur = true;             // fit the blurred render (RenderOptions::blur)
  int threads = 0;              // as RenderOptions::threads
};

struct ColorFitReport {
  double rms_before = 0;  // RMS of render − target over pixels and channels, given colours
  double rms_after = 0;   // same, returned colours
  int iterations = 0;
};

// Renders `doc` at the target's size (the target covers the canvas) and
// returns it with fitted colour stops (same stops, positions and everything
// else; its preview is dropped). `progress` gets the fraction of the steps
// done. Cost: 2 renders per step. Errors: Argument (empty target, bad
// options), Limit (target beyond 65536 px a side or 2^28 pixels), those of
// validate().
DCURVES_API Result<Document> fit_colors(const Document& doc, const Image& target,
                                        const ColorFitOptions& options = {},
                                        ColorFitReport* report = nullptr,
                                        const std::function<void(double)>& progress = {});

}  // namespace dcurves
