// SPDX-License-Identifier: GPL-3.0-or-later
// JPEG on libjpeg-turbo: grey, YCbCr/RGB and CMYK/YCCK (Adobe inverted or
// plain) on read, RGB 4:2:0 on write. libjpeg reports data that ends early
// with a warning (JWRN_JPEG_EOF) and fills the missing rows with grey: here
// that is an error unless ImageReadOptions::allow_truncated.
#include "codecs.h"

#include <algorithm>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
// jpeglib.h needs size_t and FILE first.
#include <jerror.h>
#include <jpeglib.h>

namespace dcurves::image_detail {

namespace {

struct ErrorMgr {
  jpeg_error_mgr pub;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
  bool truncated;
  char warning[JMSG_LENGTH_MAX];
};

[[noreturn]] void on_error(j_common_ptr c) {
  auto* e = reinterpret_cast<ErrorMgr*>(c->err);
  (*c->err->format_message)(c, e->message);
  std::longjmp(e->jump, 1);
}

// Warnings (level -1) are counted; a premature end of data is remembered.
// Trace messages (level >= 0) are dropped.
void on_message(j_common_ptr c, int level) {
  if (level >= 0) return;
  auto* e = reinterpret_cast<ErrorMgr*>(c->err);
  if (c->err->msg_code == JWRN_JPEG_EOF && !e->truncated) {
    e->truncated = true;
    (*c->err->format_message)(c, e->warning);
  }
  ++c->err->num_warnings;
}

}  // namespace

// Every object with a destructor is declared before setjmp: a longjmp back
// into this frame skips no destructor.
Result<Image> jpeg_decode(const std::uint8_t* data, std::size_t size, const ImageReadOptions& o,
                          const std::string& what, std::string& warning) {
  jpeg_decompress_struct cinfo{};
  ErrorMgr err{};
  Image img;
  std::vector<std::uint8_t> row;
  Status size_status = Ok{};
  cinfo.err = jpeg_std_error(&err.pub);
  err.pub.error_exit = on_error;
  err.pub.emit_message = on_message;
  if (setjmp(err.jump)) {
    jpeg_destroy_decompress(&cinfo);
    return make_error(ErrorCode::Io, what + ": corrupt JPEG (" + err.message + ")");
  }
  jpeg_create_decompress(&cinfo);
  jpeg_mem_src(&cinfo, data, static_cast<unsigned long>(size));
  jpeg_read_header(&cinfo, TRUE);
  size_status = check_read_size(cinfo.image_width, cinfo.image_height, o, what);
  if (!size_status) {
    jpeg_destroy_decompress(&cinfo);
    return size_status.error();
  }
  const bool cmyk = cinfo.jpeg_color_space == JCS_CMYK || cinfo.jpeg_color_space == JCS_YCCK;
  cinfo.out_color_space = cmyk ? JCS_CMYK : JCS_RGB;
  jpeg_start_decompress(&cinfo);
  const int n = cinfo.output_components;
  img.width = int(cinfo.output_width);
  img.height = int(cinfo.output_height);
  img.rgb.resize(std::size_t(img.width) * img.height * 3);
  row.resize(std::size_t(img.width) * n);
  // Adobe's CMYK JPEGs store inverted values (255 = no ink).
  const bool inverted = cinfo.saw_Adobe_marker;
  while (cinfo.output_scanline < cinfo.output_height) {
    const int i = int(cinfo.output_scanline);
    JSAMPROW rows[1] = {row.data()};
    jpeg_read_scanlines(&cinfo, rows, 1);
    float* out = img.pixel(i, 0);
    for (int j = 0; j < img.width; ++j) {
      const std::uint8_t* p = row.data() + std::size_t(j) * n;
      if (cmyk) {
        float ink[4];
        for (int c = 0; c < 4; ++c) ink[c] = (inverted ? p[c] : 255 - p[c]) / 255.0f;
        for (int c = 0; c < 3; ++c) out[3 * j + c] = ink[c] * ink[3];
      } else {
        for (int c = 0; c < 3; ++c) out[3 * j + c] = p[c] / 255.0f;
      }
    }
  }
  jpeg_finish_decompress(&cinfo);
  jpeg_destroy_decompress(&cinfo);
  if (err.truncated) {
    if (!o.allow_truncated)
      return make_error(ErrorCode::Io, what + ": the JPEG data is truncated (" +
                                           std::string(err.warning) +
                                           "; the missing part would be grey)");
    warning = what + ": " + err.warning + " (the missing part is grey)";
  }
  return img;
}

Result<std::vector<std::uint8_t>> jpeg_encode(const Image& img, int quality, double dpi) {
  jpeg_compress_struct cinfo{};
  ErrorMgr err{};
  std::vector<std::uint8_t> row(std::size_t(img.width) * 3);
  std::vector<std::uint8_t> result;
  unsigned char* buf = nullptr;
  unsigned long len = 0;
  cinfo.err = jpeg_std_error(&err.pub);
  err.pub.error_exit = on_error;
  err.pub.emit_message = on_message;
  if (setjmp(err.jump)) {
    jpeg_destroy_compress(&cinfo);
    std::free(buf);
    return make_error(ErrorCode::Io, std::string("JPEG encoder: ") + err.message);
  }
  jpeg_create_compress(&cinfo);
  jpeg_mem_dest(&cinfo, &buf, &len);
  cinfo.image_width = JDIMENSION(img.width);
  cinfo.image_height = JDIMENSION(img.height);
  cinfo.input_components = 3;
  cinfo.in_color_space = JCS_RGB;
  jpeg_set_defaults(&cinfo);
  jpeg_set_quality(&cinfo, std::clamp(quality, 1, 100), TRUE);
  cinfo.optimize_coding = TRUE;
  if (dpi > 0) {
    // JFIF density in dots per inch.
    cinfo.density_unit = 1;
    cinfo.X_density = cinfo.Y_density = UINT16(std::min(dpi + 0.5, 65535.0));
  }
  jpeg_start_compress(&cinfo, TRUE);
  while (cinfo.next_scanline < cinfo.image_height) {
    const float* p = img.pixel(int(cinfo.next_scanline), 0);
    for (std::size_t k = 0; k < row.size(); ++k) row[k] = to_u8(p[k]);
    JSAMPROW rows[1] = {row.data()};
    jpeg_write_scanlines(&cinfo, rows, 1);
  }
  jpeg_finish_compress(&cinfo);
  jpeg_destroy_compress(&cinfo);
  result.assign(buf, buf + len);
  std::free(buf);
  return result;
}

std::string jpeg_library_version() {
#ifdef LIBJPEG_TURBO_VERSION
#define DCURVES_STR2(x) #x
#define DCURVES_STR(x) DCURVES_STR2(x)
  return "libjpeg-turbo " DCURVES_STR(LIBJPEG_TURBO_VERSION);
#else
  return "libjpeg " + std::to_string(JPEG_LIB_VERSION);
#endif
}

}  // namespace dcurves::image_detail
