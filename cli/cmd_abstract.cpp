// SPDX-License-Identifier: GPL-3.0-or-later
// abstract: structure-preserving simplification of a photo (thesis ch. 2 §4):
// detail removal, shape abstraction, line drawing, with local control.
#include "color_option.h"
#include "commands.h"
#include "files.h"
#include "vision_commands.h"

#include <dcurves/convert/abstract.h>
#include <dcurves/format/io.h>
#include <dcurves/image/image_io.h>
#include <dcurves/raster/render.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>

namespace dcurves::cli {

namespace {

// The control map as W·H weights in [0,1] (Rec. 709 luma of the sRGB
// values), resampled bilinearly when its size differs from the photo's.
Result<std::vector<float>> read_mask(const std::string& path, int w, int h) {
  auto m = read_image(path);
  if (!m) return m.error();
  const int mw = m->width, mh = m->height;
  auto grey = [&](int i, int j) {
    const float* p = m->pixel(std::clamp(i, 0, mh - 1), std::clamp(j, 0, mw - 1));
    return 0.2126f * p[0] + 0.7152f * p[1] + 0.0722f * p[2];
  };
  std::vector<float> out(std::size_t(w) * h);
  for (int i = 0; i < h; ++i)
    for (int j = 0; j < w; ++j) {
      const double y = (i + 0.5) * mh / h - 0.5, x = (j + 0.5) * mw / w - 0.5;
      const int y0 = int(std::floor(y)), x0 = int(std::floor(x));
      const float fy = float(y - y0), fx = float(x - x0);
      const float v = (grey(y0, x0) * (1 - fx) + grey(y0, x0 + 1) * fx) * (1 - fy) +
                      (grey(y0 + 1, x0) * (1 - fx) + grey(y0 + 1, x0 + 1) * fx) * fy;
      out[std::size_t(i) * w + j] = std::clamp(v, 0.f, 1.f);
    }
  return out;
}

}  // namespace

void add_abstract(CLI::App& app, int& status) {
  struct Opts {
    std::string in, out, mask, mode = "detail", format, background;
    AbstractOptions a;
    LineDrawingOptions l;
    bool no_reblur = false, no_contrast = false, histogram = false, verbose = false, quiet = false,
         force = false;
    int threads = 0, quality = ImageWriteOptions{}.quality;
    ProgressMode progress = ProgressMode::Auto;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = app.add_subcommand("abstract", kAbstractHelp);
  sub->add_option("input", o->in, "Input photo (any format OpenImageIO reads; - for standard input)")->required();
  sub->add_option("-o,--output", o->out,
                  "Output: an image (.png, .jpg, .tif, .exr, ...) for detail and shape, an .svg or .svgz for lines;\n"
                  "- for standard output (with --format); written atomically")
      ->required();
  add_format_option(sub, o->format, "png, jpg, tif, ... for detail and shape; svg or svgz for lines");
  add_background_option(sub, o->background, "The colour under the photo's transparent pixels (default white)");
  sub->add_option("--mode", o->mode, "detail (default), shape or lines")
      ->check(CLI::IsMember({"detail", "shape", "lines"}));
  sub->add_option("--level", o->a.level,
                  "Keep the edges whose lifetime (scales survived, 1..N) is at least L; 0 keeps\n"
                  "them all (default 0)")
      ->check(range(0.0, 1024.0));
  sub->add_option("--mask", o->mask,
                  "Local control (Fig. 2.12): a grey-level image, white = keep the detail of the\n"
                  "input, black = full abstraction; resized to the photo if needed")
      ->check(CLI::ExistingFile);
  sub->add_flag("--no-reblur", o->no_reblur,
                "Do not re-blur the edges with their best scale: sharp, cartoon-like result");
  sub->add_flag("--no-contrast-correction", o->no_contrast,
                "Put back the raw gradients at the best scale, without the 2·B·√π correction\n"
                "(the low-contrast result of Fig. 2.8b)");
  sub->add_flag("--histogram", o->histogram,
                "Match each channel's histogram to the input's afterwards (Fig. 2.13e)");
  sub->add_option("--anchor", o->a.anchor,
                  "Tie variations longer than this many pixels to the input blurred at the\n"
                  "coarsest scale (screened Poisson; removes regional colour drift; default 32).\n"
                  "0: the thesis's pure Poisson solve, which fixes only the mean")
      ->check(range(0.0, 1e6));
  sub->add_option("--sharp-blur", o->a.sharp_blur,
                  "Re-blur sigma of edges at the finest scale, pixels (default 0.5)")
      ->check(range(0.0, 100.0));
  sub->add_option("--despeckle", o->a.despeckle, "Drop edge chains shorter than this, pixels (default 2; lines: 5)")
      ->check(range(1, 100000));
  sub->add_option("--max-width", o->l.max_width,
                  "Lines: stroke width of an edge living through all N scales, pixels (default 4)")
      ->check(range(0.01, 1000.0));
  sub->add_option("--min-width", o->l.min_width, "Lines: smallest stroke width, pixels (default 0.35)")
      ->check(range(0.01, 1000.0));
  add_structure_options(sub, o->a.structure);
  add_threads_option(sub, o->threads);
  sub->add_flag("-v,--verbose", o->verbose, "Print counts and the time of each stage to stderr");
  sub->add_flag("-q,--quiet", o->quiet, "No progress display");
  add_progress_option(sub, o->progress);
  add_quality_option(sub, o->quality);
  add_force_flag(sub, o->force);
  sub->callback([o, sub, &status] {
    const auto t0 = std::chrono::steady_clock::now();
    const bool lines = o->mode == "lines";
    ImageReadOptions ro;
    if (Status st = apply_background(o->background, ro); !st) {
      status = report("abstract", st.error());
      return;
    }
    auto in_path = resolve_input(o->in, InputKind::Image);
    if (!in_path) {
      status = report("abstract", in_path.error());
      return;
    }
    auto target = resolve_output(o->out, o->format);
    if (!target) {
      status = report("abstract", target.error());
      return;
    }
    if (Status st = check_format_agrees(o->out, o->format); !st) {
      status = report("abstract", st.error());
      return;
    }
    const std::string out = target->path, in = *in_path;
    const std::string ext = lower_extension(out);
    if (lines && ext != ".svg" && ext != ".svgz") {
      status = report("abstract", make_error(ErrorCode::Argument,
                                             "--mode lines writes an .svg or .svgz, not '" + ext + "'"));
      return;
    }
    if (Status st = lines ? Status{} : check_image_output(out); !st) {
      status = report("abstract", st.error());
      return;
    }
    std::vector<std::string> inputs{in};
    if (!o->mask.empty()) inputs.push_back(o->mask);
    if (Status st = check_output(out, o->force, inputs); !st) {
      status = report("abstract", st.error());
      return;
    }
    const int threads = clamp_threads(o->threads, o->verbose, "abstract");
    FileWriteOptions fo;
    fo.force = o->force;
    auto photo = read_image(in, ro);
    if (!photo) {
      status = report("abstract", photo.error());
      return;
    }
    std::vector<float> mask;
    if (!o->mask.empty()) {
      auto m = read_mask(o->mask, photo->width, photo->height);
      if (!m) {
        status = report("abstract", m.error());
        return;
      }
      mask = std::move(*m);
    }
    ProgressReporter bar("abstract", o->progress, o->verbose, o->quiet);
    bar.stage("abstract");
    auto progress = bar.fraction_fn();
    if (lines) {
      LineDrawingOptions l = o->l;
      l.level = o->a.level;
      l.mask = std::move(mask);
      l.structure = o->a.structure;
      l.threads = threads;
      if (sub->count("--despeckle")) l.despeckle = o->a.despeckle;
      auto svg = line_drawing(*photo, l, progress);
      bar.finish();
      if (!svg) {
        status = report("abstract", svg.error());
        return;
      }
      if (Status st = write_document_text(out, *svg, fo); !st) {
        status = report("abstract", st.error());
        return;
      }
    } else {
      AbstractOptions a = o->a;
      a.mode = o->mode == "shape" ? AbstractMode::Shape : AbstractMode::Detail;
      a.mask = std::move(mask);
      a.reblur = !o->no_reblur;
      a.contrast_correction = !o->no_contrast;
      a.match_histogram = o->histogram;
      a.threads = threads;
      AbstractStats st;
      auto img = abstract_image(*photo, a, progress, &st);
      bar.finish();
      if (!img) {
        status = report("abstract", img.error());
        return;
      }
      ImageWriteOptions wo;
      wo.quality = o->quality;
      wo.force = o->force;
      if (Status ws = write_image(*img, out, wo); !ws) {
        status = report("abstract", ws.error());
        return;
      }
      if (o->verbose)
        std::fprintf(stderr,
                     "abstract: %dx%d px; %zu edge pixels, %zu chains, %zu of %zu segments kept "
                     "(level %g); gradient energy %.4g\n"
                     "abstract: structure %.0f ms, field %.0f ms, Poisson %.0f ms, re-blur %.0f ms\n",
                     photo->width, photo->height, st.edge_pixels, st.chains, st.kept_segments,
                     st.total_segments, a.level, st.gradient_energy, st.seconds_structure * 1e3,
                     st.seconds_field * 1e3, st.seconds_solve * 1e3, st.seconds_blur * 1e3);
    }
    if (Status st = finish_output(*target); !st) {
      status = report("abstract", st.error());
      return;
    }
    if (o->verbose) {
      const double total =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::fprintf(stderr, "abstract: total %.2f s\n", total);
    }
    status = 0;
  });
}

}  // namespace dcurves::cli
