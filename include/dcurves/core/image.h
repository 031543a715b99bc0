// SPDX-License-Identifier: GPL-3.0-or-later
// The in-memory image shared by the renderers, the photo analysers and the
// codecs: row-major, top row first, 3 floats per pixel, sRGB-encoded (the
// values a viewer shows), not clamped (EXR keeps any overshoot; 8/16-bit
// writers clamp to [0,1]).
#pragma once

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

}  // namespace dcurves
