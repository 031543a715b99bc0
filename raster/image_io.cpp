// SPDX-License-Identifier: GPL-3.0-or-later
// Image input and output through OpenImageIO (the project's one image I/O library):
// PNG and TIFF store sRGB-encoded values, round(clamp(v)·(2^bits−1)); EXR
// stores linear values (sRGB EOTF applied), half or float. Files are written
// to a temporary name in the target's folder (same extension, so OpenImageIO
// picks the same format), then renamed: a failure leaves no partial file.
#include <dcurves/raster/render.h>
#include <dcurves/format/io.h>

#include "grid.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/strutil.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <random>
#include <system_error>
#include <unistd.h>

namespace dcurves {

namespace {

namespace fs = std::filesystem;

// zlib level for PNG and TIFF: 2 is about 4x faster than OpenImageIO's
// default 6 and, on smooth diffusion-curve images, 10–20% larger.
constexpr int kZlibLevel = 2;

std::string lower_ext(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

float srgb_to_linear(float v) {
  const float a = std::fabs(v);
  const float l = a <= 0.04045f ? a / 12.92f : std::pow((a + 0.055f) / 1.055f, 2.4f);
  return std::copysign(l, v);
}

Status check_image(const Image& img) {
  if (img.width <= 0 || img.height <= 0 ||
      img.rgb.size() != std::size_t(img.width) * img.height * 3)
    return make_error(ErrorCode::Argument, "image is empty or its buffer has the wrong size");
  return Ok{};
}

// The pixels in the file's sample type: quantized here (so rounding is ours
// and exact), or linear floats for EXR.
// Not zeroed on resize (BigVector): convert() writes every sample.
struct Pixels {
  OIIO::TypeDesc type;
  raster::BigVector<std::uint8_t> u8;
  raster::BigVector<std::uint16_t> u16;
  raster::BigVector<float> f32;
  const void* data() const {
    return type == OIIO::TypeDesc::UINT8    ? static_cast<const void*>(u8.data())
           : type == OIIO::TypeDesc::UINT16 ? static_cast<const void*>(u16.data())
                                            : static_cast<const void*>(f32.data());
  }
};

Pixels convert(const Image& img, bool exr, int bits) {
  Pixels p;
  const std::size_t n = img.rgb.size();
  if (exr) {
    p.type = OIIO::TypeDesc::FLOAT;
    p.f32.resize(n);
    for (std::size_t k = 0; k < n; ++k) p.f32[k] = srgb_to_linear(img.rgb[k]);
  } else if (bits == 16) {
    p.type = OIIO::TypeDesc::UINT16;
    p.u16.resize(n);
    for (std::size_t k = 0; k < n; ++k)
      p.u16[k] = std::uint16_t(std::clamp(double(img.rgb[k]), 0.0, 1.0) * 65535 + 0.5);
  } else {
    p.type = OIIO::TypeDesc::UINT8;
    p.u8.resize(n);
    for (std::size_t k = 0; k < n; ++k)
      p.u8[k] = std::uint8_t(std::clamp(double(img.rgb[k]), 0.0, 1.0) * 255 + 0.5);
  }
  return p;
}

OIIO::ImageSpec make_spec(const Image& img, const std::string& ext, int bits) {
  const bool exr = ext == ".exr";
  OIIO::TypeDesc file_type = exr ? (bits == 32 ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::HALF)
                                 : (bits == 16 ? OIIO::TypeDesc::UINT16 : OIIO::TypeDesc::UINT8);
  OIIO::ImageSpec spec(img.width, img.height, 3, file_type);
  spec.attribute("png:compressionLevel", kZlibLevel);
  if (exr) {
    spec.attribute("compression", "zip");
    spec.attribute("oiio:ColorSpace", "Linear");
  } else {
    spec.attribute("compression", ext == ".png" ? "zip" : "zip:2");
    spec.attribute("oiio:ColorSpace", "sRGB");
  }
  return spec;
}

// Writes to `name` (its extension selects the format), or into `proxy`.
Status write_with_oiio(const Image& img, const std::string& name, const std::string& ext, int bits,
                       OIIO::Filesystem::IOProxy* proxy) {
  OIIO::ImageSpec spec = make_spec(img, ext, bits);
  if (proxy) spec.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
  auto out = OIIO::ImageOutput::create(name);
  if (!out) return make_error(ErrorCode::Io, "no image writer for '" + ext + "': " + OIIO::geterror());
  if (!out->open(name, spec)) return make_error(ErrorCode::Io, out->geterror());
  const Pixels px = convert(img, ext == ".exr", bits);
  if (!out->write_image(px.type, px.data())) {
    std::string e = out->geterror();
    out->close();
    return make_error(ErrorCode::Io, e);
  }
  if (!out->close()) return make_error(ErrorCode::Io, out->geterror());
  return Ok{};
}

}  // namespace

Status write_image(const Image& img, const std::string& path, const ImageWriteOptions& o) {
  if (Status s = check_image(img); !s) return s;
  const std::string ext = lower_ext(path);
  int bits = o.bits;
  if (ext == ".png" || ext == ".tif" || ext == ".tiff") {
    if (bits != 8 && bits != 16)
      return make_error(ErrorCode::Argument, ext + " output takes 8 or 16 bits, not " + std::to_string(bits));
  } else if (ext == ".exr") {
    // 8, the default of ImageWriteOptions, means half.
    if (bits != 8 && bits != 16 && bits != 32)
      return make_error(ErrorCode::Argument, "EXR output takes 16 (half) or 32 (float) bits");
  } else {
    return make_error(ErrorCode::Argument,
                      "unknown image extension '" + ext + "' (use .png, .tif, .tiff or .exr)");
  }
  // The temporary file keeps the extension, so OpenImageIO picks the same
  // format; AtomicFile keeps the replaced file's mode, owner and links.
  FileWriteOptions fo;
  fo.force = o.force;
  auto tmp = AtomicFile::create(path, fo, ext);
  if (!tmp) return tmp.error();
  if (Status s = tmp->close_fd(); !s) return s;
  Status s = write_with_oiio(img, tmp->temp_path(), ext, bits, nullptr);
  if (!s) return make_error(ErrorCode::Io, "cannot write '" + path + "': " + s.error().message, path);
  return tmp->commit();
}

Result<std::vector<std::uint8_t>> encode_png(const Image& img, int bits) {
  if (Status s = check_image(img); !s) return s.error();
  if (bits != 8 && bits != 16) return make_error(ErrorCode::Argument, "PNG takes 8 or 16 bits");
  std::vector<unsigned char> buf;
  OIIO::Filesystem::IOVecOutput proxy(buf);
  if (Status s = write_with_oiio(img, "preview.png", ".png", bits, &proxy); !s) return s.error();
  return std::vector<std::uint8_t>(buf.begin(), buf.end());
}

// ---- Reading ----------------------------------------------------------------

namespace {

float linear_to_srgb(float v) {
  const float a = std::fabs(v);
  const float e = a <= 0.0031308f ? a * 12.92f : 1.055f * std::pow(a, 1.0f / 2.4f) - 0.055f;
  return std::copysign(e, v);
}

// A file name whose extension tells OpenImageIO the format of bytes in
// memory (it picks readers by extension), from their magic number.
const char* sniff_name(const std::uint8_t* d, std::size_t n) {
  auto starts = [&](const char* m, std::size_t k) { return n >= k && std::memcmp(d, m, k) == 0; };
  if (starts("\x89PNG", 4)) return "memory.png";
  if (starts("\xff\xd8\xff", 3)) return "memory.jpg";
  if (starts("II*\0", 4) || starts("MM\0*", 4)) return "memory.tif";
  if (starts("\x76\x2f\x31\x01", 4)) return "memory.exr";
  if (starts("GIF8", 4)) return "memory.gif";
  if (starts("BM", 2)) return "memory.bmp";
  if (n >= 12 && std::memcmp(d, "RIFF", 4) == 0 && std::memcmp(d + 8, "WEBP", 4) == 0)
    return "memory.webp";
  return nullptr;
}

Result<Image> read_with(OIIO::ImageInput& in, const std::string& what, const ImageReadOptions& o) {
  const OIIO::ImageSpec& spec = in.spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0)
    return make_error(ErrorCode::Invalid, what + ": the image is empty (" + std::to_string(spec.width) +
                                              "x" + std::to_string(spec.height) + ")");
  if (spec.width > o.max_side || spec.height > o.max_side ||
      static_cast<long long>(spec.width) * spec.height > o.max_pixels)
    return make_error(ErrorCode::Limit, what + ": " + std::to_string(spec.width) + "x" +
                                            std::to_string(spec.height) +
                                            " is beyond the limit (" + std::to_string(o.max_side) +
                                            " px a side, " + std::to_string(o.max_pixels) +
                                            " px in all)");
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
  const bool has_alpha = nch == 2 || nch == 4;
  for (std::size_t p = 0; p < npx; ++p) {
    const float* s = raw.data() + p * nch;
    float rgb[3];
    if (nch <= 2) rgb[0] = rgb[1] = rgb[2] = s[0];
    else rgb[0] = s[0], rgb[1] = s[1], rgb[2] = s[2];
    if (linear)
      for (float& v : rgb) v = linear_to_srgb(v);
    if (has_alpha) {
      // Composite over white in the encoded values (what viewers show).
      const float a = std::clamp(s[nch - 1], 0.0f, 1.0f);
      for (float& v : rgb) v = v * a + (1 - a);
    }
    for (int c = 0; c < 3; ++c) {
      const float v = rgb[c];
      img.rgb[p * 3 + c] = std::isfinite(v) ? std::clamp(v, 0.0f, 1.0f) : 0.0f;
    }
  }
  return img;
}

}  // namespace

Result<Image> read_image(const std::string& path, const ImageReadOptions& o) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    return make_error(ErrorCode::Io, "no such image file", path);
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    std::string e = OIIO::geterror();
    return make_error(ErrorCode::Io, "cannot read the image: " + (e.empty() ? "unknown format" : e), path);
  }
  auto r = read_with(*in, path, o);
  in->close();
  if (!r) {
    Error e = r.error();
    e.file = path;
    return e;
  }
  return r;
}

Result<Image> decode_image(const std::uint8_t* data, std::size_t size, const ImageReadOptions& o) {
  if (!data || size == 0) return make_error(ErrorCode::Invalid, "empty image buffer");
  const char* name = sniff_name(data, size);
  if (!name) return make_error(ErrorCode::Io, "image bytes of an unknown format");
  OIIO::Filesystem::IOMemReader proxy(const_cast<std::uint8_t*>(data), size);
  auto in = OIIO::ImageInput::open(name, nullptr, &proxy);
  if (!in) return make_error(ErrorCode::Io, "cannot decode the image: " + OIIO::geterror());
  auto r = read_with(*in, "image in memory", o);
  in->close();
  return r;
}

}  // namespace dcurves
