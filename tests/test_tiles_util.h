// SPDX-License-Identifier: GPL-3.0-or-later
// Tiled against untiled renders: what tests/test_tiles*.cpp share.
#pragma once

#include <dcurves/format/io.h>
#include <dcurves/image/image_io.h>
#include <dcurves/raster/render.h>

#include <gtest/gtest.h>

#include "testing.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

namespace dcurves::tiles_test {

inline std::optional<Document> peer(const char* name) {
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
inline Diff tiled_vs_full(const Document& doc, RenderOptions o, const Image& full, int cols, int rows, bool share_plan) {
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

inline void expect_seamless(const char* name, int width, bool blur, int cols, int rows) {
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

}  // namespace dcurves::tiles_test
