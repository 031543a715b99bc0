// SPDX-License-Identifier: GPL-3.0-or-later
// Scale-space structure extraction (thesis ch. 2 §3.1): multi-scale Canny
// edges on the Di Zenzo colour gradient of a Gaussian derivative scale space,
// edge lifetime (§3.1.2) and best scale (§3.1.3). The vectorizer (ch. 3 §3.3)
// and the abstraction filters (ch. 2 §3.3, §4) read the Structure.
//
// Pixel (i, j) (row i, column j) of the input has its centre at
// (j + 0.5, i + 0.5) in image coordinates (y down), as in the renderer.
#pragma once

#include <dcurves/export.h>
#include <dcurves/format/result.h>
#include <dcurves/raster/render.h>  // Image

#include <cstdint>
#include <functional>
#include <vector>

namespace dcurves {

// Options, with the thesis's defaults (potrace_param_t style).
struct StructureOptions {
  double sigma0 = 1.0;       // finest scale σ₁, pixels
  double delta_sigma = 0.4;  // σ_{i+1} − σ_i (Bergholm: < 0.5 keeps edge shifts < 1 px)
  int scales = 30;           // N, the number of scales
  // Canny hysteresis thresholds; see the implementation header for their unit.
  double canny_high = 0.0;   // set by the implementation; documented there
  double canny_low = 0.0;
  bool keep_scales = false;  // keep every scale's edge mask (abstraction's shape mode)
  int threads = 0;           // 0: all cores
};

struct Structure {
  int width = 0, height = 0;
  std::vector<double> sigmas;        // σ_i, i = 0..N−1
  // Finest-scale edge mask C*_σ₁ (edges born at coarser scales dragged down,
  // §3.1.1): 1 on edge pixels, W·H, row-major.
  std::vector<std::uint8_t> edges;
  // On edge pixels: lifetime L(p) as a count of scales (1..N) the edge
  // survives through (membership m_σ(p) = 1); 0 elsewhere.
  std::vector<float> lifetime;
  // On edge pixels: best scale B(p), a σ in pixels (first local maximum of
  // √σ·|∇I| along scale at the projected positions); 0 elsewhere.
  std::vector<float> best_scale;
  // On edge pixels: the Di Zenzo gradient direction at the finest scale
  // (unit vector, image coordinates, pointing towards increasing intensity),
  // 2 floats per pixel; 0 elsewhere.
  std::vector<float> normal;
  // When keep_scales: per scale, the edge mask C_σi (W·H bytes each).
  std::vector<std::vector<std::uint8_t>> scale_edges;
};

// Progress callback: fraction done in [0,1]; may be empty.
using ProgressFn = std::function<void(double)>;

// One-shot extraction. img: sRGB-encoded RGB in [0,1].
// Errors: Argument (empty image, bad options).
DCURVES_API Result<Structure> extract_structure(const Image& img,
                                                const StructureOptions& options = {},
                                                const ProgressFn& progress = {});

}  // namespace dcurves
