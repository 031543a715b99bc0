// SPDX-License-Identifier: GPL-3.0-or-later
// Streamed image files (image_stream.h): PNG and TIFF written tile by tile
// equal the in-memory writer's file; Deep Zoom levels, names, sizes, XML.
#include <dcurves/image/image_io.h>
#include <dcurves/image/image_stream.h>

#include "testing.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace dcurves {
namespace {

using namespace dcurves::testing;

Image synthetic(int w, int h, unsigned seed) {
  Image img;
  img.width = w, img.height = h;
  img.rgb.resize(std::size_t(w) * h * 3);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> noise(-0.02f, 0.02f);
  for (int i = 0; i < h; ++i)
    for (int j = 0; j < w; ++j)
      for (int c = 0; c < 3; ++c)
        img.rgb[(std::size_t(i) * w + j) * 3 + c] =
            0.5f + 0.45f * std::sin(0.05f * j * (c + 1) + 0.03f * i) + noise(rng);
  return img;
}

Image crop(const Image& src, int x0, int y0, int x1, int y1) {
  Image t;
  t.width = x1 - x0, t.height = y1 - y0;
  t.rgb.resize(std::size_t(t.width) * t.height * 3);
  for (int i = 0; i < t.height; ++i)
    for (int k = 0; k < t.width * 3; ++k)
      t.rgb[(std::size_t(i) * t.width) * 3 + k] = src.rgb[(std::size_t(y0 + i) * src.width + x0) * 3 + k];
  return t;
}

// The tiles of a cols x rows grid (integer-division cuts), band by band,
// columns in reverse to show the order within a band is free.
template <class W>
void write_tiles(W& writer, const Image& img, int cols, int rows) {
  for (int r = 0; r < rows; ++r)
    for (int c = cols - 1; c >= 0; --c) {
      const int x0 = c * img.width / cols, x1 = (c + 1) * img.width / cols;
      const int y0 = r * img.height / rows, y1 = (r + 1) * img.height / rows;
      Status s = writer.write(crop(img, x0, y0, x1, y1), x0, y0);
      ASSERT_TRUE(s) << s.error().to_string();
    }
}

// The file's raw samples through OpenImageIO, as 16-bit values.
std::vector<std::uint16_t> samples(const fs::path& p, OIIO::ImageSpec* spec_out = nullptr) {
  auto in = OIIO::ImageInput::open(p.string());
  if (!in) return {};
  const OIIO::ImageSpec spec = in->spec();
  if (spec_out) *spec_out = spec;
  std::vector<std::uint16_t> v(std::size_t(spec.width) * spec.height * spec.nchannels);
  in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT16, v.data());
  in->close();
  return v;
}

TEST(ImageStream, PngAndTiffTileByTileEqualTheWholeImage) {
  const fs::path dir = temp_dir();
  const Image img = synthetic(301, 203, 7);
  for (const char* ext : {".png", ".tif"})
    for (int bits : {8, 16}) {
      SCOPED_TRACE(std::string(ext) + " " + std::to_string(bits));
      ImageWriteOptions wo;
      wo.bits = bits;
      const fs::path whole = dir / (std::string("whole") + std::to_string(bits) + ext);
      const fs::path streamed = dir / (std::string("streamed") + std::to_string(bits) + ext);
      ASSERT_TRUE(write_image(img, whole.string(), wo));
      auto w = ImageStreamWriter::create(streamed.string(), img.width, img.height, wo);
      ASSERT_TRUE(w) << w.error().to_string();
      write_tiles(**w, img, 3, 2);
      EXPECT_FALSE(fs::exists(streamed)) << "nothing under the final name before commit";
      Status c = (*w)->commit();
      ASSERT_TRUE(c) << c.error().to_string();
      OIIO::ImageSpec spec;
      const auto a = samples(whole), b = samples(streamed, &spec);
      ASSERT_FALSE(a.empty());
      EXPECT_EQ(a, b);
      EXPECT_EQ(spec.width, img.width);
      EXPECT_EQ(spec.height, img.height);
      if (std::string(ext) == ".tif") {
        EXPECT_EQ(spec.tile_width, 256) << "a tiled TIFF";
        EXPECT_EQ(spec.format, bits == 16 ? OIIO::TypeDesc::UINT16 : OIIO::TypeDesc::UINT8);
      }
      // Our own reader agrees too.
      auto back = read_image(streamed.string());
      ASSERT_TRUE(back) << back.error().to_string();
      EXPECT_EQ(back->width, img.width);
    }
  // Only the final files: no temporary left beside them.
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().filename().string()[0] == '.';
  EXPECT_EQ(n, 0);
}

TEST(ImageStream, OutOfOrderTilesAndMissingRowsAreErrorsAndLeaveNoFile) {
  const fs::path dir = temp_dir();
  const Image img = synthetic(64, 64, 1);
  const fs::path p = dir / "x.png";
  {
    auto w = ImageStreamWriter::create(p.string(), 64, 64);
    ASSERT_TRUE(w);
    Status s = (*w)->write(crop(img, 0, 32, 64, 64), 0, 32);  // the second band first
    ASSERT_FALSE(s);
    EXPECT_EQ(s.error().code, ErrorCode::Argument);
  }
  {
    auto w = ImageStreamWriter::create(p.string(), 64, 64);
    ASSERT_TRUE(w);
    ASSERT_TRUE((*w)->write(crop(img, 0, 0, 40, 32), 0, 0));
    EXPECT_FALSE((*w)->write(crop(img, 30, 0, 64, 32), 30, 0)) << "overlap";
  }
  {
    auto w = ImageStreamWriter::create(p.string(), 64, 64);
    ASSERT_TRUE(w);
    ASSERT_TRUE((*w)->write(crop(img, 0, 0, 64, 32), 0, 0));
    Status c = (*w)->commit();
    ASSERT_FALSE(c);
    EXPECT_NE(c.error().message.find("never written"), std::string::npos) << c.error().message;
  }
  EXPECT_TRUE(fs::is_empty(dir)) << "no file and no temporary left";
  EXPECT_FALSE(ImageStreamWriter::create((dir / "x.jpg").string(), 8, 8));
}

TEST(DeepZoom, LevelsXmlTileNamesSizesAndPixels) {
  // 300 x 200: ceil(log2 300) = 9, so levels 0..9; level 9 is the image.
  const auto levels = deep_zoom_levels(300, 200);
  ASSERT_EQ(levels.size(), 10u);
  EXPECT_EQ(levels[9].width, 300);
  EXPECT_EQ(levels[9].height, 200);
  EXPECT_EQ(levels[8].width, 150);
  EXPECT_EQ(levels[8].height, 100);
  EXPECT_EQ(levels[7].width, 75);
  EXPECT_EQ(levels[6].width, 38);  // ceil(300 / 8)
  EXPECT_EQ(levels[6].height, 25);
  EXPECT_EQ(levels[0].width, 1);
  EXPECT_EQ(levels[0].height, 1);
  EXPECT_EQ(deep_zoom_levels(256, 256).size(), 9u);

  const fs::path dir = temp_dir();
  const fs::path dzi = dir / "poster.dzi";
  auto w = DeepZoomWriter::create(dzi.string(), 300, 200);
  ASSERT_TRUE(w) << w.error().to_string();
  std::vector<Image> images;
  for (const auto& L : levels) images.push_back(synthetic(L.width, L.height, unsigned(L.level)));
  for (int l = 9; l >= 0; --l) {
    ASSERT_TRUE((*w)->begin_level(l));
    // The top level in bands of 2 x 3 tiles, the others whole.
    write_tiles(**w, images[std::size_t(l)], l == 9 ? 2 : 1, l == 9 ? 3 : 1);
  }
  EXPECT_FALSE(fs::exists(dzi));
  EXPECT_FALSE(fs::exists(dir / "poster_files"));
  Status c = (*w)->commit();
  ASSERT_TRUE(c) << c.error().to_string();
  EXPECT_EQ(read_text(dzi), deep_zoom_xml(300, 200));
  EXPECT_NE(read_text(dzi).find("<Image TileSize=\"254\" Overlap=\"1\" Format=\"png\" "
                                "xmlns=\"http://schemas.microsoft.com/deepzoom/2008\">"),
            std::string::npos);
  EXPECT_NE(read_text(dzi).find("<Size Width=\"300\" Height=\"200\"/>"), std::string::npos);
  // Level 9: 2 x 1 tiles, 0_0 is 254 + 1 (overlap on its right) wide, 1_0
  // from x 253 to 300; every tile's pixels are the level image's.
  for (int l = 0; l <= 9; ++l) {
    const auto& L = levels[std::size_t(l)];
    const int cols = (L.width + 253) / 254, rows = (L.height + 253) / 254;
    int files = 0;
    for (const auto& e : fs::directory_iterator(dir / "poster_files" / std::to_string(l))) (void)e, ++files;
    EXPECT_EQ(files, cols * rows) << "level " << l;
    for (int r = 0; r < rows; ++r)
      for (int cc = 0; cc < cols; ++cc) {
        const fs::path t = dir / "poster_files" / std::to_string(l) / (std::to_string(cc) + "_" + std::to_string(r) + ".png");
        auto img = read_image(t.string());
        ASSERT_TRUE(img) << t;
        const int x0 = std::max(0, cc * 254 - 1), x1 = std::min(L.width, (cc + 1) * 254 + 1);
        const int y0 = std::max(0, r * 254 - 1), y1 = std::min(L.height, (r + 1) * 254 + 1);
        ASSERT_EQ(img->width, x1 - x0) << t;
        ASSERT_EQ(img->height, y1 - y0) << t;
        const Image want = crop(images[std::size_t(l)], x0, y0, x1, y1);
        int bad = 0;
        for (std::size_t k = 0; k < want.rgb.size(); ++k)
          bad += std::lround(img->rgb[k] * 255) != int(double(std::clamp(want.rgb[k], 0.f, 1.f)) * 255.0 + 0.5);
        EXPECT_EQ(bad, 0) << t;
      }
  }
  EXPECT_EQ(levels[9].width, 300);
  const int c9 = (300 + 253) / 254;
  EXPECT_EQ(c9, 2);
  int hidden = 0;
  for (const auto& e : fs::directory_iterator(dir)) hidden += e.path().filename().string()[0] == '.';
  EXPECT_EQ(hidden, 0) << "the temporary folder is gone";
}

TEST(DeepZoom, WithoutCommitNothingIsLeft) {
  const fs::path dir = temp_dir();
  {
    auto w = DeepZoomWriter::create((dir / "a.dzi").string(), 40, 30);
    ASSERT_TRUE(w);
    ASSERT_TRUE((*w)->begin_level(6));
    write_tiles(**w, synthetic(40, 30, 3), 1, 1);
    EXPECT_FALSE((*w)->commit()) << "levels 0..5 are missing";
  }
  EXPECT_TRUE(fs::is_empty(dir));
}

}  // namespace
}  // namespace dcurves
