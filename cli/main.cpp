// SPDX-License-Identifier: GPL-3.0-or-later
// dcurves: the command-line front end. One subcommand per job; each has --help.
#include "commands.h"

#include <cstdio>
#include <unistd.h>

#ifndef DCURVES_VERSION
#define DCURVES_VERSION "unknown"
#endif

namespace dcurves::cli {

int report(const char* command, const Error& e) {
  std::fprintf(stderr, "dcurves %s: %s\n", command, e.to_string().c_str());
  return 1;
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
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  return status;
}
