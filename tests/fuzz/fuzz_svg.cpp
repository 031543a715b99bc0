// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: bytes -> read_svg. When a document parses, its written
// form must read back and be a fixed point: write(read(write(d))) == write(d).
// Documents whose canvas does not survive rounding to the written precision
// (e.g. a width that writes as "0") are outside the invariant and skipped.
#include <dcurves/format/svg.h>

#include "number.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace dcurves;
  SvgReadOptions opt;
  opt.limits.max_file_bytes = 1 << 20;
  opt.limits.max_curves = 10000;
  opt.limits.max_segments_per_curve = 100000;
  auto doc = read_svg(std::string_view(reinterpret_cast<const char*>(data), size), opt);
  if (!doc) return 0;
  const SvgWriteOptions wopt;
  Document rounded = *doc;
  for (double* side : {&rounded.canvas.width, &rounded.canvas.height})
    *side = detail::parse_number_full(detail::format_number(*side, wopt.coord_precision)).value_or(0);
  if (!validate(rounded, opt.limits)) return 0;
  const std::string w1 = write_svg(*doc, wopt);
  auto again = read_svg(w1, opt);
  if (!again) {
    std::fprintf(stderr, "written document does not read back: %s\n%s\n",
                 again.error().to_string().c_str(), w1.c_str());
    std::abort();
  }
  const std::string w2 = write_svg(*again, wopt);
  if (w1 != w2) {
    std::fprintf(stderr, "write/read/write is not stable:\n%s\n---\n%s\n", w1.c_str(), w2.c_str());
    std::abort();
  }
  return 0;
}
