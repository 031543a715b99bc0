// SPDX-License-Identifier: GPL-3.0-or-later
// Values of SVG attributes shared by the readers (private header): lengths,
// the viewBox, and the declarations of a style attribute.
#pragma once

#include <dcurves/export.h>

#include <dcurves/core/result.h>

#include <string>
#include <string_view>
#include <vector>

namespace dcurves::detail {

// s without XML whitespace at either end.
DCURVES_TEST_API std::string trim(std::string_view s);
DCURVES_TEST_API std::string_view trim_view(std::string_view s);

// An SVG <length>: a number with px (default), in, cm, mm, pt or pc, at 96
// px per inch, in px. Errors: Parse (no number, an unknown unit),
// Unsupported (%, em, ex: relative units).
DCURVES_TEST_API Result<double> parse_length(std::string_view s);

// The viewBox attribute: four numbers separated by comma-wsp. Errors: Parse
// "expected 4 numbers (min-x min-y width height)" or "unexpected text after
// 4 numbers"; Invalid "width and height must be > 0".
struct ViewBox {
  double x = 0, y = 0, width = 0, height = 0;
};
DCURVES_TEST_API Result<ViewBox> parse_view_box(std::string_view s);

// One declaration of a style attribute ("name: value"): the name in lower
// case, the value trimmed and without "!important".
struct StyleDeclaration {
  std::string name;
  std::string value;
};
// The declarations of a style attribute (CSS syntax: ';'-separated, comments
// skipped, ';' inside quotes or parentheses kept). Malformed declarations
// (no ':' or an empty name) are dropped, as CSS does.
DCURVES_TEST_API std::vector<StyleDeclaration> parse_style(std::string_view s);

}  // namespace dcurves::detail
