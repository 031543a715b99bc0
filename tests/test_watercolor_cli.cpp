// SPDX-License-Identifier: GPL-3.0-or-later
// `dcurves watercolor` (thesis Part III ch. 4 §1, ch. 6 §2): frame count,
// size and rate kept for frames and videos, the output equal to the
// library's WatercolorVideo with the options given (scanned textures,
// an animation's exact motion), --simplify's flatter frames, the baselines'
// texture motion, and bad input refused with nothing left at the output.
#include <dcurves/convert/motion.h>
#include <dcurves/convert/watercolor.h>
#include <dcurves/format/animation.h>
#include <dcurves/image/frames.h>
#include <dcurves/image/image_io.h>
#include <dcurves/raster/render.h>

#include "frames_testing.h"
#include "synthetic_video.h"
#include "testing.h"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace dcurves {
namespace {

namespace fs = std::filesystem;
using dcurves::testing::quote;

int cli(const std::string& args, std::string* out) {
  return testing::run_command(quote(testing::cli_path().string()) + " watercolor " + args, out);
}

bool has(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

using dcurves::testing::listing;

constexpr int kW = 64, kH = 48;
constexpr int kLineRow = 12;  // the thin line: rows 12 and 13

// Frame t of the synthetic clip: a textured background panning right by
// 1 px a frame, with a bright horizontal line 2 px thick across it.
Image clip_frame(int t, int w = kW, int h = kH) {
  Image im;
  im.width = w, im.height = h;
  im.rgb.resize(std::size_t(w) * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double u = x - t;
      float v = float(0.45 + 0.12 * std::sin(u * 0.45 + y * 0.2) + 0.08 * std::sin(u * 1.3 - y * 0.9));
      if (y == kLineRow || y == kLineRow + 1) v = 0.95f;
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

// Samples whose 8-bit values differ.
long differing(const Image& a, const Image& b) {
  EXPECT_EQ(a.rgb.size(), b.rgb.size());
  long n = 0;
  for (std::size_t i = 0; i < std::min(a.rgb.size(), b.rgb.size()); ++i) n += byte(a.rgb[i]) != byte(b.rgb[i]);
  return n;
}

// The library's output for `frames` (8-bit PNG frames, as the CLI reads them).
std::vector<Image> library(const std::vector<Image>& frames, const WatercolorOptions& o) {
  auto got = watercolor_video(frames, o);
  EXPECT_TRUE(got.ok()) << got.error().to_string();
  return got ? *got : std::vector<Image>{};
}

std::string sunrise() { return (testing::source_dir() / "samples" / "animation" / "sunrise.svg").string(); }

TEST(WatercolorCli, HelpCitesTheThesisAndTheDefaults) {
  std::string out;
  ASSERT_EQ(cli("--help", &out), 0) << out;
  for (const char* w : {"Part III", "ch. 6 §2", "ch. 4 §1", "Fig. 6.4", "--tau", "default 15,30", "--simplify",
                        "--pigment", "--paper", "--pigment-strength", "default 0.3", "--paper-strength",
                        "default 0.15", "--scale", "--seed", "--flow", "farneback", "--advection", "max-becker",
                        "shower-door", "every-frame", "--plain-contrast", "--optical-flow", "-w,--width",
                        "-H,--height", "--fps", "default 25", "default 24", "--max-frames", "-j,--threads",
                        "--progress", "--quality", "--force", "-v", "-q", "Examples:"})
    EXPECT_TRUE(has(out, w)) << w << "\n" << out;
  // Listed by the executable, run by the plugin.
  ASSERT_EQ(testing::run_command(quote(testing::cli_path().string()) + " --help", &out), 0) << out;
  EXPECT_TRUE(has(out, "watercolor")) << out;
}

// Frames in, frames out: the same count and size, nothing else left; the
// pigment changes every frame.
TEST(WatercolorCli, FramesInKeepCountAndSize) {
  const fs::path dir = testing::temp_dir();
  const std::string in = write_clip(dir, 8);
  fs::create_directories(dir / "out");
  std::string log;
  ASSERT_EQ(cli(quote(in) + " -o " + quote((dir / "out" / "%04d.png").string()), &log), 0) << log;
  EXPECT_EQ(log, "");
  const Clip src = read_all(in), got = read_all((dir / "out" / "%04d.png").string());
  ASSERT_EQ(got.frames.size(), 8u);
  EXPECT_EQ(got.info.width, kW);
  EXPECT_EQ(got.info.height, kH);
  EXPECT_EQ(listing(dir / "out").size(), 8u);
  for (std::size_t t = 0; t < 8; ++t) EXPECT_GT(differing(got.frames[t], src.frames[t]), kW * kH) << t;
}

// A pattern's rate is --fps (default 25); a video keeps its own.
TEST(WatercolorCli, FpsOfPatternsAndVideos) {
  const fs::path dir = testing::temp_dir();
  const std::string in = write_clip(dir, 5);
  const std::string a = (dir / "a.avi").string(), b = (dir / "b.avi").string(), c = (dir / "c.avi").string();
  std::string log;
  ASSERT_EQ(cli(quote(in) + " -o " + quote(a), &log), 0) << log;
  ASSERT_EQ(cli(quote(in) + " -o " + quote(b) + " --fps 12", &log), 0) << log;
  ASSERT_EQ(cli(quote(b) + " -o " + quote(c) + " --tau 2", &log), 0) << log;
  const Clip ca = read_all(a), cb = read_all(b), cc = read_all(c);
  EXPECT_NEAR(ca.info.fps, 25, 1e-3);
  EXPECT_NEAR(cb.info.fps, 12, 1e-3);
  EXPECT_NEAR(cc.info.fps, 12, 1e-3);
  for (const Clip* k : {&ca, &cb, &cc}) {
    EXPECT_EQ(k->frames.size(), 5u);
    EXPECT_EQ(k->info.width, kW);
    EXPECT_EQ(k->info.height, kH);
  }
}

// A real clip to a .mp4: as many frames, the same size and rate.
TEST(WatercolorCli, RealClipToMp4) {
  const fs::path data = testing::opencv_data_dir();
  if (data.empty()) GTEST_SKIP() << "the opencv-doc data is not installed (scripts/setup)";
  const std::string in = (data / "vtest.avi").string();
  const fs::path dir = testing::temp_dir();
  const std::string out = (dir / "v.mp4").string();
  std::string log;
  ASSERT_EQ(cli(quote(in) + " -o " + quote(out) + " --max-frames 4", &log), 0) << log;
  auto src = FrameReader::open(in);
  ASSERT_TRUE(src.ok()) << src.error().to_string();
  const Clip got = read_all(out);
  EXPECT_EQ(got.frames.size(), 4u);
  EXPECT_EQ(got.info.width, src->info().width);
  EXPECT_EQ(got.info.height, src->info().height);
  EXPECT_NEAR(got.info.fps, src->info().fps, 1e-3);
  EXPECT_EQ(listing(dir), std::vector<std::string>{"v.mp4"});
}

// Every option reaches the filter: the output is the library's, exactly.
TEST(WatercolorCli, EqualsTheLibraryWithTheGivenOptions) {
  const fs::path dir = testing::temp_dir();
  const std::string in = write_clip(dir, 9);
  const std::string out = (dir / "o%02d.png").string();
  std::string log;
  ASSERT_EQ(cli(quote(in) + " -o " + quote(out) +
                    " --tau 3,5 --pigment-strength 0.5 --paper-strength 0.05 --scale 2 --seed 7"
                    " --flow farneback --plain-contrast -j 2",
                &log),
            0)
      << log;
  const Clip src = read_all(in), got = read_all(out);
  WatercolorOptions o;
  o.tau = {3, 5};
  o.pigment = 0.5;
  o.paper = 0.05;
  o.scale = 2;
  o.seed = 7;
  o.flow = OpticalFlowMethod::Farneback;
  o.normalize_contrast = false;
  const std::vector<Image> want = library(src.frames, o);
  ASSERT_EQ(got.frames.size(), want.size());
  for (std::size_t t = 0; t < want.size(); ++t) EXPECT_EQ(differing(got.frames[t], want[t]), 0) << t;
  // And the defaults differ from those options (the check can fail).
  EXPECT_GT(differing(got.frames[4], library(src.frames, {})[4]), kW * kH);
}

// A scanned pigment texture (an image the test writes, any size): accepted,
// made periodic as the library does, and it changes the output.
TEST(WatercolorCli, ScannedTextureIsUsed) {
  const fs::path dir = testing::temp_dir();
  const std::string in = write_clip(dir, 6);
  Image scan;
  scan.width = 37, scan.height = 29;
  scan.rgb.resize(std::size_t(37) * 29 * 3);
  for (int y = 0; y < 29; ++y)
    for (int x = 0; x < 37; ++x)
      for (int c = 0; c < 3; ++c)
        scan.pixel(y, x)[c] = float(0.5 + 0.3 * std::sin(x * 0.9 + c) * std::cos(y * 1.7) + 0.1 * ((x * 7 + y * 13) % 5) / 5.0);
  const std::string tex = (dir / "scan.png").string();
  ASSERT_TRUE(write_image(scan, tex).ok());
  std::string log;
  ASSERT_EQ(cli(quote(in) + " -o " + quote((dir / "s%d.png").string()) + " --pigment " + quote(tex), &log), 0)
      << log;
  const Clip src = read_all(in), got = read_all((dir / "s%d.png").string());
  auto read = read_image(tex);
  ASSERT_TRUE(read.ok());
  auto periodic = periodic_texture(*read);
  ASSERT_TRUE(periodic.ok()) << periodic.error().to_string();
  WatercolorOptions o;
  o.pigment_texture = *periodic;
  const std::vector<Image> want = library(src.frames, o), plain = library(src.frames, {});
  ASSERT_EQ(got.frames.size(), 6u);
  for (std::size_t t = 0; t < 6; ++t) {
    EXPECT_EQ(differing(got.frames[t], want[t]), 0) << t;
    EXPECT_GT(differing(got.frames[t], plain[t]), kW * kH) << t;
  }
}

// --simplify: the thin line is gone and the background is flatter than
// without (the same pigment over the abstracted frames, Fig. 6.4).
TEST(WatercolorCli, SimplifyFlattensFirst) {
  const fs::path dir = testing::temp_dir();
  const std::string in = write_clip(dir, 8);
  std::string log;
  const std::string plain = (dir / "p%d.png").string(), simple = (dir / "s%d.png").string();
  ASSERT_EQ(cli(quote(in) + " -o " + quote(plain), &log), 0) << log;
  ASSERT_EQ(cli(quote(in) + " -o " + quote(simple) + " --simplify --frames 3", &log), 0) << log;
  const Clip p = read_all(plain), s = read_all(simple);
  ASSERT_EQ(p.frames.size(), 8u);
  ASSERT_EQ(s.frames.size(), 8u);
  for (std::size_t t = 0; t < 8; ++t) {
    EXPECT_GT(differing(p.frames[t], s.frames[t]), kW * kH) << t;
    // The mean squared step between horizontal neighbours (red) below the line.
    auto roughness = [](const Image& f) {
      double sum = 0;
      long n = 0;
      for (int y = 20; y < kH - 4; ++y)
        for (int x = 4; x < kW - 5; ++x, ++n) sum += std::pow(f.pixel(y, x + 1)[0] - f.pixel(y, x)[0], 2);
      return sum / double(n);
    };
    EXPECT_LT(roughness(s.frames[t]), 0.7 * roughness(p.frames[t])) << t;
    float line = 0, line_plain = 0;
    for (int x = 8; x < kW - 8; ++x) line += s.frames[t].pixel(kLineRow, x)[0], line_plain += p.frames[t].pixel(kLineRow, x)[0];
    EXPECT_LT(line / (kW - 16), 0.7f) << t;
    EXPECT_GT(line_plain / (kW - 16), 0.8f) << t;
  }
}

// The pigment term of an output frame: e = (1 − C'/C)/(1 − C) = d − 1 (red,
// away from the line), at the pixels `shift` to the right of a fixed window.
std::vector<float> density(const Image& out, const Image& in, int shift) {
  std::vector<float> e;
  for (int y = 2; y < kH - 2; ++y) {
    if (y >= kLineRow - 1 && y <= kLineRow + 2) continue;
    for (int x = 8; x < kW - 16; ++x) {
      const float c = in.pixel(y, x + shift)[0];
      e.push_back((1 - out.pixel(y, x + shift)[0] / c) / (1 - c));
    }
  }
  return e;
}

using dcurves::testing::correlation;

// On a clip panning 1 px a frame, without paper grain: shower-door's pigment
// is fixed on the screen (frames 1 and 5 have the same density at the same
// pixel), the thesis' advection moves it with the content (the same density
// 4 px to the right, a different one at the same pixel).
TEST(WatercolorCli, ShowerDoorIsStaticAdvectionFollowsTheMotion) {
  const fs::path dir = testing::temp_dir();
  const std::string in = write_clip(dir, 8);
  std::string log;
  const std::string fixed = (dir / "f%d.png").string(), moving = (dir / "m%d.png").string();
  ASSERT_EQ(cli(quote(in) + " -o " + quote(fixed) + " --paper-strength 0 --advection shower-door", &log), 0) << log;
  ASSERT_EQ(cli(quote(in) + " -o " + quote(moving) + " --paper-strength 0", &log), 0) << log;
  const Clip src = read_all(in), f = read_all(fixed), m = read_all(moving);
  ASSERT_EQ(f.frames.size(), 8u);
  ASSERT_EQ(m.frames.size(), 8u);
  const double f_still = correlation(density(f.frames[1], src.frames[1], 0), density(f.frames[5], src.frames[5], 0));
  const double f_moved = correlation(density(f.frames[1], src.frames[1], 0), density(f.frames[5], src.frames[5], 4));
  const double m_still = correlation(density(m.frames[1], src.frames[1], 0), density(m.frames[5], src.frames[5], 0));
  const double m_moved = correlation(density(m.frames[1], src.frames[1], 0), density(m.frames[5], src.frames[5], 4));
  EXPECT_GT(f_still, 0.95);
  EXPECT_LT(f_moved, 0.5);
  EXPECT_GT(m_moved, 0.8);
  EXPECT_LT(m_still, 0.5);
}

// An animation: frame k at t0 + k/fps from the first keyframe to the last
// (sunrise.svg: 0 to 3 s), of the -w size; the motion is the curves' exact
// motion (the library's MotionRenderer), --optical-flow the frames' flow.
TEST(WatercolorCli, AnimationFramesAndExactMotion) {
  const fs::path dir = testing::temp_dir();
  const std::string out = (dir / "a%03d.png").string();
  std::string log;
  ASSERT_EQ(cli(quote(sunrise()) + " -o " + quote(out) + " -w 48 --fps 3", &log), 0) << log;
  const Clip got = read_all(out);
  ASSERT_EQ(got.frames.size(), 10u);  // floor(3 s · 3) + 1
  EXPECT_EQ(got.info.width, 48);
  EXPECT_EQ(got.info.height, 30);
  EXPECT_FALSE(fs::exists(dir / "a010.png"));

  auto anim = read_animation_file(sunrise());
  ASSERT_TRUE(anim.ok()) << anim.error().to_string();
  RenderOptions ro;
  ro.width = 48;
  std::vector<Document> docs;
  std::vector<Image> frames;
  Renderer r;
  for (int k = 0; k < 10; ++k) {
    docs.push_back(frame_at(*anim, k / 3.0));
    auto img = r.render(docs.back(), ro);
    ASSERT_TRUE(img.ok()) << img.error().to_string();
    frames.push_back(*img);
  }
  auto wc = WatercolorVideo::create(48, 30);
  ASSERT_TRUE(wc.ok());
  std::vector<WatercolorFrame> want;
  MotionRenderer to_prev, to_next;  // warm-started, one per direction, as the command
  for (int k = 0; k < 10; ++k) {
    MotionField back, fwd;
    if (k > 0) {
      auto b = to_prev.render(docs[k], docs[k - 1], ro);
      ASSERT_TRUE(b.ok()) << b.error().to_string();
      back = *b;
    }
    if (k < 9) {
      auto f = to_next.render(docs[k], docs[k + 1], ro);
      ASSERT_TRUE(f.ok()) << f.error().to_string();
      fwd = *f;
    }
    ASSERT_TRUE(wc->push(frames[k], back, fwd, &want).ok());
  }
  ASSERT_TRUE(wc->finish(&want).ok());
  ASSERT_EQ(want.size(), 10u);
  for (std::size_t t = 0; t < 10; ++t) EXPECT_EQ(differing(got.frames[t], want[t].image), 0) << t;

  // The frames' optical flow instead: another output.
  const std::string flow = (dir / "o%03d.png").string();
  ASSERT_EQ(cli(quote(sunrise()) + " -o " + quote(flow) + " -w 48 --fps 3 --optical-flow", &log), 0) << log;
  const Clip by_flow = read_all(flow);
  ASSERT_EQ(by_flow.frames.size(), 10u);
  long differ = 0;
  for (std::size_t t = 0; t < 10; ++t) differ += differing(by_flow.frames[t], got.frames[t]);
  EXPECT_GT(differ, 48 * 30);
}

// An animation's default rate is 24 frames a second (as animate), to a
// video; --max-frames cuts it; -H sets the height.
TEST(WatercolorCli, AnimationDefaultRateToVideo) {
  const fs::path dir = testing::temp_dir();
  const std::string out = (dir / "a.avi").string(), cut = (dir / "b%d.png").string();
  std::string log;
  ASSERT_EQ(cli(quote(sunrise()) + " -o " + quote(out) + " -w 32 --simplify --frames 3", &log), 0) << log;
  const Clip got = read_all(out);
  EXPECT_EQ(got.frames.size(), 73u);  // floor(3 s · 24) + 1
  EXPECT_NEAR(got.info.fps, 24, 1e-3);
  EXPECT_EQ(got.info.width, 32);
  EXPECT_EQ(got.info.height, 20);
  ASSERT_EQ(cli(quote(sunrise()) + " -o " + quote(cut) + " -H 10 --max-frames 5", &log), 0) << log;
  const Clip c = read_all(cut);
  EXPECT_EQ(c.frames.size(), 5u);
  EXPECT_EQ(c.info.width, 16);
  EXPECT_EQ(c.info.height, 10);
}

TEST(WatercolorCli, VerbosePrintsFramesAndTimes) {
  const fs::path dir = testing::temp_dir();
  const std::string in = write_clip(dir, 4);
  std::string log;
  ASSERT_EQ(cli(quote(in) + " -o " + quote((dir / "o%d.png").string()) + " -v --tau 2,3", &log), 0) << log;
  EXPECT_TRUE(has(log, "watercolor: 4 frames, 64x48 px, 25 fps; periods 2,3, bidirectional advection, dis flow"))
      << log;
  EXPECT_TRUE(has(log, "ms per frame")) << log;
  EXPECT_TRUE(has(log, "advection ")) << log;
  ASSERT_EQ(cli(quote(sunrise()) + " -o " + quote((dir / "a%d.png").string()) + " -v -w 16 --fps 1", &log), 0)
      << log;
  EXPECT_TRUE(has(log, "watercolor: 4 frames, 16x10 px, 1 fps")) << log;
  EXPECT_TRUE(has(log, "exact motion")) << log;
  EXPECT_TRUE(has(log, "motion ")) << log;
}

// --- bad input: a one-line message naming the problem, status 1 (2 for
// option values), and nothing at the output (no temporary either).

void expect_refused(const std::string& args, const fs::path& out_dir, int status, const std::string& what) {
  std::string log;
  EXPECT_EQ(cli(args, &log), status) << args << "\n" << log;
  EXPECT_TRUE(has(log, what)) << args << "\n" << log;
  if (status == 1) {
    EXPECT_TRUE(log.starts_with("dcurves watercolor: ")) << log;
    EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 1) << log;
  }
  EXPECT_EQ(listing(out_dir), std::vector<std::string>{}) << args;
}

TEST(WatercolorCli, PeriodBelowTwoIsRefused) {
  const fs::path dir = testing::temp_dir();
  const std::string in = write_clip(dir, 3);
  fs::create_directories(dir / "out");
  const fs::path o = dir / "out";
  const std::string to = " -o " + quote((o / "%03d.png").string());
  expect_refused(quote(in) + to + " --tau 1", o, 2, "--tau: Value 1 is below 2: a regeneration period is at least 2 frames");
  expect_refused(quote(in) + to + " --tau 15,0", o, 2, "--tau: Value 0 is below 2");
  expect_refused(quote(in) + to + " --tau 2,3,4,5,6", o, 2, "--tau: give 1 to 4 periods");
  expect_refused(quote(in) + to + " --tau 15,x", o, 2, "--tau: 'x' is not an integer");
}

TEST(WatercolorCli, TextureThatIsNotAnImageIsRefused) {
  const fs::path dir = testing::temp_dir();
  const std::string in = write_clip(dir, 3);
  fs::create_directories(dir / "out");
  const fs::path o = dir / "out";
  const std::string to = " -o " + quote((o / "%03d.png").string());
  testing::write_text(dir / "notes.png", "not an image\n");
  const std::string notes = (dir / "notes.png").string();
  expect_refused(quote(in) + to + " --pigment " + quote(notes), o, 1, notes + ": error: --pigment: not a readable image");
  expect_refused(quote(in) + to + " --paper " + quote(notes), o, 1, notes + ": error: --paper: not a readable image");
  expect_refused(quote(in) + to + " --pigment " + quote((dir / "none.png").string()), o, 1, "none.png");
  // An image, but constant: no texture in it.
  Image flat{8, 8, std::vector<float>(8 * 8 * 3, 0.5f)};
  ASSERT_TRUE(write_image(flat, (dir / "flat.png").string()).ok());
  expect_refused(quote(in) + to + " --paper " + quote((dir / "flat.png").string()), o, 1, "--paper: ");
}

TEST(WatercolorCli, BadOptionsAreRefused) {
  const fs::path dir = testing::temp_dir();
  const std::string in = write_clip(dir, 3);
  fs::create_directories(dir / "out");
  const fs::path o = dir / "out";
  const std::string to = " -o " + quote((o / "%03d.png").string());
  expect_refused(quote(in) + to + " --advection smear", o, 2, "--advection");
  expect_refused(quote(in) + to + " --flow lucas", o, 2, "--flow");
  expect_refused(quote(in) + to + " --pigment-strength 11", o, 2, "--pigment-strength: Value 11 not in range 0 to 10");
  expect_refused(quote(in) + to + " --paper-strength -1", o, 2, "--paper-strength");
  expect_refused(quote(in) + to + " --scale 0", o, 2, "--scale: Value 0 not in range");
  expect_refused(quote(in) + to + " --size 7", o, 2, "--size requires --simplify");
  expect_refused(quote(in) + to + " --simplify --size 4", o, 2, "--size: Value 4 is not odd");
  expect_refused(quote(in) + to + " --fps 0", o, 2, "--fps");
  expect_refused(quote(in) + to + " -w 10 -H 10", o, 2, "excludes");
  expect_refused(quote(in) + to + " -w 32", o, 1, "--width is for an animation input");
  expect_refused(quote(in) + to + " --optical-flow", o, 1, "--optical-flow is for an animation input");
  expect_refused(quote(in) + " -o " + quote((o / "x.gif").string()), o, 1, "expected a .mp4 or .avi video");
  expect_refused(quote(in) + " -o " + quote((dir / "missing" / "x.avi").string()), o, 1,
                 "the output folder " + (dir / "missing").string() + " does not exist");
  expect_refused(quote(in) + " -o -", o, 1, "standard input and output");
  expect_refused(quote((dir / "nothing.mp4").string()) + to, o, 1, "no such video file");
  testing::write_text(dir / "bad.svg", "<svg");
  expect_refused(quote((dir / "bad.svg").string()) + to, o, 1, "bad.svg");
}

// An unreadable frame found after the writer was opened and frames were
// written: what it wrote is removed, for a pattern and for a video.
TEST(WatercolorCli, NothingIsLeftWhenALaterFrameFails) {
  const fs::path dir = testing::temp_dir();
  const std::string in = write_clip(dir, 8);
  testing::write_text(dir / "in" / "006.png", "truncated\n");
  fs::create_directories(dir / "out");
  const fs::path o = dir / "out";
  // --tau 2: frames are written before frame 6 is read.
  expect_refused(quote(in) + " --tau 2 -o " + quote((o / "%03d.png").string()), o, 1, "006.png");
  expect_refused(quote(in) + " --tau 2 -o " + quote((o / "x.avi").string()), o, 1, "006.png");
  // Another size at frame 5.
  ASSERT_TRUE(write_image(clip_frame(5, 32, 24), (dir / "in" / "005.png").string()).ok());
  expect_refused(quote(in) + " --tau 2 -o " + quote((o / "x.mp4").string()), o, 1, "frame 5 is 32x24, the first 64x48");
}

// Ctrl-C (SIGINT) once frames wait in the output pattern's hidden folder:
// the command dies of the signal and leaves nothing beside its input.
TEST(WatercolorCli, InterruptLeavesNothing) {
  const fs::path dir = testing::temp_dir();
  const std::string in = write_clip(dir, 150);
  fs::create_directories(dir / "out");
  const std::string cli_bin = testing::cli_path().string(), out = (dir / "out" / "%03d.png").string();
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    // As from a terminal: a test run started in the background of a
    // non-interactive shell inherits SIGINT ignored, which the command keeps
    // (nohup's contract, core/file.cpp).
    ::signal(SIGINT, SIG_DFL);
    ::execl(cli_bin.c_str(), cli_bin.c_str(), "watercolor", in.c_str(), "-o", out.c_str(), "--tau", "2", "-q",
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Wait until a frame sits in the hidden folder, then interrupt.
  bool seen = false;
  for (int i = 0; i < 20000 && !seen; ++i) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir / "out", ec))
      if (fs::is_directory(e.path(), ec) && !fs::is_empty(e.path(), ec)) seen = true;
    if (!seen) ::usleep(1000);
  }
  ::kill(pid, SIGINT);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(seen) << "no frame was seen in the hidden folder";
  ASSERT_TRUE(WIFSIGNALED(status)) << "it finished first (exit " << WEXITSTATUS(status) << ")";
  EXPECT_EQ(WTERMSIG(status), SIGINT);
  EXPECT_TRUE(listing(dir / "out").empty()) << listing(dir / "out").front();
}

TEST(WatercolorCli, OutputThatIsAnInputIsRefused) {
  const fs::path dir = testing::temp_dir();
  const std::string in = write_clip(dir, 3);
  const auto before = listing(dir / "in");
  std::string log;
  EXPECT_EQ(cli(quote(in) + " -o " + quote((dir / "in" / "." / "%03d.png").string()), &log), 1) << log;
  EXPECT_TRUE(has(log, "the output is the input file")) << log;
  EXPECT_EQ(listing(dir / "in"), before);
  // A texture among the output's names.
  const std::string tex = (dir / "t1.png").string();
  ASSERT_TRUE(write_image(clip_frame(0), tex).ok());
  EXPECT_EQ(cli(quote(in) + " --pigment " + quote(tex) + " -o " + quote((dir / "t%d.png").string()), &log), 1) << log;
  EXPECT_TRUE(has(log, "the output is the input file")) << log;
  EXPECT_TRUE(fs::exists(tex));
  EXPECT_FALSE(fs::exists(dir / "t0.png"));
}

}  // namespace
}  // namespace dcurves
