// SPDX-License-Identifier: GPL-3.0-or-later
// User-assisted intrinsic images against ground truth (thesis Part IV ch. 7
// §5; scripts/quality-intrinsic): on the synthetic scene of
// bench/intrinsic_truth.h, under white and under coloured light,
//  - the per-pixel error and LMSE of the illumination as the scripted
//    strokes are added one by one (Fig. 7.10), solved with one
//    IntrinsicSolver as in an interactive session;
//  - Table 7.1's alterations of the full script: fixed values set to the
//    ground truth, set to 1, strokes moved by up to 15 px, fixed values
//    off by up to 5 % (several seeds: median and worst);
//  - the baselines: luminance, and Retinex at the best of a few thresholds
//    (chosen on this scene, which favours it);
//  - the solve's designs: the pyramid against exact solves of the finest
//    windows (--no-designs skips it);
// printed as markdown tables, written as CSV, and as figures (PNG): the
// image with its strokes, the ground truth, ours and the baselines.
//   quality_intrinsic [OUT_DIR] [--size WxH] [--strokes N] [--seeds K] [--curve-step S] [--no-designs]
//                     [--exact-large]   (also the exact 7×7 solve: about 6 minutes)
#include <dcurves/convert/intrinsic.h>
#include <dcurves/image/image_io.h>

#include "bench_data.h"
#include "intrinsic_truth.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

using namespace dcurves;
using namespace dcurves::bench;

namespace {

struct Args {
  std::string out;
  int width = 800, height = 600, strokes = 50, seeds = 5, curve_step = 1;
  bool designs = true, exact_large = false;
};

struct Score {
  double err_s = 0, lmse_s = 0, err_r = 0, lmse_r = 0;
};

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "quality_intrinsic: %s\n", what.c_str());
  std::exit(1);
}

template <class T>
T need(Result<T> r, const char* what) {
  if (!r) fail(std::string(what) + ": " + r.error().to_string());
  return std::move(*r);
}

Score score(const Field& s, const Field& r, const TruthScene& t) {
  return {need(per_pixel_error(s, t.illumination), "error"), need(lmse(s, t.illumination), "lmse"),
          need(per_pixel_error(r, t.reflectance), "error"), need(lmse(r, t.reflectance), "lmse")};
}

Field illumination_of(const Intrinsic& d) { return {d.width, d.height, d.channels, d.illumination}; }

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

const char* kind_name(StrokeKind k) {
  switch (k) {
    case StrokeKind::FixedIllumination: return "fixed";
    case StrokeKind::ConstantReflectance: return "reflectance";
    case StrokeKind::ConstantIllumination: return "illumination";
  }
  return "?";
}

// The image with each stroke's pixels painted: fixed white, constant
// reflectance blue, constant illumination red.
Image with_strokes(const TruthScene& t, const StrokeSet& set) {
  Image im = t.image;
  const StrokeCoverage cov = need(cover_strokes(set, t.width, t.height), "cover_strokes");
  for (std::size_t g = 0; g < set.groups.size(); ++g) {
    const StrokeKind k = set.groups[g].kind;
    const float c[3] = {k == StrokeKind::ConstantReflectance ? 0.1f : 1.0f,
                        k == StrokeKind::FixedIllumination ? 1.0f : 0.1f,
                        k == StrokeKind::ConstantIllumination ? 0.1f : 1.0f};
    for (std::uint32_t p : cov.pixels[g]) std::copy(c, c + 3, &im.rgb[3 * std::size_t(p)]);
  }
  return im;
}

void write(const Image& im, const std::string& path) {
  if (auto s = write_image(im, path); !s) fail(s.error().to_string());
}

// An SVG plot of the per-pixel error against the number of strokes.
void write_plot(const std::string& path, const std::vector<std::pair<std::string, std::vector<std::pair<int, double>>>>& curves) {
  const double W = 640, H = 400, L = 60, R = 20, T = 30, B = 50;
  double xmax = 1, ymax = 1;
  for (const auto& [name, c] : curves)
    for (const auto& [n, e] : c) xmax = std::max(xmax, double(n)), ymax = std::max(ymax, e);
  ymax = std::min(ymax * 1.1, 40.0);
  const auto px = [&](double n) { return L + (n - 1) / std::max(xmax - 1, 1.0) * (W - L - R); };
  const auto py = [&](double e) { return H - B - std::min(e, ymax) / ymax * (H - T - B); };
  std::ofstream o(path);
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H
    << "' font-family='sans-serif' font-size='13'>\n<rect width='100%' height='100%' fill='white'/>\n";
  o << "<line x1='" << L << "' y1='" << H - B << "' x2='" << W - R << "' y2='" << H - B << "' stroke='black'/>\n";
  o << "<line x1='" << L << "' y1='" << T << "' x2='" << L << "' y2='" << H - B << "' stroke='black'/>\n";
  for (int i = 0; i <= 4; ++i) {
    char b[32];
    std::snprintf(b, sizeof b, "%.1f", ymax * i / 4);
    o << "<text x='10' y='" << py(ymax * i / 4) + 4 << "'>" << b << "</text>\n";
  }
  for (int n = 1; n <= int(xmax); n += std::max(1, int(xmax) / 10))
    o << "<text x='" << px(n) - 5 << "' y='" << H - B + 18 << "'>" << n << "</text>\n";
  o << "<text x='" << W / 2 - 60 << "' y='" << H - 10 << "'>number of strokes</text>\n";
  o << "<text x='" << L + 10 << "' y='" << T - 10 << "'>per-pixel error of the illumination (%)</text>\n";
  const char* colours[] = {"#1f5fbf", "#c0392b", "#27ae60", "#8e44ad"};
  for (std::size_t i = 0; i < curves.size(); ++i) {
    o << "<polyline fill='none' stroke='" << colours[i % 4] << "' stroke-width='2' points='";
    for (const auto& [n, e] : curves[i].second) o << px(n) << ',' << py(e) << ' ';
    o << "'/>\n<text x='" << W - R - 160 << "' y='" << T + 20 + 20 * double(i) << "' fill='" << colours[i % 4] << "'>"
      << curves[i].first << "</text>\n";
  }
  o << "</svg>\n";
}

struct Row {
  std::string method;
  Score median, worst;
  int runs = 1;
};

void print_table(const std::vector<Row>& rows) {
  std::printf("| method | per-pixel error s (%%) | LMSE s | per-pixel error R (%%) | LMSE R |\n|---|---|---|---|---|\n");
  for (const Row& r : rows) {
    if (r.runs == 1) {
      std::printf("| %s | %.2f | %.4f | %.2f | %.4f |\n", r.method.c_str(), r.median.err_s, r.median.lmse_s,
                  r.median.err_r, r.median.lmse_r);
    } else {
      std::printf("| %s (median / worst of %d) | %.2f / %.2f | %.4f / %.4f | %.2f / %.2f | %.4f / %.4f |\n",
                  r.method.c_str(), r.runs, r.median.err_s, r.worst.err_s, r.median.lmse_s, r.worst.lmse_s,
                  r.median.err_r, r.worst.err_r, r.median.lmse_r, r.worst.lmse_r);
    }
  }
}

// The solve's designs on the white-light scene at 400×300 (the exact solves
// of the finest windows take minutes at 800×600): the coarse-to-fine
// pyramid (the default) against the exact minimum of the finest windows,
// factored by Eigen (3×3 windows; 7×7 with --exact-large), one level.
void compare_designs(const std::filesystem::path& bunny, bool exact_large) {
  {
    // The pyramid's settings at 800×600: levels and refinement iterations.
    TruthSceneOptions so;
    if (std::filesystem::exists(bunny)) so.bunny = bunny.string();
    auto t = make_truth_scene(so);
    if (!t) fail(t.error().to_string());
    const StrokeSet script = scripted_strokes(t.value());
    std::printf("\n### pyramid settings (white light, 800x600, %zu strokes, ground-truth values)\n\n",
                script.strokes.size());
    std::printf("| levels | refine iterations | per-pixel error s (%%) | LMSE s |\n|---|---|---|---|\n");
    for (const auto& [levels, refine] : std::vector<std::pair<int, int>>{
             {4, 20}, {5, 5}, {5, 10}, {5, 20}, {5, 40}, {5, 200}, {6, 20}}) {
      IntrinsicOptions o;
      o.levels = levels;
      o.refine_iterations = refine;
      auto r = decompose_intrinsic(t.value().image, script, o);
      if (!r) fail(r.error().to_string());
      const Field s = illumination_of(r.value());
      std::printf("| %d | %d | %.2f | %.4f |\n", levels, refine, per_pixel_error(s, t.value().illumination).value(),
                  lmse(s, t.value().illumination).value());
      std::fflush(stdout);
    }
  }
  TruthSceneOptions so;
  so.width = 400;
  so.height = 300;
  if (std::filesystem::exists(bunny)) so.bunny = bunny.string();
  auto t = make_truth_scene(so);
  if (!t) fail(t.error().to_string());
  const StrokeSet script = scripted_strokes(t.value());
  std::printf("\n### designs (white light, 400x300, %zu strokes, ground-truth values)\n\n", script.strokes.size());
  std::printf("| design | per-pixel error s (%%) | LMSE s | seconds |\n|---|---|---|---|\n");
  struct D {
    const char* name;
    int window, levels;
  };
  for (const D& d : {D{"pyramid, 3x3 windows (default)", 3, 0}, D{"exact, 3x3 windows (Eigen LDLT)", 3, 1},
                     D{"exact, 7x7 windows (Eigen LDLT)", 7, 1}}) {
    if (d.window == 7 && !exact_large) continue;  // about 6 minutes
    IntrinsicOptions o;
    o.window = d.window;
    o.levels = d.levels;
    if (d.levels == 1) o.direct_max_pixels = std::size_t(1) << 30;
    const auto t0 = std::chrono::steady_clock::now();
    auto r = decompose_intrinsic(t.value().image, script, o);
    if (!r) fail(r.error().to_string());
    const double sec = seconds_since(t0);
    const Field s = illumination_of(r.value());
    std::printf("| %s | %.2f | %.4f | %.2f |\n", d.name, per_pixel_error(s, t.value().illumination).value(),
                lmse(s, t.value().illumination).value(), sec);
    std::fflush(stdout);
  }
}

int run(const Args& a) {
  const bool files = !a.out.empty();
  if (files) std::filesystem::create_directories(a.out);
  std::ofstream curve_csv, table_csv;
  if (files) {
    curve_csv.open(a.out + "/curve.csv");
    curve_csv << "light,strokes,last_kind,error_s_percent,lmse_s,iterations,seconds\n";
    table_csv.open(a.out + "/table.csv");
    table_csv << "light,method,seed,error_s_percent,lmse_s,error_r_percent,lmse_r\n";
  }
  const std::filesystem::path bunny = data_dir() / "viz/data/bunny.ply";
  std::vector<std::pair<std::string, std::vector<std::pair<int, double>>>> curves;
  for (const bool colored : {false, true}) {
    const char* light = colored ? "colored" : "white";
    TruthSceneOptions so;
    so.width = a.width;
    so.height = a.height;
    so.colored_light = colored;
    if (std::filesystem::exists(bunny)) so.bunny = bunny.string();
    const TruthScene t = need(make_truth_scene(so), "make_truth_scene");
    ScriptOptions sc;
    sc.strokes = a.strokes;
    const StrokeSet script = scripted_strokes(t, sc);
    int kinds[3] = {0, 0, 0};
    for (const Stroke& s : script.strokes) ++kinds[int(s.kind)];
    std::printf("\n### %s light: %dx%d, %zu objects%s, %zu strokes (%d fixed, %d constant reflectance, %d constant "
                "illumination)\n\n",
                light, a.width, a.height, t.scene.objects.size(), so.bunny.empty() ? "" : " (bunny included)",
                script.strokes.size(), kinds[int(StrokeKind::FixedIllumination)],
                kinds[int(StrokeKind::ConstantReflectance)], kinds[int(StrokeKind::ConstantIllumination)]);
    std::fflush(stdout);

    IntrinsicOptions io;
    io.colored = colored;
    IntrinsicSolver solver;
    auto t0 = std::chrono::steady_clock::now();
    if (auto s = solver.set_image(t.image, io); !s) fail(s.error().to_string());
    const double setup = seconds_since(t0);
    const Field measured = linear_field(t.image);

    // Fig. 7.10: strokes added one by one.
    std::vector<std::pair<int, double>> curve;
    std::printf("strokes → per-pixel error of s (%%):");
    const int total = int(script.strokes.size());
    for (int n = 1; n <= total; n = n == total ? total + 1 : std::min(total, n + a.curve_step)) {
      ScriptOptions c = sc;
      c.count = n;
      t0 = std::chrono::steady_clock::now();
      const Intrinsic d = need(solver.solve(scripted_strokes(t, c)), "solve");
      const double sec = seconds_since(t0);
      const Field s = illumination_of(d);
      const double e = need(per_pixel_error(s, t.illumination), "error"), l = need(lmse(s, t.illumination), "lmse");
      curve.push_back({n, e});
      std::printf(" %d:%.2f", n, e);
      std::fflush(stdout);
      int iters = 0;
      for (int i : d.stats.iterations) iters += i;
      if (files)
        curve_csv << light << ',' << n << ',' << kind_name(script.strokes[std::size_t(n - 1)].kind) << ',' << e << ','
                  << l << ',' << iters << ',' << sec << '\n';
    }
    std::printf("\n\n");
    curves.push_back({std::string(light) + " light", curve});

    // Table 7.1.
    std::vector<Row> rows;
    const auto ours = [&](const ScriptOptions& o, Intrinsic* keep = nullptr) {
      const Intrinsic d = need(solver.solve(scripted_strokes(t, o)), "solve");
      const Score s = score(illumination_of(d), linear_field(d.reflectance), t);
      if (keep) *keep = d;
      return s;
    };
    const auto add = [&](const std::string& name, const std::vector<Score>& v) {
      Row r;
      r.method = name;
      r.runs = int(v.size());
      const auto pick = [&](double Score::*m, bool worst) {
        std::vector<double> x;
        for (const Score& s : v) x.push_back(s.*m);
        return worst ? *std::max_element(x.begin(), x.end()) : median(x);
      };
      for (double Score::*m : {&Score::err_s, &Score::lmse_s, &Score::err_r, &Score::lmse_r})
        r.median.*m = pick(m, false), r.worst.*m = pick(m, true);
      rows.push_back(r);
      for (std::size_t i = 0; i < v.size(); ++i)
        if (files)
          table_csv << light << ",\"" << name << "\"," << (v.size() > 1 ? int(i) + 1 : 0) << ',' << v[i].err_s << ','
                    << v[i].lmse_s << ',' << v[i].err_r << ',' << v[i].lmse_r << '\n';
    };
    Intrinsic best;
    add("ours, fixed values = ground truth (thesis 2.28)", {ours(sc, &best)});
    ScriptOptions ones = sc;
    ones.values_one = true;
    add("ours, fixed values = 1 (thesis 5.98)", {ours(ones)});
    std::vector<Score> moved, off;
    for (int seed = 1; seed <= a.seeds; ++seed) {
      ScriptOptions m = sc;
      m.move = 15;
      m.perturb_seed = std::uint64_t(seed);
      moved.push_back(ours(m));
      ScriptOptions v = sc;
      v.value_error = 0.05;
      v.perturb_seed = std::uint64_t(seed);
      off.push_back(ours(v));
    }
    add("ours, strokes moved ≤ 15 px (thesis 7.12)", moved);
    add("ours, fixed values off ≤ 5 % (thesis 5.19)", off);
    const StrokeCoverage cov = need(cover_strokes(script, t.width, t.height), "cover_strokes");
    const Field lum = need(luminance_illumination(t.image, script, cov, colored), "luminance");
    add("luminance, scaled to the fixed strokes", {score(lum, reflectance_of(measured, lum), t)});
    double best_threshold = 0;
    Score best_retinex;
    Field retinex;
    best_retinex.err_s = 1e30;
    for (double th : {0.0003, 0.001, 0.003, 0.01, 0.03, 0.1}) {
      RetinexOptions ro;
      ro.threshold = th;
      ro.colored = colored;
      Field s = need(retinex_illumination(t.image, script, cov, ro), "retinex");
      const Score sc_r = score(s, reflectance_of(measured, s), t);
      if (sc_r.err_s < best_retinex.err_s) best_retinex = sc_r, best_threshold = th, retinex = std::move(s);
    }
    char name[96];
    std::snprintf(name, sizeof name, "Retinex, chromaticity threshold %g (best of 6)", best_threshold);
    add(name, {best_retinex});
    print_table(rows);
    // Where the error is: ours (ground-truth values) by object.
    {
      const Field s = illumination_of(best);
      std::vector<double> sum(t.scene.objects.size(), 0.0);
      std::vector<std::size_t> count(t.scene.objects.size(), 0);
      for (std::size_t k = 0; k < t.gbuffer.object.size(); ++k) {
        const auto o = std::size_t(t.gbuffer.object[k]);
        for (int c = 0; c < t.illumination.channels; ++c)
          sum[o] += std::abs(double(s.at(k, c)) - t.illumination.at(k, c)) / t.illumination.channels;
        ++count[o];
      }
      std::printf("\nours (ground-truth values) by object, per-pixel error of s (%%) and share of the image:");
      for (std::size_t o = 0; o < sum.size(); ++o)
        std::printf("%s %s %.2f (%.0f %%)", o ? "," : "", t.scene.objects[o].name.c_str(),
                    100.0 * sum[o] / double(std::max<std::size_t>(count[o], 1)),
                    100.0 * double(count[o]) / double(t.gbuffer.object.size()));
      std::printf("; parts the solver found unconstrained and fixed at s = 1: %zu\n", best.stats.unconstrained.size());
    }

    // Speed: a one-shot solve of the full script (matrix + solve).
    t0 = std::chrono::steady_clock::now();
    const Intrinsic one = need(decompose_intrinsic(t.image, script, io), "decompose_intrinsic");
    const double wall = seconds_since(t0);
    int iters = 0;
    for (int i : one.stats.iterations) iters += i;
    std::printf("\nspeed, %zu strokes: one-shot %.2f s (matrix %.2f s, solve %.2f s, %d levels, %d iterations);"
                " IntrinsicSolver::set_image %.2f s\n",
                script.strokes.size(), wall, one.stats.matrix_seconds, one.stats.solve_seconds, one.stats.levels, iters,
                setup);

    if (files) {
      const std::string p = a.out + "/" + light + "-";
      write(with_strokes(t, script), p + "strokes.png");
      write(t.image, p + "image.png");
      write(field_image(t.illumination), p + "s-truth.png");
      write(field_image(illumination_of(best)), p + "s-ours.png");
      write(field_image(lum), p + "s-luminance.png");
      write(field_image(retinex), p + "s-retinex.png");
      write(field_image(t.reflectance), p + "R-truth.png");
      write(best.reflectance, p + "R-ours.png");
      std::ofstream(p + "strokes.svg") << write_strokes(script);
    }
  }
  if (files) write_plot(a.out + "/curve.svg", curves);
  if (a.designs) compare_designs(bunny, a.exact_large);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    const bool more = i + 1 < argc;
    if (s == "--size" && more) {
      if (std::sscanf(argv[++i], "%dx%d", &a.width, &a.height) != 2) fail("--size WxH");
    } else if (s == "--strokes" && more) {
      a.strokes = std::atoi(argv[++i]);
    } else if (s == "--seeds" && more) {
      a.seeds = std::max(1, std::atoi(argv[++i]));
    } else if (s == "--curve-step" && more) {
      a.curve_step = std::max(1, std::atoi(argv[++i]));
    } else if (s == "--exact-large") {
      a.exact_large = true;
    } else if (s == "--no-designs") {
      a.designs = false;
    } else if (!s.empty() && s[0] != '-' && a.out.empty()) {
      a.out = s;
    } else {
      fail("usage: quality_intrinsic [OUT_DIR] [--size WxH] [--strokes N] [--seeds K] [--curve-step S] [--no-designs] [--exact-large]");
    }
  }
  return run(a);
}
