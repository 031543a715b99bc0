// SPDX-License-Identifier: GPL-3.0-or-later
// Private: sets OpenCV's thread count for a scope (n > 0), then restores it
// (the `threads` option of the structure and abstraction filters).
#pragma once

#include <opencv2/core/utility.hpp>

namespace dcurves::structure_detail {

class ThreadScope {
 public:
  explicit ThreadScope(int n) : old_(cv::getNumThreads()), set_(n > 0) {
    if (set_) cv::setNumThreads(n);
  }
  ~ThreadScope() {
    if (set_) cv::setNumThreads(old_);
  }
  ThreadScope(const ThreadScope&) = delete;
  ThreadScope& operator=(const ThreadScope&) = delete;

 private:
  int old_;
  bool set_;
};

}  // namespace dcurves::structure_detail
