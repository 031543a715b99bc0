// SPDX-License-Identifier: GPL-3.0-or-later
// Private: the Gaussian derivative scale space and the Di Zenzo colour
// gradient (thesis ch. 2 §2 and §3.1.1), shared by structure.cpp and the tests.
#pragma once

#include "gradient.h"

#include <opencv2/core.hpp>

#include <cstdint>

namespace dcurves::structure_detail {

// Blurs `src` (CV_32FC3), assumed already at scale from_sigma (0 = the raw
// image), to scale to_sigma ≥ from_sigma: one separable Gaussian of
// σ = √(to² − from²) (semigroup property), reflective borders. src may be dst.
void blur_to(const cv::Mat& src, cv::Mat& dst, double from_sigma, double to_sigma);

// First derivatives of a blurred image (CV_32FC3 → two CV_32FC3), per pixel,
// by the 5-tap central difference (−f₊₂ + 8f₊₁ − 8f₋₁ + f₋₂)/12 (exact up
// to quartics), reflective borders. x to the right (columns), y down (rows).
void derivatives(const cv::Mat& L, cv::Mat& dx, cv::Mat& dy);

// di_zenzo(): gradient.h.

// The Canny input of one scale: from dx, dy (CV_32FC3) computes
//  - mag (CV_32F): √(λ₊/3), the RMS directional derivative;
//  - cx, cy (CV_16S): round(k·E·cosθ), round(k·E·sinθ) with the edge
//    strength E = strength_factor·√(λ₊/3) and θ the Di Zenzo axis
//    (cosθ ≥ 0: Canny's non-maximum suppression only uses the axis).
// Parallel over rows.
void canny_input(const cv::Mat& dx, const cv::Mat& dy, double strength_factor, double k,
                 cv::Mat& mag, cv::Mat& cx, cv::Mat& cy);

}  // namespace dcurves::structure_detail
