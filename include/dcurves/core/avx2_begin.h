// SPDX-License-Identifier: GPL-3.0-or-later
// Included (with avx2_end.h after the code) by the *_avx2.cpp units: what
// lies between is compiled for AVX2 + FMA. Every header must be included
// before, so that only that code (its functions and lambdas) is built for
// AVX2 and the inline functions and templates of the headers keep the
// baseline: a copy of them that the linker keeps is safe on any CPU.
// No include guard: the pragma is wanted at each inclusion.
#if DCURVES_HAVE_AVX2
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx2,fma"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx2,fma")
#endif
#endif
