// SPDX-License-Identifier: GPL-3.0-or-later
// The top level of the command line, shared by the executable (main.cpp)
// and the manual generator (docgen.cpp): the description and the commands
// the executable defines itself (the vision plugin defines the others).
#pragma once

#include "commands.h"

#include <CLI/CLI.hpp>

namespace dcurves::cli {

inline constexpr const char* kDescription =
    "dcurves " DCURVES_VERSION " - diffusion curves: vector images whose curves carry a colour\n"
    "on each side and a blur, rendered by solving a Poisson equation between the curves.\n"
    "Files: our SVG extension (.svg, or .svgz gzipped; spec/format.md) and the 2008 prototype XML\n"
    "(.xml).";

inline constexpr const char* kVersionHelp =
    "Print the version, the format versions, the libraries and the plugins, and exit";

// info, validate, convert, keyframe, render, plan, animate, in --help's order.
inline void add_core_commands(CLI::App& app, int& status) {
  add_info(app, status);
  add_validate(app, status);
  add_convert(app, status);
  add_keyframe(app, status);
  add_render(app, status);
  add_plan(app, status);
  add_animate(app, status);
}

}  // namespace dcurves::cli
