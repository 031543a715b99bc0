// SPDX-License-Identifier: GPL-3.0-or-later
// Run-time choice between the baseline build of a hot loop and a second
// build for AVX2 (+ FMA): the multigrid and blur kernels, the PNG row
// filters, the 3D shading loop. DCURVES_HAVE_AVX2: whether the second
// builds exist (x86 with GCC or Clang); their units put their code between
// <dcurves/core/avx2_begin.h> and <dcurves/core/avx2_end.h>.
#pragma once

#include <dcurves/export.h>

#if (defined(__x86_64__) || defined(__i386__)) && (defined(__GNUC__) || defined(__clang__))
#define DCURVES_HAVE_AVX2 1
#else
#define DCURVES_HAVE_AVX2 0
#endif

namespace dcurves {

// Whether this CPU runs the AVX2 builds: cpuid has AVX2 (and FMA where
// `fma`), and DCURVES_ISA=0 is not in the environment (it forces the
// baseline, for tests and comparisons). Read once; false without
// DCURVES_HAVE_AVX2.
DCURVES_API bool cpu_runs_avx2(bool fma = true);

}  // namespace dcurves
