// SPDX-License-Identifier: GPL-3.0-or-later
// Floating-point <charconv> for every standard library the project builds
// with. GCC's libstdc++ has std::to_chars / std::from_chars for double and
// float; the libc++ of Debian's emscripten (the browser build, web/) has
// neither. dcurves::to_chars / from_chars forward to std where it has them
// and otherwise to the portable versions below, built on snprintf/strtod
// (both correctly rounded in glibc and musl):
//  - to_chars(v): the shortest digits that read back as v, then fixed or
//    scientific notation, whichever is shorter (fixed on a tie), as C++17
//    [charconv.to.chars] specifies;
//  - to_chars(v, fixed | scientific): the same digits in that notation;
//  - to_chars(v, fixed, precision): printf's "%.*f";
//  - from_chars(general): the subject sequence of [charconv.from.chars]
//    (no leading '+' or space, no hex, inf or nan), result_out_of_range
//    when the value overflows or underflows to zero (the value is then left
//    as is; a subnormal result is a value).
// tests/test_charconv.cpp checks the portable versions against std.
#pragma once

#include <dcurves/export.h>

#include <charconv>
#include <system_error>

#if defined(_LIBCPP_VERSION) && _LIBCPP_VERSION < 200000
#define DCURVES_STD_FP_CHARCONV 0
#else
#define DCURVES_STD_FP_CHARCONV 1
#endif

namespace dcurves {

namespace portable {
DCURVES_API std::to_chars_result to_chars(char* first, char* last, double v);
DCURVES_API std::to_chars_result to_chars(char* first, char* last, float v);
DCURVES_API std::to_chars_result to_chars(char* first, char* last, double v, std::chars_format fmt);
DCURVES_API std::to_chars_result to_chars(char* first, char* last, double v, std::chars_format fmt,
                                          int precision);
DCURVES_API std::from_chars_result from_chars(const char* first, const char* last, double& v);
}  // namespace portable

#if DCURVES_STD_FP_CHARCONV
inline std::to_chars_result to_chars(char* first, char* last, double v) { return std::to_chars(first, last, v); }
inline std::to_chars_result to_chars(char* first, char* last, float v) { return std::to_chars(first, last, v); }
inline std::to_chars_result to_chars(char* first, char* last, double v, std::chars_format fmt) {
  return std::to_chars(first, last, v, fmt);
}
inline std::to_chars_result to_chars(char* first, char* last, double v, std::chars_format fmt, int precision) {
  return std::to_chars(first, last, v, fmt, precision);
}
inline std::from_chars_result from_chars(const char* first, const char* last, double& v) {
  return std::from_chars(first, last, v, std::chars_format::general);
}
#else
using portable::from_chars;
using portable::to_chars;
#endif

}  // namespace dcurves
