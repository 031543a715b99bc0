// SPDX-License-Identifier: GPL-3.0-or-later
// Speed of the video watercolor's advection and compositing (thesis Part III
// ch. 6; the target: ≤ 50 ms a 640×480 frame on 2 cores, flow
// excluded). Steady state: the filter first takes 90 frames (its window of
// max τ frames fills), then each iteration pushes one frame with its exact
// motion (a pan: no optical flow is computed) and takes the frame that
// comes out. "clip60" times a whole 60-frame clip instead (creation and the
// window's first fill included). docs/PERFORMANCE.md, "Video watercolor".
#include <dcurves/convert/watercolor.h>

#include "synthetic_video.h"

#include <benchmark/benchmark.h>

#include <vector>

using namespace dcurves;

namespace {

// A failed push or finish ends the benchmark with its message.
bool ok(benchmark::State& state, const Status& s) {
  if (!s) state.SkipWithError(s.error().to_string().c_str());
  return bool(s);
}

struct Clip {
  std::vector<Image> frames;
  MotionField b, f;
  Clip(int W, int H) : b{W, H, std::vector<float>(2 * std::size_t(W) * H)}, f(b) {
    for (int t = 0; t < 4; ++t)
      frames.push_back(testing::spots_frame(W, H, t, [](double x, double y, int k, double* u, double* v) {
        *u = x - 1.5 * k, *v = y - 0.5 * k;
      }, 0));
    for (std::size_t k = 0; k < b.uv.size(); k += 2) b.uv[k] = -1.5f, b.uv[k + 1] = -0.5f, f.uv[k] = 1.5f, f.uv[k + 1] = 0.5f;
  }
};

void BM_WatercolorFrame(benchmark::State& state) {
  const int W = int(state.range(0)), H = int(state.range(1));
  Clip c(W, H);
  WatercolorOptions o;
  o.advection = static_cast<Advection>(state.range(2));
  auto w = WatercolorVideo::create(W, H, o);
  std::vector<WatercolorFrame> out;
  long t = 0;
  for (; t < 90; ++t, out.clear())
    if (!ok(state, w->push(c.frames[t % 4], c.b, c.f, &out))) return;
  for (auto _ : state) {
    if (!ok(state, w->push(c.frames[t++ % 4], c.b, c.f, &out))) return;
    benchmark::DoNotOptimize(out.data());
    out.clear();
  }
}

void BM_WatercolorClip60(benchmark::State& state) {
  const int W = int(state.range(0)), H = int(state.range(1)), N = 60;
  const auto mode = static_cast<Advection>(state.range(2));
  std::vector<Image> clip;
  for (int t = 0; t < 4; ++t)
    clip.push_back(testing::spots_frame(W, H, t, [](double x, double y, int k, double* u, double* v) {
      *u = x - 1.5 * k, *v = y - 0.5 * k;
    }, 0));
  MotionField b{W, H, std::vector<float>(2 * std::size_t(W) * H)}, f = b;
  for (std::size_t k = 0; k < b.uv.size(); k += 2) b.uv[k] = -1.5f, b.uv[k + 1] = -0.5f, f.uv[k] = 1.5f, f.uv[k + 1] = 0.5f;
  WatercolorOptions o;
  o.advection = mode;
  for (auto _ : state) {
    auto w = WatercolorVideo::create(W, H, o);
    std::vector<WatercolorFrame> out;
    for (int t = 0; t < N; ++t) {
      if (!ok(state, w->push(clip[t % 4], b, f, &out))) return;
      out.clear();
    }
    if (!ok(state, w->finish(&out))) return;
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["ms_per_frame"] =
      benchmark::Counter(double(N) * 1e-3, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

}  // namespace

BENCHMARK(BM_WatercolorFrame)
    ->ArgNames({"w", "h", "mode"})
    ->Args({640, 480, int(Advection::Bidirectional)})
    ->Args({640, 480, int(Advection::MaxBecker)})
    ->Args({1280, 720, int(Advection::Bidirectional)})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);
BENCHMARK(BM_WatercolorClip60)
    ->ArgNames({"w", "h", "mode"})
    ->Args({640, 480, int(Advection::Bidirectional)})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);

BENCHMARK_MAIN();
