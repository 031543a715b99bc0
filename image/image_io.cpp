// SPDX-License-Identifier: GPL-3.0-or-later
// Image files: one table of formats, one dispatcher (built-in PNG and JPEG,
// the OpenImageIO plugin for the rest), atomic writes.
#include <dcurves/core/file.h>
#include <dcurves/core/plugin.h>
#include <dcurves/image/image_io.h>

#include "codecs.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sys/stat.h>

namespace dcurves {

namespace fs = std::filesystem;
using namespace image_detail;


namespace {

const PluginInfo kOiio{"oiio", "libopenimageio2.4 (Debian), or build dcurves with OpenImageIO"};

std::string lower_ext(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

Result<const OiioPlugin*> oiio() {
  auto h = load_plugin(kOiio);
  if (!h) return h.error();
  auto f = plugin_symbol(*h, "dcurves_oiio_plugin_v1", kOiio);
  if (!f) return f.error();
  return reinterpret_cast<DcurvesOiioPluginFn>(*f)();
}

bool is_png(const std::uint8_t* d, std::size_t n) {
  return n >= 8 && std::memcmp(d, "\x89PNG\r\n\x1a\n", 8) == 0;
}
bool is_jpeg(const std::uint8_t* d, std::size_t n) {
  return n >= 3 && d[0] == 0xff && d[1] == 0xd8 && d[2] == 0xff;
}

Result<Image> decode(const std::uint8_t* data, std::size_t size, const std::string& path,
                     const std::string& what, const ImageReadOptions& o, std::string& warning) {
  if (is_png(data, size)) return png_decode(data, size, o, what);
  if (is_jpeg(data, size)) return jpeg_decode(data, size, o, what, warning);
  auto p = oiio();
  if (!p) {
    Error e = p.error();
    e.message = what + ": not PNG or JPEG, and " + e.message;
    return e;
  }
  return (*p)->read(path, path.empty() ? data : nullptr, size, o);
}

}  // namespace

ImageCodec image_codec_for(const std::string& path) {
  const std::string e = lower_ext(path);
  for (const ImageOutputFormat& f : image_output_formats())
    if (e == f.ext) return f.codec;
  return ImageCodec::None;
}

const std::vector<ImageOutputFormat>& image_output_formats() {
  static const std::vector<ImageOutputFormat> table = {
      {".png", ImageCodec::Png, "8,16"},     {".jpg", ImageCodec::Jpeg, "8"},
      {".jpeg", ImageCodec::Jpeg, "8"},      {".tif", ImageCodec::Plugin, "8,16"},
      {".tiff", ImageCodec::Plugin, "8,16"}, {".exr", ImageCodec::Plugin, "16,32"},
      {".webp", ImageCodec::Plugin, "8"},    {".hdr", ImageCodec::Plugin, "32"},
      {".ppm", ImageCodec::Plugin, "8,16"},  {".pnm", ImageCodec::Plugin, "8,16"},
      {".bmp", ImageCodec::Plugin, "8"},     {".tga", ImageCodec::Plugin, "8"},
  };
  return table;
}

Status check_image_output(const std::string& path, const ImageWriteOptions& o) {
  const std::string ext = lower_ext(path);
  const auto& t = image_output_formats();
  auto it = std::find_if(t.begin(), t.end(), [&](const ImageOutputFormat& f) { return ext == f.ext; });
  if (it == t.end()) {
    std::string list;
    for (const ImageOutputFormat& f : t) list += (list.empty() ? "" : ", ") + std::string(f.ext);
    return make_error(ErrorCode::Argument, "unknown image extension '" + ext + "' (use " + list + ")");
  }
  // Float formats take 8, the default, as their default depth (EXR half, HDR float).
  std::string accepted = it->bits;
  const bool floaty = ext == ".exr" || ext == ".hdr";
  const std::string b = std::to_string(o.bits);
  bool ok = (floaty && o.bits == 8);
  for (std::size_t a = 0; a <= accepted.size() && !ok;) {
    std::size_t c = accepted.find(',', a);
    if (c == std::string::npos) c = accepted.size();
    ok = accepted.substr(a, c - a) == b;
    a = c + 1;
  }
  if (!ok)
    return make_error(ErrorCode::Argument, ext + " output takes " + accepted + " bits, not " + b);
  if (o.quality < 1 || o.quality > 100)
    return make_error(ErrorCode::Argument, "quality must be 1–100, not " + std::to_string(o.quality));
  if (o.png_level < 0 || o.png_level > 9)
    return make_error(ErrorCode::Argument, "PNG level must be 0–9");
  return Ok{};
}

std::string image_library_versions() {
  return image_detail::png_library_versions() + ", " + image_detail::jpeg_library_version();
}

Status write_image(const Image& img, const std::string& path, const ImageWriteOptions& o) {
  if (Status s = check_image(img); !s) return s;
  if (Status s = check_image_output(path, o); !s) return s;
  const ImageCodec codec = image_codec_for(path);
  const OiioPlugin* plugin = nullptr;
  if (codec == ImageCodec::Plugin) {
    auto p = oiio();
    if (!p) {
      Error e = p.error();
      e.message = "cannot write " + lower_ext(path) + ": " + e.message;
      e.file = path;
      return e;
    }
    plugin = *p;
  }
  FileWriteOptions fo;
  fo.force = o.force;
  auto file = AtomicFile::create(path, fo, lower_ext(path));
  if (!file) return file.error();
  auto fail = [&](const Error& e) -> Status {
    file->discard();
    return make_error(e.code, "cannot write '" + path + "': " + e.message, path);
  };
  if (codec == ImageCodec::Png) {
    Status s = png_encode(img, o.bits, o.png_level,
                          [&](const void* d, std::size_t n) { return file->write(d, n); }, o.dpi);
    if (!s) return fail(s.error());
  } else if (codec == ImageCodec::Jpeg) {
    auto bytes = jpeg_encode(img, o.quality, o.dpi);
    if (!bytes) return fail(bytes.error());
    if (Status s = file->write(bytes->data(), bytes->size()); !s) return fail(s.error());
  } else {
    // OpenImageIO writes the temporary file by name; commit() then reopens,
    // fsyncs and renames it.
    if (Status s = file->close_fd(); !s) return fail(s.error());
    if (Status s = plugin->write(img, file->temp_path(), lower_ext(path), o); !s)
      return fail(s.error());
  }
  if (Status s = file->commit(); !s) return fail(s.error());
  return Ok{};
}

Result<Image> read_image_with_warning(const std::string& path, std::string& warning,
                                      const ImageReadOptions& o) {
  warning.clear();
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return make_error(ErrorCode::Io, "no such image file", path);
  if (S_ISDIR(st.st_mode)) return make_error(ErrorCode::Io, "is a directory, not an image", path);
  // The magic number picks the codec; only PNG and JPEG are read whole
  // here (compressed data beyond 1 GiB does not fit the pixel limits
  // anyway), other formats are opened by name by the plugin.
  std::uint8_t magic[8] = {};
  std::size_t got = 0;
  if (std::FILE* f = std::fopen(path.c_str(), "rb")) {
    got = std::fread(magic, 1, sizeof magic, f);
    std::fclose(f);
  } else {
    return make_error(ErrorCode::Io, std::string("cannot open: ") + std::strerror(errno), path);
  }
  if (got == 0) return make_error(ErrorCode::Io, "the image file is empty", path);
  const bool builtin = is_png(magic, got) || is_jpeg(magic, got);
  std::string bytes;
  if (builtin) {
    auto b = read_file(path, std::size_t(1) << 30);
    if (!b) return b.error();
    bytes = std::move(*b);
  }
  const auto* d = reinterpret_cast<const std::uint8_t*>(bytes.data());
  auto r = builtin ? decode(d, bytes.size(), {}, path, o, warning)
                   : decode(magic, got, path, path, o, warning);
  if (!r) {
    Error e = r.error();
    if (e.file.empty()) e.file = path;
    // The path is already the error's file: drop the "path: " prefix.
    if (e.message.rfind(path + ": ", 0) == 0) e.message.erase(0, path.size() + 2);
    return e;
  }
  return r;
}

Result<Image> read_image(const std::string& path, const ImageReadOptions& o) {
  std::string warning;
  return read_image_with_warning(path, warning, o);
}

Result<Image> decode_image(const std::uint8_t* data, std::size_t size, const ImageReadOptions& o) {
  if (!data || size == 0) return make_error(ErrorCode::Invalid, "empty image buffer");
  std::string warning;
  return decode(data, size, {}, "image in memory", o, warning);
}

Result<std::vector<std::uint8_t>> encode_png(const Image& img, int bits, int level) {
  if (Status s = check_image(img); !s) return s.error();
  if (bits != 8 && bits != 16) return make_error(ErrorCode::Argument, "PNG takes 8 or 16 bits");
  std::vector<std::uint8_t> out;
  Status s = png_encode(img, bits, level, [&](const void* d, std::size_t n) -> Status {
    const auto* p = static_cast<const std::uint8_t*>(d);
    out.insert(out.end(), p, p + n);
    return Ok{};
  });
  if (!s) return s.error();
  return out;
}

Result<std::vector<std::uint8_t>> encode_jpeg(const Image& img, int quality) {
  if (Status s = check_image(img); !s) return s.error();
  return jpeg_encode(img, quality);
}

}  // namespace dcurves
