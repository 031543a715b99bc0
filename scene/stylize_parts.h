// SPDX-License-Identifier: GPL-3.0-or-later
// What the shading loop of Stylizer::render (stylize_shade.inc, built twice:
// stylize.cpp for the baseline, stylize_avx2.cpp for AVX2 + FMA) reads.
// Private to dcurves::scene.
#pragma once

#include <dcurves/scene/gbuffer.h>
#include <dcurves/scene/stylize.h>

#include "solid_sample.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

// A second build of the shading loop for AVX2 + FMA, chosen at run time.
#include <dcurves/core/isa.h>

namespace dcurves::scene::detail {

inline float srgb_encode_exact(float c) {
  return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

// sRGB encoding of linear values in [0, 1] by a table of 4097 entries
// (linear interpolation: error < 1e-4 above 0.01, where 8-bit output steps by 4e-3).
struct Encoder {
  std::array<float, 4097> t;
  Encoder() {
    for (int i = 0; i <= 4096; ++i) t[i] = srgb_encode_exact(float(i) / 4096.0f);
  }
  float operator()(float v) const {
    if (!(v > 0.0f)) return 0.0f;
    if (v >= 1.0f) return 1.0f;
    if (v < 0.01f) return srgb_encode_exact(v);
    const float x = v * 4096.0f;
    const int i = int(x);
    return t[i] + (x - float(i)) * (t[i + 1] - t[i]);
  }
};
const Encoder& encoder();

// One object's style, resolved for a frame.
struct Resolved {
  Style style = Style::Watercolor;
  const SolidTexture* tex = nullptr;
  const Quads* quads = nullptr;  // tex in the fast layout
  const Equalizer* eq = nullptr;
  float sigma = 1;    // q = sigma · p (p object space): texture_scale / object radius
  float inv_r = 1;    // 1 / world radius: z is measured in object radii
  // The largest zoom rate 2^−k at which every q of the object (within its
  // bounding box) is in_range() for `quads`: below it the shading skips the
  // per-pixel check.
  float max_rate = 0;
  glm::vec3 lin{0.5f};  // linear base colour
  std::array<const Quads*, 16> tone_tex{};
};

// One frame's shading inputs.
struct ShadeFrame {
  int width;
  const GBuffer& g;
  const std::vector<Resolved>& resolved;
  const StyleOptions& so;
  const Encoder& enc;
  glm::vec3 light;
  bool fixed;          // Mapping::Fixed
  ZoomCycle fixed_c;   // its cycle
  glm::vec3 bg;
  bool paper;                // paper grain on (paper_term has W·H values)
  const float* paper_term;
  std::int32_t* label;       // collage labels (W·H), or null
  float* out;                // RGB, W·H·3
};

// Shades row y of the frame.
using ShadeRow = void (*)(const ShadeFrame&, long y);
void shade_row_baseline(const ShadeFrame&, long y);
#if DCURVES_HAVE_AVX2
void shade_row_avx2(const ShadeFrame&, long y);  // stylize_avx2.cpp
#endif
// The build for this CPU (AVX2 + FMA where cpuid has them, unless
// DCURVES_ISA=0, as the raster renderer's kernels).
ShadeRow shade_rows();

}  // namespace dcurves::scene::detail
