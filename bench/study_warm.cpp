// SPDX-License-Identifier: GPL-3.0-or-later
// Warm against cold starts of the raster renderer (docs/PERFORMANCE.md):
// a drawing translated by D output px per frame, rendered by a warm-started
// and by a cold Renderer; prints steps per frame (warm/cold), the totals,
// the largest difference between the two and the time per frame.
//   study_warm FILE WIDTH D [FRAMES]      (FRAMES: 10)
#include <dcurves/format/io.h>
#include <dcurves/raster/render.h>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <algorithm>
#include <chrono>
using namespace dcurves;
int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: study_warm FILE WIDTH D [FRAMES]\n");
    return 2;
  }
  auto doc = load_document(argv[1]);
  if (!doc) {
    std::fprintf(stderr, "%s\n", doc.error().to_string().c_str());
    return 1;
  }
  const int width = std::atoi(argv[2]);
  if (width < 1 || width > 16384) {
    std::fprintf(stderr, "study_warm: WIDTH %s is not in 1..16384\n", argv[2]);
    return 2;
  }
  const double d = std::atof(argv[3]);  // output px per frame
  const int frames = argc > 4 ? std::atoi(argv[4]) : 10;
  const double k = width / doc->canvas.width;
  Renderer warm, cold;
  warm.warm_start = true;
  cold.warm_start = false;
  RenderOptions o;
  o.width = width;
  o.blur = false;
  int sw = 0, sc = 0;
  double worst = 0, tw = 0, tc = 0;
  for (int f = 0; f <= frames; ++f) {
    Document x = *doc;
    for (Curve& c : x.curves)
      for (Vec2& p : c.points) p.x += f * d / k;
    auto t0 = std::chrono::steady_clock::now();
    auto a = warm.render(x, o);
    const int s1 = warm.stats().cycles;
    auto t1 = std::chrono::steady_clock::now();
    auto b = cold.render(x, o);
    const int s2 = cold.stats().cycles;
    if (!a || !b) {
      std::fprintf(stderr, "render failed\n");
      return 1;
    }
    auto t2 = std::chrono::steady_clock::now();
    if (f > 0) {
      tw += std::chrono::duration<double>(t1 - t0).count();
      tc += std::chrono::duration<double>(t2 - t1).count();
    }
    double m = 0;
    for (std::size_t q = 0; q < a->rgb.size(); ++q) m = std::max(m, double(std::fabs(a->rgb[q] - b->rgb[q])));
    if (f > 0) {
      sw += s1;
      sc += s2;
      worst = std::max(worst, m);
    }
    std::printf("%d:%d/%d ", f, s1, s2);
  }
  std::printf("\nwarm %d cold %d (%.0f%% fewer), max |warm - cold| %.3f/255; %.1f vs %.1f ms per frame\n", sw, sc, 100.0 * (sc - sw) / sc, worst * 255, tw * 1e3 / frames, tc * 1e3 / frames);
}
