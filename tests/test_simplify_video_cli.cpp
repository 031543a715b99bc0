// SPDX-License-Identifier: GPL-3.0-or-later
// `dcurves simplify-video` (thesis Part II ch. 1): thin features go and big
// ones stay on a synthetic clip, frame count, size and rate kept on a real
// one, the options wired through (the output equals simplify_video() of
// the library), and bad input refused with nothing left at the output.
#include <dcurves/convert/video.h>
#include <dcurves/image/frames.h>
#include <dcurves/image/image_io.h>

#include "frames_testing.h"
#include "testing.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace dcurves {
namespace {

namespace fs = std::filesystem;
using dcurves::testing::quote;

int cli(const std::string& args, std::string* out) {
  return testing::run_command(quote(testing::cli_path().string()) + " simplify-video " + args, out);
}

bool has(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

using dcurves::testing::listing;

constexpr int kW = 64, kH = 48;
constexpr int kLineRow = 12;                         // the thin line: rows 12 and 13
constexpr int kSquareX = 30, kSquareY = 22, kSquareSide = 18;

// Frame t of the synthetic clip: a textured background panning right by
// 1 px a frame, a bright horizontal line 2 px thick across it, and a big
// bright square moving with the background.
Image clip_frame(int t, int w = kW, int h = kH) {
  Image im;
  im.width = w, im.height = h;
  im.rgb.resize(std::size_t(w) * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double u = x - t;
      float v = float(0.35 + 0.08 * std::sin(u * 0.45 + y * 0.2) + 0.05 * std::sin(u * 1.3 - y * 0.9));
      if (y == kLineRow || y == kLineRow + 1) v = 0.95f;
      if (u >= kSquareX && u < kSquareX + kSquareSide && y >= kSquareY && y < kSquareY + kSquareSide) v = 0.9f;
      float* p = im.pixel(y, x);
      p[0] = v, p[1] = 0.9f * v, p[2] = 0.8f * v + 0.1f;
    }
  return im;
}

std::string write_clip(const fs::path& dir, int frames, int w = kW, int h = kH) {
  return dcurves::testing::write_frames(dir, frames, [&](int t) { return clip_frame(t, w, h); });
}
using dcurves::testing::byte;
using dcurves::testing::Clip;
using dcurves::testing::read_all;

TEST(SimplifyVideoCli, HelpExplainsTheMethodAndOptions) {
  std::string out;
  ASSERT_EQ(cli("--help", &out), 0) << out;
  for (const char* w : {"closing", "opening", "optical", "7×7×9", "--size", "--frames", "--flow", "--threshold",
                        "--taper", "--fps", "--max-frames", "-j,--threads", "--progress", "--force", "-v",
                        "-q", "farneback", "L2", "default 7", "default 9", "default 0.1", "default 25"})
    EXPECT_TRUE(has(out, w)) << w << "\n" << out;
  // Listed by the executable, run by the plugin.
  ASSERT_EQ(testing::run_command(quote(testing::cli_path().string()) + " --help", &out), 0) << out;
  EXPECT_TRUE(has(out, "simplify-video")) << out;
}

// The thin bright line goes in every frame, the big square stays, the
// frame count and size are kept (a pattern in, a pattern out).
TEST(SimplifyVideoCli, RemovesTheThinLineKeepsTheSquare) {
  const fs::path dir = testing::temp_dir();
  const std::string in = write_clip(dir, 20);
  fs::create_directories(dir / "out");
  const std::string out = (dir / "out" / "%04d.png").string();
  std::string log;
  ASSERT_EQ(cli(quote(in) + " -o " + quote(out), &log), 0) << log;
  const Clip c = read_all(out);
  ASSERT_EQ(c.frames.size(), 20u);
  EXPECT_EQ(c.info.width, kW);
  EXPECT_EQ(c.info.height, kH);
  for (int t = 0; t < 20; ++t) {
    const Image& f = c.frames[t];
    // The line's pixels, away from the borders: back to the background (≤ 0.35 + 0.13).
    float line_max = 0;
    for (int x = 8; x < kW - 8; ++x) line_max = std::max({line_max, f.pixel(kLineRow, x)[0], f.pixel(kLineRow + 1, x)[0]});
    EXPECT_LT(line_max, 0.55f) << "frame " << t;
    // The square's middle stays bright.
    const int cx = kSquareX + t + kSquareSide / 2, cy = kSquareY + kSquareSide / 2;
    if (cx < kW - 4) {
      EXPECT_GT(f.pixel(cy, cx)[0], 0.85f) << "frame " << t;
      EXPECT_GT(f.pixel(cy - 5, cx - 5)[0], 0.85f) << "frame " << t;
    }
  }
}

// -v: the frames, the size, the flow and filter time per frame.
TEST(SimplifyVideoCli, VerbosePrintsFramesSizeAndTimes) {
  const fs::path dir = testing::temp_dir();
  const std::string in = write_clip(dir, 6);
  std::string log;
  ASSERT_EQ(cli(quote(in) + " -o " + quote((dir / "o%d.png").string()) + " -v --frames 3", &log), 0) << log;
  EXPECT_TRUE(has(log, "simplify-video: 6 frames, 64x48 px")) << log;
  EXPECT_TRUE(has(log, "element 7x7x3")) << log;
  EXPECT_TRUE(has(log, "ms per frame")) << log;
  EXPECT_TRUE(has(log, "flow ")) << log;
  EXPECT_TRUE(has(log, "filter ")) << log;
  // Without -v, nothing on a pipe.
  ASSERT_EQ(cli(quote(in) + " -o " + quote((dir / "p%d.png").string()) + " --frames 3", &log), 0) << log;
  EXPECT_EQ(log, "");
}

// The command's output is the library's simplify_video() of the same
// frames, exactly (PNG in and out): every option reaches the filter.
TEST(SimplifyVideoCli, EqualsTheLibraryWithTheGivenOptions) {
  const fs::path dir = testing::temp_dir();
  const std::string in = write_clip(dir, 12);
  const std::string out = (dir / "o_%02d.png").string();
  std::string log;
  ASSERT_EQ(cli(quote(in) + " -o " + quote(out) +
                    " --size 5 --frames 5 --flow farneback --threshold 0.3 --taper linear -j 2",
                &log),
            0)
      << log;
  const Clip got = read_all(out);
  const Clip src = read_all(in);
  VideoSimplifyOptions o;
  o.size = 5;
  o.frames = 5;
  o.flow = OpticalFlowMethod::Farneback;
  o.threshold = 0.3;
  o.taper = Taper::Linear;
  auto want = simplify_video(src.frames, o);
  ASSERT_TRUE(want.ok()) << want.error().to_string();
  ASSERT_EQ(got.frames.size(), want->size());
  for (std::size_t t = 0; t < want->size(); ++t) {
    const auto& a = got.frames[t].rgb;
    const auto& b = (*want)[t].rgb;
    ASSERT_EQ(a.size(), b.size());
    long differ = 0;
    for (std::size_t i = 0; i < a.size(); ++i) differ += byte(a[i]) != byte(b[i]);
    EXPECT_EQ(differ, 0) << "frame " << t;
  }
  // And the defaults differ from those options (the check can fail).
  auto defaults = simplify_video(src.frames);
  ASSERT_TRUE(defaults.ok());
  long differ = 0;
  for (std::size_t i = 0; i < got.frames[6].rgb.size(); ++i)
    differ += byte(got.frames[6].rgb[i]) != byte((*defaults)[6].rgb[i]);
  EXPECT_GT(differ, 0);
}

// The first 20 frames of vtest.avi: as many frames out, the same size and rate.
TEST(SimplifyVideoCli, RealClipKeepsCountSizeAndRate) {
  const fs::path data = testing::opencv_data_dir();
  if (data.empty()) GTEST_SKIP() << "the opencv-doc data is not installed (scripts/setup)";
  const std::string in = (data / "vtest.avi").string();
  const fs::path dir = testing::temp_dir();
  const std::string out = (dir / "vtest.avi").string();
  std::string log;
  // --frames 3 keeps it short (768x576 frames); the flow is computed all the same.
  ASSERT_EQ(cli(quote(in) + " -o " + quote(out) + " --max-frames 20 --frames 3", &log), 0) << log;
  auto src = FrameReader::open(in);
  ASSERT_TRUE(src.ok()) << src.error().to_string();
  const Clip got = read_all(out);
  EXPECT_EQ(got.frames.size(), 20u);
  EXPECT_EQ(got.info.width, src->info().width);
  EXPECT_EQ(got.info.height, src->info().height);
  EXPECT_NEAR(got.info.fps, src->info().fps, 1e-3);
  EXPECT_EQ(listing(dir), std::vector<std::string>{"vtest.avi"});
}

// A pattern has no rate: --fps gives it (default 25); a video keeps its own.
TEST(SimplifyVideoCli, PatternInputGetsTheGivenFps) {
  const fs::path dir = testing::temp_dir();
  const std::string in = write_clip(dir, 5);
  std::string log;
  const std::string a = (dir / "a.avi").string(), b = (dir / "b.avi").string(), c = (dir / "c.avi").string();
  ASSERT_EQ(cli(quote(in) + " -o " + quote(a) + " --frames 3", &log), 0) << log;
  ASSERT_EQ(cli(quote(in) + " -o " + quote(b) + " --frames 3 --fps 12", &log), 0) << log;
  ASSERT_EQ(cli(quote(b) + " -o " + quote(c) + " --frames 1", &log), 0) << log;
  const Clip ca = read_all(a), cb = read_all(b), cc = read_all(c);
  EXPECT_NEAR(ca.info.fps, 25, 1e-3);
  EXPECT_NEAR(cb.info.fps, 12, 1e-3);
  EXPECT_NEAR(cc.info.fps, 12, 1e-3);
  EXPECT_EQ(ca.frames.size(), 5u);
  EXPECT_EQ(cb.frames.size(), 5u);
  EXPECT_EQ(cc.frames.size(), 5u);
}

// One frame: the per-frame closing-opening (simplify_frame), one frame out.
TEST(SimplifyVideoCli, OneFrameIsThePerFrameFilter) {
  const fs::path dir = testing::temp_dir();
  const std::string in = write_clip(dir, 1);
  const std::string out = (dir / "one%d.png").string();
  std::string log;
  ASSERT_EQ(cli(quote(in) + " -o " + quote(out), &log), 0) << log;
  const Clip got = read_all(out);
  ASSERT_EQ(got.frames.size(), 1u);
  EXPECT_FALSE(fs::exists(dir / "one1.png"));
  auto want = simplify_frame(read_all(in).frames[0], 7);
  ASSERT_TRUE(want.ok());
  long differ = 0;
  for (std::size_t i = 0; i < want->rgb.size(); ++i) differ += byte(got.frames[0].rgb[i]) != byte(want->rgb[i]);
  EXPECT_EQ(differ, 0);
}

// --- bad input: a one-line message naming the problem, status 1 (2 for
// option values), and nothing at the output (no temporary either).

void expect_refused(const std::string& args, const fs::path& out_dir, int status, const std::string& what,
                    const std::vector<std::string>& kept = {}) {
  std::string log;
  EXPECT_EQ(cli(args, &log), status) << args << "\n" << log;
  EXPECT_TRUE(has(log, what)) << args << "\n" << log;
  if (status == 1) {
    EXPECT_TRUE(log.starts_with("dcurves simplify-video: ")) << log;
    EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 1) << log;
  }
  EXPECT_EQ(listing(out_dir), kept) << args;
}

TEST(SimplifyVideoCli, MissingOrUnreadableVideoIsRefused) {
  const fs::path dir = testing::temp_dir();
  fs::create_directories(dir / "out");
  const fs::path o = dir / "out";
  expect_refused(quote((dir / "nothing.mp4").string()) + " -o " + quote((o / "x.mp4").string()), o, 1,
                 "no such video file");
  testing::write_text(dir / "text.avi", "this is not a video\n");
  expect_refused(quote((dir / "text.avi").string()) + " -o " + quote((o / "x.avi").string()), o, 1,
                 "cannot read this file as a video");
}

TEST(SimplifyVideoCli, EmptyVideoIsRefused) {
  const fs::path dir = testing::temp_dir();
  fs::create_directories(dir / "out");
  testing::write_text(dir / "empty.mp4", "");
  expect_refused(quote((dir / "empty.mp4").string()) + " -o " + quote((dir / "out" / "x.mp4").string()),
                 dir / "out", 1, "no frames");
  expect_refused(quote((dir / "none%03d.png").string()) + " -o " + quote((dir / "out" / "%d.png").string()),
                 dir / "out", 1, "no frames");
}

TEST(SimplifyVideoCli, PatternWithAGapIsRefused) {
  const fs::path dir = testing::temp_dir();
  const std::string in = write_clip(dir, 6);
  fs::remove(dir / "in" / "003.png");
  fs::create_directories(dir / "out");
  expect_refused(quote(in) + " -o " + quote((dir / "out" / "%03d.png").string()), dir / "out", 1,
                 "a gap in the frames: " + (dir / "in" / "003.png").string() + " is missing");
}

// Found at frame 4, after the writer was opened: what it wrote is removed,
// for a video and for a pattern.
TEST(SimplifyVideoCli, FramesOfDifferentSizesAreRefused) {
  const fs::path dir = testing::temp_dir();
  const std::string in = write_clip(dir, 8);
  ASSERT_TRUE(write_image(clip_frame(4, 32, 24), (dir / "in" / "004.png").string()).ok());
  fs::create_directories(dir / "out");
  expect_refused(quote(in) + " -o " + quote((dir / "out" / "x.avi").string()) + " --frames 3", dir / "out", 1,
                 "frame 4 is 32x24, the first 64x48");
  expect_refused(quote(in) + " -o " + quote((dir / "out" / "%03d.png").string()) + " --frames 3", dir / "out",
                 1, "frame 4 is 32x24, the first 64x48");
}

TEST(SimplifyVideoCli, BadOptionsAreRefused) {
  const fs::path dir = testing::temp_dir();
  const std::string in = write_clip(dir, 3);
  fs::create_directories(dir / "out");
  const fs::path o = dir / "out";
  const std::string to = " -o " + quote((o / "%03d.png").string());
  expect_refused(quote(in) + to + " --size 4", o, 2, "--size: Value 4 is not odd");
  expect_refused(quote(in) + to + " --size 257", o, 2, "--size: Value 257 not in range 1 to 255");
  expect_refused(quote(in) + to + " --frames 0", o, 2, "--frames: Value 0 not in range 1 to 99");
  expect_refused(quote(in) + to + " --frames 8", o, 2, "--frames: Value 8 is not odd");
  expect_refused(quote(in) + to + " --threshold 0", o, 2, "--threshold: Value 0 not in range");
  expect_refused(quote(in) + to + " --threshold nan", o, 2, "--threshold");
  expect_refused(quote(in) + to + " --flow lucas", o, 2, "--flow");
  expect_refused(quote(in) + to + " --fps 0", o, 2, "--fps");
  expect_refused(quote(in) + to + " --max-frames 0", o, 2, "--max-frames");
  expect_refused(quote(in) + " -o " + quote((o / "x.gif").string()), o, 1, "expected a .mp4 or .avi video");
  expect_refused(quote(in) + " -o " + quote((o / "%d.xyz").string()), o, 1, "xyz");
  expect_refused(quote(in) + " -o " + quote((o / "%d_%d.png").string()), o, 1, "-o ");
  expect_refused(quote(in) + " -o " + quote((dir / "missing" / "x.avi").string()), o, 1,
                 "the output folder " + (dir / "missing").string() + " does not exist");
  expect_refused(quote(in) + " -o -", o, 1, "standard input and output");
}

TEST(SimplifyVideoCli, OutputThatIsTheInputIsRefused) {
  const fs::path dir = testing::temp_dir();
  const std::string in = write_clip(dir, 3);
  std::string log;
  const std::string video = (dir / "in" / "v.avi").string();
  ASSERT_EQ(cli(quote(in) + " -o " + quote(video) + " --frames 1", &log), 0) << log;
  const auto before = listing(dir / "in");
  expect_refused(quote(video) + " -o " + quote(video), dir / "in", 1, "the output is the input file", before);
  // The same frames through another spelling of the folder.
  expect_refused(quote(in) + " -o " + quote((dir / "in" / "." / "%03d.png").string()), dir / "in", 1,
                 "the output is the input file", before);
}

}  // namespace
}  // namespace dcurves
