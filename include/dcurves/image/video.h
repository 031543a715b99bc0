// SPDX-License-Identifier: GPL-3.0-or-later
// Video files (.mp4: MPEG-4 part 2 "mp4v"; .avi: Motion JPEG) through
// OpenCV's videoio in the "videoio" plugin (dcurves-videoio.so), loaded only
// when a video is opened. Written like every other output: to a temporary
// file in the target's folder, then checked and renamed by close(); OpenCV
// does not report failed writes, so close() reads the file back and counts
// its frames (a full disk is an Io error, never a short video).
#pragma once

#include <dcurves/core/file.h>
#include <dcurves/core/image.h>
#include <dcurves/core/result.h>
#include <dcurves/export.h>

#include <memory>
#include <optional>
#include <string>

namespace dcurves {

class DCURVES_API VideoWriter {
 public:
  // Errors: Argument (extension, fps, size), Io (folder), Unsupported (the
  // plugin or the encoder is missing).
  static Result<VideoWriter> open(const std::string& path, double fps, int width, int height,
                                  const FileWriteOptions& options = {});
  VideoWriter(VideoWriter&&) noexcept;
  VideoWriter& operator=(VideoWriter&&) noexcept;
  ~VideoWriter();  // an unclosed writer removes its temporary file

  // One frame of the opened size (8-bit, round(clamp(v)·255)).
  Status write(const Image& frame);
  // Finishes the file, checks it holds every frame, renames it into place.
  Status close();

 private:
  VideoWriter();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dcurves
