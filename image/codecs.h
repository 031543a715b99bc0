// SPDX-License-Identifier: GPL-3.0-or-later
// Private: the built-in codecs (PNG on libspng, JPEG on libjpeg-turbo), the
// interface of the OpenImageIO plugin, and the conversions they share.
#pragma once

#include <dcurves/image/image_io.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace dcurves::image_detail {

// Consumes encoded bytes; an error stops the encoder.
using Sink = std::function<Status(const void* data, std::size_t size)>;

Status png_encode(const Image& img, int bits, int level, const Sink& sink, double dpi = 0);
std::string png_library_versions();   // "libspng 0.7.3, zlib 1.2.13, libdeflate 1.14"
std::string jpeg_library_version();   // "libjpeg-turbo 2.1.5"
Result<Image> png_decode(const std::uint8_t* data, std::size_t size, const ImageReadOptions& o,
                         const std::string& what);
Result<std::vector<std::uint8_t>> jpeg_encode(const Image& img, int quality, double dpi = 0);
Result<Image> jpeg_decode(const std::uint8_t* data, std::size_t size, const ImageReadOptions& o,
                          const std::string& what, std::string& warning);

// Limit error when w×h exceeds the options (checked from the header, before
// any pixel is decoded); Invalid for an empty image.
inline Status check_read_size(long long w, long long h, const ImageReadOptions& o, const std::string& what) {
  if (w <= 0 || h <= 0)
    return make_error(ErrorCode::Invalid, what + ": the image is empty (" + std::to_string(w) + "x" +
                                              std::to_string(h) + ")");
  if (w > o.max_side || h > o.max_side || w * h > o.max_pixels)
    return make_error(ErrorCode::Limit, what + ": " + std::to_string(w) + "x" + std::to_string(h) +
                                            " is beyond the limit (" + std::to_string(o.max_side) +
                                            " px a side, " + std::to_string(o.max_pixels) +
                                            " px in all)");
  return Ok{};
}

inline Status check_image(const Image& img) {
  if (img.width <= 0 || img.height <= 0 ||
      img.rgb.size() != std::size_t(img.width) * img.height * 3)
    return make_error(ErrorCode::Argument, "image is empty or its buffer has the wrong size");
  return Ok{};
}


// 8/16-bit quantization: round(clamp(v, 0, 1)·(2^bits − 1)), halves up, NaN
// to 0 (max(0, v) is 0 for NaN). v·255 is exact in double, so the sum and its
// truncation are too.
inline std::uint8_t to_u8(float v) {
  const float c = std::min(std::max(0.f, v), 1.f);
  return std::uint8_t(int(double(c) * 255.0 + 0.5));
}
inline std::uint16_t to_u16(float v) {
  const float c = std::min(std::max(0.f, v), 1.f);
  return std::uint16_t(int(double(c) * 65535.0 + 0.5));
}
// srgb_to_linear() and linear_to_srgb() are in <dcurves/core/image.h>.
// One pixel of n channels (1: grey, 2: grey+alpha, 3: RGB, 4: RGBA) in [0,1]
// to RGB: grey replicated, alpha composited over `bg` in the encoded values
// (what viewers show), non-finite values to 0, clamped to [0,1].
inline void store_rgb(const float* s, int n, float* out, const float* bg) {
  float rgb[3];
  if (n <= 2) rgb[0] = rgb[1] = rgb[2] = s[0];
  else rgb[0] = s[0], rgb[1] = s[1], rgb[2] = s[2];
  if (n == 2 || n == 4) {
    const float a = std::clamp(s[n - 1], 0.0f, 1.0f);
    for (int c = 0; c < 3; ++c) rgb[c] = rgb[c] * a + bg[c] * (1 - a);
  }
  for (int c = 0; c < 3; ++c) out[c] = std::isfinite(rgb[c]) ? std::clamp(rgb[c], 0.0f, 1.0f) : 0.0f;
}

// The OpenImageIO plugin ("dcurves-oiio.so"), entry dcurves_oiio_plugin_v1().
struct OiioPlugin {
  // Reads `path`, or `data` (size bytes) when data is not null.
  Result<Image> (*read)(const std::string& path, const std::uint8_t* data, std::size_t size,
                        const ImageReadOptions& o);
  // Writes `file` (a temporary name with the target's extension `ext`).
  Status (*write)(const Image& img, const std::string& file, const std::string& ext,
                  const ImageWriteOptions& o);
  const char* (*version)();  // "OpenImageIO 2.4.8"
};

// The plugin's streamed TIFF writer (image_stream.h), entry
// dcurves_oiio_stream_v1(): a tiled TIFF (kStreamTiffTile px square tiles,
// zip-compressed; BigTIFF beyond 2 GiB of pixel data) fed with full-width
// rows in order, 3 samples a pixel, 8 or 16 bits (host order). On failure
// each returns null/false and sets *error.
inline constexpr int kStreamTiffTile = 256;
struct OiioStream {
  void* (*open)(const char* file, int width, int height, int bits, double dpi, std::string* error);
  bool (*rows)(void* handle, const void* rows, int y0, int n, std::string* error);
  // ok false: abandon (close and free only; the caller removes the file).
  bool (*close)(void* handle, bool ok, std::string* error);
};

}  // namespace dcurves::image_detail

extern "C" {
using DcurvesOiioPluginFn = const dcurves::image_detail::OiioPlugin* (*)();
using DcurvesOiioStreamFn = const dcurves::image_detail::OiioStream* (*)();
}
