// SPDX-License-Identifier: GPL-3.0-or-later
// intrinsic, relight: user-assisted intrinsic images (thesis Part IV ch. 7;
// include/dcurves/convert/intrinsic.h). A photo and a stroke file
// (spec/strokes.md) in; the reflectance and the illumination out, or the
// photo relit with its illumination inverted, tinted or scaled (Fig. 7.14).
#include "color_option.h"
#include "commands.h"
#include "files.h"
#include "vision_commands.h"

#include <dcurves/convert/intrinsic.h>
#include <dcurves/core/file.h>
#include <dcurves/format/strokes.h>
#include <dcurves/format/svg.h>
#include <dcurves/image/image_io.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace dcurves::cli {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr int kMaxLevels = 6;  // IntrinsicSolver::set_image's bound
constexpr std::size_t kMaxRegionWarnings = 10;  // unconstrained regions named one by one

// The options both commands share: the photo, the strokes, the solver.
struct DecomposeOpts {
  std::string in, strokes, preview, background;
  IntrinsicOptions io;
  bool verbose = false, quiet = false, force = false;
  int bits = 0, quality = ImageWriteOptions{}.quality;
  ProgressMode progress = ProgressMode::Auto;
};

// An output file: its name and the write options for its format.
struct Output {
  const char* option;  // "-o", "--illumination", "--preview"
  std::string path;
  ImageWriteOptions write;
};

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Formats that store linear light (write_image applies the sRGB EOTF).
bool stores_linear(const std::string& path) {
  const std::string e = lower_extension(path);
  return e == ".exr" || e == ".hdr";
}

// `image` for write_image: linear values (--linear-input) are encoded first
// where the file stores linear light, so that the file holds them as they are.
Status write_output(Image image, bool linear_values, const Output& out) {
  if (linear_values && stores_linear(out.path))
    for (float& v : image.rgb) v = linear_to_srgb(v);
  return write_image(image, out.path, out.write);
}

// The photo and the stroke file (the outputs come next in --help).
void add_input_options(CLI::App* sub, DecomposeOpts& o) {
  sub->add_option("input", o.in, "The photo (PNG, JPEG, or any format OpenImageIO reads; - for standard input)")
      ->required();
  sub->add_option("--strokes", o.strokes,
                  "The stroke file (spec/strokes.md): an SVG of ordinary paths, each marked\n"
                  "dcv:constraint=\"reflectance\", \"illumination\" or \"fixed\" (or class dcv-reflectance,\n"
                  "dcv-illumination, dcv-fixed). A fixed path's dcv:illumination is its value, \"v\" or\n"
                  "\"r g b\" (default 1: fully lit); the paths of one kind and one stroke colour are one\n"
                  "constraint; stroke-width is the brush size. Drawn on a canvas of the photo's size, or\n"
                  "of its aspect ratio (then scaled)")
      ->required();
}

// The solver's options and the common flags.
void add_solver_options(CLI::App* sub, DecomposeOpts& o, const std::string& preview_what) {
  const IntrinsicOptions d;
  sub->add_flag("--colored", o.io.colored,
                "Coloured illumination (§3.3): one solve per channel, the illumination RGB");
  sub->add_option("--window", o.io.window,
                  "The local windows' side w, pixels: odd, 3-15 (default 3; larger windows suit\n"
                  "textured reflectance and cost little with the pyramid)")
      ->check(range(3, 15))
      ->check(odd_number());
  sub->add_option("--levels", o.io.levels,
                  "Pyramid levels, solved coarse to fine (§4): 1 = full size only; 0 = automatic\n"
                  "(halve while the short side keeps >= 32 px, at most 6; the default)")
      ->check(range(0, kMaxLevels));
  sub->add_option("--epsilon", o.io.epsilon,
                  "epsilon of eq. 7.6, the regularisation of the windows' planes (default " +
                      message_number(d.epsilon) + ")")
      ->check(positive(1));
  sub->add_option("--weight", o.io.weight,
                  "w of eq. 7.16: the weight of the constant-reflectance and constant-illumination\n"
                  "strokes, 0-1e6 (default " + message_number(d.weight) + ")")
      ->check(range(0, 1e6));
  sub->add_option("--tolerance", o.io.tolerance,
                  "Conjugate gradients stop when the residual is below T times the right-hand side\n"
                  "(default " + message_number(d.tolerance) + ")")
      ->check(positive(1));
  sub->add_option("--max-iterations", o.io.max_iterations,
                  "Conjugate-gradient iterations of the coarsest level at most, where it is too large\n"
                  "to factor (default " + std::to_string(d.max_iterations) + ")")
      ->check(range(1, 1e7));
  sub->add_option("--refine-iterations", o.io.refine_iterations,
                  "Conjugate-gradient iterations refining each finer level at most (default " +
                      std::to_string(d.refine_iterations) + ";\n"
                      "more: closer to the converged solution of the finest windows, slower)")
      ->check(range(0, 1e7));
  sub->add_flag("--linear-input", o.io.linear_input,
                "The photo's values are linear light (a linear 16-bit PNG or TIFF), not sRGB; the\n"
                "outputs are then linear too. EXR and HDR are read as linear: they need no flag");
  add_background_option(sub, o.background, "The colour under the photo's transparent pixels (default white)");
  sub->add_option("--preview", o.preview,
                  preview_what + ", rewritten after each pyramid level\n"
                  "(coarsest first: at once on a large photo), for a viewer to show early");
  add_threads_option(sub, o.io.threads, "-j,--threads");
  sub->add_option("--bits", o.bits,
                  "Bits per channel of the outputs: PNG/TIFF 8 (default) or 16; EXR 16 (half,\n"
                  "default) or 32")
      ->check(CLI::IsMember({8, 16, 32}));
  add_quality_option(sub, o.quality);
  sub->add_flag("-v,--verbose", o.verbose,
                "Print each pyramid level as it is solved, then the levels, iterations, residual,\n"
                "non-zeros, constrained pixels and times to stderr");
  sub->add_flag("-q,--quiet", o.quiet, "Print nothing but errors (no warnings, no progress)");
  add_progress_option(sub, o.progress);
  add_force_flag(sub, o.force);
}

// Checks made before anything is read: each output's format and folder,
// no output twice, none an input.
Status check_outputs(std::vector<Output>& outputs, const DecomposeOpts& o, const std::vector<std::string>& inputs) {
  for (std::size_t k = 0; k < outputs.size(); ++k) {
    Output& out = outputs[k];
    if (out.path == "-")
      return make_error(ErrorCode::Argument,
                        std::string(out.option) + " -: standard output is not supported: give a file name");
    const std::string ext = lower_extension(out.path);
    out.write.bits = o.bits ? o.bits : (ext == ".exr" ? 16 : ext == ".hdr" ? 32 : 8);
    out.write.quality = o.quality;
    out.write.force = o.force;
    if (Status st = check_image_output(out.path, out.write); !st)
      return make_error(ErrorCode::Argument, std::string(out.option) + " " + out.path + ": " + st.error().message);
    if (Status st = check_output(out.path, o.force, inputs); !st) return st;
    std::error_code ec;
    const fs::path a = fs::weakly_canonical(fs::absolute(out.path, ec), ec);
    for (std::size_t j = 0; j < k; ++j)
      if (a == fs::weakly_canonical(fs::absolute(outputs[j].path, ec), ec) || same_file(out.path, outputs[j].path))
        return make_error(ErrorCode::Argument, std::string(outputs[j].option) + " and " + out.option +
                                                   " name the same file " + out.path);
  }
  return Ok{};
}

// "800x600".
std::string size_text(double w, double h) { return message_number(w) + "x" + message_number(h); }

// The strokes read and placed on the photo, their warnings printed.
struct PlacedStrokes {
  StrokeSet set;
  StrokeCoverage coverage;
};

Result<PlacedStrokes> read_placed_strokes(const char* command, const std::string& path, const std::string& shown,
                                          const Image& photo, bool quiet) {
  StrokeReadOptions so;
  so.file = shown;
  std::vector<ReadWarning> warnings;
  auto set = read_strokes_file(path, so, &warnings);
  if (!quiet)
    for (const ReadWarning& w : warnings)
      std::fprintf(stderr, "dcurves %s: %s\n", command, display_name(w.to_string()).c_str());
  if (!set) return set.error();
  auto coverage = cover_strokes(*set, photo.width, photo.height);
  if (!coverage) {
    if (coverage.error().code != ErrorCode::Argument) return coverage.error();
    return make_error(ErrorCode::Argument,
                      "the strokes were drawn on a " + size_text(set->width, set->height) +
                          " canvas, whose aspect ratio is not the photo's (" +
                          size_text(photo.width, photo.height) + "): were they drawn on another picture?",
                      shown);
  }
  if (!quiet && (std::fabs(set->width - photo.width) > 1e-9 || std::fabs(set->height - photo.height) > 1e-9))
    std::fprintf(stderr, "dcurves %s: %s: warning: the strokes' canvas is %s, the photo %s: the strokes are scaled by %s\n",
                 command, shown.c_str(), size_text(set->width, set->height).c_str(),
                 size_text(photo.width, photo.height).c_str(), message_number(coverage->scale_x).c_str());
  return PlacedStrokes{std::move(*set), std::move(*coverage)};
}

// The decomposition as the illumination of one pyramid level makes it (for
// --preview): s ≥ 0, R = I / max(s, min_illumination), R = 0 where I ≤ 0.
Intrinsic partial_intrinsic(const Image& photo, const IntrinsicOptions& io, const std::vector<float>& s) {
  Intrinsic d;
  d.width = photo.width, d.height = photo.height;
  const std::size_t n = std::size_t(photo.width) * photo.height;
  d.channels = s.size() == 3 * n ? 3 : 1;
  d.linear = io.linear_input;
  d.illumination = s;
  for (float& v : d.illumination) v = std::max(v, 0.f);
  d.reflectance = photo;
  for (std::size_t k = 0; k < n; ++k)
    for (int c = 0; c < 3; ++c) {
      float& r = d.reflectance.rgb[3 * k + c];
      const float i = io.linear_input ? r : srgb_to_linear(r);
      const float sk = std::max(d.illumination[d.channels == 3 ? 3 * k + c : k], float(io.min_illumination));
      const float lin = i > 0 ? i / sk : 0.f;
      r = io.linear_input ? lin : linear_to_srgb(lin);
    }
  return d;
}

// on_level's work: the progress fraction, the -v line and the preview.
class LevelReporter {
 public:
  LevelReporter(const char* command, ProgressReporter& bar, const DecomposeOpts& o, const Image& photo,
                std::function<Image(const Intrinsic&)> preview_image, std::optional<Output> preview)
      : command_(command), bar_(bar), o_(o), photo_(photo), preview_image_(std::move(preview_image)),
        preview_(std::move(preview)) {}

  void start() { t0_ = Clock::now(); }

  void operator()(int level, const std::vector<float>& s) {
    if (levels_ == 0) levels_ = level + 1;  // the coarsest comes first
    // Work in proportion to the pixels: level k has 4^-k of them.
    double done = 0, left = 0;
    for (int k = 0; k < levels_; ++k) (k >= level ? done : left) += std::pow(0.25, k);
    bar_.fraction(done / (done + left));
    std::string line = std::string(command_) + ": level " + std::to_string(level);
    if (level > 0) line += " (1/" + std::to_string(1 << level) + " scale)";
    char t[64];
    std::snprintf(t, sizeof t, ": solved at %.2f s", seconds_since(t0_));
    line += t;
    if (preview_ && !preview_failed_ && !s.empty()) {
      const Image img = preview_image_(partial_intrinsic(photo_, o_.io, s));
      if (Status st = write_output(img, o_.io.linear_input, *preview_); !st) {
        preview_failed_ = true;
        if (!o_.quiet)
          bar_.note("dcurves " + std::string(command_) + ": warning: --preview not written: " +
                    display_name(st.error().to_string()));
      } else {
        line += "; preview " + preview_->path;
      }
    }
    if (o_.verbose) bar_.note(line);
  }

 private:
  const char* command_;
  ProgressReporter& bar_;
  const DecomposeOpts& o_;
  const Image& photo_;
  std::function<Image(const Intrinsic&)> preview_image_;
  std::optional<Output> preview_;
  int levels_ = 0;
  bool preview_failed_ = false;
  Clock::time_point t0_ = Clock::now();
};

void warn_unconstrained(const char* command, const Intrinsic& d) {
  const auto& u = d.stats.unconstrained;
  for (std::size_t k = 0; k < u.size() && k < kMaxRegionWarnings; ++k) {
    const std::size_t x = u[k].first % std::size_t(d.width), y = u[k].first / std::size_t(d.width);
    std::fprintf(stderr,
                 "dcurves %s: warning: a region of %zu pixels around (%zu, %zu) has no fixed-illumination "
                 "stroke; its brightest pixel is taken as fully lit\n",
                 command, u[k].second, x, y);
  }
  if (u.size() > kMaxRegionWarnings) {
    std::size_t pixels = 0;
    for (std::size_t k = kMaxRegionWarnings; k < u.size(); ++k) pixels += u[k].second;
    std::fprintf(stderr, "dcurves %s: warning: and %zu more such regions (%zu pixels)\n", command,
                 u.size() - kMaxRegionWarnings, pixels);
  }
  if (d.stats.strokes_outside > 0)
    std::fprintf(stderr, "dcurves %s: warning: %zu stroke%s outside the photo and constrain%s nothing\n", command,
                 d.stats.strokes_outside, d.stats.strokes_outside == 1 ? " lies" : "s lie",
                 d.stats.strokes_outside == 1 ? "s" : "");
}

void print_stats(const char* command, const Intrinsic& d, const IntrinsicOptions& io, const PlacedStrokes& s) {
  const IntrinsicStats& st = d.stats;
  std::size_t kinds[3] = {0, 0, 0};
  for (const StrokeGroup& g : s.set.groups) ++kinds[int(g.kind)];
  std::fprintf(stderr,
               "%s: %dx%d px, %s illumination, window %d, %d level%s; %zu strokes in %zu groups (%zu fixed, "
               "%zu reflectance, %zu illumination)\n",
               command, d.width, d.height, d.channels == 3 ? "coloured" : "grey", io.window, st.levels,
               st.levels == 1 ? "" : "s", s.set.strokes.size(), s.set.groups.size(),
               kinds[int(StrokeKind::FixedIllumination)], kinds[int(StrokeKind::ConstantReflectance)],
               kinds[int(StrokeKind::ConstantIllumination)]);
  std::fprintf(stderr, "%s: pixels fixed %zu, constant reflectance %zu, constant illumination %zu; L %zu non-zeros\n",
               command, st.fixed_pixels, st.reflectance_pixels, st.illumination_pixels, st.nonzeros);
  std::string its;
  for (int n : st.iterations) its += (its.empty() ? "" : ", ") + std::to_string(n);
  std::fprintf(stderr, "%s: iterations per level (finest first) %s; relative residual %.3g\n", command,
               its.empty() ? "none" : its.c_str(), st.residual);
  std::fprintf(stderr, "%s: matrices %.3f s, solve %.3f s\n", command, st.matrix_seconds, st.solve_seconds);
}

// Both commands: checks, reads, solves; the outputs are the caller's.
// `preview_image` makes --preview's image of a (partial) decomposition.
Result<Intrinsic> decompose(const char* command, const DecomposeOpts& o, std::vector<Output>& outputs,
                            const std::function<Image(const Intrinsic&)>& preview_image) {
  ImageReadOptions ro;
  if (Status st = apply_background(o.background, ro); !st) return st.error();
  auto in = resolve_input(o.in, InputKind::Image);
  if (!in) return in.error();
  auto strokes_path = resolve_input(o.strokes, InputKind::Document);
  if (!strokes_path) return strokes_path.error();
  std::optional<Output> preview;
  if (!o.preview.empty()) outputs.push_back({"--preview", o.preview, {}});
  if (Status st = check_outputs(outputs, o, {*in, *strokes_path}); !st) return st.error();
  if (!o.preview.empty()) {
    preview = outputs.back();
    outputs.pop_back();
  }
  IntrinsicOptions io = o.io;
  io.threads = clamp_threads(io.threads, o.verbose, command);

  auto photo = read_image(*in, ro);
  if (!photo) return photo.error();
  auto strokes = read_placed_strokes(command, *strokes_path, o.strokes, *photo, o.quiet);
  if (!strokes) return strokes.error();

  ProgressReporter bar(command, o.progress, o.verbose, o.quiet);
  LevelReporter levels(command, bar, o, *photo, preview_image, preview);
  io.on_level = [&levels](int level, const std::vector<float>& s) { levels(level, s); };
  bar.stage("matrices");
  IntrinsicSolver solver;
  if (Status st = solver.set_image(*photo, io); !st) {
    bar.abandon();
    return st.error();
  }
  bar.stage("solve");
  levels.start();
  auto d = solver.solve(strokes->set, strokes->coverage);
  if (!d) {
    bar.abandon();
    return d.error();
  }
  bar.finish();
  if (!o.quiet) warn_unconstrained(command, *d);
  if (o.verbose) print_stats(command, *d, io, *strokes);
  return d;
}

// The command's callback: runs `body`, reports its error, -v's total time.
void set_callback(CLI::App* sub, const char* command, std::shared_ptr<const DecomposeOpts> o,
                  std::function<Status()> body, int& status) {
  sub->callback([command, o, body, &status] {
    const auto t0 = Clock::now();
    if (Status st = body(); !st) {
      status = report(command, st.error());
      return;
    }
    if (o->verbose) std::fprintf(stderr, "%s: total %.2f s\n", command, seconds_since(t0));
    status = 0;
  });
}

// --tint: three linear factors "R,G,B" (each >= 0, may exceed 1), or a
// colour in SVG syntax (its sRGB values linearised).
Result<std::array<float, 3>> parse_tint(const std::string& text) {
  std::array<float, 3> t{};
  std::stringstream ss(text);
  std::string item;
  int n = 0;
  bool numbers = true;
  while (std::getline(ss, item, ',')) {
    double v = 0;
    if (n == 3 || !CLI::detail::lexical_cast(item, v)) {
      numbers = false;
      break;
    }
    if (!(v >= 0) || v > 1e6)
      return make_error(ErrorCode::Argument, "--tint: " + item + " is not a factor from 0 to 1e6");
    t[n++] = float(v);
  }
  if (numbers && n == 3 && text.back() != ',') return t;
  auto c = parse_background(text);
  if (!c)
    return make_error(ErrorCode::Argument, "--tint '" + text +
                                               "': give three factors R,G,B (such as 1,0.6,0.3) or a colour "
                                               "(such as orange or #ffa050)");
  return std::array<float, 3>{srgb_to_linear(float(c->x)), srgb_to_linear(float(c->y)), srgb_to_linear(float(c->z))};
}

}  // namespace

void add_intrinsic(CLI::App& app, int& status) {
  struct Opts : DecomposeOpts {
    std::string out, illumination;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = app.add_subcommand("intrinsic", kIntrinsicHelp);
  add_input_options(sub, *o);
  sub->add_option("-o,--output", o->out,
                  "The reflectance R = I / s: an image (.png, .jpg, .tif, .exr, ...), written atomically");
  sub->add_option("--illumination", o->illumination,
                  "The illumination s: grey, or RGB with --colored; 1 = fully lit (.exr keeps the\n"
                  "values above 1); written atomically. Give -o, --illumination or both");
  add_solver_options(sub, *o, "The coarse illumination");
  set_callback(
      sub, "intrinsic", o,
      [o]() -> Status {
        if (o->out.empty() && o->illumination.empty())
          return make_error(ErrorCode::Argument, "give -o REFLECTANCE, --illumination ILLUMINATION or both");
        std::vector<Output> outputs;
        if (!o->out.empty()) outputs.push_back({"-o", o->out, {}});
        if (!o->illumination.empty()) outputs.push_back({"--illumination", o->illumination, {}});
        const bool linear = o->io.linear_input;
        auto d = decompose("intrinsic", *o, outputs,
                           [linear](const Intrinsic& p) { return illumination_image(p, linear); });
        if (!d) return d.error();
        for (const Output& out : outputs) {
          const bool reflectance = out.option == std::string("-o");
          const Image img = reflectance ? std::move(d->reflectance) : illumination_image(*d, linear);
          if (Status st = write_output(img, linear, out); !st) return st;
        }
        return Ok{};
      },
      status);
}

void add_relight(CLI::App& app, int& status) {
  struct Opts : DecomposeOpts {
    std::string out, tint;
    RelightOptions r;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = app.add_subcommand("relight", kRelightHelp);
  add_input_options(sub, *o);
  sub->add_option("-o,--output", o->out, "The relit photo: an image (.png, .jpg, .tif, .exr, ...), written atomically")
      ->required();
  sub->add_flag("--invert", o->r.invert,
                "Light where the photo is dark: s' = 1 - s (daylight to night, thesis Fig. 7.14)");
  sub->add_option("--tint", o->tint,
                  "Multiply the new illumination by a colour: three linear factors R,G,B (such as\n"
                  "1,0.6,0.3) or a colour in SVG syntax (#ffa050, orange; its linear values)");
  sub->add_option("--gain", o->r.gain, "Multiply the new illumination by G, 0-1000 (default 1)")
      ->check(range(0, 1000));
  add_solver_options(sub, *o, "The photo relit from the coarse illumination");
  set_callback(
      sub, "relight", o,
      [o]() -> Status {
        RelightOptions r = o->r;
        if (!o->tint.empty()) {
          auto t = parse_tint(o->tint);
          if (!t) return t.error();
          r.tint = *t;
        }
        std::vector<Output> outputs{{"-o", o->out, {}}};
        auto d = decompose("relight", *o, outputs, [r](const Intrinsic& p) { return relight(p, r); });
        if (!d) return d.error();
        return write_output(relight(*d, r), o->io.linear_input, outputs.front());
      },
      status);
}

}  // namespace dcurves::cli
