// SPDX-License-Identifier: GPL-3.0-or-later
// FEM (mesh) renderer benchmarks on fish (../shared/peer-samples/orzan2008/
// fish.xml or $DCURVES_PEER_SAMPLES; skipped when absent), for the FEM vs
// multigrid table of docs/PERFORMANCE.md:
//  - mesh_build: build_mesh (triangulation + FEM solve), size-independent;
//  - mesh_raster/W/reuse: rasterize_mesh of the solved mesh (no blur) at
//    width W, into a fresh buffer (reuse 0) or a reused one (reuse 1);
//  - mesh_render: render_mesh (raster + blur) of the solved mesh;
//  - fem_total: build_mesh + render_mesh, what `render --renderer fem` does;
//  - multigrid: render() of the same document, cold, blur on.
#include <dcurves/format/io.h>
#include <dcurves/mesh/mesh.h>
#include <dcurves/mesh/outputs.h>
#include <dcurves/raster/render.h>

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

using namespace dcurves;

namespace {

const Document* fish() {
  static const auto doc = [] {
    const char* env = std::getenv("DCURVES_PEER_SAMPLES");
    const std::filesystem::path d =
        env ? std::filesystem::path(env)
            : std::filesystem::path(DCURVES_SOURCE_DIR).parent_path() / "shared" / "peer-samples" / "orzan2008";
    return load_document((d / "fish.xml").string());
  }();
  return doc ? &*doc : nullptr;
}

const Mesh* fish_mesh() {
  static const auto mesh = [] { return fish() ? build_mesh(*fish()) : Result<Mesh>(make_error(ErrorCode::Io, "")); }();
  return mesh ? &*mesh : nullptr;
}

void mesh_build(benchmark::State& st) {
  if (!fish()) return st.SkipWithError("peer file fish.xml absent");
  std::size_t tris = 0;
  for (auto _ : st) {
    auto m = build_mesh(*fish());
    if (!m) return st.SkipWithError(m.error().to_string().c_str());
    tris = m->triangles.size();
  }
  st.counters["triangles"] = double(tris);
}

void mesh_raster(benchmark::State& st) {
  const Mesh* m = fish_mesh();
  if (!m) return st.SkipWithError("fish mesh unavailable");
  const int W = int(st.range(0));
  const int H = int(std::lround(W * m->canvas.height / m->canvas.width));
  MeshRaster out;  // reused: steady state, as in an interactive viewer
  const bool reuse = st.range(1) != 0;
  for (auto _ : st) {
    if (reuse) {
      auto s = rasterize_mesh(*m, W, H, out);
      benchmark::DoNotOptimize(s);
    } else {
      auto r = rasterize_mesh(*m, W, H);
      benchmark::DoNotOptimize(r);
    }
  }
  st.counters["triangles"] = double(m->triangles.size());
  st.counters["ns_per_px"] = benchmark::Counter(double(W) * H * 1e-9, benchmark::Counter::kIsIterationInvariantRate |
                                                                       benchmark::Counter::kInvert);
}

void mesh_render(benchmark::State& st) {
  const Mesh* m = fish_mesh();
  if (!m) return st.SkipWithError("fish mesh unavailable");
  RenderOptions o;
  o.width = int(st.range(0));
  for (auto _ : st) {
    auto r = render_mesh(*m, o);
    benchmark::DoNotOptimize(r);
  }
}

void fem_total(benchmark::State& st) {
  if (!fish()) return st.SkipWithError("peer file fish.xml absent");
  RenderOptions o;
  o.width = int(st.range(0));
  for (auto _ : st) {
    auto m = build_mesh(*fish());
    if (!m) return st.SkipWithError(m.error().to_string().c_str());
    auto r = render_mesh(*m, o);
    benchmark::DoNotOptimize(r);
  }
}

void multigrid(benchmark::State& st) {
  if (!fish()) return st.SkipWithError("peer file fish.xml absent");
  RenderOptions o;
  o.width = int(st.range(0));
  Renderer r;
  r.warm_start = false;
  for (auto _ : st) {
    auto img = r.render(*fish(), o);
    benchmark::DoNotOptimize(img);
  }
}

void sizes(benchmark::internal::Benchmark* b) {
  for (int w : {512, 1024, 2048, 4096}) b->Arg(w);
  b->Unit(benchmark::kMillisecond)->UseRealTime();
}

}  // namespace

BENCHMARK(mesh_build)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(mesh_raster)
    ->ArgsProduct({{512, 1024, 2048, 4096}, {0, 1}})
    ->ArgNames({"", "reuse"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(mesh_render)->Apply(sizes);
BENCHMARK(fem_total)->Apply(sizes);
BENCHMARK(multigrid)->Apply(sizes);
BENCHMARK_MAIN();
