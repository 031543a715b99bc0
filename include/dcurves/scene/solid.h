// SPDX-License-Identifier: GPL-3.0-or-later
// Solid textures and the object-space infinite zoom (thesis Part III ch. 5
// §2.1–2.2): dynamic solid textures.
//
// A solid texture is one periodic cube of N³ texels: texture coordinate q
// (in periods) reads texel (q·N − ½) with trilinear filtering and wrap-
// around, so texel centres sit at (t + ½)/N.
//
// The dynamic texture (§2.2) at object-space point p seen at camera depth z:
//   k = ⌊log₂ z⌋,  s = log₂ z − k ∈ [0, 1),
//   D(p, z) = Σᵢ₌₁..₄ αᵢ(s) · T(2^(i−1) · σ·p / 2^k),
//   α₁ = s/2, α₂ = ½ − s/6, α₃ = ⅓ − s/6, α₄ = ⅙ − s/6   (Σ αᵢ = 1),
// σ the global texture scale (periods per object-space unit at z = 1).
// When z doubles, k grows by one and octave i + 1 of the new cycle is octave
// i of the old one (αᵢ(1) = αᵢ₊₁(0)): D is continuous in z, and the texture
// seen on screen keeps a period between P and 2P pixels at any depth
// (quasi-constant texel size). The fixed mapping (Mapping::Fixed, standard
// solid texturing for comparisons) is D with k = 0 and s = 0 at every depth.
#pragma once

#include <dcurves/core/result.h>
#include <dcurves/export.h>

#include <glm/vec3.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace dcurves::scene {

struct SolidTexture {
  int size = 0;          // N; texel (x, y, z) at v[(z·N + y)·N + x]
  std::vector<float> v;
  // Trilinear, periodic; q in periods.
  DCURVES_API float sample(const glm::vec3& q) const;
};

// Periodic 3D gradient noise (Perlin's improved noise: quintic fade,
// gradients from a hash of the lattice point mod the period) summed over
// `octaves` octaves of cells `cell`/2^o texels and amplitude gain^o,
// standardised (mean 0, standard deviation 1). Argument error unless size
// is a power of two in [4, 512], cell divides size, cell >> (octaves − 1) >= 1.
DCURVES_API Result<SolidTexture> solid_noise(int size, int cell, int octaves, double gain, std::uint64_t seed);

// Threshold structures (§3.2, after Durand et al. 2001): values in [0, 1],
// ink where the value exceeds the tone. Hatching: `lines` parallel planes
// per period, value 1 − 2·(distance to the nearest plane)·lines, planes
// normal to (1, 1, 0)/√2 ... and a second family normal to (1, −1, 0)/√2
// at half the strength (cross-hatching in the darks). Stipple: `dots`³
// jittered points per period (one per cell, from the seed), value
// 1 − (distance to the nearest point)/(cell size).
DCURVES_API SolidTexture solid_hatching(int size, int lines);
DCURVES_API SolidTexture solid_stipple(int size, int dots, std::uint64_t seed);
// A solid checkerboard of `checks`³ cubes per period, values 0 and 1 (the
// thesis' figure texture, Fig. 5.2).
DCURVES_API SolidTexture solid_checker(int size, int checks);

// A volume from a stack of N square N×N grey or colour images (their Rec.
// 709 luma of the sRGB values), a frame pattern such as "vol/%03d.png" read
// in order (slice z = frame z). Errors: those of the frame reader; Invalid
// if the slices are not square, not N of them, or N > 512.
DCURVES_API Result<SolidTexture> read_solid_texture(const std::string& pattern);

// The texture's values rescaled to mean 0 and standard deviation 1 (in
// place; a constant texture becomes 0).
DCURVES_API void standardize(SolidTexture& t);

// The zoom cycle at camera depth z > 0 (§2.2). k is the exponent of z's
// float (exact); s = log₂ m of its mantissa m = 1 + t ∈ [1, 2) by
// s = t + t(t − 1)·q(t), q a degree-4 least-squares fit (|error| < 3.3e-6,
// increasing), so s(0) = 0 and s(1) = 1 exactly: D is continuous across
// cycles (no libm call or division: it runs per pixel).
// z not positive and finite, or subnormal: the cycle of z = 1.
struct ZoomCycle {
  int k = 0;           // ⌊log₂ z⌋
  float s = 0;         // log₂ z − k
  float alpha[4] = {}; // α₁..α₄(s)
  float rate = 1;      // 2^−k
};
inline ZoomCycle zoom_cycle(float z) {
  ZoomCycle c;
  const std::uint32_t bits = std::bit_cast<std::uint32_t>(z);
  const int e = int((bits >> 23) & 0xffu);
  if ((bits >> 31) == 0 && e > 0 && e < 255) {
    c.k = e - 127;
    const float t = std::bit_cast<float>((bits & 0x007fffffu) | 0x3f800000u) - 1.0f;
    const float q = -0.44250168f + t * (0.27516645f + t * (-0.18057648f + t * (0.09425584f + t * -0.02512557f)));
    c.s = std::min(t + t * (t - 1.0f) * q, 0.99999994f);
    // 2^−k as a float's bits (k within ±126: every normal z).
    c.rate = std::bit_cast<float>(std::uint32_t(127 - c.k) << 23);
    if (c.k > 126) c.rate = std::ldexp(1.0f, -c.k);  // 2^−127 is subnormal
  }
  c.alpha[0] = c.s / 2.0f;
  c.alpha[1] = 0.5f - c.s / 6.0f;
  c.alpha[2] = 1.0f / 3.0f - c.s / 6.0f;
  c.alpha[3] = 1.0f / 6.0f - c.s / 6.0f;
  return c;
}

enum class Mapping {
  InfiniteZoom,  // the dynamic solid texture (§2.2)
  Fixed,         // standard solid texturing: the same 4 octaves, k = 0, s = 0
};

// D(p, z) as above for q = σ·p (already scaled).
DCURVES_API float dynamic_sample(const SolidTexture& t, const glm::vec3& q, float z,
                                 Mapping mapping = Mapping::InfiniteZoom);

// The histogram equalisation of a texture's dynamic values (blending 4
// octaves narrows the distribution, §4): a monotone table F with F(D) ~
// uniform on [0, 1], measured on `samples` random points and depths; used by
// the binary style so that a tone t inks a fraction 1 − t of the surface.
struct Equalizer {
  float lo = 0, hi = 1;
  std::vector<float> cdf;  // cdf[b]: fraction of samples below lo + (hi−lo)·b/(n−1)
  DCURVES_API float operator()(float d) const;
};
DCURVES_API Equalizer equalizer(const SolidTexture& t, Mapping mapping, int samples = 1 << 16,
                                std::uint64_t seed = 7);

}  // namespace dcurves::scene
