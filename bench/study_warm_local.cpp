// SPDX-License-Identifier: GPL-3.0-or-later
// What a local correction would buy a warm start (docs/PERFORMANCE.md,
// "Issue targets (raster solver)"): the drawing moved by D output px; the
// previous solution put into the new grid's free pixels, its max error
// against a 10⁻⁵/255 solve of the new grid, then red-black Gauss–Seidel
// sweeps restricted to the band within RADIUS px of the pixels whose
// constraint changed (fixed-ness, Dirichlet value or right-hand side), and
// the CG steps the solver then needs to 0.5/255; cold (full multigrid) and
// plain warm beside them.
//   study_warm_local FILE WIDTH D [RADIUS]      (RADIUS: 4)
#include <dcurves/format/io.h>

#include "constraints.h"
#include "grid.h"
#include "multigrid.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

using namespace dcurves;
using raster::Grid;
using raster::Multigrid;

namespace {

double max_error(const Grid& g, const Grid& ref) {
  double m = 0;
  for (int c = 0; c < 3; ++c)
    for (std::size_t p = 0; p < g.size(); ++p) m = std::max(m, double(std::fabs(g.u[c][p] - ref.u[c][p])));
  return m * 255;
}

// One red-black sweep of Σ_q (u_q − u_p) = b_p (grid.h) on the masked free pixels.
void sweep(Grid& g, const std::vector<char>& mask) {
  const int W = g.W, H = g.H;
  for (int colour = 0; colour < 2; ++colour)
    for (int c = 0; c < 3; ++c)
      for (int i = 0; i < H; ++i)
        for (int j = (i + colour) & 1; j < W; j += 2) {
          const std::size_t p = std::size_t(i) * W + j;
          if (g.a[p] == 0 || !mask[p]) continue;
          float s = 0;
          if (i > 0) s += g.u[c][p - W];
          if (i < H - 1) s += g.u[c][p + W];
          if (j > 0) s += g.u[c][p - 1];
          if (j < W - 1) s += g.u[c][p + 1];
          g.u[c][p] = g.a[p] * (s - g.b[c][p]);
        }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: study_warm_local FILE WIDTH D [RADIUS]\n");
    return 2;
  }
  auto doc = load_document(argv[1]);
  if (!doc) {
    std::fprintf(stderr, "%s\n", doc.error().to_string().c_str());
    return 1;
  }
  const int w = std::atoi(argv[2]);
  const double d = std::atof(argv[3]);
  const int radius = argc > 4 ? std::atoi(argv[4]) : 4;
  if (w < 1 || w > 16384 || radius < 0 || radius > 256) {
    std::fprintf(stderr, "study_warm_local: WIDTH in 1..16384, RADIUS in 0..256\n");
    return 2;
  }
  const double k = w / doc->canvas.width;
  Document moved = *doc;
  for (Curve& c : moved.curves)
    for (Vec2& p : c.points) p.x += d / k;
  Multigrid m0, m1;
  raster::rasterize_canvas(*doc, w, m0.fine());
  m0.build(true);
  m0.solve(1e-5 / 255, true, false, 400);
  raster::rasterize_canvas(moved, w, m1.fine());
  const Grid input = m1.fine();
  m1.build(true);
  m1.solve(1e-5 / 255, true, false, 400);
  const Grid &prev = m0.fine(), &ref = m1.fine();
  // The warm start, and the pixels whose constraint changed.
  Grid start = input;
  std::vector<char> changed(start.size(), 0), band(start.size(), 0);
  std::size_t n_changed = 0;
  for (std::size_t p = 0; p < start.size(); ++p) {
    bool c = (input.a[p] == 0) != (prev.a[p] == 0);
    for (int ch = 0; ch < 3; ++ch) c |= input.a[p] == 0 ? input.u[ch][p] != prev.u[ch][p] : input.b[ch][p] != prev.b[ch][p];
    changed[p] = c;
    n_changed += c;
    if (input.a[p] != 0)
      for (int ch = 0; ch < 3; ++ch) start.u[ch][p] = prev.u[ch][p];
  }
  const int W = start.W, H = start.H;
  for (int i = 0; i < H; ++i)
    for (int j = 0; j < W; ++j)
      if (changed[std::size_t(i) * W + j])
        for (int y = std::max(0, i - radius); y <= std::min(H - 1, i + radius); ++y)
          for (int x = std::max(0, j - radius); x <= std::min(W - 1, j + radius); ++x) band[std::size_t(y) * W + x] = 1;
  std::size_t n_band = 0;
  for (char c : band) n_band += c;
  std::printf("%s %d px, moved %g px: %zu px changed, band %zu px (%.1f%%); warm start error %.3f/255\n", argv[1], w, d,
              n_changed, n_band, 100.0 * double(n_band) / double(start.size()), max_error(start, ref));
  for (int s = 1; s <= 32; s *= 2) {
    Multigrid m;
    m.fine() = start;
    for (int t = 0; t < s; ++t) sweep(m.fine(), band);
    const double e = max_error(m.fine(), ref);
    m.build(false);
    const auto rep = m.solve(0.5 / 255, false, false);
    std::printf("  %2d band sweeps: error %.3f/255, then %d CG steps (error %.3f/255)\n", s, e, rep.cycles,
                max_error(m.fine(), ref));
  }
  Multigrid warm, cold;
  warm.fine() = start;
  warm.build(false);
  cold.fine() = input;
  cold.build(true);
  std::printf("plain warm start: %d steps; cold (full multigrid): %d steps\n",
              warm.solve(0.5 / 255, false, false).cycles, cold.solve(0.5 / 255, true, false).cycles);
}
