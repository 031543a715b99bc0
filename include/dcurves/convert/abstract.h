// SPDX-License-Identifier: GPL-3.0-or-later
// Structure-preserving manipulation of photos (thesis ch. 2 §3.2–§4): the
// edges of the scale-space structure (include/dcurves/structure/structure.h)
// are selected by lifetime, their gradients put back with the contrast
// correction of §3.3, and the image rebuilt by a Poisson solve, then
// optionally re-blurred with each edge's best scale.
//
//  - Detail removal (§4.1, Fig. 2.9): the edges of lifetime ≥ level.
//  - Multi-scale shape abstraction (§4.2, Fig. 2.10): each edge drawn where
//    it is at its last living scale.
//  - Line drawing (§4.3, Fig. 2.11): the edge chains as an SVG of black
//    strokes, width proportional to lifetime.
//  - Local control (§4.4, Fig. 2.12): a grey-level map, white = keep detail.
//  - Histogram matching to the input (Fig. 2.13e), optional.
//
// Gradient field. The edges are traced into pixel chains (8-connected, one
// pixel thin); each chain is a polyline through its edge points, and carries
// per colour channel the signed step amplitude
//     A_c(p) = 2·B(p)·√π · ∂I_c/∂n (at the best scale B)     (§3.3)
// across the normal n. Every crossing of the polyline with the segment
// joining two neighbouring pixel centres adds ±A_c to that link's difference
// (the sign: which side n points to): the field is the exact discrete
// gradient of a step along the curve, at any orientation. The output is the
// least-squares image of that field (Δu = div w, Neumann borders), solved
// exactly by the DCT, with the mean of each channel set to the input's.
#pragma once

#include <dcurves/export.h>
#include <dcurves/core/result.h>
#include <dcurves/core/image.h>
#include <dcurves/structure/structure.h>
#include <dcurves/vectorize/fit.h>  // FitOptions

#include <string>
#include <vector>

namespace dcurves {

enum class AbstractMode {
  Detail,  // §4.1: the edges at their finest position
  Shape,   // §4.2: each edge at its last living scale
};

struct AbstractOptions {
  AbstractMode mode = AbstractMode::Detail;
  // Smallest lifetime (a count of scales, as Structure::lifetime) of the
  // edges kept; 0 keeps them all. A segment of a chain is kept when both of
  // its ends are. ≥ 0, finite.
  double level = 0;
  // Local control (§4.4): empty, or W·H values in [0,1] (row-major), 1 = keep
  // the detail of the input, 0 = the full abstraction. At a pixel of weight m
  // the level becomes level·(1 − m), and the gradient field is
  // m·∇I + (1 − m)·w (∇I the input's own differences), so white regions come
  // back as the input and the Poisson solve joins them seamlessly.
  std::vector<float> mask;
  bool contrast_correction = true;  // §3.3; false: the raw gradient at the best scale ([PGB03], Fig. 2.8b)
  // Re-blur (§3.3, Fig. 2.8e): blur the reconstruction with a Gaussian whose
  // σ at each pixel is the best scale of the nearby edges (interpolated by
  // normalized convolution); off gives the sharp "cartoon" look (Fig. 2.8d).
  bool reblur = true;
  // σ given to edges whose best scale is the finest scale σ₁ (their blur is
  // at most σ₁ and not measured), pixels. ≥ 0.
  double sharp_blur = 0.5;
  // Low-frequency anchor (an extension of the thesis, whose solve fixes the
  // mean only): ℓ > 0 solves the screened equation (Δ − 1/ℓ²)u = div w −
  // (1/ℓ²)·G_σN ⊗ I, which ties the variations of the result longer than
  // about ℓ pixels to the input blurred at the coarsest scale σ_N: regional
  // colour drift from contrast errors and open edges goes, detail stays
  // removed (a detail at frequency k keeps < 1/(ℓk)² of its blurred
  // trace). 0: the pure Poisson solve of §3.3. Pixels, ≥ 0.
  double anchor = 32;
  bool match_histogram = false;  // per-channel histogram matching to the input (Fig. 2.13e)
  int despeckle = 2;             // chains with fewer pixels are dropped (≥ 1)
  // Shape mode: consecutive chain points whose projections are farther apart
  // than this (pixels) are not joined (the chain is cut there). > 0.
  double shape_max_jump = 4.0;
  // The structure extraction (keep_gradients and, in shape mode,
  // keep_projections are forced on; threads is taken from below).
  StructureOptions structure;
  int threads = 0;  // 0: OpenCV's default (all cores); the result does not depend on it
};

struct AbstractStats {
  std::size_t edge_pixels = 0;     // finest edge pixels
  std::size_t chains = 0;          // traced chains (after despeckle)
  std::size_t kept_segments = 0;   // chain segments that passed the level
  std::size_t total_segments = 0;
  double gradient_energy = 0;      // Σ over links and channels of w², the field before the mask blend
  double seconds_structure = 0, seconds_field = 0, seconds_solve = 0, seconds_blur = 0;
};

// One shot: structure extraction, then abstract_structure(). photo:
// sRGB-encoded RGB in [0,1]. Errors: Argument (empty image, bad options,
// a mask of the wrong size or with values outside [0,1]).
DCURVES_API Result<Image> abstract_image(const Image& photo, const AbstractOptions& options = {},
                                         const ProgressFn& progress = {},
                                         AbstractStats* stats = nullptr);

// The same on a structure already extracted from `photo` (with
// keep_gradients, and keep_projections for shape mode), so that several
// levels reuse one extraction.
DCURVES_API Result<Image> abstract_structure(const Image& photo, const Structure& structure,
                                             const AbstractOptions& options = {},
                                             AbstractStats* stats = nullptr);

// The least-squares image of a gradient field (Poisson equation Δu = div w,
// Neumann borders), solved exactly with the DCT-II. gx: W·H·3 values,
// gx[3(iW + j) + c] = u(i, j+1) − u(i, j) (the last column is ignored);
// gy: u(i+1, j) − u(i, j) (the last row ignored). Each channel's mean is set
// to mean[c]. With an anchor image (same size) and λ > 0, the screened
// equation (Δ − λ)u = div w − λ·anchor is solved instead (arg min
// ‖∇u − w‖² + λ‖u − anchor‖²; mean ignored). Errors: Argument (sizes, λ < 0).
DCURVES_API Result<Image> solve_poisson(int width, int height, const std::vector<float>& gx,
                                        const std::vector<float>& gy, const float mean[3],
                                        const Image* anchor = nullptr, double lambda = 0);

// Per-channel histogram matching of img to reference (same size or not):
// each value is mapped through the reference's quantile function at its rank.
DCURVES_API Status match_histogram(Image& img, const Image& reference);

// Line drawing (§4.3, Fig. 2.11).
struct LineDrawingOptions {
  double level = 0;            // smallest lifetime kept (as AbstractOptions::level)
  std::vector<float> mask;     // optional local control, as AbstractOptions::mask
  // Stroke width of a chain: max_width · L / N (L its median lifetime, N the
  // number of scales), at least min_width; pixels. 0 < min_width ≤ max_width.
  double max_width = 4.0;
  double min_width = 0.35;
  int despeckle = 5;           // chains with fewer pixels are dropped (≥ 1)
  FitOptions fit;              // Potrace-style fit of each chain (vectorize/fit.h)
  StructureOptions structure;  // for line_drawing()
  int threads = 0;
};

// A plain SVG 1.1 document (no extension): a white background and one black
// path per chain, round caps and joins, sized like the photo.
// Errors: Argument (bad options, mask size).
DCURVES_API Result<std::string> line_drawing_svg(const Structure& structure,
                                                 const LineDrawingOptions& options = {});
// One shot from a photo.
DCURVES_API Result<std::string> line_drawing(const Image& photo,
                                             const LineDrawingOptions& options = {},
                                             const ProgressFn& progress = {});

}  // namespace dcurves
