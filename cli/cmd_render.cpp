// SPDX-License-Identifier: GPL-3.0-or-later
// render: rasterize a diffusion-curve file (thesis ch. 3 §2.2).
#include "color_option.h"
#include "commands.h"
#include "files.h"
#include "render_stream.h"

#include <dcurves/core/file.h>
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
  // Tiles: --tile COL,ROW of --tiles COLS,ROWS; --plan FILE; --tile-size PX.
  std::string tile, tiles, plan;
  int tile_size = 0;
  std::optional<Tile> parsed_tile;
};

// "A,B" with two integers in [lo, hi], or nullopt.
std::optional<std::pair<int, int>> parse_pair(const std::string& text, int lo, int hi) {
  const auto comma = text.find(',');
  if (comma == std::string::npos) return std::nullopt;
  auto one = [&](const std::string& t) -> std::optional<int> {
    if (t.empty() || t.size() > 9) return std::nullopt;
    for (char c : t)
      if (c < '0' || c > '9') return std::nullopt;
    const int v = std::stoi(t);
    if (v < lo || v > hi) return std::nullopt;
    return v;
  };
  auto a = one(text.substr(0, comma)), b = one(text.substr(comma + 1));
  if (!a || !b) return std::nullopt;
  return std::make_pair(*a, *b);
}

// --tile and --tiles, checked against each other (the image size is checked
// by tile_rect() once it is known).
Result<std::optional<Tile>> parse_tile_options(const RenderOpts& o) {
  if (o.tile.empty() && o.tiles.empty()) return std::optional<Tile>{};
  if (o.tile.empty() || o.tiles.empty())
    return make_error(ErrorCode::Argument, "--tile COL,ROW and --tiles COLS,ROWS go together");
  auto grid = parse_pair(o.tiles, 1, kMaxOutputSide);
  if (!grid)
    return make_error(ErrorCode::Argument, "--tiles takes COLS,ROWS, two whole numbers 1.." +
                                               std::to_string(kMaxOutputSide) + ", not '" + o.tiles + "'");
  auto at = parse_pair(o.tile, 0, kMaxOutputSide);
  if (!at)
    return make_error(ErrorCode::Argument, "--tile takes COL,ROW, two whole numbers from 0, not '" + o.tile + "'");
  if (at->first >= grid->first || at->second >= grid->second)
    return make_error(ErrorCode::Argument, "--tile " + o.tile + " is out of range: with --tiles " + o.tiles +
                                               " COL is 0.." + std::to_string(grid->first - 1) + " and ROW 0.." +
                                               std::to_string(grid->second - 1));
  return std::optional<Tile>(Tile{at->first, at->second, grid->first, grid->second});
}

// Reads a plan file and checks it against the document and options.
Result<std::shared_ptr<const RenderPlan>> load_plan(const std::string& path, const Document& doc,
                                                    const RenderOptions& ro) {
  auto bytes = read_file(path, std::size_t(1) << 30);
  if (!bytes) return bytes.error();
  auto plan = plan_from_bytes(reinterpret_cast<const std::uint8_t*>(bytes->data()), bytes->size());
  if (!plan) {
    Error e = plan.error();  // "not a dcurves render plan: …"
    e.file = path;
    return e;
  }
  RenderOptions full = ro;
  full.tile = Tile{};  // the whole image's size, with a tiled image's limit
  full.plan.reset();
  auto size = output_size(doc, full);
  if (!size) return size.error();
  auto key = plan_key(doc, full);
  if (!key) return key.error();
  if (plan->width != size->width || plan->height != size->height)
    return make_error(ErrorCode::Argument,
                      "the plan is for a " + std::to_string(plan->width) + "x" + std::to_string(plan->height) +
                          " image, this render is " + std::to_string(size->width) + "x" +
                          std::to_string(size->height) + " (make the plan with the same size options)",
                      path);
  if (plan->key != *key)
    return make_error(ErrorCode::Argument,
                      "the plan was made for another document or other options (blur, offset, tolerance, "
                      "renderer, --fast, background); make it again with 'dcurves plan'",
                      path);
  return std::shared_ptr<const RenderPlan>(std::make_shared<RenderPlan>(std::move(*plan)));
}

// The size, blur and solver options, shared by render and plan.
void add_size_options(CLI::App* sub, RenderOpts& opts) {
  RenderOpts* o = &opts;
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
}

constexpr const char* kFastHelp =
    "Fast approximation: stop the solver after its full-multigrid start and two\n"
    "steps (no convergence test; typically within 2/255 of the converged image)";

void add_solver_options(CLI::App* sub, RenderOpts& opts) {
  RenderOpts* o = &opts;
  sub->add_option("--tolerance", o->tolerance,
                  "Multigrid stops when every pixel is estimated within T/255 of the exact\n"
                  "solution (default 0.5)")
      ->check(range(1e-4, 255.0));
  sub->add_option("--offset", o->offset,
                  "Distance d of the colour sources from the curve, output pixels (default 3)")
      ->check(range(0.0, 1000.0));
}

// RenderOptions from the parsed options (no viewport, tile or progress).
Result<RenderOptions> build_render_options(const RenderOpts& opts, const char* command) {
  const RenderOpts* o = &opts;
  RenderOptions ro;
  ro.width = o->width;
  ro.height = o->height;
  ro.scale = o->scale;
  ro.blur = !o->no_blur;
  ro.solver = o->renderer == "direct" ? Solver::Direct : Solver::Multigrid;
  ro.tolerance = o->tolerance / 255.0;
  ro.offset = o->offset;
  ro.threads = clamp_threads(o->threads, o->verbose, command);
  if (o->preview && !o->quiet)
    std::fprintf(stderr, "dcurves %s: warning: --preview is deprecated here, use --fast (in the other "
                         "commands --preview embeds a preview image)\n", command);
  ro.preview = o->fast || o->preview;
  // --dpi alone sizes the output: the canvas's CSS px are 1/96 in.
  if (o->dpi > 0 && !o->width && !o->height && !o->scale) ro.scale = o->dpi / 96.0;
  if (!o->background.empty()) {
    auto bg = parse_background(o->background);
    if (!bg) return bg.error();
    ro.background = *bg;
  }
  return ro;
}

// One file: `job.input` rendered to `job.output` (and/or its preview
// updated). `ro` and `wo` are the settings shared by the batch.
Status render_one(const RenderOpts& o, const BatchJob& job, RenderOptions ro, ImageWriteOptions wo,
                  bool verbose, ProgressReporter* progress) {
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
  const bool dzi = ext == ".dzi";
  if (dzi) {
    if (o.parsed_tile) return make_error(ErrorCode::Argument, "a .dzi pyramid is the whole image: not with --tile");
    if (target.to_stdout) return make_error(ErrorCode::Argument, "a .dzi pyramid is a folder: it cannot go to -o -");
    if (wo.bits != 8) return make_error(ErrorCode::Argument, ".dzi tiles are 8-bit PNG: not --bits " + std::to_string(wo.bits));
  } else if (Status st = check_image_output(target.path, wo); !st) {
    return st;
  }
  std::vector<ReadWarning> warnings;  // a repaired mirror (spec §5.6)
  auto doc = load_document(*in, {}, &warnings);
  if (!doc) return doc.error();
  if (!o.quiet)
    for (const ReadWarning& w : warnings)
      std::fprintf(stderr, "dcurves render: %s\n", display_name(w.to_string()).c_str());
  const auto t1 = std::chrono::steady_clock::now();
  std::shared_ptr<const RenderPlan> plan;
  if (!o.plan.empty()) {
    auto p = load_plan(o.plan, *doc, ro);
    if (!p) return p.error();
    plan = *p;
  }
  // Streamed: tile by tile to the file (render_stream.h).
  if (!o.parsed_tile && o.renderer != "fem" && can_stream(target.path)) {
    RenderOptions tiled = ro;
    if (!tiled.viewport) tiled.tile = Tile{};  // a tiled image's limit: any area
    auto size = output_size(*doc, tiled);
    if (!size) return size.error();
    // (-o - is spooled whole anyway: a big image to stdout renders in memory)
    const bool big = (long long)size->width * size->height > kStreamPixels && !target.to_stdout;
    if (dzi || o.tile_size > 0 || plan || big) {
      if (target.to_stdout)
        return make_error(ErrorCode::Argument, "a streamed render (--tile-size, --plan) cannot go to -o -");
      auto st = render_streamed(*doc, ro, target.path, wo, o.tile_size > 0 ? o.tile_size : kStreamTileSide, plan,
                                progress);
      if (!st) return st.error();
      if (verbose)
        std::fprintf(stderr, "render: %s: %dx%d px streamed in %lld tile renders; %.1f s\n",
                     display_name(job.input).c_str(), st->width, st->height, st->tiles,
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      return Ok{};
    }
  }
  if (plan && !o.parsed_tile)
    return make_error(ErrorCode::Argument, "--plan is for tiles: give --tile, or a .png, .tif or .dzi output "
                                           "(rendered tile by tile)");
  if (o.parsed_tile) {
    ro.tile = o.parsed_tile;
    ro.plan = plan;
    auto size = output_size(*doc, ro);
    if (!size) return size.error();
    if (auto rect = tile_rect(*ro.tile, size->width, size->height); !rect) {
      Error e = rect.error();
      e.message = "--tile " + o.tile + " of --tiles " + o.tiles + " in the " + std::to_string(size->width) + "x" +
                  std::to_string(size->height) + " image: " + e.message;
      return e;
    }
  }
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
      "- is standard input (as an input) or standard output (as -o, with --format).\n"
      "Big images: beyond 16 Mpx (or with --tile-size) a .png, .tif or .tiff output is\n"
      "rendered tile by tile and streamed to the file (PNG row by row; tiled, compressed\n"
      "BigTIFF), in bounded memory whatever the size; -o NAME.dzi writes a Deep Zoom\n"
      "pyramid (NAME.dzi + NAME_files/) for web viewers, every level rendered at its size.\n"
      "One tile of an image, for renders spread over machines: --tile COL,ROW --tiles\n"
      "COLS,ROWS; the tiles stitch into the full render without a seam. Their shared\n"
      "coarse solve can be made once with 'dcurves plan' and given with --plan.");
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
  add_size_options(sub, *o);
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
  add_solver_options(sub, *o);
  add_threads_option(sub, o->threads);
  add_jobs_option(sub, o->jobs);
  sub->add_option("--tile", o->tile,
                  "COL,ROW: render only this tile (0-based) of the image cut into --tiles\n"
                  "COLS,ROWS equal parts; the size options give the FULL image's size, the\n"
                  "output holds tile COL,ROW's pixels [COL*W/COLS, (COL+1)*W/COLS) x [ROW*H/ROWS,\n"
                  "(ROW+1)*H/ROWS). Tiles rendered apart stitch into the untiled render");
  sub->add_option("--tiles", o->tiles, "COLS,ROWS: the grid of --tile (both are needed)");
  sub->add_option("--plan", o->plan,
                  "FILE: the shared coarse solve of a tiled render, from 'dcurves plan' with the\n"
                  "same input and size, blur and solver options (else an error); without it each\n"
                  "tile makes its own (same pixels, more time). For --tile or streamed renders");
  sub->add_option("--tile-size", o->tile_size,
                  "PX: render tile by tile, tiles of about PX x PX, streamed to the output (.png,\n"
                  ".tif, .tiff, .dzi); the default beyond 16 Mpx (then 1024). Memory: one band of\n"
                  "tiles at a time")
      ->check(range(16, kMaxOutputSide));
  sub->add_option("--bits", o->bits,
                  "Bits per channel: PNG/TIFF 8 (default) or 16; EXR 16 (half, default) or 32")
      ->check(CLI::IsMember({8, 16, 32}));
  add_quality_option(sub, o->quality);
  sub->add_flag("--fast", o->fast, kFastHelp);
  // The old spelling: elsewhere --preview embeds a PNG preview in an SVG.
  sub->add_flag("--preview", o->preview, "Deprecated spelling of --fast (elsewhere --preview embeds a preview image)");
  sub->add_flag("-v,--verbose", o->verbose, "Print the timing breakdown (read, constraints, diffusion, blur, write)\n"
                "and solver statistics to stderr");
  sub->add_flag("-q,--quiet", o->quiet, "Print nothing but errors (no warnings, no progress)");
  add_progress_option(sub, o->progress);
  sub->callback([o, &status] {
    auto built = build_render_options(*o, "render");
    if (!built) {
      status = report("render", built.error());
      return;
    }
    RenderOptions ro = *built;
    auto tile = parse_tile_options(*o);
    if (!tile) {
      status = report("render", tile.error());
      return;
    }
    o->parsed_tile = *tile;
    if (o->parsed_tile && !o->viewport.empty()) {
      status = report("render", make_error(ErrorCode::Argument, "--tile and --viewport do not go together (a tile is "
                                                                 "a part of the whole canvas's image)"));
      return;
    }
    if ((o->parsed_tile || !o->plan.empty() || o->tile_size) && o->renderer == "fem") {
      status = report("render", make_error(ErrorCode::Argument, "tiled renders (--tile, --plan, --tile-size) need "
                                                                 "--renderer multigrid or direct"));
      return;
    }
    if ((!o->plan.empty() || o->tile_size) && !o->viewport.empty()) {
      status = report("render", make_error(ErrorCode::Argument, "--plan and --tile-size render the whole canvas: "
                                                                 "not with --viewport"));
      return;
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
      Status st = render_one(*o, job, ro, wo, o->verbose, many ? nullptr : &progress);
      if (many) progress.group_update(++done);
      return st;
    });
    progress.finish();
  });
}

void add_plan(CLI::App& app, int& status) {
  auto o = std::make_shared<RenderOpts>();
  CLI::App* sub = app.add_subcommand(
      "plan",
      "Make the plan of a tiled render: the coarse solve of the whole canvas (and its blur\n"
      "map) that every tile of 'dcurves render --tile COL,ROW --tiles COLS,ROWS' needs,\n"
      "in a small file (a few MB whatever the size) that the tiles read with --plan\n"
      "instead of each solving it again. Give the same size, blur and solver options as\n"
      "the tiles' renders: a plan for another document, size or options is refused.\n"
      "Example: dcurves plan fish.xml -o fish.plan -w 32768; then on each machine\n"
      "dcurves render fish.xml -w 32768 --plan fish.plan --tiles 8,8 --tile 3,5 -o t_3_5.png");
  sub->add_option("input", o->in, "Input file (.svg, .svgz or .xml; - for standard input)")->required()->expected(1);
  sub->add_option("-o,--output", o->out, "The plan file to write (atomically)")->required();
  add_size_options(sub, *o);
  add_force_flag(sub, o->force);
  sub->add_flag("--no-blur", o->no_blur, "For renders without the blur (--no-blur)");
  sub->add_option("--renderer", o->renderer, "multigrid (default) or direct, as the tiles' renders")
      ->check(CLI::IsMember({"multigrid", "direct"}));
  add_solver_options(sub, *o);
  sub->add_flag("--fast", o->fast, "For renders with --fast");
  add_threads_option(sub, o->threads);
  sub->add_flag("-v,--verbose", o->verbose, "Print the plan's size and time to stderr");
  sub->callback([o, &status] {
    auto ro = build_render_options(*o, "plan");
    if (!ro) {
      status = report("plan", ro.error());
      return;
    }
    auto run = [&]() -> Status {
      const auto t0 = std::chrono::steady_clock::now();
      auto in = resolve_input(o->in.front(), InputKind::Document);
      if (!in) return in.error();
      if (o->out == "-") return make_error(ErrorCode::Argument, "the plan goes to a file, not -o -");
      if (Status st = check_output(o->out, o->force, {*in}); !st) return st;
      auto doc = load_document(*in, {}, nullptr);
      if (!doc) return doc.error();
      auto plan = make_plan(*doc, *ro);
      if (!plan) return plan.error();
      const std::vector<std::uint8_t> bytes = plan_bytes(*plan);
      FileWriteOptions fo;
      fo.force = o->force;
      if (Status st = write_file_atomic(o->out, std::string_view(reinterpret_cast<const char*>(bytes.data()),
                                                                 bytes.size()), fo);
          !st)
        return st;
      if (o->verbose)
        std::fprintf(stderr, "plan: %s: for %dx%d px, coarse %dx%d, %zu bytes, %.1f ms\n",
                     display_name(o->in.front()).c_str(), plan->width, plan->height, plan->coarse_width,
                     plan->coarse_height, bytes.size(),
                     std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      return Ok{};
    };
    Status st = run();
    status = st ? 0 : report("plan", st.error());
  });
}

}  // namespace dcurves::cli
