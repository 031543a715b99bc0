// SPDX-License-Identifier: GPL-3.0-or-later
// The "videoio" plugin (dcurves-videoio.so): OpenCV's VideoWriter and
// VideoCapture behind the C interface of video_plugin.h.
#include <dcurves/core/plugin.h>

#include "video_plugin.h"

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include <cstring>
#include <memory>
#include <string>

namespace {

struct Writer {
  cv::VideoWriter v;
  int width, height;
};

void* open_writer(const char* path, int mp4, double fps, int width, int height) {
  auto w = std::make_unique<Writer>();
  w->width = width;
  w->height = height;
  const int fourcc = mp4 ? cv::VideoWriter::fourcc('m', 'p', '4', 'v')
                         : cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
  try {
    if (!w->v.open(path, fourcc, fps, cv::Size(width, height), true)) return nullptr;
  } catch (const cv::Exception&) {
    return nullptr;
  }
  return w.release();
}

void write_frame(void* p, const std::uint8_t* bgr) {
  auto* w = static_cast<Writer*>(p);
  cv::Mat m(w->height, w->width, CV_8UC3, const_cast<std::uint8_t*>(bgr));
  try {
    w->v.write(m);
  } catch (const cv::Exception&) {
    // close() counts the frames in the file: a lost frame is reported there.
  }
}

void close_writer(void* p) {
  auto* w = static_cast<Writer*>(p);
  try {
    w->v.release();
  } catch (const cv::Exception&) {
  }
  delete w;
}

// Files are read with OpenCV's FFmpeg backend only: the others (GStreamer,
// camera APIs) add nothing for files, and GStreamer's probing of a file it
// cannot read leaks in libusb (LeakSanitizer).
long count_frames(const char* path) {
  try {
    cv::VideoCapture c(path, cv::CAP_FFMPEG);
    if (!c.isOpened()) return -1;
    long n = 0;
    while (c.grab()) ++n;
    return n;
  } catch (const cv::Exception&) {
    return -1;
  }
}

const char* version() { return "OpenCV " CV_VERSION; }

struct Reader {
  cv::VideoCapture c;
  cv::Mat frame;         // the last decoded frame
  bool pending = false;  // `frame` is the first one, decoded by open, not yet read
  std::string error;
};

// Decodes the next frame into r->frame as 8-bit BGR: 1, 0 at the end, -1.
int decode(Reader* r) {
  try {
    cv::Mat m;
    if (!r->c.read(m) || m.empty()) return 0;
    if (m.depth() != CV_8U) {
      cv::Mat d;
      m.convertTo(d, CV_8U, m.depth() == CV_16U ? 1.0 / 257 : 1.0);
      m = d;
    }
    if (m.channels() == 3) {
      r->frame = m;
    } else if (m.channels() == 1 || m.channels() == 4) {
      r->frame.create(m.rows, m.cols, CV_8UC3);
      const int c = m.channels();
      for (int i = 0; i < m.rows; ++i) {
        const std::uint8_t* s = m.ptr<std::uint8_t>(i);
        std::uint8_t* d = r->frame.ptr<std::uint8_t>(i);
        for (int j = 0; j < m.cols; ++j)
          for (int k = 0; k < 3; ++k) d[3 * j + k] = s[c * j + (c == 1 ? 0 : k)];
      }
    } else {
      r->error = "frames of " + std::to_string(m.channels()) + " channels";
      return -1;
    }
    return 1;
  } catch (const cv::Exception& e) {
    r->error = e.what();
    return -1;
  }
}

void* open_reader(const char* path, int* width, int* height, double* fps, long* frames) {
  *width = *height = 0;
  *fps = 0;
  *frames = -1;
  auto r = std::make_unique<Reader>();
  try {
    if (!r->c.open(path, cv::CAP_FFMPEG)) return nullptr;
    // The image-sequence backend takes "img0001.png" for a pattern: not a video.
    const std::string backend = r->c.getBackendName();
    if (backend == "CV_IMAGES" || backend == "IMAGES") return nullptr;
    const double f = r->c.get(cv::CAP_PROP_FPS);
    if (f > 0 && f < 1e6) *fps = f;
    const double n = r->c.get(cv::CAP_PROP_FRAME_COUNT);
    if (n > 0 && n < 1e15) *frames = long(n);
  } catch (const cv::Exception&) {
    return nullptr;
  }
  const int got = decode(r.get());
  if (got < 0) return nullptr;
  if (got > 0) {
    *width = r->frame.cols;
    *height = r->frame.rows;
    r->pending = true;
  }
  return r.release();
}

int read_frame(void* p, std::uint8_t* bgr, int width, int height, int* got_width, int* got_height) {
  auto* r = static_cast<Reader*>(p);
  *got_width = *got_height = 0;
  if (!r->pending) {
    const int got = decode(r);
    if (got <= 0) return got;
  }
  r->pending = false;
  *got_width = r->frame.cols;
  *got_height = r->frame.rows;
  if (r->frame.cols != width || r->frame.rows != height) return -1;
  for (int i = 0; i < height; ++i)
    std::memcpy(bgr + std::size_t(i) * width * 3, r->frame.ptr<std::uint8_t>(i), std::size_t(width) * 3);
  return 1;
}

const char* reader_error(void* p) { return static_cast<Reader*>(p)->error.c_str(); }

void close_reader(void* p) {
  auto* r = static_cast<Reader*>(p);
  try {
    r->c.release();
  } catch (const cv::Exception&) {
  }
  delete r;
}

const DcurvesVideoPluginV1 kPlugin{open_writer, write_frame, close_writer, count_frames, version,
                                   open_reader, read_frame, reader_error, close_reader};

}  // namespace

DCURVES_DEFINE_PLUGIN_ABI()

extern "C" __attribute__((visibility("default"))) const DcurvesVideoPluginV1* dcurves_videoio_plugin_v1() {
  return &kPlugin;
}
