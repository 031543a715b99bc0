// SPDX-License-Identifier: GPL-3.0-or-later
// The shading loop (stylize_shade.inc) and the dynamic texture's lookup
// (solid_sample_avx2.inc) built for AVX2 + FMA; chosen at run time by
// detail::shade_rows() (stylize.cpp).
#include "stylize_parts.h"

#include <dcurves/scene/gbuffer.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <immintrin.h>

#if DCURVES_HAVE_AVX2
#include <dcurves/core/avx2_begin.h>
namespace dcurves::scene {
namespace {
#include "solid_sample_avx2.inc"
#define DC_DYNAMIC dynamic_unchecked_avx2
#define DC_DYNAMIC2 dynamic2_unchecked_avx2
#define DC_ZOOM2 zoom_rate_s2
#include "stylize_shade.inc"
#undef DC_ZOOM2
#undef DC_DYNAMIC2
#undef DC_DYNAMIC
}  // namespace
void detail::shade_row_avx2(const ShadeFrame& f, long y) { shade_row_impl(f, y); }
}  // namespace dcurves::scene
#include <dcurves/core/avx2_end.h>
#endif
