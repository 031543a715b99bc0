// SPDX-License-Identifier: GPL-3.0-or-later
// Colours and the stop lists of dcv:left, dcv:right and dcv:blur (private
// header). Grammar (spec/format.md):
//   stops := wsp* stop (wsp* ';' wsp* stop)* (wsp* ';')? wsp*
//   stop  := number wsp+ value        (value: colour, or sigma for blur)
//   color := '#' hex{3} | '#' hex{6}
//          | 'color(' wsp* 'srgb' wsp+ number wsp+ number wsp+ number wsp* ')'
//          | 'rgb(' wsp* c wsp* ',' wsp* c wsp* ',' wsp* c wsp* ')'
// where color(srgb) components are in [0,1] and each rgb() component c is an
// integer 0..255 or a percentage 0%..100%.
// Errors carry no location: syntax errors are Parse ("... at character N",
// N the 0-based offset in the attribute value); values out of range or out of
// order are Invalid; more than max_stops stops is Limit.
#pragma once

#include <dcurves/export.h>

#include <dcurves/format/document.h>
#include <dcurves/core/result.h>

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dcurves::detail {

// One colour at s[pos]; advances pos past it on success.
DCURVES_TEST_API Result<Rgb> parse_color(std::string_view s, std::size_t& pos);

DCURVES_TEST_API Result<std::vector<ColorStop>> parse_color_stops(std::string_view s, std::size_t max_stops);
// Blur stops: position and sigma >= 0 (user units; the reader scales them).
DCURVES_TEST_API Result<std::vector<BlurStop>> parse_blur_stops(std::string_view s, std::size_t max_stops);

// "#rrggbb" when every component written with `precision` digits reads the
// same as some k/255 written that way (so the choice is stable under
// write/read), else "color(srgb r g b)" with `precision` digits.
DCURVES_TEST_API void append_color(std::string& out, const Rgb& c, int precision);
// "#rrggbb", each component rounded to the nearest k/255 (clamped to [0,1]).
DCURVES_TEST_API std::string hex_color(const Rgb& c);

// A CSS named colour (CSS Color 4 §6.1: the 148 keywords, ASCII case-
// insensitive), e.g. "red" -> (1, 0, 0); nullopt for any other text. Not part
// of the format's colour grammar above: the stroke files (spec/strokes.md)
// accept them, as any SVG viewer does.
DCURVES_TEST_API std::optional<Rgb> named_color(std::string_view name);

}  // namespace dcurves::detail
