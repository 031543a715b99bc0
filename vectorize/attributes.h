// SPDX-License-Identifier: GPL-3.0-or-later
// Colour and blur attributes of a curve read off a bitmap (thesis ch. 3
// §3.2 and §3.3): samples at uniform arc length on both sides along the
// curve's normal, outliers rejected in CIE L*a*b* over a neighbourhood of
// samples, and the remaining samples reduced to stops by Douglas–Peucker.
#pragma once

#include <dcurves/export.h>

#include <dcurves/format/document.h>
#include <dcurves/raster/render.h>
#include <dcurves/vectorize/vectorize.h>

#include <cstdint>
#include <functional>
#include <vector>

namespace dcurves::vectorize_detail {

struct AttributeSource {
  const Image* photo = nullptr;
  double to_photo_x = 1, to_photo_y = 1;  // photo px per canvas px
  // Best scale (σ, canvas px) near a canvas point; the sampling offset and
  // the blur attribute come from it.
  std::function<double(const Vec2&)> sigma_at;
  // Optional obstacle map over the photo's pixels: the id of the curve whose
  // edge covers the pixel, −1 for none. Sample rays stop halfway to another
  // curve's edge (thin structures, §3.3: "color cannot be measured
  // accurately" closer than 3σ).
  const std::int32_t* owner = nullptr;
  std::int32_t self = -1;
};

// Rewrites c.left, c.right and (when with_blur) c.blur from the bitmap.
// blur_of maps a best scale to the curve's blur σ. c must have geometry.
DCURVES_TEST_API void sample_attributes(Curve& c, const AttributeSource& src, const SampleOptions& o,
                       bool with_blur, const std::function<double(double)>& blur_of);

// Douglas–Peucker on samples (x_k, v_k) with a distance d(k, i, j): the
// deviation of sample k from the segment between kept samples i and j.
// Returns the kept indices (first and last always kept), in order.
DCURVES_TEST_API std::vector<std::size_t> douglas_peucker(
    std::size_t n, double tolerance,
    const std::function<double(std::size_t k, std::size_t i, std::size_t j)>& deviation);

}  // namespace dcurves::vectorize_detail
