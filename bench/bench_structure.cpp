// SPDX-License-Identifier: GPL-3.0-or-later
// Scale-space structure extraction benchmarks (thesis ch. 2 §3.1), default
// options (N = 30 scales, σ₁ = 1, Δσ = 0.4). Photos from the opencv-doc data
// ($DCURVES_DATA/opencv or ~/.cache/dcurves/opencv; skipped when absent):
//  - fruits, baboon, butterfly resized (INTER_AREA) to 512 px wide;
//  - fruits resized to 800×600 (the abstraction filter's size).
// Times are wall-clock (the work is multithreaded). Counters: edge pixels
// of the finest mask and pixels per second.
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

using bench::data_dir;

bool load(const std::string& name, int width, int height, Image* out) {
  return bench::load_photo(name, width, height, out);
}

void run(benchmark::State& state, const std::string& name, int width, int height) {
  Image img;
  if (!load(name, width, height, &img)) {
    state.SkipWithError(("missing " + (data_dir() / name).string()).c_str());
    return;
  }
  StructureOptions o;
  std::size_t edges = 0;
  for (auto _ : state) {
    auto s = extract_structure(img, o);
    if (!s) {
      state.SkipWithError(s.error().to_string().c_str());
      return;
    }
    edges = 0;
    for (auto e : s->edges) edges += e;
    benchmark::DoNotOptimize(s->lifetime.data());
  }
  state.counters["edge_px"] = static_cast<double>(edges);
  state.counters["px_per_s"] = benchmark::Counter(double(img.width) * img.height,
                                                  benchmark::Counter::kIsIterationInvariantRate);
  state.SetLabel(std::to_string(img.width) + "x" + std::to_string(img.height));
}

}  // namespace

BENCHMARK_CAPTURE(run, fruits_512, std::string("fruits.jpg"), 512, 0)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(run, baboon_512, std::string("baboon.jpg"), 512, 0)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(run, butterfly_512, std::string("butterfly.jpg"), 512, 0)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(run, fruits_800x600, std::string("fruits.jpg"), 800, 600)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
