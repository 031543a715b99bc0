// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: bytes -> read_orzan2008. The in-place reader (the one
// load_document uses: pugixml parses its own copy of the text) must give
// the same result, error message or document. When a document parses, its
// written form (numbers exact) must read back with the same canvas, the same
// number of curves and the same control points.
#include "readers.h"

#include <dcurves/format/orzan2008.h>
#include <dcurves/format/svg.h>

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
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto doc = read_orzan2008(text, opt);
  auto owned = detail::read_orzan2008_owned(std::string(text), opt);
  if (doc.ok() != owned.ok() ||
      (!doc && doc.error().to_string() != owned.error().to_string()) ||
      (doc && write_svg(*doc) != write_svg(*owned))) {
    std::fprintf(stderr, "in-place reader differs: %s / %s\n", doc ? "ok" : doc.error().to_string().c_str(),
                 owned ? "ok" : owned.error().to_string().c_str());
    std::abort();
  }
  if (!doc) return 0;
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
  if (!(again->canvas == doc->canvas)) {
    std::fprintf(stderr, "canvas changed\n%s\n", written.c_str());
    std::abort();
  }
  for (std::size_t i = 0; i < doc->curves.size(); ++i)
    if (again->curves[i].points != doc->curves[i].points) {
      std::fprintf(stderr, "control points of curve %zu changed\n%s\n", i, written.c_str());
      std::abort();
    }
  return 0;
}
