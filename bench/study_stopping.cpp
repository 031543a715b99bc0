// SPDX-License-Identifier: GPL-3.0-or-later
// The raster solver's stopping rule, studied (raster/multigrid.h,
// docs/PERFORMANCE.md): for each peer file and width, the true max error
// after each CG step (against the same solver run to 10⁻⁵/255) beside what
// the solver sees: δ_k = max |α_k p_k|, ζ_k = max |M r_k| and the smallest
// Ritz value θ_k of the preconditioned operator (from the CG coefficients).
//   study_stopping [width ...]          (default 256 512 1024 2048)
//   study_stopping --steps [width ...]  CG steps of a cold solve to 0.5/255
//                                       per file and width (default 256 .. 4096)
//   study_stopping --map FILE WIDTH K OUT.png
//                                       where the error is after K steps: a PNG
//                                       of max over channels |error| (white at
//                                       its maximum, fixed pixels blue) and the
//                                       worst pixels with their distance to a
//                                       fixed one
// Env: DCURVES_PEER_SAMPLES (the orzan2008 folder).
#include <dcurves/format/io.h>
#include <dcurves/image/image_io.h>

#include "constraints.h"
#include "grid.h"
#include "multigrid.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

using namespace dcurves;
using raster::Grid;
using raster::Multigrid;

namespace {

std::filesystem::path peer_dir() {
  if (const char* e = std::getenv("DCURVES_PEER_SAMPLES")) return e;
  return std::filesystem::path(DCURVES_SOURCE_DIR).parent_path() / "shared" / "peer-samples" / "orzan2008";
}

double max_diff(const Grid& a, const Grid& b, int c) {
  double m = 0;
  for (std::size_t p = 0; p < a.size(); ++p) m = std::max(m, double(std::fabs(a.u[c][p] - b.u[c][p])));
  return m;
}

}  // namespace

// The grid of `doc` at `w` px and its 10⁻⁵/255 solve; mg is left built on
// the input, ready for a solve from it.
struct Problem {
  Grid input, ref;
};
Problem reference(Multigrid& mg, const Document& doc, int w) {
  raster::rasterize_canvas(doc, w, mg.fine());
  Problem p{mg.fine(), {}};
  mg.build(true);
  mg.solve(1e-5 / 255, true, false, 400);
  p.ref = mg.fine();
  mg.fine() = p.input;
  mg.build(true);
  return p;
}

// --map: the error after k steps of a cold solve, against a 10⁻⁵/255 one.
int error_map(const char* file, int w, int k, const char* out) {
  auto doc = load_document(file);
  if (!doc) {
    std::fprintf(stderr, "%s: %s\n", file, doc.error().to_string().c_str());
    return 1;
  }
  if (w < 1 || w > 16384 || k < 1) {
    std::fprintf(stderr, "study_stopping: width 1..16384 and K >= 1\n");
    return 2;
  }
  Multigrid mg;
  const auto [input, ref] = reference(mg, *doc, w);
  mg.study_steps = k;
  mg.solve(1e-9, true, false, 20);
  const Grid& g = mg.fine();
  const int W = g.W, H = g.H;
  std::vector<double> e(std::size_t(W) * H, 0.0);
  for (std::size_t p = 0; p < e.size(); ++p)
    for (int c = 0; c < 3; ++c) e[p] = std::max(e[p], double(std::fabs(g.u[c][p] - ref.u[c][p])));
  const double emax = std::max(1e-30, *std::max_element(e.begin(), e.end()));
  // Distance (Chebyshev, in pixels, capped) from each pixel to a fixed one.
  auto fixed = [&](int x, int y) { return input.a[std::size_t(y) * W + x] == 0.f; };
  Image img;
  img.width = W, img.height = H;
  img.rgb.assign(std::size_t(W) * H * 3, 0.f);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      float* px = img.pixel(y, x);
      if (fixed(x, y)) px[2] = 0.6f;
      else px[0] = px[1] = px[2] = float(std::min(1.0, e[std::size_t(y) * W + x] / emax));
    }
  if (Status st = write_image(img, out); !st) {
    std::fprintf(stderr, "%s\n", st.error().to_string().c_str());
    return 1;
  }
  std::vector<std::size_t> order(e.size());
  for (std::size_t p = 0; p < e.size(); ++p) order[p] = p;
  const std::size_t top = std::min<std::size_t>(12, e.size());
  std::partial_sort(order.begin(), order.begin() + std::ptrdiff_t(top), order.end(),
                    [&](std::size_t a, std::size_t b) { return e[a] > e[b]; });
  std::printf("x y error/255 distance-to-fixed\n");
  for (std::size_t i = 0; i < top; ++i) {
    const int x = int(order[i] % W), y = int(order[i] / W);
    int d = 0;
    for (; d < 64; ++d) {
      bool hit = false;
      for (int yy = std::max(0, y - d); yy <= std::min(H - 1, y + d) && !hit; ++yy)
        for (int xx = std::max(0, x - d); xx <= std::min(W - 1, x + d) && !hit; ++xx) hit = fixed(xx, yy);
      if (hit) break;
    }
    std::printf("%d %d %.4f %d\n", x, y, e[order[i]] * 255, d);
  }
  return 0;
}

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "--map") {
    if (argc != 6) {
      std::fprintf(stderr, "usage: study_stopping --map FILE WIDTH K OUT.png\n");
      return 2;
    }
    return error_map(argv[2], std::atoi(argv[3]), std::atoi(argv[4]), argv[5]);
  }
  std::vector<int> widths;
  const bool steps = argc > 1 && std::string(argv[1]) == "--steps";
  for (int i = steps ? 2 : 1; i < argc; ++i) widths.push_back(std::atoi(argv[i]));
  for (int w : widths)
    if (w < 1 || w > 16384) {
      std::fprintf(stderr, "study_stopping: width %d is not in 1..16384\n", w);
      return 2;
    }
  if (widths.empty()) widths = steps ? std::vector<int>{256, 512, 1024, 2048, 4096} : std::vector<int>{256, 512, 1024, 2048};
  if (steps) {
    std::printf("file");
    for (int w : widths) std::printf(" %d", w);
    std::printf("\n");
    for (const char* name : {"zephyr.xml", "lady_bug.xml", "poivron.xml", "face.xml", "fish.xml"}) {
      auto doc = load_document((peer_dir() / name).string());
      if (!doc) {
        std::fprintf(stderr, "%s: %s\n", name, doc.error().to_string().c_str());
        return 1;
      }
      std::printf("%s", name);
      for (int w : widths) {
        Multigrid mg;
        raster::rasterize_canvas(*doc, w, mg.fine());
        mg.build(true);
        std::printf(" %d", mg.solve(0.5 / 255, true, false).cycles);
        std::fflush(stdout);
      }
      std::printf("\n");
    }
    return 0;
  }
  std::printf("file width ch step true/255 delta/255 zeta/255 theta corrected/255\n");
  for (const char* name : {"zephyr.xml", "lady_bug.xml", "poivron.xml", "face.xml", "fish.xml"}) {
    auto doc = load_document((peer_dir() / name).string());
    if (!doc) {
      std::fprintf(stderr, "%s: %s\n", name, doc.error().to_string().c_str());
      return 1;
    }
    for (int w : widths) {
      Multigrid mg;
      const auto [input, ref] = reference(mg, *doc, w);
      // Step counts 1..10: the same deterministic solve stopped after k steps.
      mg.tracing = true;
      mg.solve(1e-9, true, false, 10);
      const Multigrid::Trace tr[3] = {mg.trace[0], mg.trace[1], mg.trace[2]};
      mg.tracing = false;
      for (int k = 1; k <= 10; ++k) {
        // After k steps and the exit's correction x += z_k.
        mg.fine() = input;
        mg.build(true);
        mg.study_steps = k;
        mg.solve(1e-9, true, false, 20);
        mg.study_steps = 0;
        double corrected[3];
        for (int c = 0; c < 3; ++c) corrected[c] = max_diff(mg.fine(), ref, c);
        mg.fine() = input;
        mg.build(true);
        mg.solve(1e-9, true, false, k);
        for (int c = 0; c < 3; ++c) {
          const Multigrid::Trace& t = tr[c];
          if (int(t.delta.size()) < k) continue;
          // Lanczos tridiagonal of steps 1..k: T_jj = 1/α_j + β_{j-1}/α_{j-1},
          // T_j,j+1 = √β_j / α_j (α_j = trace alpha[j-1], β_j = beta[j]).
          std::vector<double> d(k), e(k, 0.0);
          for (int j = 0; j < k; ++j) {
            d[j] = 1.0 / t.alpha[j] + (j > 0 ? t.beta[j] / t.alpha[j - 1] : 0.0);
            if (j + 1 < k) e[j] = std::sqrt(t.beta[j + 1]) / t.alpha[j];
          }
          // Smallest eigenvalue by bisection on the Sturm count.
          double lo = 0, hi = 0;
          for (int j = 0; j < k; ++j) hi = std::max(hi, d[j] + 2 * std::fabs(e[j]) + (j ? std::fabs(e[j - 1]) : 0));
          for (int it = 0; it < 100; ++it) {
            const double x = 0.5 * (lo + hi);
            int neg = 0;
            double q = 1;
            for (int j = 0; j < k; ++j) {
              q = d[j] - x - (j ? e[j - 1] * e[j - 1] / q : 0.0);
              if (q == 0) q = 1e-300;
              neg += q < 0;
            }
            (neg >= 1 ? hi : lo) = x;
          }
          const double zeta = int(t.zmax.size()) > k ? t.zmax[k] : NAN;
          std::printf("%s %d %d %d %.4f %.4f %.4f %.4f %.4f\n", name, w, c, k, max_diff(mg.fine(), ref, c) * 255,
                      t.delta[k - 1] * 255, zeta * 255, lo, corrected[c] * 255);
        }
      }
      std::fflush(stdout);
    }
  }
  return 0;
}
