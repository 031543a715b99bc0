// SPDX-License-Identifier: GPL-3.0-or-later
// vectorize: photo → diffusion curves (thesis ch. 3 §3.3);
// sample-colors: colours and blur from a photo along given curves (§3.2).
#include "commands.h"
#include "vision_commands.h"

#include <dcurves/format/io.h>
#include <dcurves/image/image_io.h>
#include <dcurves/raster/render.h>
#include <dcurves/vectorize/vectorize.h>

#include <algorithm>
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
    std::string in, out;
    VectorizeOptions v;
    bool no_opticurve = false, no_subpixel = false, no_blur = false, preview = false, verbose = false,
         quiet = false, force = false;
    ProgressMode progress = ProgressMode::Auto;
    int preview_size = 1024, threads = 0;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = app.add_subcommand("vectorize", kVectorizeHelp);
  sub->add_option("input", o->in, "Input bitmap")->required();
  sub->add_option("-o,--output", o->out, "Output document (.svg, .svgz gzipped, or .xml for the 2008 format); written atomically")
      ->required();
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
  sub->add_flag("-v,--verbose", o->verbose, "Print counts and the time of each stage to stderr");
  sub->add_flag("-q,--quiet", o->quiet, "No progress display");
  add_progress_option(sub, o->progress);
  add_force_flag(sub, o->force);
  sub->callback([o, &status] {
    if (Status s = check_document_output(o->out); !s) {
      status = report("vectorize", s.error());
      return;
    }
    if (Status s = check_output(o->out, o->force, {o->in}); !s) {
      status = report("vectorize", s.error());
      return;
    }
    const auto t0 = std::chrono::steady_clock::now();
    auto photo = read_image(o->in);
    if (!photo) {
      status = report("vectorize", photo.error());
      return;
    }
    VectorizeOptions v = o->v;
    v.fit.opticurve = !o->no_opticurve;
    v.subpixel = !o->no_subpixel;
    v.blur = !o->no_blur;
    const int threads = clamp_threads(o->threads, o->verbose, "vectorize");
    v.structure.threads = threads;
    v.color_fit.threads = threads;
    VectorizeStats st;
    Result<Document> doc = Document{};
    {
      ProgressReporter bar("vectorize", o->progress, o->verbose, o->quiet);
      bar.stage("vectorize");
      doc = vectorize(*photo, v, bar.fraction_fn(), &st);
    }
    if (!doc) {
      status = report("vectorize", doc.error());
      return;
    }
    if (o->preview) {
      if (Status s = embed_preview(*doc, o->preview_size); !s) {
        status = report("vectorize", s.error());
        return;
      }
    }
    FileWriteOptions fo;
    fo.force = o->force;
    if (Status s = save_document(*doc, o->out, fo); !s) {
      status = report("vectorize", s.error());
      return;
    }
    if (o->verbose) {
      const double total =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::fprintf(stderr,
                   "vectorize: %dx%d px; %zu edge pixels, %zu chains (%zu shorter than %d px and "
                   "%zu below lifetime %g dropped); %zu curves, %zu control points\n"
                   "vectorize: structure %.0f ms, chains %.0f ms, fit+attributes %.0f ms, colour fit "
                   "%.0f ms (%d steps, RMS %.4f -> %.4f); total %.2f s\n",
                   photo->width, photo->height, st.edge_pixels, st.chains, st.dropped_short,
                   v.despeckle, st.dropped_lifetime, v.min_lifetime, st.curves, st.control_points,
                   st.seconds_structure * 1e3, st.seconds_chains * 1e3, st.seconds_attributes * 1e3,
                   st.seconds_color_fit * 1e3, st.color_fit.iterations, st.color_fit.rms_before,
                   st.color_fit.rms_after, total);
    }
    status = 0;
  });
}

void add_sample_colors(CLI::App& app, int& status) {
  struct Opts {
    std::string curves, photo, out;
    SampleColorsOptions s;
    bool keep_blur = false, preview = false, quiet = false, force = false;
    ProgressMode progress = ProgressMode::Auto;
    double sigma = 1.0;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = app.add_subcommand("sample-colors", kSampleColorsHelp);
  sub->add_option("curves", o->curves, "Diffusion-curve file whose geometry is kept (.svg, .svgz or .xml)")
      ->required();
  sub->add_option("photo", o->photo, "Bitmap to sample (any format OpenImageIO reads)")->required();
  sub->add_option("-o,--output", o->out, "Output document (.svg, .svgz or .xml); written atomically")->required();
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
  sub->add_flag("-q,--quiet", o->quiet, "No progress display");
  add_progress_option(sub, o->progress);
  add_force_flag(sub, o->force);
  sub->callback([o, &status] {
    if (Status s = check_document_output(o->out); !s) {
      status = report("sample-colors", s.error());
      return;
    }
    if (Status s = check_output(o->out, o->force, {o->curves, o->photo}); !s) {
      status = report("sample-colors", s.error());
      return;
    }
    auto doc = load_document(o->curves);
    if (!doc) {
      status = report("sample-colors", doc.error());
      return;
    }
    auto photo = read_image(o->photo);
    if (!photo) {
      status = report("sample-colors", photo.error());
      return;
    }
    SampleColorsOptions so = o->s;
    so.measure_blur = !o->keep_blur;
    so.sample.fixed_sigma = o->sigma;
    Result<Document> out = Document{};
    {
      ProgressReporter bar("sample-colors", o->progress, false, o->quiet);
      bar.stage("sample-colors");
      out = sample_colors(*doc, *photo, so, bar.fraction_fn());
    }
    if (!out) {
      status = report("sample-colors", out.error());
      return;
    }
    if (o->preview) {
      if (Status s = embed_preview(*out, 1024); !s) {
        status = report("sample-colors", s.error());
        return;
      }
    }
    FileWriteOptions fo;
    fo.force = o->force;
    if (Status s = save_document(*out, o->out, fo); !s) {
      status = report("sample-colors", s.error());
      return;
    }
    status = 0;
  });
}

}  // namespace dcurves::cli
