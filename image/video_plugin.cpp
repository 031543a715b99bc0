// SPDX-License-Identifier: GPL-3.0-or-later
// The "videoio" plugin (dcurves-videoio.so): OpenCV's VideoWriter and
// VideoCapture behind the C interface of video_plugin.h.
#include <dcurves/core/plugin.h>

#include "video_plugin.h"

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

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
  w->v.write(m);
}

void close_writer(void* p) {
  auto* w = static_cast<Writer*>(p);
  w->v.release();
  delete w;
}

long count_frames(const char* path) {
  try {
    cv::VideoCapture c(path);
    if (!c.isOpened()) return -1;
    long n = 0;
    while (c.grab()) ++n;
    return n;
  } catch (const cv::Exception&) {
    return -1;
  }
}

const char* version() { return "OpenCV " CV_VERSION; }

const DcurvesVideoPluginV1 kPlugin{open_writer, write_frame, close_writer, count_frames, version};

}  // namespace

DCURVES_DEFINE_PLUGIN_ABI()

extern "C" __attribute__((visibility("default"))) const DcurvesVideoPluginV1* dcurves_videoio_plugin_v1() {
  return &kPlugin;
}
