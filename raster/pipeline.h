// SPDX-License-Identifier: GPL-3.0-or-later
// What render() (render.cpp) and the colour fit's model of it
// (colorfit.cpp) share: the blur step's constants, the thread setting.
#pragma once

#include <dcurves/format/document.h>

#include <algorithm>

#include <dcurves/core/parallel.h>

namespace dcurves::raster {

constexpr double kBlurTolerance = 0.05;  // blur map tolerance, output px
constexpr double kBlurMin = 0.05;        // blur skipped when max sigma is below, output px

// The calling thread's thread count for the parallel loops that follow
// (0: dcurves::default_threads(), all hardware threads unless
// DCURVES_THREADS says otherwise).
inline void set_threads(int threads) { dcurves::set_max_threads(threads); }

inline double max_document_sigma(const Document& doc) {
  double s = 0;
  for (const Curve& c : doc.curves)
    for (const BlurStop& b : c.blur) s = std::max(s, b.sigma);
  return s;
}

}  // namespace dcurves::raster
