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

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdlib>
#include <filesystem>
#include <string>

using namespace dcurves;

namespace {

std::filesystem::path data_dir() {
  if (const char* d = std::getenv("DCURVES_DATA")) return std::filesystem::path(d) / "opencv";
  const char* home = std::getenv("HOME");
  return std::filesystem::path(home ? home : ".") / ".cache" / "dcurves" / "opencv";
}

// The photo resized to width×height (height 0: keep the aspect ratio).
bool load(const std::string& name, int width, int height, Image* out) {
  auto img = read_image((data_dir() / name).string());
  if (!img) return false;
  cv::Mat src(img->height, img->width, CV_32FC3, img->rgb.data());
  if (height <= 0) height = static_cast<int>(std::lround(double(img->height) * width / img->width));
  cv::Mat dst;
  cv::resize(src, dst, cv::Size(width, height), 0, 0, cv::INTER_AREA);
  out->width = width;
  out->height = height;
  out->rgb.assign(dst.ptr<float>(), dst.ptr<float>() + std::size_t(width) * height * 3);
  return true;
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
