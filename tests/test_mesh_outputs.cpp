// SPDX-License-Identifier: GPL-3.0-or-later
// Mesh outputs (include/dcurves/mesh/outputs.h): the rasterizer on meshes
// built by hand (ramps, fans, slivers), apply_blur, the PDF (pdfinfo,
// pdftoppm) and plain-SVG (rsvg-convert) exports, then end to end on the
// peer samples with build_mesh, and the CLI.
#include "../mesh/raster_mesh.h"
#include "test_raster_util.h"
#include "testing.h"

#include <dcurves/format/io.h>
#include <dcurves/mesh/mesh.h>
#include <dcurves/mesh/outputs.h>
#include <dcurves/image/image_io.h>
#include <dcurves/raster/render.h>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <chrono>
#include <functional>
#include <random>
#include <regex>

namespace dcurves {
namespace {

namespace dt = dcurves::testing;
using rtest::max_diff;
using rtest::psnr;
using rtest::write_diff;

// Adds triangle (a, b, c), reordered to positive orientation (y down).
void add_tri(Mesh& m, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  const Vec2 p = m.positions[a], q = m.positions[b], r = m.positions[c];
  const double cr = (q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x);
  if (cr < 0) std::swap(b, c);
  m.triangles.push_back({a, b, c});
}

std::uint32_t add_vertex(Mesh& m, Vec2 p, Rgb c, float sigma = 0) {
  m.positions.push_back(p);
  m.colors.push_back(c);
  m.sigma.push_back(sigma);
  return std::uint32_t(m.positions.size() - 1);
}

// A regular nx x ny grid over the canvas, each cell split along a diagonal
// (alternating), vertex attributes from f; jitter moves interior vertices.
Mesh grid_mesh(double w, double h, int nx, int ny, const std::function<Rgb(Vec2)>& f,
               const std::function<float(Vec2)>& sigma = {}, double jitter = 0) {
  Mesh m;
  m.canvas = {w, h};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  for (int i = 0; i <= ny; ++i)
    for (int j = 0; j <= nx; ++j) {
      Vec2 p(w * j / nx, h * i / ny);
      if (jitter > 0 && i > 0 && i < ny && j > 0 && j < nx) p += Vec2(u(rng) * w / nx, u(rng) * h / ny);
      add_vertex(m, p, f(p), sigma ? sigma(p) : 0.f);
    }
  auto id = [&](int i, int j) { return std::uint32_t(i * (nx + 1) + j); };
  for (int i = 0; i < ny; ++i)
    for (int j = 0; j < nx; ++j) {
      if ((i + j) % 2) {
        add_tri(m, id(i, j), id(i, j + 1), id(i + 1, j + 1));
        add_tri(m, id(i, j), id(i + 1, j + 1), id(i + 1, j));
      } else {
        add_tri(m, id(i, j), id(i, j + 1), id(i + 1, j));
        add_tri(m, id(i, j + 1), id(i + 1, j + 1), id(i + 1, j));
      }
    }
  return m;
}

Rgb ramp(Vec2 p) { return Rgb(p.x / 64, p.y / 48, 0.25 + (p.x - p.y) / 200); }

// Slivers: a fan of n thin triangles from the top edge to one apex, closed
// by two triangles to the bottom corners.
Mesh sliver_mesh(int n, Vec2 apex) {
  Mesh m;
  m.canvas = {100, 100};
  const auto b = add_vertex(m, apex, Rgb(1, 0, 0));
  for (int k = 0; k <= n; ++k) add_vertex(m, Vec2(100.0 * k / n, 0), Rgb(double(k) / n, 1, 0));
  const auto bl = add_vertex(m, Vec2(0, 100), Rgb(0, 0, 1)), br = add_vertex(m, Vec2(100, 100), Rgb(0, 1, 1));
  for (int k = 0; k < n; ++k) add_tri(m, 1 + k, 2 + k, b);
  add_tri(m, 1, b, bl);
  add_tri(m, b, br, bl);
  add_tri(m, 1 + n, br, b);
  return m;
}

void expect_covered_once(const Mesh& m, int W, int H, const char* what) {
  auto c = meshout::coverage_count(m, W, H, std::nullopt, 3);
  ASSERT_TRUE(c.ok()) << c.error().to_string();
  std::size_t zero = 0, many = 0;
  for (auto v : *c) zero += v == 0, many += v > 1;
  EXPECT_EQ(zero, 0u) << what << " " << W << "x" << H << ": uncovered pixel centres";
  EXPECT_EQ(many, 0u) << what << " " << W << "x" << H << ": centres covered twice";
}

Image read_png(const std::string& path) {
  Image img;
  auto in = OIIO::ImageInput::open(path);
  EXPECT_TRUE(in) << path << ": " << OIIO::geterror();
  if (!in) return img;
  const OIIO::ImageSpec& s = in->spec();
  img.width = s.width;
  img.height = s.height;
  std::vector<float> all(std::size_t(s.width) * s.height * s.nchannels);
  EXPECT_TRUE(in->read_image(0, 0, 0, s.nchannels, OIIO::TypeDesc::FLOAT, all.data()));
  img.rgb.resize(std::size_t(s.width) * s.height * 3);
  for (std::size_t p = 0; p < std::size_t(s.width) * s.height; ++p)
    for (int c = 0; c < 3; ++c) img.rgb[3 * p + c] = all[p * s.nchannels + std::min(c, s.nchannels - 1)];
  return img;
}

// pdftoppm at 72 dpi: one page pixel per point.
Image render_pdf(const std::string& pdf, const dt::fs::path& dir) {
  const std::string base = (dir / "page").string();
  std::string log;
  EXPECT_EQ(dt::run_command("pdftoppm -r 72 -png -singlefile " + dt::quote(pdf) + " " + dt::quote(base), &log), 0)
      << log;
  return read_png(base + ".png");
}

Image render_svg(const std::string& svg, const dt::fs::path& dir) {
  const std::string png = (dir / "svg.png").string();
  std::string log;
  EXPECT_EQ(dt::run_command("rsvg-convert -b white -o " + dt::quote(png) + " " + dt::quote(svg), &log), 0) << log;
  return read_png(png);
}

// Every xref entry points at "N 0 obj", and startxref at "xref".
void expect_valid_xref(const std::string& pdf) {
  const auto sx = pdf.rfind("startxref\n");
  ASSERT_NE(sx, std::string::npos);
  const std::size_t xref = std::stoul(pdf.substr(sx + 10));
  ASSERT_EQ(pdf.compare(xref, 5, "xref\n"), 0);
  std::size_t pos = pdf.find('\n', xref + 5) + 1;  // after "0 N"
  const int n = std::stoi(pdf.substr(pdf.find(' ', xref + 5) + 1));
  ASSERT_EQ(pdf.compare(pos, 20, "0000000000 65535 f \n"), 0);
  for (int k = 1; k < n; ++k) {
    const std::string e = pdf.substr(pos + 20 * k, 20);
    ASSERT_EQ(e.size(), 20u);
    ASSERT_EQ(e.substr(10), " 00000 n \n");
    const std::size_t off = std::stoul(e.substr(0, 10));
    const std::string head = std::to_string(k) + " 0 obj";
    EXPECT_EQ(pdf.compare(off, head.size(), head), 0) << "object " << k;
  }
}

// ---------------------------------------------------------------- rasterizer

TEST(MeshRaster, ReproducesLinearRampExactly) {
  const Mesh m = grid_mesh(64, 48, 16, 12, ramp, [](Vec2 p) { return float(p.x / 32); });
  for (auto [W, H] : {std::pair{64, 48}, {128, 96}, {50, 37}, {640, 480}}) {
    auto r = rasterize_mesh(m, W, H);
    ASSERT_TRUE(r.ok()) << r.error().to_string();
    double err = 0, serr = 0;
    for (int i = 0; i < H; ++i)
      for (int j = 0; j < W; ++j) {
        const Vec2 p((j + 0.5) * 64 / W, (i + 0.5) * 48 / H);
        const Rgb e = ramp(p);
        for (int c = 0; c < 3; ++c) err = std::max(err, std::abs(r->image.pixel(i, j)[c] - e[c]));
        serr = std::max(serr, std::abs(r->sigma[std::size_t(i) * W + j] - p.x / 32));
      }
    // Vertices on the 1/256 px grid (W a multiple of 16) are exact; others
    // snap to it, which moves the ramp by at most slope/512 per axis.
    const bool exact = W % 16 == 0;
    EXPECT_LT(err, exact ? 1e-6 : 1e-4) << W << "x" << H;
    EXPECT_LT(serr, exact ? 1e-5 : 5e-4) << W << "x" << H;
  }
}

TEST(MeshRaster, EveryCentreCoveredOnceBySlivers) {
  // Apex on a pixel centre at 100 px; edges through many centres.
  for (int n : {10, 333, 1000, 4096})
    for (int W : {100, 257, 1000}) expect_covered_once(sliver_mesh(n, Vec2(37.5, 99.5)), W, W, "slivers");
  // Grids whose edges pass exactly through pixel centres, and jittered ones.
  auto zero = [](Vec2) { return Rgb(0); };
  for (int W : {64, 128, 100, 333}) {
    expect_covered_once(grid_mesh(64, 64, 32, 32, zero), W, W, "grid");
    expect_covered_once(grid_mesh(64, 64, 40, 40, zero, {}, 0.15), W, W, "jittered grid");
  }
  // A fan around a centre exactly on a pixel centre.
  Mesh fan;
  fan.canvas = {32, 32};
  const auto c = add_vertex(fan, Vec2(16.5, 16.5), Rgb(1));
  std::vector<std::uint32_t> ring;
  for (double x : {0, 8, 16, 24, 32}) ring.push_back(add_vertex(fan, Vec2(x, 0), Rgb(0)));
  for (double y : {8, 16, 24, 32}) ring.push_back(add_vertex(fan, Vec2(32, y), Rgb(0)));
  for (double x : {24, 16, 8, 0}) ring.push_back(add_vertex(fan, Vec2(x, 32), Rgb(0)));
  for (double y : {24, 16, 8}) ring.push_back(add_vertex(fan, Vec2(0, y), Rgb(0)));
  for (std::size_t k = 0; k < ring.size(); ++k) add_tri(fan, c, ring[k], ring[(k + 1) % ring.size()]);
  for (int W : {32, 64, 31}) expect_covered_once(fan, W, W, "fan");
  auto r = rasterize_mesh(fan, 32, 32);
  ASSERT_TRUE(r.ok());
  EXPECT_FLOAT_EQ(r->image.pixel(16, 16)[0], 1.f);  // the apex pixel takes the apex colour
}

TEST(MeshRaster, ThreadsDoNotChangeTheImage) {
  const Mesh m = grid_mesh(64, 48, 20, 15, ramp, {}, 0.4);
  auto a = rasterize_mesh(m, 301, 227, std::nullopt, 1);
  auto b = rasterize_mesh(m, 301, 227, std::nullopt, 7);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->image.rgb, b->image.rgb);
  EXPECT_EQ(a->sigma, b->sigma);
}

TEST(MeshRaster, ViewportIsTheSameGridWindow) {
  const Mesh m = grid_mesh(64, 48, 16, 12, ramp, {}, 0.4);
  auto full = rasterize_mesh(m, 256, 192);
  auto win = rasterize_mesh(m, 40, 24, Viewport{10, 6, 10, 6});
  ASSERT_TRUE(full.ok() && win.ok());
  double err = 0;
  for (int i = 0; i < 24; ++i)
    for (int j = 0; j < 40; ++j)
      for (int c = 0; c < 3; ++c)
        err = std::max(err, double(std::abs(win->image.pixel(i, j)[c] - full->image.pixel(i + 24, j + 40)[c])));
  EXPECT_LT(err, 1e-5);
}

// A reused buffer (the in-place overload) gives the same image as a fresh
// one, including 0 where no triangle covers a pixel (a viewport beyond the
// canvas), whatever the buffer held before.
TEST(MeshRaster, ReusedBufferEqualsFreshOne) {
  const Mesh m = grid_mesh(64, 48, 16, 12, ramp, {}, 0.4);
  const Viewport beyond{-16, -8, 96, 64};
  auto fresh = rasterize_mesh(m, 96, 64, beyond);
  ASSERT_TRUE(fresh.ok());
  MeshRaster reused;
  reused.image.width = 96;
  reused.image.height = 64;
  reused.image.rgb.assign(96 * 64 * 3, 7.f);  // garbage from an earlier frame
  reused.sigma.assign(96 * 64, 7.f);
  ASSERT_TRUE(rasterize_mesh(m, 96, 64, reused, beyond).ok());
  EXPECT_EQ(reused.image.rgb, fresh->image.rgb);
  EXPECT_EQ(reused.sigma, fresh->sigma);
  EXPECT_EQ(reused.image.pixel(0, 0)[0], 0.f);  // outside the canvas
  EXPECT_GT(reused.image.pixel(32, 48)[1], 0.f);
}

TEST(MeshRaster, ErrorsAreValues) {
  Mesh m = grid_mesh(8, 8, 2, 2, ramp);
  EXPECT_EQ(rasterize_mesh(m, 0, 8).error().code, ErrorCode::Argument);
  EXPECT_EQ(rasterize_mesh(m, 8, 8, Viewport{0, 0, 0, 1}).error().code, ErrorCode::Argument);
  EXPECT_EQ(rasterize_mesh(m, 8, 8, std::nullopt, -1).error().code, ErrorCode::Argument);
  Mesh bad = m;
  bad.triangles[0][1] = 999;
  EXPECT_EQ(rasterize_mesh(bad, 8, 8).error().code, ErrorCode::Argument);
  bad = m;
  bad.sigma.pop_back();
  EXPECT_EQ(rasterize_mesh(bad, 8, 8).error().code, ErrorCode::Argument);
  EXPECT_EQ(write_mesh_pdf(bad).error().code, ErrorCode::Argument);
  EXPECT_EQ(write_mesh_svg(bad).error().code, ErrorCode::Argument);
  EXPECT_EQ(rasterize_mesh(m, 8, 8, Viewport{0, 0, 1e-6, 1e-6}).error().code, ErrorCode::Limit);
}

// ---------------------------------------------------------------- blur

TEST(MeshRender, ApplyBlurMatchesRenderBlur) {
  // A sharp vertical edge with constant sigma 2: apply_blur against the
  // raster renderer's blur step on the same edge (a curve with sigma 2).
  Document d = rtest::doc_of(64, 32, {rtest::line({32, -1}, {32, 33}, Rgb(1, 0, 0), Rgb(0, 0, 1), 2)});
  RenderOptions o;
  auto sharp = render(d, [&] { auto q = o; q.blur = false; return q; }());
  auto blurred = render(d, o);
  ASSERT_TRUE(sharp.ok() && blurred.ok());
  Image img = *sharp;
  // The render's blur map is 2 everywhere (a single curve, Laplace).
  ASSERT_TRUE(apply_blur(img, std::vector<float>(64 * 32, 2.f)).ok());
  EXPECT_LT(max_diff(img, *blurred), 2e-3);
  Image same = *sharp;
  ASSERT_TRUE(apply_blur(same, std::vector<float>(64 * 32, 0.f)).ok());
  EXPECT_EQ(same.rgb, sharp->rgb);
  EXPECT_EQ(apply_blur(same, std::vector<float>(5, 1.f)).error().code, ErrorCode::Argument);
  EXPECT_EQ(apply_blur(same, std::vector<float>(64 * 32, -1.f)).error().code, ErrorCode::Argument);
}

TEST(MeshRender, ViewportWithBlurMatchesFullRender) {
  // A vertical step in colour with sigma 1.5 canvas px everywhere.
  Mesh m;
  m.canvas = {32, 32};
  for (int side = 0; side < 2; ++side)
    for (double y : {0.0, 32.0})
      for (double x : side ? std::vector<double>{16, 32} : std::vector<double>{0, 16})
        add_vertex(m, Vec2(x, y), side ? Rgb(1, 1, 0) : Rgb(0, 0, 1), 1.5f);
  for (std::uint32_t b : {0u, 4u}) {
    add_tri(m, b, b + 1, b + 2);
    add_tri(m, b + 1, b + 3, b + 2);
  }
  RenderOptions o;
  o.width = 128;
  auto full = render_mesh(m, o);
  o.width = 32;
  o.viewport = Viewport{12, 8, 8, 8};
  auto win = render_mesh(m, o);
  ASSERT_TRUE(full.ok() && win.ok()) << (full.ok() ? win.error() : full.error()).to_string();
  double err = 0;
  for (int i = 0; i < 32; ++i)
    for (int j = 0; j < 32; ++j)
      for (int c = 0; c < 3; ++c)
        err = std::max(err, double(std::abs(win->pixel(i, j)[c] - full->pixel(i + 32, j + 48)[c])));
  EXPECT_LT(err, 0.01);
  // Blurred: the edge is soft (value half-way on the edge itself).
  EXPECT_GT(full->pixel(64, 60)[2], 0.6);
  EXPECT_LT(full->pixel(64, 60)[2], 0.95);
}

// ---------------------------------------------------------------- PDF

TEST(MeshPdf, ParsesAndRendersLikeTheRaster) {
  if (!dt::have_program("pdftoppm") || !dt::have_program("pdfinfo")) GTEST_SKIP() << "poppler-utils absent";
  const dt::fs::path dir = dt::temp_dir();
  const Mesh m = grid_mesh(160, 120, 12, 9,
                           [](Vec2 p) {
                             return Rgb(0.5 + 0.5 * std::sin(p.x / 25), 0.5 + 0.5 * std::cos(p.y / 20),
                                        0.3 + 0.002 * p.x);
                           },
                           {}, 0.35);
  for (bool compress : {true, false}) {
    PdfOptions po;
    po.compress = compress;
    auto pdf = write_mesh_pdf(m, po);
    ASSERT_TRUE(pdf.ok()) << pdf.error().to_string();
    expect_valid_xref(*pdf);
    const std::string path = (dir / "grid.pdf").string();
    ASSERT_TRUE(write_file_atomic(path, *pdf).ok());
    std::string info;
    ASSERT_EQ(dt::run_command("pdfinfo " + dt::quote(path), &info), 0) << info;
    EXPECT_TRUE(std::regex_search(info, std::regex("Page size: +160 x 120 pts"))) << info;
    EXPECT_EQ(info.find("Syntax"), std::string::npos) << info;
    Image page = render_pdf(path, dir);
    ASSERT_EQ(page.width, 160);
    ASSERT_EQ(page.height, 120);
    auto ras = rasterize_mesh(m, 160, 120);
    ASSERT_TRUE(ras.ok());
    const double p = psnr(page, ras->image);
    EXPECT_GE(p, 40.0) << write_diff(page, ras->image, dir, "grid-pdf");
    std::printf("PDF (grid mesh, %s) vs raster: PSNR %.1f dB\n", compress ? "flate" : "plain", p);
  }
}

TEST(MeshPdf, LargeCanvasScalesThePage) {
  if (!dt::have_program("pdfinfo")) GTEST_SKIP() << "poppler-utils absent";
  const dt::fs::path dir = dt::temp_dir();
  auto pdf = write_mesh_pdf(grid_mesh(30000, 100, 3, 1, ramp));
  ASSERT_TRUE(pdf.ok());
  const std::string path = (dir / "wide.pdf").string();
  ASSERT_TRUE(write_file_atomic(path, *pdf).ok());
  std::string info;
  ASSERT_EQ(dt::run_command("pdfinfo " + dt::quote(path), &info), 0) << info;
  EXPECT_TRUE(std::regex_search(info, std::regex("Page size: +14400 x 48 pts"))) << info;
}

// ---------------------------------------------------------------- SVG

TEST(MeshSvg, RendersLikeTheRaster) {
  if (!dt::have_program("rsvg-convert")) GTEST_SKIP() << "rsvg-convert absent";
  const dt::fs::path dir = dt::temp_dir();
  const Mesh m = grid_mesh(160, 120, 12, 9,
                           [](Vec2 p) {
                             return Rgb(0.5 + 0.5 * std::sin(p.x / 25), 0.5 + 0.5 * std::cos(p.y / 20), 0.3);
                           },
                           {}, 0.35);
  MeshSvgOptions so;
  so.max_split = 6;  // a coarse mesh: split triangles
  auto svg = write_mesh_svg(m, so);
  ASSERT_TRUE(svg.ok()) << svg.error().to_string();
  EXPECT_EQ(svg->find("dcv:"), std::string::npos);
  const std::string path = (dir / "grid.mesh.svg").string();
  ASSERT_TRUE(write_file_atomic(path, *svg).ok());
  Image img = render_svg(path, dir);
  ASSERT_EQ(img.width, 160);
  auto ras = rasterize_mesh(m, 160, 120);
  ASSERT_TRUE(ras.ok());
  const double p = psnr(img, ras->image);
  EXPECT_GE(p, 40.0) << write_diff(img, ras->image, dir, "grid-svg");
  std::printf("mesh SVG (grid mesh, %zu bytes) vs raster: PSNR %.1f dB\n", svg->size(), p);
}

// ---------------------------------------------------------------- peer samples

Result<Mesh> peer_mesh(const char* name, Document* doc_out = nullptr) {
  auto doc = load_document((dt::peer_samples_dir() / name).string());
  if (!doc) return doc.error();
  if (doc_out) *doc_out = *doc;
  return build_mesh(*doc);
}

// 4x4 box average (area-sampled comparison: forgives the one-pixel edge
// placement differences of point-sampled rasterizers).
Image down4(const Image& a) { return rtest::downsample2(rtest::downsample2(a)); }

// The whole FEM renderer (render_mesh: mesh raster, then the blur step) against
// the multigrid renderer, both with blur, 512 px wide, on every peer file.
// As in test_mesh_build.cpp's MeshPeer.SolveMatchesMultigrid (which explains
// the differences), the check uses the raster renderer's offset d = 1 output
// px, its closest approximation of the FEM's colours fixed on the curve, and
// reports the default d = 3. Blur hides part of the sharp-edge differences
// (each side's step vs the raster's 2d px ramp) but also adds one: the FEM
// interpolates sigma linearly over its triangles, the raster diffuses it
// from its d px sources; the blurred images agree a little better than the
// sharp ones (fish 39.9 vs 37.8 dB at d = 1).
TEST(MeshPeer, RenderFemMatchesMultigrid) {
  if (dt::peer_samples_dir().empty()) GTEST_SKIP() << "peer samples absent";
  for (const char* name : {"zephyr.xml", "lady_bug.xml", "poivron.xml", "face.xml", "fish.xml"}) {
    Document doc;
    auto m = peer_mesh(name, &doc);
    ASSERT_TRUE(m.ok()) << m.error().to_string();
    RenderOptions o;
    o.width = 512;
    auto fem = render_mesh(*m, o);
    ASSERT_TRUE(fem.ok()) << fem.error().to_string();
    double p[2];
    for (int k = 0; k < 2; ++k) {
      RenderOptions om = o;
      om.offset = k == 0 ? 1 : 3;
      auto mg = render(doc, om);
      ASSERT_TRUE(mg.ok()) << mg.error().to_string();
      ASSERT_EQ(fem->width, mg->width);
      ASSERT_EQ(fem->height, mg->height);
      p[k] = psnr(*fem, *mg);
      if (k == 0) {
        EXPECT_GE(p[0], 30.0) << name << ": " << write_diff(*fem, *mg, dt::temp_dir(), std::string("fem-mg-") + name);
      }
    }
    std::printf("%s 512 px, blur: FEM vs multigrid PSNR %.2f dB (d = 1), %.2f dB (d = 3); %zu triangles\n", name,
                p[0], p[1], m->triangles.size());
  }
}

// The PDF export rendered by poppler (pdftoppm) against our FEM raster, both
// at 4 px per canvas px and box-averaged 4x4 to canvas size.
//
// Why not one pixel per point: poppler fills a type-4 shading with its own
// scan conversion, which paints a pixel from a triangle that covers only
// part of it, while our rasterizer takes the triangle under the pixel
// centre. Both are single-sample rasterizations of the same picture, but
// along each sharp (sigma 0) curve the two sides' colours then swap pixels
// whenever the curve passes between a centre and a pixel edge: at 72 dpi
// fish reaches 34.1 dB but zephyr (many high-contrast lines) only 24.1 dB,
// and -aa no / -aaVector no change nothing (the Gouraud fill is never
// anti-aliased). Rendering both at 4x and area-averaging compares the same
// sampling (4x4 point samples per canvas pixel) on both sides, so a curve
// misplaced by one sample costs 1/16 of a pixel's jump instead of all of
// it, and the result converges to the exact area-coverage image; nothing is
// excluded. Measured (PDF colours fitted to the blurred raster, spec §18):
// 2x: zephyr 31.1, fish 40.7 dB; 4x: zephyr 37.5, fish 44.3 dB.
TEST(MeshPeer, PdfMatchesFemRaster) {
  if (dt::peer_samples_dir().empty()) GTEST_SKIP() << "peer samples absent";
  if (!dt::have_program("pdftoppm")) GTEST_SKIP() << "poppler-utils absent";
  const dt::fs::path dir = dt::temp_dir();
  for (const char* name : {"fish.xml", "zephyr.xml"}) {
    auto m = peer_mesh(name);
    ASSERT_TRUE(m.ok()) << m.error().to_string();
    auto pdf = write_mesh_pdf(*m);
    ASSERT_TRUE(pdf.ok()) << pdf.error().to_string();
    const std::string path = (dir / "peer.pdf").string();
    ASSERT_TRUE(write_file_atomic(path, *pdf).ok());
    std::string log;
    ASSERT_EQ(dt::run_command("pdftoppm -r 288 -png -singlefile " + dt::quote(path) + " " +
                                  dt::quote((dir / "page4").string()), &log), 0) << log;
    Image page4 = read_png((dir / "page4.png").string());
    RenderOptions o4;
    o4.scale = 4;
    auto ras4 = render_mesh(*m, o4);
    ASSERT_TRUE(ras4.ok());
    ASSERT_EQ(page4.width, ras4->width);
    ASSERT_EQ(page4.height, ras4->height);
    const Image a = down4(page4), b = down4(*ras4);
    const double p = psnr(a, b);
    std::printf("%s: PDF (%zu bytes, %zu triangles) vs FEM raster, 4x area-sampled: PSNR %.1f dB\n", name,
                pdf->size(), m->triangles.size(), p);
    EXPECT_GE(p, 30.0) << name << " " << write_diff(a, b, dir, std::string("pdf-") + name);
  }
}

TEST(MeshPeer, SvgMatchesFemRaster) {
  if (dt::peer_samples_dir().empty()) GTEST_SKIP() << "peer samples absent";
  if (!dt::have_program("rsvg-convert")) GTEST_SKIP() << "rsvg-convert absent";
  const dt::fs::path dir = dt::temp_dir();
  auto m = peer_mesh("fish.xml");
  ASSERT_TRUE(m.ok()) << m.error().to_string();
  auto svg = write_mesh_svg(*m);
  ASSERT_TRUE(svg.ok());
  const std::string path = (dir / "fish.mesh.svg").string();
  ASSERT_TRUE(write_file_atomic(path, *svg).ok());
  Image img = render_svg(path, dir);
  auto ras = render_mesh(*m, {});
  ASSERT_TRUE(ras.ok());
  ASSERT_EQ(img.width, ras->width);
  const double p = psnr(img, *ras);
  EXPECT_GE(p, 35.0) << write_diff(img, *ras, dir, "fish-svg");
  std::printf("fish.mesh.svg: %zu bytes, %zu triangles (drawn twice), rsvg vs FEM raster PSNR %.1f dB\n",
              svg->size(), m->triangles.size(), p);
}

// ---------------------------------------------------------------- CLI

int cli(const std::string& args, std::string* log) {
  return dt::run_command(dt::quote(dt::cli_path().string()) + " " + args, log);
}

TEST(MeshCli, RenderFemAndConvertToMeshFormats) {
  const dt::fs::path dir = dt::temp_dir();
  const std::string in = (dt::source_dir() / "samples" / "soft-shape.svg").string();
  std::string log;
  const std::string png = (dir / "fem.png").string();
  ASSERT_EQ(cli("render " + dt::quote(in) + " -o " + dt::quote(png) + " --renderer fem --width 200 -v", &log), 0)
      << log;
  EXPECT_NE(log.find("triangles"), std::string::npos) << log;
  Image img = read_png(png);
  EXPECT_EQ(img.width, 200);
  for (const char* ext : {".pdf", ".mesh.svg", ".mesh", ".MESH.SVG"}) {
    const std::string out = (dir / (std::string("out") + ext)).string();
    ASSERT_EQ(cli("convert " + dt::quote(in) + " " + dt::quote(out), &log), 0) << ext << ": " << log;
    const std::string text = dt::read_text(out);
    if (std::string(ext) == ".pdf") {
      EXPECT_EQ(text.rfind("%PDF-1.4", 0), 0u);
      if (dt::have_program("pdfinfo")) {
        EXPECT_EQ(dt::run_command("pdfinfo " + dt::quote(out), &log), 0) << log;
      }
    } else if (std::string(ext) == ".mesh") {
      EXPECT_EQ(text.rfind("dcurves-mesh 1", 0), 0u) << text.substr(0, 40);
    } else {
      EXPECT_NE(text.find("<svg"), std::string::npos);
      EXPECT_EQ(text.find("dcv:"), std::string::npos);  // plain SVG, not ours
    }
  }
  // Errors are named; nothing is left behind.
  EXPECT_EQ(cli("convert " + dt::quote(in) + " " + dt::quote((dir / "x.pdf").string()) + " --preview", &log), 1);
  EXPECT_NE(log.find("--preview"), std::string::npos) << log;
  EXPECT_EQ(cli("convert " + dt::quote((dir / "missing.svg").string()) + " " + dt::quote((dir / "y.pdf").string()), &log), 1);
  EXPECT_NE(log.find("missing.svg"), std::string::npos) << log;
  EXPECT_FALSE(dt::fs::exists(dir / "y.pdf"));
  EXPECT_EQ(cli("convert " + dt::quote(in) + " " + dt::quote((dir / "z.png").string()), &log), 1);
  EXPECT_NE(log.find(".pdf"), std::string::npos) << log;
}

}  // namespace
}  // namespace dcurves
