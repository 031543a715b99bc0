// SPDX-License-Identifier: GPL-3.0-or-later
// Parts of the intrinsic-image solver (convert/intrinsic.cpp) that the tests
// check on their own (private header).
#pragma once

#include <dcurves/export.h>

#include <cstdint>
#include <vector>

namespace dcurves::detail {

// The distribution-preserving downsampling of §4 (Fig. 7.8) on linear RGB
// (3 doubles per pixel, w×h): 4×4 blocks → 2×2 k-means representatives in
// the layout nearest in L². Fills the coarse image (cw = 2⌈w/4⌉, ch =
// 2⌈h/4⌉) and up (fine pixel → the coarse pixel of its cluster).
DCURVES_TEST_API void distribution_downsample(const std::vector<double>& rgb, int w, int h,
                                              std::vector<double>& coarse, int& cw, int& ch,
                                              std::vector<std::uint32_t>& up);

// The matrix L of eq. 7.11 for (2r+1)² windows, as a dense n×n row-major
// matrix (for tests on small images).
DCURVES_TEST_API std::vector<double> dense_matting_matrix(const std::vector<double>& rgb, int w, int h, int r,
                                                          double eps);

// L x computed matrix-free (box sums), and L's diagonal, as the solver uses
// them.
DCURVES_TEST_API std::vector<double> matting_apply(const std::vector<double>& rgb, int w, int h, int r, double eps,
                                                   const std::vector<double>& x);
DCURVES_TEST_API std::vector<double> matting_diagonal(const std::vector<double>& rgb, int w, int h, int r,
                                                      double eps);

}  // namespace dcurves::detail
