// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: bytes -> the path-data parser. Every success must be
// well formed: each piece has 3n+1 points (n >= 1), a closed piece ends on
// its first point.
#include "svg_path.h"

#include <cstdint>
#include <cstdlib>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace dcurves::detail;
  auto r = parse_path_data(std::string_view(reinterpret_cast<const char*>(data), size), Affine{},
                           100000);
  if (!r) return 0;
  for (const PathPiece& p : *r) {
    if (p.points.size() < 4 || (p.points.size() - 1) % 3 != 0) std::abort();
    if (p.closed && p.points.front() != p.points.back()) std::abort();
  }
  return 0;
}
