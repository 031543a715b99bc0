// SPDX-License-Identifier: GPL-3.0-or-later
// The in-memory image shared by the renderers, the photo analysers and the
// codecs: row-major, top row first, 3 floats per pixel, sRGB-encoded (the
// values a viewer shows), not clamped (EXR keeps any overshoot; 8/16-bit
// writers clamp to [0,1]).
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

namespace dcurves {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<float> rgb;
  float* pixel(int i, int j) { return rgb.data() + 3 * (static_cast<std::size_t>(i) * width + j); }
  const float* pixel(int i, int j) const {
    return rgb.data() + 3 * (static_cast<std::size_t>(i) * width + j);
  }
};

// The sRGB transfer functions (IEC 61966-2-1), odd-symmetric.
inline float srgb_to_linear(float v) {
  const float a = std::fabs(v);
  const float l = a <= 0.04045f ? a / 12.92f : std::pow((a + 0.055f) / 1.055f, 2.4f);
  return std::copysign(l, v);
}
inline float linear_to_srgb(float v) {
  const float a = std::fabs(v);
  const float e = a <= 0.0031308f ? a * 12.92f : 1.055f * std::pow(a, 1.0f / 2.4f) - 0.055f;
  return std::copysign(e, v);
}

}  // namespace dcurves
