// SPDX-License-Identifier: GPL-3.0-or-later
// Video files through the "videoio" plugin (include/dcurves/image/video.h).
#include <dcurves/core/file.h>
#include <dcurves/core/plugin.h>
#include <dcurves/image/video.h>

#include "codecs.h"
#include "video_plugin.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <vector>

namespace dcurves {

namespace fs = std::filesystem;

namespace {

const PluginInfo kVideo{"videoio", "libopencv-videoio406 (Debian), or build dcurves with OpenCV videoio"};

}  // namespace

namespace image_detail {

Result<const DcurvesVideoPluginV1*> video_plugin(const std::string& what, const std::string& path) {
  auto h = load_plugin(kVideo);
  if (!h) return make_error(h.error().code, what + ": " + h.error().message, path);
  auto f = plugin_symbol(*h, "dcurves_videoio_plugin_v1", kVideo);
  if (!f) return f.error();
  return reinterpret_cast<DcurvesVideoPluginFn>(*f)();
}

}  // namespace image_detail

struct VideoWriter::Impl {
  const DcurvesVideoPluginV1* plugin = nullptr;
  void* writer = nullptr;
  std::string path;
  std::optional<AtomicFile> file;  // holds the temporary name; OpenCV writes it by name
  int width = 0, height = 0;
  long frames = 0;
  std::vector<std::uint8_t> bgr;
  ~Impl() {
    if (writer) plugin->close(writer);
  }
};

VideoWriter::VideoWriter() : impl_(std::make_unique<Impl>()) {}
VideoWriter::VideoWriter(VideoWriter&&) noexcept = default;
VideoWriter& VideoWriter::operator=(VideoWriter&&) noexcept = default;
VideoWriter::~VideoWriter() = default;

Result<VideoWriter> VideoWriter::open(const std::string& path, double fps, int width, int height,
                                      const FileWriteOptions& options) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext != ".mp4" && ext != ".avi")
    return make_error(ErrorCode::Argument, "a video is .mp4 or .avi, not '" + ext + "'", path);
  if (!(fps > 0) || !std::isfinite(fps))
    return make_error(ErrorCode::Argument, "the frame rate must be positive", path);
  if (width <= 0 || height <= 0)
    return make_error(ErrorCode::Argument, "the frame size must be positive", path);
  auto plugin = image_detail::video_plugin("cannot write " + ext, path);
  if (!plugin) return plugin.error();
  VideoWriter v;
  Impl& m = *v.impl_;
  m.plugin = *plugin;
  m.path = path;
  m.width = width;
  m.height = height;
  auto file = AtomicFile::create(path, options, ext);
  if (!file) return file.error();
  m.file.emplace(std::move(*file));
  if (Status s = m.file->close_fd(); !s) return s.error();
  m.writer = m.plugin->open(m.file->temp_path().c_str(), ext == ".mp4", fps, width, height);
  if (!m.writer)
    return make_error(ErrorCode::Unsupported,
                      std::string("cannot open a video writer (OpenCV has no ") +
                          (ext == ".mp4" ? "mp4v encoder for .mp4" : "MJPG encoder for .avi") +
                          " here; write frames with a pattern such as frames/%04d.png)",
                      path);
  m.bgr.resize(std::size_t(width) * height * 3);
  return v;
}

Status VideoWriter::write(const Image& frame) {
  Impl& m = *impl_;
  if (!m.writer) return make_error(ErrorCode::Argument, "write to a closed video", m.path);
  if (frame.width != m.width || frame.height != m.height ||
      frame.rgb.size() != std::size_t(m.width) * m.height * 3)
    return make_error(ErrorCode::Argument, "a frame of another size than the video", m.path);
  for (std::size_t k = 0; k < frame.rgb.size(); k += 3)
    for (int c = 0; c < 3; ++c) m.bgr[k + 2 - c] = image_detail::to_u8(frame.rgb[k + c]);
  m.plugin->write(m.writer, m.bgr.data());
  ++m.frames;
  return Ok{};
}

Status VideoWriter::close() {
  Impl& m = *impl_;
  if (!m.writer) return make_error(ErrorCode::Argument, "the video is already closed", m.path);
  m.plugin->close(m.writer);
  m.writer = nullptr;
  // OpenCV ignores failed writes (a full disk gives a short file): count.
  const long n = m.plugin->count_frames(m.file->temp_path().c_str());
  if (n != m.frames) {
    m.file->discard();
    return make_error(ErrorCode::Io,
                      "the video was not written completely (" + std::to_string(m.frames) +
                          " frames written, " + (n < 0 ? std::string("an unreadable file") : std::to_string(n) + " in the file") +
                          "; is the disk full?)",
                      m.path);
  }
  return m.file->commit();
}

}  // namespace dcurves
