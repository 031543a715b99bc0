// SPDX-License-Identifier: GPL-3.0-or-later
// Spatially varying Gaussian blur (thesis ch. 3 §2.2.3) whose cost does not
// grow with sigma: a pyramid of Gaussian-blurred images at
// sigma_k = 0.5·2^((k-1)/2) output px (k >= 1; level 0 is the sharp image). Each
// level is built from the previous one by an incremental separable Gaussian
// (radius <= 9 level pixels) and stored at 1/f of the resolution, f doubling
// whenever sigma_k >= 4f (2x2 box decimation, its variance f²/4 accounted
// for), so every level costs O(pixels / f²) and all levels O(pixels). A pixel
// with blur sigma between sigma_k and sigma_k+1 takes (1-t)·L_k + t·L_k+1,
// t = (sigma² - sigma_k²)/(sigma_k+1² - sigma_k²) (the mixture has exactly
// the variance sigma²), levels read bilinearly. Levels are blended into the
// output as they are built, so only two full-size levels exist at a time.
// Borders replicate the edge pixel.
#pragma once

#include <dcurves/export.h>

#include <vector>

namespace dcurves::raster {

// Buffers kept between calls (the decimated levels).
struct BlurScratch {
  std::vector<float> coarse[2][3];
  // Progress (may be null): called on the calling thread after each level
  // of the pyramid with (progress_context, levels built / levels). A plain
  // function pointer: the AVX2 build of the kernels instantiates no
  // std::function code (blur_avx2.cpp).
  void (*progress)(void* context, double fraction) = nullptr;
  void* progress_context = nullptr;
};

// planes: 3 float planes W x H, blurred in place; sigma: W x H, output px
// (any value: one above saturation_sigma(W, H), infinity included, acts as
// that sigma; negative and NaN as 0); work: 6 planes of at least W·H floats,
// overwritten (the full-size levels).
DCURVES_TEST_API void variable_blur(int W, int H, float* const planes[3], const float* sigma, float* const work[6],
                   BlurScratch& scratch);
// Same, allocating its own work planes.
DCURVES_TEST_API void variable_blur(int W, int H, std::vector<float>* planes, const float* sigma);
// The sigma (output px) of the pyramid's first one-pixel level for a W x H
// image: variable_blur() gives the same result for every sigma above it
// (about 2-3 times the longer side).
DCURVES_TEST_API double saturation_sigma(int W, int H);
// Exact separable Gaussian of constant sigma (replicated border), for tests.
DCURVES_TEST_API void gaussian_blur(int W, int H, std::vector<float>& plane, double sigma);

}  // namespace dcurves::raster
