// SPDX-License-Identifier: GPL-3.0-or-later
// Least-squares colour stops (raster/colorfit.h): the linear model against
// render(), its adjoint by the dot-product test, recovery of known colours,
// and the contract (never worse, report, errors).
#include "test_raster_util.h"
#include "testing.h"

#include "colorfit_model.h"

#include <dcurves/format/io.h>
#include <dcurves/raster/colorfit.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace dcurves {
namespace {

namespace fs = std::filesystem;
using namespace rtest;

Result<Document> peer(const std::string& name) {
  const fs::path dir = testing::peer_samples_dir();
  if (dir.empty()) return make_error(ErrorCode::Io, "no peer samples");
  return load_document((dir / name).string());
}

Image from_planes(const raster::Planes& p, int W, int H) {
  Image img;
  img.width = W;
  img.height = H;
  img.rgb.resize(std::size_t(W) * H * 3);
  for (std::size_t q = 0; q < std::size_t(W) * H; ++q)
    for (int c = 0; c < 3; ++c) img.rgb[3 * q + c] = p[c][q];
  return img;
}

// Two curves in a small canvas: a closed circle and a line crossing near it,
// several stops each, one blurred.
Document small_doc() {
  Curve a = circle(Vec2(40, 32), 18, Rgb(0.9, 0.8, 0.2), Rgb(0.1, 0.3, 0.7), 1.5);
  a.left.push_back({0.5, Rgb(0.2, 0.9, 0.4)});
  a.right.push_back({0.7, Rgb(0.6, 0.1, 0.1)});
  Curve b = line(Vec2(5, 60), Vec2(75, 8), Rgb(0.3, 0.3, 0.3), Rgb(1.0, 0.9, 0.9));
  b.left.push_back({0.4, Rgb(0.8, 0.2, 0.9)});
  return doc_of(80, 64, {a, b});
}

TEST(ColorFit, ForwardModelIsTheRender) {
  for (bool blur : {false, true}) {
    const Document doc = small_doc();
    ColorFitOptions o;
    o.blur = blur;
    raster::ColorModel m(doc, 160, 128, o);  // 2x the canvas
    raster::Planes out;
    m.forward(m.colors(), out, 0.05 / 255);
    RenderOptions ro;
    ro.width = 160;
    ro.blur = blur;
    ro.tolerance = 0.05 / 255;
    auto ref = render(doc, ro);
    ASSERT_TRUE(ref);
    const Image got = from_planes(out, 160, 128);
    EXPECT_LT(max_diff(got, *ref), 0.2 / 255)
        << "blur " << blur << " " << write_diff(got, *ref, testing::temp_dir(), "forward");
  }
}

TEST(ColorFit, ForwardModelIsLinear) {
  const Document doc = small_doc();
  raster::ColorModel m(doc, 80, 64, {});
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1, 1);
  std::vector<double> x(3 * m.stops()), y(x.size()), xy(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] = U(rng);
    y[i] = U(rng);
    xy[i] = 2 * x[i] - 0.5 * y[i];
  }
  raster::Planes rx, ry, rxy;
  m.forward(x, rx, 1e-5);
  m.forward(y, ry, 1e-5);
  m.forward(xy, rxy, 1e-5);
  double err = 0;
  for (int c = 0; c < 3; ++c)
    for (std::size_t q = 0; q < rx[c].size(); ++q)
      err = std::max(err, double(std::fabs(rxy[c][q] - (2 * rx[c][q] - 0.5 * ry[c][q]))));
  EXPECT_LT(err, 1e-3);
}

// ⟨R x, y⟩ = ⟨x, Rᵀ y⟩ for random x, y. Without blur Rᵀ is exact (up to the
// solves); with blur its adjoint is approximated by the blur itself.
TEST(ColorFit, AdjointPassesTheDotProductTest) {
  for (bool blur : {false, true}) {
    const Document doc = small_doc();
    ColorFitOptions o;
    o.blur = blur;
    raster::ColorModel m(doc, 80, 64, o);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> U(-1, 1);
    std::vector<double> x(3 * m.stops());
    for (double& v : x) v = U(rng);
    raster::Planes y, rx;
    for (auto& p : y) {
      p.resize(80 * 64);
      for (float& v : p) v = float(U(rng));
    }
    m.forward(x, rx, 1e-6);
    std::vector<double> g;
    m.adjoint(y, g, 60);
    double lhs = 0, rhs = 0;
    for (int c = 0; c < 3; ++c)
      for (std::size_t q = 0; q < y[c].size(); ++q) lhs += double(rx[c][q]) * y[c][q];
    for (std::size_t i = 0; i < x.size(); ++i) rhs += x[i] * g[i];
    const double rel = std::fabs(lhs - rhs) / std::max(std::fabs(lhs), std::fabs(rhs));
    std::printf("blur %d: <Rx,y> = %.6f, <x,R'y> = %.6f, relative difference %.2e\n", blur, lhs,
                rhs, rel);
    // Measured: 4e-6 without blur, 4% with (the per-pixel blend of the
    // pyramid is not symmetric); the line search keeps the fit monotone.
    EXPECT_LT(rel, blur ? 0.1 : 1e-4) << "blur " << blur;
  }
}

// Colours known: render a peer file, scramble its stops, fit them back.
TEST(ColorFit, RecoversTheColoursOfAPeerFile) {
  auto doc = peer("lady_bug.xml");
  if (!doc) GTEST_SKIP() << "peer samples not found";
  RenderOptions ro;
  ro.width = 256;
  auto target = render(*doc, ro);
  ASSERT_TRUE(target);
  Document grey = *doc;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(0.3, 0.7);
  for (Curve& c : grey.curves) {
    for (ColorStop& s : c.left) s.color = Rgb(U(rng), U(rng), U(rng));
    for (ColorStop& s : c.right) s.color = Rgb(U(rng), U(rng), U(rng));
  }
  auto start = render(grey, ro);
  ASSERT_TRUE(start);
  ColorFitOptions o;
  o.iterations = 10;
  o.regularization = 0.01;
  ColorFitReport rep;
  auto fitted = fit_colors(grey, *target, o, &rep);
  ASSERT_TRUE(fitted) << fitted.error().to_string();
  auto back = render(*fitted, ro);
  ASSERT_TRUE(back);
  const double p0 = psnr(*start, *target), p1 = psnr(*back, *target);
  std::printf("lady_bug 256 px: scrambled %.2f dB, fitted %.2f dB (%d steps)\n", p0, p1, rep.iterations);
  EXPECT_GE(p1, 38.0) << write_diff(*back, *target, testing::temp_dir(), "recover");
  EXPECT_GE(p1, p0 + 10);
  // The report is the render's own error.
  double s = 0;
  for (std::size_t k = 0; k < back->rgb.size(); ++k) {
    const double d = back->rgb[k] - target->rgb[k];
    s += d * d;
  }
  EXPECT_NEAR(rep.rms_after, std::sqrt(s / back->rgb.size()), 0.5 / 255);
  EXPECT_EQ(fitted->curves.size(), grey.curves.size());
  for (std::size_t k = 0; k < grey.curves.size(); ++k) {
    EXPECT_EQ(fitted->curves[k].points, grey.curves[k].points);
    EXPECT_EQ(fitted->curves[k].blur, grey.curves[k].blur);
    ASSERT_EQ(fitted->curves[k].left.size(), grey.curves[k].left.size());
    for (const ColorStop& st : fitted->curves[k].left)
      for (int c = 0; c < 3; ++c) EXPECT_TRUE(st.color[c] >= 0 && st.color[c] <= 1);
  }
}

TEST(ColorFit, NeverWorseThanTheGivenColours) {
  // Already exact colours: the fit cannot improve, and must not get worse.
  const Document doc = small_doc();
  RenderOptions ro;
  auto target = render(doc, ro);
  ASSERT_TRUE(target);
  ColorFitReport rep;
  auto fitted = fit_colors(doc, *target, {}, &rep);
  ASSERT_TRUE(fitted);
  EXPECT_LE(rep.rms_after, rep.rms_before + 1e-9);
  EXPECT_LT(rep.rms_before, 0.2 / 255);
  auto back = render(*fitted, ro);
  ASSERT_TRUE(back);
  EXPECT_GE(psnr(*back, *target), 50.0);
}

TEST(ColorFit, ZeroIterationsKeepsTheColours) {
  const Document doc = small_doc();
  auto target = render(doc, {});
  ASSERT_TRUE(target);
  ColorFitOptions o;
  o.iterations = 0;
  auto same = fit_colors(doc, *target, o);
  ASSERT_TRUE(same);
  for (std::size_t k = 0; k < doc.curves.size(); ++k) {
    EXPECT_EQ(same->curves[k].left, doc.curves[k].left);
    EXPECT_EQ(same->curves[k].right, doc.curves[k].right);
  }
}

TEST(ColorFit, BadInputsAreErrors) {
  const Document doc = small_doc();
  auto e = fit_colors(doc, Image{});
  ASSERT_FALSE(e);
  EXPECT_EQ(e.error().code, ErrorCode::Argument);
  auto target = render(doc, {});
  ASSERT_TRUE(target);
  ColorFitOptions o;
  o.iterations = -1;
  auto b = fit_colors(doc, *target, o);
  ASSERT_FALSE(b);
  EXPECT_EQ(b.error().code, ErrorCode::Argument);
  o = {};
  o.regularization = -1;
  EXPECT_FALSE(fit_colors(doc, *target, o));
  Document bad = doc;
  bad.curves[0].left.clear();  // invalid document
  EXPECT_FALSE(fit_colors(bad, *target));
  // No curve: returned as it is.
  Document empty = doc;
  empty.curves.clear();
  auto r = fit_colors(empty, *target);
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->curves.empty());
}

}  // namespace
}  // namespace dcurves
