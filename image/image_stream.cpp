// SPDX-License-Identifier: GPL-3.0-or-later
// Streamed image files (image_stream.h): tiles gathered into full-width
// bands, each band encoded when complete (PNG row by row through libspng's
// progressive encoder, TIFF tiles through the OpenImageIO plugin, Deep Zoom
// tiles as PNG files).
#include <dcurves/core/file.h>
#include <dcurves/core/plugin.h>
#include <dcurves/image/image_stream.h>

#include "codecs.h"

#include <spng.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <optional>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

namespace dcurves {

namespace fs = std::filesystem;
using namespace image_detail;

namespace {

// Full-width rows [y0, y0+n), quantized, 3 samples a pixel.
using RowSink = std::function<Status(const void* rows, int y0, int n)>;

// Gathers the rectangles of one band; hands its rows on when complete.
class BandBuffer {
 public:
  BandBuffer(int w, int h, int bytes) : w_(w), h_(h), bytes_(bytes) {}

  Status write(const Image& t, int x0, int y0, const RowSink& sink) {
    if (t.width <= 0 || t.height <= 0 || t.rgb.size() != std::size_t(t.width) * t.height * 3)
      return make_error(ErrorCode::Argument, "stream writer: empty tile or wrong buffer size");
    if (x0 < 0 || y0 < 0 || x0 + t.width > w_ || y0 + t.height > h_)
      return make_error(ErrorCode::Argument, "stream writer: tile " + rect(t, x0, y0) + " outside the " +
                                                 std::to_string(w_) + "x" + std::to_string(h_) + " image");
    if (band_h_ == 0) {
      if (y0 != next_y_)
        return make_error(ErrorCode::Argument, "stream writer: tile " + rect(t, x0, y0) +
                                                   " does not start the next band (row " +
                                                   std::to_string(next_y_) + ")");
      band_h_ = t.height;
      covered_.assign(std::size_t(w_), 0);
      done_ = 0;
      rows_.assign(std::size_t(w_) * band_h_ * 3 * bytes_, 0);
    } else if (y0 != next_y_ || t.height != band_h_) {
      return make_error(ErrorCode::Argument, "stream writer: tile " + rect(t, x0, y0) + " is not in the band of rows " +
                                                 std::to_string(next_y_) + ".." + std::to_string(next_y_ + band_h_));
    }
    for (int x = x0; x < x0 + t.width; ++x)
      if (covered_[std::size_t(x)])
        return make_error(ErrorCode::Argument, "stream writer: tile " + rect(t, x0, y0) + " overlaps another");
    std::fill(covered_.begin() + x0, covered_.begin() + x0 + t.width, char(1));
    for (int i = 0; i < t.height; ++i) {
      const float* src = &t.rgb[std::size_t(i) * t.width * 3];
      const std::size_t at = (std::size_t(i) * w_ + x0) * 3;
      const std::size_t n = std::size_t(t.width) * 3;
      if (bytes_ == 1) {
        std::uint8_t* d = rows_.data() + at;
        for (std::size_t k = 0; k < n; ++k) d[k] = to_u8(src[k]);
      } else {
        auto* d = reinterpret_cast<std::uint16_t*>(rows_.data()) + at;
        for (std::size_t k = 0; k < n; ++k) d[k] = to_u16(src[k]);
      }
    }
    done_ += t.width;
    if (done_ < w_) return Ok{};
    const int y = next_y_, n = band_h_;
    next_y_ += band_h_;
    band_h_ = 0;
    Status s = sink(rows_.data(), y, n);
    rows_.clear();
    rows_.shrink_to_fit();
    return s;
  }
  bool complete() const { return next_y_ == h_ && band_h_ == 0; }
  int next_row() const { return next_y_; }

 private:
  static std::string rect(const Image& t, int x0, int y0) {
    return std::to_string(t.width) + "x" + std::to_string(t.height) + "+" + std::to_string(x0) + "+" +
           std::to_string(y0);
  }
  int w_, h_, bytes_;
  int next_y_ = 0, band_h_ = 0, done_ = 0;
  std::vector<char> covered_;
  std::vector<std::uint8_t> rows_;
};

const PluginInfo kOiio{"oiio", "libopenimageio2.4 (Debian), or build dcurves with OpenImageIO"};

Result<const OiioStream*> oiio_stream() {
  auto h = load_plugin(kOiio);
  if (!h) return h.error();
  auto f = plugin_symbol(*h, "dcurves_oiio_stream_v1", kOiio);
  if (!f) return f.error();
  return reinterpret_cast<DcurvesOiioStreamFn>(*f)();
}

std::string lower_ext(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

std::error_code& ec_ignore() {
  static thread_local std::error_code ec;
  return ec;
}

struct SpngFree {
  void operator()(spng_ctx* c) const { spng_ctx_free(c); }
};

}  // namespace

struct ImageStreamWriter::Impl {
  std::string path;
  int w = 0, h = 0, bits = 8;
  std::optional<AtomicFile> file;
  BandBuffer band{0, 0, 1};
  // PNG
  std::unique_ptr<spng_ctx, SpngFree> png;
  Status io = Ok{};  // the stream callback's first failure
  // TIFF
  const OiioStream* tiff = nullptr;
  void* tiff_handle = nullptr;
  bool failed = false;

  ~Impl() { discard(); }
  void discard() {
    if (tiff_handle) {
      std::string ignored;
      tiff->close(tiff_handle, false, &ignored);
      tiff_handle = nullptr;
    }
    png.reset();
    if (file) file->discard();
    file.reset();
  }
  Status fail(const Error& e) {
    failed = true;
    discard();
    if (e.message.rfind("cannot write", 0) == 0) return make_error(e.code, e.message, path);
    return make_error(e.code, "cannot write '" + path + "': " + e.message, path);
  }

  static int png_write_fn(spng_ctx*, void* user, void* data, std::size_t n) {
    auto* self = static_cast<Impl*>(user);
    if (!self->io) return SPNG_IO_ERROR;
    Status s = self->file->write(data, n);
    if (!s) {
      self->io = s;
      return SPNG_IO_ERROR;
    }
    return 0;
  }
  Status png_error(int r, const char* what) {
    if (!io) return fail(io.error());
    return fail(make_error(ErrorCode::Io, std::string("PNG encoder (") + what + "): " + spng_strerror(r)));
  }

  Status rows(const void* data, int y0, int n) {
    const std::size_t row = std::size_t(w) * 3 * (bits / 8);
    if (png) {
      for (int i = 0; i < n; ++i) {
        const int r = spng_encode_row(png.get(), static_cast<const std::uint8_t*>(data) + row * i, row);
        const bool last = y0 + i + 1 == h;
        if (r != 0 && !(last && r == SPNG_EOI)) return png_error(r, "row");
      }
      return Ok{};
    }
    std::string err;
    if (!tiff->rows(tiff_handle, data, y0, n, &err)) return fail(make_error(ErrorCode::Io, err));
    return Ok{};
  }
};

ImageStreamWriter::ImageStreamWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ImageStreamWriter::~ImageStreamWriter() = default;
int ImageStreamWriter::width() const { return impl_->w; }
int ImageStreamWriter::height() const { return impl_->h; }

Result<std::unique_ptr<ImageStreamWriter>> ImageStreamWriter::create(const std::string& path, int width, int height,
                                                                     const ImageWriteOptions& o) {
  const std::string ext = lower_ext(path);
  if (ext != ".png" && ext != ".tif" && ext != ".tiff")
    return make_error(ErrorCode::Argument, "a streamed image is .png, .tif or .tiff, not '" + ext + "'", path);
  if (o.bits != 8 && o.bits != 16)
    return make_error(ErrorCode::Argument, ext + " output takes 8 or 16 bits, not " + std::to_string(o.bits), path);
  if (width <= 0 || height <= 0 || width > (1 << 20) || height > (1 << 20))
    return make_error(ErrorCode::Argument, "stream writer: bad image size " + std::to_string(width) + "x" +
                                               std::to_string(height), path);
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->w = width;
  impl->h = height;
  impl->bits = o.bits;
  impl->band = BandBuffer(width, height, o.bits / 8);
  if (ext != ".png") {
    auto p = oiio_stream();
    if (!p) {
      Error e = p.error();
      e.message = "cannot write " + ext + ": " + e.message;
      e.file = path;
      return e;
    }
    impl->tiff = *p;
  }
  FileWriteOptions fo;
  fo.force = o.force;
  auto file = AtomicFile::create(path, fo, ext);
  if (!file) return file.error();
  impl->file.emplace(std::move(*file));
  Impl* im = impl.get();
  if (im->tiff) {
    if (Status s = im->file->close_fd(); !s) return im->fail(s.error()).error();
    std::string err;
    im->tiff_handle = im->tiff->open(im->file->temp_path().c_str(), width, height, o.bits, o.dpi, &err);
    if (!im->tiff_handle) return im->fail(make_error(ErrorCode::Io, err)).error();
  } else {
    im->png.reset(spng_ctx_new(SPNG_CTX_ENCODER));
    if (!im->png) throw std::bad_alloc();
    spng_ctx* c = im->png.get();
    spng_ihdr ihdr{};
    ihdr.width = std::uint32_t(width);
    ihdr.height = std::uint32_t(height);
    ihdr.bit_depth = std::uint8_t(o.bits);
    ihdr.color_type = SPNG_COLOR_TYPE_TRUECOLOR;
    int r = spng_set_png_stream(c, &Impl::png_write_fn, im);
    if (!r) r = spng_set_ihdr(c, &ihdr);
    if (!r) r = spng_set_srgb(c, 0);
    if (!r && o.dpi > 0) {
      const double ppm = std::min(o.dpi / 0.0254 + 0.5, 2147483647.0);
      spng_phys phys{std::uint32_t(ppm), std::uint32_t(ppm), 1};
      r = spng_set_phys(c, &phys);
    }
    // The in-memory writer's settings: zlib level png_level (1: Z_RLE), Paeth.
    if (!r) r = spng_set_option(c, SPNG_IMG_COMPRESSION_LEVEL, o.png_level);
    if (!r) r = spng_set_option(c, SPNG_IMG_COMPRESSION_STRATEGY, o.png_level == 1 ? Z_RLE : Z_DEFAULT_STRATEGY);
    if (!r) r = spng_set_option(c, SPNG_FILTER_CHOICE, SPNG_FILTER_CHOICE_PAETH);
    if (!r) r = spng_encode_image(c, nullptr, 0, SPNG_FMT_PNG, SPNG_ENCODE_PROGRESSIVE | SPNG_ENCODE_FINALIZE);
    if (r) return im->png_error(r, "header").error();
  }
  return std::unique_ptr<ImageStreamWriter>(new ImageStreamWriter(std::move(impl)));
}

Status ImageStreamWriter::write(const Image& tile, int x0, int y0) {
  Impl& m = *impl_;
  if (m.failed || !m.file) return make_error(ErrorCode::Argument, "stream writer: already failed or finished", m.path);
  Status s = m.band.write(tile, x0, y0, [&](const void* d, int y, int n) { return m.rows(d, y, n); });
  if (!s && !m.failed) m.discard(), m.failed = true;
  return s;
}

Status ImageStreamWriter::commit() {
  Impl& m = *impl_;
  if (m.failed || !m.file) return make_error(ErrorCode::Argument, "stream writer: already failed or finished", m.path);
  if (!m.band.complete())
    return m.fail(make_error(ErrorCode::Argument, "stream writer: rows from " + std::to_string(m.band.next_row()) +
                                                      " on were never written"));
  if (m.png) {
    m.png.reset();  // the encoder wrote IEND with the last row
    if (!m.io) return m.fail(m.io.error());
  } else {
    std::string err;
    void* h = m.tiff_handle;
    m.tiff_handle = nullptr;
    if (!m.tiff->close(h, true, &err)) return m.fail(make_error(ErrorCode::Io, err));
  }
  Status s = m.file->commit();
  m.file.reset();
  if (!s) return m.fail(s.error());
  return Ok{};
}

void ImageStreamWriter::discard() { impl_->discard(); }

// ---- Deep Zoom -----------------------------------------------------------

std::vector<DeepZoomLevel> deep_zoom_levels(int width, int height) {
  std::vector<DeepZoomLevel> levels;
  if (width <= 0 || height <= 0) return levels;
  int max_level = 0;
  while ((1LL << max_level) < std::max(width, height)) ++max_level;
  for (int l = 0; l <= max_level; ++l) {
    const long long d = 1LL << (max_level - l);
    levels.push_back({l, int((width + d - 1) / d), int((height + d - 1) / d)});
  }
  return levels;
}

std::string deep_zoom_xml(int width, int height, const DeepZoomOptions& o) {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<Image TileSize=\"" << o.tile_size << "\" Overlap=\"" << o.overlap
    << "\" Format=\"png\" xmlns=\"http://schemas.microsoft.com/deepzoom/2008\">\n"
    << "  <Size Width=\"" << width << "\" Height=\"" << height << "\"/>\n"
    << "</Image>\n";
  return x.str();
}

namespace {

Status write_plain_file(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return make_error(ErrorCode::Io, std::string("cannot create: ") + std::strerror(errno), path);
  const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  const int e1 = errno;
  const bool closed = std::fclose(f) == 0;
  if (!ok || !closed)
    return make_error(ErrorCode::Io, std::strerror(ok ? errno : e1), path);
  return Ok{};
}

}  // namespace

struct DeepZoomWriter::Impl {
  std::string path, files_name, temp_dir, temp_dir_was;
  int w = 0, h = 0;
  bool force = false, failed = false, committed = false;
  DeepZoomOptions o;
  std::vector<DeepZoomLevel> levels;
  std::vector<char> done;
  std::vector<int> slots;
  // The current level.
  int level = -1;
  std::optional<BandBuffer> band;
  int tile_row = 0;         // the next row of tiles to cut
  int buf_y0 = 0;           // the first row held in buf
  std::vector<std::uint8_t> buf;  // full-width 8-bit rows from buf_y0 on

  ~Impl() { discard(); }
  void discard() {
    for (int s : slots) unregister_temp_path(s);
    slots.clear();
    if (!temp_dir.empty() && !committed) {
      std::error_code ec;
      fs::remove_all(temp_dir, ec);
    }
    temp_dir.clear();
  }
  Status fail(const Error& e) {
    failed = true;
    discard();
    // A tile's name in the temporary folder means little: name it by level.
    std::string m = e.message;
    if (!e.file.empty() && !temp_dir_was.empty() && e.file.rfind(temp_dir_was, 0) == 0)
      m = "tile " + e.file.substr(temp_dir_was.size() + 1) + ": " + m;
    return make_error(e.code, "cannot write '" + path + "': " + m, path);
  }

  // Cuts every row of tiles whose rows are all in buf.
  Status cut(bool end) {
    const DeepZoomLevel& L = levels[std::size_t(level)];
    const int ts = o.tile_size, ov = o.overlap;
    const int held = int(buf.size() / (std::size_t(L.width) * 3));
    const int rows = (L.height + ts - 1) / ts, cols = (L.width + ts - 1) / ts;
    while (tile_row < rows) {
      const int y0 = std::max(0, tile_row * ts - ov), y1 = std::min(L.height, (tile_row + 1) * ts + ov);
      if (buf_y0 + held < y1 && !end) break;
      for (int c = 0; c < cols; ++c) {
        const int x0 = std::max(0, c * ts - ov), x1 = std::min(L.width, (c + 1) * ts + ov);
        Image t;
        t.width = x1 - x0;
        t.height = y1 - y0;
        t.rgb.resize(std::size_t(t.width) * t.height * 3);
        for (int i = 0; i < t.height; ++i) {
          const std::uint8_t* s = buf.data() + (std::size_t(y0 + i - buf_y0) * L.width + x0) * 3;
          float* d = &t.rgb[std::size_t(i) * t.width * 3];
          for (int k = 0; k < t.width * 3; ++k) d[k] = float(s[k] / 255.0);
        }
        auto png = encode_png(t, 8, 1);
        if (!png) return png.error();
        const std::string f = temp_dir + "/" + std::to_string(level) + "/" + std::to_string(c) + "_" +
                              std::to_string(tile_row) + ".png";
        if (Status s = write_plain_file(f, *png); !s) return s;
      }
      ++tile_row;
      // Rows above the next tile row's first (its overlap) are done.
      const int keep = std::max(0, tile_row * ts - ov);
      if (keep > buf_y0) {
        const std::size_t drop = std::size_t(keep - buf_y0) * L.width * 3;
        buf.erase(buf.begin(), buf.begin() + std::ptrdiff_t(std::min(drop, buf.size())));
        buf_y0 = keep;
      }
    }
    return Ok{};
  }
};

DeepZoomWriter::DeepZoomWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
DeepZoomWriter::~DeepZoomWriter() = default;

Result<std::unique_ptr<DeepZoomWriter>> DeepZoomWriter::create(const std::string& path, int width, int height,
                                                               const DeepZoomOptions& o, bool force) {
  if (lower_ext(path) != ".dzi") return make_error(ErrorCode::Argument, "a Deep Zoom image ends in .dzi", path);
  if (width <= 0 || height <= 0 || width > (1 << 20) || height > (1 << 20))
    return make_error(ErrorCode::Argument, "Deep Zoom: bad image size", path);
  if (o.tile_size < 1 || o.tile_size > 8192 || o.overlap < 0 || o.overlap > o.tile_size)
    return make_error(ErrorCode::Argument, "Deep Zoom: tile size 1..8192 and overlap 0..tile size", path);
  auto m = std::make_unique<Impl>();
  m->path = path;
  m->w = width;
  m->h = height;
  m->o = o;
  m->force = force;
  m->levels = deep_zoom_levels(width, height);
  m->done.assign(m->levels.size(), 0);
  fs::path p(path);
  m->files_name = p.stem().string() + "_files";
  const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  std::string tmpl = (dir / ("." + m->files_name + ".tmp-XXXXXX")).string();
  if (!::mkdtemp(tmpl.data()))
    return make_error(ErrorCode::Io, std::string("cannot make a temporary folder: ") + std::strerror(errno), path);
  m->temp_dir = m->temp_dir_was = tmpl;
  // mkdtemp makes it 0700; a pyramid is for serving: 0755 less the umask.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  fs::permissions(tmpl, fs::perms(0755 & ~mask), ec_ignore());
  m->slots.push_back(register_temp_folder(tmpl));
  return std::unique_ptr<DeepZoomWriter>(new DeepZoomWriter(std::move(m)));
}

Status DeepZoomWriter::begin_level(int level) {
  Impl& m = *impl_;
  if (m.failed || m.temp_dir.empty()) return make_error(ErrorCode::Argument, "Deep Zoom: already failed or finished");
  if (level < 0 || level >= int(m.levels.size()) || m.done[std::size_t(level)])
    return make_error(ErrorCode::Argument, "Deep Zoom: level " + std::to_string(level) + " out of range or written");
  if (m.band && !m.band->complete())
    return m.fail(make_error(ErrorCode::Argument, "Deep Zoom: level " + std::to_string(m.level) + " unfinished"));
  const DeepZoomLevel& L = m.levels[std::size_t(level)];
  const std::string d = m.temp_dir + "/" + std::to_string(level);
  std::error_code ec;
  fs::create_directory(d, ec);
  if (ec) return m.fail(make_error(ErrorCode::Io, "cannot create the folder: " + ec.message(), d));
  m.slots.insert(m.slots.begin(), register_temp_folder(d));  // emptied before the root
  m.level = level;
  m.done[std::size_t(level)] = 1;
  m.band.emplace(L.width, L.height, 1);
  m.tile_row = 0;
  m.buf_y0 = 0;
  m.buf.clear();
  return Ok{};
}

Status DeepZoomWriter::write(const Image& tile, int x0, int y0) {
  Impl& m = *impl_;
  if (m.failed || !m.band) return make_error(ErrorCode::Argument, "Deep Zoom: no level begun, or failed");
  Status s = m.band->write(tile, x0, y0, [&](const void* d, int, int n) -> Status {
    const auto* p = static_cast<const std::uint8_t*>(d);
    m.buf.insert(m.buf.end(), p, p + std::size_t(n) * m.levels[std::size_t(m.level)].width * 3);
    return m.cut(m.band->complete());
  });
  if (!s) return m.failed ? s : m.fail(s.error());
  return Ok{};
}

Status DeepZoomWriter::commit() {
  Impl& m = *impl_;
  if (m.failed || m.temp_dir.empty()) return make_error(ErrorCode::Argument, "Deep Zoom: already failed or finished");
  for (std::size_t l = 0; l < m.levels.size(); ++l)
    if (!m.done[l] || (int(l) == m.level && !m.band->complete()))
      return m.fail(make_error(ErrorCode::Argument, "Deep Zoom: level " + std::to_string(l) + " not written"));
  const fs::path p(m.path);
  const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  const fs::path final_dir = dir / m.files_name;
  std::error_code ec;
  // An old pyramid moves aside, then goes once the new one is in place.
  fs::path old;
  if (fs::exists(final_dir, ec)) {
    old = m.temp_dir + ".old";
    fs::rename(final_dir, old, ec);
    if (ec) return m.fail(make_error(ErrorCode::Io, "cannot replace the folder: " + ec.message(), final_dir.string()));
  }
  fs::rename(m.temp_dir, final_dir, ec);
  if (ec) {
    if (!old.empty()) fs::rename(old, final_dir, ec);
    return m.fail(make_error(ErrorCode::Io, "cannot rename the tile folder: " + ec.message(), final_dir.string()));
  }
  for (int s : m.slots) unregister_temp_path(s);
  m.slots.clear();
  m.temp_dir.clear();
  FileWriteOptions fo;
  fo.force = m.force;
  Status s = write_file_atomic(m.path, deep_zoom_xml(m.w, m.h, m.o), fo);
  if (!s) {
    fs::remove_all(final_dir, ec);
    if (!old.empty()) fs::rename(old, final_dir, ec);
    m.failed = true;
    return s;
  }
  if (!old.empty()) fs::remove_all(old, ec);
  m.committed = true;
  return Ok{};
}

void DeepZoomWriter::discard() { impl_->discard(); }

}  // namespace dcurves
