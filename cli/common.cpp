// SPDX-License-Identifier: GPL-3.0-or-later
// What every command shares (error reports, the progress line, the embedded
// preview); compiled into the dcurves executable and the vision plugin.
#include "commands.h"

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
  std::fprintf(stderr, "dcurves %s: %s\n", command, e.to_string().c_str());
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

void add_quality_option(CLI::App* sub, int& quality) {
  sub->add_option("--quality", quality, "JPEG and WebP quality, 1-100 (default 90)")->check(CLI::Range(1, 100));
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

int parse_and_run(CLI::App& app, int argc, char** argv, const int& status) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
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

Progress::Progress(std::string label, bool enabled)
    : label_(std::move(label)), enabled_(enabled && ::isatty(STDERR_FILENO)) {}

Progress::~Progress() { done(); }

void Progress::update(double fraction) {
  if (!enabled_) return;
  int pct = static_cast<int>(fraction * 100 + 0.5);
  if (pct < 0) pct = 0;
  if (pct > 100) pct = 100;
  if (pct == last_) return;
  last_ = pct;
  const int width = 30;
  int fill = pct * width / 100;
  std::fprintf(stderr, "\r%s [%.*s%*s] %3d%%", label_.c_str(), fill,
               "##############################", width - fill, "", pct);
  std::fflush(stderr);
}

void Progress::done() {
  if (!enabled_ || last_ < 0) return;
  std::fprintf(stderr, "\r%*s\r", static_cast<int>(label_.size()) + 40, "");
  std::fflush(stderr);
  last_ = -1;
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

}  // namespace dcurves::cli
