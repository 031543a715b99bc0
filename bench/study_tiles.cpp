// SPDX-License-Identifier: GPL-3.0-or-later
// Tiled against untiled renders (docs/SCALE.md): renders FILE at WIDTH px
// whole and as COLSxROWS tiles sharing one plan, and prints the largest
// difference (/255, any channel), the pixels beyond the tolerance, the plan's
// coarse size and the times (whole, plan, tiles).
//   study_tiles FILE WIDTH [COLS ROWS] [--no-blur]
#include <dcurves/format/io.h>
#include <dcurves/raster/render.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>

using namespace dcurves;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: study_tiles FILE WIDTH [COLS ROWS] [--no-blur]\n");
    return 2;
  }
  auto doc = load_document(argv[1]);
  if (!doc) {
    std::fprintf(stderr, "%s\n", doc.error().to_string().c_str());
    return 1;
  }
  RenderOptions o;
  o.width = std::atoi(argv[2]);
  int cols = 2, rows = 2;
  for (int i = 3; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--no-blur")) o.blur = false;
    else if (i + 1 < argc) cols = std::atoi(argv[i]), rows = std::atoi(argv[++i]);
  }
  const auto t0 = Clock::now();
  auto full = render(*doc, o);
  if (!full) {
    std::fprintf(stderr, "%s\n", full.error().to_string().c_str());
    return 1;
  }
  const auto t1 = Clock::now();
  auto plan = make_plan(*doc, o);
  if (!plan) {
    std::fprintf(stderr, "%s\n", plan.error().to_string().c_str());
    return 1;
  }
  const int cw = plan->coarse_width, ch = plan->coarse_height;
  const std::size_t bytes = plan_bytes(*plan).size();
  o.plan = std::make_shared<const RenderPlan>(std::move(*plan));
  const auto t2 = Clock::now();
  double worst = 0;
  std::size_t over = 0;
  Renderer r;
  for (int row = 0; row < rows; ++row)
    for (int col = 0; col < cols; ++col) {
      o.tile = Tile{col, row, cols, rows};
      auto t = r.render(*doc, o);
      if (!t) {
        std::fprintf(stderr, "%s\n", t.error().to_string().c_str());
        return 1;
      }
      const TileRect q = *tile_rect(*o.tile, full->width, full->height);
      for (int y = 0; y < t->height; ++y)
        for (int x = 0; x < t->width; ++x) {
          double m = 0;
          for (int c = 0; c < 3; ++c)
            m = std::max(m, std::fabs(double(t->rgb[(std::size_t(y) * t->width + x) * 3 + c]) -
                                      full->rgb[(std::size_t(y + q.y0) * full->width + x + q.x0) * 3 + c]));
          worst = std::max(worst, m);
          over += m > o.tolerance;
        }
    }
  const auto t3 = Clock::now();
  const auto s = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
  std::printf("%s %dx%d blur %d, %dx%d tiles, plan %dx%d (%zu bytes): max %.3f/255, %zu px over %.2f/255; "
              "whole %.2f s, plan %.2f s, tiles %.2f s\n",
              argv[1], full->width, full->height, int(o.blur), cols, rows, cw, ch, bytes, worst * 255, over,
              o.tolerance * 255, s(t0, t1), s(t1, t2), s(t2, t3));
  return 0;
}
