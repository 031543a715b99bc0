// SPDX-License-Identifier: GPL-3.0-or-later
// dcurves: the command-line front end. One subcommand per job; each has --help.
#include "commands.h"

#include <dcurves/format/io.h>
#include <dcurves/format/memory.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <new>
#include <sched.h>
#include <unistd.h>

#ifndef DCURVES_VERSION
#define DCURVES_VERSION "unknown"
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

}  // namespace dcurves::cli

int main(int argc, char** argv) {
  CLI::App app{
      "dcurves " DCURVES_VERSION " - diffusion curves: vector images whose curves carry a colour\n"
      "on each side and a blur, rendered by solving a Poisson equation between the curves.\n"
      "Files: our SVG extension (.svg, spec/format.md) and the 2008 prototype XML (.xml).",
      "dcurves"};
  app.require_subcommand(1);
  app.set_version_flag("--version", DCURVES_VERSION);
  app.footer("Run 'dcurves <command> --help' for the options of a command.");
  int status = 0;
  dcurves::cli::add_info(app, status);
  dcurves::cli::add_validate(app, status);
  dcurves::cli::add_convert(app, status);
  dcurves::cli::add_keyframe(app, status);
#ifdef DCURVES_HAVE_raster
  dcurves::cli::add_render(app, status);
  dcurves::cli::add_animate(app, status);
#endif
#ifdef DCURVES_CLI_VECTORIZE
  dcurves::cli::add_vectorize(app, status);
  dcurves::cli::add_sample_colors(app, status);
#endif
#ifdef DCURVES_HAVE_convert
  dcurves::cli::add_abstract(app, status);
#endif
  // A kill by SIGINT, SIGTERM or SIGHUP removes the temporary files of
  // unfinished writes (format/io.h).
  dcurves::install_temp_cleanup_handlers();
  // No exception ends the process with an abort: out of memory (the
  // estimate before a job is a model) and library exceptions are reported
  // with exit status 1; the outputs are untouched (written by rename only).
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "dcurves: error: %s\n", dcurves::out_of_memory_message().c_str());
    return 1;
  } catch (const std::exception& e) {
    // OpenCV reports a failed allocation as cv::Exception "Insufficient memory" / "Failed to allocate".
    const char* what = e.what();
    if (std::strstr(what, "nsufficient memory") || std::strstr(what, "ailed to allocate") ||
        std::strstr(what, "bad_alloc") || std::strstr(what, "out of memory"))
      std::fprintf(stderr, "dcurves: error: %s\n", dcurves::out_of_memory_message().c_str());
    else
      std::fprintf(stderr, "dcurves: internal error: %s\n", what);
    return 1;
  }
  return status;
}
