// SPDX-License-Identifier: GPL-3.0-or-later
#include "svg_color.h"

#include "number.h"

#include <algorithm>
#include <cmath>

namespace dcurves::detail {

namespace {

Error syntax(const std::string& what, std::size_t pos) {
  return make_error(ErrorCode::Parse, what + " at character " + std::to_string(pos));
}

Error invalid(const std::string& what) { return make_error(ErrorCode::Invalid, what); }

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool is_ident_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-';
}

bool expect_char(std::string_view s, std::size_t& pos, char c) {
  if (pos < s.size() && s[pos] == c) {
    ++pos;
    return true;
  }
  return false;
}

// At least one whitespace character.
bool require_space(std::string_view s, std::size_t& pos) {
  if (pos >= s.size() || !is_xml_space(s[pos])) return false;
  skip_space(s, pos);
  return true;
}

Result<Rgb> parse_hex(std::string_view s, std::size_t& pos) {
  std::size_t start = pos;
  std::size_t i = pos + 1;
  while (i < s.size() && hex_digit(s[i]) >= 0) ++i;
  std::size_t n = i - start - 1;
  if ((n != 3 && n != 6) || (i < s.size() && is_ident_char(s[i])))
    return syntax("expected 3 or 6 hexadecimal digits after '#'", start + 1);
  Rgb c;
  for (int k = 0; k < 3; ++k) {
    int v = n == 3 ? hex_digit(s[start + 1 + k]) * 17
                   : hex_digit(s[start + 1 + 2 * k]) * 16 + hex_digit(s[start + 2 + 2 * k]);
    c[k] = v / 255.0;
  }
  pos = i;
  return c;
}

Result<Rgb> parse_color_function(std::string_view s, std::size_t& pos) {
  std::size_t i = pos + 6;  // "color("
  skip_space(s, i);
  if (s.substr(i, 4) != "srgb" || (i + 4 < s.size() && is_ident_char(s[i + 4])))
    return syntax("expected 'srgb' (the only colour space of color())", i);
  i += 4;
  Rgb c;
  for (int k = 0; k < 3; ++k) {
    if (!require_space(s, i)) return syntax("expected whitespace", i);
    std::size_t at = i;
    if (!parse_number(s, i, c[k])) return syntax("expected a number", i);
    if (c[k] < 0 || c[k] > 1)
      return invalid("color(srgb) component " + std::string(s.substr(at, i - at)) +
                     " is outside [0,1]");
  }
  skip_space(s, i);
  if (!expect_char(s, i, ')')) return syntax("expected ')'", i);
  pos = i;
  return c;
}

Result<Rgb> parse_rgb_function(std::string_view s, std::size_t& pos) {
  std::size_t i = pos + 4;  // "rgb("
  Rgb c;
  for (int k = 0; k < 3; ++k) {
    skip_space(s, i);
    if (k > 0) {
      if (!expect_char(s, i, ',')) return syntax("expected ','", i);
      skip_space(s, i);
    }
    std::size_t at = i;
    double v;
    if (!parse_number(s, i, v)) return syntax("expected a number", i);
    std::string text(s.substr(at, i - at));
    if (expect_char(s, i, '%')) {
      if (v < 0 || v > 100) return invalid("rgb() component " + text + "% is outside [0%,100%]");
      c[k] = v / 100.0;
    } else {
      if (v != std::floor(v)) return invalid("rgb() component " + text + " is not an integer");
      if (v < 0 || v > 255) return invalid("rgb() component " + text + " is outside [0,255]");
      c[k] = v / 255.0;
    }
  }
  skip_space(s, i);
  if (!expect_char(s, i, ')')) return syntax("expected ')'", i);
  pos = i;
  return c;
}

// The shared stops grammar; parse_value reads the value after "number wsp+".
template <class Stop, class ParseValue>
Result<std::vector<Stop>> parse_stops(std::string_view s, std::size_t max_stops,
                                      ParseValue parse_value) {
  std::vector<Stop> stops;
  std::string prev_text;  // the previous stop's position as written
  std::size_t pos = 0;
  skip_space(s, pos);
  while (true) {
    if (stops.size() == max_stops)
      return make_error(ErrorCode::Limit,
                        "more than " + std::to_string(max_stops) + " stops (the limit)");
    Stop st;
    std::size_t at = pos;
    if (!parse_number(s, pos, st.pos)) return syntax("expected a stop position (a number)", pos);
    std::string text(s.substr(at, pos - at));
    if (st.pos < 0 || st.pos > 1)
      return invalid("stop position " + text + " is outside [0,1]");
    if (!stops.empty() && st.pos < stops.back().pos)
      return invalid("stops not sorted: position " + text + " after " + prev_text);
    prev_text = text;
    if (!require_space(s, pos)) return syntax("expected whitespace after the stop position", pos);
    if (auto r = parse_value(s, pos, st); !r) return r.error();
    stops.push_back(st);
    skip_space(s, pos);
    if (pos == s.size()) break;
    if (!expect_char(s, pos, ';')) return syntax("expected ';'", pos);
    skip_space(s, pos);
    if (pos == s.size()) break;  // trailing ';'
  }
  return stops;
}

}  // namespace

Result<Rgb> parse_color(std::string_view s, std::size_t& pos) {
  if (pos < s.size() && s[pos] == '#') return parse_hex(s, pos);
  if (s.substr(pos, 6) == "color(") return parse_color_function(s, pos);
  if (s.substr(pos, 4) == "rgb(") return parse_rgb_function(s, pos);
  return syntax("expected a colour (#rgb, #rrggbb, color(srgb r g b) or rgb(r, g, b))", pos);
}

Result<std::vector<ColorStop>> parse_color_stops(std::string_view s, std::size_t max_stops) {
  return parse_stops<ColorStop>(s, max_stops,
                                [](std::string_view t, std::size_t& pos, ColorStop& st) -> Status {
                                  auto c = parse_color(t, pos);
                                  if (!c) return c.error();
                                  st.color = *c;
                                  return Ok{};
                                });
}

Result<std::vector<BlurStop>> parse_blur_stops(std::string_view s, std::size_t max_stops) {
  return parse_stops<BlurStop>(s, max_stops,
                               [](std::string_view t, std::size_t& pos, BlurStop& st) -> Status {
                                 std::size_t at = pos;
                                 if (!parse_number(t, pos, st.sigma))
                                   return syntax("expected a blur sigma (a number)", pos);
                                 if (st.sigma < 0)
                                   return invalid("blur sigma " +
                                                  std::string(t.substr(at, pos - at)) +
                                                  " is negative");
                                 return Ok{};
                               });
}

namespace {

int to_byte(double v) {
  return static_cast<int>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0));
}

void append_hex(std::string& out, int v) {
  static constexpr char kDigits[] = "0123456789abcdef";
  out += kDigits[v >> 4];
  out += kDigits[v & 15];
}

}  // namespace

std::string hex_color(const Rgb& c) {
  std::string out = "#";
  for (int k = 0; k < 3; ++k) append_hex(out, to_byte(c[k]));
  return out;
}

void append_color(std::string& out, const Rgb& c, int precision) {
  bool hex = true;
  for (int k = 0; k < 3 && hex; ++k)
    hex = format_number(c[k], precision) == format_number(to_byte(c[k]) / 255.0, precision);
  if (hex) {
    out += hex_color(c);
    return;
  }
  out += "color(srgb";
  for (int k = 0; k < 3; ++k) {
    out += ' ';
    append_number(out, c[k], precision);
  }
  out += ')';
}

}  // namespace dcurves::detail
