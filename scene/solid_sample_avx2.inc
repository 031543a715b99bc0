// SPDX-License-Identifier: GPL-3.0-or-later
// detail::dynamic_unchecked (solid_sample.h) on AVX2 + FMA: the same value up
// to float rounding. Included by stylize_avx2.cpp between avx2_begin.h and
// avx2_end.h, inside an unnamed namespace. Precondition: in_range(t, q, zc).
// Eight lanes: octave × (slice z0 | z1). One 16-byte load and one widening
// per octave, one pair of 4×4 transposes for both slices, 3 lerps on 8 lanes
// (x, then y, both slices) and one on 4 (z).
[[gnu::always_inline]] inline float dynamic_unchecked_avx2(const detail::Quads& t, const glm::vec3& q,
                                                           const ZoomCycle& zc) {
  const int n = 1 << t.shift, m = n - 1;
  const float scale = zc.rate * float(n);
  const __m128 s4 = _mm_mul_ps(_mm_set1_ps(scale), _mm_set_ps(8.0f, 4.0f, 2.0f, 1.0f));
  // x | y of the 4 octaves in one register, z in another; fractions and floors.
  const __m256 s8 = _mm256_insertf128_ps(_mm256_castps128_ps256(s4), s4, 1);
  const __m256 xy = _mm256_fmsub_ps(_mm256_insertf128_ps(_mm256_set1_ps(q.x), _mm_set1_ps(q.y), 1), s8,
                                    _mm256_set1_ps(0.5f));
  const __m256 fxy = _mm256_floor_ps(xy);
  const __m256 axy = _mm256_sub_ps(xy, fxy);
  const __m256i ixy = _mm256_cvtps_epi32(fxy);
  const __m128 zz = _mm_fmsub_ps(_mm_set1_ps(q.z), s4, _mm_set1_ps(0.5f));
  const __m128 fz = _mm_floor_ps(zz);
  const __m128 az = _mm_sub_ps(zz, fz);
  const __m128i ix = _mm256_castsi256_si128(ixy), iy = _mm256_extracti128_si256(ixy, 1), iz = _mm_cvtps_epi32(fz);
  const __m128i mask = _mm_set1_epi32(m);
  const __m128i base = _mm_add_epi32(_mm_and_si128(ix, mask),
                                     _mm_sll_epi32(_mm_and_si128(iy, mask), _mm_cvtsi32_si128(t.shift)));
  const __m128i z0 = _mm_sll_epi32(_mm_and_si128(iz, mask), _mm_cvtsi32_si128(2 * t.shift));
  alignas(16) int b0[4];
  _mm_store_si128(reinterpret_cast<__m128i*>(b0), _mm_slli_epi32(_mm_add_epi32(base, z0), 3));
  const std::uint16_t* v = t.v.data();
  // Octave o's quads of slices z0 | z1 as 8 floats.
  __m256 f[4];
  for (int o = 0; o < 4; ++o)
    f[o] = _mm256_cvtepi32_ps(_mm256_cvtepu16_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(v + b0[o]))));
  // 4x4 transposes in both halves: C[c] = corner c of octaves 0..3, slice z0 | z1.
  const __m256 t0 = _mm256_unpacklo_ps(f[0], f[1]), t1 = _mm256_unpackhi_ps(f[0], f[1]);
  const __m256 t2 = _mm256_unpacklo_ps(f[2], f[3]), t3 = _mm256_unpackhi_ps(f[2], f[3]);
  const __m256 c0 = _mm256_shuffle_ps(t0, t2, 0x44), c1 = _mm256_shuffle_ps(t0, t2, 0xEE);
  const __m256 c2 = _mm256_shuffle_ps(t1, t3, 0x44), c3 = _mm256_shuffle_ps(t1, t3, 0xEE);
  const __m256 ax8 = _mm256_permute2f128_ps(axy, axy, 0x00), ay8 = _mm256_permute2f128_ps(axy, axy, 0x11);
  const __m256 e0 = _mm256_fmadd_ps(ax8, _mm256_sub_ps(c1, c0), c0);
  const __m256 e1 = _mm256_fmadd_ps(ax8, _mm256_sub_ps(c3, c2), c2);
  const __m256 y8 = _mm256_fmadd_ps(ay8, _mm256_sub_ps(e1, e0), e0);
  const __m128 lo = _mm256_castps256_ps128(y8), hi = _mm256_extractf128_ps(y8, 1);
  // αᵢ = aᵢ + bᵢ·s, as zoom_cycle() sets them.
  const __m128 alpha = _mm_fmadd_ps(_mm_set1_ps(zc.s), _mm_set_ps(-1.0f / 6, -1.0f / 6, -1.0f / 6, 0.5f),
                                    _mm_set_ps(1.0f / 6, 1.0f / 3, 0.5f, 0.0f));
  const __m128 r = _mm_mul_ps(_mm_fmadd_ps(az, _mm_sub_ps(hi, lo), lo), alpha);
  const __m128 h = _mm_add_ps(r, _mm_movehl_ps(r, r));
  const __m128 acc = _mm_add_ss(h, _mm_shuffle_ps(h, h, 1));
  return t.lo + t.step * _mm_cvtss_f32(acc);
}

// The same for two pixels at once (a and b, on the same texture), both
// in_range: the coordinates, floors and indices of both on 8 lanes
// (pixel a's octaves | pixel b's), then each pixel's 8 corners as above,
// and the z lerps, weights and sums of both on 8 lanes again. Equal, bit for
// bit, to two calls of dynamic_unchecked_avx2.
[[gnu::always_inline]] inline void dynamic2_unchecked_avx2(const detail::Quads& t, const glm::vec3& qa,
                                                           const ZoomCycle& za, const glm::vec3& qb,
                                                           const ZoomCycle& zb, float& da, float& db) {
  const int n = 1 << t.shift, m = n - 1;
  const auto pair = [](float a, float b) { return _mm256_setr_m128(_mm_set1_ps(a), _mm_set1_ps(b)); };
  const __m256 s8 = _mm256_mul_ps(pair(za.rate * float(n), zb.rate * float(n)),
                                  _mm256_setr_ps(1.0f, 2.0f, 4.0f, 8.0f, 1.0f, 2.0f, 4.0f, 8.0f));
  const __m256 half = _mm256_set1_ps(0.5f);
  const __m256 x = _mm256_fmsub_ps(pair(qa.x, qb.x), s8, half);
  const __m256 y = _mm256_fmsub_ps(pair(qa.y, qb.y), s8, half);
  const __m256 z = _mm256_fmsub_ps(pair(qa.z, qb.z), s8, half);
  const __m256 fx = _mm256_floor_ps(x), fy = _mm256_floor_ps(y), fz = _mm256_floor_ps(z);
  const __m256 ax = _mm256_sub_ps(x, fx), ay = _mm256_sub_ps(y, fy), az = _mm256_sub_ps(z, fz);
  const __m256i mask = _mm256_set1_epi32(m);
  const __m256i ix = _mm256_and_si256(_mm256_cvtps_epi32(fx), mask);
  const __m256i iy = _mm256_and_si256(_mm256_cvtps_epi32(fy), mask);
  const __m256i iz = _mm256_and_si256(_mm256_cvtps_epi32(fz), mask);
  const __m256i idx = _mm256_slli_epi32(
      _mm256_add_epi32(_mm256_add_epi32(ix, _mm256_sll_epi32(iy, _mm_cvtsi32_si128(t.shift))),
                       _mm256_sll_epi32(iz, _mm_cvtsi32_si128(2 * t.shift))),
      3);
  alignas(32) int b[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(b), idx);
  const std::uint16_t* v = t.v.data();
  const auto corners = [&](const int* bo, __m256 axp, __m256 ayp) {
    __m256 f[4];
    for (int o = 0; o < 4; ++o)
      f[o] = _mm256_cvtepi32_ps(_mm256_cvtepu16_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(v + bo[o]))));
    const __m256 t0 = _mm256_unpacklo_ps(f[0], f[1]), t1 = _mm256_unpackhi_ps(f[0], f[1]);
    const __m256 t2 = _mm256_unpacklo_ps(f[2], f[3]), t3 = _mm256_unpackhi_ps(f[2], f[3]);
    const __m256 c0 = _mm256_shuffle_ps(t0, t2, 0x44), c1 = _mm256_shuffle_ps(t0, t2, 0xEE);
    const __m256 c2 = _mm256_shuffle_ps(t1, t3, 0x44), c3 = _mm256_shuffle_ps(t1, t3, 0xEE);
    const __m256 e0 = _mm256_fmadd_ps(axp, _mm256_sub_ps(c1, c0), c0);
    const __m256 e1 = _mm256_fmadd_ps(axp, _mm256_sub_ps(c3, c2), c2);
    return _mm256_fmadd_ps(ayp, _mm256_sub_ps(e1, e0), e0);  // octaves, slice z0 | z1
  };
  const __m256 ya = corners(b, _mm256_permute2f128_ps(ax, ax, 0x00), _mm256_permute2f128_ps(ay, ay, 0x00));
  const __m256 yb = corners(b + 4, _mm256_permute2f128_ps(ax, ax, 0x11), _mm256_permute2f128_ps(ay, ay, 0x11));
  const __m256 lo = _mm256_permute2f128_ps(ya, yb, 0x20), hi = _mm256_permute2f128_ps(ya, yb, 0x31);
  const __m256 alpha = _mm256_fmadd_ps(pair(za.s, zb.s),
                                       _mm256_setr_ps(0.5f, -1.0f / 6, -1.0f / 6, -1.0f / 6, 0.5f, -1.0f / 6,
                                                      -1.0f / 6, -1.0f / 6),
                                       _mm256_setr_ps(0.0f, 0.5f, 1.0f / 3, 1.0f / 6, 0.0f, 0.5f, 1.0f / 3, 1.0f / 6));
  const __m256 r = _mm256_mul_ps(_mm256_fmadd_ps(az, _mm256_sub_ps(hi, lo), lo), alpha);
  // Lanes (r0 + r2, r1 + r3, ...), then lane 0 of each half = its sum, in
  // the order of the single-pixel sum.
  const __m256 h = _mm256_add_ps(r, _mm256_permute_ps(r, 0x4E));
  const __m256 s = _mm256_add_ps(h, _mm256_permute_ps(h, 0xB1));
  da = t.lo + t.step * _mm_cvtss_f32(_mm256_castps256_ps128(s));
  db = t.lo + t.step * _mm_cvtss_f32(_mm256_extractf128_ps(s, 1));
}

// zoom_cycle() (include/dcurves/scene/solid.h) of two depths at once, its
// rate and s only (what dynamic2_unchecked_avx2 reads): the same operations
// on two lanes. False when either depth is not a normal positive float
// below 2^127 (the scalar zoom_cycle handles those).
[[gnu::always_inline]] inline bool zoom_rate_s2(float z0, float z1, float& rate0, float& rate1, float& s0,
                                                float& s1) {
  const __m128i bits = _mm_castps_si128(_mm_setr_ps(z0, z1, 1.0f, 1.0f));
  const __m128i e = _mm_srli_epi32(bits, 23);  // sign bit included: negative → > 255
  const __m128i ok = _mm_and_si128(_mm_cmpgt_epi32(e, _mm_setzero_si128()), _mm_cmplt_epi32(e, _mm_set1_epi32(254)));
  if (_mm_movemask_ps(_mm_castsi128_ps(ok)) != 0xf) return false;
  const __m128 t = _mm_sub_ps(
      _mm_castsi128_ps(_mm_or_si128(_mm_and_si128(bits, _mm_set1_epi32(0x007fffff)), _mm_set1_epi32(0x3f800000))),
      _mm_set1_ps(1.0f));
  __m128 q = _mm_set1_ps(-0.02512557f);
  q = _mm_fmadd_ps(t, q, _mm_set1_ps(0.09425584f));
  q = _mm_fmadd_ps(t, q, _mm_set1_ps(-0.18057648f));
  q = _mm_fmadd_ps(t, q, _mm_set1_ps(0.27516645f));
  q = _mm_fmadd_ps(t, q, _mm_set1_ps(-0.44250168f));
  const __m128 sv = _mm_min_ps(_mm_fmadd_ps(_mm_mul_ps(t, _mm_sub_ps(t, _mm_set1_ps(1.0f))), q, t),
                               _mm_set1_ps(0.99999994f));
  // 2^−k, k = e − 127: the bits (254 − e) << 23.
  const __m128 rv = _mm_castsi128_ps(_mm_slli_epi32(_mm_sub_epi32(_mm_set1_epi32(254), e), 23));
  s0 = _mm_cvtss_f32(sv);
  s1 = _mm_cvtss_f32(_mm_shuffle_ps(sv, sv, 1));
  rate0 = _mm_cvtss_f32(rv);
  rate1 = _mm_cvtss_f32(_mm_shuffle_ps(rv, rv, 1));
  return true;
}
