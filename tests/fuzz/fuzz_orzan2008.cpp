// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: bytes -> read_orzan2008. When a document parses, its
// written form must read back with the same number of curves. Documents whose
// canvas does not survive the writer's 6 decimals (a width that writes as
// "0") are outside the invariant and skipped.
#include <dcurves/format/orzan2008.h>

#include "number.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace dcurves;
  Orzan2008ReadOptions opt;
  opt.limits.max_file_bytes = 1 << 20;
  opt.limits.max_curves = 10000;
  opt.limits.max_segments_per_curve = 100000;
  auto doc = read_orzan2008(std::string_view(reinterpret_cast<const char*>(data), size), opt);
  if (!doc) return 0;
  for (double side : {doc->canvas.width, doc->canvas.height})
    if (!(detail::parse_number_full(detail::format_number(side, 6)).value_or(0) > 0)) return 0;
  const std::string written = write_orzan2008(*doc);
  auto again = read_orzan2008(written, opt);
  if (!again) {
    std::fprintf(stderr, "written document does not read back: %s\n%s\n",
                 again.error().to_string().c_str(), written.c_str());
    std::abort();
  }
  if (again->curves.size() != doc->curves.size()) {
    std::fprintf(stderr, "curve count changed: %zu -> %zu\n", doc->curves.size(),
                 again->curves.size());
    std::abort();
  }
  return 0;
}
