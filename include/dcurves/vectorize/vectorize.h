// SPDX-License-Identifier: GPL-3.0-or-later
// Photos to diffusion curves (thesis ch. 3 §3.3), and colour sampling along
// given curves (ch. 3 §3.2, assisted tracing).
//
// vectorize(): scale-space structure (ch. 2 §3.1, dcurves::structure) →
// pixel chains of the finest-scale edges, split at junctions, short ones
// dropped → Potrace-style cubic fit of each chain (fit.h) → colours sampled
// on both sides along the fitted curve's normal at 3σ of the best scale,
// outliers rejected in CIE L*a*b*, stops by Douglas–Peucker → a Document on a
// canvas of the photo's size (1 canvas px = 1 photo px) → the stops' colours
// fitted by least squares to the photo through the raster renderer
// (raster/colorfit.h; sampled colours are its starting point).
#pragma once

#include <dcurves/export.h>
#include <dcurves/format/document.h>
#include <dcurves/core/result.h>
#include <dcurves/raster/colorfit.h>
#include <dcurves/raster/render.h>
#include <dcurves/structure/structure.h>
#include <dcurves/vectorize/fit.h>

#include <cstddef>

namespace dcurves {

// How colours and blur are read off a bitmap along a curve (ch. 3 §3.2).
struct SampleOptions {
  double spacing = 1.0;          // arc length between samples, canvas px
  // Colour samples sit at distance offset_factor·σ from the curve, σ the
  // edge's blur (from the local best scale; 0 for a sharp edge): 3σ covers
  // 99% of a Gaussian edge's contrast (§3.3). Never nearer than min_offset
  // (the floor for σ < 1, where the colour cannot be measured at 3σ). A
  // sample ray stops halfway to another edge it meets (thin structures).
  double offset_factor = 3.0;
  double min_offset = 2.0;       // canvas px
  int outlier_window = 9;        // samples in the neighbourhood (thesis: 9)
  double outlier_sigmas = 2.0;   // outlier: |x − mean| > k·stddev in L*, a* or b* ...
  double outlier_floor = 4.0;    // ... and more than this many Lab units
  // Douglas–Peucker tolerance, CIE L*a*b* ΔE. The thesis used 30; 1 keeps
  // the colour detail of a full-detail vectorization and gives the colour
  // fit (VectorizeOptions::color_fit) stops to move (docs/PERFORMANCE.md,
  // "Vectorizer", has what each default changed).
  double color_tolerance = 1.0;
  double blur_tolerance = 0.8;   // Douglas–Peucker tolerance on σ, canvas px
                                 // (thesis: 2 blur scales = 2·Δσ)
  double fixed_sigma = 1.0;      // sample_colors(): σ for the offset (no structure)
};

struct VectorizeOptions {
  StructureOptions structure;    // scale space, Canny, lifetime (ch. 2 §3.1)
  int despeckle = 5;             // drop pixel chains with fewer pixels (thesis: 5)
  bool subpixel = true;          // fit the sub-pixel edge points (Structure::position),
                                 // not the pixel centres (half a pixel off at a step)
  // Potrace-style fitting (thesis: alphamax 1, potrace's opttolerance 0.2).
  // The edge points are sub-pixel, so the straightness box is a tenth of a
  // pixel, not potrace's half pixel (mean PSNR over the photos of
  // docs/PERFORMANCE.md: +0.65 dB at ¼ px for 1.3× the control points, and
  // with the colour fit +0.4 dB more at 0.1 px for 1.7×).
  FitOptions fit{.tolerance = 0.1};
  SampleOptions sample;          // colour and blur attributes
  double min_lifetime = 0;       // drop curves whose lifetime (scales) is below
                                 // (level of detail, thesis Fig. 3.11c)
  bool blur = true;              // write blur stops from the best scale
  // Blur σ of edges whose best scale is the finest (σ_b ≤ σ₁, unresolved),
  // canvas px; also sets their colour-sampling distance (SampleOptions).
  double sharp_blur = 0.5;
  // Least-squares colours for the render (iterations = 0: the sampled
  // colours as they are). Its offset and blur must match how the result will
  // be rendered (the renderer's defaults).
  ColorFitOptions color_fit;
};

struct VectorizeStats {
  std::size_t edge_pixels = 0;
  std::size_t chains = 0;          // after splitting at junctions
  std::size_t dropped_short = 0;   // chains under the despeckle length
  std::size_t dropped_lifetime = 0;
  std::size_t curves = 0;
  std::size_t control_points = 0;  // Bézier control points in all curves
  double seconds_structure = 0, seconds_chains = 0, seconds_fit = 0, seconds_attributes = 0;
  double seconds_color_fit = 0;
  ColorFitReport color_fit;        // RMS of render − photo before and after the colour fit
};

// Photo (sRGB-encoded RGB in [0,1]) to a diffusion-curve document.
// Errors: Argument (empty image, bad options).
DCURVES_API Result<Document> vectorize(const Image& photo, const VectorizeOptions& options = {},
                                       const ProgressFn& progress = {},
                                       VectorizeStats* stats = nullptr);

// Keeps the geometry (and ids, lifetimes) of `curves` and replaces every
// curve's left/right colours and blur with values sampled from `photo`,
// which covers the canvas (photo pixel = canvas px · photo size / canvas
// size). Blur is measured from the photo's scale space when `measure_blur`;
// otherwise existing blur stops are kept.
struct SampleColorsOptions {
  SampleOptions sample;
  bool measure_blur = true;
  double sharp_blur = 0.5;     // as VectorizeOptions::sharp_blur
  StructureOptions structure;  // scale space used to measure the blur
  // Least-squares colours, as VectorizeOptions::color_fit (the render at the
  // photo's size).
  ColorFitOptions color_fit;
};
DCURVES_API Result<Document> sample_colors(const Document& curves, const Image& photo,
                                           const SampleColorsOptions& options = {},
                                           const ProgressFn& progress = {});

}  // namespace dcurves
