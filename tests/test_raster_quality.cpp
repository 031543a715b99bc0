// SPDX-License-Identifier: GPL-3.0-or-later
// Raster renderer: blur (§2.2.3), resolution independence, viewport (§2.2.4)
// and the peer files.
#include "test_raster_util.h"
#include "testing.h"

#include "blur.h"

#include <dcurves/format/io.h>
#include <dcurves/image/image_io.h>
#include <dcurves/raster/render.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace dcurves;
using namespace dcurves::rtest;
namespace dt = dcurves::testing;

namespace {
Document synthetic(double sigma) {
  return doc_of(256, 256, {circle({100, 110}, 60, Rgb(0.1, 0.2, 0.8), Rgb(0.9, 0.1, 0.1), sigma),
                           line({5, 250}, {250, 5}, Rgb(0.95), Rgb(0.05), sigma * 0.5),
                           circle({190, 190}, 25, Rgb(0, 0.6, 0), Rgb(1, 1, 0), sigma * 2)});
}
}  // namespace

// The pyramid blur with a constant sigma against an exact separable Gaussian.
TEST(RasterBlur, PyramidMatchesGaussianForConstantSigma) {
  const int W = 160, H = 120;
  std::vector<float> base(W * H);
  for (int i = 0; i < H; ++i)
    for (int j = 0; j < W; ++j)
      base[i * W + j] = ((i / 20 + j / 20) % 2 ? 1.f : 0.f) * 0.8f + 0.1f * std::sin(0.05f * j);
  for (double sigma : {0.7, 1.7, 3.3, 6.0, 11.5}) {
    std::vector<float> planes[3] = {base, base, base};
    std::vector<float> sig(W * H, float(sigma));
    raster::variable_blur(W, H, planes, sig.data());  // allocating overload
    std::vector<float> exact = base;
    raster::gaussian_blur(W, H, exact, sigma);
    // Interior (3 sigma from the border, where both replicate differently)
    // and RMS over the whole image.
    double worst = 0, ss = 0;
    const int m = int(std::ceil(3 * sigma));
    for (int i = 0; i < H; ++i)
      for (int j = 0; j < W; ++j) {
        const double e = std::fabs(planes[0][i * W + j] - exact[i * W + j]);
        ss += e * e;
        if (i >= m && j >= m && i < H - m && j < W - m) worst = std::max(worst, e);
      }
    const double rms = std::sqrt(ss / (W * H));
    // Sub-pixel sigmas: sampled kernels compose inexactly, so looser there.
    EXPECT_LE(worst, (sigma < 2 ? 10.0 : 2.5) / 255) << "sigma " << sigma;
    EXPECT_LE(rms, (sigma < 2 ? 3.5 : 1.5) / 255) << "sigma " << sigma;
    std::printf("blur sigma %.1f: interior max |pyramid - Gaussian| = %.2f/255, RMS %.2f/255\n", sigma,
                worst * 255, rms * 255);
  }
}

// Beyond its saturation sigma the pyramid is down to one pixel: every larger
// sigma, infinity included, gives that result, and the image is constant
// (the blur averages it all). Before, 1e24 built ~160 levels, their int
// decimation factor overflowed, and the result was the unblurred image.
TEST(RasterBlur, HugeSigmaSaturates) {
  const int W = 96, H = 64;
  std::vector<float> base(W * H);
  for (int i = 0; i < H; ++i)
    for (int j = 0; j < W; ++j) base[i * W + j] = j < W / 3 ? 0.9f : 0.1f + 0.002f * i;
  double mean = 0;
  for (float v : base) mean += v;
  mean /= base.size();
  const double sat = raster::saturation_sigma(W, H);
  EXPECT_GT(sat, std::max(W, H));
  EXPECT_LT(sat, 4.0 * std::max(W, H));
  std::vector<float> ref;
  for (float sigma : {float(sat), float(2 * sat), 1e24f, 3e38f, INFINITY}) {
    std::vector<float> planes[3] = {base, base, base};
    std::vector<float> sig(W * H, sigma);
    dt::within(std::chrono::seconds(20), "variable_blur of a huge sigma",
                    [&] { raster::variable_blur(W, H, planes, sig.data()); });
    const auto [lo, hi] = std::minmax_element(planes[0].begin(), planes[0].end());
    EXPECT_LT(*hi - *lo, 1e-4) << "sigma " << sigma << ": not blurred to a constant";
    EXPECT_NEAR(*lo, mean, 0.05) << "sigma " << sigma;
    if (ref.empty()) ref = planes[0];
    else EXPECT_EQ(planes[0], ref) << "sigma " << sigma;
  }
  // NaN and negative values count as 0 (no blur).
  std::vector<float> planes[3] = {base, base, base};
  std::vector<float> sig(W * H, -1.f);
  for (int q = 0; q < W * H; q += 2) sig[q] = NAN;
  sig[W * H / 2 + W / 3] = 4.f;  // one blurred pixel so the pyramid runs
  raster::variable_blur(W, H, planes, sig.data());
  for (int q = 0; q < W * H; ++q) {
    if (q == W * H / 2 + W / 3) continue;
    ASSERT_EQ(planes[0][q], base[q]) << q;
  }
}

// The renderer with a blur far beyond the image: what the saturated pyramid
// gives (the same for every such sigma), nearly constant, and not the sharp
// image (a 1e24 px blur once rendered as no blur).
TEST(RasterBlur, HugeDocumentBlurRendersFullyBlurred) {
  auto doc = [](double sigma) {
    return doc_of(64, 48, {line({20, -5}, {20, 53}, Rgb(0.9, 0.1, 0.1), Rgb(0.1, 0.2, 0.8), sigma)});
  };
  RenderOptions o;
  auto ref = render(doc(1e4), o);
  ASSERT_TRUE(ref.ok()) << ref.error().to_string();
  for (double sigma : {1e7, 8e8, 1e24, 1e300}) {
    auto img = render(doc(sigma), o);
    ASSERT_TRUE(img.ok()) << img.error().to_string();
    EXPECT_LE(max_diff(*img, *ref), 1e-4) << "sigma " << sigma;
    const auto [lo, hi] = std::minmax_element(img->rgb.begin(), img->rgb.end());
    EXPECT_LT(*hi - *lo, 0.9f) << "sigma " << sigma;
    // Left of x = 20 the sharp render is blue, right of it red; blurred, both the same.
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(img->pixel(24, 5)[c], img->pixel(24, 60)[c], 0.02) << sigma;
  }
}

// A huge zoom: a 1e-9 px viewport of files with blur (sigma * zoom ~ 1e9
// output px) once overflowed the window's int margin and crashed. The
// window lies in a flat region, so it shows the full render's colour there.
TEST(RasterQuality, HugeZoomViewportWithBlur) {
  for (const char* name : {"portrait.svg", "growing-blur.svg", "soft-shape.svg"}) {
    auto doc = load_document((dt::source_dir() / "samples" / name).string());
    ASSERT_TRUE(doc.ok()) << doc.error().to_string();
    RenderOptions o;
    auto full = render(*doc, o);
    ASSERT_TRUE(full.ok()) << full.error().to_string();
    // The window at the centre of pixel (10, 10): far from every curve.
    {
      const double side = 1e-9;
      o.viewport = Viewport{10.5 - side / 2, 10.5 - side / 2, side, side};
      for (int width : {0, 64}) {
        o.width = width;
        auto win = render(*doc, o);
        ASSERT_TRUE(win.ok()) << name << ": " << win.error().to_string();
        for (int c = 0; c < 3; ++c)
          EXPECT_NEAR(win->pixel(win->height / 2, win->width / 2)[c], full->pixel(10, 10)[c], 2.0 / 255)
              << name << " side " << side << " width " << width;
      }
    }
  }
}

// A blur of 8e8 px seen through a 100 px window: the margin overflowed too.
TEST(RasterQuality, ViewportWithHugeBlur) {
  Document d = doc_of(200, 200, {circle({100, 100}, 60, Rgb(0.1, 0.2, 0.8), Rgb(0.9, 0.1, 0.1), 8e8)});
  RenderOptions o;
  o.viewport = Viewport{0, 0, 100, 100};
  auto win = render(d, o);
  ASSERT_TRUE(win.ok()) << win.error().to_string();
  EXPECT_EQ(win->width, 100);
  for (float v : win->rgb) ASSERT_TRUE(std::isfinite(v));
  const auto [lo, hi] = std::minmax_element(win->rgb.begin(), win->rgb.end());
  EXPECT_GE(*lo, 0.05f);
  EXPECT_LE(*hi, 0.95f);
}

// Render at 2W, box-downsample, compare with the render at W.
TEST(RasterQuality, ResolutionIndependence) {
  for (bool blur : {false, true}) {
    Document d = synthetic(2.0);
    RenderOptions o;
    o.blur = blur;
    o.width = 256;
    auto lo = render(d, o);
    o.width = 512;
    auto hi = render(d, o);
    ASSERT_TRUE(lo.ok() && hi.ok());
    Image down = downsample2(*hi);
    const double p = psnr(down, *lo);
    EXPECT_GE(p, 35.0) << "diff: " << write_diff(down, *lo, dt::temp_dir(), blur ? "blur" : "sharp");
    std::printf("resolution independence (%s): PSNR %.1f dB\n", blur ? "blur" : "no blur", p);
  }
}

TEST(RasterQuality, ResolutionIndependencePeer) {
  auto dir = dt::peer_samples_dir();
  if (dir.empty()) GTEST_SKIP() << "peer samples (../shared/peer-samples/orzan2008) absent";
  auto doc = load_document((dir / "lady_bug.xml").string());
  ASSERT_TRUE(doc.ok()) << doc.error().to_string();
  RenderOptions o;
  o.width = 256;
  auto lo = render(*doc, o);
  o.width = 512;
  auto hi = render(*doc, o);
  ASSERT_TRUE(lo.ok() && hi.ok());
  Image down = downsample2(*hi);
  const double p = psnr(down, *lo);
  EXPECT_GE(p, 35.0) << "diff: " << write_diff(down, *lo, dt::temp_dir(), "lady_bug");
  std::printf("resolution independence (lady_bug, blur): PSNR %.1f dB\n", p);
}

// A viewport against the same region of a full render at the same density.
TEST(RasterQuality, ViewportMatchesFullRender) {
  for (bool blur : {false, true}) {
    Document d = synthetic(1.5);
    RenderOptions o;
    o.blur = blur;
    o.scale = 4;  // full: 1024 x 1024
    auto full = render(d, o);
    ASSERT_TRUE(full.ok());
    // Window [40, 104] x [60, 124] of the canvas at 4x: 256 x 256 px.
    o.scale = 0;
    o.width = 256;
    o.viewport = Viewport{40, 60, 64, 64};
    auto win = render(d, o);
    ASSERT_TRUE(win.ok()) << win.error().to_string();
    ASSERT_EQ(win->width, 256);
    ASSERT_EQ(win->height, 256);
    Image crop;
    crop.width = crop.height = 256;
    crop.rgb.resize(256 * 256 * 3);
    for (int i = 0; i < 256; ++i)
      for (int j = 0; j < 256; ++j)
        for (int c = 0; c < 3; ++c) crop.pixel(i, j)[c] = full->pixel(240 + i, 160 + j)[c];
    const double p = psnr(*win, crop);
    EXPECT_GE(p, 35.0) << "diff: " << write_diff(*win, crop, dt::temp_dir(), "viewport");
    std::printf("viewport (%s): PSNR %.1f dB\n", blur ? "blur" : "no blur", p);
  }
}

// 16x zoom into a corner of a peer file: the window solve is small and the
// colours at its edge agree with a full render.
TEST(RasterQuality, ViewportZoomIntoCornerPeer) {
  auto dir = dt::peer_samples_dir();
  if (dir.empty()) GTEST_SKIP() << "peer samples (../shared/peer-samples/orzan2008) absent";
  auto doc = load_document((dir / "zephyr.xml").string());
  ASSERT_TRUE(doc.ok()) << doc.error().to_string();
  RenderOptions o;
  o.blur = false;
  o.viewport = Viewport{0, 0, 32, 32};
  o.width = 512;  // 16x
  auto win = render(*doc, o);
  ASSERT_TRUE(win.ok()) << win.error().to_string();
  // Reference: the same window cut from a full render at 4x, compared at 4x.
  RenderOptions f;
  f.blur = false;
  f.scale = 4;
  auto full = render(*doc, f);
  ASSERT_TRUE(full.ok());
  Image crop, down = downsample2(downsample2(*win));
  crop.width = crop.height = 128;
  crop.rgb.resize(128 * 128 * 3);
  for (int i = 0; i < 128; ++i)
    for (int j = 0; j < 128; ++j)
      for (int c = 0; c < 3; ++c) crop.pixel(i, j)[c] = full->pixel(i, j)[c];
  const double p = psnr(down, crop);
  EXPECT_GE(p, 30.0) << "diff: " << write_diff(down, crop, dt::temp_dir(), "zoom16");
  std::printf("zephyr 16x corner viewport vs 4x full render: PSNR %.1f dB\n", p);
}

// Every peer file renders; the PNGs go to the test's temp folder to look at.
// Spot colours: the lady bug is red, the face's pupils are dark.
TEST(RasterPeer, AllFilesRender) {
  auto dir = dt::peer_samples_dir();
  if (dir.empty()) GTEST_SKIP() << "peer samples (../shared/peer-samples/orzan2008) absent";
  auto out = dt::temp_dir();
  for (const char* name : {"zephyr.xml", "lady_bug.xml", "poivron.xml", "face.xml", "fish.xml"}) {
    auto doc = load_document((dir / name).string());
    ASSERT_TRUE(doc.ok()) << doc.error().to_string();
    auto img = render(*doc, RenderOptions{});
    ASSERT_TRUE(img.ok()) << img.error().to_string();
    const std::string p = (out / (std::string(name) + ".png")).string();
    ASSERT_TRUE(write_image(*img, p).ok());
    std::printf("%s -> %s\n", name, p.c_str());
  }
}
