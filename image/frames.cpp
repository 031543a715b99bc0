// SPDX-License-Identifier: GPL-3.0-or-later
// Frame sequences: videos and numbered images (include/dcurves/image/frames.h).
#include <dcurves/image/frames.h>
#include <dcurves/core/file.h>
#include <dcurves/image/video.h>

#include "codecs.h"
#include "video_plugin.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
#include <system_error>
#include <vector>

namespace dcurves {

namespace fs = std::filesystem;

namespace {

constexpr int kFirstIndices = 5;  // a pattern starts at 0..4 (ffmpeg's image2)

std::string size_text(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

bool exists(const std::string& p) {
  std::error_code ec;
  return fs::exists(fs::symlink_status(p, ec));
}

// The folder of a pattern's files ("." for a bare name).
std::string folder_of(const FramePattern& p) {
  const fs::path f = fs::path(p.name(0)).parent_path();
  return f.empty() ? std::string(".") : f.string();
}

// The %d must be in the file name: every frame then lies in one folder.
Status check_in_file_name(const FramePattern& p, const std::string& path) {
  if (p.tail.find('/') != std::string::npos)
    return make_error(ErrorCode::Argument, "the frame number (%d) must be in the file name, not in a folder",
                      path);
  return Ok{};
}

// The lowest index above `above` whose name(index) is a file of the pattern's
// folder, or -1 (a folder that cannot be listed: -1).
long lowest_file_above(const FramePattern& p, long above) {
  const std::string head = fs::path(p.head + "0").filename().string();  // the name part of head
  const std::string base = head.substr(0, head.size() - 1);
  long best = -1;
  std::error_code ec;
  for (fs::directory_iterator it(folder_of(p), ec), end; !ec && it != end; it.increment(ec)) {
    const std::string f = it->path().filename().string();
    if (f.size() <= base.size() + p.tail.size() || f.compare(0, base.size(), base) != 0 ||
        f.compare(f.size() - p.tail.size(), p.tail.size(), p.tail) != 0)
      continue;
    const std::string mid = f.substr(base.size(), f.size() - base.size() - p.tail.size());
    std::size_t i = mid.find_first_not_of(' ');
    if (i == std::string::npos || mid.size() - i > 18 ||
        mid.find_first_not_of("0123456789", i) != std::string::npos)
      continue;
    const long k = std::strtol(mid.c_str() + i, nullptr, 10);
    if (k > above && (best < 0 || k < best) && fs::path(p.name(k)).filename().string() == f) best = k;
  }
  return best;
}

Status check_limits(int w, int h, const ImageReadOptions& o, const std::string& path) {
  if (w > o.max_side || h > o.max_side || (long long)w * h > o.max_pixels)
    return make_error(ErrorCode::Limit,
                      "frames of " + size_text(w, h) + " exceed the limits (" + std::to_string(o.max_side) +
                          " px a side, " + std::to_string(o.max_pixels) + " px)",
                      path);
  return Ok{};
}

void sync_folder(const std::string& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

// ---- FramePattern ----------------------------------------------------------

Result<FramePattern> FramePattern::parse(const std::string& s) {
  FramePattern p;
  int conversions = 0;
  std::string* cur = &p.head;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '%') {
      *cur += s[i];
      continue;
    }
    if (i + 1 < s.size() && s[i + 1] == '%') {
      *cur += '%';
      ++i;
      continue;
    }
    std::size_t j = i + 1;
    bool zero = false;
    if (j < s.size() && s[j] == '0') zero = true, ++j;
    int w = 0;
    while (j < s.size() && s[j] >= '0' && s[j] <= '9' && w < 100) w = 10 * w + (s[j++] - '0');
    if (j >= s.size() || s[j] != 'd' || w >= 100)
      return make_error(ErrorCode::Argument,
                        "'" + s.substr(i, std::min(j + 1, s.size()) - i) +
                            "' in a frame pattern: it takes one %d, %Nd or %0Nd (N < 100; %% for '%')",
                        s);
    if (++conversions > 1)
      return make_error(ErrorCode::Argument,
                        "two frame numbers in a frame pattern: it takes exactly one %d, %Nd or %0Nd", s);
    p.zero = zero;
    p.width = w;
    cur = &p.tail;
    i = j;
  }
  if (conversions == 0)
    return make_error(ErrorCode::Argument,
                      "no frame number in a frame pattern: it takes one %d, %Nd or %0Nd", s);
  return p;
}

std::string FramePattern::name(long index) const {
  std::string n = std::to_string(index);
  if (int(n.size()) < width) n.insert(0, std::size_t(width - int(n.size())), zero ? '0' : ' ');
  return head + n + tail;
}

bool is_frame_pattern(const std::string& path) {
  for (std::size_t i = 0; i < path.size(); ++i)
    if (path[i] == '%') {
      if (i + 1 < path.size() && path[i + 1] == '%') ++i;
      else return true;
    }
  return false;
}

// ---- FrameReader -----------------------------------------------------------

struct FrameReader::Impl {
  std::string path;
  FrameReadOptions options;
  FrameInfo info;
  long index = 0;
  bool done = false;
  std::optional<Error> error;  // repeated by read() once met
  // A pattern: frames start..start+info.frames-1; the first one read at open.
  bool pattern = false;
  FramePattern pat;
  long start = 0;
  std::optional<Image> first;
  // A video: the plugin's reader (which holds the first frame, decoded at open).
  const DcurvesVideoPluginV1* plugin = nullptr;
  void* reader = nullptr;
  std::vector<std::uint8_t> bgr;
  ~Impl() {
    if (reader) plugin->close_reader(reader);
  }
  Result<bool> read_pattern(Image* frame);
  Result<bool> read_video(Image* frame);
};

FrameReader::FrameReader() : impl_(std::make_unique<Impl>()) {}
FrameReader::FrameReader(FrameReader&&) noexcept = default;
FrameReader& FrameReader::operator=(FrameReader&&) noexcept = default;
FrameReader::~FrameReader() = default;

const FrameInfo& FrameReader::info() const { return impl_->info; }
long FrameReader::index() const { return impl_->index; }

Result<FrameReader> FrameReader::open(const std::string& path, const FrameReadOptions& options) {
  if (!(options.fps > 0) || !std::isfinite(options.fps))
    return make_error(ErrorCode::Argument, "the frame rate must be positive", path);
  FrameReader r;
  Impl& m = *r.impl_;
  m.path = path;
  m.options = options;
  if (is_frame_pattern(path)) {
    auto p = FramePattern::parse(path);
    if (!p) return p.error();
    if (Status s = check_in_file_name(*p, path); !s) return s.error();
    m.pattern = true;
    m.pat = *p;
    m.start = -1;
    for (long k = 0; k < kFirstIndices && m.start < 0; ++k)
      if (exists(m.pat.name(k))) m.start = k;
    if (m.start < 0) {
      const long k = lowest_file_above(m.pat, -1);
      return make_error(ErrorCode::Io,
                        "no frames: none of " + m.pat.name(0) + " to " + m.pat.name(kFirstIndices - 1) +
                            " exists" +
                            (k >= 0 ? " (the first file of the pattern is " + m.pat.name(k) +
                                          "; a sequence starts at 0 to 4)"
                                    : std::string()),
                        path);
    }
    long end = m.start;
    while (exists(m.pat.name(end))) {
      if (end - m.start >= options.max_frames)
        return make_error(ErrorCode::Limit, "more than " + std::to_string(options.max_frames) + " frames",
                          path);
      ++end;
    }
    if (const long k = lowest_file_above(m.pat, end); k >= 0)
      return make_error(ErrorCode::Io,
                        "a gap in the frames: " + m.pat.name(end) + " is missing, but " + m.pat.name(k) +
                            " exists (frames are numbered without gaps)",
                        path);
    auto img = read_image(m.pat.name(m.start), options.image);
    if (!img) return img.error();
    m.info = {img->width, img->height, options.fps, end - m.start};
    m.first.emplace(std::move(*img));
    return r;
  }

  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) return make_error(ErrorCode::Io, "no such video file", path);
  if (fs::is_directory(st)) return make_error(ErrorCode::Io, "a folder, not a video", path);
  if (fs::is_regular_file(st) && fs::file_size(path, ec) == 0 && !ec)
    return make_error(ErrorCode::Io, "an empty file, not a video (no frames)", path);
  if (::access(path.c_str(), R_OK) != 0)
    return make_error(ErrorCode::Io, std::string("cannot read the video: ") + std::strerror(errno), path);
  auto plugin = image_detail::video_plugin("cannot read a video", path);
  if (!plugin) return plugin.error();
  m.plugin = *plugin;
  int w = 0, h = 0;
  double fps = 0;
  long frames = -1;
  m.reader = m.plugin->open_reader(path.c_str(), &w, &h, &fps, &frames);
  if (!m.reader)
    return make_error(ErrorCode::Io,
                      "cannot read this file as a video (not a video, or OpenCV has no decoder for it here)",
                      path);
  if (w <= 0 || h <= 0) {
    const std::string why = m.plugin->reader_error(m.reader);
    return make_error(ErrorCode::Io, "no frames in the video" + (why.empty() ? "" : " (" + why + ")"), path);
  }
  if (Status s = check_limits(w, h, options.image, path); !s) return s.error();
  m.info = {w, h, fps > 0 ? fps : options.fps, frames};
  m.bgr.resize(std::size_t(w) * h * 3);
  return r;
}

Result<bool> FrameReader::read(Image* frame) {
  Impl& m = *impl_;
  if (m.error) return *m.error;
  if (m.done) return false;
  auto r = m.pattern ? m.read_pattern(frame) : m.read_video(frame);
  if (!r) m.error = r.error();
  else if (*r) ++m.index;
  else m.done = true;
  return r;
}

Result<bool> FrameReader::Impl::read_pattern(Image* frame) {
  if (index >= info.frames) return false;
  if (index == 0) {
    *frame = std::move(*first);
    first.reset();
    return true;
  }
  const std::string name = pat.name(start + index);
  auto img = read_image(name, options.image);
  if (!img) return img.error();
  if (img->width != info.width || img->height != info.height)
    return make_error(ErrorCode::Invalid,
                      "frame " + std::to_string(index) + " is " + size_text(img->width, img->height) +
                          ", the first " + size_text(info.width, info.height),
                      name);
  *frame = std::move(*img);
  return true;
}

Result<bool> FrameReader::Impl::read_video(Image* frame) {
  int gw = 0, gh = 0;
  const int got = plugin->read(reader, bgr.data(), info.width, info.height, &gw, &gh);
  if (got == 0) return false;
  if (got < 0) {
    if (gw > 0 && gh > 0)
      return make_error(ErrorCode::Invalid,
                        "frame " + std::to_string(index) + " is " + size_text(gw, gh) + ", the first " +
                            size_text(info.width, info.height),
                        path);
    const std::string why = plugin->reader_error(reader);
    return make_error(ErrorCode::Io,
                      "cannot decode frame " + std::to_string(index) + (why.empty() ? "" : ": " + why), path);
  }
  if (index >= options.max_frames)
    return make_error(ErrorCode::Limit, "more than " + std::to_string(options.max_frames) + " frames", path);
  frame->width = info.width;
  frame->height = info.height;
  frame->rgb.resize(bgr.size());
  for (std::size_t k = 0; k < bgr.size(); k += 3)
    for (int c = 0; c < 3; ++c) frame->rgb[k + c] = bgr[k + 2 - c] / 255.0f;
  return true;
}

// ---- FrameWriter -----------------------------------------------------------

struct FrameWriter::Impl {
  std::string path;
  FrameWriteOptions options;
  int width = 0, height = 0;
  long frames = 0;
  bool open = false;
  std::optional<VideoWriter> video;
  // A pattern: frame k written as temps[k] in the hidden folder `temp_dir`.
  FramePattern pat;
  std::string folder, temp_dir;
  int temp_slot = -1;  // temp_dir's signal-cleanup slot (register_temp_folder)
  std::vector<std::string> temps;
  void discard() noexcept {
    if (temp_dir.empty()) return;
    unregister_temp_path(temp_slot);
    temp_slot = -1;
    std::error_code ec;
    fs::remove_all(temp_dir, ec);
    temp_dir.clear();
  }
  ~Impl() { discard(); }
  // The checks a frame's target passes before it is written and renamed.
  Status check_target(const std::string& name) const {
    if (!options.overwrite && exists(name))
      return make_error(ErrorCode::Io, "the file exists (and overwriting is off)", name);
    return check_output_path(name, options.file);
  }
};

FrameWriter::FrameWriter() : impl_(std::make_unique<Impl>()) {}
FrameWriter::FrameWriter(FrameWriter&&) noexcept = default;
FrameWriter& FrameWriter::operator=(FrameWriter&&) noexcept = default;
FrameWriter::~FrameWriter() = default;

long FrameWriter::frames() const { return impl_->frames; }

Result<FrameWriter> FrameWriter::open(const std::string& path, double fps, int width, int height,
                                      const FrameWriteOptions& options) {
  if (!(fps > 0) || !std::isfinite(fps))
    return make_error(ErrorCode::Argument, "the frame rate must be positive", path);
  if (width <= 0 || height <= 0)
    return make_error(ErrorCode::Argument, "the frame size must be positive", path);
  FrameWriter w;
  Impl& m = *w.impl_;
  m.path = path;
  m.options = options;
  m.options.image.force = options.file.force;
  m.width = width;
  m.height = height;
  if (!is_frame_pattern(path)) {
    if (!options.overwrite && exists(path))
      return make_error(ErrorCode::Io, "the file exists (and overwriting is off)", path);
    auto v = VideoWriter::open(path, fps, width, height, options.file);
    if (!v) return v.error();
    m.video.emplace(std::move(*v));
    m.open = true;
    return w;
  }
  auto p = FramePattern::parse(path);
  if (!p) return p.error();
  if (Status s = check_in_file_name(*p, path); !s) return s.error();
  m.pat = *p;
  const std::string first = m.pat.name(0);
  if (Status s = check_image_output(first, m.options.image); !s)
    return make_error(ErrorCode::Argument, s.error().message, path);
  if (Status s = m.check_target(first); !s) return s.error();
  m.folder = folder_of(m.pat);
  std::string tmpl = (fs::path(m.folder) / ".dcurves-frames-XXXXXX").string();
  if (!::mkdtemp(tmpl.data()))
    return make_error(ErrorCode::Io, std::string("cannot create a temporary folder: ") + std::strerror(errno),
                      m.folder);
  m.temp_dir = tmpl;
  m.temp_slot = register_temp_folder(tmpl);  // a kill empties and removes it
  m.open = true;
  return w;
}

Status FrameWriter::write(const Image& frame) {
  Impl& m = *impl_;
  if (!m.open) return make_error(ErrorCode::Argument, "write to a closed frame writer", m.path);
  if (frame.width != m.width || frame.height != m.height ||
      frame.rgb.size() != std::size_t(m.width) * m.height * 3)
    return make_error(ErrorCode::Argument,
                      "a frame of " + size_text(frame.width, frame.height) + ", the writer's is " +
                          size_text(m.width, m.height),
                      m.path);
  if (m.video) {
    if (Status s = m.video->write(frame); !s) return s;
    ++m.frames;
    return Ok{};
  }
  const std::string name = m.pat.name(m.frames);
  if (Status s = m.check_target(name); !s) return s;
  const std::string temp = (fs::path(m.temp_dir) / fs::path(name).filename()).string();
  if (Status s = write_image(frame, temp, m.options.image); !s) {
    Error e = s.error();
    e.file = name;  // the temporary name means nothing to the caller
    return e;
  }
  m.temps.push_back(temp);
  ++m.frames;
  return Ok{};
}

Status FrameWriter::close() {
  Impl& m = *impl_;
  if (!m.open) return make_error(ErrorCode::Argument, "the frame writer is already closed", m.path);
  m.open = false;
  if (m.video) return m.video->close();
  // Every target is checked before the first rename.
  std::vector<std::string> targets;
  targets.reserve(m.temps.size());
  for (long k = 0; k < long(m.temps.size()); ++k) {
    const std::string name = m.pat.name(k);
    if (Status s = m.check_target(name); !s) {
      m.discard();
      return s;
    }
    targets.push_back(resolve_output_path(name));
  }
  for (std::size_t k = 0; k < targets.size(); ++k)
    if (std::rename(m.temps[k].c_str(), targets[k].c_str()) != 0) {
      const int err = errno;
      m.discard();
      return make_error(ErrorCode::Io,
                        std::string("cannot rename the frame into place: ") + std::strerror(err) + " (" +
                            std::to_string(k) + " of " + std::to_string(targets.size()) +
                            " frames were renamed)",
                        m.pat.name(long(k)));
    }
  sync_folder(m.folder);
  m.discard();
  return Ok{};
}

}  // namespace dcurves
