// SPDX-License-Identifier: GPL-3.0-or-later
// --background: an opaque colour in SVG/CSS syntax: one of the 147 SVG 1.1
// colour keywords (§4.4), #rgb, #rrggbb (#rgba, #rrggbbaa with alpha ff),
// rgb(R, G, B) with integers 0–255 or percentages (rgba(..., 1)).
// Case and spaces do not matter. Transparent values are refused: every
// image dcurves writes is opaque.
#pragma once

#include "commands.h"

#include <dcurves/format/document.h>
#include <dcurves/image/image_io.h>

#include <string>
#include <vector>

namespace dcurves::cli {

Result<Rgb> parse_background(const std::string& text);
// The keyword names, sorted.
const std::vector<std::string>& named_colors();
// --background of the photo commands: `text` (if not empty) as the colour
// under the input's transparent pixels (ImageReadOptions::background).
Status apply_background(const std::string& text, ImageReadOptions& options);
// -b/--background; `what` says what it colours.
void add_background_option(CLI::App* sub, std::string& background, const std::string& what);

}  // namespace dcurves::cli
