// SPDX-License-Identifier: GPL-3.0-or-later
// keyframe and animate: keyframe animation (thesis ch. 3 §4, Fig. 3.10;
// spec §17 "Animation"). keyframe assembles drawings into one animation file;
// animate renders its frames, each warm-started from the previous solution.
#include "commands.h"
#include "files.h"

#include <dcurves/format/animation.h>
#include <dcurves/format/io.h>
#ifdef DCURVES_HAVE_raster
#include <dcurves/image/frames.h>
#include <dcurves/image/image_io.h>
#include <dcurves/image/video.h>
#include <dcurves/raster/render.h>

#endif

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <vector>

namespace dcurves::cli {

namespace {

namespace fs = std::filesystem;

std::string fmt(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

// "0,0.5,2" -> numbers (strictly increasing), or an Argument error.
Result<std::vector<double>> parse_times(const std::string& text) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(item, &used);
    } catch (...) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !std::isfinite(v))
      return make_error(ErrorCode::Argument, "--times: '" + item + "' is not a number");
    if (!out.empty() && !(v > out.back()))
      return make_error(ErrorCode::Argument, "--times: times must increase (" + fmt(v) + " after " +
                                                 fmt(out.back()) + ")");
    out.push_back(v);
  }
  return out;
}

std::string join_ids(const std::vector<std::string>& ids) {
  std::string s;
  for (const std::string& id : ids) s += (s.empty() ? "'" : ", '") + id + "'";
  return s;
}

}  // namespace

void add_keyframe(CLI::App& app, int& status) {
  struct Opts {
    std::vector<std::string> in;
    std::string out, times, easing = "linear", format;
    bool fade = false, force = false;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = app.add_subcommand(
      "keyframe",
      "Assemble drawings (.svg, .svgz or 2008 .xml, one per keyframe) into one animation file:\n"
      "curves are matched by id, and geometry, colours and blur are interpolated between\n"
      "keyframes (thesis ch. 3 §4). All inputs share one canvas; their curve ids must match\n"
      "unless --fade.");
  sub->add_option("inputs", o->in, "Keyframe drawings, in time order (one may be - for standard input)")->required();
  sub->add_option("-o,--output", o->out,
                  "Output animation (.svg, or .svgz gzipped; format 1.1; - for standard output\n"
                  "with --format); written atomically")
      ->required();
  sub->add_option("--times", o->times,
                  "T0,T1,...: keyframe times in seconds, increasing, one per input (default\n"
                  "0,1,2,...)");
  sub->add_option("--easing", o->easing,
                  "Easing of every interval: linear (default), hold, or cubic-bezier(x1 y1 x2 y2)\n"
                  "as CSS, e.g. 'cubic-bezier(0.42 0 0.58 1)'");
  sub->add_flag("--fade", o->fade,
                "Allow curves missing from some keyframes: they fade (their two sides converge\n"
                "to their mean) instead of being an error");
  add_format_option(sub, o->format, "svg or svgz");
  add_force_flag(sub, o->force);
  sub->callback([o, &status] {
    auto fail = [&status](const Error& e) { status = report("keyframe", e); };
    if (std::count(o->in.begin(), o->in.end(), "-") > 1)
      return fail(make_error(ErrorCode::Argument, "standard input (-) is given more than once"));
    std::vector<std::string> paths;  // what is read: "-" is the spool of stdin
    for (const std::string& in : o->in) {
      auto p = resolve_input(in, InputKind::Document);
      if (!p) return fail(p.error());
      paths.push_back(*p);
    }
    auto target = resolve_output(o->out, o->format);
    if (!target) return fail(target.error());
    if (Status st = check_format_agrees(o->out, o->format); !st) return fail(st.error());
    if (Status st = check_output(target->path, o->force, paths); !st) return fail(st.error());
    auto easing = parse_easing(o->easing);
    if (!easing) return fail(make_error(ErrorCode::Argument, "--easing: " + easing.error().message));
    std::vector<double> times;
    if (!o->times.empty()) {
      auto t = parse_times(o->times);
      if (!t) return fail(t.error());
      if (t->size() != o->in.size())
        return fail(make_error(ErrorCode::Argument, "--times gives " + std::to_string(t->size()) +
                                                        " times for " + std::to_string(o->in.size()) +
                                                        " inputs"));
      times = *t;
    } else {
      for (std::size_t k = 0; k < o->in.size(); ++k) times.push_back(double(k));
    }
    Animation anim;
    std::string problems;  // unmatched ids, all files
    std::set<std::string> first_ids;
    for (std::size_t k = 0; k < o->in.size(); ++k) {
      auto doc = load_document(paths[k]);
      if (!doc) return fail(doc.error());
      std::set<std::string> ids;
      for (const Curve& c : doc->curves) ids.insert(c.id);
      if (k == 0) {
        anim.canvas = doc->canvas;
        anim.space = doc->space;
        first_ids = ids;
      } else {
        if (doc->canvas != anim.canvas)
          return fail(make_error(ErrorCode::Invalid,
                                 "canvas " + fmt(doc->canvas.width) + "x" + fmt(doc->canvas.height) +
                                     " differs from " + o->in[0] + "'s " + fmt(anim.canvas.width) +
                                     "x" + fmt(anim.canvas.height) + " (keyframes share one canvas)",
                                 o->in[k]));
        if (doc->space != anim.space)
          return fail(make_error(ErrorCode::Invalid,
                                 std::string("dcv:space ") + diffusion_space_name(doc->space) +
                                     " differs from " + o->in[0] + "'s " +
                                     diffusion_space_name(anim.space),
                                 o->in[k]));
        std::vector<std::string> missing, extra;
        std::set_difference(first_ids.begin(), first_ids.end(), ids.begin(), ids.end(),
                            std::back_inserter(missing));
        std::set_difference(ids.begin(), ids.end(), first_ids.begin(), first_ids.end(),
                            std::back_inserter(extra));
        if (!missing.empty())
          problems += "\n  " + o->in[k] + " lacks " + join_ids(missing) + " of " + o->in[0];
        if (!extra.empty())
          problems += "\n  " + o->in[k] + " has " + join_ids(extra) + ", unknown in " + o->in[0];
      }
      anim.keyframes.push_back({times[k], *easing, std::move(doc->curves)});
    }
    if (!problems.empty() && !o->fade)
      return fail(make_error(ErrorCode::Invalid,
                             "curve ids differ between keyframes (use --fade to let such curves "
                             "fade in and out):" + problems));
    if (Status st = validate(anim); !st) return fail(st.error());
    FileWriteOptions fo;
    fo.force = o->force;
    if (Status st = write_document_text(target->path, write_animation(anim), fo); !st) return fail(st.error());
    if (Status st = finish_output(*target); !st) return fail(st.error());
    status = 0;
  });
}

#ifdef DCURVES_HAVE_raster

namespace {

std::string lower_ext(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

}  // namespace

void add_animate(CLI::App& app, int& status) {
  struct Opts {
    std::string in, out, format;
    double fps = 24;
    int width = 0, height = 0, threads = 0, quality = ImageWriteOptions{}.quality;
    bool cold = false, verbose = false, quiet = false, force = false;
    ProgressMode progress = ProgressMode::Auto;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = app.add_subcommand(
      "animate",
      "Render the frames of an animation file (spec §17 'Animation'; a static drawing is one\n"
      "frame). Frame k is at time t0 + k/fps, from the first keyframe to the last inclusive,\n"
      "numbered from 0. Every frame is a multigrid render warm-started from the previous\n"
      "frame's solution (--cold: without). Output: numbered images (a pattern such as\n"
      "frames/%04d.png; .png, .tif, .tiff or .exr) or a video (.mp4: mp4v, .avi: MJPG).");
  sub->add_option("input", o->in, "Animation file (.svg or .svgz; - for standard input)")->required();
  sub->add_option("-o,--output", o->out,
                  "frames/%04d.png (one image per frame, each written atomically) or OUT.mp4 /\n"
                  "OUT.avi (written to a temporary file, renamed when complete); - writes the\n"
                  "video to standard output (with --format mp4 or avi)")
      ->required();
  sub->add_option("--fps", o->fps, "Frames per second (default 24)")->check(range(1e-3, 1000.0));
  add_format_option(sub, o->format, "mp4 or avi");
  sub->add_option("-w,--width", o->width, "Output width in pixels; the height keeps the aspect ratio")
      ->check(range(1, kMaxOutputSide))
      ->excludes(sub->add_option("-H,--height", o->height,
                                 "Output height in pixels; the width keeps the aspect ratio (-H: -h is --help)")
                     ->check(range(1, kMaxOutputSide)));
  add_threads_option(sub, o->threads);
  sub->add_flag("--cold", o->cold, "Solve every frame from scratch (no warm start), for comparison");
  sub->add_flag("-v,--verbose", o->verbose,
                "Print the frame count, total multigrid cycles and times to stderr");
  sub->add_flag("-q,--quiet", o->quiet, "No progress display");
  add_progress_option(sub, o->progress);
  add_quality_option(sub, o->quality);
  add_force_flag(sub, o->force);
  sub->callback([o, &status] {
    auto fail = [&status](const Error& e) { status = report("animate", e); };
    const auto start = std::chrono::steady_clock::now();
    auto in_path = resolve_input(o->in, InputKind::Document);
    if (!in_path) return fail(in_path.error());
    auto target = resolve_output(o->out, o->format);
    if (!target) return fail(target.error());
    if (Status st = check_format_agrees(o->out, o->format); !st) return fail(st.error());
    const std::string out = target->path, in = *in_path;
    // Everything is checked before the first file is created.
    const bool pattern = out.find('%') != std::string::npos;
    const std::string ext = lower_ext(out);
    FramePattern pat;
    if (pattern) {
      auto p = FramePattern::parse(out);
      if (!p) return fail(make_error(ErrorCode::Argument, "-o " + out + ": " + p.error().message));
      pat = *p;
      if (Status st = check_image_output(out); !st)
        return fail(make_error(ErrorCode::Argument, "-o " + out + ": " + st.error().message));
    } else if (ext != ".mp4" && ext != ".avi") {
      return fail(make_error(ErrorCode::Argument, "-o " + out +
                                                      ": expected a frame pattern such as "
                                                      "frames/%04d.png, or a .mp4 or .avi video"));
    }
    const fs::path folder = fs::path(pattern ? pat.name(0) : out).parent_path();
    if (!folder.empty() && !fs::is_directory(folder))
      return fail(make_error(ErrorCode::Io, "the output folder " + folder.string() + " does not exist"));
    if (Status st = check_output(pattern ? pat.name(0) : out, o->force, {in}); !st)
      return fail(st.error());
    auto anim = read_animation_file(in);
    if (!anim) return fail(anim.error());
    const double t0 = anim->keyframes.front().time, t1 = anim->keyframes.back().time;
    const double span = (t1 - t0) * o->fps;
    constexpr double kMaxFrames = 1e6;
    if (!(span < kMaxFrames))
      return fail(make_error(ErrorCode::Limit, "more than " + fmt(kMaxFrames) + " frames (" +
                                                   fmt(t1 - t0) + " s at " + fmt(o->fps) + " fps)"));
    const int frames = int(std::floor(span + 1e-9)) + 1;
    RenderOptions ro;
    ro.width = o->width;
    ro.height = o->height;
    ro.threads = clamp_threads(o->threads, o->verbose, "animate");
    auto size = output_size(frame_at(*anim, t0), ro);
    if (!size) return fail(size.error());

    std::vector<std::string> written;  // removed again on failure
    std::optional<VideoWriter> video;  // loads the videoio plugin (OpenCV) only here
    if (!pattern) {
      // Its temporary file is an AtomicFile: a kill removes it too.
      FileWriteOptions fo;
      fo.force = o->force;
      auto v = VideoWriter::open(out, o->fps, size->width, size->height, fo);
      if (!v) return fail(v.error());
      video.emplace(std::move(*v));
    }
    auto cleanup = [&written] {
      std::error_code ec;
      for (const std::string& p : written) fs::remove(p, ec);
    };

    Renderer r;
    r.warm_start = !o->cold;
    ProgressReporter progress("animate", o->progress, o->verbose, o->quiet);
    progress.group("frame", frames, "frame");
    ro.progress = progress.render_fn();
    long cycles = 0, blur_cycles = 0;
    double solve_s = 0, render_s = 0;
    for (int k = 0; k < frames; ++k) {
      const auto f0 = std::chrono::steady_clock::now();
      auto img = r.render(frame_at(*anim, t0 + double(k) / o->fps), ro);
      if (!img) {
        cleanup();
        return fail(img.error());
      }
      render_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - f0).count();
      cycles += r.stats().cycles;
      blur_cycles += r.stats().blur_cycles;
      solve_s += r.stats().seconds_solve;
      if (pattern) {
        const std::string name = pat.name(k);
        ImageWriteOptions wo;
        wo.quality = o->quality;
        wo.force = o->force;
        if (Status st = write_image(*img, name, wo); !st) {
          cleanup();
          return fail(st.error());
        }
        written.push_back(name);
      } else if (Status st = video->write(*img); !st) {
        cleanup();
        return fail(st.error());
      }
      progress.group_update(k + 1);
    }
    progress.finish();
    if (video) {
      // Checks that the file holds every frame, then renames it into place.
      if (Status st = video->close(); !st) {
        cleanup();
        return fail(st.error());
      }
    }
    if (Status st = finish_output(*target); !st) return fail(st.error());
    if (o->verbose) {
      const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::fprintf(stderr,
                   "animate: %d frames, %dx%d px, %g fps, %s start: %ld cycles (%.2f per frame), "
                   "%ld blur cycles; diffusion %.3f s, render %.3f s, total %.3f s\n",
                   frames, size->width, size->height, o->fps, o->cold ? "cold" : "warm", cycles,
                   double(cycles) / frames, blur_cycles, solve_s, render_s, total);
    }
    status = 0;
  });
}

#endif

}  // namespace dcurves::cli
