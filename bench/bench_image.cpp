// SPDX-License-Identifier: GPL-3.0-or-later
// Image codec benchmarks (docs/PERFORMANCE.md, "Start-up and image files"):
// PNG encode of a 1024-px render of fish.xml (../shared/peer-samples, or
// $DCURVES_PEER_SAMPLES) at each zlib level, PNG decode, JPEG encode and
// decode. Counters: encoded size (bytes). png_encode_spng is the peer of
// png_encode: libspng's own single-threaded encoder (our reader's library)
// at the same zlib level, with Up (the writer we had before) and with
// Paeth (our filter), in the same run; png_decode_up reads its Up file.
#include <dcurves/format/io.h>
#include <dcurves/image/image_io.h>
#include <dcurves/raster/render.h>

#include <benchmark/benchmark.h>
#include <spng.h>

#include <algorithm>
#include <vector>

#include <cstdlib>
#include <filesystem>

using namespace dcurves;

namespace {

const Image* fish() {
  static const Image img = [] {
    namespace fs = std::filesystem;
    const fs::path d = std::getenv("DCURVES_PEER_SAMPLES")
                           ? fs::path(std::getenv("DCURVES_PEER_SAMPLES"))
                           : fs::path(DCURVES_SOURCE_DIR).parent_path() / "shared" / "peer-samples" /
                                 "orzan2008";
    auto doc = load_document((d / "fish.xml").string());
    if (!doc) return Image{};
    RenderOptions o;
    o.width = 1024;
    auto r = render(*doc, o);
    return r ? *r : Image{};
  }();
  return img.width ? &img : nullptr;
}

void png_encode(benchmark::State& st) {
  const Image* img = fish();
  if (!img) return st.SkipWithError("peer file fish.xml absent");
  std::size_t bytes = 0;
  for (auto _ : st) {
    auto b = encode_png(*img, int(st.range(1)), int(st.range(0)));
    bytes = b->size();
    benchmark::DoNotOptimize(b->data());
  }
  st.counters["bytes"] = double(bytes);
}

// libspng's encoder (the writer we had before), one filter on every row.
std::vector<std::uint8_t> spng_encode(const Image& img, int level, int filter) {
  std::vector<std::uint8_t> px(img.rgb.size());
  for (std::size_t k = 0; k < px.size(); ++k)
    px[k] = std::uint8_t(std::clamp(double(img.rgb[k]), 0.0, 1.0) * 255 + 0.5);
  spng_ctx* ctx = spng_ctx_new(SPNG_CTX_ENCODER);
  spng_set_option(ctx, SPNG_ENCODE_TO_BUFFER, 1);
  spng_ihdr ihdr{};
  ihdr.width = std::uint32_t(img.width);
  ihdr.height = std::uint32_t(img.height);
  ihdr.bit_depth = 8;
  ihdr.color_type = SPNG_COLOR_TYPE_TRUECOLOR;
  spng_set_ihdr(ctx, &ihdr);
  spng_set_srgb(ctx, 0);
  spng_set_option(ctx, SPNG_IMG_COMPRESSION_LEVEL, level);
  spng_set_option(ctx, SPNG_FILTER_CHOICE, filter);
  std::vector<std::uint8_t> bytes;
  if (spng_encode_image(ctx, px.data(), px.size(), SPNG_FMT_PNG, SPNG_ENCODE_FINALIZE) == 0) {
    std::size_t n = 0;
    int err = 0;
    auto* out = static_cast<std::uint8_t*>(spng_get_png_buffer(ctx, &n, &err));
    if (out) bytes.assign(out, out + n);
    std::free(out);
  }
  spng_ctx_free(ctx);
  return bytes;
}

// Args: zlib level, libspng filter choice (Up 4, Paeth 16).
void png_encode_spng(benchmark::State& st) {
  const Image* img = fish();
  if (!img) return st.SkipWithError("peer file fish.xml absent");
  std::size_t bytes = 0;
  for (auto _ : st) {
    auto b = spng_encode(*img, int(st.range(0)), int(st.range(1)));
    if (b.empty()) return st.SkipWithError("spng_encode_image failed");
    bytes = b.size();
    benchmark::DoNotOptimize(b.data());
  }
  st.counters["bytes"] = double(bytes);
}

// Decoding an Up-filtered file (libspng's, level 1): the reader's cost of
// our Paeth rows is png_decode against this.
void png_decode_up(benchmark::State& st) {
  const Image* img = fish();
  if (!img) return st.SkipWithError("peer file fish.xml absent");
  const auto b = spng_encode(*img, 1, SPNG_FILTER_CHOICE_UP);
  if (b.empty()) return st.SkipWithError("spng_encode_image failed");
  for (auto _ : st) benchmark::DoNotOptimize(decode_image(b.data(), b.size())->rgb.data());
}

void png_decode(benchmark::State& st) {
  const Image* img = fish();
  if (!img) return st.SkipWithError("peer file fish.xml absent");
  const auto b = encode_png(*img, 8, 1).value();
  for (auto _ : st) benchmark::DoNotOptimize(decode_image(b.data(), b.size())->rgb.data());
}

void jpeg_encode(benchmark::State& st) {
  const Image* img = fish();
  if (!img) return st.SkipWithError("peer file fish.xml absent");
  std::size_t bytes = 0;
  for (auto _ : st) {
    auto b = encode_jpeg(*img, 90);
    bytes = b->size();
    benchmark::DoNotOptimize(b->data());
  }
  st.counters["bytes"] = double(bytes);
}

void jpeg_decode(benchmark::State& st) {
  const Image* img = fish();
  if (!img) return st.SkipWithError("peer file fish.xml absent");
  const auto b = encode_jpeg(*img, 90).value();
  for (auto _ : st) benchmark::DoNotOptimize(decode_image(b.data(), b.size())->rgb.data());
}

}  // namespace

BENCHMARK(png_encode)
    ->ArgsProduct({{0, 1, 2, 3, 6}, {8}})
    ->Args({1, 16})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(png_encode_spng)
    ->Args({1, SPNG_FILTER_CHOICE_UP})
    ->Args({6, SPNG_FILTER_CHOICE_UP})
    ->Args({1, SPNG_FILTER_CHOICE_PAETH})
    ->Args({6, SPNG_FILTER_CHOICE_PAETH})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(png_decode)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(png_decode_up)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(jpeg_encode)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(jpeg_decode)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
