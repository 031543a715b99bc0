// SPDX-License-Identifier: GPL-3.0-or-later
// Video simplification benchmarks (thesis Part II ch. 1; §3 reports ~30 s a
// frame for the 7×7×9 element as an After Effects plug-in). Frames of
// opencv-doc's vtest.avi ($DCURVES_DATA/opencv, scripts/setup) resized
// (INTER_AREA) to 640×480; skipped when absent.
//  - disk/R: one 640×480 channel dilated by the octagon of radius R (line
//    decomposition, van Herk / Gil-Werman), against OpenCV's cv::dilate
//    with its elliptic element of the same diameter (cost ∝ its area):
//    the peer in the same run.
//  - flow/dis, flow/farneback: one 640×480 flow field.
//  - frame: one frame of `dcurves simplify-video`'s filter in steady state
//    (the window full): both flows, the outlier maps and the four 3D passes
//    of the default 7×7×9 element; counters flow_ms and filter_ms split it.
// Wall-clock times (the work is multithreaded).
#include <dcurves/convert/video.h>
#include <dcurves/image/frames.h>

#include "bench_photos.h"
#include "video_morph.h"

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <vector>

using namespace dcurves;

namespace {

const std::vector<Image>& clip() {
  static const std::vector<Image> frames = [] {
    std::vector<Image> v;
    auto r = FrameReader::open((bench::data_dir() / "vtest.avi").string());
    if (!r) return v;
    Image f;
    while (v.size() < 40) {
      auto got = r->read(&f);
      if (!got || !*got) break;
      v.push_back(bench::resized(f, 640, 480));
    }
    return v;
  }();
  return frames;
}

void disk(benchmark::State& state) {
  if (clip().empty()) return state.SkipWithError("missing vtest.avi");
  const video::Plane p = video::to_rgb8(clip()[0])[1];
  video::Plane out;
  for (auto _ : state) {
    video::morph_disk(p, int(state.range(0)), video::Morph::Dilate, &out);
    benchmark::DoNotOptimize(out.v.data());
  }
  state.SetLabel("640x480, one channel");
}

void disk_opencv(benchmark::State& state) {
  if (clip().empty()) return state.SkipWithError("missing vtest.avi");
  const video::Plane p = video::to_rgb8(clip()[0])[1];
  cv::Mat in(p.height, p.width, CV_8UC1, const_cast<std::uint8_t*>(p.v.data())), out;
  const int d = 2 * int(state.range(0)) + 1;
  const cv::Mat k = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(d, d));
  for (auto _ : state) {
    cv::dilate(in, out, k);
    benchmark::DoNotOptimize(out.data);
  }
  state.SetLabel("640x480, one channel (peer: cv::dilate, elliptic element)");
}

void flow(benchmark::State& state, OpticalFlowMethod m) {
  if (clip().size() < 2) return state.SkipWithError("missing vtest.avi");
  const video::Plane a = video::grey(video::to_rgb8(clip()[10])), b = video::grey(video::to_rgb8(clip()[11]));
  video::FlowEstimator est(m);
  for (auto _ : state) {
    auto f = est(a, b);
    benchmark::DoNotOptimize(f.uv.data());
  }
  state.SetLabel("640x480, one direction");
}

void frame(benchmark::State& state) {
  const auto& v = clip();
  if (v.size() < 40) return state.SkipWithError("missing vtest.avi");
  auto s = VideoSimplifier::create(640, 480, {});
  std::vector<Image> out;
  std::size_t next = 0;
  // Fill the window: from here on each push filters one frame in every pass.
  for (; next < 17; ++next) (void)s->push(v[next], &out);
  const VideoSimplifyStats before = s->stats();
  long frames = 0;
  for (auto _ : state) {
    (void)s->push(v[next++ % v.size()], &out);
    ++frames;
    if (out.size() > 4) out.clear();
  }
  const VideoSimplifyStats& after = s->stats();
  state.counters["flow_ms"] = (after.flow_seconds - before.flow_seconds) * 1e3 / frames;
  state.counters["filter_ms"] = (after.filter_seconds - before.filter_seconds) * 1e3 / frames;
  state.SetLabel("640x480, 7x7x9, DIS");
}

}  // namespace

BENCHMARK(disk)->DenseRange(1, 4)->Arg(7)->Arg(15)->Arg(31)->Unit(benchmark::kMillisecond);
BENCHMARK(disk_opencv)->DenseRange(1, 4)->Arg(7)->Arg(15)->Arg(31)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(flow, dis, OpticalFlowMethod::Dis)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(flow, farneback, OpticalFlowMethod::Farneback)->Unit(benchmark::kMillisecond);
BENCHMARK(frame)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
