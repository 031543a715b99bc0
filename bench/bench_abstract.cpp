// SPDX-License-Identifier: GPL-3.0-or-later
// Abstraction filter benchmarks (thesis ch. 2 §3.3, §4; §5 reports ~10 min
// in Matlab for 800×600, N = 30, 2 s of it the Poisson step). fruits.jpg
// from the opencv-doc data ($DCURVES_DATA/opencv or ~/.cache/dcurves/opencv;
// skipped when absent) resized (INTER_AREA) to 800×600, default options
// (N = 30 scales):
//  - end_to_end: structure extraction + field + Poisson + re-blur (detail
//    mode, level 10; shape mode), what `dcurves abstract` does besides I/O;
//  - reconstruct: the part after the structure (one level on a kept
//    structure: the cost of moving a level slider);
//  - lines: structure + line-drawing SVG.
// Wall-clock times (the work is multithreaded).
#include <dcurves/convert/abstract.h>
#include <dcurves/raster/render.h>
#include <dcurves/structure/structure.h>

#include "bench_photos.h"

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdlib>
#include <filesystem>
#include <string>

using namespace dcurves;

namespace {

bool load(Image* out) { return bench::load_photo("fruits.jpg", 800, 600, out); }

void end_to_end(benchmark::State& state, AbstractMode mode) {
  Image img;
  if (!load(&img)) return state.SkipWithError("missing fruits.jpg");
  AbstractOptions o;
  o.mode = mode;
  o.level = mode == AbstractMode::Detail ? 10 : 0;
  AbstractStats st;
  for (auto _ : state) {
    auto out = abstract_image(img, o, {}, &st);
    if (!out) return state.SkipWithError(out.error().to_string().c_str());
    benchmark::DoNotOptimize(out->rgb.data());
  }
  state.counters["structure_ms"] = st.seconds_structure * 1e3;
  state.counters["solve_ms"] = st.seconds_solve * 1e3;
  state.counters["blur_ms"] = st.seconds_blur * 1e3;
  state.SetLabel("800x600 N=30");
}

void reconstruct(benchmark::State& state) {
  Image img;
  if (!load(&img)) return state.SkipWithError("missing fruits.jpg");
  StructureOptions so;
  so.keep_gradients = true;
  auto s = extract_structure(img, so);
  if (!s) return state.SkipWithError(s.error().to_string().c_str());
  AbstractOptions o;
  o.level = 10;
  for (auto _ : state) {
    auto out = abstract_structure(img, *s, o);
    if (!out) return state.SkipWithError(out.error().to_string().c_str());
    benchmark::DoNotOptimize(out->rgb.data());
  }
}

void lines(benchmark::State& state) {
  Image img;
  if (!load(&img)) return state.SkipWithError("missing fruits.jpg");
  for (auto _ : state) {
    auto svg = line_drawing(img, {});
    if (!svg) return state.SkipWithError(svg.error().to_string().c_str());
    benchmark::DoNotOptimize(svg->data());
  }
}

}  // namespace

BENCHMARK_CAPTURE(end_to_end, detail_800x600, AbstractMode::Detail)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(end_to_end, shape_800x600, AbstractMode::Shape)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(reconstruct)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(lines)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
