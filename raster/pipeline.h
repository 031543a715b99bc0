// SPDX-License-Identifier: GPL-3.0-or-later
// What render() (render.cpp) and the colour fit's model of it
// (colorfit.cpp) share: the blur step's constants, the thread setting.
#pragma once

#include <dcurves/format/document.h>

#include <algorithm>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace dcurves::raster {

constexpr double kBlurTolerance = 0.05;  // blur map tolerance, output px
constexpr double kBlurMin = 0.05;        // blur skipped when max sigma is below, output px

// threads = 0: the OpenMP default at the first call (all hardware threads
// unless OMP_NUM_THREADS says otherwise).
inline void set_threads(int threads) {
#ifdef _OPENMP
  static const int default_threads = omp_get_max_threads();
  omp_set_num_threads(threads > 0 ? threads : default_threads);
#else
  (void)threads;
#endif
}

inline double max_document_sigma(const Document& doc) {
  double s = 0;
  for (const Curve& c : doc.curves)
    for (const BlurStop& b : c.blur) s = std::max(s, b.sigma);
  return s;
}

}  // namespace dcurves::raster
