// SPDX-License-Identifier: GPL-3.0-or-later
// The opencv-doc photos the benchmarks use ($DCURVES_DATA/opencv, default
// ~/.cache/dcurves/opencv, fetched by scripts/setup), resized with OpenCV's
// area filter.
#pragma once

#include <dcurves/image/image_io.h>
#include <dcurves/raster/render.h>

#include "bench_data.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace dcurves::bench {

// img resized to width×height (height 0: keep the aspect ratio); area
// filter when shrinking, cubic when enlarging.
inline Image resized(const Image& img, int width, int height = 0) {
  if (height <= 0) height = std::max(1, static_cast<int>(std::lround(double(img.height) * width / img.width)));
  if (width == img.width && height == img.height) return img;
  cv::Mat src(img.height, img.width, CV_32FC3, const_cast<float*>(img.rgb.data())), dst;
  cv::resize(src, dst, cv::Size(width, height), 0, 0, width < img.width ? cv::INTER_AREA : cv::INTER_CUBIC);
  Image out;
  out.width = width;
  out.height = height;
  out.rgb.assign(dst.ptr<float>(), dst.ptr<float>() + std::size_t(width) * height * 3);
  return out;
}

// The photo `name` of the data folder, resized; false when missing.
inline bool load_photo(const std::string& name, int width, int height, Image* out) {
  auto img = read_image((data_dir() / name).string());
  if (!img) return false;
  *out = resized(*img, width, height);
  return true;
}

}  // namespace dcurves::bench
