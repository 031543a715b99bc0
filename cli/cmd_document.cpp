// SPDX-License-Identifier: GPL-3.0-or-later
// info, validate and convert: the document-level subcommands.
#include "color_option.h"
#include "commands.h"
#include "files.h"

#include <dcurves/format/animation.h>
#include <dcurves/format/geometry.h>
#include <dcurves/format/io.h>
#include <dcurves/format/svg.h>
#ifdef DCURVES_HAVE_raster
#include <dcurves/raster/render.h>
#endif
#ifdef DCURVES_HAVE_mesh
#include <dcurves/mesh/mesh.h>
#include <dcurves/mesh/outputs.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>

namespace dcurves::cli {

namespace {

struct Bounds {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0;
  double x1 = -x0, y1 = -x0;
  void add(Vec2 p) {
    x0 = std::min(x0, p.x), y0 = std::min(y0, p.y);
    x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
  }
  bool empty() const { return x0 > x1; }
};

// Tight bounds of a cubic: its end points and the points where a coordinate
// of the derivative vanishes (roots of a quadratic per axis).
void add_cubic_bounds(const Cubic& c, Bounds& b) {
  b.add(c[0]);
  b.add(c[3]);
  for (int axis = 0; axis < 2; ++axis) {
    double p0 = c[0][axis], p1 = c[1][axis], p2 = c[2][axis], p3 = c[3][axis];
    // B'(t)/3 = a t^2 + b t + c
    double qa = -p0 + 3 * p1 - 3 * p2 + p3, qb = 2 * (p0 - 2 * p1 + p2), qc = p1 - p0;
    double roots[2];
    int n = 0;
    if (std::abs(qa) < 1e-12) {
      if (std::abs(qb) > 1e-12) roots[n++] = -qc / qb;
    } else {
      double disc = qb * qb - 4 * qa * qc;
      if (disc >= 0) {
        double s = std::sqrt(disc);
        roots[n++] = (-qb + s) / (2 * qa);
        roots[n++] = (-qb - s) / (2 * qa);
      }
    }
    for (int i = 0; i < n; ++i)
      if (roots[i] > 0 && roots[i] < 1) b.add(bezier_point(c, roots[i]));
  }
}

std::string json_string(const std::string& s) {
  std::string r = "\"";
  for (unsigned char ch : s) {
    switch (ch) {
      case '"': r += "\\\""; break;
      case '\\': r += "\\\\"; break;
      case '\n': r += "\\n"; break;
      case '\t': r += "\\t"; break;
      case '\r': r += "\\r"; break;
      default:
        if (ch < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", ch);
          r += buf;
        } else {
          r += static_cast<char>(ch);
        }
    }
  }
  return r + "\"";
}

struct Summary {
  std::size_t curves = 0, closed = 0, segments = 0, left = 0, right = 0, blur = 0, with_lifetime = 0;
  double min_lifetime = 0, max_lifetime = 0, max_sigma = 0;
  Bounds bounds;
};

Summary summarize(const Document& doc) {
  Summary s;
  s.curves = doc.curves.size();
  bool first_life = true;
  for (const Curve& c : doc.curves) {
    s.closed += c.closed;
    s.segments += c.segment_count();
    s.left += c.left.size();
    s.right += c.right.size();
    s.blur += c.blur.size();
    for (const BlurStop& b : c.blur) s.max_sigma = std::max(s.max_sigma, b.sigma);
    if (c.lifetime) {
      ++s.with_lifetime;
      s.min_lifetime = first_life ? *c.lifetime : std::min(s.min_lifetime, *c.lifetime);
      s.max_lifetime = first_life ? *c.lifetime : std::max(s.max_lifetime, *c.lifetime);
      first_life = false;
    }
    for (std::size_t i = 0; i < c.segment_count(); ++i) add_cubic_bounds(c.segment(i), s.bounds);
  }
  return s;
}

void print_info(const std::string& path, const Document& doc, bool json) {
  Summary s = summarize(doc);
  if (json) {
    std::printf("{\n  \"file\": %s,\n", json_string(path).c_str());
    std::printf("  \"canvas\": {\"width\": %.17g, \"height\": %.17g},\n", doc.canvas.width,
                doc.canvas.height);
    std::printf("  \"space\": \"%s\",\n", diffusion_space_name(doc.space));
    std::printf("  \"curves\": %zu,\n  \"closed_curves\": %zu,\n  \"segments\": %zu,\n", s.curves,
                s.closed, s.segments);
    std::printf("  \"stops\": {\"left\": %zu, \"right\": %zu, \"blur\": %zu},\n", s.left, s.right,
                s.blur);
    std::printf("  \"max_blur\": %.17g,\n", s.max_sigma);
    if (s.with_lifetime)
      std::printf("  \"lifetime\": {\"curves\": %zu, \"min\": %.17g, \"max\": %.17g},\n",
                  s.with_lifetime, s.min_lifetime, s.max_lifetime);
    else
      std::printf("  \"lifetime\": null,\n");
    if (s.bounds.empty())
      std::printf("  \"bounds\": null,\n");
    else
      std::printf("  \"bounds\": {\"x\": %.17g, \"y\": %.17g, \"width\": %.17g, \"height\": %.17g},\n",
                  s.bounds.x0, s.bounds.y0, s.bounds.x1 - s.bounds.x0, s.bounds.y1 - s.bounds.y0);
    std::printf("  \"preview\": %s\n}\n", doc.preview ? json_string(doc.preview->mime).c_str() : "null");
    return;
  }
  std::printf("file:      %s\n", path.c_str());
  std::printf("canvas:    %g x %g px\n", doc.canvas.width, doc.canvas.height);
  std::printf("space:     %s\n", diffusion_space_name(doc.space));
  std::printf("curves:    %zu (%zu closed)\n", s.curves, s.closed);
  std::printf("segments:  %zu cubic Bezier\n", s.segments);
  std::printf("stops:     %zu left, %zu right, %zu blur (max blur %g px)\n", s.left, s.right, s.blur,
              s.max_sigma);
  if (s.with_lifetime)
    std::printf("lifetime:  %zu curves, %g .. %g\n", s.with_lifetime, s.min_lifetime, s.max_lifetime);
  if (!s.bounds.empty())
    std::printf("bounds:    x %g .. %g, y %g .. %g\n", s.bounds.x0, s.bounds.x1, s.bounds.y0,
                s.bounds.y1);
  std::printf("preview:   %s\n", doc.preview ? doc.preview->mime.c_str() : "none");
}

// A file as an animation: our SVG may hold keyframes (spec §17); every other
// input is one keyframe at time 0.
Result<Animation> load_animation(const std::string& path, std::vector<ReadWarning>* warnings = nullptr) {
  if (format_from_extension(path) == FileFormat::Svg) {
    SvgReadOptions so;
    so.warnings = warnings;  // spec §5.6
    return read_animation_file(path, so);
  }
  auto doc = load_document(path);
  if (!doc) return doc.error();
  Animation a;
  a.canvas = doc->canvas;
  a.space = doc->space;
  a.keyframes.push_back(Keyframe{0, Easing{}, std::move(doc->curves)});
  return a;
}

}  // namespace

void add_info(CLI::App& app, int& status) {
  struct Opts {
    std::vector<std::string> files;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = app.add_subcommand(
      "info", "Print a summary of diffusion-curve files: canvas, counts of curves, segments and\n"
              "stops, tight bounds of the geometry. Several files: one summary each (with\n"
              "--json a JSON array; a file that cannot be read is an object with \"error\").");
  sub->add_option("file", o->files,
                  "Input files (.svg or .svgz in our format, or 2008 .xml; - for standard input)")
      ->required();
  sub->add_flag("--json", o->json, "Print the summary as a JSON object (an array for several files)");
  sub->callback([o, &status] {
    const bool many = o->files.size() > 1;
    if (many && std::count(o->files.begin(), o->files.end(), "-") > 1) {
      status = report("info", make_error(ErrorCode::Argument, "standard input (-) is given more than once"));
      return;
    }
    if (o->json && many) std::printf("[\n");
    int failed = 0;
    for (std::size_t f = 0; f < o->files.size(); ++f) {
      const std::string& name = o->files[f];
      if (f > 0) std::printf(o->json ? ",\n" : "\n");
      Status st = [&]() -> Status {
        auto path = resolve_input(name, InputKind::Document);
        if (!path) return path.error();
        auto doc = load_document(*path);
        if (!doc && doc.error().code == ErrorCode::Unsupported) {
          // An animation: summarize each keyframe.
          auto anim = load_animation(*path);
          if (!anim) return anim.error();
          const std::size_t n = anim->keyframes.size();
          if (o->json) std::printf("{\n\"file\": %s,\n\"keyframes\": [\n", json_string(name).c_str());
          for (std::size_t k = 0; k < n; ++k) {
            const Keyframe& kf = anim->keyframes[k];
            if (o->json) {
              std::printf("{\"time\": %.17g, \"easing\": %s, \"document\":\n", kf.time,
                          json_string(format_easing(kf.easing)).c_str());
            } else {
              std::printf("%skeyframe:  %zu of %zu, time %g s, easing %s\n", k ? "\n" : "", k + 1, n, kf.time,
                          format_easing(kf.easing).c_str());
            }
            print_info(name, keyframe_document(*anim, k), o->json);
            if (o->json) std::printf("}%s\n", k + 1 < n ? "," : "");
          }
          if (o->json) std::printf("]\n}\n");
          return Ok{};
        }
        if (!doc) return doc.error();
        print_info(name, *doc, o->json);
        return Ok{};
      }();
      if (!st) {
        ++failed;
        Error e = st.error();
        if (e.file.empty()) e.file = name;
        if (o->json && many)
          std::printf("{\"file\": %s, \"error\": %s}\n", json_string(name).c_str(),
                      json_string(display_name(e.to_string())).c_str());
        std::fflush(stdout);
        report("info", e);
      }
    }
    if (o->json && many) std::printf("]\n");
    if (many && failed)
      std::fprintf(stderr, "dcurves info: %d of %zu files failed\n", failed, o->files.size());
    status = failed ? 1 : 0;
  });
}

void add_validate(CLI::App& app, int& status) {
  struct Opts {
    std::vector<std::string> files;
    bool json = false, quiet = false;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = app.add_subcommand(
      "validate", "Check files against the format (spec/format.md) and the input limits.\n"
                  "Prints the first problem of each file with its file, line and column; exit 1\n"
                  "if any is invalid.");
  sub->add_option("file", o->files, "Input files (.svg, .svgz or 2008 .xml; - for standard input)")->required();
  sub->add_flag("--json", o->json,
                "One JSON object per file on stdout (an array for several files): file, valid,\n"
                "curves, keyframes, warnings; or file, valid (false), error, line, column");
  sub->add_flag("-q,--quiet", o->quiet, "Print nothing: the exit status says whether every file is valid");
  sub->callback([o, &status] {
    if (std::count(o->files.begin(), o->files.end(), "-") > 1) {
      status = report("validate", make_error(ErrorCode::Argument, "standard input (-) is given more than once"));
      return;
    }
    const bool many = o->files.size() > 1;
    if (o->json && many) std::printf("[\n");
    int failed = 0;
    for (std::size_t f = 0; f < o->files.size(); ++f) {
      const std::string& name = o->files[f];
      std::vector<ReadWarning> warnings;  // a repaired mirror (spec §5.6)
      Result<Animation> anim = [&]() -> Result<Animation> {
        auto path = resolve_input(name, InputKind::Document);
        if (!path) return path.error();
        return load_animation(*path, &warnings);
      }();
      const char* sep = o->json && many && f + 1 < o->files.size() ? "," : "";
      if (!anim) {
        ++failed;
        Error e = anim.error();
        if (e.file.empty()) e.file = name;
        if (o->json)
          std::printf("{\"file\": %s, \"valid\": false, \"error\": %s, \"line\": %d, \"column\": %d}%s\n",
                      json_string(name).c_str(), json_string(display_name(e.message)).c_str(), e.line, e.column, sep);
        else if (!o->quiet)
          report("validate", e);
        continue;
      }
      std::size_t curves = 0;
      for (const Keyframe& k : anim->keyframes) curves = std::max(curves, k.curves.size());
      std::string warned;
      for (const ReadWarning& w : warnings) {
        warned += (warned.empty() ? "" : ", ") + json_string(display_name(w.to_string()));
        if (!o->json && !o->quiet) std::printf("%s\n", display_name(w.to_string()).c_str());
      }
      if (o->json)
        std::printf("{\"file\": %s, \"valid\": true, \"curves\": %zu, \"keyframes\": %zu, \"warnings\": [%s]}%s\n",
                    json_string(name).c_str(), curves, anim->keyframes.size(), warned.c_str(), sep);
      else if (o->quiet)
        ;
      else if (anim->keyframes.size() == 1)
        std::printf("%s: valid, %zu curves\n", name.c_str(), anim->keyframes[0].curves.size());
      else
        std::printf("%s: valid animation, %zu keyframes from %g s to %g s\n", name.c_str(), anim->keyframes.size(),
                    anim->keyframes.front().time, anim->keyframes.back().time);
      std::fflush(stdout);
    }
    if (o->json && many) std::printf("]\n");
    if (many && failed && !o->quiet && !o->json)
      std::fprintf(stderr, "dcurves validate: %d of %zu files failed\n", failed, o->files.size());
    status = failed ? 1 : 0;
  });
}

void add_convert(CLI::App& app, int& status) {
  struct Opts {
    std::vector<std::string> files;
    std::string out, format, export_blur = "fit", background;
    bool preview = false, no_preview = false, force = false, quiet = false;
    int preview_size = 1024, jobs = 1;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = app.add_subcommand(
      "convert", "Convert between formats, chosen by extension: our SVG (.svg, .svgz) and the\n"
                 "2008 prototype XML (.xml). The output is written atomically: on failure no file is\n"
                 "left. 'convert IN OUT' and 'convert IN... -o OUT' both work; several inputs take\n"
                 "-o FOLDER/ or a pattern with {name}."
#ifdef DCURVES_HAVE_mesh
                 "\nMesh exports (the finite-element solve on a triangle mesh, spec §18):\n"
                 "  .pdf       one page, the mesh as a Gouraud-shaded triangle shading (type 4):\n"
                 "             smooth at any zoom in any PDF viewer\n"
                 "  .mesh.svg  plain SVG of flat-coloured triangles, for editors without our\n"
                 "             extension (larger, approximate)\n"
                 "  .mesh      the solved mesh as text (dcurves-mesh 1, spec/mesh.md)"
#endif
      );
  sub->add_option("files", o->files,
                  "Input files (.svg, .svgz or .xml; - for standard input), then, without -o,\n"
                  "the output file")
      ->required();
  sub->add_option("-o,--output", o->out,
                  "Output file (.svg, .svgz (gzip) or .xml"
#ifdef DCURVES_HAVE_mesh
                  "; .pdf, .mesh.svg or .mesh"
#endif
                  "), a folder (ending in /) or a pattern\n"
                  "with {name}; - for standard output (with --format)");
  add_format_option(sub, o->format, "svg (default in a folder), svgz, xml"
#ifdef DCURVES_HAVE_mesh
                    ", pdf, mesh"
#endif
  );
  add_jobs_option(sub, o->jobs);
#ifdef DCURVES_HAVE_mesh
  sub->add_option("--export-blur", o->export_blur,
                  ".pdf and .mesh.svg (which cannot blur): fit (default): vertex colours\n"
                  "fitted to the blurred render (least squares); sample: sampled from it;\n"
                  "none: the unblurred diffusion")
      ->check(CLI::IsMember({"sample", "fit", "none"}));
#endif
#ifdef DCURVES_HAVE_raster
  sub->add_flag("--preview", o->preview,
                "SVG output: render the image and embed it as a PNG preview under the curves'\n"
                "fallback strokes, so viewers without the extension show the picture (spec §10)");
  add_preview_size_option(sub, o->preview_size, "The embedded preview (--preview)");
  add_background_option(sub, o->background,
                        "With --preview, the preview's colour where no curve reaches (default black)");
#endif
  sub->add_flag("--no-preview", o->no_preview, "SVG output: drop a preview the input carries");
  sub->add_flag("-q,--quiet", o->quiet, "Print nothing but errors (not the warnings of a repaired mirror, spec §5.6)");
  add_force_flag(sub, o->force);
  sub->callback([o, &status] {
    std::vector<std::string> inputs = o->files;
    std::string spec = o->out;
    if (spec.empty()) {
      // The positional form: convert IN OUT.
      if (inputs.size() != 2) {
        status = report("convert", make_error(ErrorCode::Argument,
                                              inputs.size() < 2 ? "give an output: convert IN OUT, or -o OUT"
                                                                : "several inputs need -o FOLDER/ or -o 'out/{name}.svg'"));
        return;
      }
      spec = inputs.back();
      inputs.pop_back();
    }
    auto planned = plan_batch(inputs, spec, o->format.empty() ? "svg" : o->format);
    if (!planned) {
      status = report("convert", planned.error());
      return;
    }
    status = run_batch("convert", *planned, o->jobs, [&](const BatchJob& job) -> Status {
      auto in_path = resolve_input(job.input, InputKind::Document);
      if (!in_path) return in_path.error();
      auto t = resolve_output(job.output, o->format);
      if (!t) return t.error();
      if (Status st = check_format_agrees(job.output, o->format); !st) return st;
      const OutputTarget target = *t;
      const std::string in = *in_path, out = target.path;

      // convert works in place too (convert f.svg f.svg): the input is not refused as output.
      if (Status st = check_output(out, o->force, {}); !st) return st.error();
      FileWriteOptions fo;
      fo.force = o->force;
#ifdef DCURVES_HAVE_mesh
      // Mesh exports, by extension (".mesh.svg" before ".svg").
      std::string lower = out;
      for (char& c : lower) c = char(std::tolower(static_cast<unsigned char>(c)));
      auto ends = [&](const char* e) { return lower.ends_with(e); };
      if (ends(".pdf") || ends(".mesh.svg") || ends(".mesh")) {
        if (o->preview || o->no_preview) {
          return make_error(ErrorCode::Argument,
                            "--preview and --no-preview apply to .svg output only", out);
        }
        auto doc = load_document(in);
        if (!doc) return doc.error();
        auto mesh = build_mesh(*doc);
        if (!mesh) return mesh.error();
        const ExportBlur eb = o->export_blur == "none"     ? ExportBlur::None
                              : o->export_blur == "sample" ? ExportBlur::Sample
                                                           : ExportBlur::Fit;
        Result<std::string> bytes = std::string();
        if (ends(".pdf")) {
          PdfOptions po;
          po.blur = eb;
          bytes = write_mesh_pdf(*mesh, po);
        } else if (ends(".mesh.svg")) {
          MeshSvgOptions so;
          so.blur = eb;
          bytes = write_mesh_svg(*mesh, so);
        } else {
          bytes = write_mesh_text(*mesh);
        }
        if (!bytes) return bytes.error();
        if (Status st = write_file_atomic(out, *bytes, fo); !st) return st.error();
        return finish_output(target);
      }
#endif
      const FileFormat fmt = format_from_extension(out);
      if (fmt == FileFormat::Unknown) {
        return make_error(ErrorCode::Argument,
                          "unknown output format: use a .svg, .svgz or .xml name"
#ifdef DCURVES_HAVE_mesh
                          " (or .pdf, .mesh.svg, .mesh)"
#endif
                          , out);
      }
      if ((o->preview || o->no_preview) && fmt != FileFormat::Svg) {
        return make_error(ErrorCode::Argument,
                          "--preview and --no-preview apply to .svg output only", out);
      }
      std::vector<ReadWarning> warnings;  // a repaired mirror (spec §5.6)
      auto doc = load_document(in, {}, &warnings);
      if (!o->quiet)
        for (const ReadWarning& w : warnings)
          std::fprintf(stderr, "dcurves convert: %s\n", display_name(w.to_string()).c_str());
      if (!doc && doc.error().code == ErrorCode::Unsupported && fmt == FileFormat::Svg &&
          !o->preview) {
        // An animation: SVG to SVG keeps every keyframe (format 1.1).
        auto anim = load_animation(in);
        if (!anim) return anim.error();
        if (Status st = write_document_text(out, write_animation(*anim), fo); !st) return st.error();
        return finish_output(target);
      }
      if (!doc) return doc.error();
      if (o->no_preview) doc->preview.reset();
#ifdef DCURVES_HAVE_raster
      if (o->preview) {
        RenderOptions base;
        if (!o->background.empty()) {
          auto bg = parse_background(o->background);
          if (!bg) return bg.error();
          base.background = *bg;
        }
        auto preview = make_preview(*doc, o->preview_size, base);
        if (!preview) return preview.error();
        doc->preview = std::move(*preview);
      }
#endif
      if (Status st = save_document(*doc, out, fo); !st) return st.error();
      return finish_output(target);
    });
  });
}

}  // namespace dcurves::cli
