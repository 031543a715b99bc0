// SPDX-License-Identifier: GPL-3.0-or-later
// Closes avx2_begin.h. No include guard.
#if DCURVES_HAVE_AVX2
#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif
#endif
