// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: bytes -> set_svg_preview (the in-place preview refresh
// of `dcurves render --update-preview`). When it succeeds: setting the same
// preview again changes nothing (idempotent), and a document our reader
// accepted before still reads, with the same curves and the new preview.
#include <dcurves/format/svg.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace dcurves;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const Preview preview{"image/png", {0x89, 'P', 'N', 'G', 13, 10, 26, 10}};
  auto out = set_svg_preview(text, preview);
  if (!out) return 0;
  auto again = set_svg_preview(*out, preview);
  if (!again || *again != *out) {
    std::fprintf(stderr, "setting the same preview twice differs\n%s\n---\n%s\n", out->c_str(),
                 again ? again->c_str() : again.error().to_string().c_str());
    std::abort();
  }
  SvgReadOptions opt;
  opt.limits.max_curves = 10000;
  opt.limits.max_segments_per_curve = 100000;
  auto before = read_svg(text, opt);
  if (!before) return 0;
  auto after = read_svg(*out, opt);
  if (!after || !after->preview || after->preview->data != preview.data) {
    std::fprintf(stderr, "the refreshed document does not read back with its preview: %s\n%s\n",
                 after ? "preview missing or different" : after.error().to_string().c_str(), out->c_str());
    std::abort();
  }
  if (after->curves != before->curves || after->canvas != before->canvas) {
    std::fprintf(stderr, "the refresh changed the curves or the canvas\n%s\n", out->c_str());
    std::abort();
  }
  return 0;
}
