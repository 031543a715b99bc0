// SPDX-License-Identifier: GPL-3.0-or-later
// vectorize: photo → diffusion curves (thesis ch. 3 §3.3);
// sample-colors: colours and blur from a photo along given curves (§3.2).
#include "color_option.h"
#include "commands.h"
#include "files.h"
#include "vision_commands.h"

#include <dcurves/format/io.h>
#include <dcurves/image/image_io.h>
#include <dcurves/raster/render.h>
#include <dcurves/vectorize/vectorize.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>

namespace dcurves::cli {

namespace {

// Output must be a document format; checked before any work.
Status check_document_output(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (ext != ".svg" && ext != ".svgz" && ext != ".xml")
    return make_error(ErrorCode::Argument, "unknown output extension '" + ext +
                                               "' (use .svg, .svgz (gzip), or .xml for the 2008 format)");
  return Ok{};
}

Status embed_preview(Document& doc, int size) {
  auto preview = make_preview(doc, size);
  if (!preview) return preview.error();
  doc.preview = std::move(*preview);
  return Ok{};
}

void add_sample_options(CLI::App* sub, SampleOptions& s) {
  sub->add_option("--offset-factor", s.offset_factor,
                  "Colours are sampled at F·σ from the curve, σ the edge's blur measured from\n"
                  "its best scale (default 3: 99% of a Gaussian edge's contrast)")
      ->check(range(0.0, 100.0));
  sub->add_option("--min-offset", s.min_offset,
                  "Never sample colours nearer than this to the curve, pixels (default 2)")
      ->check(range(0.01, 1000.0));
  sub->add_option("--spacing", s.spacing, "Arc length between colour samples, pixels (default 1)")
      ->check(range(0.05, 1000.0));
  sub->add_option("--outlier-window", s.outlier_window,
                  "Samples in the neighbourhood used to reject colour outliers (default 9)")
      ->check(range(1, 1001));
  sub->add_option("--outlier-sigmas", s.outlier_sigmas,
                  "A sample is an outlier when it is this many standard deviations from its\n"
                  "neighbourhood's mean in L*, a* or b* (default 2)")
      ->check(range(0.01, 100.0));
  sub->add_option("--outlier-floor", s.outlier_floor,
                  "...and more than this many CIE L*a*b* units (default 4)")
      ->check(range(0.0, 400.0));
  sub->add_option("--color-tolerance", s.color_tolerance,
                  "Douglas-Peucker tolerance of the colour stops, CIE L*a*b* units (default 1;\n"
                  "the thesis used 30)")
      ->check(range(0.0, 400.0));
  sub->add_option("--blur-tolerance", s.blur_tolerance,
                  "Douglas-Peucker tolerance of the blur stops, pixels of sigma (default 0.8)")
      ->check(range(0.0, 1000.0));
}

void add_color_fit_options(CLI::App* sub, ColorFitOptions& f) {
  sub->add_option("--color-fit", f.iterations,
                  "Steps of the least-squares colour fit: the stops' colours are moved so that\n"
                  "the render matches the photo (2 renders per step; default 16, 0 = keep the\n"
                  "sampled colours)")
      ->check(range(0, 1000));
  sub->add_option("--color-fit-mu", f.regularization,
                  "Cost of moving a stop by 1, in pixels' worth of squared error (default 0.5)")
      ->check(range(0.0, 1e9));
  sub->add_option("--color-fit-offset", f.offset,
                  "Colour-source offset of the render the colours are fitted for, pixels\n"
                  "(default 3, the renderer's)")
      ->check(range(0.0, 1000.0));
}

}  // namespace

void add_structure_options(CLI::App* sub, StructureOptions& s) {
  sub->add_option("--scales", s.scales, "Number N of scales of the Gaussian scale space (default 30)")
      ->check(range(1, 200));
  sub->add_option("--sigma0", s.sigma0, "Finest scale, pixels (default 1)")->check(range(0.3, 50.0));
  sub->add_option("--delta-sigma", s.delta_sigma, "Step between scales, pixels (default 0.4)")
      ->check(range(0.05, 10.0));
  sub->add_option("--canny-high", s.canny_high,
                  "Canny hysteresis high threshold on the edge strength, in units of a grey\n"
                  "step's contrast in [0,1] (scale-normalized; default 0.06: a sharp step of\n"
                  "about 17/255 starts an edge)")
      ->check(range(0.0, 10.0));
  sub->add_option("--canny-gamma", s.canny_gamma,
                  "Scale normalization of the edge strength, sigma^gamma (default 1: a step's\n"
                  "strength does not fall with scale; 0: the raw gradient)")
      ->check(range(0.0, 1.0));
  sub->add_option("--birth-distance", s.birth_distance,
                  "An edge farther than this (pixels) from every finer edge is born at its\n"
                  "scale and dragged down to the finest (thesis Fig. 2.6c; default 2)")
      ->check(range(0, 1000));
  sub->add_option("--link-step", s.link_step,
                  "Lifetime: the projection onto the nearest edge may move at most this far\n"
                  "(pixels) from one scale to the next (default 2; 0: the thesis's rule alone)")
      ->check(range(0.0, 1000.0));
  sub->add_option("--canny-low", s.canny_low,
                  "Canny hysteresis low threshold, same unit (default 0.025: about 7/255\n"
                  "continues an edge)")
      ->check(range(0.0, 10.0));
}

void add_vectorize(CLI::App& app, int& status) {
  struct Opts {
    std::vector<std::string> in;
    std::string out, format, background;
    VectorizeOptions v;
    bool no_opticurve = false, no_subpixel = false, no_blur = false, preview = false, verbose = false,
         quiet = false, force = false;
    int preview_size = 1024, threads = 0, jobs = 1;
    ProgressMode progress = ProgressMode::Auto;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = app.add_subcommand("vectorize", kVectorizeHelp);
  sub->add_option("input", o->in, "Input bitmaps (- for standard input)")->required();
  sub->add_option("-o,--output", o->out,
                  "Output document (.svg, .svgz gzipped, or .xml for the 2008 format), a folder\n"
                  "(ending in /) or a pattern with {name} for several inputs; - for standard\n"
                  "output (with --format). Written atomically")
      ->required();
  add_format_option(sub, o->format, "svg (default in a folder), svgz or xml");
  add_background_option(sub, o->background, "The colour under the input's transparent pixels (default white)");
  add_structure_options(sub, o->v.structure);
  sub->add_option("--despeckle", o->v.despeckle, "Drop pixel chains shorter than this, pixels (default 5)")
      ->check(range(1, 100000));
  sub->add_option("--alphamax", o->v.fit.alphamax,
                  "Corner threshold of the curve fit: smaller keeps more corners, 0 makes a\n"
                  "polygon, 4/3 no corners (default 1, as potrace)")
      ->check(range(0.0, 1.3334));
  sub->add_option("--opttolerance", o->v.fit.opttolerance,
                  "Tolerance of joining Bezier segments, pixels (default 0.2, as potrace)")
      ->check(range(0.0, 100.0));
  sub->add_flag("--no-opticurve", o->no_opticurve, "Do not join Bezier segments (more control points)");
  sub->add_option("--fit-tolerance", o->v.fit.tolerance,
                  "How closely curves follow the sub-pixel edge points: half-side of the box\n"
                  "around each point that a straight piece must meet, pixels (default 0.1;\n"
                  "potrace uses 0.5 for pixel-lattice input)")
      ->check(range(0.01, 10.0));
  sub->add_flag("--no-subpixel", o->no_subpixel, "Fit pixel centres instead of sub-pixel edge points");
  sub->add_option("--sharp-blur", o->v.sharp_blur,
                  "Blur sigma given to edges sharper than the finest scale, pixels (default 0.5)")
      ->check(range(0.0, 100.0));
  add_sample_options(sub, o->v.sample);
  add_color_fit_options(sub, o->v.color_fit);
  sub->add_option("--min-lifetime", o->v.min_lifetime,
                  "Drop curves whose lifetime (scales an edge survives, 1..N) is below L\n"
                  "(default 0: keep all)")
      ->check(range(0.0, 1000.0));
  sub->add_flag("--no-blur", o->no_blur, "Write no blur stops (every curve sharp)");
  sub->add_flag("--preview", o->preview,
                "SVG output: render the result and embed it as a PNG preview, so that plain\n"
                "SVG viewers show the image");
  add_preview_size_option(sub, o->preview_size, "The preview (--preview)");
  add_threads_option(sub, o->threads);
  add_jobs_option(sub, o->jobs);
  sub->add_flag("-v,--verbose", o->verbose, "Print counts and the time of each stage to stderr");
  sub->add_flag("-q,--quiet", o->quiet, "No progress display");
  add_progress_option(sub, o->progress);
  add_force_flag(sub, o->force);
  sub->callback([o, &status] {
    ImageReadOptions ro;
    if (Status st = apply_background(o->background, ro); !st) {
      status = report("vectorize", st.error());
      return;
    }
    auto planned = plan_batch(o->in, o->out, o->format.empty() ? "svg" : o->format);
    if (!planned) {
      status = report("vectorize", planned.error());
      return;
    }
    const int threads = clamp_threads(o->threads, o->verbose, "vectorize");
    // One display for the batch: "file 2/5: vectorize 40%"; with --jobs > 1
    // the file count alone.
    ProgressReporter bar("vectorize", o->progress, o->verbose, o->quiet);
    const bool many = planned->size() > 1, staged = !many || o->jobs <= 1;
    if (many) bar.group("file", static_cast<long long>(planned->size()), "file");
    std::atomic<long long> done{0};
    status = run_batch("vectorize", *planned, o->jobs, [&](const BatchJob& job) -> Status {
      struct Count {
        ProgressReporter& bar;
        std::atomic<long long>& done;
        bool on;
        ~Count() { if (on) bar.group_update(++done); }
      } count{bar, done, many};
      auto in = resolve_input(job.input, InputKind::Image);
      if (!in) return in.error();
      auto target = resolve_output(job.output, o->format);
      if (!target) return target.error();
      if (Status s = check_format_agrees(job.output, o->format); !s) return s;
      if (Status s = check_document_output(target->path); !s) return s;
      if (Status s = check_output(target->path, o->force, {*in}); !s) return s;
      const auto t0 = std::chrono::steady_clock::now();
      auto photo = read_image(*in, ro);
      if (!photo) return photo.error();
      VectorizeOptions v = o->v;
      v.fit.opticurve = !o->no_opticurve;
      v.subpixel = !o->no_subpixel;
      v.blur = !o->no_blur;
      v.structure.threads = threads;
      v.color_fit.threads = threads;
      VectorizeStats st;
      Result<Document> doc = Document{};
      if (staged) bar.stage("vectorize");
      doc = vectorize(*photo, v, staged ? bar.fraction_fn() : ProgressFn{}, &st);
      if (!doc) return doc.error();
      if (o->preview)
        if (Status s = embed_preview(*doc, o->preview_size); !s) return s;
      FileWriteOptions fo;
      fo.force = o->force;
      if (Status s = save_document(*doc, target->path, fo); !s) return s;
      if (Status s = finish_output(*target); !s) return s;
      if (o->verbose) {
        const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::fprintf(stderr,
                     "vectorize: %s: %dx%d px; %zu edge pixels, %zu chains (%zu shorter than %d px and "
                     "%zu below lifetime %g dropped); %zu curves, %zu control points\n"
                     "vectorize: structure %.0f ms, chains %.0f ms, fit+attributes %.0f ms, colour fit "
                     "%.0f ms (%d steps, RMS %.4f -> %.4f); total %.2f s\n",
                     display_name(job.input).c_str(), photo->width, photo->height, st.edge_pixels, st.chains,
                     st.dropped_short, v.despeckle, st.dropped_lifetime, v.min_lifetime, st.curves,
                     st.control_points, st.seconds_structure * 1e3, st.seconds_chains * 1e3,
                     st.seconds_attributes * 1e3, st.seconds_color_fit * 1e3, st.color_fit.iterations,
                     st.color_fit.rms_before, st.color_fit.rms_after, total);
      }
      return Ok{};
    });
    bar.finish();
  });
}

void add_sample_colors(CLI::App& app, int& status) {
  struct Opts {
    std::string curves, photo, out, format, background;
    SampleColorsOptions s;
    bool keep_blur = false, preview = false, quiet = false, force = false;
    ProgressMode progress = ProgressMode::Auto;
    double sigma = 1.0;
    int preview_size = 1024, threads = 0;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = app.add_subcommand("sample-colors", kSampleColorsHelp);
  sub->add_option("curves", o->curves,
                  "Diffusion-curve file whose geometry is kept (.svg, .svgz or .xml; - for standard input)")
      ->required();
  sub->add_option("photo", o->photo, "Bitmap to sample (any format OpenImageIO reads; - for standard input)")
      ->required();
  sub->add_option("-o,--output", o->out,
                  "Output document (.svg, .svgz or .xml; - for standard output with --format);\n"
                  "written atomically")
      ->required();
  add_format_option(sub, o->format, "svg, svgz or xml");
  add_background_option(sub, o->background, "The colour under the photo's transparent pixels (default white)");
  add_sample_options(sub, o->s.sample);
  add_color_fit_options(sub, o->s.color_fit);
  add_structure_options(sub, o->s.structure);
  sub->add_flag("--keep-blur", o->keep_blur,
                "Keep the curves' blur stops instead of measuring blur from the photo");
  sub->add_option("--sigma", o->sigma,
                  "With --keep-blur, or where no edge lies within 3 px of a curve: the sigma\n"
                  "used for the sampling distance, pixels (default 1)")
      ->check(range(0.0, 1000.0));
  sub->add_flag("--preview", o->preview, "SVG output: embed a rendered PNG preview");
  add_preview_size_option(sub, o->preview_size, "The preview (--preview)");
  add_threads_option(sub, o->threads);
  sub->add_flag("-q,--quiet", o->quiet, "No progress display");
  add_progress_option(sub, o->progress);
  add_force_flag(sub, o->force);
  sub->callback([o, &status] {
    auto run = [&]() -> Status {
      ImageReadOptions ro;
      if (Status st = apply_background(o->background, ro); !st) return st;
      if (o->curves == "-" && o->photo == "-")
        return make_error(ErrorCode::Argument, "only one of the curves and the photo can be - (standard input)");
      auto curves = resolve_input(o->curves, InputKind::Document);
      if (!curves) return curves.error();
      auto photo_path = resolve_input(o->photo, InputKind::Image);
      if (!photo_path) return photo_path.error();
      auto target = resolve_output(o->out, o->format);
      if (!target) return target.error();
      if (Status s = check_format_agrees(o->out, o->format); !s) return s;
      if (Status s = check_document_output(target->path); !s) return s;
      if (Status s = check_output(target->path, o->force, {*curves, *photo_path}); !s) return s;
      auto doc = load_document(*curves);
      if (!doc) return doc.error();
      auto photo = read_image(*photo_path, ro);
      if (!photo) return photo.error();
      SampleColorsOptions so = o->s;
      so.measure_blur = !o->keep_blur;
      so.sample.fixed_sigma = o->sigma;
      so.structure.threads = so.color_fit.threads = clamp_threads(o->threads, false, "sample-colors");
      Result<Document> out = Document{};
      {
        ProgressReporter bar("sample-colors", o->progress, false, o->quiet);
        bar.stage("sample-colors");
        out = sample_colors(*doc, *photo, so, bar.fraction_fn());
      }
      if (!out) return out.error();
      if (o->preview)
        if (Status s = embed_preview(*out, o->preview_size); !s) return s;
      FileWriteOptions fo;
      fo.force = o->force;
      if (Status s = save_document(*out, target->path, fo); !s) return s;
      return finish_output(*target);
    };
    Status s = run();
    status = s ? 0 : report("sample-colors", s.error());
  });
}

}  // namespace dcurves::cli
