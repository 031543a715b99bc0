// SPDX-License-Identifier: GPL-3.0-or-later
// Clips written as frame patterns and read back, for the tests of the video
// commands (tests/test_simplify_video_cli.cpp, tests/test_watercolor_cli.cpp).
#pragma once

#include <dcurves/core/image.h>
#include <dcurves/image/frames.h>
#include <dcurves/image/image_io.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace dcurves::testing {

// What a folder holds, hidden files included (temporaries must not stay).
inline std::vector<std::string> listing(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// Writes frame(t), t < frames, as DIR/in/%03d.png; returns the pattern.
inline std::string write_frames(const std::filesystem::path& dir, int frames, const std::function<Image(int)>& frame) {
  std::filesystem::create_directories(dir / "in");
  for (int t = 0; t < frames; ++t) {
    char name[32];
    std::snprintf(name, sizeof name, "%03d.png", t);
    EXPECT_TRUE(write_image(frame(t), (dir / "in" / name).string()).ok());
  }
  return (dir / "in" / "%03d.png").string();
}

// Every frame of a video or pattern, with its info.
struct Clip {
  FrameInfo info;
  std::vector<Image> frames;
};
inline Clip read_all(const std::string& path, double fps = 25) {
  Clip c;
  FrameReadOptions ro;
  ro.fps = fps;
  auto r = FrameReader::open(path, ro);
  EXPECT_TRUE(r.ok()) << r.error().to_string();
  if (!r) return c;
  c.info = r->info();
  Image f;
  while (true) {
    auto got = r->read(&f);
    EXPECT_TRUE(got.ok()) << got.error().to_string();
    if (!got || !*got) break;
    c.frames.push_back(f);
  }
  return c;
}

// The 8-bit value of a stored sample (v/255 as read, round(v·255) as
// written, in double: 142.499999 is 142).
inline int byte(float v) { return int(std::lround(double(std::clamp(v, 0.f, 1.f)) * 255)); }

}  // namespace dcurves::testing
