// SPDX-License-Identifier: GPL-3.0-or-later
// PNG: read on libspng, every colour type and bit depth (grey, grey+alpha,
// RGB, RGBA, palette with tRNS, 1–16 bits, interlaced); written here on
// zlib and libdeflate, RGB 8/16-bit with an sRGB chunk, deflated in
// parallel bands. Truncated data and CRC errors are decoder errors.
#include "codecs.h"

#include <dcurves/core/isa.h>
#include <dcurves/core/parallel.h>

#include <libdeflate.h>
#include <spng.h>
#include <zlib.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>
#include <optional>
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
// deflated in parallel (pigz's scheme). Each band but the last is raw
// deflate from zlib ending on a byte boundary (Z_SYNC_FLUSH), so the next
// band can follow it; the last band, the second half of the rows, is one
// whole raw deflate stream from libdeflate (faster than zlib, but its last
// block is final, so nothing can follow it). The zlib header leads the
// stream and the Adler-32 of the whole (adler32_combine of the bands') ends
// it. Bands depend on the image size only, so the bytes never depend on the
// thread count. Each band restarts the 32 KiB dictionary (0.02% larger than
// one stream for 8 bands of a 1024×681 render). Filter: Paeth on every row
// (PNG spec §9.4; the encoder's side has no serial dependency, so it
// vectorizes): on renders 14% smaller than Up, and faster to deflate.
// Checksums on libdeflate (SIMD; zlib's Adler-32 alone was 4% of the time).
// Timings: docs/PERFORMANCE.md, "Start-up and image files".
namespace {

void put32(std::uint8_t* p, std::uint32_t v) {
  p[0] = std::uint8_t(v >> 24), p[1] = std::uint8_t(v >> 16), p[2] = std::uint8_t(v >> 8), p[3] = std::uint8_t(v);
}

// The row kernels, inlined into an AVX2 copy and a baseline copy; the AVX2
// one runs where the CPU has it and DCURVES_ISA is not "0" (the switch the
// raster kernels obey too): 2.7× faster there. The results are the same
// bytes (integer arithmetic, and doubles that are exact).
#define DCURVES_PNG_AVX2 DCURVES_HAVE_AVX2

// to_u8 over a row of n samples.
[[gnu::always_inline]] inline void quantize_row8_body(const float* __restrict src, std::uint8_t* __restrict dst,
                                                     std::size_t n) {
  for (std::size_t k = 0; k < n; ++k) dst[k] = to_u8(src[k]);
}

// Paeth filter (PNG spec §9.4) of one row of n bytes, bpp bytes a pixel:
// out = Raw(x) − PaethPredictor(Raw(x−bpp), Prior(x), Prior(x−bpp)), mod
// 256. The distances are at most 510, so 16-bit lanes hold them.
[[gnu::always_inline]] inline void paeth_filter_body(const std::uint8_t* __restrict cur,
                                                    const std::uint8_t* __restrict prev,
                                                    std::uint8_t* __restrict out, std::size_t n, std::size_t bpp) {
  for (std::size_t k = 0; k < bpp; ++k) out[k] = std::uint8_t(cur[k] - prev[k]);  // a = c = 0
  for (std::size_t k = bpp; k < n; ++k) {
    const std::int16_t a = cur[k - bpp], b = prev[k], c = prev[k - bpp];
    const std::int16_t pa = std::int16_t(b < c ? c - b : b - c), pb = std::int16_t(a < c ? c - a : a - c);
    const std::int16_t s = std::int16_t(a + b - 2 * c), pc = std::int16_t(s < 0 ? -s : s);
    const std::int16_t p = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
    out[k] = std::uint8_t(cur[k] - p);
  }
}

void quantize_row8_base(const float* src, std::uint8_t* dst, std::size_t n) { quantize_row8_body(src, dst, n); }
void paeth_filter_base(const std::uint8_t* cur, const std::uint8_t* prev, std::uint8_t* out, std::size_t n,
                       std::size_t bpp) {
  paeth_filter_body(cur, prev, out, n, bpp);
}
#if DCURVES_PNG_AVX2
[[gnu::target("avx2")]] void quantize_row8_avx2(const float* src, std::uint8_t* dst, std::size_t n) {
  quantize_row8_body(src, dst, n);
}
[[gnu::target("avx2")]] void paeth_filter_avx2(const std::uint8_t* cur, const std::uint8_t* prev,
                                               std::uint8_t* out, std::size_t n, std::size_t bpp) {
  paeth_filter_body(cur, prev, out, n, bpp);
}
#endif

bool use_avx2() { return cpu_runs_avx2(/*fma=*/false); }

void quantize_row8(const float* src, std::uint8_t* dst, std::size_t n) {
#if DCURVES_PNG_AVX2
  if (use_avx2()) return quantize_row8_avx2(src, dst, n);
#endif
  quantize_row8_base(src, dst, n);
}
void paeth_filter(const std::uint8_t* cur, const std::uint8_t* prev, std::uint8_t* out, std::size_t n,
                  std::size_t bpp) {
#if DCURVES_PNG_AVX2
  if (use_avx2()) return paeth_filter_avx2(cur, prev, out, n, bpp);
#endif
  paeth_filter_base(cur, prev, out, n, bpp);
}

// One chunk: length, type, data, CRC of type + data.
Status put_chunk(const Sink& sink, const char type[4], const std::uint8_t* data, std::size_t n) {
  std::uint8_t head[8], tail[4];
  put32(head, std::uint32_t(n));
  std::memcpy(head + 4, type, 4);
  std::uint32_t crc = libdeflate_crc32(0, head + 4, 4);
  if (n) crc = libdeflate_crc32(crc, data, n);
  put32(tail, std::uint32_t(crc));
  if (auto st = sink(head, 8); !st) return st;
  if (n)
    if (auto st = sink(data, n); !st) return st;
  return sink(tail, 4);
}

struct Band {
  std::vector<std::uint8_t> out;  // the band's deflate bytes (zlib bands)
  const std::uint8_t* data = nullptr;  // the deflate bytes: out's, or the tail's buffer
  std::size_t size = 0;
  uLong adler = 1;
  std::uint32_t crc = 0;  // CRC-32 of "IDAT", the zlib header (first band) and the bytes
  std::size_t raw = 0;  // filtered bytes in the band
  int error = Z_OK;
};

// Uninitialized bytes: the encoder writes every byte it reads.
using Bytes = std::unique_ptr<std::uint8_t[]>;
Bytes bytes(std::size_t n) { return Bytes(new std::uint8_t[n]); }

// One job's buffers: two sampled rows, the filtered band, the deflate
// output. Made on the calling thread before the jobs run: a pool thread's
// own malloc arena is fresh memory, and its page faults cost ~2 ms (of a
// 6 ms encode) in a one-shot process.
struct Scratch {
  Bytes prev, cur, filtered, out;
  std::size_t out_size = 0;
  Scratch(std::size_t row, std::size_t filtered_size, std::size_t out_cap)
      : prev(bytes(row)), cur(bytes(row)), filtered(bytes(filtered_size)), out(bytes(out_cap)),
        out_size(out_cap) {}
};

// A slot's zlib stream, initialized on the calling thread too.
struct Deflater {
  z_stream z{};
  bool ready = false;
  Deflater() = default;
  Deflater(const Deflater&) = delete;
  Deflater& operator=(const Deflater&) = delete;
  ~Deflater() {
    if (ready) deflateEnd(&z);
  }
};

struct CompressorFree {
  void operator()(libdeflate_compressor* c) const { libdeflate_free_compressor(c); }
};

}  // namespace

Status png_encode(const Image& img, int bits, int level, const Sink& sink, double dpi) {
  const std::size_t W = std::size_t(img.width), H = std::size_t(img.height);
  const std::size_t bps = bits == 16 ? 2 : 1, row = W * 3 * bps;  // bytes per row, no filter byte
  if (W == 0 || H == 0 || W > 0x7fffffff || H > 0x7fffffff || img.rgb.size() != W * H * 3)
    return make_error(ErrorCode::Argument, "PNG encoder: bad image size");
  level = std::clamp(level, 0, 9);
  // The last band (the tail), half the rows up to ~1.5 MiB of raw bytes,
  // goes to libdeflate, which is faster than zlib (1.6× at level 1) but can
  // only end a stream: its last block is final. The rows before it are zlib
  // bands, each ending on a sync flush. On 2 threads one deflates the tail
  // while the other does the bands, then helps with what is left.
  const std::size_t tail_cap = std::max<std::size_t>(1, (std::size_t(3) << 19) / (row + 1));
  const std::size_t tail_rows = level == 0 ? 0 : std::clamp<std::size_t>((H + 1) / 2, 1, tail_cap);
  const std::size_t head = H - tail_rows;
  // Bands of ~64 KiB of raw rows for Z_RLE (distance-1 matches only: a
  // restart loses no dictionary; small bands balance the threads), ~256 KiB
  // for LZ77.
  const std::size_t band_bytes = std::size_t(1) << (level == 1 ? 16 : 18);
  const std::size_t band_rows = std::max<std::size_t>(1, band_bytes / (row + 1));
  const std::size_t bands = (head + band_rows - 1) / band_rows + (tail_rows > 0);
  std::vector<Band> band(bands);
  const std::size_t head_bands = bands - (tail_rows > 0);
  const int strategy = level == 1 ? Z_RLE : Z_DEFAULT_STRATEGY;
  // One per pool slot that may run (parallel_for_slot: fewer than
  // min(threads, jobs)); none when the tail is the only band.
  const std::size_t slots =
      head_bands == 0 ? 0 : std::min<std::size_t>(std::size_t(std::max(1, max_threads())), bands);
  std::vector<Deflater> def(slots);
  std::vector<Scratch> scratch;
  scratch.reserve(slots);
  for (std::size_t i = 0; i < slots; ++i) {
    Deflater& d = def[i];
    if (int r = deflateInit2(&d.z, level, Z_DEFLATED, -15, 8, strategy); r != Z_OK) {
      if (r == Z_MEM_ERROR) throw std::bad_alloc();
      return make_error(ErrorCode::Internal, "PNG encoder: zlib error " + std::to_string(r));
    }
    d.ready = true;
    const std::size_t f = band_rows * (row + 1);
    scratch.emplace_back(row, f, deflateBound(&d.z, uLong(f)) + 16);
  }
  std::unique_ptr<libdeflate_compressor, CompressorFree> tail_c;
  std::optional<Scratch> tail_s;
  if (tail_rows > 0) {
    tail_c.reset(libdeflate_alloc_compressor(level));
    if (!tail_c) throw std::bad_alloc();
    const std::size_t f = tail_rows * (row + 1);
    tail_s.emplace(row, f, libdeflate_deflate_compress_bound(tail_c.get(), f));
  }
  // Level 1 (the default) is zlib's run-length strategy (`strategy` above):
  // on Paeth-filtered renders it is faster than level 1's LZ77 and 24%
  // smaller. Levels 2-9 are zlib's own; the tail takes libdeflate's level of
  // the same number.
  // zlib header (RFC 1950): deflate, 32 KiB window, FLEVEL from the level.
  const int flevel = level < 2 ? 0 : level < 6 ? 1 : level == 6 ? 2 : 3;
  std::uint8_t zhead[2] = {0x78, std::uint8_t(flevel << 6)};
  zhead[1] = std::uint8_t(zhead[1] + (31 - (zhead[0] * 256 + zhead[1]) % 31) % 31);
  auto sample = [&](std::size_t y, std::uint8_t* __restrict dst) {
    const float* src = img.rgb.data() + y * W * 3;
    if (bps == 1) {
      quantize_row8(src, dst, 3 * W);
    } else {
      for (std::size_t k = 0; k < 3 * W; ++k) {
        const std::uint16_t v = to_u16(src[k]);
        dst[2 * k] = std::uint8_t(v >> 8), dst[2 * k + 1] = std::uint8_t(v);
      }
    }
  };
  // The tail (the longest job) is taken first.
  parallel_for_slot(bands, 1, [&](int slot, std::size_t j0, std::size_t j1) {
    for (std::size_t j = j0; j < j1; ++j) {
      const std::size_t b = tail_rows > 0 ? (j + bands - 1) % bands : j;
      const bool is_tail = tail_rows > 0 && b + 1 == bands;
      Scratch& sc = is_tail ? *tail_s : scratch[std::size_t(slot)];
      Band& bd = band[b];
      const std::size_t y0 = is_tail ? head : b * band_rows, y1 = is_tail ? H : std::min(head, y0 + band_rows);
      std::uint8_t *prev = sc.prev.get(), *cur = sc.cur.get(), *f = sc.filtered.get();
      if (y0 > 0) sample(y0 - 1, prev);
      else std::memset(prev, 0, row);
      for (std::size_t y = y0; y < y1; ++y) {
        sample(y, cur);
        *f++ = 4;
        paeth_filter(cur, prev, f, row, 3 * bps);
        f += row;
        std::swap(prev, cur);
      }
      bd.raw = (y1 - y0) * (row + 1);
      bd.adler = libdeflate_adler32(1, sc.filtered.get(), bd.raw);
      if (is_tail) {
        bd.size = libdeflate_deflate_compress(tail_c.get(), sc.filtered.get(), bd.raw, sc.out.get(), sc.out_size);
        if (bd.size == 0) {
          bd.error = Z_BUF_ERROR;
          return;
        }
        bd.data = sc.out.get();
      } else {
        z_stream& z = def[std::size_t(slot)].z;
        if ((bd.error = deflateReset(&z)) != Z_OK) return;
        z.next_in = sc.filtered.get();
        z.avail_in = uInt(bd.raw);
        z.next_out = sc.out.get();
        z.avail_out = uInt(sc.out_size);
        const bool last = b + 1 == bands;
        const int r = deflate(&z, last ? Z_FINISH : Z_SYNC_FLUSH);
        if (z.avail_in != 0 || (last ? r != Z_STREAM_END : r != Z_OK)) {
          bd.error = r == Z_OK ? Z_BUF_ERROR : r;
          return;
        }
        bd.out.assign(sc.out.get(), sc.out.get() + (sc.out_size - z.avail_out));
        bd.data = bd.out.data(), bd.size = bd.out.size();
      }
      bd.crc = libdeflate_crc32(0, "IDAT", 4);
      if (b == 0) bd.crc = libdeflate_crc32(bd.crc, zhead, 2);
      bd.crc = libdeflate_crc32(bd.crc, bd.data, bd.size);
    }
  });
  for (const Band& bd : band)
    if (bd.error != Z_OK) {
      if (bd.error == Z_MEM_ERROR) throw std::bad_alloc();
      return make_error(ErrorCode::Internal, "PNG encoder: zlib error " + std::to_string(bd.error));
    }

  // The whole file is gathered and handed to the sink at once: one write
  // instead of two per band (the bands are small at level 1).
  std::size_t total = 8 + 25 + 13 + 21 + 12 + 2 + 4;  // signature, IHDR, sRGB, pHYs, IEND, zlib head and tail
  for (const Band& bd : band) total += 12 + bd.size;
  std::vector<std::uint8_t> file;
  file.reserve(total);
  auto put = [&](const void* p, std::size_t n) {
    file.insert(file.end(), static_cast<const std::uint8_t*>(p), static_cast<const std::uint8_t*>(p) + n);
  };
  const Sink gather = [&](const void* p, std::size_t n) -> Status {
    put(p, n);
    return Ok{};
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
  if (dpi > 0) {
    // pHYs: pixels per metre on both axes, unit 1 (metre).
    const double ppm = std::min(dpi / 0.0254 + 0.5, 2147483647.0);
    std::uint8_t phys[9];
    put32(phys, std::uint32_t(ppm));
    put32(phys + 4, std::uint32_t(ppm));
    phys[8] = 1;
    (void)put_chunk(gather, "pHYs", phys, 9);
  }
  uLong adler = band[0].adler;
  for (std::size_t b = 1; b < bands; ++b) adler = adler32_combine(adler, band[b].adler, z_off_t(band[b].raw));
  std::uint8_t ztail[4];
  put32(ztail, std::uint32_t(adler));
  // One IDAT per band; the first also holds the zlib header, the last the
  // Adler-32 (a chunk boundary may fall anywhere in the stream).
  for (std::size_t b = 0; b < bands; ++b) {
    const Band& o = band[b];
    const bool first = b == 0, last = b + 1 == bands;
    const std::size_t n = o.size + (first ? 2 : 0) + (last ? 4 : 0);
    if (n > 0x7fffffffu) return make_error(ErrorCode::Limit, "PNG encoder: band too large");
    std::uint8_t head[8], tail[4];
    put32(head, std::uint32_t(n));
    std::memcpy(head + 4, "IDAT", 4);
    std::uint32_t crc = band[b].crc;
    if (last) crc = libdeflate_crc32(crc, ztail, 4);
    put32(tail, std::uint32_t(crc));
    put(head, 8);
    if (first) put(zhead, 2);
    put(o.data, o.size);
    if (last) put(ztail, 4);
    put(tail, 4);
  }
  (void)put_chunk(gather, "IEND", nullptr, 0);
  return sink(file.data(), file.size());
}

std::string png_library_versions() {
  return std::string("libspng ") + spng_version_string() + ", zlib " + zlibVersion() + ", libdeflate " +
         LIBDEFLATE_VERSION_STRING;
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
      store_rgb(s, 4, &img.rgb[3 * k], o.background);
    }
  } else {
    for (std::size_t k = 0; k < npx; ++k) {
      for (int c = 0; c < 4; ++c) s[c] = buf[4 * k + c] / 255.0f;
      store_rgb(s, 4, &img.rgb[3 * k], o.background);
    }
  }
  return img;
}

}  // namespace dcurves::image_detail
