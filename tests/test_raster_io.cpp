// SPDX-License-Identifier: GPL-3.0-or-later
// Raster image output: every format written by write_image / encode_png is
// read back with OpenImageIO (an independent decoder) and compared.
#include "test_raster_util.h"
#include "testing.h"

#include <dcurves/image/image_io.h>
#include <dcurves/raster/render.h>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <unistd.h>

using namespace dcurves;
using namespace dcurves::rtest;
namespace fs = std::filesystem;

namespace {

// A 37 x 23 ramp with values below 0 and above 1 (clamped by 8/16-bit).
Image ramp() {
  Image img;
  img.width = 37;
  img.height = 23;
  img.rgb.resize(std::size_t(img.width) * img.height * 3);
  for (int i = 0; i < img.height; ++i)
    for (int j = 0; j < img.width; ++j) {
      float* p = img.pixel(i, j);
      p[0] = -0.1f + 1.2f * float(j) / (img.width - 1);
      p[1] = float(i) / (img.height - 1);
      p[2] = 0.5f + 0.37f * std::sin(0.3f * float(i * img.width + j));
    }
  img.pixel(0, 0)[1] = 0.5f;  // mid-grey probe for the EXR check
  return img;
}

struct Read {
  int width = 0, height = 0, channels = 0;
  OIIO::TypeDesc format;
  std::vector<float> px;  // as stored (normalized for integer types)
};

Read read_back(const std::string& path, OIIO::Filesystem::IOProxy* proxy = nullptr) {
  Read r;
  OIIO::ImageSpec config;
  if (proxy) config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
  auto in = OIIO::ImageInput::open(path, proxy ? &config : nullptr);
  EXPECT_TRUE(in) << path << ": " << OIIO::geterror();
  if (!in) return r;
  const OIIO::ImageSpec& s = in->spec();
  r.width = s.width;
  r.height = s.height;
  r.channels = s.nchannels;
  r.format = s.format;
  r.px.resize(std::size_t(s.width) * s.height * s.nchannels);
  EXPECT_TRUE(in->read_image(0, 0, 0, s.nchannels, OIIO::TypeDesc::FLOAT, r.px.data()));
  return r;
}

double quantized(float v, int bits) {
  const double m = bits == 16 ? 65535 : 255;
  return std::round(std::clamp(double(v), 0.0, 1.0) * m) / m;
}

double srgb_eotf(double v) {
  const double a = std::fabs(v);
  const double l = a <= 0.04045 ? a / 12.92 : std::pow((a + 0.055) / 1.055, 2.4);
  return std::copysign(l, v);
}

}  // namespace

// PNG and TIFF, 8 and 16 bit: exactly round(clamp(v)·(2^bits−1)).
TEST(RasterIo, IntegerFormatsRoundTripExactly) {
  const Image img = ramp();
  const fs::path dir = dcurves::testing::temp_dir();
  for (const char* ext : {".png", ".tif", ".tiff"}) {
    for (int bits : {8, 16}) {
      const std::string p = (dir / ("ramp" + std::to_string(bits) + ext)).string();
      ImageWriteOptions o;
      o.bits = bits;
      ASSERT_TRUE(write_image(img, p, o).ok()) << p;
      Read r = read_back(p);
      ASSERT_EQ(r.width, img.width);
      ASSERT_EQ(r.height, img.height);
      ASSERT_EQ(r.channels, 3);
      EXPECT_EQ(r.format, bits == 16 ? OIIO::TypeDesc::UINT16 : OIIO::TypeDesc::UINT8) << p;
      int bad = 0;
      for (std::size_t k = 0; k < img.rgb.size(); ++k)
        bad += std::fabs(r.px[k] - quantized(img.rgb[k], bits)) > 1e-7;
      EXPECT_EQ(bad, 0) << p;
    }
  }
}

// EXR stores linear values: the sRGB EOTF of the image (0.5 -> 0.214),
// half or float, overshoot kept.
TEST(RasterIo, ExrIsLinear) {
  const Image img = ramp();
  const fs::path dir = dcurves::testing::temp_dir();
  for (int bits : {16, 32}) {
    const std::string p = (dir / ("ramp" + std::to_string(bits) + ".exr")).string();
    ImageWriteOptions o;
    o.bits = bits;
    ASSERT_TRUE(write_image(img, p, o).ok());
    Read r = read_back(p);
    ASSERT_EQ(r.width, img.width);
    ASSERT_EQ(r.channels, 3);
    EXPECT_EQ(r.format, bits == 32 ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::HALF);
    EXPECT_NEAR(r.px[1], 0.2140, 5e-4);  // pixel (0,0) green = 0.5
    const double tol = bits == 32 ? 1e-6 : 1e-3;  // half: 11-bit mantissa
    double worst = 0;
    for (std::size_t k = 0; k < img.rgb.size(); ++k) {
      const double want = srgb_eotf(img.rgb[k]);
      worst = std::max(worst, std::fabs(r.px[k] - want) / std::max(1.0, std::fabs(want)));
    }
    EXPECT_LE(worst, tol) << p;
  }
}

TEST(RasterIo, EncodePngDecodesToTheSamePixels) {
  const Image img = ramp();
  for (int bits : {8, 16}) {
    auto png = encode_png(img, bits);
    ASSERT_TRUE(png.ok()) << png.error().to_string();
    ASSERT_GT(png->size(), 8u);
    EXPECT_EQ((*png)[1], 'P');
    std::vector<unsigned char> buf(png->begin(), png->end());
    OIIO::Filesystem::IOMemReader mem(buf.data(), buf.size());
    Read r = read_back("mem.png", &mem);
    ASSERT_EQ(r.width, img.width);
    ASSERT_EQ(r.height, img.height);
    int bad = 0;
    for (std::size_t k = 0; k < img.rgb.size(); ++k) bad += std::fabs(r.px[k] - quantized(img.rgb[k], bits)) > 1e-7;
    EXPECT_EQ(bad, 0) << bits;
  }
  EXPECT_FALSE(encode_png(img, 12).ok());
}

// Errors leave nothing behind: no target, no temporary file.
TEST(RasterIo, ErrorsLeaveNoFile) {
  const Image img = ramp();
  const fs::path dir = dcurves::testing::temp_dir() / "io-errors";
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto count = [&] { return std::distance(fs::directory_iterator(dir), fs::directory_iterator()); };
  EXPECT_FALSE(write_image(img, (dir / "x.gif").string()).ok());
  EXPECT_FALSE(write_image(img, (dir / "x").string()).ok());
  ImageWriteOptions o;
  o.bits = 12;
  EXPECT_FALSE(write_image(img, (dir / "x.png").string(), o).ok());
  EXPECT_FALSE(write_image(img, (dir / "missing" / "x.png").string()).ok());
  EXPECT_EQ(count(), 0);
  if (::geteuid() != 0) {  // root writes anywhere
    const fs::path ro = dir / "readonly";
    fs::create_directories(ro);
    fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec);
    for (const char* name : {"x.png", "x.tif", "x.exr"}) EXPECT_FALSE(write_image(img, (ro / name).string()).ok());
    fs::permissions(ro, fs::perms::owner_all);
    EXPECT_TRUE(fs::is_empty(ro));
  }
  Image bad = img;
  bad.rgb.pop_back();
  EXPECT_FALSE(write_image(bad, (dir / "y.png").string()).ok());
  EXPECT_FALSE(encode_png(bad).ok());
  EXPECT_EQ(count(), 0 + (::geteuid() != 0));  // only the readonly folder
  // A successful write replaces an existing file and leaves no temporary.
  const std::string p = (dir / "z.png").string();
  ASSERT_TRUE(write_image(img, p).ok());
  ASSERT_TRUE(write_image(img, p).ok());
  EXPECT_EQ(count(), 1 + (::geteuid() != 0));
}

// Preview (full-multigrid start and two steps) is close to the converged render.
TEST(RasterIo, PreviewIsCloseToConverged) {
  Document d = doc_of(256, 192, {circle({90, 90}, 50, Rgb(0.1, 0.2, 0.8), Rgb(0.9, 0.1, 0.1), 1.5),
                                 line({10, 180}, {250, 20}, Rgb(0.9), Rgb(0.1))});
  RenderOptions o;
  auto full = render(d, o);
  o.preview = true;
  auto prev = render(d, o);
  ASSERT_TRUE(full.ok() && prev.ok());
  const double p = psnr(*prev, *full);
  EXPECT_GE(p, 30.0);
  EXPECT_LE(max_diff(*prev, *full), 0.1);
  std::printf("preview vs converged: PSNR %.1f dB, max %.2f/255\n", p, max_diff(*prev, *full) * 255);
}

// read_image / decode_image: the files written above read back through
// OpenImageIO into sRGB-encoded floats (EXR converted from linear), from a
// path or from bytes in memory.
TEST(RasterRead, WrittenFilesReadBack) {
  const Image img = ramp();
  const fs::path dir = dcurves::testing::temp_dir();
  for (const char* name : {"a.png", "a.tif", "a.exr"}) {
    const std::string path = (dir / name).string();
    ASSERT_TRUE(write_image(img, path, {std::string(name) == "a.exr" ? 32 : 16}));
    auto back = read_image(path);
    ASSERT_TRUE(back) << back.error().to_string();
    ASSERT_EQ(back->width, img.width);
    ASSERT_EQ(back->height, img.height);
    double worst = 0;
    for (std::size_t k = 0; k < img.rgb.size(); ++k)
      worst = std::max(worst, std::fabs(double(back->rgb[k]) - std::clamp(img.rgb[k], 0.f, 1.f)));
    EXPECT_LE(worst, 1.0 / 65535 + 1e-6) << name;
    // The same bytes from memory.
    const std::string bytes = dcurves::testing::read_text(path);
    auto mem = decode_image(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    ASSERT_TRUE(mem) << name << ": " << mem.error().to_string();
    EXPECT_EQ(mem->rgb, back->rgb) << name;
  }
}

TEST(RasterRead, GreyAndAlphaAreExpandedAndComposited) {
  // A 2×1 grey+alpha PNG written with OpenImageIO: (0.2, opaque), (0.2, alpha 0.5).
  const fs::path path = dcurves::testing::temp_dir() / "ga.png";
  {
    auto out = OIIO::ImageOutput::create(path.string());
    ASSERT_TRUE(out);
    OIIO::ImageSpec spec(2, 1, 2, OIIO::TypeDesc::FLOAT);
    spec.alpha_channel = 1;
    // PNG alpha is unassociated: store the values as given.
    spec.attribute("oiio:UnassociatedAlpha", 1);
    ASSERT_TRUE(out->open(path.string(), spec));
    const float px[4] = {0.2f, 1.0f, 0.2f, 0.5f};
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, px));
    ASSERT_TRUE(out->close());
  }
  auto img = read_image(path.string());
  ASSERT_TRUE(img) << img.error().to_string();
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(img->pixel(0, 0)[c], 0.2, 1.0 / 255);
    EXPECT_NEAR(img->pixel(0, 1)[c], 0.2 * 0.5 + 0.5, 1.0 / 255);  // over white
  }
}

TEST(RasterRead, ErrorsAreClear) {
  const fs::path dir = dcurves::testing::temp_dir();
  auto missing = read_image((dir / "none.png").string());
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, ErrorCode::Io);
  dcurves::testing::write_text(dir / "junk.png", "not an image");
  auto junk = read_image((dir / "junk.png").string());
  ASSERT_FALSE(junk);
  EXPECT_EQ(junk.error().code, ErrorCode::Io);
  ASSERT_TRUE(write_image(ramp(), (dir / "r.png").string()));
  ImageReadOptions small;
  small.max_pixels = 10;
  auto big = read_image((dir / "r.png").string(), small);
  ASSERT_FALSE(big);
  EXPECT_EQ(big.error().code, ErrorCode::Limit);
  const std::uint8_t garbage[] = {1, 2, 3, 4, 5, 6, 7, 8};
  EXPECT_FALSE(decode_image(garbage, sizeof garbage));
  EXPECT_FALSE(decode_image(nullptr, 0));
}
