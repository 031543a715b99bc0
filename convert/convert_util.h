// SPDX-License-Identifier: GPL-3.0-or-later
// Private helpers shared by the abstraction filters (convert/).
#pragma once

#include <dcurves/structure/thread_scope.h>

#include <dcurves/core/result.h>

#include <opencv2/core/utility.hpp>

#include <chrono>
#include <cmath>
#include <string>
#include <vector>

namespace dcurves::convert_detail {

using Clock = std::chrono::steady_clock;
inline double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

using ThreadScope = CvThreadScope;  // include/dcurves/structure/thread_scope.h

// A local-control map: empty, or W·H finite values in [0,1].
inline Status check_mask(const std::vector<float>& mask, int w, int h, const char* who) {
  if (mask.empty()) return Ok{};
  if (mask.size() != std::size_t(w) * h)
    return make_error(ErrorCode::Argument, std::string(who) + ": the mask has " +
                                               std::to_string(mask.size()) + " values, not W·H = " +
                                               std::to_string(std::size_t(w) * h));
  for (float m : mask)
    if (!(m >= 0.f && m <= 1.f))
      return make_error(ErrorCode::Argument, std::string(who) + ": mask values must be in [0,1]");
  return Ok{};
}

}  // namespace dcurves::convert_detail
