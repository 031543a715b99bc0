// SPDX-License-Identifier: GPL-3.0-or-later
// dcurves: the command-line front end. One subcommand per job; each has --help.
// The commands built on OpenCV run in the vision plugin (vision_commands.h),
// so every other command starts without loading OpenCV or OpenImageIO.
#include "app.h"
#include "commands.h"
#include "examples.h"
#include "vision_commands.h"

#include <dcurves/core/plugin.h>
#include <dcurves/format/animation.h>
#include <dcurves/format/io.h>
#include <dcurves/format/svg.h>
#include <dcurves/image/image_io.h>

#include <cstdio>
#include <algorithm>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#ifndef DCURVES_VERSION
#define DCURVES_VERSION "unknown"
#endif

namespace {

const dcurves::PluginInfo kVision{"vision", "the dcurves vision plugin (built with OpenCV)"};

// `dcurves COMMAND ...` for a vision command: the plugin parses and runs it.
int run_vision(int argc, char** argv) {
  auto h = dcurves::load_plugin(kVision);
  if (!h) return dcurves::cli::report(argv[1], h.error());
  auto f = dcurves::plugin_symbol(*h, "dcurves_vision_main", kVision);
  if (!f) return dcurves::cli::report(argv[1], f.error());
  return reinterpret_cast<DcurvesVisionMainFn>(*f)(argc, argv);
}


// -V / --version: dcurves, the format versions, the built-in libraries and
// where each plugin is (none is loaded, so it stays as light as the rest).
std::string version_text() {
  std::string v = std::string("dcurves ") + DCURVES_VERSION + "\n";
  v += std::string("format: dcurves SVG ") + dcurves::kFormatVersion + " (animations " + dcurves::kAnimationFormatVersion +
       ", with dcv:witness " + dcurves::kWitnessFormatVersion + "; .svg, .svgz), read and written; the 2008 prototype XML (.xml)\n";
  // Each library once (zlib serves both modules).
  std::vector<std::string> seen;
  std::string libs;
  const std::string all = dcurves::format_library_versions() + ", " + dcurves::image_library_versions();
  for (std::size_t a = 0; a <= all.size();) {
    const std::size_t b = std::min(all.find(", ", a), all.size());
    const std::string lib = all.substr(a, b - a);
    if (std::find(seen.begin(), seen.end(), lib) == seen.end()) {
      seen.push_back(lib);
      libs += (libs.empty() ? "" : ", ") + lib;
    }
    a = b + 2;
  }
  v += "built in: " + libs + "\n";
  v += "plugins (loaded on first use):\n";
  const std::pair<const char*, const char*> plugins[] = {
      {"oiio", "TIFF, EXR, WebP, ... through OpenImageIO"},
      {"videoio", ".mp4 and .avi through OpenCV"},
      {"vision", "vectorize, abstract, sample-colors, simplify-video, watercolor, stylize-3d, intrinsic, relight"}};
  for (const auto& [name, what] : plugins) {
    const std::string f = dcurves::find_plugin(name);
    v += std::string("  ") + name + ": " + what + ": " + (f.empty() ? "not installed" : f) + "\n";
  }
  v.pop_back();  // CLI11 ends the line
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  dcurves::cli::use_huge_page_heap();
  return dcurves::cli::run_guarded([&]() -> int {
    if (argc > 1)
      for (const auto& c : dcurves::cli::kVisionCommands)
        if (std::strcmp(argv[1], c.name) == 0) return run_vision(argc, argv);
    CLI::App app{dcurves::cli::kDescription, "dcurves"};
    app.require_subcommand(1);
    app.set_version_flag("-V,--version", [] { return version_text(); }, dcurves::cli::kVersionHelp);
    app.footer("Run 'dcurves <command> --help' for the options of a command.");
    int status = 0;
    dcurves::cli::add_core_commands(app, status);
    // Listed here, run by the plugin (main() hands them over before parsing).
    for (const auto& c : dcurves::cli::kVisionCommands) app.add_subcommand(c.name, c.help);
    dcurves::cli::add_examples(app);
    return dcurves::cli::parse_and_run(app, argc, argv, status);
  });
}
