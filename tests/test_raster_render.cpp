// SPDX-License-Identifier: GPL-3.0-or-later
// Raster renderer: geometry of the output grid, the discrete system, and the
// exactness checks of the issue (thesis ch. 3 §2.2).
#include "test_raster_util.h"
#include "testing.h"

#include "constraints.h"
#include "grid.h"

#include <dcurves/format/io.h>
#include <dcurves/raster/render.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace dcurves;
using namespace dcurves::rtest;

namespace {
const Rgb kRed(0.9, 0.1, 0.1), kBlue(0.1, 0.2, 0.8);

RenderOptions sharp() {
  RenderOptions o;
  o.blur = false;
  return o;
}
}  // namespace

// A vertical curve at x = 100 on a 200 px canvas: the step lies between
// columns 99 and 100 (at 2x: between 199 and 200). Left of a downward curve
// is +x.
TEST(RasterGeometry, VerticalEdgeSitsOnThePixelEdge) {
  Document d = doc_of(200, 100, {line({100, -10}, {100, 110}, kRed, kBlue)});
  for (int k : {1, 2}) {
    RenderOptions o = sharp();
    o.scale = k;
    auto img = render(d, o);
    ASSERT_TRUE(img.ok()) << img.error().to_string();
    ASSERT_EQ(img->width, 200 * k);
    for (int i : {0, 50 * k, 100 * k - 1}) {
      const float* a = img->pixel(i, 100 * k - 1);
      const float* b = img->pixel(i, 100 * k);
      EXPECT_NEAR(a[0], kBlue.r, 1e-3) << "k=" << k << " row " << i;
      EXPECT_NEAR(b[0], kRed.r, 1e-3) << "k=" << k << " row " << i;
    }
  }
}

// A closed circle: beyond d + 3 px from the curve the render equals the two
// colours within 1/255.
TEST(RasterExact, CircleInsideAndOutside) {
  const Vec2 c(128, 128);
  const double R = 60;
  Document d = doc_of(256, 256, {circle(c, R, kBlue, kRed)});
  auto img = render(d, sharp());
  ASSERT_TRUE(img.ok()) << img.error().to_string();
  double worst = 0;
  for (int i = 0; i < 256; ++i)
    for (int j = 0; j < 256; ++j) {
      const double r = std::hypot(j + 0.5 - c.x, i + 0.5 - c.y);
      if (std::fabs(r - R) < 3 + 3) continue;
      const Rgb want = r < R ? kRed : kBlue;
      for (int ch = 0; ch < 3; ++ch)
        worst = std::max(worst, std::fabs(img->pixel(i, j)[ch] - want[ch]));
    }
  EXPECT_LE(worst, 1.0 / 255) << "max error " << worst * 255 << "/255";
}

// Two concentric circles, one grey each on both sides: between the colour
// sources the solution is a + (b - a) ln(r/r1)/ln(r2/r1).
TEST(RasterExact, ConcentricCirclesAreLogarithmic) {
  const Vec2 c(256, 256);
  const double R1 = 40, R2 = 240, dd = 3;
  const double a = 0.2, b = 0.8;
  Document d = doc_of(512, 512, {circle(c, R1, Rgb(a), Rgb(a)), circle(c, R2, Rgb(b), Rgb(b))});
  auto img = render(d, sharp());
  ASSERT_TRUE(img.ok()) << img.error().to_string();
  const double r1 = R1 + dd, r2 = R2 - dd;
  double worst = 0;
  for (int i = 0; i < 512; ++i)
    for (int j = 0; j < 512; ++j) {
      const double r = std::hypot(j + 0.5 - c.x, i + 0.5 - c.y);
      if (r < r1 + 1 || r > r2 - 1) continue;
      const double want = a + (b - a) * std::log(r / r1) / std::log(r2 / r1);
      worst = std::max(worst, std::fabs(img->pixel(i, j)[1] - want));
    }
  EXPECT_LE(worst, 2.5 / 255) << "max error " << worst * 255 << "/255";
  std::printf("concentric circles: max error %.3f/255\n", worst * 255);
}

// Stencil test: two parallel curves 2 px apart get no colour source between
// them, only the jumps.
TEST(RasterConstraints, ThinShapeHasNoSourcesInside) {
  Document d = doc_of(64, 64, {line({30, -5}, {30, 70}, kRed, kBlue), line({32, 70}, {32, -5}, kRed, kBlue)});
  raster::Grid g;
  g.resize(64, 64, 3);
  raster::RasterScratch sc;
  raster::Frame fr;
  auto rr = raster::rasterize(d, fr, 3, g, nullptr, 1, sc);
  EXPECT_GT(rr.sources, 0u);
  for (int i = 0; i < 64; ++i)
    for (int j = 28; j <= 34; ++j) EXPECT_NE(g.a[i * 64 + j], 0.f) << "source at " << i << "," << j;
  // Outside, each curve keeps its own source at distance 3.
  int left = 0, right = 0;
  for (int i = 5; i < 59; ++i) {
    left += g.a[i * 64 + 27] == 0.f;
    right += g.a[i * 64 + 35] == 0.f;
  }
  EXPECT_GT(left, 40);
  EXPECT_GT(right, 40);
  // The strip renders with the colour driven by the jumps alone.
  auto img = render(d, sharp());
  ASSERT_TRUE(img.ok());
  EXPECT_NEAR(img->pixel(32, 30)[0], kRed.r, 1.5 / 255);  // inside: left of curve 1 = red
  EXPECT_NEAR(img->pixel(32, 20)[2], kBlue.b, 1.5 / 255);
}

// An empty document is defined: black (pixel (0,0) fixed to 0).
TEST(RasterSystem, EmptyDocumentIsBlack) {
  Document d = doc_of(40, 30, {});
  for (Solver s : {Solver::Multigrid, Solver::Direct}) {
    RenderOptions o = sharp();
    o.solver = s;
    auto img = render(d, o);
    ASSERT_TRUE(img.ok()) << img.error().to_string();
    EXPECT_EQ(img->width, 40);
    EXPECT_EQ(img->height, 30);
    for (float v : img->rgb) EXPECT_EQ(v, 0.f);
  }
}

// Multigrid against the exact sparse solve of the same system.
TEST(RasterSolver, MultigridMatchesDirectOnSynthetic) {
  Document d = doc_of(256, 192, {circle({90, 90}, 50, kBlue, kRed), line({10, 180}, {250, 20}, Rgb(0.9), Rgb(0.1)),
                                 circle({200, 140}, 30, Rgb(0, 1, 0), Rgb(1, 1, 0))});
  RenderOptions o = sharp();
  auto mg = render(d, o);
  o.solver = Solver::Direct;
  auto ex = render(d, o);
  ASSERT_TRUE(mg.ok() && ex.ok());
  const double m = max_diff(*mg, *ex);
  EXPECT_LE(m, 0.5 / 255) << "diff image: " << write_diff(*mg, *ex, dcurves::testing::temp_dir(), "syn", 100);
  std::printf("synthetic: max |multigrid - direct| = %.4f/255\n", m * 255);
}

TEST(RasterSolver, MultigridMatchesDirectOnPeerFiles) {
  auto dir = dcurves::testing::peer_samples_dir();
  if (dir.empty()) GTEST_SKIP() << "peer samples (../shared/peer-samples/orzan2008) absent";
  for (const char* name : {"zephyr.xml", "lady_bug.xml", "poivron.xml", "face.xml", "fish.xml"}) {
    auto doc = load_document((dir / name).string());
    ASSERT_TRUE(doc.ok()) << doc.error().to_string();
    RenderOptions o = sharp();
    o.width = std::string(name) == "fish.xml" ? 384 : 256;
    auto mg = render(*doc, o);
    o.solver = Solver::Direct;
    auto ex = render(*doc, o);
    ASSERT_TRUE(mg.ok() && ex.ok());
    const double m = max_diff(*mg, *ex);
    EXPECT_LE(m, 0.5 / 255) << name << " diff image: "
                            << write_diff(*mg, *ex, dcurves::testing::temp_dir(), name, 100);
    std::printf("%s at %d px: max |multigrid - direct| = %.4f/255\n", name, o.width, m * 255);
  }
}

// Warm start: a second render of the same document converges at once.
TEST(RasterSolver, RendererWarmStarts) {
  Document d = doc_of(128, 128, {circle({64, 64}, 40, kBlue, kRed)});
  Renderer r;
  RenderOptions o = sharp();
  auto a = r.render(d, o);
  ASSERT_TRUE(a.ok());
  const int cold = r.stats().cycles;
  auto b = r.render(d, o);
  ASSERT_TRUE(b.ok());
  EXPECT_LE(r.stats().cycles, cold);
  EXPECT_LE(max_diff(*a, *b), 0.5 / 255);
}

// Rasterization runs over curves in parallel: the image and the stencil
// counts must not depend on the thread count (overlapping curves, shared
// pixels, shared jump edges).
TEST(RasterConstraints, DeterministicAcrossThreadCounts) {
  std::vector<Curve> cs;
  for (int k = 0; k < 60; ++k) {
    const double a = 0.105 * k;
    cs.push_back(line({128 + 20 * std::cos(a), 96 + 20 * std::sin(a)},
                      {128 + 120 * std::cos(a + 0.4), 96 + 90 * std::sin(a + 0.4)},
                      Rgb(0.01 * k, 0.5, 1 - 0.01 * k), Rgb(0.3, 0.004 * k, 0.7), 0.5 + 0.03 * k));
    cs.push_back(circle({40 + 3.0 * k, 30 + 2.0 * k}, 5 + k % 7, Rgb(0.2, 0.9, 0.1), Rgb(0.8, 0.3, 0.5)));
  }
  Document d = doc_of(256, 192, cs);
  for (bool blur : {false, true}) {
    RenderOptions o;
    o.blur = blur;
    o.width = 512;
    Renderer r;
    r.warm_start = false;
    o.threads = 1;
    auto ref = r.render(d, o);
    ASSERT_TRUE(ref.ok());
    const RenderStats s1 = r.stats();
    EXPECT_GT(s1.dropped, 0u);
    for (int t : {2, 3, 4}) {
      o.threads = t;
      auto img = r.render(d, o);
      ASSERT_TRUE(img.ok());
      EXPECT_EQ(r.stats().sources, s1.sources) << t << " threads";
      EXPECT_EQ(r.stats().dropped, s1.dropped) << t << " threads";
      EXPECT_EQ(r.stats().cycles, s1.cycles) << t << " threads";
      EXPECT_TRUE(img->rgb == ref->rgb) << t << " threads, blur " << blur << ": max diff "
                                        << max_diff(*img, *ref) * 255 << "/255";
    }
  }
}

// An offset that leaves no colour source (0: every source lands on a curve
// pixel; 1000 on a small image: every one lands outside) rendered black with
// success; it is an Argument error now, naming the offset.
TEST(RasterOptions, OffsetThatLeavesNoSourceIsAnError) {
  Document d = doc_of(64, 48, {circle({30, 24}, 15, kBlue, kRed), line({50, -5}, {50, 53}, kRed, kBlue)});
  for (Solver solver : {Solver::Multigrid, Solver::Direct})
    for (double offset : {0.0, 1000.0, 200.0}) {
      RenderOptions o = sharp();
      o.solver = solver;
      o.offset = offset;
      auto img = render(d, o);
      ASSERT_FALSE(img.ok()) << "offset " << offset;
      EXPECT_EQ(img.error().code, ErrorCode::Argument);
      EXPECT_NE(img.error().message.find("offset of " + std::to_string(int(offset)) +
                                         " px leaves no colour source"),
                std::string::npos)
          << img.error().message;
    }
  // The whole-canvas solve behind a viewport is checked too.
  RenderOptions o = sharp();
  o.offset = 0;
  o.viewport = Viewport{10, 10, 20, 20};
  EXPECT_FALSE(render(d, o).ok());
  // Offsets that keep sources render; a document without curves on the
  // image is black, as before (no source is expected).
  for (double offset : {1.0, 3.0, 20.0}) {
    o = sharp();
    o.offset = offset;
    Renderer r;
    auto img = r.render(d, o);
    ASSERT_TRUE(img.ok()) << offset << ": " << img.error().to_string();
    EXPECT_GT(r.stats().sources, 0u);
  }
  o = sharp();
  o.offset = 0;
  EXPECT_TRUE(render(doc_of(40, 30, {}), o).ok());
  EXPECT_TRUE(render(doc_of(40, 30, {line({100, 100}, {200, 100}, kRed, kBlue)}), o).ok());
}

TEST(RasterOptions, RejectsBadValues) {
  Document d = doc_of(10, 10, {});
  RenderOptions o;
  o.tolerance = 0;
  EXPECT_FALSE(render(d, o).ok());
  o = {};
  o.width = -3;
  EXPECT_FALSE(render(d, o).ok());
  o = {};
  o.viewport = Viewport{0, 0, 0, 5};
  EXPECT_FALSE(render(d, o).ok());
  o = {};
  o.width = 70000;
  EXPECT_FALSE(render(d, o).ok());
}
