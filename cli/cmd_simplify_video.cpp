// SPDX-License-Identifier: GPL-3.0-or-later
// simplify-video: temporally coherent detail removal for video (thesis
// Part II ch. 1): closing then opening with a flow-following, tapered
// spatiotemporal element (convert/video.h), streamed frame by frame from a
// video or a frame pattern to a video or a frame pattern (image/frames.h).
#include "commands.h"
#include "files.h"
#include "vision_commands.h"

#include <dcurves/convert/video.h>
#include <dcurves/core/file.h>
#include <dcurves/image/frames.h>
#include <dcurves/image/image_io.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

namespace dcurves::cli {

namespace {

namespace fs = std::filesystem;

}  // namespace

void add_simplify_video(CLI::App& app, int& status) {
  struct Opts {
    std::string in, out, flow = "dis", taper = "round";
    VideoSimplifyOptions v;
    double fps = 25;
    long max_frames = 0;
    bool verbose = false, quiet = false, force = false;
    int threads = 0, quality = ImageWriteOptions{}.quality;
    ProgressMode progress = ProgressMode::Auto;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = app.add_subcommand("simplify-video", kSimplifyVideoHelp);
  sub->add_option("input", o->in,
                  "Input video (.mp4, .avi, .mov, .mkv, ...: what OpenCV reads) or numbered images\n"
                  "named by a pattern such as frames/%04d.png (starting at 0 to 4, without gaps)")
      ->required();
  sub->add_option("-o,--output", o->out,
                  "Output video (.mp4: mp4v, .avi: MJPG) or frame pattern (frames/%04d.png, numbered\n"
                  "from 0; any image format); nothing is in place until every frame is written")
      ->required();
  sub->add_option("--size", o->v.size,
                  "Diameter of the disk at the element's middle frame, pixels: odd, 1-255\n"
                  "(default 7); features narrower than it are removed, light and dark")
      ->check(range(1, 255))
      ->check(odd_number());
  sub->add_option("--frames", o->v.frames,
                  "Temporal extent of the element, frames: odd, 1-99 (default 9; 1: each frame\n"
                  "filtered alone)")
      ->check(range(1, 99))
      ->check(odd_number());
  sub->add_option("--flow", o->flow,
                  "Optical flow the element follows: dis (DIS, Kroeger et al. 2016; the default) or\n"
                  "farneback (Farneback 2003)")
      ->check(CLI::IsMember({"dis", "farneback"}));
  sub->add_option("--threshold", o->v.threshold,
                  "Outlier threshold: a flow vector is trusted where the 3x3 mean RGB colours (values\n"
                  "0-1) at its two ends are at most this L2 distance apart (default 0.1); the element\n"
                  "ends in time at the first untrusted step. Larger values trust more motion")
      ->check(positive(100));
  sub->add_option("--taper", o->taper,
                  "How the disks shrink towards the element's first and last frames, so that features\n"
                  "appear and disappear gradually: round (slices of a ball, the default: radii\n"
                  "2 2 3 3 3 3 3 2 2 for 7x7x9), linear (a double cone: 1 1 2 2 3 2 2 1 1; flickers\n"
                  "more) or none (the same disk in every frame, Fig. 1.4c)")
      ->check(CLI::IsMember({"round", "linear", "none"}));
  sub->add_option("--fps", o->fps,
                  "Frame rate, frames a second: a frame pattern's (default 25); a video keeps its own\n"
                  "unless --fps is given")
      ->check(range(1e-3, 1000.0));
  sub->add_option("--max-frames", o->max_frames, "Process at most the first N frames (default: all)")
      ->check(range(1, double(FrameReadOptions{}.max_frames)));
  add_threads_option(sub, o->threads, "-j,--threads");
  sub->add_flag("-v,--verbose", o->verbose,
                "Print the frame count, size and the flow and filter time per frame to stderr");
  sub->add_flag("-q,--quiet", o->quiet, "No progress display");
  add_progress_option(sub, o->progress);
  add_quality_option(sub, o->quality);
  add_force_flag(sub, o->force);
  sub->callback([o, sub, &status] {
    auto fail = [&status](const Error& e) { status = report("simplify-video", e); };
    const auto start = std::chrono::steady_clock::now();
    const std::string in = o->in, out = o->out;
    if (in == "-" || out == "-")
      return fail(make_error(ErrorCode::Argument,
                             "standard input and output (-) are not supported for video: give a file "
                             "or a frame pattern"));
    // Everything is checked before any file is read or created.
    if (Status st = check_video_names(in, out, o->force); !st) return fail(st.error());

    VideoSimplifyOptions v = o->v;
    v.flow = o->flow == "farneback" ? OpticalFlowMethod::Farneback : OpticalFlowMethod::Dis;
    v.taper = o->taper == "linear" ? Taper::Linear : o->taper == "none" ? Taper::None : Taper::Round;
    v.threads = clamp_threads(o->threads, o->verbose, "simplify-video");
    FrameReadOptions ro;
    ro.fps = o->fps;
    auto reader = FrameReader::open(in, ro);
    if (!reader) return fail(reader.error());
    const FrameInfo info = reader->info();
    const double fps = sub->count("--fps") ? o->fps : info.fps;
    long total = info.frames > 0 ? info.frames : 0;
    if (o->max_frames > 0) total = total > 0 ? std::min(total, o->max_frames) : o->max_frames;
    ProgressReporter bar("simplify-video", o->progress, o->verbose, o->quiet);
    bar.stage("frame", total, "frame");
    // The frames filtered (they lag the frames read by up to 2·(frames − 1);
    // finish() filters the last ones).
    v.progress = [&bar](long frames_out) { bar.update(frames_out); };
    auto filter = VideoSimplifier::create(info.width, info.height, v);
    if (!filter) return fail(filter.error());

    // The writer is opened at the first frame (an empty video creates
    // nothing); on any error it is destroyed unclosed, which removes what
    // it wrote, so nothing is left at OUT.
    std::optional<FrameWriter> writer;
    FrameWriteOptions wo;
    wo.file.force = o->force;
    wo.image.quality = o->quality;
    std::vector<Image> ready;
    auto drain = [&]() -> Status {
      for (const Image& f : ready) {
        if (Status st = writer->write(f); !st) return st;
      }
      ready.clear();
      return Ok{};
    };
    Image frame;
    long read = 0;
    while (o->max_frames == 0 || read < o->max_frames) {
      auto got = reader->read(&frame);
      if (!got) return fail(got.error());
      if (!*got) break;
      ++read;
      if (!writer) {
        auto w = FrameWriter::open(out, fps, info.width, info.height, wo);
        if (!w) return fail(w.error());
        writer.emplace(std::move(*w));
      }
      if (Status st = filter->push(frame, &ready); !st) return fail(st.error());
      if (Status st = drain(); !st) return fail(st.error());
    }
    if (read == 0) return fail(make_error(ErrorCode::Io, "no frames in the video", in));
    if (Status st = filter->finish(&ready); !st) return fail(st.error());
    if (Status st = drain(); !st) return fail(st.error());
    bar.finish();
    const long written = writer->frames();
    if (Status st = writer->close(); !st) return fail(st.error());
    if (o->verbose) {
      const VideoSimplifyStats& s = filter->stats();
      const double n = double(std::max(1L, written));
      const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::fprintf(stderr,
                   "simplify-video: %ld frames, %dx%d px, %g fps; element %dx%dx%d, %s taper, %s flow, "
                   "threshold %g\n"
                   "simplify-video: flow %.1f ms, filter %.1f ms per frame; total %.2f s\n",
                   written, info.width, info.height, fps, v.size, v.size, v.frames,
                   o->taper.c_str(), o->flow.c_str(), v.threshold,
                   s.flow_seconds * 1e3 / n, s.filter_seconds * 1e3 / n, total_s);
    }
    status = 0;
  });
}

}  // namespace dcurves::cli
