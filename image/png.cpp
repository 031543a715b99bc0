// SPDX-License-Identifier: GPL-3.0-or-later
// PNG on libspng: every colour type and bit depth on read (grey, grey+alpha,
// RGB, RGBA, palette with tRNS, 1–16 bits, interlaced), RGB 8/16-bit on write
// with an sRGB chunk. Truncated data and CRC errors are decoder errors.
#include "codecs.h"

#include <spng.h>

#include <memory>

namespace dcurves::image_detail {

namespace {

struct CtxFree {
  void operator()(spng_ctx* c) const { spng_ctx_free(c); }
};
using Ctx = std::unique_ptr<spng_ctx, CtxFree>;

struct SinkState {
  const Sink* sink;
  Status status;
};

int write_cb(spng_ctx*, void* user, void* data, std::size_t len) {
  auto* s = static_cast<SinkState*>(user);
  s->status = (*s->sink)(data, len);
  return s->status ? 0 : SPNG_IO_ERROR;
}

}  // namespace

Status png_encode(const Image& img, int bits, int level, const Sink& sink) {
  Ctx ctx(spng_ctx_new(SPNG_CTX_ENCODER));
  if (!ctx) throw std::bad_alloc();
  SinkState state{&sink, Ok{}};
  spng_set_png_stream(ctx.get(), write_cb, &state);
  spng_ihdr ihdr{};
  ihdr.width = std::uint32_t(img.width);
  ihdr.height = std::uint32_t(img.height);
  ihdr.bit_depth = std::uint8_t(bits);
  ihdr.color_type = SPNG_COLOR_TYPE_TRUECOLOR;
  spng_set_ihdr(ctx.get(), &ihdr);
  spng_set_srgb(ctx.get(), 0);  // perceptual
  spng_set_option(ctx.get(), SPNG_IMG_COMPRESSION_LEVEL, std::clamp(level, 0, 9));
  // Smooth images: the Up predictor alone is the fastest choice and within
  // 5% of the per-row heuristics' size (bench/bench_image.cpp; figures in
  // docs/PERFORMANCE.md, "Start-up and image files").
  spng_set_option(ctx.get(), SPNG_FILTER_CHOICE, SPNG_FILTER_CHOICE_UP);
  const std::size_t n = img.rgb.size();
  int r;
  if (bits == 16) {
    std::vector<std::uint16_t> px(n);
    for (std::size_t k = 0; k < n; ++k) px[k] = to_u16(img.rgb[k]);
    r = spng_encode_image(ctx.get(), px.data(), n * 2, SPNG_FMT_PNG, SPNG_ENCODE_FINALIZE);
  } else {
    std::vector<std::uint8_t> px(n);
    for (std::size_t k = 0; k < n; ++k) px[k] = to_u8(img.rgb[k]);
    r = spng_encode_image(ctx.get(), px.data(), n, SPNG_FMT_PNG, SPNG_ENCODE_FINALIZE);
  }
  if (!state.status) return state.status;
  if (r != 0) return make_error(ErrorCode::Io, std::string("PNG encoder: ") + spng_strerror(r));
  return Ok{};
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
