// SPDX-License-Identifier: GPL-3.0-or-later
// The multigrid kernels (multigrid_kernels.inc) for AVX2 + FMA, used when
// the CPU has them (Multigrid::best_isa()). Every header is included
// before the target pragma, so only the code of the .inc (kernels,
// lambdas, the Multigrid specializations <1>) is compiled for AVX2; the
// inline functions and templates of the headers keep the baseline, and a
// copy of them that the linker keeps is safe on any CPU.
#include "multigrid.h"
#include "rows.h"

#include <dcurves/core/parallel.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#if DCURVES_HAVE_AVX2
#include <dcurves/core/avx2_begin.h>
#define DCURVES_MG_ISA 1
#include "multigrid_kernels.inc"
#undef DCURVES_MG_ISA
#include <dcurves/core/avx2_end.h>
#endif
