// SPDX-License-Identifier: GPL-3.0-or-later
// Tiled renders (RenderOptions::tile, make_plan; docs/SCALE.md): tiles
// rendered alone stitch into the untiled render, every pixel within the
// solver's tolerance, blur included; plans round-trip as bytes and are
// checked against the document and options they were made for.
#include <dcurves/format/io.h>
#include <dcurves/image/image_io.h>
#include <dcurves/raster/render.h>

#include <gtest/gtest.h>

#include "testing.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <optional>
#include <string>

namespace {

using namespace dcurves;

std::optional<Document> peer(const char* name) {
  auto dir = dcurves::testing::peer_samples_dir();
  if (dir.empty()) return std::nullopt;
  auto doc = load_document((dir / name).string());
  EXPECT_TRUE(doc.ok()) << doc.error().to_string();
  if (!doc.ok()) return std::nullopt;
  return *doc;
}

struct Diff {
  double max = 0;        // largest |tiled − full|, any channel
  std::size_t over = 0;  // pixels beyond the tolerance
  int wx = -1, wy = -1;  // where the largest is
};

// Renders every tile of cols x rows (one plan shared), stitches them and
// compares with `full`.
Diff tiled_vs_full(const Document& doc, RenderOptions o, const Image& full, int cols, int rows, bool share_plan) {
  Diff d;
  Image stitched = full;
  if (share_plan) {
    auto p = make_plan(doc, o);
    EXPECT_TRUE(p.ok()) << p.error().to_string();
    if (!p.ok()) return d;
    o.plan = std::make_shared<const RenderPlan>(std::move(*p));
  }
  Renderer r;
  for (int row = 0; row < rows; ++row)
    for (int col = 0; col < cols; ++col) {
      o.tile = Tile{col, row, cols, rows};
      auto t = r.render(doc, o);
      EXPECT_TRUE(t.ok()) << t.error().to_string();
      if (!t.ok()) return d;
      auto rect = tile_rect(*o.tile, full.width, full.height);
      EXPECT_TRUE(rect.ok());
      EXPECT_EQ(t->width, rect->x1 - rect->x0);
      EXPECT_EQ(t->height, rect->y1 - rect->y0);
      for (int y = 0; y < t->height; ++y)
        for (int x = 0; x < t->width; ++x) {
          double m = 0;
          for (int c = 0; c < 3; ++c)
            m = std::max(m, std::fabs(double(t->rgb[(std::size_t(y) * t->width + x) * 3 + c]) -
                                      full.rgb[(std::size_t(y + rect->y0) * full.width + x + rect->x0) * 3 + c]));
          for (int c = 0; c < 3; ++c)
            stitched.rgb[(std::size_t(y + rect->y0) * full.width + x + rect->x0) * 3 + c] =
                t->rgb[(std::size_t(y) * t->width + x) * 3 + c];
          if (m > o.tolerance) ++d.over;
          if (m > d.max) d.max = m, d.wx = x + rect->x0, d.wy = y + rect->y0;
        }
    }
  if (d.over) {  // the images, for a look: full, stitched, |difference|·20
    const std::string dir = dcurves::testing::temp_dir().string();
    std::printf("tiles differ: %s/{full,stitched,diff}.png\n", dir.c_str());
    Image diff = full;
    for (std::size_t i = 0; i < diff.rgb.size(); ++i) diff.rgb[i] = std::min(1.0f, 20 * std::fabs(stitched.rgb[i] - full.rgb[i]));
    (void)write_image(full, dir + "/full.png");
    (void)write_image(stitched, dir + "/stitched.png");
    (void)write_image(diff, dir + "/diff.png");
  }
  return d;
}

void expect_seamless(const char* name, int width, bool blur, int cols, int rows) {
  auto doc = peer(name);
  if (!doc) GTEST_SKIP() << "peer samples (../shared/peer-samples/orzan2008) absent";
  RenderOptions o;
  o.width = width;
  o.blur = blur;
  auto full = render(*doc, o);
  ASSERT_TRUE(full.ok()) << full.error().to_string();
  const Diff d = tiled_vs_full(*doc, o, *full, cols, rows, true);
  EXPECT_EQ(d.over, 0u) << name << " at " << width << " px, blur " << blur << ", " << cols << "x" << rows
                        << " tiles: largest difference " << d.max * 255 << "/255 at (" << d.wx << ", " << d.wy << ")";
}

class TilesOnPeerFiles : public ::testing::TestWithParam<const char*> {};

TEST_P(TilesOnPeerFiles, StitchIntoTheFullRender) {
  for (int w : {256, 512, 1024})
    for (bool blur : {false, true}) expect_seamless(GetParam(), w, blur, 3, 2);
}

TEST_P(TilesOnPeerFiles, StitchIntoTheFullRenderAt2048) {
  for (bool blur : {false, true}) expect_seamless(GetParam(), 2048, blur, 2, 2);
}

INSTANTIATE_TEST_SUITE_P(Peer, TilesOnPeerFiles,
                         ::testing::Values("fish.xml", "zephyr.xml", "lady_bug.xml", "poivron.xml", "face.xml"),
                         [](const auto& info) {
                           std::string s = info.param;
                           return s.substr(0, s.find('.'));
                         });


// At 4096 px the plan has half the output's resolution: the hardest file
// (face.xml, whose ring error decays slowest) without blur.
TEST(Tiles, StitchAtTwiceThePlanResolution) { expect_seamless("face.xml", 4096, false, 2, 2); }

Document two_curves(double shift = 0) {
  Document d;
  d.canvas = {200, 120};
  for (int k = 0; k < 2; ++k) {
    Curve c;
    const double x = 60 + 80 * k + shift;
    c.points = {{x, 10}, {x + 20, 40}, {x - 20, 80}, {x, 110}};
    c.left = {{0, Rgb(0.9, 0.2, 0.1)}, {1, Rgb(0.1, 0.8, 0.2)}};
    c.right = {{0, Rgb(0.1, 0.2, 0.9)}};
    c.blur = {{0, 0.0}, {1, 4.0}};
    d.curves.push_back(c);
  }
  return d;
}

TEST(Tiles, OneTileIsTheFullRender) {
  const Document doc = two_curves();
  RenderOptions o;
  o.width = 300;
  auto full = render(doc, o);
  ASSERT_TRUE(full.ok());
  const Diff d = tiled_vs_full(doc, o, *full, 1, 1, false);
  EXPECT_EQ(d.over, 0u) << d.max * 255;
}

TEST(Tiles, WithoutAPlanEachTileMakesTheSameOne) {
  const Document doc = two_curves();
  RenderOptions o;
  o.width = 300;
  o.tile = Tile{1, 0, 2, 2};
  auto a = render(doc, o);
  auto p = make_plan(doc, o);
  ASSERT_TRUE(a.ok() && p.ok());
  o.plan = std::make_shared<const RenderPlan>(*p);
  auto b = render(doc, o);
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(a->rgb, b->rgb);
  o.threads = 1;
  auto c = render(doc, o);
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(a->rgb, c->rgb) << "the tile depends on the thread count";
}

TEST(Tiles, PlanBytesRoundTrip) {
  const Document doc = two_curves();
  RenderOptions o;
  o.width = 300;
  auto p = make_plan(doc, o);
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p->width, 300);
  EXPECT_EQ(p->height, 180);
  EXPECT_FALSE(p->sigma.empty());  // the curves are blurred
  const std::vector<std::uint8_t> b = plan_bytes(*p);
  auto q = plan_from_bytes(b.data(), b.size());
  ASSERT_TRUE(q.ok()) << q.error().to_string();
  EXPECT_EQ(q->key, p->key);
  EXPECT_EQ(q->coarse_width, p->coarse_width);
  for (int c = 0; c < 3; ++c) EXPECT_EQ(q->color[c], p->color[c]);
  EXPECT_EQ(q->sigma, p->sigma);
  EXPECT_EQ(plan_bytes(*q), b);
  // Truncated, another magic, a NaN: Parse errors.
  auto t = plan_from_bytes(b.data(), b.size() - 4);
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.error().code, ErrorCode::Parse);
  EXPECT_NE(t.error().message.find("truncated"), std::string::npos) << t.error().message;
  std::vector<std::uint8_t> m = b;
  m[0] = 'X';
  EXPECT_FALSE(plan_from_bytes(m.data(), m.size()).ok());
  std::vector<std::uint8_t> n = b;
  const float nan = std::nanf("");
  std::memcpy(n.data() + 40, &nan, 4);
  EXPECT_FALSE(plan_from_bytes(n.data(), n.size()).ok());
  EXPECT_FALSE(plan_from_bytes(b.data(), 10).ok());
}

TEST(Tiles, APlanForAnotherRenderIsRefused) {
  const Document doc = two_curves();
  RenderOptions o;
  o.width = 300;
  auto p = make_plan(doc, o);
  ASSERT_TRUE(p.ok());
  const auto plan = std::make_shared<const RenderPlan>(*p);
  RenderOptions t = o;
  t.tile = Tile{0, 0, 2, 1};
  t.plan = plan;
  EXPECT_TRUE(render(doc, t).ok());
  // Another size.
  RenderOptions w = t;
  w.width = 400;
  auto e1 = render(doc, w);
  ASSERT_FALSE(e1.ok());
  EXPECT_EQ(e1.error().code, ErrorCode::Argument);
  EXPECT_NE(e1.error().message.find("300x180"), std::string::npos) << e1.error().message;
  // Another document, another offset.
  auto e2 = render(two_curves(1.0), t);
  ASSERT_FALSE(e2.ok());
  EXPECT_NE(e2.error().message.find("another document"), std::string::npos) << e2.error().message;
  RenderOptions f = t;
  f.offset = 2;
  EXPECT_FALSE(render(doc, f).ok());
  // plan_key ignores what does not change the pixels.
  RenderOptions k = o;
  k.threads = 1;
  k.tile = Tile{1, 1, 3, 3};
  EXPECT_EQ(*plan_key(doc, k), *plan_key(doc, o));
}

TEST(Tiles, BadTilesAreArgumentErrors) {
  const Document doc = two_curves();
  RenderOptions o;
  o.width = 300;
  for (Tile t : {Tile{2, 0, 2, 2}, Tile{0, -1, 2, 2}, Tile{0, 0, 0, 1}, Tile{0, 0, 301, 1}}) {
    o.tile = t;
    auto r = render(doc, o);
    ASSERT_FALSE(r.ok()) << t.col << "," << t.row << " of " << t.cols << "x" << t.rows;
    EXPECT_EQ(r.error().code, ErrorCode::Argument);
  }
  o.tile = Tile{2, 0, 2, 2};
  EXPECT_NE(render(doc, o).error().message.find("columns 0 to 1"), std::string::npos);
  o.tile = Tile{0, 0, 2, 2};
  o.viewport = Viewport{0, 0, 10, 10};
  EXPECT_FALSE(render(doc, o).ok());
  // A tiled image may exceed 2^28 pixels; each tile may not.
  RenderOptions big;
  big.width = 65536;
  big.tile = Tile{0, 0, 1, 1};
  auto r = render(doc, big);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Limit);
  EXPECT_NE(r.error().message.find("use more tiles"), std::string::npos) << r.error().message;
  EXPECT_TRUE(output_size(doc, big).ok());
}

TEST(Tiles, TileRect) {
  auto r = tile_rect(Tile{2, 1, 3, 2}, 100, 51);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->x0, 66);
  EXPECT_EQ(r->x1, 100);
  EXPECT_EQ(r->y0, 25);
  EXPECT_EQ(r->y1, 51);
}

TEST(Tiles, AnEmptyDocumentIsTheBackground) {
  Document doc;
  doc.canvas = {64, 64};
  RenderOptions o;
  o.background = Rgb(0.25, 0.5, 0.75);
  o.tile = Tile{1, 1, 2, 2};
  auto r = render(doc, o);
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  for (std::size_t i = 0; i < r->rgb.size(); ++i) EXPECT_NEAR(r->rgb[i], o.background[i % 3], 1e-6);
}

}  // namespace
