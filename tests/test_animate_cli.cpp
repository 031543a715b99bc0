// SPDX-License-Identifier: GPL-3.0-or-later
// `dcurves keyframe` and `dcurves animate`: assembling keyframe files (and
// their errors, naming the files), numbered frames, video through OpenCV,
// option checks that create nothing.
#include <dcurves/format/animation.h>
#include <dcurves/format/svg.h>

#include "test_raster_util.h"
#include "testing.h"

#include <gtest/gtest.h>
#include <opencv2/videoio.hpp>

#include <OpenImageIO/imageio.h>

namespace dcurves {
namespace {

namespace fs = std::filesystem;
using testing::quote;

Document drawing(double dx, double w = 96, double h = 64) {
  Document d;
  d.canvas = {w, h};
  d.curves = {rtest::circle({30 + dx, 32}, 16, {0.1, 0.2, 0.4}, {1, 0.8, 0.3}, 2),
              rtest::line({10 + dx, 55}, {50 + dx, 50}, {0.9, 0.2, 0.1}, {0.1, 0.6, 0.3})};
  d.curves[0].id = "disc";
  d.curves[1].id = "stroke";
  return d;
}

std::string write(const fs::path& dir, const std::string& name, const Document& d) {
  const std::string p = (dir / name).string();
  EXPECT_TRUE(write_svg_file(d, p).ok());
  return p;
}

int cli(const std::string& args, std::string* out) {
  return testing::run_command(quote(testing::cli_path().string()) + " " + args, out);
}

// A 1-second animation A -> B written by `keyframe`.
std::string make_animation(const fs::path& dir) {
  const std::string a = write(dir, "A.svg", drawing(0)), b = write(dir, "B.svg", drawing(12));
  const std::string out = (dir / "anim.svg").string();
  std::string log;
  EXPECT_EQ(cli("keyframe " + quote(a) + " " + quote(b) + " -o " + quote(out), &log), 0) << log;
  return out;
}

TEST(KeyframeCli, AssemblesFilesAtTheGivenTimes) {
  const fs::path dir = testing::temp_dir();
  const std::string a = write(dir, "A.svg", drawing(0)), b = write(dir, "B.svg", drawing(12)),
                    c = write(dir, "C.svg", drawing(4));
  const std::string out = (dir / "anim.svg").string();
  std::string log;
  ASSERT_EQ(cli("keyframe " + quote(a) + " " + quote(b) + " " + quote(c) + " -o " + quote(out) +
                    " --times 0.5,1,3 --easing 'cubic-bezier(0.42 0 0.58 1)'",
                &log),
            0)
      << log;
  auto an = read_animation_file(out);
  ASSERT_TRUE(an.ok()) << an.error().to_string();
  ASSERT_EQ(an->keyframes.size(), 3u);
  EXPECT_EQ(an->keyframes[0].time, 0.5);
  EXPECT_EQ(an->keyframes[2].time, 3);
  EXPECT_EQ(an->keyframes[1].easing, (Easing{Easing::CubicBezier, 0.42, 0, 0.58, 1}));
  EXPECT_EQ(an->keyframes[1].curves, read_svg_file(b)->curves);
}

TEST(KeyframeCli, UnmatchedIdsNameTheFilesAndTheIds) {
  const fs::path dir = testing::temp_dir();
  Document other = drawing(5);
  other.curves[1].id = "extra";
  const std::string a = write(dir, "A.svg", drawing(0)), b = write(dir, "B.svg", other);
  const std::string out = (dir / "anim.svg").string();
  std::string log;
  EXPECT_EQ(cli("keyframe " + quote(a) + " " + quote(b) + " -o " + quote(out), &log), 1);
  EXPECT_NE(log.find("curve ids differ between keyframes"), std::string::npos) << log;
  EXPECT_NE(log.find(b + " lacks 'stroke' of " + a), std::string::npos) << log;
  EXPECT_NE(log.find(b + " has 'extra', unknown in " + a), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(out));
  // --fade accepts them: the curves fade in and out.
  EXPECT_EQ(cli("keyframe --fade " + quote(a) + " " + quote(b) + " -o " + quote(out), &log), 0) << log;
  EXPECT_EQ(frame_at(read_animation_file(out).value(), 0.5).curves.size(), 3u);
}

TEST(KeyframeCli, UnorderedOrMiscountedTimesFail) {
  const fs::path dir = testing::temp_dir();
  const std::string a = write(dir, "A.svg", drawing(0)), b = write(dir, "B.svg", drawing(12));
  const std::string files = quote(a) + " " + quote(b) + " -o " + quote((dir / "anim.svg").string());
  std::string log;
  EXPECT_EQ(cli("keyframe " + files + " --times 1,0.5", &log), 1);
  EXPECT_NE(log.find("--times: times must increase (0.5 after 1)"), std::string::npos) << log;
  EXPECT_EQ(cli("keyframe " + files + " --times 0,1,2", &log), 1);
  EXPECT_NE(log.find("--times gives 3 times for 2 inputs"), std::string::npos) << log;
  EXPECT_EQ(cli("keyframe " + files + " --times 0,x", &log), 1);
  EXPECT_NE(log.find("'x' is not a number"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(dir / "anim.svg"));
}

TEST(KeyframeCli, MismatchedCanvasesNameBothFiles) {
  const fs::path dir = testing::temp_dir();
  const std::string a = write(dir, "A.svg", drawing(0)), b = write(dir, "B.svg", drawing(0, 100, 64));
  std::string log;
  EXPECT_EQ(cli("keyframe " + quote(a) + " " + quote(b) + " -o " + quote((dir / "anim.svg").string()), &log), 1);
  EXPECT_NE(log.find(b + ": error: canvas 100x64 differs from " + a + "'s 96x64"), std::string::npos) << log;
}

int image_width(const std::string& path, int* height) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) return 0;
  *height = in->spec().height;
  return in->spec().width;
}

TEST(AnimateCli, WritesOneImagePerFrameNumberedFromZero) {
  const fs::path dir = testing::temp_dir();
  const std::string anim = make_animation(dir);
  fs::create_directory(dir / "frames");
  std::string log;
  ASSERT_EQ(cli("animate " + quote(anim) + " -o " + quote((dir / "frames" / "f%03d.png").string()) +
                    " --fps 4 --width 48 -v",
                &log),
            0)
      << log;
  for (int k = 0; k < 5; ++k) {  // t = 0, 0.25, ..., 1
    char name[32];
    std::snprintf(name, sizeof name, "f%03d.png", k);
    int h = 0;
    EXPECT_EQ(image_width((dir / "frames" / name).string(), &h), 48) << name;
    EXPECT_EQ(h, 32) << name;
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(dir / "frames"), fs::directory_iterator()), 5);
  EXPECT_NE(log.find("animate: 5 frames, 48x32 px, 4 fps, warm start:"), std::string::npos) << log;
  EXPECT_NE(log.find(" cycles ("), std::string::npos) << log;
  ASSERT_EQ(cli("animate " + quote(anim) + " -o " + quote((dir / "frames" / "f%03d.png").string()) +
                    " --fps 4 --width 48 -v --cold",
                &log),
            0);
  EXPECT_NE(log.find("cold start:"), std::string::npos) << log;
}

TEST(AnimateCli, BadOptionsCreateNothing) {
  const fs::path dir = testing::temp_dir();
  const std::string anim = make_animation(dir);
  fs::create_directory(dir / "frames");
  const std::string frames = quote((dir / "frames" / "%04d.png").string());
  std::string log;
  EXPECT_EQ(cli("animate " + quote(anim) + " -o " + frames + " --fps 0", &log), 2) << log;
  EXPECT_EQ(cli("animate " + quote(anim) + " -o " + frames + " --width 0", &log), 2) << log;
  EXPECT_EQ(cli("animate " + quote(anim) + " -o " + quote((dir / "frames" / "%d-%d.png").string()), &log), 1);
  EXPECT_NE(log.find("exactly one %d"), std::string::npos) << log;
  EXPECT_EQ(cli("animate " + quote(anim) + " -o " + quote((dir / "frames" / "%s.png").string()), &log), 1);
  EXPECT_EQ(cli("animate " + quote(anim) + " -o " + quote((dir / "frames" / "out.gif").string()), &log), 1);
  EXPECT_NE(log.find("expected a frame pattern"), std::string::npos) << log;
  EXPECT_EQ(cli("animate " + quote(anim) + " -o " + quote((dir / "nowhere" / "%04d.png").string()), &log), 1);
  EXPECT_NE(log.find("does not exist"), std::string::npos) << log;
  EXPECT_EQ(cli("animate " + quote((dir / "missing.svg").string()) + " -o " + frames, &log), 1);
  EXPECT_TRUE(fs::is_empty(dir / "frames"));
  EXPECT_FALSE(fs::exists(dir / "nowhere"));
}

TEST(AnimateCli, WritesAnAviVideo) {
  const fs::path dir = testing::temp_dir();
  const std::string anim = make_animation(dir);
  const std::string out = (dir / "anim.avi").string();
  std::string log;
  ASSERT_EQ(cli("animate " + quote(anim) + " -o " + quote(out) + " --fps 4", &log), 0) << log;
  cv::VideoCapture cap(out);
  ASSERT_TRUE(cap.isOpened());
  EXPECT_EQ(cap.get(cv::CAP_PROP_FRAME_WIDTH), 96);
  EXPECT_EQ(cap.get(cv::CAP_PROP_FRAME_HEIGHT), 64);
  int n = 0;
  cv::Mat frame;
  while (cap.read(frame)) ++n;
  EXPECT_EQ(n, 5);
  // Only the video is left (the temporary file was renamed).
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 4);  // A, B, anim.svg, .avi
}

}  // namespace
}  // namespace dcurves
