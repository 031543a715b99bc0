// SPDX-License-Identifier: GPL-3.0-or-later
// Private to convert/motion.cpp and its tests: a curve's displacement samples
// (include/dcurves/convert/motion.h describes the sampling).
#pragma once

#include <dcurves/export.h>
#include <dcurves/format/document.h>

#include <cstddef>
#include <vector>

namespace dcurves::motion_detail {

struct MotionSample {
  double pos = 0;  // arc-length fraction of `at`'s curve, increasing
  Vec2 d{0, 0};    // p_to − p_at, canvas px
};

// The displacement of curve `at` towards `to` (null or without segments:
// one sample, d = 0) at at most max(2, max_samples) samples, 16 per segment
// where that fits.
DCURVES_TEST_API std::vector<MotionSample> curve_motion(const Curve& at, const Curve* to, std::size_t max_samples);

}  // namespace dcurves::motion_detail
