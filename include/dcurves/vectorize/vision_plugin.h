// SPDX-License-Identifier: GPL-3.0-or-later
// The vision plugin's library entry (dcurves-vision.so, see
// include/dcurves/core/plugin.h): vectorize() for callers that must not link
// OpenCV themselves (the C API). C++ types cross it: the plugin is built with
// the library, and its ABI tag is checked when it is loaded.
#pragma once

#include <dcurves/vectorize/vectorize.h>

#include <optional>

extern "C" {
using DcurvesVisionVectorizeFn = void (*)(const dcurves::Image& image,
                                          const dcurves::VectorizeOptions& options,
                                          std::optional<dcurves::Result<dcurves::Document>>& out);
}
