// SPDX-License-Identifier: GPL-3.0-or-later
// Private: the interface of the "videoio" plugin (dcurves-videoio.so).
#pragma once

#include <cstdint>

extern "C" {
struct DcurvesVideoPluginV1 {
  // A writer for `path` (".mp4" → mp4v, ".avi" → MJPG), or null.
  void* (*open)(const char* path, int mp4, double fps, int width, int height);
  // One frame, 8-bit BGR rows top first (width·3 bytes a row).
  void (*write)(void* writer, const std::uint8_t* bgr);
  void (*close)(void* writer);
  // The number of frames a video file holds (decoded one by one), or -1.
  long (*count_frames)(const char* path);
  const char* (*version)();
};
using DcurvesVideoPluginFn = const DcurvesVideoPluginV1* (*)();
}
