// SPDX-License-Identifier: GPL-3.0-or-later
// The image module's built-in codecs against independent ones: PNG against
// pypng (python3-png) and OpenImageIO, JPEG against libjpeg-turbo's cjpeg /
// djpeg and OpenImageIO; truncated and corrupt files; the plugin formats.
#include <dcurves/core/parallel.h>
#include <dcurves/image/image_io.h>

#include "testing.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <tuple>


#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>

using namespace dcurves;
using namespace dcurves::testing;

namespace {

const char* kPython = "/usr/bin/python3";

Image gradient(int w, int h) {
  Image img;
  img.width = w;
  img.height = h;
  img.rgb.resize(std::size_t(w) * h * 3);
  for (int i = 0; i < h; ++i)
    for (int j = 0; j < w; ++j) {
      float* p = img.pixel(i, j);
      p[0] = float(j) / float(std::max(w - 1, 1));
      p[1] = float(i) / float(std::max(h - 1, 1));
      p[2] = 0.5f + 0.5f * std::sin(0.05f * float(i + 2 * j));
    }
  return img;
}

// Pixels as OpenImageIO decodes them, as floats in [0,1] (nch channels).
std::vector<float> oiio_pixels(const fs::path& p, int& w, int& h, int& nch) {
  auto in = OIIO::ImageInput::open(p.string());
  if (!in) return {};
  const auto& s = in->spec();
  w = s.width, h = s.height, nch = s.nchannels;
  std::vector<float> v(std::size_t(w) * h * nch);
  in->read_image(0, 0, 0, nch, OIIO::TypeDesc::FLOAT, v.data());
  in->close();
  return v;
}

bool have_pypng() { return run_command(std::string(kPython) + " -c 'import png'") == 0; }

std::vector<std::uint8_t> bytes_of(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}
void write_bytes(const fs::path& p, const std::vector<std::uint8_t>& b) {
  std::ofstream f(p, std::ios::binary);
  f.write(reinterpret_cast<const char*>(b.data()), std::streamsize(b.size()));
}

}  // namespace

// The writer deflates bands of rows in parallel and joins them into one
// zlib stream: zlib bands ending on a sync flush, then a libdeflate tail
// (half the rows, at most ~1.5 MiB). Cases: the tail alone (1 row, 2 rows),
// one zlib band and the tail (61x37), several (400x1500), a capped tail
// (400x3000: 1309 tail rows, 8-bit), zlib bands alone (level 0: stored), at
// the run-length (1) and LZ77 levels (2, 6, 9).
TEST(ImagePng, WritesExactValuesThatOpenImageIoReads) {
  for (const auto& [W, H, level] :
       {std::tuple{5, 1, 1}, std::tuple{7, 2, 6}, std::tuple{61, 37, 1}, std::tuple{400, 1500, 0},
        std::tuple{400, 1500, 1}, std::tuple{400, 1500, 2}, std::tuple{400, 1500, 6},
        std::tuple{400, 3000, 1}, std::tuple{300, 900, 9}})
  for (int bits : {8, 16}) {
    SCOPED_TRACE(std::to_string(W) + "x" + std::to_string(H) + " level " + std::to_string(level));
    const Image img = gradient(W, H);
    const fs::path p = temp_dir() / ("g" + std::to_string(bits) + ".png");
    ImageWriteOptions o;
    o.bits = bits;
    o.png_level = level;
    o.force = true;
    ASSERT_TRUE(write_image(img, p.string(), o));
    int w, h, n;
    auto px = oiio_pixels(p, w, h, n);
    ASSERT_EQ(w, W);
    ASSERT_EQ(h, H);
    ASSERT_EQ(n, 3);
    const double q = bits == 16 ? 65535 : 255;
    for (std::size_t k = 0; k < px.size(); ++k)
      ASSERT_EQ(std::lround(px[k] * q), std::lround(std::clamp(double(img.rgb[k]), 0.0, 1.0) * q))
          << bits << " bits, sample " << k;
    // And our reader gets the quantized values back.
    auto back = read_image(p.string());
    ASSERT_TRUE(back) << back.error().to_string();
    for (std::size_t k = 0; k < px.size(); ++k) ASSERT_FLOAT_EQ(back->rgb[k], px[k]);
  }
}

// The bytes are the same whatever the thread count (bands depend on the
// image size only), and pypng, which checks every chunk's CRC and the zlib
// stream's Adler-32, reads the file to the same values.
TEST(ImagePng, BytesDoNotDependOnThreadsAndPypngReadsThem) {
  const Image img = gradient(333, 2001);
  std::vector<std::uint8_t> ref;
  for (int threads : {1, 2, 3}) {
    ThreadCountScope scope(threads);
    auto b = encode_png(img, 8, 1);
    ASSERT_TRUE(b) << b.error().to_string();
    if (ref.empty()) ref = *b;
    else EXPECT_TRUE(*b == ref) << threads << " threads";
  }
  if (!have_pypng()) GTEST_SKIP() << "python3-png is not installed (scripts/setup installs it)";
  const fs::path p = temp_dir() / "bands.png", out = temp_dir() / "bands.txt";
  write_bytes(p, ref);
  ASSERT_EQ(run_command(std::string(kPython) + " -c 'import png,sys; w,h,rows,i=png.Reader(filename=sys.argv[1]).read(); "
                                            "open(sys.argv[2],\"w\").write(\" \".join(str(v) for r in rows for v in r))' " +
                        p.string() + " " + out.string()),
            0);
  std::ifstream f(out);
  std::size_t k = 0;
  for (long v; f >> v; ++k) {
    ASSERT_LT(k, img.rgb.size());
    ASSERT_EQ(v, std::lround(std::clamp(double(img.rgb[k]), 0.0, 1.0) * 255)) << "sample " << k;
  }
  EXPECT_EQ(k, img.rgb.size());
}

// Quantization is round(clamp(v, 0, 1)·255) with halves up, exactly: the
// floats nearest each k + 1/2 on both sides, out-of-range values and
// non-finite ones (NaN and -inf to 0, +inf to 255), as OpenImageIO reads them.
TEST(ImagePng, QuantizesHalvesUpAndClampsNonFinite) {
  Image img;
  std::vector<float> v = {0.f, 1.f, -0.25f, 1.5f, std::nanf(""), -INFINITY, INFINITY};
  std::vector<long> want = {0, 255, 0, 255, 0, 0, 255};
  for (int k = 0; k < 255; ++k) {
    const float m = float((k + 0.5) / 255.0);  // nearest float to the midpoint
    for (float x : {std::nextafter(m, 0.f), m, std::nextafter(m, 1.f)}) {
      v.push_back(x);
      want.push_back(double(x) * 255 >= k + 0.5 ? k + 1 : k);
    }
  }
  while (v.size() % 3) v.push_back(0.f), want.push_back(0);
  img.width = int(v.size() / 3);
  img.height = 2;
  img.rgb = v;
  img.rgb.insert(img.rgb.end(), v.begin(), v.end());
  const fs::path p = temp_dir() / "quantize.png";
  ImageWriteOptions o;
  o.force = true;
  ASSERT_TRUE(write_image(img, p.string(), o));
  int w, h, n;
  auto px = oiio_pixels(p, w, h, n);
  ASSERT_EQ(px.size(), 2 * v.size());
  for (std::size_t k = 0; k < px.size(); ++k)
    ASSERT_EQ(std::lround(px[k] * 255), want[k % v.size()]) << "sample " << k << ", value " << v[k % v.size()];
}

// A photo-like image for the ISA check: noise on a gradient, so that every
// branch of the Paeth predictor is taken, with out-of-range and non-finite
// samples.
static Image noisy(int w, int h) {
  Image img = gradient(w, h);
  std::mt19937 g(7);
  std::uniform_real_distribution<float> u(-0.3f, 0.3f);
  for (float& v : img.rgb) v += u(g);
  img.rgb[5] = std::nanf(""), img.rgb[11] = INFINITY, img.rgb[17] = -INFINITY;
  return img;
}

// Run by BaselineAndAvx2KernelsWriteTheSameBytes in a child process with
// DCURVES_ISA=0 (without DCURVES_PNG_ISA_OUT it checks nothing).
TEST(ImagePng, IsaChild) {
  const char* out = std::getenv("DCURVES_PNG_ISA_OUT");
  if (!out) GTEST_SKIP() << "run by ImagePng.BaselineAndAvx2KernelsWriteTheSameBytes";
  for (int bits : {8, 16}) {
    auto b = encode_png(noisy(257, 300), bits, 1);
    ASSERT_TRUE(b);
    write_bytes(std::string(out) + std::to_string(bits), *b);
  }
}

// The row kernels (quantizer, Paeth filter) have an AVX2 copy and a
// baseline one (DCURVES_ISA=0 forces it): both write the same bytes.
TEST(ImagePng, BaselineAndAvx2KernelsWriteTheSameBytes) {
  const fs::path out = temp_dir() / "isa0-";
  ASSERT_EQ(run_self("ImagePng.IsaChild", {"DCURVES_ISA=0", "DCURVES_PNG_ISA_OUT=" + out.string()}), 0);
  for (int bits : {8, 16}) {
    auto b = encode_png(noisy(257, 300), bits, 1);
    ASSERT_TRUE(b);
    const auto base = bytes_of(out.string() + std::to_string(bits));
    ASSERT_FALSE(base.empty()) << bits << " bits";
    EXPECT_TRUE(*b == base) << bits << " bits: the baseline kernels wrote other bytes";
  }
}

// Every colour type pypng writes (grey 1–16 bits, grey+alpha, RGB, RGBA,
// palette with transparency, interlaced) decodes to the values pypng reads,
// with alpha composited over white.
TEST(ImagePng, ReadsEveryColourTypeAsPypngDoes) {
  if (!have_pypng()) GTEST_SKIP() << "python3-png is not installed (scripts/setup installs it)";
  const fs::path dir = temp_dir();
  const std::string script = R"PY(
import png, sys, os
d = sys.argv[1]
W, H = 13, 7
def rows(ch, maxv):
    return [[(x * 37 + y * 11 + c * 53) % (maxv + 1) for x in range(W) for c in range(ch)] for y in range(H)]
cases = [
  ("grey1", dict(greyscale=True, bitdepth=1), 1, 1),
  ("grey4", dict(greyscale=True, bitdepth=4), 1, 15),
  ("grey8", dict(greyscale=True, bitdepth=8), 1, 255),
  ("grey16", dict(greyscale=True, bitdepth=16), 1, 65535),
  ("greyalpha8", dict(greyscale=True, alpha=True, bitdepth=8), 2, 255),
  ("rgb8i", dict(greyscale=False, bitdepth=8, interlace=True), 3, 255),
  ("rgb16", dict(greyscale=False, bitdepth=16), 3, 65535),
  ("rgba8", dict(greyscale=False, alpha=True, bitdepth=8), 4, 255),
  ("rgba16i", dict(greyscale=False, alpha=True, bitdepth=16, interlace=True), 4, 65535),
]
for name, kw, ch, maxv in cases:
    with open(os.path.join(d, name + ".png"), "wb") as f:
        png.Writer(W, H, **kw).write(f, rows(ch, maxv))
pal = [(255, 0, 0, 255), (0, 128, 255, 128), (10, 200, 30, 0), (250, 250, 0, 255)]
with open(os.path.join(d, "palette.png"), "wb") as f:
    png.Writer(W, H, palette=pal, bitdepth=2).write(f, [[(x + y) % 4 for x in range(W)] for y in range(H)])
# The reference: pypng's own decode to RGBA floats, one line per file.
for name in [c[0] for c in cases] + ["palette"]:
    r = png.Reader(filename=os.path.join(d, name + ".png"))
    w, h, px, info = r.asRGBA()
    maxv = 2 ** info["bitdepth"] - 1 if info.get("palette") is None else 255
    if info["bitdepth"] < 8 and info.get("palette") is None: maxv = 2 ** info["bitdepth"] - 1
    vals = []
    for row in px:
        row = list(row)
        for k in range(0, len(row), 4):
            a = row[k + 3] / maxv
            for c in range(3):
                vals.append(row[k + c] / maxv * a + (1 - a))
    print(name, " ".join("%.9g" % v for v in vals))
)PY";
  write_text(dir / "make.py", script);
  std::string out;
  ASSERT_EQ(run_command(std::string(kPython) + " " + quote((dir / "make.py").string()) + " " +
                            quote(dir.string()),
                        &out),
            0)
      << out;
  std::istringstream lines(out);
  std::string name;
  int files = 0;
  while (lines >> name) {
    std::string rest;
    std::getline(lines, rest);
    std::istringstream vs(rest);
    std::vector<double> ref{std::istream_iterator<double>(vs), {}};
    auto img = read_image((dir / (name + ".png")).string());
    ASSERT_TRUE(img) << name << ": " << img.error().to_string();
    ASSERT_EQ(img->width, 13) << name;
    ASSERT_EQ(img->height, 7) << name;
    ASSERT_EQ(ref.size(), img->rgb.size()) << name;
    for (std::size_t k = 0; k < ref.size(); ++k)
      ASSERT_NEAR(img->rgb[k], ref[k], 1e-6) << name << " sample " << k;
    ++files;
  }
  EXPECT_EQ(files, 10);
}

TEST(ImageJpeg, WriteAndReadAgreeWithLibjpegTools) {
  if (!have_program("djpeg") || !have_program("cjpeg"))
    GTEST_SKIP() << "libjpeg-turbo-progs is not installed (scripts/setup installs it)";
  const fs::path dir = temp_dir();
  const Image img = gradient(80, 48);
  ImageWriteOptions o;
  o.quality = 95;
  ASSERT_TRUE(write_image(img, (dir / "a.jpg").string(), o));
  // djpeg decodes our file; our reader must give the same pixels (same IDCT).
  ASSERT_EQ(run_command("djpeg -pnm -outfile " + quote((dir / "a.ppm").string()) + " " +
                        quote((dir / "a.jpg").string())),
            0);
  int w, h, n;
  auto ref = oiio_pixels(dir / "a.ppm", w, h, n);
  ASSERT_EQ(w, 80);
  ASSERT_EQ(n, 3);
  auto back = read_image((dir / "a.jpg").string());
  ASSERT_TRUE(back) << back.error().to_string();
  double err = 0;
  for (std::size_t k = 0; k < ref.size(); ++k) {
    ASSERT_NEAR(back->rgb[k], ref[k], 1.5 / 255) << k;
    err = std::max(err, std::fabs(double(back->rgb[k]) - img.rgb[k]));
  }
  EXPECT_LT(err, 0.1);  // quality 95 of a smooth image
  // A greyscale JPEG made by cjpeg: grey replicated.
  ASSERT_EQ(run_command("cjpeg -grayscale -outfile " + quote((dir / "g.jpg").string()) + " " +
                        quote((dir / "a.ppm").string())),
            0);
  ASSERT_EQ(run_command("djpeg -pnm -outfile " + quote((dir / "g.pgm").string()) + " " +
                        quote((dir / "g.jpg").string())),
            0);
  auto gref = oiio_pixels(dir / "g.pgm", w, h, n);
  ASSERT_EQ(n, 1);
  auto grey = read_image((dir / "g.jpg").string());
  ASSERT_TRUE(grey);
  for (std::size_t p = 0; p < gref.size(); ++p)
    for (int c = 0; c < 3; ++c) ASSERT_NEAR(grey->rgb[3 * p + c], gref[p], 1.5 / 255);
}

TEST(ImageRead, TruncatedFilesAreErrors) {
  const fs::path dir = temp_dir();
  const Image img = gradient(200, 120);
  ASSERT_TRUE(write_image(img, (dir / "a.png").string()));
  ASSERT_TRUE(write_image(img, (dir / "a.jpg").string()));
  for (const char* name : {"a.png", "a.jpg"}) {
    auto b = bytes_of(dir / name);
    b.resize(b.size() / 2);
    const fs::path cut = dir / (std::string("cut-") + name);
    write_bytes(cut, b);
    auto r = read_image(cut.string());
    ASSERT_FALSE(r) << name;
    EXPECT_EQ(r.error().code, ErrorCode::Io);
    EXPECT_NE(r.error().message.find("truncated"), std::string::npos) << r.error().message;
    EXPECT_EQ(r.error().file, cut.string());
  }
  // With allow_truncated a JPEG keeps its top half and says so.
  ImageReadOptions o;
  o.allow_truncated = true;
  std::string warning;
  auto r = read_image_with_warning((dir / "cut-a.jpg").string(), warning, o);
  ASSERT_TRUE(r) << r.error().to_string();
  EXPECT_NE(warning.find("grey"), std::string::npos) << warning;
  EXPECT_NEAR(r->pixel(2, 100)[0], img.pixel(2, 100)[0], 0.05);
}

TEST(ImageRead, CorruptPngIsAnError) {
  const fs::path dir = temp_dir();
  ASSERT_TRUE(write_image(gradient(64, 64), (dir / "a.png").string()));
  auto b = bytes_of(dir / "a.png");
  // Flip bits in the middle of the IDAT data: its CRC no longer matches.
  for (std::size_t k = b.size() / 2; k < b.size() / 2 + 16; ++k) b[k] ^= 0x5a;
  write_bytes(dir / "bad.png", b);
  auto r = read_image((dir / "bad.png").string());
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::Io);
  // Not an image at all.
  write_text(dir / "x.png", "hello, not a png");
  auto t = read_image((dir / "x.png").string());
  ASSERT_FALSE(t);
}

TEST(ImageRead, SizeLimitIsCheckedFromTheHeader) {
  const fs::path dir = temp_dir();
  ASSERT_TRUE(write_image(gradient(300, 20), (dir / "a.png").string()));
  ASSERT_TRUE(write_image(gradient(300, 20), (dir / "a.jpg").string()));
  ImageReadOptions o;
  o.max_side = 256;
  for (const char* n : {"a.png", "a.jpg"}) {
    auto r = read_image((dir / n).string(), o);
    ASSERT_FALSE(r) << n;
    EXPECT_EQ(r.error().code, ErrorCode::Limit) << n;
  }
}

TEST(ImageWrite, PluginFormatsRoundTrip) {
  const fs::path dir = temp_dir();
  const Image img = gradient(40, 30);
  for (const char* name : {"a.tif", "a.exr"}) {
    ImageWriteOptions o;
    o.bits = std::string(name) == "a.exr" ? 32 : 16;
    Status s = write_image(img, (dir / name).string(), o);
    ASSERT_TRUE(s) << s.error().to_string();
    auto back = read_image((dir / name).string());
    ASSERT_TRUE(back) << back.error().to_string();
    for (std::size_t k = 0; k < img.rgb.size(); ++k)
      ASSERT_NEAR(back->rgb[k], std::clamp(img.rgb[k], 0.0f, 1.0f), 1e-4) << name << " " << k;
  }
}

TEST(ImageWrite, OptionsAreCheckedFromOneTable) {
  EXPECT_TRUE(check_image_output("a.png", {}));
  EXPECT_TRUE(check_image_output("a.JPG", {}));
  ImageWriteOptions o;
  o.bits = 16;
  EXPECT_FALSE(check_image_output("a.jpg", o));
  EXPECT_TRUE(check_image_output("a.tif", o));
  o.bits = 32;
  EXPECT_TRUE(check_image_output("a.exr", o));
  EXPECT_FALSE(check_image_output("a.png", o));
  auto s = check_image_output("a.xyz", {});
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find(".png"), std::string::npos);
  EXPECT_EQ(image_codec_for("x.png"), ImageCodec::Png);
  EXPECT_EQ(image_codec_for("x.jpeg"), ImageCodec::Jpeg);
  EXPECT_EQ(image_codec_for("x.exr"), ImageCodec::Plugin);
}
