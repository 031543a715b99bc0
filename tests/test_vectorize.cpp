// SPDX-License-Identifier: GPL-3.0-or-later
// The vectorizer end to end (thesis ch. 3 §3.3): synthetic images with known
// answers, one real photo, sample-colors, and the CLI's handling of bad input.
#include <dcurves/format/geometry.h>
#include <dcurves/format/io.h>
#include <dcurves/image/image_io.h>
#include <dcurves/raster/render.h>
#include <dcurves/vectorize/vectorize.h>

#include "test_raster_util.h"
#include "testing.h"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <fstream>

namespace dcurves {
namespace {

namespace fs = std::filesystem;
using testing::quote;
using namespace rtest;

Image make_image(int w, int h, const std::function<Rgb(double x, double y)>& f) {
  Image img;
  img.width = w;
  img.height = h;
  img.rgb.resize(std::size_t(w) * h * 3);
  for (int i = 0; i < h; ++i)
    for (int j = 0; j < w; ++j) {
      const Rgb c = f(j + 0.5, i + 0.5);
      for (int k = 0; k < 3; ++k) img.pixel(i, j)[k] = static_cast<float>(c[k]);
    }
  return img;
}

// Gaussian blur of an image (OpenCV), σ in pixels.
Image blurred(const Image& img, double sigma) {
  cv::Mat m(img.height, img.width, CV_32FC3, const_cast<float*>(img.rgb.data()));
  cv::Mat out;
  cv::GaussianBlur(m, out, cv::Size(0, 0), sigma, sigma, cv::BORDER_REFLECT);
  Image r = img;
  std::memcpy(r.rgb.data(), out.ptr<float>(), r.rgb.size() * sizeof(float));
  return r;
}

// Left normal and point at the middle of a curve (document.h convention).
std::pair<Vec2, Vec2> middle_frame(const Curve& c) {
  const ArcLength arc(c);
  const CurveParam p = arc.param(0.5);
  const Cubic seg = c.segment(p.segment);
  const Vec2 t = glm::normalize(bezier_derivative(seg, p.t));
  return {bezier_point(seg, p.t), Vec2(t.y, -t.x)};
}

const Rgb kA{0.85, 0.25, 0.15};  // orange-red
const Rgb kB{0.10, 0.30, 0.70};  // blue

TEST(Vectorize, TwoColourImageGetsTheRightSides) {
  // Left of x = 50: A; right: B. Every curve found on the boundary must put
  // A on the side facing −x and B on the side facing +x.
  const Image img = make_image(100, 80, [](double x, double) { return x < 50 ? kA : kB; });
  auto doc = vectorize(img);
  ASSERT_TRUE(doc) << doc.error().to_string();
  EXPECT_EQ(doc->canvas.width, 100);
  EXPECT_EQ(doc->canvas.height, 80);
  int checked = 0;
  for (const Curve& c : doc->curves) {
    auto [p, nl] = middle_frame(c);
    if (std::fabs(p.x - 50) > 2) continue;
    ++checked;
    const Rgb facing_minus = nl.x < 0 ? c.left_color(0.5) : c.right_color(0.5);
    const Rgb facing_plus = nl.x < 0 ? c.right_color(0.5) : c.left_color(0.5);
    EXPECT_LT(glm::length(facing_minus - kA), 0.02) << c.id;
    EXPECT_LT(glm::length(facing_plus - kB), 0.02) << c.id;
  }
  EXPECT_GE(checked, 1);
}

// Edge points are sub-pixel (Structure::position): a step between two pixel
// columns lies on their common border, not on either centre (half a pixel
// off), and an area-antialiased step at a fractional x is found there.
TEST(Vectorize, StepsAreLocatedToSubpixelAccuracy) {
  for (double edge : {50.0, 50.3, 49.75}) {
    const Image img = make_image(100, 60, [&](double x, double) {
      const double cover = std::clamp(edge - (x - 0.5), 0.0, 1.0);  // of the pixel [x−½, x+½]
      return kA * cover + kB * (1 - cover);
    });
    auto doc = vectorize(img);
    ASSERT_TRUE(doc);
    int checked = 0;
    for (const Curve& c : doc->curves) {
      if (ArcLength(c).total() < 30) continue;
      ++checked;
      for (double s = 0.1; s <= 0.9; s += 0.1) {
        const CurveParam p = ArcLength(c).param(s);
        EXPECT_NEAR(bezier_point(c.segment(p.segment), p.t).x, edge, 0.2) << "edge at " << edge;
      }
    }
    EXPECT_EQ(checked, 1) << "edge at " << edge;
  }
}

TEST(Vectorize, DiscRendersBack) {
  const Image img = make_image(128, 128, [](double x, double y) {
    return std::hypot(x - 64, y - 60) < 35 ? kA : kB;
  });
  VectorizeStats st;
  auto doc = vectorize(img, {}, {}, &st);
  ASSERT_TRUE(doc) << doc.error().to_string();
  ASSERT_GE(doc->curves.size(), 1u);
  EXPECT_TRUE(std::any_of(doc->curves.begin(), doc->curves.end(), [](const Curve& c) { return c.closed; }));
  auto back = render(*doc);
  ASSERT_TRUE(back);
  const double p = psnr(*back, img);
  EXPECT_GE(p, 28.0) << write_diff(*back, img, testing::temp_dir(), "disc");
}

TEST(Vectorize, BlurredStepGetsItsBlur) {
  // A vertical step blurred by σ = 3: the curve's blur stops near 3 (the
  // best scale of §3.1.3); a sharp step gets VectorizeOptions::sharp_blur.
  const Image sharp = make_image(96, 64, [](double x, double) { return x < 48 ? kA : kB; });
  const Image soft = blurred(sharp, 3.0);
  const double sharp_blur = VectorizeOptions{}.sharp_blur;
  for (const auto& [img, want] : {std::pair{&soft, 3.0}, std::pair{&sharp, sharp_blur}}) {
    auto doc = vectorize(*img);
    ASSERT_TRUE(doc);
    int checked = 0;
    for (const Curve& c : doc->curves) {
      auto [p, nl] = middle_frame(c);
      if (std::fabs(p.x - 48) > 2) continue;
      ++checked;
      EXPECT_NEAR(c.blur_sigma(0.5), want, want > 1 ? 0.75 : 1e-9) << "blurred by " << want;
    }
    EXPECT_GE(checked, 1) << "blurred by " << want;
  }
}

TEST(Vectorize, MinLifetimeKeepsStructureAndDropsDetail) {
  // A big step plus a fine checker texture on one half: raising
  // --min-lifetime removes curves, and the step survives the longest.
  // Texture: 3x3-pixel checker cells, 25% darker (found at the finest
  // scales only).
  const Image img = make_image(128, 96, [](double x, double y) {
    Rgb c = x < 64 ? kA : kB;
    if (y > 48 && ((int(x) / 3 + int(y) / 3) % 2)) c = c * 0.75;
    return c;
  });
  std::size_t prev = SIZE_MAX, first = 0;  // curve counts
  bool step_kept = false;
  for (double L : {0.0, 4.0, 10.0, 20.0}) {
    VectorizeOptions o;
    o.min_lifetime = L;
    auto doc = vectorize(img, o);
    ASSERT_TRUE(doc);
    EXPECT_LE(doc->curves.size(), prev) << "min lifetime " << L;
    prev = doc->curves.size();
    if (L == 0) first = prev;
    step_kept = false;
    for (const Curve& c : doc->curves) {
      // The step: a long curve along x = 64.
      bool on_step = ArcLength(c).total() > 40;
      for (const Vec2& q : c.points) on_step = on_step && std::fabs(q.x - 64) < 2.5;
      step_kept = step_kept || on_step;
      ASSERT_TRUE(c.lifetime.has_value());
      EXPECT_GE(*c.lifetime, L);
    }
    EXPECT_TRUE(step_kept) << "the step is lost at min lifetime " << L;
    if (L >= 10) {
      // Left: the step and the coarse boundary of the textured region
      // (y ≈ 48, where the mean colour changes); nothing inside the texture.
      for (const Curve& c : doc->curves) {
        bool on_step = true, inside = false;
        for (const Vec2& q : c.points) {
          on_step = on_step && std::fabs(q.x - 64) < 2.5;
          inside = inside || q.y > 54;
        }
        EXPECT_TRUE(on_step || !inside) << c.id << " (lifetime " << *c.lifetime << ") inside the texture";
      }
    }
  }
  EXPECT_GE(first, 3 * prev) << "raising the lifetime should drop most texture curves";
}

TEST(Vectorize, RealPhotoPsnrFloor) {
  const fs::path data = testing::opencv_data_dir();
  if (data.empty() || !fs::exists(data / "fruits.jpg")) GTEST_SKIP() << "opencv-doc data not fetched (scripts/setup)";
  auto photo = read_image((data / "fruits.jpg").string());
  ASSERT_TRUE(photo) << photo.error().to_string();
  // 256 px wide keeps the test quick; docs/PERFORMANCE.md has the 512 px figures.
  cv::Mat m(photo->height, photo->width, CV_32FC3, photo->rgb.data()), small;
  const int w = 256, h = static_cast<int>(std::lround(photo->height * 256.0 / photo->width));
  cv::resize(m, small, cv::Size(w, h), 0, 0, cv::INTER_AREA);
  Image img;
  img.width = w;
  img.height = h;
  img.rgb.assign(small.ptr<float>(), small.ptr<float>() + std::size_t(w) * h * 3);
  auto doc = vectorize(img);
  ASSERT_TRUE(doc) << doc.error().to_string();
  auto back = render(*doc);
  ASSERT_TRUE(back);
  const double p = psnr(*back, img);
  std::printf("fruits 256 px: %zu curves, PSNR %.2f dB\n", doc->curves.size(), p);
  EXPECT_GE(p, 27.0) << write_diff(*back, img, testing::temp_dir(), "fruits");
  // Without the colour fit (the sampled colours): lower, but above the
  // thesis-method floor.
  VectorizeOptions o;
  o.color_fit.iterations = 0;
  auto sampled = vectorize(img, o);
  ASSERT_TRUE(sampled);
  auto back0 = render(*sampled);
  ASSERT_TRUE(back0);
  const double p0 = psnr(*back0, img);
  std::printf("fruits 256 px, sampled colours: PSNR %.2f dB\n", p0);
  EXPECT_GE(p0, 24.0);
  EXPECT_GT(p, p0 + 0.5) << "the colour fit should gain";
}

TEST(SampleColors, ColourFitBringsTheRenderCloser) {
  // A circle whose photo is brighter near its edge than at its centre (not
  // harmonic: no boundary colour reproduces it): the sampled stops take the
  // colour beside the edge, the fitted ones the least-squares compromise,
  // whose render is closer (checked with render() itself).
  const Image img = make_image(128, 128, [](double x, double y) {
    const double r = std::hypot(x - 64, y - 64), v = 0.2 + 0.6 * (r / 40) * (r / 40);
    return r < 40 ? Rgb(v, 0.3, 1 - v) : kB;
  });
  Curve c = circle(Vec2(64, 64), 40, Rgb(0), Rgb(0));
  SampleColorsOptions so;
  so.color_fit.iterations = 0;
  auto sampled = sample_colors(doc_of(128, 128, {c}), img, so);
  so.color_fit.iterations = 16;
  auto fitted = sample_colors(doc_of(128, 128, {c}), img, so);
  ASSERT_TRUE(sampled && fitted);
  auto r0 = render(*sampled), r1 = render(*fitted);
  ASSERT_TRUE(r0 && r1);
  const double p0 = psnr(*r0, img), p1 = psnr(*r1, img);
  std::printf("gradient disc: sampled %.2f dB, fitted %.2f dB\n", p0, p1);
  EXPECT_GT(p1, p0 + 1.0) << write_diff(*r1, img, testing::temp_dir(), "fit");
}

TEST(SampleColors, RecoversColoursOfGivenCurves) {
  const Image img = make_image(128, 128, [](double x, double y) {
    return std::hypot(x - 64, y - 64) < 40 ? kA : kB;
  });
  // A drawn circle (4 Béziers) with black colours; which side is inside is
  // read off the curve's normal, not assumed.
  Curve c = circle(Vec2(64, 64), 40, Rgb(0), Rgb(0));
  Document d = doc_of(128, 128, {c});
  auto out = sample_colors(d, img);
  ASSERT_TRUE(out) << out.error().to_string();
  ASSERT_EQ(out->curves.size(), 1u);
  const Curve& r = out->curves[0];
  EXPECT_EQ(r.points, d.curves[0].points);  // geometry kept
  auto [p, nl] = middle_frame(r);
  const bool left_inside = glm::length(p + nl * 5.0 - Vec2(64, 64)) < 40;
  const Rgb inside = left_inside ? r.left_color(0.3) : r.right_color(0.3);
  const Rgb outside = left_inside ? r.right_color(0.3) : r.left_color(0.3);
  EXPECT_LT(glm::length(inside - kA), 0.03);
  EXPECT_LT(glm::length(outside - kB), 0.03);
}

TEST(SampleColors, PhotoOfAnotherSizeIsStretchedOverTheCanvas) {
  // The photo at twice the canvas size: samples land at the same places.
  const Image img = make_image(200, 160, [](double x, double) { return x < 100 ? kA : kB; });
  Curve c = line(Vec2(50, 5), Vec2(50, 75), Rgb(0), Rgb(0));  // canvas 100×80, walking down
  SampleColorsOptions so;
  so.color_fit.iterations = 0;  // the samples themselves (the fit moves them: the line ends)
  auto out = sample_colors(doc_of(100, 80, {c}), img, so);
  ASSERT_TRUE(out);
  // Walking down (+y) the left hand is +x: B.
  EXPECT_LT(glm::length(out->curves[0].left_color(0.5) - kB), 0.02);
  EXPECT_LT(glm::length(out->curves[0].right_color(0.5) - kA), 0.02);
}

TEST(Vectorize, BadOptionsAreArgumentErrors) {
  const Image img = make_image(16, 16, [](double, double) { return kA; });
  VectorizeOptions o;
  o.sample.spacing = 0;
  auto r = vectorize(img, o);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::Argument);
  auto e = vectorize(Image{});
  ASSERT_FALSE(e);
  EXPECT_EQ(e.error().code, ErrorCode::Argument);
  // A flat image has no edges: an empty, valid document.
  auto flat = vectorize(img);
  ASSERT_TRUE(flat);
  EXPECT_TRUE(flat->curves.empty());
}

// --- CLI ----------------------------------------------------------------------

std::string cli() { return quote(testing::cli_path().string()); }

TEST(VectorizeCli, WritesAValidDocumentAndRendersIt) {
  const fs::path dir = testing::temp_dir();
  const Image img = make_image(96, 64, [](double x, double y) {
    return std::hypot(x - 48, y - 32) < 20 ? kA : kB;
  });
  ASSERT_TRUE(write_image(img, (dir / "in.png").string()));
  std::string out;
  ASSERT_EQ(testing::run_command(cli() + " vectorize " + quote((dir / "in.png").string()) + " -o " +
                                     quote((dir / "out.svg").string()) + " -v",
                                 &out),
            0)
      << out;
  EXPECT_NE(out.find("curves"), std::string::npos) << out;
  auto doc = load_document((dir / "out.svg").string());
  ASSERT_TRUE(doc) << doc.error().to_string();
  EXPECT_GE(doc->curves.size(), 1u);
  ASSERT_EQ(testing::run_command(cli() + " render " + quote((dir / "out.svg").string()) + " -o " +
                                     quote((dir / "out.png").string()),
                                 &out),
            0)
      << out;
  auto back = read_image((dir / "out.png").string());
  ASSERT_TRUE(back);
  EXPECT_GE(psnr(*back, img), 26.0);
}

TEST(VectorizeCli, BadInputsFailClearly) {
  const fs::path dir = testing::temp_dir();
  const std::string out_svg = quote((dir / "out.svg").string());
  struct Case {
    std::string name, bytes, expect;
  };
  const Case cases[] = {
      {"missing.png", "", "no such image file"},
      {"garbage.png", "this is not a PNG at all", "cannot read the image"},
      {"empty.pgm", "P5\n0 0\n255\n", ""},
      {"huge.pgm", "P5\n60000 60000\n255\n\x01\x02\x03", "beyond the limit"},
  };
  for (const Case& c : cases) {
    const fs::path in = dir / c.name;
    if (!c.bytes.empty()) std::ofstream(in, std::ios::binary) << c.bytes;
    std::string log;
    const int rc = testing::run_command(cli() + " vectorize " + quote(in.string()) + " -o " + out_svg, &log);
    EXPECT_EQ(rc, 1) << c.name << ": " << log;
    EXPECT_NE(log.find("dcurves vectorize: "), std::string::npos) << c.name << ": " << log;
    if (!c.expect.empty()) {
      EXPECT_NE(log.find(c.expect), std::string::npos) << c.name << ": " << log;
    }
    EXPECT_FALSE(fs::exists(dir / "out.svg")) << c.name;
  }
  std::string log;
  EXPECT_EQ(testing::run_command(cli() + " vectorize x.png -o out.pdf", &log), 1);
  EXPECT_NE(log.find("unknown output extension"), std::string::npos) << log;
}

TEST(VectorizeCli, HelpListsEveryOption) {
  std::string out;
  ASSERT_EQ(testing::run_command(cli() + " vectorize --help", &out), 0);
  for (const char* opt : {"--scales", "--sigma0", "--delta-sigma", "--canny-high", "--canny-low",
                          "--despeckle", "--alphamax", "--opttolerance", "--no-opticurve",
                          "--offset-factor", "--min-offset", "--outlier-window", "--color-tolerance",
                          "--blur-tolerance", "--min-lifetime", "--no-blur", "--threads", "--preview",
                          "--canny-gamma", "--birth-distance", "--link-step", "--outlier-floor",
                          "--outlier-sigmas", "--spacing", "--fit-tolerance", "--no-subpixel",
                          "--sharp-blur", "--preview-size", "--quiet"})
    EXPECT_NE(out.find(opt), std::string::npos) << opt;
}

}  // namespace
}  // namespace dcurves
