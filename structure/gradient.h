// SPDX-License-Identifier: GPL-3.0-or-later
// Private, OpenCV-free: the Di Zenzo colour gradient [Zen86] and one scale of
// the Gaussian derivative scale space (thesis ch. 2 §3.1.1), for structure.cpp
// and the tests.
#pragma once

#include <dcurves/export.h>

#include <dcurves/core/image.h>

#include <vector>

namespace dcurves::structure_detail {

// Di Zenzo multi-channel gradient of one pixel from the per-channel
// derivatives gx[c], gy[c] (c = R, G, B): structure tensor gxx = Σgx²,
// gyy = Σgy², gxy = Σgx·gy; magnitude √λ₊ with
// λ₊ = ½(gxx + gyy + √((gxx − gyy)² + 4gxy²)); direction (nx, ny), the unit
// eigenvector of λ₊, θ = ½·atan2(2gxy, gxx − gyy), oriented towards increasing
// intensity: the Rec. 709 luma derivative along n is ≥ 0, or, when it is below
// 5% of √λ₊ (isoluminant edges), the derivative of the channel with the
// largest |∂I_c/∂n| is. Zero gradient: magnitude 0, direction (1, 0).
struct DiZenzo {
  float magnitude = 0;  // √λ₊
  float nx = 1, ny = 0;
};
DCURVES_TEST_API DiZenzo di_zenzo(const float gx[3], const float gy[3]);

// The per-channel derivatives of img at scale sigma, as extract_structure
// measures them (one blur of σ, then the 5-tap derivative): dx, dy get
// 3 floats per pixel (R, G, B), row-major.
DCURVES_TEST_API void gradient_at_scale(const Image& img, double sigma, std::vector<float>* dx,
                       std::vector<float>* dy);

}  // namespace dcurves::structure_detail
