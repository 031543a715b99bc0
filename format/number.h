// SPDX-License-Identifier: GPL-3.0-or-later
// Locale-independent number parsing and formatting shared by every reader and
// writer (private header).
#pragma once

#include <dcurves/export.h>

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace dcurves::detail {

// SVG / CSS number at s[pos]: [+-]? (digits ('.' digits?)? | '.' digits)
// ([eE] [+-]? digits)?. On success stores it, advances pos and returns true;
// on failure pos is unchanged. Rejects results that overflow to infinity.
DCURVES_TEST_API bool parse_number(std::string_view s, std::size_t& pos, double& out);
// The whole of s (XML whitespace around it allowed) as one number.
DCURVES_TEST_API std::optional<double> parse_number_full(std::string_view s);

inline bool is_xml_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
DCURVES_TEST_API void skip_space(std::string_view s, std::size_t& pos);
// Whitespace, at most one comma, whitespace (the SVG "comma-wsp").
DCURVES_TEST_API void skip_comma_space(std::string_view s, std::size_t& pos);

// Writers' numbers. precision >= 0: fixed-point text with at most
// `precision` digits after the point, trailing zeros and a trailing point
// removed, "-0" written as "0". precision < 0 (kExact): the shortest text
// that parse_number() reads back as exactly v (append_shortest).
// Deterministic.
inline constexpr int kExact = -1;
DCURVES_TEST_API std::string format_number(double v, int precision);
DCURVES_TEST_API void append_number(std::string& out, double v, int precision);
// The shortest round-trip text of v (std::to_chars): positional for
// 1e-6 <= |v| < 2^53 ("0.00004", "26.666666666666668", "65536"), else with
// an exponent ("5e-324", "1e+16"); zero (either sign) is "0". Ordinary
// decimal input reads and writes back as the same text.
DCURVES_TEST_API void append_shortest(std::string& out, double v);
DCURVES_TEST_API std::string format_shortest(double v);

}  // namespace dcurves::detail
