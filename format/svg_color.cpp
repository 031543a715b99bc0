// SPDX-License-Identifier: GPL-3.0-or-later
#include "svg_color.h"

#include "number.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <string>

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

namespace {

struct NamedColor {
  const char* name;
  unsigned rgb;  // 0xRRGGBB
};

// CSS Color 4 §6.1, sorted by name.
constexpr NamedColor kNamedColors[] = {
    {"aliceblue", 0xf0f8ff}, {"antiquewhite", 0xfaebd7}, {"aqua", 0x00ffff}, {"aquamarine", 0x7fffd4},
    {"azure", 0xf0ffff}, {"beige", 0xf5f5dc}, {"bisque", 0xffe4c4}, {"black", 0x000000},
    {"blanchedalmond", 0xffebcd}, {"blue", 0x0000ff}, {"blueviolet", 0x8a2be2}, {"brown", 0xa52a2a},
    {"burlywood", 0xdeb887}, {"cadetblue", 0x5f9ea0}, {"chartreuse", 0x7fff00}, {"chocolate", 0xd2691e},
    {"coral", 0xff7f50}, {"cornflowerblue", 0x6495ed}, {"cornsilk", 0xfff8dc}, {"crimson", 0xdc143c},
    {"cyan", 0x00ffff}, {"darkblue", 0x00008b}, {"darkcyan", 0x008b8b}, {"darkgoldenrod", 0xb8860b},
    {"darkgray", 0xa9a9a9}, {"darkgreen", 0x006400}, {"darkgrey", 0xa9a9a9}, {"darkkhaki", 0xbdb76b},
    {"darkmagenta", 0x8b008b}, {"darkolivegreen", 0x556b2f}, {"darkorange", 0xff8c00},
    {"darkorchid", 0x9932cc}, {"darkred", 0x8b0000}, {"darksalmon", 0xe9967a}, {"darkseagreen", 0x8fbc8f},
    {"darkslateblue", 0x483d8b}, {"darkslategray", 0x2f4f4f}, {"darkslategrey", 0x2f4f4f},
    {"darkturquoise", 0x00ced1}, {"darkviolet", 0x9400d3}, {"deeppink", 0xff1493}, {"deepskyblue", 0x00bfff},
    {"dimgray", 0x696969}, {"dimgrey", 0x696969}, {"dodgerblue", 0x1e90ff}, {"firebrick", 0xb22222},
    {"floralwhite", 0xfffaf0}, {"forestgreen", 0x228b22}, {"fuchsia", 0xff00ff}, {"gainsboro", 0xdcdcdc},
    {"ghostwhite", 0xf8f8ff}, {"gold", 0xffd700}, {"goldenrod", 0xdaa520}, {"gray", 0x808080},
    {"green", 0x008000}, {"greenyellow", 0xadff2f}, {"grey", 0x808080}, {"honeydew", 0xf0fff0},
    {"hotpink", 0xff69b4}, {"indianred", 0xcd5c5c}, {"indigo", 0x4b0082}, {"ivory", 0xfffff0},
    {"khaki", 0xf0e68c}, {"lavender", 0xe6e6fa}, {"lavenderblush", 0xfff0f5}, {"lawngreen", 0x7cfc00},
    {"lemonchiffon", 0xfffacd}, {"lightblue", 0xadd8e6}, {"lightcoral", 0xf08080}, {"lightcyan", 0xe0ffff},
    {"lightgoldenrodyellow", 0xfafad2}, {"lightgray", 0xd3d3d3}, {"lightgreen", 0x90ee90},
    {"lightgrey", 0xd3d3d3}, {"lightpink", 0xffb6c1}, {"lightsalmon", 0xffa07a}, {"lightseagreen", 0x20b2aa},
    {"lightskyblue", 0x87cefa}, {"lightslategray", 0x778899}, {"lightslategrey", 0x778899},
    {"lightsteelblue", 0xb0c4de}, {"lightyellow", 0xffffe0}, {"lime", 0x00ff00}, {"limegreen", 0x32cd32},
    {"linen", 0xfaf0e6}, {"magenta", 0xff00ff}, {"maroon", 0x800000}, {"mediumaquamarine", 0x66cdaa},
    {"mediumblue", 0x0000cd}, {"mediumorchid", 0xba55d3}, {"mediumpurple", 0x9370db},
    {"mediumseagreen", 0x3cb371}, {"mediumslateblue", 0x7b68ee}, {"mediumspringgreen", 0x00fa9a},
    {"mediumturquoise", 0x48d1cc}, {"mediumvioletred", 0xc71585}, {"midnightblue", 0x191970},
    {"mintcream", 0xf5fffa}, {"mistyrose", 0xffe4e1}, {"moccasin", 0xffe4b5}, {"navajowhite", 0xffdead},
    {"navy", 0x000080}, {"oldlace", 0xfdf5e6}, {"olive", 0x808000}, {"olivedrab", 0x6b8e23},
    {"orange", 0xffa500}, {"orangered", 0xff4500}, {"orchid", 0xda70d6}, {"palegoldenrod", 0xeee8aa},
    {"palegreen", 0x98fb98}, {"paleturquoise", 0xafeeee}, {"palevioletred", 0xdb7093},
    {"papayawhip", 0xffefd5}, {"peachpuff", 0xffdab9}, {"peru", 0xcd853f}, {"pink", 0xffc0cb},
    {"plum", 0xdda0dd}, {"powderblue", 0xb0e0e6}, {"purple", 0x800080}, {"rebeccapurple", 0x663399},
    {"red", 0xff0000}, {"rosybrown", 0xbc8f8f}, {"royalblue", 0x4169e1}, {"saddlebrown", 0x8b4513},
    {"salmon", 0xfa8072}, {"sandybrown", 0xf4a460}, {"seagreen", 0x2e8b57}, {"seashell", 0xfff5ee},
    {"sienna", 0xa0522d}, {"silver", 0xc0c0c0}, {"skyblue", 0x87ceeb}, {"slateblue", 0x6a5acd},
    {"slategray", 0x708090}, {"slategrey", 0x708090}, {"snow", 0xfffafa}, {"springgreen", 0x00ff7f},
    {"steelblue", 0x4682b4}, {"tan", 0xd2b48c}, {"teal", 0x008080}, {"thistle", 0xd8bfd8},
    {"tomato", 0xff6347}, {"turquoise", 0x40e0d0}, {"violet", 0xee82ee}, {"wheat", 0xf5deb3},
    {"white", 0xffffff}, {"whitesmoke", 0xf5f5f5}, {"yellow", 0xffff00}, {"yellowgreen", 0x9acd32},
};

}  // namespace

std::optional<Rgb> named_color(std::string_view name) {
  if (name.empty() || name.size() > 24) return std::nullopt;
  std::string lower(name);
  for (char& c : lower)
    if (c >= 'A' && c <= 'Z') c = char(c - 'A' + 'a');
  auto it = std::lower_bound(std::begin(kNamedColors), std::end(kNamedColors), lower,
                             [](const NamedColor& n, const std::string& s) { return s.compare(n.name) > 0; });
  if (it == std::end(kNamedColors) || lower != it->name) return std::nullopt;
  return Rgb{((it->rgb >> 16) & 255) / 255.0, ((it->rgb >> 8) & 255) / 255.0, (it->rgb & 255) / 255.0};
}

}  // namespace dcurves::detail
