// SPDX-License-Identifier: GPL-3.0-or-later
// render --tile/--tiles/--plan, the plan command, and streamed renders
// (--tile-size: PNG row by row, tiled TIFF, Deep Zoom), through the CLI.
#include <dcurves/image/image_io.h>
#include <dcurves/image/image_stream.h>

#include "testing.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cmath>

namespace dcurves {
namespace {

using namespace dcurves::testing;

std::string cli() { return quote(cli_path().string()); }
std::string sample() { return quote((source_dir() / "samples" / "soft-shape.svg").string()); }

// Samples of a PNG or TIFF as 16-bit values (8-bit files: 0..255), with its size.
struct Raw {
  int w = 0, h = 0;
  std::vector<int> v;
};
Raw raw(const fs::path& p) {
  Raw r;
  auto in = OIIO::ImageInput::open(p.string());
  if (!in) return r;
  const auto& s = in->spec();
  r.w = s.width, r.h = s.height;
  std::vector<std::uint16_t> u(std::size_t(s.width) * s.height * 3);
  in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT16, u.data());
  const int div = s.format == OIIO::TypeDesc::UINT8 ? 257 : 1;
  for (auto x : u) r.v.push_back(x / div);
  in->close();
  return r;
}

int run(const std::string& args, std::string* out = nullptr) {
  std::string o;
  const int rc = run_command(with_timeout(300) + " " + cli() + " " + args, &o);
  if (out) *out = o;
  return rc;
}

// Tiles of a cols x rows grid rendered one by one, pasted into one image.
Raw stitch(const fs::path& dir, const std::string& size, int cols, int rows, const std::string& extra,
           const std::string& ext) {
  Raw all;
  std::vector<Raw> tiles;
  int W = 0, H = 0;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const fs::path t = dir / ("t_" + std::to_string(c) + "_" + std::to_string(r) + ext);
      std::string out;
      EXPECT_EQ(run("render " + sample() + " " + size + " --tiles " + std::to_string(cols) + "," +
                        std::to_string(rows) + " --tile " + std::to_string(c) + "," + std::to_string(r) + " " + extra +
                        " -q -o " + quote(t.string()),
                    &out),
                0)
          << out;
      tiles.push_back(raw(t));
      if (r == 0) W += tiles.back().w;
      if (c == 0) H += tiles.back().h;
    }
  all.w = W, all.h = H;
  all.v.assign(std::size_t(W) * H * 3, -1);
  int y = 0;
  for (int r = 0; r < rows; ++r) {
    int x = 0;
    for (int c = 0; c < cols; ++c) {
      const Raw& t = tiles[std::size_t(r * cols + c)];
      EXPECT_EQ(t.w, (c + 1) * W / cols - c * W / cols);
      EXPECT_EQ(t.h, (r + 1) * H / rows - r * H / rows);
      for (int i = 0; i < t.h; ++i)
        for (int k = 0; k < t.w * 3; ++k)
          all.v[(std::size_t(y + i) * W + x) * 3 + k] = t.v[(std::size_t(i) * t.w) * 3 + k];
      x += t.w;
    }
    y += tiles[std::size_t(r * cols)].h;
  }
  return all;
}

int max_diff(const Raw& a, const Raw& b) {
  EXPECT_EQ(a.w, b.w);
  EXPECT_EQ(a.h, b.h);
  if (a.v.size() != b.v.size() || a.v.empty()) return 1 << 30;
  int m = 0;
  for (std::size_t k = 0; k < a.v.size(); ++k) m = std::max(m, std::abs(a.v[k] - b.v[k]));
  return m;
}

TEST(RenderTilesCli, TilesStitchIntoTheUntiledRenderWithAndWithoutAPlan) {
  const fs::path dir = temp_dir();
  const std::string size = "-w 240";
  for (int bits : {8, 16}) {
    const std::string b = " --bits " + std::to_string(bits);
    const fs::path full = dir / ("full" + std::to_string(bits) + ".png");
    std::string out;
    ASSERT_EQ(run("render " + sample() + " " + size + b + " -q -o " + quote(full.string()), &out), 0) << out;
    const Raw want = raw(full);
    ASSERT_GT(want.w, 0);
    // 8 bits: equal but for 1 LSB where a value sits on a rounding edge;
    // 16 bits: within the solver's tolerance (0.5/255 each way).
    const int limit = bits == 8 ? 1 : 257;
    for (auto [cols, rows] : {std::pair{2, 2}, std::pair{3, 2}}) {
      SCOPED_TRACE(std::to_string(cols) + "x" + std::to_string(rows) + " " + std::to_string(bits) + " bit");
      EXPECT_LE(max_diff(stitch(dir, size, cols, rows, b, ".png"), want), limit);
      const fs::path plan = dir / "p.plan";
      ASSERT_EQ(run("plan " + sample() + " " + size + " -o " + quote(plan.string()), &out), 0) << out;
      EXPECT_LT(fs::file_size(plan), 16u << 20);
      EXPECT_LE(max_diff(stitch(dir, size, cols, rows, b + " --plan " + quote(plan.string()), ".png"), want), limit);
    }
  }
}

TEST(RenderTilesCli, BadTileSpecsAndAMismatchedPlanAreErrorsAndWriteNothing) {
  const fs::path dir = temp_dir();
  const std::string o = " -o " + quote((dir / "t.png").string());
  struct Case {
    std::string args, message;
  };
  const fs::path plan = dir / "p.plan";
  std::string out;
  ASSERT_EQ(run("plan " + sample() + " -w 120 -o " + quote(plan.string()), &out), 0) << out;
  const std::string p = " --plan " + quote(plan.string());
  const Case cases[] = {
      {"--tile 2,0 --tiles 2,2", "out of range: with --tiles 2,2 COL is 0..1 and ROW 0..1"},
      {"--tile 0,5 --tiles 2,2", "out of range"},
      {"--tile 0,0", "go together"},
      {"--tiles 2,2", "go together"},
      {"--tile 1 --tiles 2,2", "--tile takes COL,ROW"},
      {"--tile 0,0 --tiles 0,2", "--tiles takes COLS,ROWS"},
      {"--tile -1,0 --tiles 2,2", "--tile takes COL,ROW"},
      {"--tile 0,0 --tiles 1000,2 -w 120", "1000"},             // more tiles than columns
      {"--tile 0,0 --tiles 2,2 --viewport 0,0,10,10", "--viewport"},
      {"--tile 0,0 --tiles 2,2 -w 121" + p, "this render is 121x"},  // another size
      {"--tile 0,0 --tiles 2,2 --no-blur" + p, "other options"},
      {"--tile 0,0 --tiles 2,2 --offset 2" + p, "other options"},
  };
  for (const Case& c : cases) {
    const std::string w = c.args.find("-w ") == std::string::npos ? " -w 120 " : " ";
    EXPECT_EQ(run("render " + sample() + w + c.args + o, &out), 1) << c.args << "\n" << out;
    EXPECT_NE(out.find(c.message), std::string::npos) << c.args << "\n" << out;
  }
  // A plan of another document.
  const std::string other = quote((source_dir() / "samples" / "two-sides.svg").string());
  EXPECT_EQ(run("render " + other + " -w 120 --tile 0,0 --tiles 2,2" + p + o, &out), 1) << out;
  // (its size differs, or, at the same size, its key)
  EXPECT_TRUE(out.find("another document") != std::string::npos || out.find("this render is") != std::string::npos)
      << out;
  // Not a plan at all.
  write_text(dir / "junk.plan", "not a plan");
  EXPECT_EQ(run("render " + sample() + " -w 120 --tile 0,0 --tiles 2,2 --plan " + quote((dir / "junk.plan").string()) + o,
                &out),
            1)
      << out;
  EXPECT_NE(out.find("not a dcurves render plan"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir / "t.png"));
  int hidden = 0;
  for (const auto& e : fs::directory_iterator(dir)) hidden += e.path().filename().string()[0] == '.';
  EXPECT_EQ(hidden, 0);
}

TEST(RenderTilesCli, StreamedPngAndTiffEqualTheInMemoryRender) {
  const fs::path dir = temp_dir();
  std::string out;
  for (int bits : {8, 16}) {
    const std::string b = " --bits " + std::to_string(bits);
    const fs::path full = dir / "full.png";
    ASSERT_EQ(run("render " + sample() + " -w 512" + b + " -q -o " + quote(full.string()), &out), 0) << out;
    const Raw want = raw(full);
    for (const char* ext : {".png", ".tif"}) {
      SCOPED_TRACE(std::string(ext) + " " + std::to_string(bits));
      const fs::path s = dir / (std::string("streamed") + ext);
      ASSERT_EQ(run("render " + sample() + " -w 512 --tile-size 128" + b + " -v -o " + quote(s.string()), &out), 0)
          << out;
      EXPECT_NE(out.find("streamed in 12 tile renders"), std::string::npos) << out;  // 4 x 3 tiles
      EXPECT_LE(max_diff(raw(s), want), bits == 8 ? 1 : 257);
      auto back = read_image(s.string());  // our reader (PNG) / the plugin (TIFF)
      ASSERT_TRUE(back) << back.error().to_string();
      EXPECT_EQ(back->width, 512);
    }
  }
  auto in = OIIO::ImageInput::open((dir / "streamed.tif").string());
  ASSERT_TRUE(in);
  EXPECT_GT(in->spec().tile_width, 0) << "a tiled TIFF";
}

TEST(RenderTilesCli, AWriteErrorWhileStreamingLeavesNoFile) {
  // RLIMIT_FSIZE (ulimit -f, in blocks of 512 bytes or 1 KiB by shell): the
  // kernel refuses writes beyond it (EFBIG) as a full disk does (ENOSPC);
  // SIGXFSZ is ignored so that the write fails instead of killing.
  if (!have_program("sh")) GTEST_SKIP();
  const fs::path dir = temp_dir();
  for (const char* name : {"big.png", "big.tif", "big.dzi"}) {
    const fs::path p = dir / name;
    std::string out;
    const int rc = run_command("sh -c " + quote("trap '' XFSZ; ulimit -f " + std::string(fs::path(name).extension() == ".dzi" ? "1" : "64") + "; exec " + cli_path().string() + " render " +
                                                sample() + " -w 1024 --tile-size 256 --no-blur -q -o " + quote(p.string())),
                               &out);
    EXPECT_EQ(rc, 1) << name << "\n" << out;
    EXPECT_NE(out.find("cannot write '" + p.string() + "'"), std::string::npos) << out;
    EXPECT_NE(out.find("File too large"), std::string::npos) << out;
    EXPECT_FALSE(fs::exists(p)) << name;
  }
  EXPECT_TRUE(fs::is_empty(dir)) << "no temporary left";
}

TEST(RenderTilesCli, DeepZoomLevelsAreRenderedAtTheirSize) {
  const fs::path dir = temp_dir();
  std::string out;
  const fs::path dzi = dir / "poster.dzi";
  ASSERT_EQ(run("render " + sample() + " -w 600 -q -o " + quote(dzi.string()), &out), 0) << out;
  // The size the render gives 600 px wide.
  const fs::path full = dir / "full.png";
  ASSERT_EQ(run("render " + sample() + " -w 600 -q -o " + quote(full.string()), &out), 0) << out;
  const Raw top = raw(full);
  EXPECT_EQ(read_text(dzi), deep_zoom_xml(600, top.h));
  const auto levels = deep_zoom_levels(600, top.h);
  ASSERT_EQ(levels.size(), 11u);  // 2^10 = 1024 >= 600
  for (const auto& L : levels) {
    const int cols = (L.width + 253) / 254, rows = (L.height + 253) / 254;
    int files = 0;
    for (const auto& e : fs::directory_iterator(dir / "poster_files" / std::to_string(L.level))) (void)e, ++files;
    EXPECT_EQ(files, cols * rows) << L.level;
    const Raw last = raw(dir / "poster_files" / std::to_string(L.level) /
                         (std::to_string(cols - 1) + "_" + std::to_string(rows - 1) + ".png"));
    EXPECT_EQ(last.w, L.width - std::max(0, (cols - 1) * 254 - 1)) << L.level;
    EXPECT_EQ(last.h, L.height - std::max(0, (rows - 1) * 254 - 1)) << L.level;
  }
  // Level 9 (300 px wide) tile 1_0 equals the direct 300-wide render, cropped.
  const auto& L9 = levels[9];
  ASSERT_EQ(L9.width, 300);
  const fs::path direct = dir / "l9.png";
  ASSERT_EQ(run("render " + sample() + " -w 300 -q -o " + quote(direct.string()), &out), 0) << out;
  const Raw d = raw(direct);
  // (the direct render's height is rounded, the level's ceil(H / 2): ±1 row)
  ASSERT_LE(std::abs(d.h - L9.height), 1);
  const Raw t = raw(dir / "poster_files" / "9" / "1_0.png");
  ASSERT_EQ(t.w, 300 - 253);
  int m = 0;
  for (int i = 0; i < std::min(t.h, d.h); ++i)
    for (int k = 0; k < t.w * 3; ++k)
      m = std::max(m, std::abs(t.v[(std::size_t(i) * t.w) * 3 + k] - d.v[(std::size_t(i) * 300 + 253) * 3 + k]));
  EXPECT_LE(m, 1);
  // The top level's first tile is the full render's corner.
  const Raw t0 = raw(dir / "poster_files" / "10" / "0_0.png");
  ASSERT_EQ(t0.w, 255);
  int m0 = 0;
  for (int i = 0; i < t0.h; ++i)
    for (int k = 0; k < t0.w * 3; ++k)
      m0 = std::max(m0, std::abs(t0.v[(std::size_t(i) * t0.w) * 3 + k] - top.v[(std::size_t(i) * 600) * 3 + k]));
  EXPECT_LE(m0, 1);
}

}  // namespace
}  // namespace dcurves
