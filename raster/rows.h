// SPDX-License-Identifier: GPL-3.0-or-later
// Row loops on the thread pool (include/dcurves/core/parallel.h): fixed
// chunks of rows, claimed dynamically, so the result of a loop whose rows
// are independent never depends on the thread count.
#pragma once

#include <dcurves/core/parallel.h>

#include <algorithm>
#include <cstddef>

namespace dcurves::raster {

// Rows per chunk for rows of W pixels: about 8192 pixels a chunk.
inline std::size_t row_grain(int W) { return std::max<std::size_t>(1, 8192 / std::size_t(std::max(W, 1))); }

// f(i) for i in [0, n) on the pool (par = false: serially, in order).
template <class I, class F>
void parallel_rows(I n, std::size_t grain, bool par, F&& f) {
  if (n <= 0) return;
  dcurves::parallel_for(std::size_t(n), grain, [&f](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) f(I(i));
  }, par ? 0 : 1);
}

}  // namespace dcurves::raster
