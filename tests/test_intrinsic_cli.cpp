// SPDX-License-Identifier: GPL-3.0-or-later
// `dcurves intrinsic` and `dcurves relight` (thesis Part IV ch. 7): the
// outputs written and readable, the fixed strokes' values kept, --colored's
// RGB illumination, relight --invert equal to (1 - s)·R of intrinsic's own
// outputs, the warnings (unconstrained regions, strokes outside, a scaled
// canvas), and bad input refused with nothing left at the outputs.
#include <dcurves/image/image_io.h>

#include "testing.h"

#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

namespace dcurves {
namespace {

namespace fs = std::filesystem;
using testing::quote;

constexpr int kW = 48, kH = 32;

int cli(const std::string& command, const std::string& args, std::string* out) {
  return testing::run_command(quote(testing::cli_path().string()) + " " + command + " " + args + " 2>&1", out);
}
bool has(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

// The photo: two reflectances (left warm, right cool, a faint texture)
// under light falling from 1 at the top row to 0.35 at the bottom; `light`
// tints it per channel. Written sRGB-encoded.
fs::path write_photo(const fs::path& dir, const std::array<float, 3>& light = {1, 1, 1}, int w = kW, int h = kH) {
  Image im;
  im.width = w, im.height = h;
  im.rgb.resize(std::size_t(w) * h * 3);
  for (int i = 0; i < h; ++i)
    for (int j = 0; j < w; ++j) {
      const float s = 1.f - 0.65f * float(i) / float(h - 1);
      const float t = 0.05f * float(std::sin(0.9 * j + 1.7 * i));
      const float r[3] = {0.8f + t, 0.35f + t, 0.2f + t}, b[3] = {0.2f + t, 0.5f + t, 0.85f - t};
      const float* refl = j < w / 2 ? r : b;
      for (int c = 0; c < 3; ++c) im.pixel(i, j)[c] = linear_to_srgb(refl[c] * s * light[c]);
    }
  const fs::path p = dir / "photo.png";
  EXPECT_TRUE(write_image(im, p.string(), {.bits = 16}));
  return p;
}

// A stroke file on a w×h canvas with the given <path> elements.
fs::path write_strokes(const fs::path& dir, const std::string& paths, double w = kW, double h = kH,
                       const std::string& name = "strokes.svg") {
  const fs::path p = dir / name;
  testing::write_text(p, "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:dcv=\"urn:dcurves:diffusion-curves\" "
                         "width=\"" + std::to_string(w) + "\" height=\"" + std::to_string(h) + "\">\n" +
                             paths + "</svg>\n");
  return p;
}

// Fully lit along the top rows; constant reflectance across each half.
const std::string kFixedTop =
    "<path dcv:constraint=\"fixed\" d=\"M 1 1 L 47 1\" stroke=\"#ffffff\" stroke-width=\"2\" fill=\"none\"/>\n";
const std::string kReflectance =
    "<path dcv:constraint=\"reflectance\" d=\"M 6 4 L 6 28\" stroke=\"#ff0000\" stroke-width=\"3\" fill=\"none\"/>\n"
    "<path class=\"dcv-reflectance\" d=\"M 40 4 L 40 28\" stroke=\"#0000ff\" stroke-width=\"3\" fill=\"none\"/>\n";

Image read(const fs::path& p) {
  auto im = read_image(p.string());
  EXPECT_TRUE(im) << p << ": " << (im ? "" : im.error().to_string());
  return im ? *im : Image{};
}

TEST(IntrinsicCli, HelpExplains) {
  std::string out;
  ASSERT_EQ(cli("intrinsic", "--help", &out), 0) << out;
  for (const char* w : {"--strokes", "spec/strokes.md", "fixed", "reflectance", "--illumination", "--colored",
                        "--window", "--levels", "--epsilon", "--weight", "--tolerance", "--linear-input",
                        "--preview", "--threads", "Examples:"})
    EXPECT_TRUE(has(out, w)) << w;
  ASSERT_EQ(cli("relight", "--help", &out), 0) << out;
  for (const char* w : {"--strokes", "spec/strokes.md", "--invert", "--tint", "--gain", "Fig. 7.14", "Examples:"})
    EXPECT_TRUE(has(out, w)) << w;
}

TEST(IntrinsicCli, OutputsAreWrittenAndReadable) {
  const fs::path dir = testing::temp_dir();
  const fs::path photo = write_photo(dir), strokes = write_strokes(dir, kFixedTop + kReflectance);
  std::string out;
  ASSERT_EQ(cli("intrinsic", quote(photo.string()) + " --strokes " + quote(strokes.string()) + " -o " +
                                 quote((dir / "r.png").string()) + " --illumination " +
                                 quote((dir / "s.png").string()) + " -q",
                &out),
            0)
      << out;
  const Image r = read(dir / "r.png"), s = read(dir / "s.png");
  ASSERT_EQ(r.width, kW);
  ASSERT_EQ(r.height, kH);
  ASSERT_EQ(s.width, kW);
  ASSERT_EQ(s.height, kH);
  // Grey illumination, fully lit where fixed, darker at the bottom.
  for (std::size_t k = 0; k < s.rgb.size(); k += 3) {
    ASSERT_EQ(s.rgb[k], s.rgb[k + 1]) << k / 3;
    ASSERT_EQ(s.rgb[k], s.rgb[k + 2]) << k / 3;
  }
  EXPECT_NEAR(s.pixel(1, 20)[0], 1.f, 2.f / 255);
  EXPECT_LT(s.pixel(kH - 1, 20)[0], s.pixel(2, 20)[0] - 0.1f);
  // Nothing else in the folder (no temporary file left).
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 4u);
}

TEST(IntrinsicCli, MissingStrokesFileIsAnError) {
  const fs::path dir = testing::temp_dir();
  const fs::path photo = write_photo(dir);
  std::string out;
  EXPECT_EQ(cli("intrinsic", quote(photo.string()) + " --strokes " + quote((dir / "none.svg").string()) + " -o " +
                                 quote((dir / "r.png").string()),
                &out),
            1);
  EXPECT_TRUE(has(out, "none.svg")) << out;
  EXPECT_FALSE(fs::exists(dir / "r.png"));
}

TEST(IntrinsicCli, NoOutputIsAnError) {
  const fs::path dir = testing::temp_dir();
  const fs::path photo = write_photo(dir), strokes = write_strokes(dir, kFixedTop);
  std::string out;
  EXPECT_EQ(cli("intrinsic", quote(photo.string()) + " --strokes " + quote(strokes.string()), &out), 1);
  EXPECT_TRUE(has(out, "--illumination")) << out;
}

TEST(IntrinsicCli, AspectMismatchLeavesNoOutput) {
  const fs::path dir = testing::temp_dir();
  const fs::path photo = write_photo(dir), strokes = write_strokes(dir, kFixedTop, 100, 100);
  std::string out;
  EXPECT_EQ(cli("intrinsic", quote(photo.string()) + " --strokes " + quote(strokes.string()) + " -o " +
                                 quote((dir / "r.png").string()) + " --illumination " +
                                 quote((dir / "s.png").string()),
                &out),
            1);
  EXPECT_TRUE(has(out, "aspect ratio")) << out;
  EXPECT_TRUE(has(out, "100x100")) << out;
  EXPECT_FALSE(fs::exists(dir / "r.png"));
  EXPECT_FALSE(fs::exists(dir / "s.png"));
}

TEST(IntrinsicCli, StrokesOnALargerCanvasAreScaled) {
  const fs::path dir = testing::temp_dir();
  const fs::path photo = write_photo(dir);
  // The top stroke on a canvas twice the photo's size: fixed at rows 0-1 still.
  const fs::path strokes = write_strokes(
      dir, "<path dcv:constraint=\"fixed\" d=\"M 2 2 L 94 2\" stroke=\"#fff\" stroke-width=\"4\" fill=\"none\"/>\n",
      2 * kW, 2 * kH);
  std::string out;
  ASSERT_EQ(cli("intrinsic", quote(photo.string()) + " --strokes " + quote(strokes.string()) + " --illumination " +
                                 quote((dir / "s.png").string()),
                &out),
            0)
      << out;
  EXPECT_TRUE(has(out, "scaled")) << out;
  EXPECT_NEAR(read(dir / "s.png").pixel(1, 20)[0], 1.f, 2.f / 255);
}

TEST(IntrinsicCli, UnconstrainedRegionWarns) {
  const fs::path dir = testing::temp_dir();
  const fs::path photo = write_photo(dir), strokes = write_strokes(dir, kReflectance);
  std::string out;
  ASSERT_EQ(cli("intrinsic", quote(photo.string()) + " --strokes " + quote(strokes.string()) + " -o " +
                                 quote((dir / "r.png").string()),
                &out),
            0)
      << out;
  EXPECT_TRUE(has(out, "warning: a region of")) << out;
  EXPECT_TRUE(has(out, "has no fixed-illumination stroke")) << out;
  EXPECT_TRUE(fs::exists(dir / "r.png"));
  // -q keeps it quiet.
  ASSERT_EQ(cli("intrinsic", quote(photo.string()) + " --strokes " + quote(strokes.string()) + " -o " +
                                 quote((dir / "r.png").string()) + " -q",
                &out),
            0);
  EXPECT_FALSE(has(out, "warning")) << out;
}

TEST(IntrinsicCli, StrokesOutsideThePhotoWarn) {
  const fs::path dir = testing::temp_dir();
  const fs::path photo = write_photo(dir);
  const fs::path strokes = write_strokes(
      dir, kFixedTop + "<path dcv:constraint=\"illumination\" d=\"M 200 200 L 240 220\" stroke=\"#0f0\" "
                       "stroke-width=\"3\" fill=\"none\"/>\n");
  std::string out;
  ASSERT_EQ(cli("intrinsic", quote(photo.string()) + " --strokes " + quote(strokes.string()) + " -o " +
                                 quote((dir / "r.png").string()),
                &out),
            0)
      << out;
  EXPECT_TRUE(has(out, "1 stroke lies outside the photo")) << out;
}

TEST(IntrinsicCli, ColoredWritesAColourIllumination) {
  const fs::path dir = testing::temp_dir();
  const fs::path photo = write_photo(dir, {1.f, 0.7f, 0.45f});
  const fs::path strokes = write_strokes(
      dir, "<path dcv:constraint=\"fixed\" dcv:illumination=\"1 0.5 0.25\" d=\"M 1 1 L 47 1\" stroke=\"#fff\" "
           "stroke-width=\"2\" fill=\"none\"/>\n" + kReflectance);
  std::string out;
  ASSERT_EQ(cli("intrinsic", "--colored " + quote(photo.string()) + " --strokes " + quote(strokes.string()) +
                                 " --illumination " + quote((dir / "s.png").string()) + " --bits 16 -q",
                &out),
            0)
      << out;
  const Image s = read(dir / "s.png");
  ASSERT_EQ(s.width, kW);
  const float* p = s.pixel(1, 20);
  EXPECT_NEAR(srgb_to_linear(p[0]), 1.0f, 0.01f);
  EXPECT_NEAR(srgb_to_linear(p[1]), 0.5f, 0.01f);
  EXPECT_NEAR(srgb_to_linear(p[2]), 0.25f, 0.01f);
}

// An EXR's linear RGB as OpenImageIO reads it (read_image clamps to [0,1]).
std::vector<float> exr_rgb(const fs::path& p, int& w, int& h) {
  auto in = OIIO::ImageInput::open(p.string());
  if (!in) return {};
  w = in->spec().width, h = in->spec().height;
  std::vector<float> v(std::size_t(w) * h * 3);
  in->read_image(0, 0, 0, 3, OIIO::TypeDesc::FLOAT, v.data());
  in->close();
  return v;
}

// relight --invert: R·(1 - s), from the same decomposition as intrinsic's
// two outputs (float EXR: linear, nothing clamped or quantised).
TEST(IntrinsicCli, RelightInvertIsOneMinusSTimesR) {
  const fs::path dir = testing::temp_dir();
  const fs::path photo = write_photo(dir), strokes = write_strokes(dir, kFixedTop + kReflectance);
  const std::string args = quote(photo.string()) + " --strokes " + quote(strokes.string()) + " --bits 32 -q";
  std::string out;
  ASSERT_EQ(cli("intrinsic", args + " -o " + quote((dir / "r.exr").string()) + " --illumination " +
                                 quote((dir / "s.exr").string()),
                &out),
            0)
      << out;
  ASSERT_EQ(cli("relight", args + " --invert -o " + quote((dir / "n.exr").string()), &out), 0) << out;
  int w = 0, h = 0, ws = 0, hs = 0, wn = 0, hn = 0;
  const std::vector<float> r = exr_rgb(dir / "r.exr", w, h), s = exr_rgb(dir / "s.exr", ws, hs),
                           n = exr_rgb(dir / "n.exr", wn, hn);
  ASSERT_EQ(w, kW);
  ASSERT_EQ(h, kH);
  ASSERT_EQ(ws, kW);
  ASSERT_EQ(wn, kW);
  ASSERT_EQ(hn, kH);
  int checked = 0;
  for (std::size_t k = 0; k < r.size(); ++k) {
    if (s[k] > 1) continue;  // 1 - s < 0: how it is clamped is relight's
    const float want = r[k] * (1 - s[k]);
    ASSERT_NEAR(n[k], want, 1e-4f + 1e-4f * want) << "pixel " << k / 3 << " channel " << k % 3;
    ++checked;
  }
  EXPECT_GT(checked, kW * kH);
}

TEST(IntrinsicCli, RelightRefusesABadTint) {
  const fs::path dir = testing::temp_dir();
  const fs::path photo = write_photo(dir), strokes = write_strokes(dir, kFixedTop);
  std::string out;
  EXPECT_EQ(cli("relight", quote(photo.string()) + " --strokes " + quote(strokes.string()) + " --tint 1,2 -o " +
                               quote((dir / "n.png").string()),
                &out),
            1);
  EXPECT_TRUE(has(out, "--tint")) << out;
  EXPECT_FALSE(fs::exists(dir / "n.png"));
}

TEST(IntrinsicCli, ReadOnlyOutputNeedsForce) {
  const fs::path dir = testing::temp_dir();
  const fs::path photo = write_photo(dir), strokes = write_strokes(dir, kFixedTop);
  const fs::path r = dir / "r.png";
  testing::write_text(r, "old");
  ASSERT_EQ(::chmod(r.c_str(), 0444), 0);
  const std::string args = quote(photo.string()) + " --strokes " + quote(strokes.string()) + " -o " + quote(r.string());
  std::string out;
  EXPECT_EQ(cli("intrinsic", args, &out), 1);
  EXPECT_EQ(testing::read_text(r), "old");
  ASSERT_EQ(cli("intrinsic", args + " --force", &out), 0) << out;
  EXPECT_EQ(read(r).width, kW);
}

TEST(IntrinsicCli, OutputThatIsAnInputIsRefused) {
  const fs::path dir = testing::temp_dir();
  const fs::path photo = write_photo(dir), strokes = write_strokes(dir, kFixedTop);
  const std::string in = quote(photo.string()) + " --strokes " + quote(strokes.string());
  std::string out;
  EXPECT_EQ(cli("intrinsic", in + " -o " + quote(photo.string()), &out), 1);
  EXPECT_TRUE(has(out, "input")) << out;
  const std::string s = quote((dir / "s.png").string());
  EXPECT_EQ(cli("intrinsic", in + " -o " + s + " --illumination " + s, &out), 1);
  EXPECT_TRUE(has(out, "same file")) << out;
  EXPECT_FALSE(fs::exists(dir / "s.png"));
}

TEST(IntrinsicCli, VerboseReportsLevelsAndPreviewIsWritten) {
  const fs::path dir = testing::temp_dir();
  const fs::path photo = write_photo(dir, {1, 1, 1}, 96, 64), strokes = write_strokes(
      dir, "<path dcv:constraint=\"fixed\" d=\"M 2 2 L 94 2\" stroke=\"#fff\" stroke-width=\"4\" fill=\"none\"/>\n",
      96, 64);
  std::string out;
  ASSERT_EQ(cli("intrinsic", quote(photo.string()) + " --strokes " + quote(strokes.string()) + " --levels 2 -o " +
                                 quote((dir / "r.png").string()) + " --preview " +
                                 quote((dir / "p.png").string()) + " -v --progress none",
                &out),
            0)
      << out;
  const std::size_t coarse = out.find("level 1"), fine = out.find("level 0");
  ASSERT_NE(coarse, std::string::npos) << out;
  ASSERT_NE(fine, std::string::npos) << out;
  EXPECT_LT(coarse, fine) << out;  // the coarse level first
  for (const char* w : {"iterations per level", "residual", "non-zeros", "pixels fixed", "matrices"})
    EXPECT_TRUE(has(out, w)) << w << "\n" << out;
  const Image p = read(dir / "p.png");
  EXPECT_EQ(p.width, 96);
  EXPECT_EQ(p.height, 64);
}

// JSON lines only (-q: no warnings; --progress json wins over it).
TEST(IntrinsicCli, JsonProgressEndsEachStageAtOne) {
  const fs::path dir = testing::temp_dir();
  const fs::path photo = write_photo(dir), strokes = write_strokes(dir, kFixedTop);
  std::string out;
  ASSERT_EQ(cli("intrinsic", quote(photo.string()) + " --strokes " + quote(strokes.string()) + " -o " +
                                 quote((dir / "r.png").string()) + " --progress json -q",
                &out),
            0)
      << out;
  std::istringstream lines(out);
  bool matrices = false, solve = false;
  for (std::string l; std::getline(lines, l);) {
    ASSERT_TRUE(l.starts_with("{\"stage\":\"") && l.ends_with("}")) << l;
    const bool last = has(l, "\"fraction\":1,");
    matrices |= last && has(l, "\"stage\":\"matrices\"");
    solve |= last && has(l, "\"stage\":\"solve\"");
  }
  EXPECT_TRUE(matrices) << out;
  EXPECT_TRUE(solve) << out;
}

}  // namespace
}  // namespace dcurves
