// SPDX-License-Identifier: GPL-3.0-or-later
// Speed of the intrinsic-image solver (thesis Part IV ch. 7; the issue's
// target: 800×600 with about 50 strokes ≤ 2 s on 2 cores, matrix and
// solve). The input is the ground-truth scene of bench/intrinsic_truth.h
// with its 50 scripted strokes.
//   BM_Matrix:      set_image alone (linearise, pyramid with k-means, G_k per window)
//   BM_Solve:       solve alone (constraints, coarse-to-fine solve, R = I/s)
//   BM_Total:       both, as the one-shot decompose_intrinsic
//   BM_EigenDirect: both, one level factored by Eigen's SimplicialLDLT (the
//                   exact solution of the finest windows; the issue's "Eigen
//                   or our own multigrid-preconditioned CG: measure both")
// Arguments: width, height, colored (0/1), threads. docs/PERFORMANCE.md,
// "Intrinsic images".
#include <dcurves/convert/intrinsic.h>

#include "intrinsic_truth.h"

#include <benchmark/benchmark.h>

#include <map>
#include <utility>

using namespace dcurves;

namespace {

struct Input {
  bench::TruthScene truth;
  StrokeSet strokes;
};

const Input* input(int w, int h, bool colored) {
  static std::map<std::tuple<int, int, bool>, Input> cache;
  auto key = std::make_tuple(w, h, colored);
  auto it = cache.find(key);
  if (it == cache.end()) {
    bench::TruthSceneOptions so;
    so.width = w;
    so.height = h;
    so.colored_light = colored;
    auto t = bench::make_truth_scene(so);
    if (!t) return nullptr;
    Input in;
    in.truth = std::move(t.value());
    in.strokes = bench::scripted_strokes(in.truth);
    it = cache.emplace(key, std::move(in)).first;
  }
  return &it->second;
}

IntrinsicOptions options(const benchmark::State& state) {
  IntrinsicOptions o;
  o.colored = state.range(2) != 0;
  o.threads = int(state.range(3));
  return o;
}

void report(benchmark::State& state, const Intrinsic& d) {
  state.counters["levels"] = d.stats.levels;
  state.counters["fine_iterations"] = d.stats.iterations.empty() ? 0 : d.stats.iterations[0];
}

void BM_Matrix(benchmark::State& state) {
  const Input* in = input(int(state.range(0)), int(state.range(1)), state.range(2) != 0);
  if (!in) return state.SkipWithError("the scene failed to render");
  const IntrinsicOptions o = options(state);
  for (auto _ : state) {
    IntrinsicSolver s;
    if (!s.set_image(in->truth.image, o)) return state.SkipWithError("set_image failed");
    benchmark::DoNotOptimize(&s);
  }
}

void BM_Solve(benchmark::State& state) {
  const Input* in = input(int(state.range(0)), int(state.range(1)), state.range(2) != 0);
  if (!in) return state.SkipWithError("the scene failed to render");
  const IntrinsicOptions o = options(state);
  IntrinsicSolver s;
  if (!s.set_image(in->truth.image, o)) return state.SkipWithError("set_image failed");
  auto cov = cover_strokes(in->strokes, in->truth.width, in->truth.height);
  if (!cov) return state.SkipWithError("cover_strokes failed");
  for (auto _ : state) {
    auto d = s.solve(in->strokes, cov.value());
    if (!d) return state.SkipWithError("solve failed");
    benchmark::DoNotOptimize(d.value().illumination.data());
    report(state, d.value());
  }
  state.counters["strokes"] = double(in->strokes.strokes.size());
}

void total(benchmark::State& state, IntrinsicOptions o) {
  const Input* in = input(int(state.range(0)), int(state.range(1)), state.range(2) != 0);
  if (!in) return state.SkipWithError("the scene failed to render");
  for (auto _ : state) {
    auto d = decompose_intrinsic(in->truth.image, in->strokes, o);
    if (!d) return state.SkipWithError("decompose failed");
    benchmark::DoNotOptimize(d.value().illumination.data());
    report(state, d.value());
  }
  state.counters["strokes"] = double(in->strokes.strokes.size());
}

void BM_Total(benchmark::State& state) { total(state, options(state)); }

void BM_EigenDirect(benchmark::State& state) {
  IntrinsicOptions o = options(state);
  o.levels = 1;
  o.direct_max_pixels = std::size_t(1) << 30;
  total(state, o);
}

}  // namespace

BENCHMARK(BM_Matrix)->Args({800, 600, 0, 2})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Solve)->Args({800, 600, 0, 2})->Args({800, 600, 1, 2})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Total)
    ->Args({800, 600, 0, 2})
    ->Args({800, 600, 1, 2})
    ->Args({800, 600, 0, 1})
    ->Args({1600, 1200, 0, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_EigenDirect)->Args({400, 300, 0, 2})->Args({800, 600, 0, 2})->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

BENCHMARK_MAIN();
