// SPDX-License-Identifier: GPL-3.0-or-later
// PNG: read on libspng, every colour type and bit depth (grey, grey+alpha,
// RGB, RGBA, palette with tRNS, 1–16 bits, interlaced); written here on
// zlib, RGB 8/16-bit with an sRGB chunk, deflated in parallel bands. Truncated data and CRC errors are decoder errors.
#include "codecs.h"

#include <dcurves/core/parallel.h>

#include <spng.h>
#include <zlib.h>

#include <cstring>
#include <memory>
#include <new>
#include <string>
#include <vector>

namespace dcurves::image_detail {

namespace {

struct CtxFree {
  void operator()(spng_ctx* c) const { spng_ctx_free(c); }
};
using Ctx = std::unique_ptr<spng_ctx, CtxFree>;

}  // namespace

// The writer: PNG chunks framed here, the zlib stream made of row bands
// deflated in parallel (pigz's scheme). Each band is raw deflate ending on a
// byte boundary (Z_SYNC_FLUSH; the last band Z_FINISH), so the bands join
// into one valid stream; the zlib header leads it and the Adler-32 of the
// whole (adler32_combine of the bands') ends it. Bands depend on the image
// size only, so the bytes never depend on the thread count. Each band
// restarts the 32 KiB dictionary: 0.02% larger than one stream for the 8
// bands of a 1024×681 render, at half the time on 2 cores (bench_image,
// docs/PERFORMANCE.md "Start-up and image files"). Filter: Up on every row
// (smooth images: the fastest choice, within 5% of per-row heuristics).
namespace {

void put32(std::uint8_t* p, std::uint32_t v) {
  p[0] = std::uint8_t(v >> 24), p[1] = std::uint8_t(v >> 16), p[2] = std::uint8_t(v >> 8), p[3] = std::uint8_t(v);
}

// One chunk: length, type, data, CRC of type + data.
Status put_chunk(const Sink& sink, const char type[4], const std::uint8_t* data, std::size_t n) {
  std::uint8_t head[8], tail[4];
  put32(head, std::uint32_t(n));
  std::memcpy(head + 4, type, 4);
  uLong crc = crc32(0, head + 4, 4);
  if (n) crc = crc32_z(crc, data, n);
  put32(tail, std::uint32_t(crc));
  if (auto st = sink(head, 8); !st) return st;
  if (n)
    if (auto st = sink(data, n); !st) return st;
  return sink(tail, 4);
}

struct Band {
  std::vector<std::uint8_t> out;  // the band's deflate bytes
  uLong adler = 1;
  uLong crc = 0;  // CRC-32 of "IDAT", the zlib header (first band) and out
  std::size_t raw = 0;  // filtered bytes in the band
  int error = Z_OK;
};

// A slot's reusable state: its zlib stream and buffers.
struct Deflater {
  z_stream z{};
  bool ready = false;
  std::vector<std::uint8_t> prev, cur, filtered, out;
  Deflater() = default;
  Deflater(const Deflater&) = delete;
  Deflater& operator=(const Deflater&) = delete;
  ~Deflater() {
    if (ready) deflateEnd(&z);
  }
};

}  // namespace

Status png_encode(const Image& img, int bits, int level, const Sink& sink) {
  const std::size_t W = std::size_t(img.width), H = std::size_t(img.height);
  const std::size_t bps = bits == 16 ? 2 : 1, row = W * 3 * bps;  // bytes per row, no filter byte
  if (W == 0 || H == 0 || W > 0x7fffffff || H > 0x7fffffff || img.rgb.size() != W * H * 3)
    return make_error(ErrorCode::Argument, "PNG encoder: bad image size");
  level = std::clamp(level, 0, 9);
  // ~256 KiB of raw rows per band.
  const std::size_t band_rows = std::max<std::size_t>(1, (std::size_t(1) << 18) / (row + 1));
  const std::size_t bands = (H + band_rows - 1) / band_rows;
  std::vector<Band> band(bands);
  const int threads = std::max(1, max_threads());
  std::vector<Deflater> def(static_cast<std::size_t>(threads));
  // Level 1 (the default) is zlib's run-length strategy: on Up-filtered
  // renders, whose rows differ little, it is faster than level 1's LZ77 and
  // 12% smaller (fish.xml at 1024 px: 11.4 ms, 414 KB against 13.8 ms, 473
  // KB; smaller than levels 2 and 3 too). Levels 2-9 are zlib's own.
  const int strategy = level == 1 ? Z_RLE : Z_DEFAULT_STRATEGY;
  // zlib header (RFC 1950): deflate, 32 KiB window, FLEVEL from the level.
  const int flevel = level < 2 ? 0 : level < 6 ? 1 : level == 6 ? 2 : 3;
  std::uint8_t zhead[2] = {0x78, std::uint8_t(flevel << 6)};
  zhead[1] = std::uint8_t(zhead[1] + (31 - (zhead[0] * 256 + zhead[1]) % 31) % 31);
  auto sample = [&](std::size_t y, std::uint8_t* dst) {
    const float* src = img.rgb.data() + y * W * 3;
    if (bps == 1) {
      for (std::size_t k = 0; k < 3 * W; ++k) dst[k] = to_u8(src[k]);
    } else {
      for (std::size_t k = 0; k < 3 * W; ++k) {
        const std::uint16_t v = to_u16(src[k]);
        dst[2 * k] = std::uint8_t(v >> 8), dst[2 * k + 1] = std::uint8_t(v);
      }
    }
  };
  parallel_for_slot(bands, 1, [&](int slot, std::size_t b0, std::size_t b1) {
    Deflater& d = def[std::size_t(slot)];
    std::vector<std::uint8_t>&prev = d.prev, &cur = d.cur, &filtered = d.filtered;
    prev.resize(row), cur.resize(row);
    for (std::size_t b = b0; b < b1; ++b) {
      Band& bd = band[b];
      const std::size_t y0 = b * band_rows, y1 = std::min(H, y0 + band_rows);
      filtered.resize((y1 - y0) * (row + 1));
      if (y0 > 0) sample(y0 - 1, prev.data());
      else std::fill(prev.begin(), prev.end(), std::uint8_t(0));
      std::uint8_t* f = filtered.data();
      for (std::size_t y = y0; y < y1; ++y) {
        sample(y, cur.data());
        *f++ = 2;  // Up: Raw(x) - Prior(x), modulo 256
        for (std::size_t k = 0; k < row; ++k) f[k] = std::uint8_t(cur[k] - prev[k]);
        f += row;
        std::swap(prev, cur);
      }
      bd.raw = filtered.size();
      bd.adler = adler32_z(adler32_z(0, nullptr, 0), filtered.data(), filtered.size());
      if (!d.ready) {
        if ((bd.error = deflateInit2(&d.z, level, Z_DEFLATED, -15, 8, strategy)) != Z_OK) return;
        d.ready = true;
      } else if ((bd.error = deflateReset(&d.z)) != Z_OK) {
        return;
      }
      d.out.resize(deflateBound(&d.z, uLong(filtered.size())) + 16);
      d.z.next_in = filtered.data();
      d.z.avail_in = uInt(filtered.size());
      d.z.next_out = d.out.data();
      d.z.avail_out = uInt(d.out.size());
      const int r = deflate(&d.z, b + 1 == bands ? Z_FINISH : Z_SYNC_FLUSH);
      if (d.z.avail_in != 0 || (b + 1 == bands ? r != Z_STREAM_END : r != Z_OK)) {
        bd.error = r == Z_OK ? Z_BUF_ERROR : r;
        return;
      }
      bd.out.assign(d.out.begin(), d.out.end() - std::ptrdiff_t(d.z.avail_out));
      bd.crc = crc32(0, reinterpret_cast<const Bytef*>("IDAT"), 4);
      if (b == 0) bd.crc = crc32(bd.crc, zhead, 2);
      bd.crc = crc32_z(bd.crc, bd.out.data(), bd.out.size());
    }
  });
  for (const Band& bd : band)
    if (bd.error != Z_OK) {
      if (bd.error == Z_MEM_ERROR) throw std::bad_alloc();
      return make_error(ErrorCode::Internal, "PNG encoder: zlib error " + std::to_string(bd.error));
    }

  // Small pieces are gathered and handed to the sink with the next band:
  // two sink calls per band instead of five.
  std::vector<std::uint8_t> small;
  small.reserve(256);
  auto put = [&](const void* p, std::size_t n) {
    small.insert(small.end(), static_cast<const std::uint8_t*>(p), static_cast<const std::uint8_t*>(p) + n);
  };
  const Sink gather = [&](const void* p, std::size_t n) -> Status {
    put(p, n);
    return Ok{};
  };
  auto flush = [&]() -> Status {
    if (small.empty()) return Ok{};
    Status st = sink(small.data(), small.size());
    small.clear();
    return st;
  };
  static const std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  put(kSignature, 8);
  std::uint8_t ihdr[13];
  put32(ihdr, std::uint32_t(W));
  put32(ihdr + 4, std::uint32_t(H));
  ihdr[8] = std::uint8_t(bits), ihdr[9] = 2, ihdr[10] = 0, ihdr[11] = 0, ihdr[12] = 0;  // RGB, not interlaced
  (void)put_chunk(gather, "IHDR", ihdr, 13);
  const std::uint8_t srgb = 0;  // rendering intent: perceptual
  (void)put_chunk(gather, "sRGB", &srgb, 1);
  uLong adler = band[0].adler;
  for (std::size_t b = 1; b < bands; ++b) adler = adler32_combine(adler, band[b].adler, z_off_t(band[b].raw));
  std::uint8_t ztail[4];
  put32(ztail, std::uint32_t(adler));
  // One IDAT per band; the first also holds the zlib header, the last the
  // Adler-32 (a chunk boundary may fall anywhere in the stream).
  for (std::size_t b = 0; b < bands; ++b) {
    const std::vector<std::uint8_t>& o = band[b].out;
    const bool first = b == 0, last = b + 1 == bands;
    const std::size_t n = o.size() + (first ? 2 : 0) + (last ? 4 : 0);
    if (n > 0x7fffffffu) return make_error(ErrorCode::Limit, "PNG encoder: band too large");
    std::uint8_t head[8], tail[4];
    put32(head, std::uint32_t(n));
    std::memcpy(head + 4, "IDAT", 4);
    uLong crc = band[b].crc;
    if (last) crc = crc32(crc, ztail, 4);
    put32(tail, std::uint32_t(crc));
    put(head, 8);
    if (first) put(zhead, 2);
    if (auto st = flush(); !st) return st;
    if (!o.empty())
      if (auto st = sink(o.data(), o.size()); !st) return st;
    if (last) put(ztail, 4);
    put(tail, 4);
  }
  (void)put_chunk(gather, "IEND", nullptr, 0);
  return flush();
}

Result<Image> png_decode(const std::uint8_t* data, std::size_t size, const ImageReadOptions& o,
                         const std::string& what) {
  Ctx ctx(spng_ctx_new(0));
  if (!ctx) throw std::bad_alloc();
  // Ancillary chunks (text, ICC, …) are bounded; we keep none of them.
  spng_set_chunk_limits(ctx.get(), 1u << 24, 1u << 26);
  spng_set_png_buffer(ctx.get(), data, size);
  spng_ihdr ihdr{};
  if (int r = spng_get_ihdr(ctx.get(), &ihdr); r != 0)
    return make_error(ErrorCode::Io, what + ": not a valid PNG: " + spng_strerror(r));
  if (Status s = check_read_size(ihdr.width, ihdr.height, o, what); !s) return s.error();
  const int fmt = ihdr.bit_depth == 16 ? SPNG_FMT_RGBA16 : SPNG_FMT_RGBA8;
  std::size_t bytes = 0;
  if (int r = spng_decoded_image_size(ctx.get(), fmt, &bytes); r != 0)
    return make_error(ErrorCode::Io, what + ": " + spng_strerror(r));
  std::vector<std::uint8_t> buf(bytes);
  if (int r = spng_decode_image(ctx.get(), buf.data(), bytes, fmt, SPNG_DECODE_TRNS); r != 0) {
    const bool cut = r == SPNG_IO_EOF || r == SPNG_EOF;
    return make_error(ErrorCode::Io, what + (cut ? ": the PNG data is truncated (" : ": corrupt PNG (") +
                                         spng_strerror(r) + ")");
  }
  Image img;
  img.width = int(ihdr.width);
  img.height = int(ihdr.height);
  const std::size_t npx = std::size_t(img.width) * img.height;
  img.rgb.resize(npx * 3);
  float s[4];
  if (fmt == SPNG_FMT_RGBA16) {
    const auto* p = reinterpret_cast<const std::uint16_t*>(buf.data());
    for (std::size_t k = 0; k < npx; ++k) {
      for (int c = 0; c < 4; ++c) s[c] = p[4 * k + c] / 65535.0f;
      store_rgb(s, 4, &img.rgb[3 * k]);
    }
  } else {
    for (std::size_t k = 0; k < npx; ++k) {
      for (int c = 0; c < 4; ++c) s[c] = buf[4 * k + c] / 255.0f;
      store_rgb(s, 4, &img.rgb[3 * k]);
    }
  }
  return img;
}

}  // namespace dcurves::image_detail
