// SPDX-License-Identifier: GPL-3.0-or-later
// The variable blur's kernels (blur_kernels.inc) for AVX2 + FMA, used when
// the CPU has them. Headers first, then the target pragma (see
// multigrid_avx2.cpp): only the .inc's code is compiled for AVX2.
#include "blur.h"
#include "grid.h"
#include "multigrid.h"
#include "rows.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <cstdint>
#include <limits>
#include <vector>

#if DCURVES_HAVE_AVX2
#include <dcurves/core/avx2_begin.h>
#define DCURVES_BLUR_NS isa1
#include "blur_kernels.inc"
#undef DCURVES_BLUR_NS
#include <dcurves/core/avx2_end.h>
#endif
