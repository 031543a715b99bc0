// SPDX-License-Identifier: GPL-3.0-or-later
// Frame sequences: a video file (through the "videoio" plugin of video.h,
// loaded only when a video is opened) or numbered images named by a pattern
// such as frames/%04d.png (any format read_image / write_image knows).
#pragma once

#include <dcurves/core/file.h>
#include <dcurves/core/image.h>
#include <dcurves/core/result.h>
#include <dcurves/export.h>
#include <dcurves/image/image_io.h>

#include <memory>
#include <string>

namespace dcurves {

// A frame-name pattern: text with exactly one %d, %Nd or %0Nd (N < 100;
// %% stands for '%'). name(k) is head, k (at least `width` characters,
// padded with '0' where `zero`, else with spaces), tail.
struct DCURVES_API FramePattern {
  std::string head, tail;
  int width = 0;
  bool zero = false;
  // Argument error naming `s` where it has no conversion, more than one, or
  // a '%' that is neither %% nor one of the three forms (%x, %5s, %-3d ...).
  static Result<FramePattern> parse(const std::string& s);
  // The name of frame `index` (index >= 0).
  std::string name(long index) const;
};

// True when `path` holds a '%' that is not part of "%%" (so it is meant as
// a frame pattern, valid or not).
DCURVES_API bool is_frame_pattern(const std::string& path);

struct FrameInfo {
  int width = 0, height = 0;  // of the first frame; every frame has this size
  double fps = 0;
  long frames = -1;           // the frame count; -1: unknown (a video that does not say)
};

struct FrameReadOptions {
  // A pattern's frame rate; a video has its own (this one where it gives none).
  double fps = 25;
  // More frames than this is a Limit error (for untrusted input).
  long max_frames = 1L << 20;
  // Each frame's size limits (and a pattern's decoding options).
  ImageReadOptions image;
};

// Reads a video or a frame pattern frame by frame.
class DCURVES_API FrameReader {
 public:
  // `path` is a frame pattern where is_frame_pattern(path), else a video file
  // (.avi, .mp4, .mov, .mkv, .webm, ...: what OpenCV's videoio reads).
  // A pattern starts at the first existing index among 0..4 (as ffmpeg's
  // image2) and runs until the first missing index; a file of the pattern
  // with a higher number after that gap is an error naming the missing
  // file and that one. The %d must be in the file name, not in a folder.
  // The first frame is read here (its size is info()'s).
  // Errors: Argument (a bad pattern, fps not positive), Io (a missing or
  // unreadable file, not a video, "no frames", a pattern with a gap or no
  // frame among 0..4), Unsupported (the videoio plugin is missing), Limit
  // (more than max_frames frames in a pattern, a frame beyond the image
  // limits), and those of read_image for a pattern's first frame.
  static Result<FrameReader> open(const std::string& path, const FrameReadOptions& options = {});
  FrameReader(FrameReader&&) noexcept;
  FrameReader& operator=(FrameReader&&) noexcept;
  ~FrameReader();

  // Width and height of the first frame; fps (the video's, or options.fps
  // for a pattern); frames (a pattern's count; a video's CAP_PROP_FRAME_COUNT,
  // an estimate from the container, or -1).
  const FrameInfo& info() const;
  // The next frame into *frame (sRGB-encoded floats in [0,1], v/255 of the
  // 8-bit values, as read_image gives): true, or false at the end (and
  // after it). Errors: Invalid where a frame's size differs from the first
  // ("frame 12 is 320x240, the first 640x480"; frames are numbered from 0),
  // Io where one cannot be read or decoded (read_image's errors for a
  // pattern), Limit past options.max_frames. After an error, read() keeps
  // returning it.
  Result<bool> read(Image* frame);
  // The number of frames read() has returned so far.
  long index() const;

 private:
  FrameReader();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct FrameWriteOptions {
  // file.force: replace read-only files (FileWriteOptions::force).
  FileWriteOptions file;
  // A pattern's image format options (bits, quality, png_level, dpi; its
  // `force` is file.force here). A video ignores them.
  ImageWriteOptions image;
  // Replace existing files (a video, or the frame names written). False:
  // an existing target is an Io error, at open() for a video and for a
  // pattern's first name, at write() and close() for every frame name.
  bool overwrite = true;
};

// Writes a video or a frame pattern, with nothing half-written.
class DCURVES_API FrameWriter {
 public:
  // A video (.mp4: mp4v, .avi: MJPG; VideoWriter of video.h, its temporary
  // file renamed by close()) where !is_frame_pattern(path), else a frame
  // pattern (any extension write_image knows; the %d in the file name, not
  // in a folder). A pattern's frames are written to a hidden temporary
  // folder ".dcurves-frames-XXXXXX" in the target folder and renamed into
  // place only by close(); a writer destroyed without close() removes them
  // (a killed process leaves that folder behind). Files of an earlier run
  // numbered past the last frame written are left as they are.
  // Errors: Argument (a bad pattern or extension, fps or size not
  // positive), Io (the folder missing or not writable, a read-only target
  // without file.force, an existing target without overwrite),
  // Unsupported (the videoio plugin or the encoder is missing).
  static Result<FrameWriter> open(const std::string& path, double fps, int width, int height,
                                  const FrameWriteOptions& options = {});
  FrameWriter(FrameWriter&&) noexcept;
  FrameWriter& operator=(FrameWriter&&) noexcept;
  ~FrameWriter();  // an unclosed writer removes what it wrote

  // One frame of the opened size (8-bit files: round(clamp(v)·255)).
  // Errors: Argument (another size, a closed writer), those of write_image
  // for a pattern (the frame is then not counted; the writer stays open).
  Status write(const Image& frame);
  // A video: VideoWriter::close() (checks every frame is in the file, then
  // renames). A pattern: checks every target name (read-only, existing
  // without overwrite), then renames the frames into place in order and
  // syncs the folder; a failed check renames nothing and removes the
  // frames; a failed rename (rare: the folder changed meanwhile) leaves the
  // frames renamed before it and removes the rest. Either way the writer is
  // closed afterwards (a second close() is an Argument error).
  Status close();
  // The frames written so far.
  long frames() const;

 private:
  FrameWriter();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dcurves
