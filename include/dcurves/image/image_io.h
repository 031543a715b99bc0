// SPDX-License-Identifier: GPL-3.0-or-later
// Image files. PNG and JPEG are built in (PNG read by libspng, written on
// zlib and libdeflate in parallel bands; JPEG by libjpeg-turbo); every other format (TIFF,
// EXR, WebP, HDR, PNM, BMP, … anything OpenImageIO reads
// or writes) goes through the "oiio" plugin, loaded on first use
// (include/dcurves/core/plugin.h): a process that only touches PNG and JPEG
// never loads OpenImageIO, and where the plugin is missing only those formats
// fail, with an error naming what to install.
//
// Pixels are dcurves::Image (sRGB-encoded floats). 8/16-bit files store
// round(clamp(v, 0, 1)·(2^bits − 1)); EXR and HDR store linear values (the
// sRGB EOTF applied), half or float.
#pragma once

#include <dcurves/core/image.h>
#include <dcurves/core/result.h>
#include <dcurves/export.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace dcurves {

struct ImageWriteOptions {
  // PNG, TIFF and other integer formats: 8 or 16. EXR: 16 (half; 8, the
  // default, also means half) or 32 (float). JPEG: 8.
  int bits = 8;
  int quality = 90;        // JPEG and WebP, 1–100
  // PNG compression, 0–9: 0 stored, 1 run-length (zlib's Z_RLE; fast; on
  // renders ~7% larger than 6), 2–9 zlib's levels. The last half of the rows
  // goes to libdeflate at the same level (image/png.cpp).
  int png_level = 1;
  bool force = false;      // replace a read-only file (FileWriteOptions::force)
  // Resolution stored in the file, pixels per inch (0: none stored). PNG:
  // a pHYs chunk in pixels per metre (rounded); JPEG: the JFIF density in
  // dots per inch (rounded); TIFF and the other plugin formats: their
  // resolution attributes where the format has them.
  double dpi = 0;
};

// Reading bitmaps (the vectorizer's and filters' input), which may be
// untrusted: sizes are checked from the header before any pixel is decoded.
struct ImageReadOptions {
  long long max_pixels = 1LL << 26;  // width·height limit (64 Mpx)
  int max_side = 32768;              // each side
  // A file whose data ends early (a JPEG cut short) is an error; with this
  // set, a JPEG keeps its decoded rows (the rest grey, libjpeg's rule) and
  // the warning goes to `warning` of read_image_with_warning().
  bool allow_truncated = false;
  // The colour under transparent pixels: alpha is composited over it, in
  // the encoded (sRGB) values, as viewers show a picture on a page.
  float background[3] = {1, 1, 1};
};

// Where a format is handled, by extension (".png", lower case).
enum class ImageCodec { None, Png, Jpeg, Plugin };
DCURVES_API ImageCodec image_codec_for(const std::string& path);
// The output extensions and their bit depths, one table for every command.
struct ImageOutputFormat {
  const char* ext;       // ".png"
  ImageCodec codec;
  const char* bits;      // accepted ImageWriteOptions::bits, e.g. "8,16"
};
DCURVES_API const std::vector<ImageOutputFormat>& image_output_formats();
// Whether write_image() would accept this path's extension and these options
// (Argument error naming the accepted choices otherwise). Loads nothing.
DCURVES_API Status check_image_output(const std::string& path, const ImageWriteOptions& options = {});

// Writes by extension, atomically (AtomicFile of core/file.h: temporary file
// in the target's folder, every write checked, fsync, rename; the replaced
// file's mode, owner and symbolic links kept; nothing is left and the old
// file is kept on any error, a full disk included; a read-only file is
// refused unless force).
DCURVES_API Status write_image(const Image& image, const std::string& path,
                               const ImageWriteOptions& options = {});

// Reads the first subimage into sRGB-encoded float RGB in [0,1]: grey is
// replicated, alpha is composited over options.background (white),
// channels beyond the fourth are
// ignored; float files whose colour space is linear (EXR, HDR) are encoded
// with the sRGB OETF. Errors: Io (missing or unreadable file, decoder
// failure, truncated data), Limit (a side or the pixel count beyond the
// options), Invalid (0×0), Unsupported (a format whose plugin is missing).
DCURVES_API Result<Image> read_image(const std::string& path, const ImageReadOptions& options = {});
// The same, and the decoder's warning (empty if none; allow_truncated).
DCURVES_API Result<Image> read_image_with_warning(const std::string& path, std::string& warning,
                                                  const ImageReadOptions& options = {});
// The same from encoded bytes in memory (format from the magic number).
DCURVES_API Result<Image> decode_image(const std::uint8_t* data, std::size_t size,
                                       const ImageReadOptions& options = {});

// PNG (8 or 16 bit) and JPEG bytes in memory.
DCURVES_API Result<std::vector<std::uint8_t>> encode_png(const Image& image, int bits = 8,
                                                         int level = 1);
DCURVES_API Result<std::vector<std::uint8_t>> encode_jpeg(const Image& image, int quality = 90);

// The built-in codecs' libraries and versions, e.g. "libspng 0.7.3, zlib
// 1.2.13, libdeflate 1.14, libjpeg-turbo 2.1.5" (what is linked: the
// run-time versions where the library reports one). For --version.
DCURVES_API std::string image_library_versions();

}  // namespace dcurves
