// SPDX-License-Identifier: GPL-3.0-or-later
// The multigrid solver (raster/multigrid.h) on the system of grid.h: its
// error against the exact sparse solve, robustness of the convergence rate,
// warm start, degenerate grids.
#include "test_raster_util.h"
#include "testing.h"

#include "constraints.h"
#include "direct.h"
#include "grid.h"
#include "multigrid.h"
#include "pipeline.h"

#include <dcurves/format/io.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <optional>

using namespace dcurves;
using namespace dcurves::rtest;
using raster::Grid;
using raster::Multigrid;

namespace {

double max_diff(const Grid& a, const Grid& b) {
  double m = 0;
  for (int c = 0; c < a.channels; ++c)
    for (std::size_t p = 0; p < a.size(); ++p) m = std::max(m, double(std::fabs(a.u[c][p] - b.u[c][p])));
  return m;
}

// Multigrid at each tolerance against the direct solve of the same grid.
void expect_within_tolerance(const Document& doc, int width, const std::string& name) {
  Multigrid mg;
  raster::rasterize_canvas(doc, width, mg.fine());
  const Grid input = mg.fine();
  Grid exact = input;
  ASSERT_TRUE(raster::solve_direct(exact).ok());
  for (double tol : {0.5 / 255, 0.1 / 255}) {
    mg.fine() = input;
    mg.build(true);
    const raster::SolveReport rep = mg.solve(tol, true, false);
    const double m = max_diff(mg.fine(), exact);
    EXPECT_TRUE(rep.converged) << name;
    EXPECT_LE(rep.error_estimate, tol) << name;
    EXPECT_LE(m, tol) << name << " at tolerance " << tol * 255 << "/255: max error " << m * 255
                      << "/255, estimate " << rep.error_estimate * 255 << "/255";
    std::printf("%s at %d px, tolerance %.2f/255: %d steps, max |mg - direct| = %.4f/255 (estimate %.4f)\n",
                name.c_str(), width, tol * 255, rep.cycles, m * 255, rep.error_estimate * 255);
  }
}

Document synthetic() {
  return doc_of(256, 192, {circle({90, 90}, 50, Rgb(0.1, 0.2, 0.8), Rgb(0.9, 0.1, 0.1)),
                           line({10, 180}, {250, 20}, Rgb(0.9), Rgb(0.1)),
                           circle({200, 140}, 30, Rgb(0, 1, 0), Rgb(1, 1, 0))});
}

// Near-vertical curves `gap` px apart (at `width` px) with alternating
// colours: free channels of gap - 2·3 px (offset 3) between colour sources,
// or none at all where the sources would collide.
Document thin_channels(double gap, int width) {
  std::vector<Curve> cs;
  for (int k = 0; 8 + k * gap < width - 8; ++k) {
    const double x = 8 + k * gap;
    const Rgb a(0.1 + 0.8 * (k % 2), 0.5, 0.9 - 0.8 * (k % 3 == 0));
    cs.push_back(line({x, -5}, {x + 3, width * 0.6 + 5}, a, Rgb(0.5, 0.1 * (k % 5), 0.3)));
  }
  return doc_of(width, width * 0.6, std::move(cs));
}

std::optional<Document> peer(const char* name) {
  auto dir = dcurves::testing::peer_samples_dir();
  if (dir.empty()) return std::nullopt;
  auto doc = load_document((dir / name).string());
  EXPECT_TRUE(doc.ok()) << doc.error().to_string();
  if (!doc.ok()) return std::nullopt;
  return *doc;
}

raster::SolveReport cold_solve(const Document& doc, int width) {
  Multigrid mg;
  raster::rasterize_canvas(doc, width, mg.fine());
  mg.build(true);
  return mg.solve(0.5 / 255, true, false);
}

// Converged with a mean contraction below 0.5, and a step count within
// `spread` of the smallest size's.
void expect_robust(const std::vector<raster::SolveReport>& reps, const std::vector<int>& widths,
                   const std::string& name, int spread) {
  for (std::size_t k = 0; k < reps.size(); ++k) {
    EXPECT_TRUE(reps[k].converged) << name << " at " << widths[k];
    EXPECT_LT(reps[k].rho, 0.5) << name << " at " << widths[k];
    EXPECT_LE(std::abs(reps[k].cycles - reps[0].cycles), spread) << name << " at " << widths[k];
    std::printf("%s at %d px: %d steps, rho %.3f, estimate %.3f/255\n", name.c_str(), widths[k], reps[k].cycles,
                reps[k].rho, reps[k].error_estimate * 255);
  }
}

}  // namespace

TEST(RasterSolver, WithinToleranceOfDirectOnSynthetic) {
  expect_within_tolerance(synthetic(), 256, "synthetic");
  expect_within_tolerance(thin_channels(4, 256), 256, "thin channels");
}

TEST(RasterSolver, WithinToleranceOfDirectOnPeerFiles) {
  if (dcurves::testing::peer_samples_dir().empty())
    GTEST_SKIP() << "peer samples (../shared/peer-samples/orzan2008) absent";
  for (const char* name : {"zephyr.xml", "lady_bug.xml", "poivron.xml", "face.xml", "fish.xml"}) {
    auto doc = peer(name);
    ASSERT_TRUE(doc);
    expect_within_tolerance(*doc, std::string(name) == "fish.xml" ? 512 : 256, name);
  }
}

// The solve at `tol` against the same solver run to 10⁻⁴/255 (beyond the
// direct solve's reach), on the grid `mg` holds; the error is below tol
// less the reference's own.
void expect_within_reference(Multigrid& mg, double tol, const std::string& what) {
  const Grid input = mg.fine();
  mg.build(true);
  mg.solve(1e-4 / 255, true, false, 400);
  const Grid ref = mg.fine();
  mg.fine() = input;
  mg.build(true);
  const raster::SolveReport rep = mg.solve(tol, true, false);
  const double m = max_diff(mg.fine(), ref);
  std::printf("%s: %d steps, max |mg - reference| = %.4f/255 (estimate %.4f, tolerance %.4f)\n", what.c_str(),
              rep.cycles, m * 255, rep.error_estimate * 255, tol * 255);
  EXPECT_TRUE(rep.converged) << what;
  EXPECT_LE(rep.error_estimate, tol) << what;
  EXPECT_LE(m, tol - 1e-4 / 255) << what;
}

// Every peer file at 256 to 2048 px, colour at the default tolerance and
// at 0.1/255 (the stopping rule of multigrid.h is a bound there too).
TEST(RasterSolver, WithinToleranceOnPeerFilesAtEverySize) {
  if (dcurves::testing::peer_samples_dir().empty())
    GTEST_SKIP() << "peer samples (../shared/peer-samples/orzan2008) absent";
  for (const char* name : {"zephyr.xml", "lady_bug.xml", "poivron.xml", "face.xml", "fish.xml"}) {
    auto doc = peer(name);
    ASSERT_TRUE(doc);
    for (int w : {256, 512, 1024, 2048}) {
      Multigrid mg;
      raster::rasterize_canvas(*doc, w, mg.fine());
      expect_within_reference(mg, 0.5 / 255, std::string(name) + " at " + std::to_string(w) + " px");
      if (w <= 512) {
        raster::rasterize_canvas(*doc, w, mg.fine());
        expect_within_reference(mg, 0.1 / 255, std::string(name) + " at " + std::to_string(w) + " px");
      }
    }
  }
}

// The blur map's system (rasterize()'s second grid: sigmas fixed on the
// curves, Laplace between) at the renderer's blur tolerance, in output px.
TEST(RasterSolver, BlurMapWithinToleranceOnPeerFiles) {
  if (dcurves::testing::peer_samples_dir().empty())
    GTEST_SKIP() << "peer samples (../shared/peer-samples/orzan2008) absent";
  int with_blur = 0;
  for (const char* name : {"zephyr.xml", "lady_bug.xml", "poivron.xml", "face.xml", "fish.xml"}) {
    auto doc = peer(name);
    ASSERT_TRUE(doc);
    for (int w : {256, 512, 1024, 2048}) {
      raster::Frame fr;
      fr.sx = fr.sy = w / doc->canvas.width;
      const int h = std::max(1, int(std::lround(w * doc->canvas.height / doc->canvas.width)));
      Multigrid colour, blur;
      colour.fine().resize(w, h, 3);
      blur.fine().resize(w, h, 1);
      raster::RasterScratch sc;
      const raster::RasterResult rr = raster::rasterize(*doc, fr, 3, colour.fine(), &blur.fine(), fr.sx, sc);
      if (rr.max_sigma < raster::kBlurMin) continue;
      ++with_blur;
      // kBlurTolerance is in output px; the comparison helper counts /255.
      expect_within_reference(blur, raster::kBlurTolerance,
                              std::string(name) + " blur map at " + std::to_string(w) + " px");
    }
  }
  EXPECT_GT(with_blur, 0) << "no peer file has a blur";
}

// The render's colour and blur map solved side by side (4 channels, one
// thread each) give the same bits as the two solves one after the other
// (each channel's solve does not depend on its thread or the thread count).
TEST(RasterSolver, SolveTogetherEqualsSeparateSolves) {
  auto doc = peer("fish.xml");
  if (!doc) GTEST_SKIP() << "peer samples (../shared/peer-samples/orzan2008) absent";
  raster::Frame fr;
  fr.sx = fr.sy = 384 / doc->canvas.width;
  const int h = int(std::lround(384 * doc->canvas.height / doc->canvas.width));
  Multigrid colour, blur;
  colour.fine().resize(384, h, 3);
  blur.fine().resize(384, h, 1);
  raster::RasterScratch sc;
  const raster::RasterResult rr = raster::rasterize(*doc, fr, 3, colour.fine(), &blur.fine(), fr.sx, sc);
  ASSERT_GE(rr.max_sigma, raster::kBlurMin);
  const Grid c0 = colour.fine(), b0 = blur.fine();
  colour.build(true);
  blur.build(true);
  const raster::SolveReport rc = colour.solve(0.5 / 255, true, false);
  const raster::SolveReport rb = blur.solve(raster::kBlurTolerance, true, false);
  const Grid c1 = colour.fine(), b1 = blur.fine();
  colour.fine() = c0;
  blur.fine() = b0;
  colour.build(true);
  blur.build(true);
  raster::SolveReport tc, tb;
  Multigrid::solve_together(colour, {0.5 / 255, true, false}, tc, blur, {raster::kBlurTolerance, true, false}, tb);
  EXPECT_EQ(max_diff(colour.fine(), c1), 0.0);
  EXPECT_EQ(max_diff(blur.fine(), b1), 0.0);
  EXPECT_EQ(tc.cycles, rc.cycles);
  EXPECT_EQ(tb.cycles, rb.cycles);
}

// The two builds of the kernels (baseline and AVX2 + FMA, multigrid.h) on
// the same grid: each within the tolerance of the 10⁻⁴/255 solve, and
// within twice the tolerance of each other.
TEST(RasterSolver, InstructionSetsAgree) {
  if (Multigrid::best_isa() == 0) GTEST_SKIP() << "this CPU (or DCURVES_ISA=0) runs the baseline kernels only";
  auto doc = peer("fish.xml");
  if (!doc) GTEST_SKIP() << "peer samples (../shared/peer-samples/orzan2008) absent";
  Grid out[2];
  for (int isa : {0, 1}) {
    Multigrid mg;
    mg.set_isa(isa);
    ASSERT_EQ(mg.isa(), isa);
    raster::rasterize_canvas(*doc, 512, mg.fine());
    expect_within_reference(mg, 0.5 / 255, "fish.xml at 512 px, instruction set " + std::to_string(isa));
    out[isa] = mg.fine();
  }
  EXPECT_LE(max_diff(out[0], out[1]), 2 * 0.5 / 255);
  EXPECT_GT(max_diff(out[0], out[1]), 0.0) << "the same bits: was the second build used?";
}

// fish.xml (1220 curves): the same step count (±1) at every size.
TEST(RasterSolver, RobustOnFishUpTo2048) {
  auto doc = peer("fish.xml");
  if (!doc) GTEST_SKIP() << "peer samples (../shared/peer-samples/orzan2008) absent";
  const std::vector<int> widths = {512, 1024, 2048};
  std::vector<raster::SolveReport> reps;
  for (int w : widths) reps.push_back(cold_solve(*doc, w));
  expect_robust(reps, widths, "fish.xml", 1);
}

// Curves 3-5 px apart leave no colour source between them (jumps only);
// 8 px leave 2 px channels between sources. The rate grows slowly with the
// size there (ρ 0.34 -> 0.43 from 256 to 1024 px), hence ±2 steps.
TEST(RasterSolver, RobustOnThinChannels) {
  const std::vector<int> widths = {256, 512, 1024};
  for (double gap : {3.0, 4.0, 5.0, 8.0}) {
    std::vector<raster::SolveReport> reps;
    for (int w : widths) reps.push_back(cold_solve(thin_channels(gap, w), w));
    expect_robust(reps, widths, "channels " + std::to_string(int(gap)) + " px apart", 2);
  }
}

// Warm start from the previous solution: the same document needs fewer
// steps than the cold start (full multigrid; measured 1 against 3), one
// curve moved by a quarter pixel no more (3 and 3 since the stopping rule
// on M r: the jumps that moved leave an error as large as the cold start's
// next to the curve; the raster solver issue's warm-start target is open,
// docs/PERFORMANCE.md). Both within the tolerance of the direct solve.
TEST(RasterSolver, WarmStartNeedsFewerSteps) {
  const Document d = synthetic();
  Document moved = synthetic();
  for (Vec2& p : moved.curves[1].points) p.x += 0.25;
  const Document* docs[2] = {&d, &moved};
  for (const Document* next : docs) {
    Multigrid mg;
    raster::rasterize_canvas(d, 512, mg.fine());
    mg.build(true);
    const raster::SolveReport cold = mg.solve(0.5 / 255, true, false);
    const Grid prev = mg.fine();
    raster::rasterize_canvas(*next, 512, mg.fine());
    Grid& g = mg.fine();
    for (int c = 0; c < 3; ++c)
      for (std::size_t p = 0; p < g.size(); ++p)
        if (g.a[p] != 0.f) g.u[c][p] = prev.u[c][p];
    const Grid input = g;
    mg.build(false);
    const raster::SolveReport warm = mg.solve(0.5 / 255, false, false);
    EXPECT_TRUE(warm.converged);
    if (next == &d) EXPECT_LT(warm.cycles, cold.cycles) << "same document";
    else EXPECT_LE(warm.cycles, cold.cycles) << "moved curve";
    Grid exact = input;
    ASSERT_TRUE(raster::solve_direct(exact).ok());
    EXPECT_LE(max_diff(mg.fine(), exact), 0.5 / 255);
    std::printf("%s: cold %d steps, warm %d steps\n", next == &d ? "same document" : "moved curve", cold.cycles,
                warm.cycles);
  }
}

// No fixed pixel at all (pure Neumann): finite, the zero-mean solution, as
// the direct solve defines it.
TEST(RasterSolver, AllFreeGridIsDefined) {
  Multigrid mg;
  Grid& g = mg.fine();
  const int W = 37, H = 23;
  g.resize(W, H, 1);
  for (int i = 0; i < H; ++i)
    for (int j = 0; j < W; ++j) {
      const std::size_t p = std::size_t(i) * W + j;
      g.a[p] = 1.f / float(g.neighbours(i, j));
      g.u[0][p] = 0.3f;
      g.b[0][p] = 0.f;
    }
  // A jump of 0.5 across the edge between columns 17 and 18.
  for (int i = 0; i < H; ++i) {
    g.b[0][std::size_t(i) * W + 17] = 0.5f;
    g.b[0][std::size_t(i) * W + 18] = -0.5f;
  }
  const Grid input = g;
  mg.build(true);
  const raster::SolveReport rep = mg.solve(0.1 / 255, true, false);
  EXPECT_TRUE(rep.converged);
  Grid exact = input;
  ASSERT_TRUE(raster::solve_direct(exact).ok());
  double mean = 0;
  for (float v : mg.fine().u[0]) {
    ASSERT_TRUE(std::isfinite(v));
    mean += v;
  }
  EXPECT_NEAR(mean / double(g.size()), 0.0, 1e-5);
  EXPECT_LE(max_diff(mg.fine(), exact), 0.1 / 255);
  EXPECT_NEAR(mg.fine().u[0][18] - mg.fine().u[0][17], 0.5, 1e-3);
}

// 1x1 and 1xN / Nx1 grids solve exactly.
TEST(RasterSolver, TinyGrids) {
  for (auto [W, H] : {std::pair{1, 1}, std::pair{1, 9}, std::pair{9, 1}, std::pair{2, 1}}) {
    Multigrid mg;
    Grid& g = mg.fine();
    g.resize(W, H, 3);
    for (int i = 0; i < H; ++i)
      for (int j = 0; j < W; ++j) {
        const std::size_t p = std::size_t(i) * W + j;
        const int n = g.neighbours(i, j);
        const bool fixed = p == 0;
        g.a[p] = fixed || n == 0 ? 0.f : 1.f / float(n);
        for (int c = 0; c < 3; ++c) {
          g.u[c][p] = fixed ? 0.25f * float(c + 1) : 0.f;
          g.b[c][p] = 0.f;
        }
      }
    // A jump of 0.1 per edge along the line: u_k = u_0 + 0.1 k.
    for (std::size_t p = 0; p + 1 < g.size(); ++p)
      for (int c = 0; c < 3; ++c) {
        g.b[c][p] += 0.1f;
        g.b[c][p + 1] -= 0.1f;
      }
    mg.build(true);
    const raster::SolveReport rep = mg.solve(0.1 / 255, true, false);
    EXPECT_TRUE(rep.converged) << W << "x" << H;
    for (std::size_t p = 0; p < g.size(); ++p)
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(mg.fine().u[c][p], 0.25f * float(c + 1) + 0.1f * float(p), 0.1 / 255)
            << W << "x" << H << " pixel " << p;
  }
}
