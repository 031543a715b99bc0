// SPDX-License-Identifier: GPL-3.0-or-later
// The "oiio" plugin (dcurves-oiio.so): every image format that is not built
// in, through OpenImageIO. Loaded by image_io.cpp on first use only.
#include <dcurves/core/plugin.h>

#include "codecs.h"

#include <OpenImageIO/filesystem.h>
#include <cerrno>
#include <cstring>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/strutil.h>

namespace dcurves::image_detail {

namespace {

Result<Image> read_with(OIIO::ImageInput& in, const std::string& what, const ImageReadOptions& o) {
  const OIIO::ImageSpec& spec = in.spec();
  if (spec.nchannels <= 0)
    return make_error(ErrorCode::Invalid, what + ": the image has no channels");
  if (Status s = check_read_size(spec.width, spec.height, o, what); !s) return s.error();
  const int nch = std::min(spec.nchannels, 4);
  const std::size_t npx = std::size_t(spec.width) * spec.height;
  std::vector<float> raw(npx * nch);
  if (!in.read_image(0, 0, 0, nch, OIIO::TypeDesc::FLOAT, raw.data()))
    return make_error(ErrorCode::Io, what + ": " + in.geterror());
  const std::string cs = spec.get_string_attribute("oiio:ColorSpace");
  const bool linear = spec.format.is_floating_point() &&
                      (cs.empty() || OIIO::Strutil::iequals(cs, "linear") ||
                       OIIO::Strutil::istarts_with(cs, "lin_") ||
                       OIIO::Strutil::iequals(cs, "scene_linear"));
  Image img;
  img.width = spec.width;
  img.height = spec.height;
  img.rgb.resize(npx * 3);
  for (std::size_t p = 0; p < npx; ++p) {
    float s[4];
    for (int c = 0; c < nch; ++c) s[c] = raw[p * nch + c];
    if (linear)
      for (int c = 0; c < (nch <= 2 ? 1 : 3); ++c) s[c] = linear_to_srgb(s[c]);
    store_rgb(s, nch, &img.rgb[3 * p], o.background);
  }
  return img;
}

Result<Image> plugin_read(const std::string& path, const std::uint8_t* data, std::size_t size,
                          const ImageReadOptions& o) {
  if (data) {
    OIIO::Filesystem::IOMemReader proxy(const_cast<std::uint8_t*>(data), size);
    // OpenImageIO picks readers by file name: try the ones that read memory.
    for (const char* name : {"memory.tif", "memory.exr", "memory.webp", "memory.bmp", "memory.gif",
                             "memory.hdr", "memory.tga", "memory.pnm"}) {
      proxy.seek(0);
      auto in = OIIO::ImageInput::open(name, nullptr, &proxy);
      if (!in) continue;
      auto r = read_with(*in, "image in memory", o);
      in->close();
      return r;
    }
    (void)OIIO::geterror();
    return make_error(ErrorCode::Io, "image bytes of an unknown format");
  }
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    std::string e = OIIO::geterror();
    return make_error(ErrorCode::Io, "cannot read the image: " + (e.empty() ? "unknown format" : e),
                      path);
  }
  auto r = read_with(*in, path, o);
  in->close();
  return r;
}

Status plugin_write(const Image& img, const std::string& file, const std::string& ext,
                    const ImageWriteOptions& o) {
  const bool flt = ext == ".exr" || ext == ".hdr";
  const OIIO::TypeDesc file_type = flt ? (o.bits == 32 || ext == ".hdr" ? OIIO::TypeDesc::FLOAT
                                                                        : OIIO::TypeDesc::HALF)
                                       : (o.bits == 16 ? OIIO::TypeDesc::UINT16 : OIIO::TypeDesc::UINT8);
  OIIO::ImageSpec spec(img.width, img.height, 3, file_type);
  if (flt) {
    spec.attribute("compression", "zip");
    spec.attribute("oiio:ColorSpace", "Linear");
  } else {
    // zlib level 2: about 4x faster than 6 and 10–20% larger on smooth images.
    spec.attribute("compression", "zip:2");
    spec.attribute("oiio:ColorSpace", "sRGB");
    spec.attribute("CompressionQuality", o.quality);
  }
  if (o.dpi > 0) {
    spec.attribute("ResolutionUnit", "in");
    spec.attribute("XResolution", float(o.dpi));
    spec.attribute("YResolution", float(o.dpi));
  }
  auto out = OIIO::ImageOutput::create(file);
  if (!out) return make_error(ErrorCode::Io, "no image writer for '" + ext + "': " + OIIO::geterror());
  if (!out->open(file, spec)) return make_error(ErrorCode::Io, out->geterror());
  const std::size_t n = img.rgb.size();
  bool ok;
  if (flt) {
    std::vector<float> px(n);
    for (std::size_t k = 0; k < n; ++k) px[k] = srgb_to_linear(img.rgb[k]);
    ok = out->write_image(OIIO::TypeDesc::FLOAT, px.data());
  } else if (o.bits == 16) {
    std::vector<std::uint16_t> px(n);
    for (std::size_t k = 0; k < n; ++k) px[k] = to_u16(img.rgb[k]);
    ok = out->write_image(OIIO::TypeDesc::UINT16, px.data());
  } else {
    std::vector<std::uint8_t> px(n);
    for (std::size_t k = 0; k < n; ++k) px[k] = to_u8(img.rgb[k]);
    ok = out->write_image(OIIO::TypeDesc::UINT8, px.data());
  }
  if (!ok) {
    std::string e = out->geterror();
    out->close();
    return make_error(ErrorCode::Io, e);
  }
  if (!out->close()) return make_error(ErrorCode::Io, out->geterror());
  return Ok{};
}

const char* plugin_version() {
  static const std::string v = "OpenImageIO " + std::string(OIIO_VERSION_STRING);
  return v.c_str();
}

// The streamed TIFF: rows gathered into one row of TIFF tiles, written
// with write_tiles() when it is full (the last one when the image ends).
struct TiffStream {
  std::unique_ptr<OIIO::ImageOutput> out;
  int w = 0, h = 0, bits = 8;
  int y0 = 0;                       // first row of the tile row being filled
  std::vector<std::uint8_t> rows;   // its rows so far
};

void* stream_open(const char* file, int width, int height, int bits, double dpi, std::string* error) {
  auto t = std::make_unique<TiffStream>();
  t->w = width, t->h = height, t->bits = bits;
  OIIO::ImageSpec spec(width, height, 3, bits == 16 ? OIIO::TypeDesc::UINT16 : OIIO::TypeDesc::UINT8);
  spec.tile_width = spec.tile_height = kStreamTiffTile;
  spec.tile_depth = 1;
  spec.attribute("compression", "zip:2");
  spec.attribute("oiio:ColorSpace", "sRGB");
  // Classic TIFF offsets are 32-bit: BigTIFF once the raw pixels pass 2 GiB
  // (compressed data is smaller, but a noisy image need not be).
  if (double(width) * height * 3 * (bits / 8) > double(1u << 31)) spec.attribute("tiff:bigtiff", 1);
  if (dpi > 0) {
    spec.attribute("ResolutionUnit", "in");
    spec.attribute("XResolution", float(dpi));
    spec.attribute("YResolution", float(dpi));
  }
  t->out = OIIO::ImageOutput::create("x.tif");
  if (!t->out) {
    *error = "no TIFF writer: " + OIIO::geterror();
    return nullptr;
  }
  if (!t->out->supports("tiles")) {
    *error = "the TIFF writer does not write tiles";
    return nullptr;
  }
  if (!t->out->open(file, spec)) {
    *error = t->out->geterror();
    return nullptr;
  }
  return t.release();
}

bool flush_tiles(TiffStream& t, std::string* error) {
  const std::size_t row = std::size_t(t.w) * 3 * (t.bits / 8);
  const int n = int(t.rows.size() / row);
  if (n == 0) return true;
  const OIIO::TypeDesc type = t.bits == 16 ? OIIO::TypeDesc::UINT16 : OIIO::TypeDesc::UINT8;
  errno = 0;
  if (!t.out->write_tiles(0, t.w, t.y0, t.y0 + n, 0, 1, type, t.rows.data())) {
    const int e = errno;  // libtiff's message omits the system's (a full disk)
    *error = t.out->geterror();
    if (error->empty()) *error = "TIFF tile write failed";
    if (e) *error += std::string(": ") + std::strerror(e);
    return false;
  }
  t.y0 += n;
  t.rows.clear();
  return true;
}

bool stream_rows(void* handle, const void* data, int y0, int n, std::string* error) {
  auto& t = *static_cast<TiffStream*>(handle);
  const std::size_t row = std::size_t(t.w) * 3 * (t.bits / 8);
  if (y0 != t.y0 + int(t.rows.size() / row)) {
    *error = "TIFF stream: rows out of order";
    return false;
  }
  const auto* p = static_cast<const std::uint8_t*>(data);
  for (int i = 0; i < n; ++i) {
    t.rows.insert(t.rows.end(), p + row * i, p + row * (i + 1));
    const int held = int(t.rows.size() / row);
    if ((held == kStreamTiffTile || t.y0 + held == t.h) && !flush_tiles(t, error)) return false;
  }
  return true;
}

bool stream_close(void* handle, bool ok, std::string* error) {
  std::unique_ptr<TiffStream> t(static_cast<TiffStream*>(handle));
  if (!ok) {
    t->out->close();
    (void)t->out->geterror();
    return true;
  }
  if (!flush_tiles(*t, error)) {
    t->out->close();
    return false;
  }
  if (!t->out->close()) {
    *error = t->out->geterror();
    if (error->empty()) *error = "TIFF close failed";
    return false;
  }
  return true;
}

const OiioPlugin kPlugin{plugin_read, plugin_write, plugin_version};
const OiioStream kStream{stream_open, stream_rows, stream_close};

}  // namespace

}  // namespace dcurves::image_detail

DCURVES_DEFINE_PLUGIN_ABI()

extern "C" __attribute__((visibility("default"))) const dcurves::image_detail::OiioPlugin*
dcurves_oiio_plugin_v1() {
  return &dcurves::image_detail::kPlugin;
}

extern "C" __attribute__((visibility("default"))) const dcurves::image_detail::OiioStream*
dcurves_oiio_stream_v1() {
  return &dcurves::image_detail::kStream;
}
