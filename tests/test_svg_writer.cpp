// SPDX-License-Identifier: GPL-3.0-or-later
// The dcurves SVG writer: exact layout, options, escaping, the round-trip
// invariants, atomic file writes, and the golden files in tests/golden/.
#include <dcurves/format/animation.h>
#include <dcurves/format/svg.h>

#include "testing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <utility>

namespace dcurves {
namespace {

Document sample() {
  Document d;
  d.canvas = {512, 256.5};
  Curve a;
  a.id = "c0";
  a.points = {{10, 20}, {30, 40}, {50, 60}, {10, 20}};
  a.closed = true;
  a.left = {{0, {1, 0, 0}}, {1, {0, 1, 0}}};
  a.right = {{0, {0, 0, 1}}};
  a.blur = {{0, 0}, {1, 2.5}};
  a.lifetime = 13;
  Curve b;
  b.id = "c1";
  b.points = {{0.123456, -1}, {1, 1}, {2, 2}, {3, 3}, {4, 4}, {5, 5}, {6.00004, 6.00006}};
  b.left = {{0, {0.5, 0.25, 1.0 / 3}}};
  b.right = {{0.25, {0, 0, 0}}, {0.75, {1, 1, 1}}};
  d.curves = {a, b};
  return d;
}

// The layout, with numbers rounded on request (4 decimals for coordinates,
// 6 for the rest; the canvas size stays exact).
TEST(SvgWriter, ExactLayout) {
  Document d = sample();
  d.preview = Preview{"image/png", {'a', 'b', 'c'}};
  SvgWriteOptions rounded;
  rounded.coord_precision = 4;
  rounded.attr_precision = 6;
  const std::string want =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" "
      "xmlns:dcv=\"urn:dcurves:diffusion-curves\" dcv:version=\"1.2\" dcv:space=\"srgb\" "
      "width=\"512\" height=\"256.5\" viewBox=\"0 0 512 256.5\">\n"
      "  <image dcv:role=\"preview\" x=\"0\" y=\"0\" width=\"512\" height=\"256.5\" "
      "preserveAspectRatio=\"none\" xlink:href=\"data:image/png;base64,YWJj\"/>\n"
      "  <g fill=\"none\" stroke-linecap=\"round\" stroke-linejoin=\"round\">\n"
      "    <path dcv:id=\"c0\" d=\"M 10,20 C 30,40 50,60 10,20 Z\" dcv:left=\"0 #ff0000;1 #00ff00\" "
      "dcv:right=\"0 #0000ff\" dcv:blur=\"0 0;1 2.5\" dcv:lifetime=\"13\" dcv:witness=\"0 0\" "
      "stroke=\"#404080\" "
      "stroke-width=\"1\"/>\n"
      "    <path dcv:id=\"c1\" d=\"M 0.1235,-1 C 1,1 2,2 3,3 4,4 5,5 6,6.0001\" "
      "dcv:left=\"0 color(srgb 0.5 0.25 0.333333)\" dcv:right=\"0.25 #000000;0.75 #ffffff\" "
      "dcv:witness=\"-0.029829 -0.0021\" stroke=\"#80606a\" stroke-width=\"1\"/>\n"
      "  </g>\n"
      "</svg>\n";
  EXPECT_EQ(write_svg(d, rounded), want);
  // By default every number is exact: only the awkward ones change, and the
  // witness, of the geometry as written (spec §5.6).
  std::string exact = want;
  for (auto [from, to] : {std::pair<std::string, std::string>{"M 0.1235,-1", "M 0.123456,-1"},
                          {"6,6.0001", "6.00004,6.00006"}, {"0.333333)", "0.3333333333333333)"},
                          {"-0.029829 -0.0021", "-0.02983 -0.0021"}}) {
    ASSERT_NE(exact.find(from), std::string::npos) << from;
    exact.replace(exact.find(from), from.size(), to);
  }
  EXPECT_EQ(write_svg(d), exact);
}

// The values of the issue: width 0.00004 was written "0" (a file the reader
// rejects), keyframe times 1.0000001 and 1.0000002 both "1". Exact numbers
// read back as the same document, bit for bit, for extreme values too.
TEST(SvgWriter, ExactNumbersReadBackBitForBit) {
  const double denorm = std::numeric_limits<double>::denorm_min();
  Document d = sample();
  d.canvas = {0.00004, 65536};
  Curve& c = d.curves[1];
  c.points = {{-0.0, 1e7}, {-1e7, 1e-300}, {denorm, 3 * denorm}, {1e7 / 3, 0.1 + 0.2},
              {123.456789012345678, -9.87654321e-7}, {2.5e-8, 1e6 + 1e-9}, {0.00004, -0.00004}};
  c.left = {{0, {0.1 + 0.2, 1.0 / 255, 1 - 1e-16}}, {1.0 / 3, {denorm, 0.5, 1}}, {1 - 1e-16, {0, 0, 0}}};
  c.right = {{0, {128.0 / 255, 1.0 / 7, 0}}};
  c.blur = {{0, 1e-300}, {1e-9, 1e7}, {1, 1.0 / 3}};
  c.lifetime = 1e300;
  for (const SvgWriteOptions& opt : {SvgWriteOptions{}, [] {
         SvgWriteOptions o;
         o.fallback_strokes = false;
         return o;
       }()}) {
    const std::string w = write_svg(d, opt);
    auto r = read_svg(w);
    ASSERT_TRUE(r.ok()) << r.error().to_string() << "\n" << w;
    EXPECT_EQ(*r, d) << w;
    EXPECT_EQ(write_svg(*r, opt), w);
  }
  // Rounded output keeps the canvas exact, so it still reads back.
  SvgWriteOptions rounded;
  rounded.coord_precision = 4;
  rounded.attr_precision = 6;
  auto r = read_svg(write_svg(d, rounded));
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  EXPECT_EQ(r->canvas, d.canvas);
}

TEST(SvgWriter, KeyframeTimesReadBackExactly) {
  Animation a;
  a.canvas = {0.00004, 10};
  for (double t : {0.0, 1.0000001, 1.0000002, 1e300}) {
    Keyframe k;
    k.time = t;
    k.curves = sample().curves;
    k.easing = Easing{Easing::CubicBezier, 1.0 / 3, -1e-7, 0.9999999, 2.0 / 3};
    a.keyframes.push_back(k);
  }
  for (int precision : {-1, 6}) {
    SvgWriteOptions opt;
    opt.attr_precision = precision;
    const std::string w = write_animation(a, opt);
    auto r = read_animation(w);
    ASSERT_TRUE(r.ok()) << r.error().to_string() << "\n" << w;
    ASSERT_EQ(r->keyframes.size(), 4u);
    for (std::size_t k = 0; k < 4; ++k) EXPECT_EQ(r->keyframes[k].time, a.keyframes[k].time) << k;
    EXPECT_EQ(r->canvas, a.canvas);
    if (precision < 0) {
      EXPECT_EQ(r->keyframes[1].easing, a.keyframes[1].easing);
      EXPECT_EQ(r->keyframes[1].curves, a.keyframes[1].curves);
    }
  }
}

TEST(SvgWriter, Options) {
  Document d = sample();
  d.preview = Preview{"image/jpeg", {1, 2, 3}};
  SvgWriteOptions opt;
  opt.fallback_strokes = false;
  opt.embed_preview = false;
  opt.coord_precision = 1;
  opt.attr_precision = 2;
  std::string s = write_svg(d, opt);
  EXPECT_EQ(s.find("<image"), std::string::npos);
  EXPECT_EQ(s.find("stroke="), std::string::npos);
  EXPECT_NE(s.find("d=\"M 0.1,-1 C 1,1 2,2 3,3 4,4 5,5 6,6\""), std::string::npos) << s;
  // At 2 digits every value reads as some k/255 (1/255 < 0.01): hex.
  EXPECT_NE(s.find("dcv:left=\"0 #804055\""), std::string::npos) << s;
  d.curves[1].left[0].pos = 0.123456;
  EXPECT_NE(write_svg(d, opt).find("dcv:left=\"0.12 #804055\""), std::string::npos);
  opt.embed_preview = true;
  opt.fallback_strokes = true;
  opt.fallback_stroke_width = 2.5;
  s = write_svg(d, opt);
  EXPECT_NE(s.find("data:image/jpeg;base64,AQID"), std::string::npos);
  EXPECT_NE(s.find("stroke-width=\"2.5\""), std::string::npos);
}

// dcv:witness (spec §5.6): on by default, labelled 1.2; off writes the
// 1.0 file of before. Rounded output is a fixed point with witnesses too.
TEST(SvgWriter, WitnessOption) {
  Document d = sample();
  SvgWriteOptions off;
  off.witness = false;
  const std::string plain = write_svg(d, off);
  EXPECT_EQ(plain.find("witness"), std::string::npos);
  EXPECT_NE(plain.find("dcv:version=\"1.0\""), std::string::npos);
  std::string with = write_svg(d);
  EXPECT_NE(with.find("dcv:version=\"1.2\""), std::string::npos);
  for (const char* w : {" dcv:witness=\"0 0\"", " dcv:witness=\"-0.02983 -0.0021\""}) {
    ASSERT_NE(with.find(w), std::string::npos) << with;
    with.erase(with.find(w), std::strlen(w));
  }
  with.replace(with.find("\"1.2\""), 5, "\"1.0\"");
  EXPECT_EQ(with, plain);  // nothing else differs
  SvgWriteOptions rounded;
  rounded.coord_precision = 1;
  const std::string once = write_svg(d, rounded);
  auto back = read_svg(once);
  ASSERT_TRUE(back.ok()) << back.error().to_string();
  EXPECT_EQ(write_svg(*back, rounded), once);
}

TEST(SvgWriter, SpaceAndOptionalAttributes) {
  Document d = sample();
  d.space = DiffusionSpace::LinearSrgb;
  d.curves[0].blur.clear();
  d.curves[0].lifetime.reset();
  std::string s = write_svg(d);
  EXPECT_NE(s.find("dcv:space=\"linear-srgb\""), std::string::npos);
  EXPECT_EQ(s.find("dcv:blur"), std::string::npos);
  EXPECT_EQ(s.find("dcv:lifetime"), std::string::npos);
}

TEST(SvgWriter, EscapesAttributeValues) {
  Document d = sample();
  d.curves[0].id = "a&b\"<c>";
  std::string s = write_svg(d);
  EXPECT_NE(s.find("dcv:id=\"a&amp;b&quot;&lt;c&gt;\""), std::string::npos) << s;
}

// read(write(d)) == d within the written precision; write(read(write(d))) == write(d).
void expect_round_trip(const Document& d) {
  const std::string w1 = write_svg(d);
  auto r = read_svg(w1);
  ASSERT_TRUE(r.ok()) << r.error().to_string() << "\n" << w1;
  EXPECT_EQ(write_svg(*r), w1);
  const Document& e = *r;
  EXPECT_EQ(e.space, d.space);
  EXPECT_NEAR(e.canvas.width, d.canvas.width, 5e-5);
  EXPECT_NEAR(e.canvas.height, d.canvas.height, 5e-5);
  EXPECT_EQ(e.preview, d.preview);
  ASSERT_EQ(e.curves.size(), d.curves.size());
  for (std::size_t i = 0; i < d.curves.size(); ++i) {
    const Curve &a = d.curves[i], &b = e.curves[i];
    EXPECT_EQ(a.id, b.id);
    EXPECT_EQ(a.closed, b.closed);
    ASSERT_EQ(a.points.size(), b.points.size());
    for (std::size_t k = 0; k < a.points.size(); ++k) {
      EXPECT_NEAR(a.points[k].x, b.points[k].x, 5e-5);
      EXPECT_NEAR(a.points[k].y, b.points[k].y, 5e-5);
    }
    ASSERT_EQ(a.left.size(), b.left.size());
    ASSERT_EQ(a.right.size(), b.right.size());
    ASSERT_EQ(a.blur.size(), b.blur.size());
    for (std::size_t k = 0; k < a.left.size(); ++k) {
      EXPECT_NEAR(a.left[k].pos, b.left[k].pos, 5e-7);
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(a.left[k].color[j], b.left[k].color[j], 5e-7);
    }
    for (std::size_t k = 0; k < a.blur.size(); ++k)
      EXPECT_NEAR(a.blur[k].sigma, b.blur[k].sigma, 5e-7);
    EXPECT_EQ(a.lifetime.has_value(), b.lifetime.has_value());
  }
}

TEST(SvgWriter, RoundTripSample) { expect_round_trip(sample()); }

TEST(SvgWriter, RoundTripAwkwardValues) {
  Document d = sample();
  d.space = DiffusionSpace::Oklab;
  d.canvas = {1234.56789, 0.98765};
  // A PNG signature (readers check it, spec §10), then awkward bytes.
  d.preview = Preview{"image/png", {0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0, 255, 7, 8, 9}};
  Curve& c = d.curves[1];
  c.points[0] = {-0.00004, 1e7 / 3};
  c.left = {{1.0 / 3, {0.2000001, 1.0 / 255, 0.99999999}}, {1.0 / 3 + 1e-9, {0.5, 0.5, 0.5}}};
  c.blur = {{0, 1e-9}, {0.5, 123456.7891234}};
  c.lifetime = 1.0 / 7;
  expect_round_trip(d);
}

TEST(SvgWriter, EmptyDocumentRoundTrips) {
  Document d;
  d.canvas = {1, 1};
  expect_round_trip(d);
}

TEST(SvgWriter, Deterministic) { EXPECT_EQ(write_svg(sample()), write_svg(sample())); }

TEST(SvgWriter, WriteFile) {
  auto dir = testing::temp_dir();
  std::string path = (dir / "out.svg").string();
  ASSERT_TRUE(write_svg_file(sample(), path).ok());
  EXPECT_EQ(testing::read_text(path), write_svg(sample()));
  auto r = read_svg_file(path);
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  EXPECT_EQ(r->curves.size(), 2u);
  auto bad = write_svg_file(sample(), (dir / "no" / "such" / "dir.svg").string());
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().code, ErrorCode::Io);
}

// tests/golden/<name>.in.svg -> write(read(in)) must equal <name>.out.svg,
// and the output must be a fixed point.
class SvgGolden : public ::testing::TestWithParam<std::string> {};

TEST_P(SvgGolden, MatchesCheckedInOutput) {
  auto dir = testing::source_dir() / "tests" / "golden";
  std::string in = testing::read_text(dir / (GetParam() + ".in.svg"));
  std::string out = testing::read_text(dir / (GetParam() + ".out.svg"));
  ASSERT_FALSE(in.empty());
  ASSERT_FALSE(out.empty());
  auto d = read_svg(in);
  ASSERT_TRUE(d.ok()) << d.error().to_string();
  EXPECT_EQ(write_svg(*d), out);
  auto again = read_svg(out);
  ASSERT_TRUE(again.ok()) << again.error().to_string();
  EXPECT_EQ(write_svg(*again), out);
}

INSTANTIATE_TEST_SUITE_P(Golden, SvgGolden,
                         ::testing::Values("basic", "arcs_transforms", "preview"));

}  // namespace
}  // namespace dcurves
