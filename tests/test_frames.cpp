// SPDX-License-Identifier: GPL-3.0-or-later
// Frame sequences (image/frames.h): videos read against OpenCV's own
// VideoCapture, videos and numbered images written and read back, the
// errors of patterns with gaps and odd frames, nothing half-written.
#include <dcurves/core/file.h>
#include <dcurves/image/frames.h>
#include <dcurves/image/image_io.h>

#include "testing.h"

#include <gtest/gtest.h>
#include <opencv2/videoio.hpp>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <iterator>
#include <cmath>
#include <filesystem>

namespace dcurves {
namespace {

namespace fs = std::filesystem;

// A smooth test frame (JPEG keeps it close), different for each k.
Image frame(int w, int h, int k) {
  Image img{w, h, std::vector<float>(std::size_t(w) * h * 3)};
  for (int i = 0; i < h; ++i)
    for (int j = 0; j < w; ++j) {
      float* p = img.pixel(i, j);
      p[0] = float(j) / (w - 1);
      p[1] = float(i) / (h - 1);
      p[2] = 0.2f + 0.1f * float(k % 7);
    }
  return img;
}

std::uint8_t u8(float v) { return std::uint8_t(std::lround(std::clamp(v, 0.f, 1.f) * 255)); }

// Every file name in `dir` (hidden ones too).
std::vector<std::string> files(const fs::path& dir) {
  std::vector<std::string> v;
  for (const auto& e : fs::directory_iterator(dir)) v.push_back(e.path().filename().string());
  std::sort(v.begin(), v.end());
  return v;
}

void write_png(const Image& img, const fs::path& p) { ASSERT_TRUE(write_image(img, p.string()).ok()); }

TEST(FramePattern, ParsesAndNames) {
  auto p = FramePattern::parse("out/f%04d.png");
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p->name(7), "out/f0007.png");
  EXPECT_EQ(p->name(12345), "out/f12345.png");
  auto q = FramePattern::parse("100%%-%3d.tif");
  ASSERT_TRUE(q.ok());
  EXPECT_EQ(q->name(5), "100%-  5.tif");
  EXPECT_EQ(FramePattern::parse("%d.png")->name(42), "42.png");
  EXPECT_TRUE(is_frame_pattern("a/%d.png"));
  EXPECT_TRUE(is_frame_pattern("a/%x.png"));
  EXPECT_FALSE(is_frame_pattern("100%%.avi"));
  EXPECT_FALSE(is_frame_pattern("movie.avi"));
}

TEST(FramePattern, ParseErrorsNameThePattern) {
  for (const char* s : {"f%d%d.png", "f%x.png", "frames.png", "f%5s.png", "f%"}) {
    auto p = FramePattern::parse(s);
    ASSERT_FALSE(p.ok()) << s;
    EXPECT_EQ(p.error().code, ErrorCode::Argument) << s;
    EXPECT_NE(p.error().to_string().find(s), std::string::npos) << p.error().to_string();
  }
  EXPECT_NE(FramePattern::parse("f%d%d.png").error().message.find("two frame numbers"), std::string::npos);
  EXPECT_NE(FramePattern::parse("f%x.png").error().message.find("'%x'"), std::string::npos);
  EXPECT_NE(FramePattern::parse("frames.png").error().message.find("no frame number"), std::string::npos);
}

TEST(FrameReader, ReadsVtestAviAsOpenCvDoes) {
  const fs::path dir = testing::opencv_data_dir();
  if (dir.empty()) GTEST_SKIP() << "opencv data not found (scripts/setup fetches it)";
  const std::string path = (dir / "vtest.avi").string();
  cv::VideoCapture cap(path);
  ASSERT_TRUE(cap.isOpened());
  auto r = FrameReader::open(path);
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  EXPECT_EQ(r->info().width, 768);
  EXPECT_EQ(r->info().height, 576);
  EXPECT_EQ(r->info().frames, long(cap.get(cv::CAP_PROP_FRAME_COUNT)));
  EXPECT_GT(r->info().frames, 0);
  EXPECT_DOUBLE_EQ(r->info().fps, cap.get(cv::CAP_PROP_FPS));
  Image img;
  cv::Mat m;
  long n = 0;
  while (true) {
    auto got = r->read(&img);
    ASSERT_TRUE(got.ok()) << got.error().to_string();
    const bool more = cap.read(m);
    ASSERT_EQ(*got, more) << "frame " << n;
    if (!more) break;
    ++n;
    if (n != 1 && n != 100) continue;  // the pixels of two frames, exactly
    ASSERT_EQ(img.width, m.cols);
    ASSERT_EQ(img.height, m.rows);
    long differ = 0;
    for (int i = 0; i < m.rows; ++i)
      for (int j = 0; j < m.cols; ++j)
        for (int c = 0; c < 3; ++c) differ += u8(img.pixel(i, j)[c]) != m.at<cv::Vec3b>(i, j)[2 - c];
    EXPECT_EQ(differ, 0) << "frame " << n - 1;
  }
  EXPECT_EQ(r->index(), n);
  EXPECT_EQ(n, r->info().frames);
  auto again = r->read(&img);  // the end stays the end
  ASSERT_TRUE(again.ok());
  EXPECT_FALSE(*again);
}

TEST(FrameReader, OpensTheOtherSampleVideos) {
  const fs::path dir = testing::opencv_data_dir();
  if (dir.empty()) GTEST_SKIP() << "opencv data not found (scripts/setup fetches it)";
  for (const char* name : {"tree.avi", "Megamind.avi"}) {
    const std::string path = (dir / name).string();
    cv::VideoCapture cap(path);
    auto r = FrameReader::open(path);
    ASSERT_TRUE(r.ok()) << r.error().to_string();
    EXPECT_EQ(r->info().width, int(cap.get(cv::CAP_PROP_FRAME_WIDTH))) << name;
    EXPECT_EQ(r->info().height, int(cap.get(cv::CAP_PROP_FRAME_HEIGHT))) << name;
    Image img;
    auto got = r->read(&img);
    ASSERT_TRUE(got.ok() && *got) << name;
    EXPECT_EQ(img.width, r->info().width);
  }
}

TEST(FrameReader, MaxFramesIsALimit) {
  const fs::path dir = testing::temp_dir();
  for (int k = 0; k < 4; ++k) write_png(frame(4, 4, k), dir / ("f" + std::to_string(k) + ".png"));
  FrameReadOptions o;
  o.max_frames = 3;
  auto r = FrameReader::open((dir / "f%d.png").string(), o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Limit);
  o.max_frames = 4;
  EXPECT_TRUE(FrameReader::open((dir / "f%d.png").string(), o).ok());
  o.fps = 0;
  EXPECT_EQ(FrameReader::open((dir / "f%d.png").string(), o).error().code, ErrorCode::Argument);
}

TEST(FrameWriter, AviReadsBackWithinJpegTolerance) {
  const fs::path dir = testing::temp_dir();
  const std::string path = (dir / "clip.avi").string();
  auto w = FrameWriter::open(path, 12, 64, 48);
  ASSERT_TRUE(w.ok()) << w.error().to_string();
  for (int k = 0; k < 6; ++k) ASSERT_TRUE(w->write(frame(64, 48, k)).ok());
  EXPECT_EQ(w->frames(), 6);
  ASSERT_TRUE(w->close().ok());
  auto r = FrameReader::open(path);
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  EXPECT_EQ(r->info().width, 64);
  EXPECT_EQ(r->info().height, 48);
  EXPECT_NEAR(r->info().fps, 12, 1e-6);
  Image img;
  int k = 0;
  for (; *r->read(&img); ++k) {
    const Image want = frame(64, 48, k);
    double sum = 0, worst = 0;
    for (std::size_t i = 0; i < img.rgb.size(); ++i) {
      const double d = std::abs(img.rgb[i] - want.rgb[i]);
      sum += d;
      worst = std::max(worst, d);
    }
    EXPECT_LT(sum / img.rgb.size(), 0.02) << "frame " << k;
    EXPECT_LT(worst, 0.15) << "frame " << k;
  }
  EXPECT_EQ(k, 6);
}

TEST(FrameWriter, PngPatternReadsBackExactly) {
  const fs::path dir = testing::temp_dir();
  const std::string pattern = (dir / "f%03d.png").string();
  auto w = FrameWriter::open(pattern, 30, 20, 10);
  ASSERT_TRUE(w.ok()) << w.error().to_string();
  for (int k = 0; k < 4; ++k) ASSERT_TRUE(w->write(frame(20, 10, k)).ok());
  ASSERT_TRUE(w->close().ok());
  EXPECT_EQ(files(dir), (std::vector<std::string>{"f000.png", "f001.png", "f002.png", "f003.png"}));
  FrameReadOptions ro;
  ro.fps = 30;
  auto r = FrameReader::open(pattern, ro);
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  EXPECT_EQ(r->info().width, 20);
  EXPECT_EQ(r->info().height, 10);
  EXPECT_EQ(r->info().frames, 4);
  EXPECT_EQ(r->info().fps, 30);
  Image img;
  int k = 0;
  for (; *r->read(&img); ++k) {
    const Image want = frame(20, 10, k);
    for (std::size_t i = 0; i < img.rgb.size(); ++i) ASSERT_EQ(u8(img.rgb[i]), u8(want.rgb[i])) << k << " " << i;
  }
  EXPECT_EQ(k, 4);
  EXPECT_EQ(r->index(), 4);
}

// A kill (SIGINT) while a pattern is being written removes its hidden
// folder with every frame in it: nothing of the sequence is left.
TEST(FrameWriter, SigintRemovesThePatternsTemporaryFolder) {
  const fs::path dir = testing::temp_dir();
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    // As from a terminal: a run started in the background of a
    // non-interactive shell inherits SIGINT ignored, which the handlers
    // keep (nohup's contract, core/file.cpp).
    ::signal(SIGINT, SIG_DFL);
    install_temp_cleanup_handlers();
    auto w = FrameWriter::open((dir / "f%03d.png").string(), 30, 20, 10);
    if (!w) ::_exit(3);
    for (int k = 0; k < 5; ++k)
      if (!w->write(frame(20, 10, k))) ::_exit(4);
    std::error_code ec;
    long hidden = 0;
    for (const auto& e : fs::directory_iterator(dir, ec)) hidden += std::distance(fs::directory_iterator(e.path(), ec), {});
    if (hidden != 5) ::_exit(5);  // the five frames wait in the hidden folder
    ::raise(SIGINT);
    ::_exit(6);  // not reached: the handler re-raises with the default action
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "exit " << WEXITSTATUS(status);
  EXPECT_EQ(WTERMSIG(status), SIGINT);
  EXPECT_TRUE(files(dir).empty()) << files(dir).front();
}

TEST(FrameReader, PatternStartsAtOne) {
  const fs::path dir = testing::temp_dir();
  for (int k = 1; k <= 3; ++k) write_png(frame(8, 8, k), dir / ("img" + std::to_string(k) + ".png"));
  auto r = FrameReader::open((dir / "img%d.png").string());
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  EXPECT_EQ(r->info().frames, 3);
  Image img;
  ASSERT_TRUE(*r->read(&img));
  EXPECT_EQ(u8(img.pixel(0, 0)[2]), u8(frame(8, 8, 1).pixel(0, 0)[2]));  // frame 1 comes first
  int n = 1;
  while (*r->read(&img)) ++n;
  EXPECT_EQ(n, 3);
}

TEST(FrameReader, PatternWithoutFramesAmongTheFirstFive) {
  const fs::path dir = testing::temp_dir();
  write_png(frame(8, 8, 0), dir / "img0009.png");
  auto r = FrameReader::open((dir / "img%04d.png").string());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Io);
  EXPECT_NE(r.error().message.find("no frames"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("img0009.png"), std::string::npos) << r.error().message;
}

TEST(FrameReader, PatternWithAGapNamesBothFiles) {
  const fs::path dir = testing::temp_dir();
  for (int k : {0, 1, 2, 5}) write_png(frame(8, 8, k), dir / ("f" + std::to_string(k) + ".png"));
  write_png(frame(8, 8, 0), dir / "f07.png");  // not a name of %d: ignored
  auto r = FrameReader::open((dir / "f%d.png").string());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Io);
  const std::string m = r.error().message;
  EXPECT_NE(m.find((dir / "f3.png").string()), std::string::npos) << m;
  EXPECT_NE(m.find((dir / "f5.png").string()), std::string::npos) << m;
}

TEST(FrameReader, PatternFramesOfAnotherSize) {
  const fs::path dir = testing::temp_dir();
  write_png(frame(16, 8, 0), dir / "f0.png");
  write_png(frame(16, 8, 1), dir / "f1.png");
  write_png(frame(12, 8, 2), dir / "f2.png");
  auto r = FrameReader::open((dir / "f%d.png").string());
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  Image img;
  ASSERT_TRUE(*r->read(&img));
  ASSERT_TRUE(*r->read(&img));
  auto bad = r->read(&img);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().code, ErrorCode::Invalid);
  EXPECT_EQ(bad.error().message, "frame 2 is 12x8, the first 16x8");
  EXPECT_EQ(bad.error().file, (dir / "f2.png").string());
  EXPECT_FALSE(r->read(&img).ok());  // the error stays
  EXPECT_EQ(r->index(), 2);
}

TEST(FrameReader, EmptyAndGarbageVideosAreClearErrors) {
  const fs::path dir = testing::temp_dir();
  testing::write_text(dir / "empty.avi", "");
  testing::write_text(dir / "garbage.mp4", std::string(4096, 'x') + "not a video at all");
  auto e = FrameReader::open((dir / "empty.avi").string());
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.error().code, ErrorCode::Io);
  EXPECT_NE(e.error().message.find("no frames"), std::string::npos) << e.error().message;
  auto g = FrameReader::open((dir / "garbage.mp4").string());
  ASSERT_FALSE(g.ok());
  EXPECT_EQ(g.error().code, ErrorCode::Io);
  EXPECT_EQ(g.error().file, (dir / "garbage.mp4").string());
  EXPECT_NE(g.error().message.find("video"), std::string::npos) << g.error().message;
  auto m = FrameReader::open((dir / "missing.avi").string());
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::Io);
  auto p = FrameReader::open((dir / "f%x.png").string());
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.error().code, ErrorCode::Argument);
}

TEST(FrameWriter, UnclosedWriterLeavesNoFile) {
  const fs::path dir = testing::temp_dir();
  {
    auto w = FrameWriter::open((dir / "f%04d.png").string(), 25, 8, 8);
    ASSERT_TRUE(w.ok()) << w.error().to_string();
    for (int k = 0; k < 3; ++k) ASSERT_TRUE(w->write(frame(8, 8, k)).ok());
    auto v = FrameWriter::open((dir / "v.avi").string(), 25, 8, 8);
    ASSERT_TRUE(v.ok()) << v.error().to_string();
    ASSERT_TRUE(v->write(frame(8, 8, 0)).ok());
  }
  EXPECT_TRUE(files(dir).empty()) << files(dir).front();
}

TEST(FrameWriter, CloseRenamesEveryFrame) {
  const fs::path dir = testing::temp_dir();
  auto w = FrameWriter::open((dir / "f%d.jpg").string(), 25, 8, 8);
  ASSERT_TRUE(w.ok()) << w.error().to_string();
  for (int k = 0; k < 12; ++k) ASSERT_TRUE(w->write(frame(8, 8, k)).ok());
  for (const std::string& f : files(dir)) EXPECT_EQ(f[0], '.') << f;  // only the hidden temporary folder
  ASSERT_TRUE(w->close().ok());
  const auto names = files(dir);
  ASSERT_EQ(names.size(), 12u);
  for (int k = 0; k < 12; ++k)
    EXPECT_TRUE(std::count(names.begin(), names.end(), "f" + std::to_string(k) + ".jpg")) << k;
  auto again = w->close();
  ASSERT_FALSE(again.ok());
  EXPECT_EQ(again.error().code, ErrorCode::Argument);
  EXPECT_FALSE(w->write(frame(8, 8, 0)).ok());
}

TEST(FrameWriter, RefusesToOverwrite) {
  const fs::path dir = testing::temp_dir();
  write_png(frame(8, 8, 9), dir / "f1.png");
  FrameWriteOptions no;
  no.overwrite = false;
  {  // A frame name that exists: refused at write().
    auto w = FrameWriter::open((dir / "f%d.png").string(), 25, 8, 8, no);
    ASSERT_TRUE(w.ok()) << w.error().to_string();
    ASSERT_TRUE(w->write(frame(8, 8, 0)).ok());
    auto s = w->write(frame(8, 8, 1));
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.error().code, ErrorCode::Io);
    EXPECT_EQ(s.error().file, (dir / "f1.png").string());
    EXPECT_EQ(w->frames(), 1);
  }
  EXPECT_FALSE(fs::exists(dir / "f0.png"));
  // A frame name that appears after its write(): refused by close(),
  // which then renames nothing.
  auto w0 = FrameWriter::open((dir / "f%d.png").string(), 25, 8, 8, no);
  ASSERT_TRUE(w0.ok());
  ASSERT_TRUE(w0->write(frame(8, 8, 0)).ok());
  write_png(frame(8, 8, 9), dir / "f0.png");
  auto s0 = w0->close();
  ASSERT_FALSE(s0.ok());
  EXPECT_EQ(s0.error().code, ErrorCode::Io);
  EXPECT_EQ(u8(read_image((dir / "f0.png").string())->pixel(0, 0)[2]), u8(frame(8, 8, 9).pixel(0, 0)[2]));
  // The first name: refused at open().
  auto first = FrameWriter::open((dir / "f%d.png").string(), 25, 8, 8, no);
  ASSERT_FALSE(first.ok());
  EXPECT_EQ(first.error().code, ErrorCode::Io);
  // A video that exists.
  testing::write_text(dir / "v.avi", "old");
  auto v = FrameWriter::open((dir / "v.avi").string(), 25, 8, 8, no);
  ASSERT_FALSE(v.ok());
  EXPECT_EQ(v.error().code, ErrorCode::Io);
  EXPECT_EQ(testing::read_text(dir / "v.avi"), "old");
  // A read-only frame (no write bit: refused even for root): refused
  // without force, replaced with it.
  ASSERT_EQ(::chmod((dir / "f1.png").c_str(), 0444), 0);
  {
    auto ro = FrameWriter::open((dir / "f%d.png").string(), 25, 8, 8);
    ASSERT_TRUE(ro.ok()) << ro.error().to_string();
    ASSERT_TRUE(ro->write(frame(8, 8, 0)).ok());
    auto bad = ro->write(frame(8, 8, 1));
    ASSERT_FALSE(bad.ok());
    EXPECT_EQ(bad.error().code, ErrorCode::Io);
    FrameWriteOptions force;
    force.file.force = true;
    auto fw = FrameWriter::open((dir / "f%d.png").string(), 25, 8, 8, force);
    ASSERT_TRUE(fw.ok());
    ASSERT_TRUE(fw->write(frame(8, 8, 0)).ok());
    ASSERT_TRUE(fw->write(frame(8, 8, 1)).ok());
    ASSERT_TRUE(fw->close().ok());
  }
  auto back = read_image((dir / "f1.png").string());
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(u8(back->pixel(0, 0)[2]), u8(frame(8, 8, 1).pixel(0, 0)[2]));
  for (const std::string& f : files(dir)) EXPECT_NE(f[0], '.') << f;  // no temporary left
}

TEST(FrameWriter, ArgumentErrors) {
  const fs::path dir = testing::temp_dir();
  EXPECT_EQ(FrameWriter::open((dir / "f%d%d.png").string(), 25, 8, 8).error().code, ErrorCode::Argument);
  EXPECT_EQ(FrameWriter::open((dir / "f%d.xyz").string(), 25, 8, 8).error().code, ErrorCode::Argument);
  EXPECT_EQ(FrameWriter::open((dir / "%d/f.png").string(), 25, 8, 8).error().code, ErrorCode::Argument);
  EXPECT_EQ(FrameWriter::open((dir / "f%d.png").string(), 0, 8, 8).error().code, ErrorCode::Argument);
  EXPECT_EQ(FrameWriter::open((dir / "f%d.png").string(), 25, 0, 8).error().code, ErrorCode::Argument);
  EXPECT_EQ(FrameWriter::open((dir / "v.mkv").string(), 25, 8, 8).error().code, ErrorCode::Argument);
  EXPECT_EQ(FrameWriter::open((dir / "none" / "f%d.png").string(), 25, 8, 8).error().code, ErrorCode::Io);
  auto w = FrameWriter::open((dir / "f%d.png").string(), 25, 8, 8);
  ASSERT_TRUE(w.ok());
  auto s = w->write(frame(9, 8, 0));
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::Argument);
  EXPECT_TRUE(files(dir).size() == 1);  // the temporary folder only
}

}  // namespace
}  // namespace dcurves
