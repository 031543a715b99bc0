// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: bytes -> the built-in PNG and JPEG decoders (through
// decode_image, with small size limits so the fuzzer cannot ask for huge
// buffers). A decoded image must have the size its header promised and
// values in [0,1], and must encode and decode again to the same size.
#include <dcurves/image/image_io.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace dcurves;
  // Only the built-in codecs: other bytes would go to the OpenImageIO plugin.
  const bool png = size >= 8 && std::memcmp(data, "\x89PNG\r\n\x1a\n", 8) == 0;
  const bool jpeg = size >= 3 && data[0] == 0xff && data[1] == 0xd8 && data[2] == 0xff;
  if (!png && !jpeg) return 0;
  ImageReadOptions o;
  o.max_side = 512;
  o.max_pixels = 1 << 16;
  auto img = decode_image(data, size, o);
  if (!img) return 0;
  if (img->width <= 0 || img->height <= 0 || img->width > 512 ||
      img->rgb.size() != std::size_t(img->width) * img->height * 3) {
    std::fprintf(stderr, "bad image size %dx%d\n", img->width, img->height);
    std::abort();
  }
  for (float v : img->rgb)
    if (!(v >= 0 && v <= 1)) {
      std::fprintf(stderr, "value out of [0,1]: %g\n", double(v));
      std::abort();
    }
  auto again = encode_png(*img, 8);
  if (!again) std::abort();
  auto back = decode_image(again->data(), again->size(), o);
  if (!back || back->width != img->width || back->height != img->height) std::abort();
  return 0;
}
