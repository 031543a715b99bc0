// SPDX-License-Identifier: GPL-3.0-or-later
// Sets OpenCV's thread count for a scope (n > 0), then restores it
// (the `threads` option of the structure and abstraction filters).
// Header-only; public because the abstraction filters (convert/) use it too.
#pragma once

#include <opencv2/core/utility.hpp>

namespace dcurves {

class CvThreadScope {
 public:
  explicit CvThreadScope(int n) : old_(cv::getNumThreads()), set_(n > 0) {
    if (set_) cv::setNumThreads(n);
  }
  ~CvThreadScope() {
    if (set_) cv::setNumThreads(old_);
  }
  CvThreadScope(const CvThreadScope&) = delete;
  CvThreadScope& operator=(const CvThreadScope&) = delete;

 private:
  int old_;
  bool set_;
};

}  // namespace dcurves
