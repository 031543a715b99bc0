// SPDX-License-Identifier: GPL-3.0-or-later
// Inline trilinear lookups of solid textures and the dynamic texture (private:
// solid.cpp and stylize.cpp; contract in include/dcurves/scene/solid.h).
#pragma once

#include <dcurves/scene/solid.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#include <xmmintrin.h>
#endif

namespace dcurves::scene::detail {

// Trilinear, periodic, N a power of two; q in periods (texel centres at (t + ½)/N).
inline float trilinear(const SolidTexture& t, float qx, float qy, float qz) {
  const int n = t.size, m = n - 1;
  const float x = qx * float(n) - 0.5f, y = qy * float(n) - 0.5f, z = qz * float(n) - 0.5f;
  // ⌊x⌋ without libm (x86-64's baseline has no SSE4.1 round): truncate,
  // then step down for negatives; 64 bits so far coordinates wrap exactly.
  const auto floor64 = [](float v) {
    const long long i = static_cast<long long>(v);
    return i - static_cast<long long>(v < static_cast<float>(i));
  };
  const long long ix = floor64(x), iy = floor64(y), iz = floor64(z);
  const float ax = x - float(ix), ay = y - float(iy), az = z - float(iz);
  const int x0 = int(ix & m), x1 = int((ix + 1) & m);
  const int y0 = int(iy & m), y1 = int((iy + 1) & m);
  const int z0 = int(iz & m), z1 = int((iz + 1) & m);
  const float* v = t.v.data();
  const auto at = [&](int xx, int yy, int zz) { return v[(std::size_t(zz) * n + yy) * n + xx]; };
  const float c00 = at(x0, y0, z0) + ax * (at(x1, y0, z0) - at(x0, y0, z0));
  const float c10 = at(x0, y1, z0) + ax * (at(x1, y1, z0) - at(x0, y1, z0));
  const float c01 = at(x0, y0, z1) + ax * (at(x1, y0, z1) - at(x0, y0, z1));
  const float c11 = at(x0, y1, z1) + ax * (at(x1, y1, z1) - at(x0, y1, z1));
  const float c0 = c00 + ay * (c10 - c00), c1 = c01 + ay * (c11 - c01);
  return c0 + az * (c1 - c0);
}

// D(q, z) of ch. 5 §2.2 for a known zoom cycle: the reference, four
// trilinear lookups (dynamic_sample, the equaliser, the quads' fallback).
inline float dynamic(const SolidTexture& t, const glm::vec3& q, const ZoomCycle& zc) {
  float sum = 0.0f, rate = zc.rate;
  for (int i = 0; i < 4; ++i, rate *= 2.0f) sum += zc.alpha[i] * trilinear(t, q.x * rate, q.y * rate, q.z * rate);
  return sum;
}

// A texture laid out for fast trilinear lookups: at texel (x, y, z) the eight
// values (x, y), (x+1, y), (x, y+1), (x+1, y+1) of slice z and then of slice
// z+1 (wrapped), so one octave's 8 corners are one 16-byte load; 16-bit
// fixed point over the texture's range (steps of range/65535), so a 32³
// texture is 512 KB and stays in a core's L2.
struct Quads {
  const SolidTexture* source = nullptr;
  int shift = 0;
  float lo = 0, step = 1;  // value = lo + step·u16
  std::vector<std::uint16_t> v;
};
inline Quads make_quads(const SolidTexture& t) {
  Quads q;
  q.source = &t;
  const int n = t.size, m = n - 1;
  q.shift = __builtin_ctz(unsigned(n));
  float lo = t.v[0], hi = t.v[0];
  for (float x : t.v) lo = std::min(lo, x), hi = std::max(hi, x);
  q.lo = lo;
  q.step = hi > lo ? (hi - lo) / 65535.0f : 1.0f;
  const float inv = 1.0f / q.step;
  q.v.resize(std::size_t(n) * n * n * 8);
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        std::uint16_t* d = &q.v[((std::size_t(z) * n + y) * n + x) * 8];
        const auto at = [&](int xx, int yy, int zz) {
          const float u = (t.v[(std::size_t(zz & m) * n + (yy & m)) * n + (xx & m)] - lo) * inv;
          return std::uint16_t(std::min(65535.0f, std::max(0.0f, u + 0.5f)));
        };
        for (int s = 0; s < 2; ++s)
          d[4 * s] = at(x, y, z + s), d[4 * s + 1] = at(x + 1, y, z + s), d[4 * s + 2] = at(x, y + 1, z + s),
          d[4 * s + 3] = at(x + 1, y + 1, z + s);
      }
  return q;
}

// Whether the lookups of q at zc (all four octaves) stay within 2^27 texels
// of the origin, where the fast lookups' 32-bit floors are exact: their
// precondition. NaN is out of range.
inline bool in_range(const Quads& t, const glm::vec3& q, const ZoomCycle& zc) {
  constexpr float kLim = 134217728.0f / 8.0f;
  const float scale = zc.rate * float(1 << t.shift);
  return std::fabs(q.x * scale) < kLim && std::fabs(q.y * scale) < kLim && std::fabs(q.z * scale) < kLim;
}

// dynamic() on the quad layout, given in_range(t, q, zc): the same value up
// to the 16-bit steps and float rounding (Σα = 1 puts lo back). One SSE2
// lane per octave throughout: each octave's 8 corners are one load,
// converted and transposed so that the 7 lerps run on all four octaves at
// once. (solid_sample_avx2.inc: the same on 8 lanes.)
[[gnu::always_inline]] inline float dynamic_unchecked(const Quads& t, const glm::vec3& q, const ZoomCycle& zc) {
#if defined(__SSE2__)
  const int n = 1 << t.shift, m = n - 1;
  const float scale = zc.rate * float(n);
  const __m128 s4 = _mm_mul_ps(_mm_set1_ps(scale), _mm_set_ps(8.0f, 4.0f, 2.0f, 1.0f));
  const __m128 half = _mm_set1_ps(0.5f);
  const auto floor4 = [](__m128 a, __m128i& i) {
    i = _mm_cvttps_epi32(a);
    i = _mm_add_epi32(i, _mm_castps_si128(_mm_cmplt_ps(a, _mm_cvtepi32_ps(i))));
    return _mm_sub_ps(a, _mm_cvtepi32_ps(i));
  };
  __m128i ix, iy, iz;
  const __m128 ax = floor4(_mm_sub_ps(_mm_mul_ps(_mm_set1_ps(q.x), s4), half), ix);
  const __m128 ay = floor4(_mm_sub_ps(_mm_mul_ps(_mm_set1_ps(q.y), s4), half), iy);
  const __m128 az = floor4(_mm_sub_ps(_mm_mul_ps(_mm_set1_ps(q.z), s4), half), iz);
  const __m128i mask = _mm_set1_epi32(m);
  // Index ·8 (eight u16 a texel) of (x, y, z0).
  const __m128i base = _mm_add_epi32(_mm_and_si128(ix, mask),
                                     _mm_sll_epi32(_mm_and_si128(iy, mask), _mm_cvtsi32_si128(t.shift)));
  const __m128i z0 = _mm_sll_epi32(_mm_and_si128(iz, mask), _mm_cvtsi32_si128(2 * t.shift));
  alignas(16) int b0[4];
  _mm_store_si128(reinterpret_cast<__m128i*>(b0), _mm_slli_epi32(_mm_add_epi32(base, z0), 3));
  const std::uint16_t* v = t.v.data();
  const __m128i zero = _mm_setzero_si128();
  // Octave o's quads of slices z0 and z1 in one register, then as floats.
  __m128 lo[4], hi[4];
  for (int o = 0; o < 4; ++o) {
    const __m128i raw = _mm_loadu_si128(reinterpret_cast<const __m128i*>(v + b0[o]));
    lo[o] = _mm_cvtepi32_ps(_mm_unpacklo_epi16(raw, zero));
    hi[o] = _mm_cvtepi32_ps(_mm_unpackhi_epi16(raw, zero));
  }
  // Lanes = octaves: row c of the transposes holds corner c of every octave.
  _MM_TRANSPOSE4_PS(lo[0], lo[1], lo[2], lo[3]);
  _MM_TRANSPOSE4_PS(hi[0], hi[1], hi[2], hi[3]);
  const auto lerp = [](__m128 a, __m128 b, __m128 w) { return _mm_add_ps(a, _mm_mul_ps(w, _mm_sub_ps(b, a))); };
  const __m128 y0 = lerp(lerp(lo[0], lo[1], ax), lerp(lo[2], lo[3], ax), ay);
  const __m128 y1 = lerp(lerp(hi[0], hi[1], ax), lerp(hi[2], hi[3], ax), ay);
  const __m128 r = _mm_mul_ps(lerp(y0, y1, az), _mm_loadu_ps(zc.alpha));
  const __m128 h = _mm_add_ps(r, _mm_movehl_ps(r, r));
  const __m128 acc = _mm_add_ss(h, _mm_shuffle_ps(h, h, 1));
  return t.lo + t.step * _mm_cvtss_f32(acc);
#else
  return dynamic(*t.source, q, zc);
#endif
}

// dynamic() on the quad layout, any q: the reference beyond the range.
[[gnu::always_inline]] inline float dynamic(const Quads& t, const glm::vec3& q, const ZoomCycle& zc) {
  return in_range(t, q, zc) ? dynamic_unchecked(t, q, zc) : dynamic(*t.source, q, zc);
}

// The fixed mapping's cycle (k = 0, s = 0): weights 0, ½, ⅓, ⅙.
inline ZoomCycle fixed_cycle() { return zoom_cycle(1.0f); }

}  // namespace dcurves::scene::detail
