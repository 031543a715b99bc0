// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: bytes -> read_svg. When a document parses, its written
// form (numbers exact) must read back as the same document, read(write(d)) ==
// d, and be a fixed point: write(read(write(d))) == write(d).
#include <dcurves/format/svg.h>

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
  const std::string w1 = write_svg(*doc, wopt);
  auto again = read_svg(w1, opt);
  if (!again) {
    std::fprintf(stderr, "written document does not read back: %s\n%s\n",
                 again.error().to_string().c_str(), w1.c_str());
    std::abort();
  }
  if (!(*again == *doc)) {
    std::fprintf(stderr, "written document reads back different:\n%s\n", w1.c_str());
    std::abort();
  }
  const std::string w2 = write_svg(*again, wopt);
  if (w1 != w2) {
    std::fprintf(stderr, "write/read/write is not stable:\n%s\n---\n%s\n", w1.c_str(), w2.c_str());
    std::abort();
  }
  return 0;
}
