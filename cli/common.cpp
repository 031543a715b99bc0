// SPDX-License-Identifier: GPL-3.0-or-later
// What every command shares (error reports, the progress line, the embedded
// preview); compiled into the dcurves executable and the vision plugin.
#include "commands.h"

#include <dcurves/image/image_io.h>
#include <dcurves/raster/render.h>

#include <algorithm>
#include <cstdio>
#include <unistd.h>

namespace dcurves::cli {

int report(const char* command, const Error& e) {
  std::fprintf(stderr, "dcurves %s: %s\n", command, e.to_string().c_str());
  return 1;
}

Progress::Progress(std::string label, bool enabled)
    : label_(std::move(label)), enabled_(enabled && ::isatty(STDERR_FILENO)) {}

Progress::~Progress() { done(); }

void Progress::update(double fraction) {
  if (!enabled_) return;
  int pct = static_cast<int>(fraction * 100 + 0.5);
  if (pct < 0) pct = 0;
  if (pct > 100) pct = 100;
  if (pct == last_) return;
  last_ = pct;
  const int width = 30;
  int fill = pct * width / 100;
  std::fprintf(stderr, "\r%s [%.*s%*s] %3d%%", label_.c_str(), fill,
               "##############################", width - fill, "", pct);
  std::fflush(stderr);
}

void Progress::done() {
  if (!enabled_ || last_ < 0) return;
  std::fprintf(stderr, "\r%*s\r", static_cast<int>(label_.size()) + 40, "");
  std::fflush(stderr);
  last_ = -1;
}

Result<Preview> make_preview(const Document& doc, int size, RenderOptions ro) {
  const double longest = std::max(doc.canvas.width, doc.canvas.height);
  ro.width = ro.height = 0;
  ro.viewport.reset();
  ro.scale = std::min(1.0, size / longest);
  auto img = render(doc, ro);
  if (!img) return img.error();
  // zlib level 6: previews are small and kept in the file.
  auto png = encode_png(*img, 8, 6);
  if (!png) return png.error();
  return Preview{"image/png", std::move(*png)};
}

}  // namespace dcurves::cli
