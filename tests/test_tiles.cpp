// SPDX-License-Identifier: GPL-3.0-or-later
// Tiled renders (RenderOptions::tile, make_plan; docs/SCALE.md): tiles
// rendered alone stitch into the untiled render, every pixel within the
// solver's tolerance, blur included; plans round-trip as bytes and are
// checked against the document and options they were made for.
#include <dcurves/format/io.h>
#include <dcurves/image/image_io.h>
#include <dcurves/raster/render.h>

#include <gtest/gtest.h>

#include "test_tiles_util.h"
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
using namespace dcurves::tiles_test;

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
