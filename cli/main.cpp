// SPDX-License-Identifier: GPL-3.0-or-later
// dcurves: the command-line front end. One subcommand per job; each has --help.
// The commands built on OpenCV run in the vision plugin (vision_commands.h),
// so every other command starts without loading OpenCV or OpenImageIO.
#include "commands.h"
#include "vision_commands.h"

#include <dcurves/core/plugin.h>

#include <cstdio>
#include <cstring>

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

}  // namespace

int main(int argc, char** argv) {
  dcurves::cli::use_huge_page_heap();
  return dcurves::cli::run_guarded([&]() -> int {
    if (argc > 1)
      for (const auto& c : dcurves::cli::kVisionCommands)
        if (std::strcmp(argv[1], c.name) == 0) return run_vision(argc, argv);
    CLI::App app{
        "dcurves " DCURVES_VERSION " - diffusion curves: vector images whose curves carry a colour\n"
        "on each side and a blur, rendered by solving a Poisson equation between the curves.\n"
        "Files: our SVG extension (.svg, or .svgz gzipped; spec/format.md) and the 2008 prototype XML\n"
        "(.xml).",
        "dcurves"};
    app.require_subcommand(1);
    app.set_version_flag("--version", DCURVES_VERSION);
    app.footer("Run 'dcurves <command> --help' for the options of a command.");
    int status = 0;
    dcurves::cli::add_info(app, status);
    dcurves::cli::add_validate(app, status);
    dcurves::cli::add_convert(app, status);
    dcurves::cli::add_keyframe(app, status);
    dcurves::cli::add_render(app, status);
    dcurves::cli::add_animate(app, status);
    // Listed here, run by the plugin (main() hands them over before parsing).
    for (const auto& c : dcurves::cli::kVisionCommands) app.add_subcommand(c.name, c.help);
    return dcurves::cli::parse_and_run(app, argc, argv, status);
  });
}
