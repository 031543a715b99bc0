// SPDX-License-Identifier: GPL-3.0-or-later
// See blur.h (thesis ch. 3 §2.2.3). Every pass is a loop over output rows
// (the thread pool: fixed chunks of rows) whose inner loops over columns are
// branch-free for the vectorizer; row temporaries are allocated once per
// thread and pass.
#include "blur.h"
#include "grid.h"
#include "multigrid.h"
#include "rows.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>

#define DCURVES_BLUR_NS isa0
#include "blur_kernels.inc"
#undef DCURVES_BLUR_NS

namespace dcurves::raster {

#if DCURVES_HAVE_AVX2
namespace isa1 {
// blur_avx2.cpp
void variable_blur_isa(int W, int H, float* const planes[3], const float* sigma, float* const work[6],
                       BlurScratch& sc);
}  // namespace isa1
#endif

double saturation_sigma(int W, int H) {
  return std::sqrt(isa0::level_variances(W, H, std::numeric_limits<double>::infinity()).back());
}

void gaussian_blur(int W, int H, std::vector<float>& plane, double sigma) {
  if (sigma <= 0) return;
  const auto k = isa0::kernel(sigma);
  std::vector<float> src = plane, ext(W + k.size());
  for (int i = 0; i < H; ++i) isa0::blur_row(src.data(), W, H, i, k, ext.data(), plane.data() + std::size_t(i) * W);
}

void variable_blur(int W, int H, float* const planes[3], const float* sigma, float* const work[6],
                   BlurScratch& sc) {
#if DCURVES_HAVE_AVX2
  if (Multigrid::best_isa() == 1) return isa1::variable_blur_isa(W, H, planes, sigma, work, sc);
#endif
  isa0::variable_blur_isa(W, H, planes, sigma, work, sc);
}

void variable_blur(int W, int H, std::vector<float>* planes, const float* sigma) {
  const std::size_t N = std::size_t(W) * H;
  BigVector<float> buf(6 * N);  // not zeroed: every level is written before it is read
  float* work[6];
  for (int k = 0; k < 6; ++k) work[k] = buf.data() + k * N;
  float* p[3] = {planes[0].data(), planes[1].data(), planes[2].data()};
  BlurScratch sc;
  variable_blur(W, H, p, sigma, work, sc);
}

}  // namespace dcurves::raster
