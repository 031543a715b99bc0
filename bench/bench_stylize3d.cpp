// SPDX-License-Identifier: GPL-3.0-or-later
// Speed of the dynamic solid textures (thesis Part III ch. 5; the issue's
// targets: the Stanford bunny at 1280×1024 ≤ 100 ms a frame on 2 cores, and
// the dynamic texture's cost over plain Lambert shading ≤ 30 %). One
// iteration renders one frame of the orbit (frame 7 of 60) into an Image:
// rasterizing to the G-buffer, shading and styling; no file is written.
// BM_Raster is the G-buffer alone. docs/PERFORMANCE.md, "Dynamic solid textures".
#include <dcurves/scene/stylize.h>

#include "bench_data.h"

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <string>

using namespace dcurves;
using namespace dcurves::scene;

namespace {

const Scene* bunny() {
  static Scene s;
  static bool done = false;
  if (!done) {
    done = true;
    auto m = read_mesh((bench::data_dir() / "viz/data/bunny.ply").string());
    if (!m) return nullptr;
    Object o;
    o.mesh = std::move(*m);
    s.objects.push_back(std::move(o));
  }
  return s.objects.empty() ? nullptr : &s;
}

void BM_Style(benchmark::State& state) {
  const Scene* sc = bunny();
  if (!sc) {
    state.SkipWithError("the bunny (scripts/setup fetches it) is missing");
    return;
  }
  const int W = int(state.range(0)), H = int(state.range(1));
  StylizeOptions o;
  o.style.style = static_cast<Style>(state.range(2));
  if (state.range(3) == 0) o.style.paper = 0;  // the texture alone over the shading
  o.threads = int(state.range(4));
  const Camera cam = orbit_path(bounds(*sc), 60).at(7);
  Stylizer st(o);
  Image img;
  if (!st.render(*sc, cam, W, H, img)) {
    state.SkipWithError("render failed");
    return;
  }
  double raster = 0, shade = 0;
  for (auto _ : state) {
    auto ok = st.render(*sc, cam, W, H, img);
    benchmark::DoNotOptimize(img.rgb.data());
    raster += st.stats().raster_ms;
    shade += st.stats().shade_ms;
  }
  state.counters["raster_ms"] = raster / double(state.iterations());
  state.counters["shade_ms"] = shade / double(state.iterations());
  state.counters["covered"] = double(st.stats().raster.fragments);
}

void BM_Raster(benchmark::State& state) {
  const Scene* sc = bunny();
  if (!sc) {
    state.SkipWithError("the bunny is missing");
    return;
  }
  const int W = int(state.range(0)), H = int(state.range(1));
  const Camera cam = orbit_path(bounds(*sc), 60).at(7);
  Rasterizer r;
  GBuffer g;
  RasterOptions ro;
  ro.threads = int(state.range(2));
  for (auto _ : state) {
    auto ok = r.render(*sc, cam, W, H, g, ro);
    benchmark::DoNotOptimize(g.depth.data());
  }
}

// Args: width, height, style, paper on/off, threads.
#define STYLES(T)                                                                                   \
  Args({1280, 1024, int(Style::Lambert), 0, T})->Args({1280, 1024, int(Style::Watercolor), 0, T})  \
      ->Args({1280, 1024, int(Style::Watercolor), 1, T})->Args({1280, 1024, int(Style::Binary), 0, T}) \
      ->Args({1280, 1024, int(Style::Collage), 0, T})->Args({1280, 1024, int(Style::Toon), 0, T})
BENCHMARK(BM_Style)->STYLES(2)->STYLES(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Raster)->Args({1280, 1024, 2})->Args({1280, 1024, 1})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
