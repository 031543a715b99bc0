// SPDX-License-Identifier: GPL-3.0-or-later
// Structure-preserving abstraction (thesis ch. 2 §3.3, §4): the exact DCT
// Poisson solve, the contrast correction of §3.3 on a blurred step, the
// reconstruction of real photos with every edge kept, detail removal by
// lifetime (Fig. 2.9), shape abstraction (Fig. 2.10), local control
// (Fig. 2.12), histogram matching (Fig. 2.13e), and the line-drawing SVG
// (Fig. 2.11) through the CLI and rsvg-convert.
#include "test_raster_util.h"
#include "testing.h"

#include <dcurves/convert/abstract.h>
#include <dcurves/image/image_io.h>
#include <dcurves/raster/render.h>
#include <dcurves/structure/structure.h>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <regex>
#include <vector>

using namespace dcurves;
using dcurves::testing::quote;

namespace {

Image make(int w, int h, const std::function<void(double, double, float*)>& f) {
  Image img;
  img.width = w;
  img.height = h;
  img.rgb.resize(std::size_t(w) * h * 3);
  for (int i = 0; i < h; ++i)
    for (int j = 0; j < w; ++j) f(j + 0.5, i + 0.5, img.pixel(i, j));
  return img;
}

double Phi(double t) { return 0.5 * std::erfc(-t / std::sqrt(2.0)); }

// Mean of channel c over the rectangle [x0, x1) × [y0, y1).
double mean_of(const Image& img, int c, int x0, int x1, int y0, int y1) {
  double s = 0;
  for (int i = y0; i < y1; ++i)
    for (int j = x0; j < x1; ++j) s += img.pixel(i, j)[c];
  return s / (double(x1 - x0) * (y1 - y0));
}

// PSNR over the pixels where `where` is true.
double psnr_where(const Image& a, const Image& b, const std::function<bool(int, int)>& where) {
  double s = 0;
  std::size_t n = 0;
  for (int i = 0; i < a.height; ++i)
    for (int j = 0; j < a.width; ++j) {
      if (!where(i, j)) continue;
      for (int c = 0; c < 3; ++c) {
        const double d = std::clamp(double(a.pixel(i, j)[c]), 0.0, 1.0) -
                         std::clamp(double(b.pixel(i, j)[c]), 0.0, 1.0);
        s += d * d;
      }
      n += 3;
    }
  s /= double(n);
  return s > 0 ? 10 * std::log10(1.0 / s) : 200.0;
}

// Σ of squared forward differences of an image, over the pixels `where` holds.
double image_energy(const Image& a, const std::function<bool(int, int)>& where) {
  double e = 0;
  for (int i = 0; i + 1 < a.height; ++i)
    for (int j = 0; j + 1 < a.width; ++j) {
      if (!where(i, j)) continue;
      for (int c = 0; c < 3; ++c) {
        const double dx = a.pixel(i, j + 1)[c] - a.pixel(i, j)[c];
        const double dy = a.pixel(i + 1, j)[c] - a.pixel(i, j)[c];
        e += dx * dx + dy * dy;
      }
    }
  return e;
}

bool photo(const char* name, Image* out) {
  const auto dir = dcurves::testing::opencv_data_dir();
  if (dir.empty() || !std::filesystem::exists(dir / name)) return false;
  auto img = read_image((dir / name).string());
  EXPECT_TRUE(img.ok());
  if (!img) return false;
  *out = std::move(*img);
  return true;
}

// fruits.jpg and its structure (with gradients and projections), extracted
// once for the tests that share it.
struct Fruits {
  Image img;
  Structure s;
  bool ok = false;
};
const Fruits& fruits() {
  static const Fruits f = [] {
    Fruits r;
    if (!photo("fruits.jpg", &r.img)) return r;
    StructureOptions so;
    so.keep_gradients = true;
    so.keep_projections = true;
    auto s = extract_structure(r.img, so);
    EXPECT_TRUE(s.ok());
    if (!s) return r;
    r.s = std::move(*s);
    r.ok = true;
    return r;
  }();
  return f;
}
#define NEED_FRUITS()                                                                   \
  if (!fruits().ok) GTEST_SKIP() << "fruits.jpg not found (scripts/setup fetches the opencv data)"

}  // namespace

TEST(AbstractPoisson, ExactOnTheDifferencesOfAnImageOddAndEvenSizes) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  for (auto [w, h] : {std::pair{32, 24}, std::pair{33, 24}, std::pair{32, 25}, std::pair{17, 9}}) {
    Image img = make(w, h, [&](double, double, float* p) {
      for (int c = 0; c < 3; ++c) p[c] = u(rng);
    });
    std::vector<float> gx(3 * std::size_t(w) * h, 0.f), gy(gx.size(), 0.f);
    double mean[3] = {0, 0, 0};
    for (int i = 0; i < h; ++i)
      for (int j = 0; j < w; ++j)
        for (int c = 0; c < 3; ++c) {
          const std::size_t k = 3 * (std::size_t(i) * w + j) + c;
          if (j + 1 < w) gx[k] = img.pixel(i, j + 1)[c] - img.pixel(i, j)[c];
          if (i + 1 < h) gy[k] = img.pixel(i + 1, j)[c] - img.pixel(i, j)[c];
          mean[c] += img.pixel(i, j)[c] / (double(w) * h);
        }
    const float m[3] = {float(mean[0]), float(mean[1]), float(mean[2])};
    auto out = solve_poisson(w, h, gx, gy, m);
    ASSERT_TRUE(out.ok());
    EXPECT_LT(rtest::max_diff(*out, img), 1e-5) << w << "x" << h;
  }
  const float m[3] = {0, 0, 0};
  EXPECT_EQ(solve_poisson(4, 4, std::vector<float>(5), std::vector<float>(48), m).error().code,
            ErrorCode::Argument);
}

TEST(AbstractContrast, CorrectionRecoversTheAmplitudeOfABlurredStep) {
  // §3.3: a step of amplitude A blurred by σ_b; only its edge's gradient,
  // times 2·B·√π, is put back: the plateaus of the reconstruction differ by
  // A within 5%. Without the correction they differ by far less (Fig. 2.8b).
  const int w = 160, h = 48;
  const double A[3] = {0.5, 0.3, -0.2}, base[3] = {0.2, 0.3, 0.6};
  for (double sb : {1.5, 3.0}) {
    // A slanted edge (x = 80 + 0.15·y) so the field is not axis-aligned.
    const Image img = make(w, h, [&](double x, double y, float* p) {
      const double d = (x - 80.3 - 0.15 * (y - 24)) / std::hypot(1.0, 0.15);
      for (int c = 0; c < 3; ++c) p[c] = float(base[c] + A[c] * Phi(d / sb));
    });
    AbstractOptions o;
    o.reblur = false;
    o.anchor = 0;  // the pure Poisson solve of §3.3: the contrast comes from the edges alone
    auto out = abstract_image(img, o);
    ASSERT_TRUE(out.ok()) << out.error().to_string();
    o.contrast_correction = false;
    auto raw = abstract_image(img, o);
    ASSERT_TRUE(raw.ok());
    for (int c = 0; c < 3; ++c) {
      const double got = mean_of(*out, c, 120, 150, 8, 40) - mean_of(*out, c, 10, 40, 8, 40);
      EXPECT_NEAR(got, A[c], 0.05 * std::abs(A[c])) << "σ_b " << sb << " channel " << c;
      const double r = mean_of(*raw, c, 120, 150, 8, 40) - mean_of(*raw, c, 10, 40, 8, 40);
      EXPECT_LT(std::abs(r), 0.6 * std::abs(A[c])) << "uncorrected: too much contrast?";
    }
    // Re-blurred, the profile comes back too: close to the input everywhere.
    o.contrast_correction = true;
    o.reblur = true;
    auto blurred = abstract_image(img, o);
    ASSERT_TRUE(blurred.ok());
    const double p_sharp = rtest::psnr(*out, img), p_blur = rtest::psnr(*blurred, img);
    std::printf("step σ_b %.1f: PSNR sharp %.1f dB, re-blurred %.1f dB\n", sb, p_sharp, p_blur);
    EXPECT_GT(p_blur, 30.0);
    if (sb >= 3.0) {
      EXPECT_GT(p_blur, p_sharp + 3.0) << "re-blur should restore the profile";
    }
  }
}

TEST(AbstractPhoto, EveryEdgeKeptReproducesPhotos) {
  // Reconstruction from the edges alone, every edge kept, re-blurred, with
  // the default low-frequency anchor (ℓ = 32 px) and with the pure Poisson
  // solve of §3.3 (anchor 0). fruits must reach 25 dB; butterfly (dense
  // leaf stripes and wing spots, whose close edges interfere at their best
  // scales) is held to its measured figure.
  int tested = 0;
  const std::map<std::string, std::pair<double, double>> floor = {
      {"fruits.jpg", {25.0, 22.0}}, {"butterfly.jpg", {20.0, 18.0}}};
  for (const char* name : {"fruits.jpg", "butterfly.jpg"}) {
    Image img;
    if (!photo(name, &img)) continue;
    ++tested;
    StructureOptions so;
    so.keep_gradients = true;
    auto s = extract_structure(img, so);
    ASSERT_TRUE(s.ok());
    AbstractStats st;
    auto out = abstract_structure(img, *s, {}, &st);
    ASSERT_TRUE(out.ok()) << out.error().to_string();
    AbstractOptions sharp;
    sharp.reblur = false;
    auto cartoon = abstract_structure(img, *s, sharp);
    ASSERT_TRUE(cartoon.ok());
    AbstractOptions pure;
    pure.anchor = 0;
    auto thesis = abstract_structure(img, *s, pure);
    ASSERT_TRUE(thesis.ok());
    const double p = rtest::psnr(*out, img), q = rtest::psnr(*cartoon, img);
    const double t = rtest::psnr(*thesis, img);
    std::printf("%s %dx%d: every edge kept, PSNR %.2f dB (without re-blur %.2f dB; pure Poisson "
                "%.2f dB)\n",
                name, img.width, img.height, p, q, t);
    EXPECT_GE(p, floor.at(name).first) << name;
    EXPECT_GE(t, floor.at(name).second) << name;
    EXPECT_GT(p, q) << "re-blurring brings the edge profiles back";
    EXPECT_EQ(st.kept_segments, st.total_segments);
    EXPECT_GT(st.chains, 100u);
  }
  if (!tested) GTEST_SKIP() << "opencv data not found";
}

TEST(AbstractDetail, RaisingTheLevelRemovesEdgesAndEnergy) {
  // Fig. 2.9: the lifetime threshold removes details seamlessly; fewer
  // segments and a lower gradient energy at every step, in the field and in
  // the output image.
  NEED_FRUITS();
  const auto& F = fruits();
  double prev_field = INFINITY, prev_img = INFINITY;
  std::size_t prev_seg = SIZE_MAX;
  auto all = [](int, int) { return true; };
  for (double level : {0.0, 4.0, 10.0, 20.0, 30.0}) {
    AbstractOptions o;
    o.level = level;
    AbstractStats st;
    auto out = abstract_structure(F.img, F.s, o, &st);
    ASSERT_TRUE(out.ok());
    const double e = image_energy(*out, all);
    std::printf("level %4.1f: %6zu of %zu segments, field energy %8.2f, image energy %8.2f, "
                "PSNR %.2f dB\n",
                level, st.kept_segments, st.total_segments, st.gradient_energy, e,
                rtest::psnr(*out, F.img));
    EXPECT_LT(st.kept_segments, prev_seg) << "level " << level;
    EXPECT_LT(st.gradient_energy, prev_field) << "level " << level;
    EXPECT_LT(e, prev_img) << "level " << level;
    prev_seg = st.kept_segments, prev_field = st.gradient_energy, prev_img = e;
  }
  EXPECT_GT(prev_seg, 0u) << "the longest-lived structures survive level 30";
}

TEST(AbstractMask, WhiteRegionKeepsTheInputTheRestIsSimplified) {
  // §4.4, Fig. 2.12: a control map white in a disc, black elsewhere, with a
  // strong abstraction level: the disc stays close to the input, the rest
  // loses its detail, and the seam is smooth (Poisson).
  NEED_FRUITS();
  const auto& F = fruits();
  const int w = F.img.width, h = F.img.height;
  const double cx = 0.4 * w, cy = 0.5 * h, r = 0.25 * h;
  std::vector<float> mask(std::size_t(w) * h);
  for (int i = 0; i < h; ++i)
    for (int j = 0; j < w; ++j) {
      const double d = std::hypot(j + 0.5 - cx, i + 0.5 - cy);
      mask[std::size_t(i) * w + j] = float(std::clamp((r + 8 - d) / 8, 0.0, 1.0));  // 8 px ramp
    }
  auto inside = [&](int i, int j) { return mask[std::size_t(i) * w + j] >= 1.f; };
  auto outside = [&](int i, int j) { return mask[std::size_t(i) * w + j] <= 0.f; };
  AbstractOptions o;
  o.level = 25;
  o.mask = mask;
  auto out = abstract_structure(F.img, F.s, o);
  ASSERT_TRUE(out.ok()) << out.error().to_string();
  o.mask.clear();
  auto plain = abstract_structure(F.img, F.s, o);
  ASSERT_TRUE(plain.ok());
  const double p_in = psnr_where(*out, F.img, inside), p_out = psnr_where(*out, F.img, outside);
  const double plain_in = psnr_where(*plain, F.img, inside);
  const double e_out = image_energy(*out, outside), e_in0 = image_energy(F.img, outside);
  std::printf("mask: PSNR in the white disc %.2f dB (%.2f without the mask), outside %.2f dB; "
              "outside energy %.1f of the input's %.1f\n",
              p_in, plain_in, p_out, e_out, e_in0);
  EXPECT_GE(p_in, 28.0);
  EXPECT_GT(p_in, plain_in + 5.0);
  EXPECT_LT(e_out, 0.5 * e_in0) << "outside should be simplified";
  EXPECT_LT(p_out, p_in - 5.0);
  // A wrong-sized or out-of-range mask is an Argument error.
  o.mask.assign(10, 0.5f);
  EXPECT_EQ(abstract_structure(F.img, F.s, o).error().code, ErrorCode::Argument);
  o.mask.assign(std::size_t(w) * h, 1.5f);
  EXPECT_EQ(abstract_structure(F.img, F.s, o).error().code, ErrorCode::Argument);
}

TEST(AbstractShape, ProjectionsLieOnTheLastLivingScale) {
  // keep_projections: each finest edge pixel's projection is a pixel of
  // C_σ at its last living scale, within T_σ = σ/Δσ of it.
  const Image img = make(96, 96, [](double x, double y, float* p) {
    const bool in = std::abs(x - 48) < 24 && std::abs(y - 48) < 24;
    p[0] = p[1] = p[2] = in ? 0.8f : 0.2f;
  });
  StructureOptions so;
  so.keep_projections = true;
  so.keep_scales = true;
  auto s = extract_structure(img, so);
  ASSERT_TRUE(s.ok());
  const int w = s->width;
  int n = 0, moved = 0;
  for (std::size_t p = 0; p < s->edges.size(); ++p) {
    if (!s->edges[p]) continue;
    ++n;
    const int L = int(s->lifetime[p]);
    const double px = s->projection[2 * p], py = s->projection[2 * p + 1];
    const int qx = int(px), qy = int(py);
    ASSERT_EQ(px, qx + 0.5);
    ASSERT_EQ(py, qy + 0.5);
    if (L >= 2) {
      EXPECT_TRUE(s->scale_edges[L - 1][std::size_t(qy) * w + qx]) << "pixel " << p;
    }
    const double d = std::hypot(px - (p % w + 0.5), py - (p / w + 0.5));
    EXPECT_LT(d, s->sigmas[std::max(0, L - 1)] / so.delta_sigma);
    moved += d > 1.5;
  }
  EXPECT_GT(n, 100);
  EXPECT_GT(moved, 10) << "corners move inwards at coarse scales";
  // Without the option the vector stays empty.
  so.keep_projections = false;
  EXPECT_TRUE(extract_structure(img, so)->projection.empty());
}

TEST(AbstractShape, BigShapesAreRoundedSmallOnesKept) {
  // Fig. 2.10: a big square lives through every scale, so it is drawn at
  // σ_N and its corners round off; in detail mode the corner stays square.
  const Image img = make(128, 128, [](double x, double y, float* p) {
    const bool in = std::abs(x - 64) < 40 && std::abs(y - 64) < 40;
    p[0] = p[1] = p[2] = in ? 0.8f : 0.2f;
  });
  AbstractOptions o;
  o.reblur = false;
  auto detail = abstract_image(img, o);
  o.mode = AbstractMode::Shape;
  auto shape = abstract_image(img, o);
  ASSERT_TRUE(detail.ok() && shape.ok());
  // Just inside the corner at (24, 24).
  const double d = detail->pixel(27, 27)[0], s = shape->pixel(27, 27)[0];
  std::printf("square corner: detail %.3f, shape %.3f (inside 0.8, outside 0.2)\n", d, s);
  EXPECT_GT(d, 0.7);
  EXPECT_LT(s, 0.3) << "the corner should be cut off by the coarse-scale outline";
  // The middle of the sides stays where it was.
  EXPECT_GT(shape->pixel(64, 27)[0], 0.6);
  EXPECT_LT(shape->pixel(64, 20)[0], 0.4);
  // Shape mode needs projections.
  auto s2 = extract_structure(img, {});
  ASSERT_TRUE(s2.ok());
  EXPECT_EQ(abstract_structure(img, *s2, o).error().code, ErrorCode::Argument);
}

TEST(AbstractHistogram, MatchingGivesTheReferenceDistribution) {
  NEED_FRUITS();
  const auto& F = fruits();
  AbstractOptions o;
  o.level = 20;
  o.match_histogram = true;
  auto out = abstract_structure(F.img, F.s, o);
  ASSERT_TRUE(out.ok());
  for (int c = 0; c < 3; ++c) {
    std::vector<float> a, b;
    for (std::size_t k = 0; k < out->rgb.size() / 3; ++k)
      a.push_back(out->rgb[3 * k + c]), b.push_back(F.img.rgb[3 * k + c]);
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    EXPECT_EQ(a, b) << "same size: the same sorted values, channel " << c;
  }
}

TEST(AbstractErrors, BadOptionsAreArgumentErrors) {
  const Image img = make(16, 16, [](double x, double, float* p) { p[0] = p[1] = p[2] = x > 8; });
  AbstractOptions o;
  o.level = -1;
  EXPECT_EQ(abstract_image(img, o).error().code, ErrorCode::Argument);
  o = {};
  o.despeckle = 0;
  EXPECT_EQ(abstract_image(img, o).error().code, ErrorCode::Argument);
  EXPECT_EQ(abstract_image(Image{}, {}).error().code, ErrorCode::Argument);
  auto s = extract_structure(img, {});  // no gradients
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(abstract_structure(img, *s, {}).error().code, ErrorCode::Argument);
  LineDrawingOptions l;
  l.min_width = 0;
  EXPECT_EQ(line_drawing_svg(*s, l).error().code, ErrorCode::Argument);
}

TEST(AbstractLines, SvgStrokeWidthFollowsLifetime) {
  NEED_FRUITS();
  const auto& F = fruits();
  auto svg = line_drawing_svg(F.s, {});
  ASSERT_TRUE(svg.ok());
  const std::regex re("stroke-width=\"([0-9.]+)\"");
  double lo = 1e9, hi = 0;
  int n = 0;
  for (std::sregex_iterator it(svg->begin(), svg->end(), re), end; it != end; ++it, ++n) {
    const double v = std::stod((*it)[1]);
    lo = std::min(lo, v), hi = std::max(hi, v);
  }
  EXPECT_GT(n, 200);
  EXPECT_NEAR(lo, 0.35, 1e-9);
  EXPECT_NEAR(hi, 4.0, 1e-9) << "edges living through all 30 scales get the full width";
  LineDrawingOptions l;
  l.level = 20;
  auto fewer = line_drawing_svg(F.s, l);
  ASSERT_TRUE(fewer.ok());
  EXPECT_LT(fewer->size(), svg->size() / 2);
}

TEST(AbstractCli, AllModesAndTheLineDrawingRendersInRsvg) {
  Image img;
  if (!photo("fruits.jpg", &img)) GTEST_SKIP() << "fruits.jpg not found";
  const auto in = (dcurves::testing::opencv_data_dir() / "fruits.jpg").string();
  const auto dir = dcurves::testing::temp_dir();
  const std::string cli = quote(dcurves::testing::cli_path().string());
  std::string log;
  // Mask: white left half.
  Image mask = make(64, 48, [](double x, double, float* p) { p[0] = p[1] = p[2] = x < 32; });
  ASSERT_TRUE(write_image(mask, (dir / "mask.png").string()).ok());
  for (const std::string& args :
       {" --level 10 -o " + quote((dir / "d.png").string()),
        " --mode shape --no-reblur -o " + quote((dir / "s.png").string()),
        " --level 20 --mask " + quote((dir / "mask.png").string()) + " --histogram -o " +
            quote((dir / "m.png").string()),
        " --mode lines --level 5 -o " + quote((dir / "l.svg").string())}) {
    ASSERT_EQ(dcurves::testing::run_command(cli + " abstract -q " + quote(in) + args, &log), 0) << log;
  }
  for (const char* f : {"d.png", "s.png", "m.png"}) {
    auto r = read_image((dir / f).string());
    ASSERT_TRUE(r.ok()) << f;
    EXPECT_EQ(r->width, img.width);
    EXPECT_GT(rtest::psnr(*r, img), 15.0) << f;
  }
  // Wrong extensions are refused before any work.
  EXPECT_EQ(dcurves::testing::run_command(cli + " abstract " + quote(in) + " --mode lines -o x.png", &log), 1);
  EXPECT_EQ(dcurves::testing::run_command(cli + " abstract " + quote(in) + " -o x.svg", &log), 1);
  if (!dcurves::testing::have_program("rsvg-convert")) GTEST_SKIP() << "rsvg-convert not installed";
  const auto png = (dir / "l.png").string();
  ASSERT_EQ(dcurves::testing::run_command("rsvg-convert -o " + quote(png) + " " +
                                              quote((dir / "l.svg").string()),
                                          &log),
            0)
      << log;
  auto r = read_image(png);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->width, img.width);
  std::size_t dark = 0, white = 0;
  for (std::size_t k = 0; k < r->rgb.size(); k += 3) {
    dark += r->rgb[k] < 0.3f;
    white += r->rgb[k] > 0.95f;
  }
  const double n = double(r->rgb.size() / 3);
  std::printf("line drawing: %.1f%% dark, %.1f%% white pixels\n", 100 * dark / n, 100 * white / n);
  EXPECT_GT(dark, n * 0.02);
  EXPECT_GT(white, n * 0.4);
}
