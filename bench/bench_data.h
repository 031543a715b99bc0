// SPDX-License-Identifier: GPL-3.0-or-later
// Where the benchmarks find the opencv-doc example data: $DCURVES_DATA/opencv,
// default ~/.cache/dcurves/opencv (fetched by scripts/setup).
#pragma once

#include <cstdlib>
#include <filesystem>

namespace dcurves::bench {

inline std::filesystem::path data_dir() {
  if (const char* d = std::getenv("DCURVES_DATA")) return std::filesystem::path(d) / "opencv";
  const char* home = std::getenv("HOME");
  return std::filesystem::path(home ? home : ".") / ".cache" / "dcurves" / "opencv";
}

}  // namespace dcurves::bench
