// SPDX-License-Identifier: GPL-3.0-or-later
// What every command shares (error reports, the progress line, the embedded
// preview); compiled into the dcurves executable and the vision plugin.
#include "commands.h"
#include "files.h"

#include <dcurves/image/frames.h>
#include <dcurves/image/image_io.h>
#include <dcurves/raster/render.h>

#include <dcurves/core/file.h>
#include <dcurves/format/io.h>
#include <dcurves/format/memory.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <new>
#include <cstdint>
#include <cstdlib>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace dcurves::cli {

int report(const char* command, const Error& e) {
  progress_abandon_active();  // the progress line cleared first
  std::fprintf(stderr, "dcurves %s: %s\n", command, display_name(e.to_string()).c_str());
  return 1;
}

CLI::Validator range(double min, double max) {
  const std::string desc = "[" + message_number(min) + " - " + message_number(max) + "]";
  return CLI::Validator(
      [min, max](std::string& input) -> std::string {
        double v = 0;
        if (!CLI::detail::lexical_cast(input, v)) return "Value " + input + " is not a number";
        if (std::isnan(v) || v < min || v > max)
          return "Value " + input + " not in range " + message_number(min) + " to " + message_number(max);
        return std::string();
      },
      desc);
}

void add_force_flag(CLI::App* sub, bool& force) {
  sub->add_flag("--force", force, "Replace an output file that is read-only (its mode is kept)");
}

void add_threads_option(CLI::App* sub, int& threads, const std::string& names) {
  sub->add_option(names, threads,
                  "Worker threads (0 = all cores, or $DCURVES_THREADS; the default); the result\n"
                  "does not depend on it")
      ->check(range(0, kMaxThreads));
}

void add_preview_size_option(CLI::App* sub, int& size, const std::string& what) {
  sub->add_option("--preview-size", size,
                  what + ": longest side in pixels (default 1024; never larger than the\ncanvas)")
      ->check(range(kMinPreviewSize, kMaxPreviewSize));
}

void add_quality_option(CLI::App* sub, int& quality) {
  sub->add_option("--quality", quality, "JPEG and WebP quality, 1-100 (default 90)")->check(range(1, 100));
}

Status check_output(const std::string& output, bool force, const std::vector<std::string>& inputs) {
  FileWriteOptions fo;
  fo.force = force;
  if (Status s = check_output_path(output, fo); !s) return s;
  for (const std::string& in : inputs)
    if (same_file(in, output))
      return make_error(ErrorCode::Argument,
                        "the output is the input file " + in + " (give another output name)", output);
  return Ok{};
}

int clamp_threads(int requested, bool verbose, const char* command) {
  cpu_set_t set;
  int cores = 0;
  if (::sched_getaffinity(0, sizeof set, &set) == 0) cores = CPU_COUNT(&set);
  if (cores <= 0) cores = int(::sysconf(_SC_NPROCESSORS_ONLN));
  if (cores <= 0 || requested <= cores) return requested;
  if (verbose)
    std::fprintf(stderr, "dcurves %s: --threads %d is more than the %d usable cores; using %d\n", command,
                 requested, cores, cores);
  return cores;
}

std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates) {
  auto distance = [](const std::string& a, const std::string& b) {
    // Optimal string alignment (Levenshtein plus adjacent transpositions).
    const std::size_t n = a.size(), m = b.size();
    std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
    for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
    for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
    for (std::size_t i = 1; i <= n; ++i)
      for (std::size_t j = 1; j <= m; ++j) {
        d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] != b[j - 1])});
        if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    return d[n][m];
  };
  std::string best, prefix;
  std::size_t best_d = 1 + word.size() / 4 + 1, prefixes = 0;
  for (const std::string& c : candidates) {
    const std::size_t dd = distance(word, c);
    if (dd < best_d) best_d = dd, best = c;
    if (word.size() >= 3 && c.compare(0, word.size(), word) == 0) ++prefixes, prefix = c;
  }
  if (!best.empty()) return best;
  return prefixes == 1 ? prefix : std::string();
}

namespace {

// "unknown command" / "unknown option" with a suggestion, for the parse
// errors that CLI11 words as "A subcommand is required" or "The following
// arguments were not expected"; false where it is not one of those.
bool explain_unknown(CLI::App& app, int argc, char** argv) {
  std::vector<std::string> commands;
  for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) commands.push_back(sub->get_name());
  auto options_of = [](const CLI::App& a) {
    std::vector<std::string> names;
    for (const CLI::Option* opt : a.get_options()) {
      for (const std::string& l : opt->get_lnames()) names.push_back("--" + l);
      for (const std::string& s : opt->get_snames()) names.push_back("-" + s);
    }
    return names;
  };
  const std::string prog = app.get_name();
  if (argc < 2) return false;
  const std::string first = argv[1];
  if (first.empty()) return false;
  if (first[0] != '-') {
    if (std::find(commands.begin(), commands.end(), first) != commands.end()) {
      // A known command: look for options it does not have.
      CLI::App* sub = app.get_subcommand(first);
      const std::vector<std::string> known = options_of(*sub);
      for (int i = 2; i < argc; ++i) {
        std::string a = argv[i];
        if (a == "--") break;
        if (a.size() < 2 || a[0] != '-' || (a[1] >= '0' && a[1] <= '9') || a[1] == '.') continue;
        if (const auto eq = a.find('='); eq != std::string::npos) a.resize(eq);
        if (std::find(known.begin(), known.end(), a) != known.end()) continue;
        // -abc: a cluster of known short flags is fine.
        if (a[1] != '-' && a.size() > 2) {
          bool all = true;
          for (std::size_t k = 1; k < a.size() && all; ++k)
            all = std::find(known.begin(), known.end(), std::string("-") + a[k]) != known.end();
          if (all) continue;
        }
        const std::string s = did_you_mean(a, known);
        std::fprintf(stderr, "%s %s: unknown option '%s'%s\nRun '%s %s --help' for its options.\n", prog.c_str(),
                     first.c_str(), a.c_str(), s.empty() ? "" : (" - did you mean '" + s + "'?").c_str(), prog.c_str(),
                     first.c_str());
        return true;
      }
      return false;
    }
    const std::string s = did_you_mean(first, commands);
    std::fprintf(stderr, "%s: unknown command '%s'%s\nRun '%s --help' for the list of commands.\n", prog.c_str(),
                 first.c_str(), s.empty() ? "" : (" - did you mean '" + s + "'?").c_str(), prog.c_str());
    return true;
  }
  const std::vector<std::string> known = options_of(app);
  if (std::find(known.begin(), known.end(), first) != known.end()) return false;
  const std::string s = did_you_mean(first, known);
  std::fprintf(stderr, "%s: unknown option '%s'%s\nRun '%s --help' for the commands and options.\n", prog.c_str(),
               first.c_str(), s.empty() ? "" : (" - did you mean '" + s + "'?").c_str(), prog.c_str());
  return true;
}

}  // namespace

int parse_and_run(CLI::App& app, int argc, char** argv, const int& status) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const bool usage = dynamic_cast<const CLI::RequiredError*>(&e) || dynamic_cast<const CLI::ExtrasError*>(&e);
    if (usage && explain_unknown(app, argc, argv)) return 2;
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  return status;
}


void use_huge_page_heap() {
#if defined(__GLIBC__) && defined(MADV_HUGEPAGE)
  if (std::getenv("GLIBC_TUNABLES")) return;
  // The main heap grows in 64 MiB steps of address space (not memory), and
  // blocks up to 32 MiB come from it instead of their own mmap; the first
  // step is advised as huge pages, so its first touches fault 2 MiB at a
  // time. Render buffers of 2 MiB and more have their own huge-page mmap
  // (BigAlloc, raster/grid.h).
  constexpr std::size_t kPad = std::size_t(64) << 20, kHuge = std::size_t(2) << 20;
  if (!mallopt(M_MMAP_THRESHOLD, 32 << 20) || !mallopt(M_TOP_PAD, int(kPad)) ||
      !mallopt(M_TRIM_THRESHOLD, int(2 * kPad)))
    return;
  // Larger than the heap's free top (static constructors made the heap
  // before main), so that it extends the heap by the pad now.
  void* first = std::malloc(std::size_t(1) << 20);
  if (!first) return;
  const auto lo = (reinterpret_cast<std::uintptr_t>(first) + kHuge - 1) & ~(kHuge - 1);
  const auto hi = reinterpret_cast<std::uintptr_t>(::sbrk(0)) & ~(kHuge - 1);
  if (hi > lo) ::madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);
  std::free(first);
#endif
}

int run_guarded(const std::function<int()>& body) {
  // A kill by SIGINT, SIGTERM or SIGHUP removes the temporary files of
  // unfinished writes (core/file.h).
  install_temp_cleanup_handlers();
  // No exception ends the process with an abort: out of memory (the
  // estimate before a job is a model) and library exceptions are reported
  // with exit status 1; the outputs are untouched (written by rename only).
  try {
    return body();
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "dcurves: error: %s\n", out_of_memory_message().c_str());
    return 1;
  } catch (const std::exception& e) {
    // OpenCV reports a failed allocation as cv::Exception "Insufficient memory" / "Failed to allocate".
    const char* what = e.what();
    if (std::strstr(what, "nsufficient memory") || std::strstr(what, "ailed to allocate") ||
        std::strstr(what, "bad_alloc") || std::strstr(what, "out of memory"))
      std::fprintf(stderr, "dcurves: error: %s\n", out_of_memory_message().c_str());
    else
      std::fprintf(stderr, "dcurves: internal error: %s\n", what);
    return 1;
  }
}

Result<Preview> make_preview(const Document& doc, int size, RenderOptions ro) {
  const double longest = std::max(doc.canvas.width, doc.canvas.height);
  ro.width = ro.height = 0;
  ro.viewport.reset();
  ro.scale = std::min(1.0, size / longest);
  auto img = render(doc, ro);
  if (!img) return img.error();
  // zlib level 6: previews are small and kept in the file.
  auto png = encode_png(*img, 8, 6);
  if (!png) return png.error();
  return Preview{"image/png", std::move(*png)};
}

CLI::Validator odd_number() {
  return CLI::Validator(
      [](std::string& input) -> std::string {
        long v = 0;
        if (!CLI::detail::lexical_cast(input, v)) return "Value " + input + " is not an integer";
        if (v % 2 == 0) return "Value " + input + " is not odd";
        return std::string();
      },
      "ODD");
}

CLI::Validator positive(double max) {
  return CLI::Validator(
      [max](std::string& input) -> std::string {
        double v = 0;
        if (!CLI::detail::lexical_cast(input, v)) return "Value " + input + " is not a number";
        if (!(v > 0) || v > max)
          return "Value " + input + " not in range (0 to " + message_number(max) + "]";
        return std::string();
      },
      "(0 - " + message_number(max) + "]");
}

namespace {

// The names a frame pattern may read or write first (a read sequence starts
// at one of 0..4, a written one at 0).
std::vector<std::string> first_names(const FramePattern& p) {
  std::vector<std::string> names;
  for (long k = 0; k < 5; ++k) names.push_back(p.name(k));
  return names;
}

}  // namespace

Status check_video_names(const std::string& in, const std::string& out, bool force,
                         const std::vector<std::string>& also) {
  std::vector<std::string> out_names{out};
  if (is_frame_pattern(out)) {
    auto p = FramePattern::parse(out);
    if (!p) return make_error(ErrorCode::Argument, "-o " + out + ": " + p.error().message);
    if (Status st = check_image_output(p->name(0)); !st)
      return make_error(ErrorCode::Argument, "-o " + out + ": " + st.error().message);
    out_names = first_names(*p);
  } else if (const std::string ext = lower_extension(out); ext != ".mp4" && ext != ".avi") {
    return make_error(ErrorCode::Argument,
                      "-o " + out + ": expected a .mp4 or .avi video, or a frame pattern such as frames/%04d.png");
  }
  const std::filesystem::path folder = std::filesystem::path(out_names.front()).parent_path();
  if (!folder.empty() && !std::filesystem::is_directory(folder))
    return make_error(ErrorCode::Io, "the output folder " + folder.string() + " does not exist");
  std::vector<std::string> in_names{in};
  if (is_frame_pattern(in)) {
    auto p = FramePattern::parse(in);
    if (!p) return make_error(ErrorCode::Argument, in + ": " + p.error().message);
    in_names = first_names(*p);
  }
  in_names.insert(in_names.end(), also.begin(), also.end());
  for (const std::string& name : out_names)
    if (Status st = check_output(name, force, in_names); !st) return st;
  return Ok{};
}

}  // namespace dcurves::cli
