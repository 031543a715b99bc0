// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: bytes -> read_strokes. When a stroke file reads, its
// coverage of a small image must be sorted, without repeats and inside the
// image; its written form must read back as the same set and be a fixed
// point: write(read(write(s))) == write(s).
#include <dcurves/format/strokes.h>
#include <dcurves/format/svg.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

namespace {

using namespace dcurves;

[[noreturn]] void fail(const char* what, const std::string& text) {
  std::fprintf(stderr, "%s\n%s\n", what, text.c_str());
  std::abort();
}

bool same(const StrokeSet& a, const StrokeSet& b) {
  if (a.width != b.width || a.height != b.height || a.groups.size() != b.groups.size() ||
      a.strokes.size() != b.strokes.size())
    return false;
  for (std::size_t g = 0; g < a.groups.size(); ++g)
    if (a.groups[g].kind != b.groups[g].kind || a.groups[g].color != b.groups[g].color ||
        a.groups[g].value != b.groups[g].value)
      return false;
  for (std::size_t k = 0; k < a.strokes.size(); ++k) {
    const Stroke &s = a.strokes[k], &t = b.strokes[k];
    if (s.kind != t.kind || s.group != t.group || s.width != t.width || s.filled != t.filled ||
        s.polylines != t.polylines || s.fill_polygons != t.fill_polygons)
      return false;
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  StrokeReadOptions opt;
  opt.max_strokes = 1000;
  opt.max_points = 200000;
  auto set = read_strokes(std::string_view(reinterpret_cast<const char*>(data), size), opt);
  if (!set) return 0;

  // A small image of about the canvas's aspect ratio.
  const double scale = 48 / std::max(set->width, set->height);
  const int w = std::max(1, int(std::lround(set->width * scale)));
  const int h = std::max(1, int(std::lround(set->height * scale)));
  auto cov = cover_strokes(*set, w, h);
  if (!cov && cov.error().code != ErrorCode::Argument) fail("cover_strokes failed", cov.error().to_string());
  if (cov) {
    if (cov->pixels.size() != set->groups.size()) fail("coverage: one list per group expected", "");
    for (const auto& g : cov->pixels) {
      for (std::size_t i = 1; i < g.size(); ++i)
        if (!(g[i - 1] < g[i])) fail("coverage: not sorted or repeated", "");
      if (!g.empty() && g.back() >= std::uint32_t(w) * std::uint32_t(h)) fail("coverage: outside the image", "");
    }
  }

  const std::string w1 = write_strokes(*set);
  auto again = read_strokes(w1, opt);
  if (!again) fail(("written strokes do not read back: " + again.error().to_string()).c_str(), w1);
  if (!same(*set, *again)) fail("written strokes read back different:", w1);
  if (write_strokes(*again) != w1) fail("write/read/write is not stable:", w1);
  return 0;
}
