// SPDX-License-Identifier: GPL-3.0-or-later
// watercolor: a watercolor rendering of a video or of a diffusion-curve
// animation (thesis Part III): pigment compositing over each frame (ch. 4 §1)
// with a pigment texture that follows the motion by bidirectional texture
// advection (ch. 6 §2), streamed frame by frame (convert/watercolor.h).
// --simplify first removes the detail (convert/video.h, Part II ch. 1): the
// abstracted video with advected pigment of Fig. 6.4. The motion is the
// optical flow of the original frames, or for an animation the exact motion
// of its curves (convert/motion.h).
#include "commands.h"
#include "files.h"
#include "vision_commands.h"

#include <dcurves/convert/motion.h>
#include <dcurves/convert/video.h>
#include <dcurves/convert/watercolor.h>
#include <dcurves/core/file.h>
#include <dcurves/format/animation.h>
#include <dcurves/image/frames.h>
#include <dcurves/image/image_io.h>
#include <dcurves/raster/render.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <vector>

namespace dcurves::cli {

namespace {

namespace fs = std::filesystem;

constexpr int kMaxPeriod = 100000;  // WatercolorVideo::create's bound

// "15,30" -> the periods, or why not (1 to 4 integers, each 2..kMaxPeriod).
Result<std::vector<int>> parse_periods(const std::string& text) {
  std::vector<int> tau;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    long v = 0;
    if (!CLI::detail::lexical_cast(item, v))
      return make_error(ErrorCode::Argument, "'" + item + "' is not an integer");
    if (v < 2)
      return make_error(ErrorCode::Argument,
                        "Value " + item + " is below 2: a regeneration period is at least 2 frames");
    if (v > kMaxPeriod)
      return make_error(ErrorCode::Argument,
                        "Value " + item + " is above " + std::to_string(kMaxPeriod) + " frames");
    tau.push_back(int(v));
  }
  if (tau.empty() || tau.size() > 4 || (!text.empty() && text.back() == ','))
    return make_error(ErrorCode::Argument, "give 1 to 4 periods separated by commas, such as 15,30");
  return tau;
}

CLI::Validator periods() {
  return CLI::Validator(
      [](std::string& input) -> std::string {
        auto t = parse_periods(input);
        return t ? std::string() : t.error().message;
      },
      "A[,B,...]");
}

// A scanned texture (--pigment, --paper): any image read_image reads, made
// periodic. Errors name the option and the file.
Result<GreyTexture> load_texture(const std::string& option, const std::string& path) {
  auto image = read_image(path);
  if (!image) {
    Error e = image.error();
    if (e.file.empty()) e.file = path;
    e.message = option + ": not a readable image: " + e.message;
    return e;
  }
  auto t = periodic_texture(*image);
  if (!t) return make_error(ErrorCode::Invalid, option + ": " + t.error().message, path);
  return t;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

void add_watercolor(CLI::App& app, int& status) {
  struct Opts {
    std::string in, out, tau = "15,30", pigment, paper, flow = "dis", advection = "bidirectional";
    WatercolorOptions w;
    VideoSimplifyOptions v;
    bool simplify = false, plain_contrast = false, optical_flow = false;
    double fps = 25;
    long max_frames = 0;
    int width = 0, height = 0;
    bool verbose = false, quiet = false, force = false;
    int threads = 0, quality = ImageWriteOptions{}.quality;
    ProgressMode progress = ProgressMode::Auto;
  };
  auto o = std::make_shared<Opts>();
  const WatercolorOptions defaults;
  CLI::App* sub = app.add_subcommand("watercolor", kWatercolorHelp);
  sub->add_option("input", o->in,
                  "Input video (.mp4, .avi, .mov, .mkv, ...: what OpenCV reads), numbered images named\n"
                  "by a pattern such as frames/%04d.png (starting at 0 to 4, without gaps), or a\n"
                  "diffusion-curve animation (.svg, .svgz: frame k at t0 + k/fps, from the first\n"
                  "keyframe to the last inclusive, as `dcurves animate`)")
      ->required();
  sub->add_option("-o,--output", o->out,
                  "Output video (.mp4: mp4v, .avi: MJPG) or frame pattern (frames/%04d.png, numbered\n"
                  "from 0; any image format); nothing is in place until every frame is written")
      ->required();
  sub->add_option("--tau", o->tau,
                  "The regeneration periods of the pairs of texture layers, frames: 1 to 4 integers,\n"
                  "each >= 2 (default 15,30: 15 corrects disocclusions fast, 30 keeps slow motion\n"
                  "visible; ch. 6 §2.5)")
      ->check(periods());
  sub->add_option("--advection", o->advection,
                  "How the pigment texture follows the motion: bidirectional (the thesis' forward and\n"
                  "reverse layers, the default), or a baseline for comparison: max-becker (two\n"
                  "forward layers per pair, Max & Becker 1995), shower-door (the texture fixed on the\n"
                  "screen), every-frame (a new random offset each frame)")
      ->check(CLI::IsMember({"bidirectional", "max-becker", "shower-door", "every-frame"}));
  sub->add_flag("--plain-contrast", o->plain_contrast,
                "The thesis' plain weighted sum of the layers (its contrast drops where they blend);\n"
                "by default the blend is divided by its expected RMS");
  sub->add_option("--pigment", o->pigment,
                  "A scanned pigment texture (any image dcurves reads: PNG, JPEG, TIFF, ...): its\n"
                  "luma, made periodic (periodic-plus-smooth decomposition); default: gradient-noise\n"
                  "turbulence and pigment grain");
  sub->add_option("--paper", o->paper,
                  "A scanned paper texture, as --pigment; default: gradient-noise paper grain");
  sub->add_option("--pigment-strength", o->w.pigment,
                  "The pigment texture's strength: the RMS of its term in the density, 0-10\n"
                  "(default " + message_number(defaults.pigment) + "; 0: none)")
      ->check(range(0, 10));
  sub->add_option("--paper-strength", o->w.paper,
                  "The paper grain's strength (fixed on the screen), 0-10 (default " +
                      message_number(defaults.paper) + "; 0: none)")
      ->check(range(0, 10));
  sub->add_option("--scale", o->w.scale,
                  "Screen pixels per texel (default " + message_number(defaults.scale) +
                      "; 2 makes the grains twice as large)")
      ->check(positive(1000));
  sub->add_option("--seed", o->w.seed,
                  "Seed of the generated textures (default " + std::to_string(defaults.seed) + ")");
  sub->add_option("--flow", o->flow,
                  "Optical flow the texture follows (and --simplify's element): dis (DIS, Kroeger et\n"
                  "al. 2016; the default) or farneback (Farneback 2003); computed on the original\n"
                  "frames, before --simplify")
      ->check(CLI::IsMember({"dis", "farneback"}));
  CLI::Option* simplify = sub->add_flag(
      "--simplify", o->simplify,
      "Remove the detail first, as `dcurves simplify-video` (thesis Part II ch. 1): the\n"
      "abstracted video, its pigment advected along the original frames' motion (Fig. 6.4)");
  sub->add_option("--size", o->v.size,
                  "--simplify's disk diameter, pixels: odd, 1-255 (default 7)")
      ->check(range(1, 255))
      ->check(odd_number())
      ->needs(simplify);
  sub->add_option("--frames", o->v.frames, "--simplify's temporal extent, frames: odd, 1-99 (default 9)")
      ->check(range(1, 99))
      ->check(odd_number())
      ->needs(simplify);
  sub->add_flag("--optical-flow", o->optical_flow,
                "An animation's motion from the optical flow of its rendered frames instead of the\n"
                "exact motion of its curves (for comparison)");
  sub->add_option("-w,--width", o->width,
                  "An animation's output width in pixels; the height keeps the aspect ratio")
      ->check(range(1, kMaxOutputSide))
      ->excludes(sub->add_option("-H,--height", o->height,
                                 "An animation's output height in pixels; the width keeps the aspect ratio "
                                 "(-H: -h is --help)")
                     ->check(range(1, kMaxOutputSide)));
  sub->add_option("--fps", o->fps,
                  "Frame rate, frames a second: a frame pattern's (default 25) or an animation's\n"
                  "(default 24); a video keeps its own unless --fps is given")
      ->check(range(1e-3, 1000.0));
  sub->add_option("--max-frames", o->max_frames, "Process at most the first N frames (default: all)")
      ->check(range(1, double(FrameReadOptions{}.max_frames)));
  add_threads_option(sub, o->threads, "-j,--threads");
  sub->add_flag("-v,--verbose", o->verbose,
                "Print the frame count, size, periods and the time per frame of each stage to stderr");
  sub->add_flag("-q,--quiet", o->quiet, "No progress display");
  add_progress_option(sub, o->progress);
  add_quality_option(sub, o->quality);
  add_force_flag(sub, o->force);
  sub->callback([o, sub, &status] {
    auto fail = [&status](const Error& e) { status = report("watercolor", e); };
    const auto start = std::chrono::steady_clock::now();
    const std::string in = o->in, out = o->out;
    if (in == "-" || out == "-")
      return fail(make_error(ErrorCode::Argument,
                             "standard input and output (-) are not supported for video: give a file "
                             "or a frame pattern"));
    // Everything is checked before any file is read or created.
    const bool in_pattern = is_frame_pattern(in);
    const std::string in_ext = lower_extension(in);
    const bool animation = !in_pattern && (in_ext == ".svg" || in_ext == ".svgz");
    if (!animation) {
      for (const char* opt : {"--optical-flow", "--width", "--height"})
        if (sub->count(opt))
          return fail(make_error(ErrorCode::Argument,
                                 std::string(opt) + " is for an animation input (.svg, .svgz); a video "
                                                    "keeps its motion and size"));
    }
    std::vector<std::string> textures;  // inputs too: an output must not replace them
    for (const std::string& t : {o->pigment, o->paper})
      if (!t.empty()) textures.push_back(t);
    if (Status st = check_video_names(in, out, o->force, textures); !st) return fail(st.error());

    WatercolorOptions w = o->w;
    auto tau = parse_periods(o->tau);
    if (!tau) return fail(make_error(ErrorCode::Argument, "--tau: " + tau.error().message));
    w.tau = *tau;
    w.advection = o->advection == "max-becker"    ? Advection::MaxBecker
                  : o->advection == "shower-door" ? Advection::ShowerDoor
                  : o->advection == "every-frame" ? Advection::EveryFrame
                                                  : Advection::Bidirectional;
    w.normalize_contrast = !o->plain_contrast;
    w.flow = o->flow == "farneback" ? OpticalFlowMethod::Farneback : OpticalFlowMethod::Dis;
    w.threads = clamp_threads(o->threads, o->verbose, "watercolor");
    if (!o->pigment.empty()) {
      auto t = load_texture("--pigment", o->pigment);
      if (!t) return fail(t.error());
      w.pigment_texture = std::move(*t);
    }
    if (!o->paper.empty()) {
      auto t = load_texture("--paper", o->paper);
      if (!t) return fail(t.error());
      w.paper_texture = std::move(*t);
    }
    VideoSimplifyOptions v = o->v;
    v.flow = w.flow;
    v.threads = w.threads;

    // The source: a FrameReader, or an animation's frames rendered here.
    std::optional<FrameReader> reader;
    std::optional<Animation> anim;
    RenderOptions ro;
    int width = 0, height = 0;
    double fps = o->fps, t0 = 0;
    long total = 0;
    if (animation) {
      auto a = read_animation_file(in);
      if (!a) return fail(a.error());
      anim.emplace(std::move(*a));
      t0 = anim->keyframes.front().time;
      if (!sub->count("--fps")) fps = 24;
      const double span = (anim->keyframes.back().time - t0) * fps;
      constexpr double kMaxFrames = 1e6;
      if (!(span < kMaxFrames))
        return fail(make_error(ErrorCode::Limit, "more than " + message_number(kMaxFrames) + " frames (" +
                                                     message_number(span / fps) + " s at " +
                                                     message_number(fps) + " fps)"));
      total = long(std::floor(span + 1e-9)) + 1;
      ro.width = o->width;
      ro.height = o->height;
      ro.threads = w.threads;
      auto size = output_size(frame_at(*anim, t0), ro);
      if (!size) return fail(size.error());
      width = size->width, height = size->height;
    } else {
      FrameReadOptions fo;
      fo.fps = o->fps;
      auto r = FrameReader::open(in, fo);
      if (!r) return fail(r.error());
      reader.emplace(std::move(*r));
      const FrameInfo& info = reader->info();
      width = info.width, height = info.height;
      if (!sub->count("--fps")) fps = info.fps;
      total = info.frames > 0 ? info.frames : 0;
    }
    if (o->max_frames > 0) total = total > 0 ? std::min(total, o->max_frames) : o->max_frames;
    // The exact motion of an animation, where the advection follows motion.
    const bool exact = animation && !o->optical_flow &&
                       (w.advection == Advection::Bidirectional || w.advection == Advection::MaxBecker);

    ProgressReporter bar("watercolor", o->progress, o->verbose, o->quiet);
    bar.stage("frame", total, "frame");
    w.progress = [&bar](long frames_out) { bar.update(frames_out); };
    auto wc = WatercolorVideo::create(width, height, w);
    if (!wc) return fail(wc.error());
    std::optional<VideoSimplifier> simplifier;
    if (o->simplify) {
      auto s = VideoSimplifier::create(width, height, v);
      if (!s) return fail(s.error());
      simplifier.emplace(std::move(*s));
    }

    // The writer is opened at the first frame; on any error it is destroyed
    // unclosed, which removes what it wrote, so nothing is left at OUT.
    std::optional<FrameWriter> writer;
    FrameWriteOptions wo;
    wo.file.force = o->force;
    wo.image.quality = o->quality;
    // What the watercolor needs beside a frame: the original frame (the
    // optical flow's source) or the exact motion. With --simplify it waits
    // here for the simplifier's frame of the same index (frames come out
    // in order).
    struct Motion {
      Image original;
      MotionField backward, forward;
    };
    std::deque<Motion> pending;
    std::vector<Image> simple;
    std::vector<WatercolorFrame> ready;
    double simplify_s = 0, render_s = 0, motion_s = 0;
    auto watercolor = [&](const Image& frame, const Motion& m) -> Status {
      if (exact) return wc->push(frame, m.backward, m.forward, &ready);
      return wc->push(frame, m.original.rgb.empty() ? frame : m.original, &ready);
    };
    auto drain = [&]() -> Status {
      for (const WatercolorFrame& f : ready)
        if (Status st = writer->write(f.image); !st) return st;
      ready.clear();
      return Ok{};
    };
    // The next input frame.
    auto push = [&](const Image& frame, Motion m) -> Status {
      if (!writer) {
        auto fw = FrameWriter::open(out, fps, width, height, wo);
        if (!fw) return fw.error();
        writer.emplace(std::move(*fw));
      }
      if (!simplifier) {
        if (Status st = watercolor(frame, m); !st) return st;
        return drain();
      }
      if (!exact) m.original = frame;
      pending.push_back(std::move(m));
      const auto s0 = std::chrono::steady_clock::now();
      if (Status st = simplifier->push(frame, &simple); !st) return st;
      simplify_s += seconds_since(s0);
      for (const Image& s : simple) {
        if (Status st = watercolor(s, pending.front()); !st) return st;
        pending.pop_front();
        if (Status st = drain(); !st) return st;
      }
      simple.clear();
      return Ok{};
    };
    long read = 0;
    if (anim) {
      const long frames = total;
      auto doc_at = [&](long k) { return frame_at(*anim, t0 + double(k) / fps); };
      Renderer r;  // warm-started from the previous frame's solution
      RenderOptions mo = ro;
      // One per direction: each warm-starts from its previous solve.
      MotionRenderer to_prev, to_next;
      Document prev, cur = doc_at(0), next;
      for (long k = 0; k < frames; ++k) {
        if (k + 1 < frames) next = doc_at(k + 1);
        const auto r0 = std::chrono::steady_clock::now();
        auto img = r.render(cur, ro);
        if (!img) return fail(img.error());
        render_s += seconds_since(r0);
        Motion m;
        if (exact) {
          const auto m0 = std::chrono::steady_clock::now();
          if (k > 0) {
            auto b = to_prev.render(cur, prev, mo);
            if (!b) return fail(b.error());
            m.backward = std::move(*b);
          }
          // Max & Becker's layers all run forwards: no forward motion.
          if (k + 1 < frames && w.advection == Advection::Bidirectional) {
            auto f = to_next.render(cur, next, mo);
            if (!f) return fail(f.error());
            m.forward = std::move(*f);
          }
          motion_s += seconds_since(m0);
        }
        ++read;
        if (Status st = push(*img, std::move(m)); !st) return fail(st.error());
        prev = std::move(cur);
        cur = std::move(next);
      }
    } else {
      Image frame;
      while (o->max_frames == 0 || read < o->max_frames) {
        auto got = reader->read(&frame);
        if (!got) return fail(got.error());
        if (!*got) break;
        ++read;
        if (Status st = push(frame, Motion{}); !st) return fail(st.error());
      }
      if (read == 0) return fail(make_error(ErrorCode::Io, "no frames in the video", in));
    }
    if (simplifier) {
      const auto s0 = std::chrono::steady_clock::now();
      if (Status st = simplifier->finish(&simple); !st) return fail(st.error());
      simplify_s += seconds_since(s0);
      for (const Image& s : simple) {
        if (Status st = watercolor(s, pending.front()); !st) return fail(st.error());
        pending.pop_front();
        if (Status st = drain(); !st) return fail(st.error());
      }
    }
    if (Status st = wc->finish(&ready); !st) return fail(st.error());
    if (Status st = drain(); !st) return fail(st.error());
    bar.finish();
    const long written = writer->frames();
    if (Status st = writer->close(); !st) return fail(st.error());
    if (o->verbose) {
      const WatercolorStats& s = wc->stats();
      const double n = double(std::max(1L, written));
      std::string taus;
      for (int t : w.tau) taus += (taus.empty() ? "" : ",") + std::to_string(t);
      const std::string motion = exact ? "exact motion" : o->flow + " flow";
      std::fprintf(stderr, "watercolor: %ld frames, %dx%d px, %g fps; periods %s, %s advection, %s%s\n",
                   written, width, height, fps, taus.c_str(), o->advection.c_str(), motion.c_str(),
                   simplifier ? ", simplified" : "");
      std::string times;
      char b[96];
      auto add = [&](const char* what, double sec) {
        std::snprintf(b, sizeof b, "%s%s %.1f ms", times.empty() ? "" : ", ", what, sec * 1e3 / n);
        times += b;
      };
      if (anim) add("render", render_s);
      if (exact) add("motion", motion_s);
      if (simplifier) add("simplify", simplify_s);
      if (!exact) add("flow", s.flow_seconds);
      add("advection", s.advection_seconds);
      std::fprintf(stderr, "watercolor: %s per frame; total %.2f s\n", times.c_str(), seconds_since(start));
    }
    status = 0;
  });
}

}  // namespace dcurves::cli
