// SPDX-License-Identifier: GPL-3.0-or-later
// Raster renderer benchmarks (figures in docs/PERFORMANCE.md; scripts/bench
// runs them and prints a table). Documents:
//  - fish: ../shared/peer-samples/orzan2008/fish.xml (or $DCURVES_PEER_SAMPLES),
//    1220 curves; skipped when absent;
//  - synthetic: 1500 curves generated here (deterministic), so the benchmark
//    runs without the peer folder.
// Every iteration is a cold, converged render (no warm start) by one
// Renderer, so buffers are reused as in an animation. Counters: the phases
// of the last render (ms), CG steps (cycles), and ns per output pixel.
#include <dcurves/core/parallel.h>
#include <dcurves/format/io.h>
#include <dcurves/raster/render.h>

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <vector>

using namespace dcurves;

namespace {

std::filesystem::path peer(const char* name) {
  std::filesystem::path d = std::getenv("DCURVES_PEER_SAMPLES")
                                ? std::filesystem::path(std::getenv("DCURVES_PEER_SAMPLES"))
                                : std::filesystem::path(DCURVES_SOURCE_DIR).parent_path() / "shared" /
                                      "peer-samples" / "orzan2008";
  return d / name;
}

// 1500 curves on a 1000 x 700 canvas: open wavy cubic chains (3–8
// segments, 10–80 px each) with 1–3 colour stops per side and, on every
// third curve, a blur stop of 0.5–6 canvas px.
Document synthetic() {
  std::mt19937 rng(20080811);
  std::uniform_real_distribution<double> U(0, 1);
  Document d;
  d.canvas = {1000, 700};
  for (int k = 0; k < 1500; ++k) {
    Curve c;
    c.id = "s" + std::to_string(k);
    Vec2 p(U(rng) * 1000, U(rng) * 700);
    double a = U(rng) * 6.283;
    c.points.push_back(p);
    const int segs = 3 + int(U(rng) * 6);
    for (int s = 0; s < segs; ++s) {
      const double len = 10 + U(rng) * 70;
      const Vec2 dir(std::cos(a), std::sin(a));
      a += (U(rng) - 0.5) * 2.0;
      const Vec2 dir2(std::cos(a), std::sin(a));
      const Vec2 q = p + len * 0.5 * (dir + dir2);
      c.points.push_back(p + dir * (len / 3));
      c.points.push_back(q - dir2 * (len / 3));
      c.points.push_back(q);
      p = q;
    }
    for (auto* side : {&c.left, &c.right}) {
      const int n = 1 + int(U(rng) * 3);
      for (int i = 0; i < n; ++i)
        side->push_back({n == 1 ? 0.0 : double(i) / (n - 1), Rgb(U(rng), U(rng), U(rng))});
    }
    if (k % 3 == 0) c.blur = {{0, 0.5 + U(rng) * 5.5}};
    d.curves.push_back(std::move(c));
  }
  return d;
}

void run(benchmark::State& st, const Document& doc, bool blur) {
  RenderOptions o;
  o.width = int(st.range(0));
  o.blur = blur;
  Renderer r;
  r.warm_start = false;
  // One untimed render first: it allocates and first-touches the buffers,
  // which a reused Renderer (animation, editor) pays once. The one-shot cost
  // is what the whole-process figures of docs/PERFORMANCE.md show.
  Image last;
  if (auto img = r.render(doc, o)) last = std::move(*img);
  for (auto _ : st) {
    auto img = r.render(doc, o);
    if (!img) {
      st.SkipWithError(img.error().to_string().c_str());
      return;
    }
    last = std::move(*img);
    benchmark::DoNotOptimize(last.rgb.data());
  }
  const RenderStats& s = r.stats();
  st.counters["raster_ms"] = s.seconds_raster * 1e3;
  st.counters["solve_ms"] = s.seconds_solve * 1e3;
  st.counters["blur_ms"] = s.seconds_blur * 1e3;
  st.counters["blur_map_ms"] = s.seconds_blur_map * 1e3;
  st.counters["cycles"] = s.cycles;
  st.counters["pixels"] = double(last.width) * last.height;
  st.counters["ns_per_px"] = benchmark::Counter(double(last.width) * last.height * 1e-9,
                                                benchmark::Counter::kIsIterationInvariantRate |
                                                    benchmark::Counter::kInvert);
}

void render_fish(benchmark::State& st, bool blur) {
  static const auto doc = load_document(peer("fish.xml").string());
  if (!doc) {
    st.SkipWithError("peer file fish.xml absent");
    return;
  }
  run(st, *doc, blur);
}

// The one-shot render() (no reused Renderer): every call allocates and
// first-touches its buffers, as the Python module's Document.render() does.
void render_fish_oneshot(benchmark::State& st, bool blur) {
  static const auto doc = load_document(peer("fish.xml").string());
  if (!doc) {
    st.SkipWithError("peer file fish.xml absent");
    return;
  }
  RenderOptions o;
  o.width = int(st.range(0));
  o.blur = blur;
  for (auto _ : st) {
    auto img = dcurves::render(*doc, o);
    if (!img) {
      st.SkipWithError(img.error().to_string().c_str());
      return;
    }
    benchmark::DoNotOptimize(img->rgb.data());
  }
}

void render_synthetic(benchmark::State& st, bool blur) {
  static const Document doc = synthetic();
  run(st, doc, blur);
}

// One streaming pass over the output-size float RGB buffers: read one
// W x H x 3 float buffer, write another (what any render must at least do).
void stream_pass(benchmark::State& st) {
  const int W = int(st.range(0)), H = int(std::lround(W * 462.0 / 695.0));  // fish's aspect
  const std::size_t n = std::size_t(W) * H * 3;
  std::vector<float> in(n, 0.5f), out(n, 0.f);
  for (auto _ : st) {
    const float* a = in.data();
    float* b = out.data();
    dcurves::parallel_for(n, 65536, [&](std::size_t k0, std::size_t k1) {
      for (std::size_t k = k0; k < k1; ++k) b[k] = a[k] * 0.999f;
    });
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  st.SetBytesProcessed(std::int64_t(st.iterations()) * std::int64_t(2 * n * sizeof(float)));
  st.counters["pixels"] = double(W) * H;
}

void sizes(benchmark::internal::Benchmark* b) {
  for (int w : {256, 512, 1024, 2048, 4096}) b->Arg(w);
  b->Unit(benchmark::kMillisecond)->UseRealTime();
}

}  // namespace

BENCHMARK_CAPTURE(render_fish, noblur, false)->Apply(sizes);
BENCHMARK_CAPTURE(render_fish, blur, true)->Apply(sizes);
BENCHMARK_CAPTURE(render_fish_oneshot, noblur, false)->Apply(sizes);
BENCHMARK_CAPTURE(render_fish_oneshot, blur, true)->Apply(sizes);
BENCHMARK_CAPTURE(render_synthetic, noblur, false)->Apply(sizes);
BENCHMARK_CAPTURE(render_synthetic, blur, true)->Apply(sizes);
BENCHMARK(stream_pass)->Apply(sizes);
BENCHMARK_MAIN();
