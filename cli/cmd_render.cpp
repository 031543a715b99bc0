// SPDX-License-Identifier: GPL-3.0-or-later
// render: rasterize a diffusion-curve file (thesis ch. 3 §2.2).
#include "color_option.h"
#include "commands.h"
#include "files.h"

#include <dcurves/format/io.h>
#include <dcurves/format/svg.h>
#include <dcurves/image/image_io.h>
#include <dcurves/raster/render.h>
#ifdef DCURVES_HAVE_mesh
#include <dcurves/mesh/mesh.h>
#include <dcurves/mesh/outputs.h>
#endif

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <vector>

namespace dcurves::cli {

namespace {

// --update-preview: the preview is the full render (blur on unless
// --no-blur) at most `size` px on its longest side, never upscaled beyond
// the canvas; the file is rewritten through set_svg_preview() (the rest of
// its XML kept) and write_file_atomic() (temporary file, then rename).
Status update_preview(const std::string& path, RenderOptions ro, int size, bool force) {
  if (format_from_extension(path) != FileFormat::Svg)
    return make_error(ErrorCode::Argument, "--update-preview needs an .svg or .svgz input (the 2008 format has no preview)",
                      path);
  auto text = read_document_text(path);
  if (!text) return text.error();
  SvgReadOptions so;
  so.source_name = path;
  auto doc = read_svg(*text, so);
  if (!doc) return doc.error();
  auto preview = make_preview(*doc, size, ro);
  if (!preview) return preview.error();
  auto updated = set_svg_preview(*text, *preview, path);
  if (!updated) return updated.error();
  FileWriteOptions fo;
  fo.force = force;
  return write_document_text(path, *updated, fo);
}

}  // namespace

namespace {

struct RenderOpts {
  std::vector<std::string> in;
  std::string out, viewport, renderer = "multigrid", format, background;
  int width = 0, height = 0, threads = 0, bits = 0, quality = ImageWriteOptions{}.quality, jobs = 1;
  double scale = 0, dpi = 0, tolerance = 0.5, offset = 3;
  bool no_blur = false, fast = false, preview = false, verbose = false, quiet = false, update_preview = false,
       force = false;
  int preview_size = 1024;
  ProgressMode progress = ProgressMode::Auto;
};

// One file: `job.input` rendered to `job.output` (and/or its preview
// updated). `ro` and `wo` are the settings shared by the batch.
Status render_one(const RenderOpts& o, const BatchJob& job, const RenderOptions& ro, ImageWriteOptions wo,
                  bool verbose) {
  const auto t0 = std::chrono::steady_clock::now();
  auto in = resolve_input(job.input, InputKind::Document);
  if (!in) return in.error();
  // Outputs are checked before any work (folder, read-only, not the input).
  if (o.update_preview) {
    if (job.input == "-")
      return make_error(ErrorCode::Argument, "--update-preview rewrites its input file; it cannot be -");
    if (Status st = check_output(*in, o.force, {}); !st) return st;
  }
  OutputTarget target;
  if (!job.output.empty()) {
    auto t = resolve_output(job.output, o.format);
    if (!t) return t.error();
    target = *t;
    if (Status st = check_format_agrees(job.output, o.format); !st) return st;
    if (Status st = check_output(target.path, o.force, {*in}); !st) return st;
  }
  if (o.update_preview) {
    if (Status st = update_preview(*in, ro, o.preview_size, o.force); !st) return st;
    if (job.output.empty()) return Ok{};
  }
  // The output format is checked before the input is read and rendered.
  const std::string ext = lower_extension(target.path);
  wo.bits = o.bits ? o.bits : (ext == ".exr" ? 16 : ext == ".hdr" ? 32 : 8);
  if (Status st = check_image_output(target.path, wo); !st) return st;
  std::vector<ReadWarning> warnings;  // a repaired mirror (spec §5.6)
  auto doc = load_document(*in, {}, &warnings);
  if (!doc) return doc.error();
  if (!o.quiet)
    for (const ReadWarning& w : warnings)
      std::fprintf(stderr, "dcurves render: %s\n", display_name(w.to_string()).c_str());
  const auto t1 = std::chrono::steady_clock::now();
  Renderer r;
  r.warm_start = false;
  Result<Image> img = Image{};
#ifdef DCURVES_HAVE_mesh
  double mesh_ms = 0;
  std::size_t mesh_triangles = 0;
  if (o.renderer == "fem") {
    auto mesh = build_mesh(*doc);
    if (!mesh) return mesh.error();
    mesh_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count();
    mesh_triangles = mesh->triangles.size();
    img = render_mesh(*mesh, ro);
  } else
#endif
    img = r.render(*doc, ro);
  if (!img) return img.error();
  const auto t2 = std::chrono::steady_clock::now();
  if (Status st = write_image(*img, target.path, wo); !st) return st;
  if (Status st = finish_output(target); !st) return st;
  if (verbose) {
    const auto t3 = std::chrono::steady_clock::now();
    auto ms = [](auto a, auto b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
    const std::string name = display_name(job.input);
#ifdef DCURVES_HAVE_mesh
    if (o.renderer == "fem") {
      std::fprintf(stderr,
                   "render: %s: %dx%d px, %zu curves; read %.1f ms, mesh build+solve %.1f ms (%zu "
                   "triangles), rasterize+blur %.1f ms, write %.1f ms\n",
                   name.c_str(), img->width, img->height, doc->curves.size(), ms(t0, t1), mesh_ms, mesh_triangles,
                   ms(t1, t2) - mesh_ms, ms(t2, t3));
      return Ok{};
    }
#endif
    const RenderStats& st = r.stats();
    std::fprintf(stderr,
                 "render: %s: %dx%d px, %zu curves; read %.1f ms, render %.1f ms (constraints %.1f, "
                 "diffusion %.1f, blur %.1f), write %.1f ms\n"
                 "render: %d cycles, rho %.3f, estimated max error %.3f/255%s; %zu colour-source "
                 "pixels, %zu samples dropped by the stencil test\n",
                 name.c_str(), img->width, img->height, doc->curves.size(), ms(t0, t1), ms(t1, t2),
                 st.seconds_raster * 1e3, st.seconds_solve * 1e3, st.seconds_blur * 1e3, ms(t2, t3), st.cycles,
                 st.rho, st.error_estimate * 255, st.converged ? "" : " (NOT converged)", st.sources, st.dropped);
  }
  return Ok{};
}

}  // namespace

void add_render(CLI::App& app, int& status) {
  auto o = std::make_shared<RenderOpts>();
  CLI::App* sub = app.add_subcommand(
      "render",
      "Render diffusion-curve files (.svg, .svgz or 2008 .xml) to images: colour sources beside\n"
      "each curve, the Poisson diffusion between them, then the curves' blur. The output\n"
      "format follows the extension (or --format): .png (8/16-bit) and .jpg built in; through\n"
      "OpenImageIO .tif/.tiff (8/16-bit), .exr (half or float, linear values), .webp, .hdr,\n"
      ".ppm, .bmp, .tga. Default size: the canvas size in pixels (CSS px, 96 per inch).\n"
      "Several inputs: -o FOLDER/ or -o 'out/{name}.png' (also {dir}, {ext}, {index}).\n"
      "- is standard input (as an input) or standard output (as -o, with --format).");
  sub->add_option("input", o->in, "Input files (.svg, .svgz or .xml; - for standard input)")->required();
  sub->add_option("-o,--output", o->out,
                  "Output image (.png, .jpg, .tif, .exr, ...), a folder (ending in /) or a\n"
                  "pattern with {name}; - for standard output. Written atomically. Required\n"
                  "unless --update-preview is given");
  add_format_option(sub, o->format, "png (default in a folder), jpg, webp, tif, exr, ...");
  sub->add_flag("--update-preview", o->update_preview,
                "Re-render the input .svg's embedded preview image (spec §10) and rewrite the\n"
                "file in place, keeping everything else in it; safe: a temporary file is\n"
                "renamed over the original only when everything succeeded");
  add_preview_size_option(sub, o->preview_size, "With --update-preview, the preview");
  auto* w = sub->add_option("-w,--width", o->width,
                            "Output width in pixels; the height keeps the aspect ratio")
                ->check(range(1, kMaxOutputSide));
  auto* h = sub->add_option("-H,--height", o->height,
                            "Output height in pixels; the width keeps the aspect ratio (-H: -h is --help)")
                ->check(range(1, kMaxOutputSide));
  auto* s = sub->add_option("-z,--scale", o->scale,
                            "Output pixels per canvas pixel (zoom; e.g. 2 doubles the canvas size)")
                ->check(range(1e-6, 65536.0));
  auto* d = sub->add_option("-d,--dpi", o->dpi,
                            "Pixels per inch of the output: a canvas sized in mm, cm, in, pt or pc gets\n"
                            "its physical size at this resolution (CSS: 96 px per inch, so --dpi 96 is\n"
                            "the canvas size); stored in the PNG (pHYs), JPEG (JFIF) or TIFF. With -w, -H\n"
                            "or -z it is only stored")
                ->check(range(1, 1e6));
  w->excludes(h)->excludes(s);
  h->excludes(s);
  (void)d;
  add_background_option(sub, o->background,
                        "The colour of an image that no curve reaches (a file without curves, or a\n"
                        "--viewport away from every curve; default black)");
  sub->add_option("--viewport", o->viewport,
                  "X,Y,W,H: render only this rectangle of the canvas (canvas pixels, y down),\n"
                  "at the requested size; boundary values come from a coarse solve of the\n"
                  "whole canvas (thesis §2.2.4)");
  add_force_flag(sub, o->force);
  sub->add_flag("--no-blur", o->no_blur, "Skip the blur of the curves (sharp transitions)");
  sub->add_option("--renderer", o->renderer,
                  "multigrid (default): iterative, to the tolerance; direct: exact sparse\n"
                  "solve (Eigen), slow, the reference"
#ifdef DCURVES_HAVE_mesh
                  "; fem: finite elements on a triangle mesh\n"
                  "fitted to the curves, solved once, then rasterized at the output size\n"
                  "(--tolerance, --offset and --preview do not apply)"
#endif
                  )
      ->check(CLI::IsMember({"multigrid", "direct"
#ifdef DCURVES_HAVE_mesh
                             , "fem"
#endif
      }));
  sub->add_option("--tolerance", o->tolerance,
                  "Multigrid stops when every pixel is estimated within T/255 of the exact\n"
                  "solution (default 0.5)")
      ->check(range(1e-4, 255.0));
  sub->add_option("--offset", o->offset,
                  "Distance d of the colour sources from the curve, output pixels (default 3)")
      ->check(range(0.0, 1000.0));
  add_threads_option(sub, o->threads);
  add_jobs_option(sub, o->jobs);
  sub->add_option("--bits", o->bits,
                  "Bits per channel: PNG/TIFF 8 (default) or 16; EXR 16 (half, default) or 32")
      ->check(CLI::IsMember({8, 16, 32}));
  add_quality_option(sub, o->quality);
  sub->add_flag("--fast", o->fast, "Fast approximation: stop the solver after its full-multigrid start and two\n"
                "steps (no convergence test; typically within 2/255 of the converged image)");
  // The old spelling: elsewhere --preview embeds a PNG preview in an SVG.
  sub->add_flag("--preview", o->preview, "Deprecated spelling of --fast (elsewhere --preview embeds a preview image)");
  sub->add_flag("-v,--verbose", o->verbose, "Print the timing breakdown (read, constraints, diffusion, blur, write)\n"
                "and solver statistics to stderr");
  sub->add_flag("-q,--quiet", o->quiet, "Print nothing but errors (no warnings, no progress)");
  add_progress_option(sub, o->progress);
  sub->callback([o, &status] {
    RenderOptions ro;
    ro.width = o->width;
    ro.height = o->height;
    ro.scale = o->scale;
    ro.blur = !o->no_blur;
    ro.solver = o->renderer == "direct" ? Solver::Direct : Solver::Multigrid;
    ro.tolerance = o->tolerance / 255.0;
    ro.offset = o->offset;
    ro.threads = clamp_threads(o->threads, o->verbose, "render");
    if (o->preview && !o->quiet)
      std::fprintf(stderr, "dcurves render: warning: --preview is deprecated here, use --fast (in the other "
                           "commands --preview embeds a preview image)\n");
    ro.preview = o->fast || o->preview;
    // --dpi alone sizes the output: the canvas's CSS px are 1/96 in.
    if (o->dpi > 0 && !o->width && !o->height && !o->scale) ro.scale = o->dpi / 96.0;
    if (!o->background.empty()) {
      auto bg = parse_background(o->background);
      if (!bg) {
        status = report("render", bg.error());
        return;
      }
      ro.background = *bg;
    }
    if (!o->viewport.empty()) {
      std::vector<double> v;
      std::stringstream ss(o->viewport);
      std::string item;
      bool bad = false;
      while (std::getline(ss, item, ',')) {
        try {
          std::size_t used = 0;
          v.push_back(std::stod(item, &used));
          if (used != item.size() || !std::isfinite(v.back())) bad = true;
        } catch (...) {
          bad = true;
        }
      }
      if (bad || v.size() != 4 || !(v[2] > 0) || !(v[3] > 0)) {
        status = report("render", make_error(ErrorCode::Argument,
                                             "--viewport takes X,Y,W,H with W and H > 0, not '" +
                                                 o->viewport + "'"));
        return;
      }
      ro.viewport = Viewport{v[0], v[1], v[2], v[3]};
    }
    if (o->out.empty() && !o->update_preview) {
      status = report("render", make_error(ErrorCode::Argument, "give -o OUTPUT or --update-preview"));
      return;
    }
    std::vector<BatchJob> jobs;
    if (o->out.empty()) {
      for (const std::string& in : o->in) jobs.push_back({in, ""});
    } else {
      auto planned = plan_batch(o->in, o->out, o->format.empty() ? "png" : o->format);
      if (!planned) {
        status = report("render", planned.error());
        return;
      }
      jobs = std::move(*planned);
    }
    ImageWriteOptions wo;
    wo.quality = o->quality;
    wo.force = o->force;
    wo.dpi = o->dpi;
    // One display for the batch: "file 2/5: diffusion 40%"; with --jobs > 1
    // the file count alone (the renders run side by side).
    ProgressReporter progress("render", o->progress, o->verbose, o->quiet);
    const bool many = jobs.size() > 1;
    if (many) progress.group("file", static_cast<long long>(jobs.size()), "file");
    if (!many || o->jobs <= 1) ro.progress = progress.render_fn();
    std::atomic<long long> done{0};
    status = run_batch("render", jobs, o->jobs, [&](const BatchJob& job) {
      Status st = render_one(*o, job, ro, wo, o->verbose);
      if (many) progress.group_update(++done);
      return st;
    });
    progress.finish();
  });
}

}  // namespace dcurves::cli
