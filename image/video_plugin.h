// SPDX-License-Identifier: GPL-3.0-or-later
// Private: the interface of the "videoio" plugin (dcurves-videoio.so).
#pragma once

#include <dcurves/core/result.h>

#include <cstdint>
#include <string>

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

  // Reading (appended in ABI revision 3). A reader for `path`, or null where
  // OpenCV cannot open it as a video (never as a numbered-image sequence).
  // The first frame is decoded here: *width and *height are its size (0 and
  // 0 where the video has no frame), *fps the file's rate (0: none given),
  // *frames CAP_PROP_FRAME_COUNT (-1 where unknown). Read frames then start
  // with that first frame.
  void* (*open_reader)(const char* path, int* width, int* height, double* fps, long* frames);
  // The next frame into `bgr` (8-bit BGR rows top first, width·3 bytes a
  // row): 1 read, 0 the end, -1 an error or a frame of another size than
  // width×height (its size then in *got_width, *got_height; 0 after an error).
  int (*read)(void* reader, std::uint8_t* bgr, int width, int height, int* got_width,
              int* got_height);
  // The message of the last OpenCV exception of this reader ("" if none).
  const char* (*reader_error)(void* reader);
  void (*close_reader)(void* reader);
};
using DcurvesVideoPluginFn = const DcurvesVideoPluginV1* (*)();
}

namespace dcurves::image_detail {
// The loaded plugin (image/video.cpp), or Unsupported naming what to install;
// `what` starts the message ("cannot write .mp4").
Result<const DcurvesVideoPluginV1*> video_plugin(const std::string& what, const std::string& path);
}  // namespace dcurves::image_detail
