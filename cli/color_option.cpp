// SPDX-License-Identifier: GPL-3.0-or-later
// --background: a colour in SVG/CSS syntax (color_option.h).
#include "color_option.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <string_view>

namespace dcurves::cli {

namespace {

struct Named {
  const char* name;
  unsigned rgb;
};

// SVG 1.1 §4.4 "Recognized color keyword names" (the CSS Color 3 extended
// keywords), sorted by name for the binary search.
constexpr Named kNamed[] = {
    {"aliceblue", 0xf0f8ff},       {"antiquewhite", 0xfaebd7},      {"aqua", 0x00ffff},
    {"aquamarine", 0x7fffd4},      {"azure", 0xf0ffff},             {"beige", 0xf5f5dc},
    {"bisque", 0xffe4c4},          {"black", 0x000000},             {"blanchedalmond", 0xffebcd},
    {"blue", 0x0000ff},            {"blueviolet", 0x8a2be2},        {"brown", 0xa52a2a},
    {"burlywood", 0xdeb887},       {"cadetblue", 0x5f9ea0},         {"chartreuse", 0x7fff00},
    {"chocolate", 0xd2691e},       {"coral", 0xff7f50},             {"cornflowerblue", 0x6495ed},
    {"cornsilk", 0xfff8dc},        {"crimson", 0xdc143c},           {"cyan", 0x00ffff},
    {"darkblue", 0x00008b},        {"darkcyan", 0x008b8b},          {"darkgoldenrod", 0xb8860b},
    {"darkgray", 0xa9a9a9},        {"darkgreen", 0x006400},         {"darkgrey", 0xa9a9a9},
    {"darkkhaki", 0xbdb76b},       {"darkmagenta", 0x8b008b},       {"darkolivegreen", 0x556b2f},
    {"darkorange", 0xff8c00},      {"darkorchid", 0x9932cc},        {"darkred", 0x8b0000},
    {"darksalmon", 0xe9967a},      {"darkseagreen", 0x8fbc8f},      {"darkslateblue", 0x483d8b},
    {"darkslategray", 0x2f4f4f},   {"darkslategrey", 0x2f4f4f},     {"darkturquoise", 0x00ced1},
    {"darkviolet", 0x9400d3},      {"deeppink", 0xff1493},          {"deepskyblue", 0x00bfff},
    {"dimgray", 0x696969},         {"dimgrey", 0x696969},           {"dodgerblue", 0x1e90ff},
    {"firebrick", 0xb22222},       {"floralwhite", 0xfffaf0},       {"forestgreen", 0x228b22},
    {"fuchsia", 0xff00ff},         {"gainsboro", 0xdcdcdc},         {"ghostwhite", 0xf8f8ff},
    {"gold", 0xffd700},            {"goldenrod", 0xdaa520},         {"gray", 0x808080},
    {"green", 0x008000},           {"greenyellow", 0xadff2f},       {"grey", 0x808080},
    {"honeydew", 0xf0fff0},        {"hotpink", 0xff69b4},           {"indianred", 0xcd5c5c},
    {"indigo", 0x4b0082},          {"ivory", 0xfffff0},             {"khaki", 0xf0e68c},
    {"lavender", 0xe6e6fa},        {"lavenderblush", 0xfff0f5},     {"lawngreen", 0x7cfc00},
    {"lemonchiffon", 0xfffacd},    {"lightblue", 0xadd8e6},         {"lightcoral", 0xf08080},
    {"lightcyan", 0xe0ffff},       {"lightgoldenrodyellow", 0xfafad2}, {"lightgray", 0xd3d3d3},
    {"lightgreen", 0x90ee90},      {"lightgrey", 0xd3d3d3},         {"lightpink", 0xffb6c1},
    {"lightsalmon", 0xffa07a},     {"lightseagreen", 0x20b2aa},     {"lightskyblue", 0x87cefa},
    {"lightslategray", 0x778899},  {"lightslategrey", 0x778899},    {"lightsteelblue", 0xb0c4de},
    {"lightyellow", 0xffffe0},     {"lime", 0x00ff00},              {"limegreen", 0x32cd32},
    {"linen", 0xfaf0e6},           {"magenta", 0xff00ff},           {"maroon", 0x800000},
    {"mediumaquamarine", 0x66cdaa}, {"mediumblue", 0x0000cd},       {"mediumorchid", 0xba55d3},
    {"mediumpurple", 0x9370db},    {"mediumseagreen", 0x3cb371},    {"mediumslateblue", 0x7b68ee},
    {"mediumspringgreen", 0x00fa9a}, {"mediumturquoise", 0x48d1cc}, {"mediumvioletred", 0xc71585},
    {"midnightblue", 0x191970},    {"mintcream", 0xf5fffa},         {"mistyrose", 0xffe4e1},
    {"moccasin", 0xffe4b5},        {"navajowhite", 0xffdead},       {"navy", 0x000080},
    {"oldlace", 0xfdf5e6},         {"olive", 0x808000},             {"olivedrab", 0x6b8e23},
    {"orange", 0xffa500},          {"orangered", 0xff4500},         {"orchid", 0xda70d6},
    {"palegoldenrod", 0xeee8aa},   {"palegreen", 0x98fb98},         {"paleturquoise", 0xafeeee},
    {"palevioletred", 0xdb7093},   {"papayawhip", 0xffefd5},        {"peachpuff", 0xffdab9},
    {"peru", 0xcd853f},            {"pink", 0xffc0cb},              {"plum", 0xdda0dd},
    {"powderblue", 0xb0e0e6},      {"purple", 0x800080},            {"red", 0xff0000},
    {"rosybrown", 0xbc8f8f},       {"royalblue", 0x4169e1},         {"saddlebrown", 0x8b4513},
    {"salmon", 0xfa8072},          {"sandybrown", 0xf4a460},        {"seagreen", 0x2e8b57},
    {"seashell", 0xfff5ee},        {"sienna", 0xa0522d},            {"silver", 0xc0c0c0},
    {"skyblue", 0x87ceeb},         {"slateblue", 0x6a5acd},         {"slategray", 0x708090},
    {"slategrey", 0x708090},       {"snow", 0xfffafa},              {"springgreen", 0x00ff7f},
    {"steelblue", 0x4682b4},       {"tan", 0xd2b48c},               {"teal", 0x008080},
    {"thistle", 0xd8bfd8},         {"tomato", 0xff6347},            {"turquoise", 0x40e0d0},
    {"violet", 0xee82ee},          {"wheat", 0xf5deb3},             {"white", 0xffffff},
    {"whitesmoke", 0xf5f5f5},      {"yellow", 0xffff00},            {"yellowgreen", 0x9acd32},
};

Rgb from_hex(unsigned v) {
  return Rgb((v >> 16 & 255) / 255.0, (v >> 8 & 255) / 255.0, (v & 255) / 255.0);
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  c = char(std::tolower(static_cast<unsigned char>(c)));
  return c >= 'a' && c <= 'f' ? c - 'a' + 10 : -1;
}

}  // namespace

const std::vector<std::string>& named_colors() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const Named& c : kNamed) n.emplace_back(c.name);
    return n;
  }();
  return names;
}

Result<Rgb> parse_background(const std::string& text) {
  std::string s;
  for (char c : text)
    if (!std::isspace(static_cast<unsigned char>(c))) s += char(std::tolower(static_cast<unsigned char>(c)));
  auto bad = [&](const std::string& why) {
    return make_error(ErrorCode::Argument, "--background '" + text + "': " + why);
  };
  if (s == "none" || s == "transparent")
    return bad("the images are opaque (every pixel gets a colour), so the background must be an opaque colour");
  if (!s.empty() && s[0] == '#') {
    // #rgb, #rgba, #rrggbb, #rrggbbaa (alpha, if any, must be opaque).
    const std::size_t n = s.size() - 1;
    if (n != 3 && n != 4 && n != 6 && n != 8) return bad("expected #rgb, #rrggbb (or with an opaque alpha)");
    std::vector<int> d;
    for (std::size_t i = 1; i < s.size(); ++i) {
      const int h = hex_digit(s[i]);
      if (h < 0) return bad("'" + std::string(1, s[i]) + "' is not a hexadecimal digit");
      d.push_back(h);
    }
    const bool shortform = n <= 4;
    auto comp = [&](int k) { return shortform ? d[k] * 17 : d[2 * k] * 16 + d[2 * k + 1]; };
    if ((n == 4 || n == 8) && comp(3) != 255) return bad("the colour must be opaque (alpha ff)");
    return Rgb(comp(0) / 255.0, comp(1) / 255.0, comp(2) / 255.0);
  }
  if (s.starts_with("rgb(") || s.starts_with("rgba(")) {
    // rgb(R,G,B) with integers 0–255 or percentages; rgba(..., 1).
    const std::size_t open = s.find('('), close = s.rfind(')');
    if (close != s.size() - 1) return bad("expected rgb(R, G, B)");
    std::vector<std::string> parts;
    std::string cur;
    for (std::size_t i = open + 1; i < close; ++i) {
      if (s[i] == ',') parts.push_back(cur), cur.clear();
      else cur += s[i];
    }
    parts.push_back(cur);
    if (parts.size() != 3 && parts.size() != 4) return bad("expected three components");
    double v[4] = {0, 0, 0, 1};
    for (std::size_t k = 0; k < parts.size(); ++k) {
      const std::string& p = parts[k];
      char* end = nullptr;
      const double x = std::strtod(p.c_str(), &end);
      if (p.empty() || !std::isfinite(x)) return bad("'" + p + "' is not a number");
      const bool pct = std::string_view(end) == "%";
      if (!pct && *end) return bad("'" + p + "' is not a number or a percentage");
      v[k] = k == 3 ? (pct ? x / 100 : x) : (pct ? x / 100 : x / 255);
      if (v[k] < 0 || v[k] > 1) return bad("'" + p + "' is out of range");
    }
    if (v[3] != 1) return bad("the colour must be opaque (alpha 1)");
    return Rgb(v[0], v[1], v[2]);
  }
  const auto it = std::lower_bound(std::begin(kNamed), std::end(kNamed), s,
                                   [](const Named& a, const std::string& b) { return a.name < b; });
  if (it != std::end(kNamed) && it->name == s) return from_hex(it->rgb);
  std::string hint = did_you_mean(s, named_colors());
  return bad("not a colour (a name such as white, #rrggbb or rgb(R, G, B))" +
             (hint.empty() ? std::string() : "; did you mean '" + hint + "'?"));
}

Status apply_background(const std::string& text, ImageReadOptions& options) {
  if (text.empty()) return Ok{};
  auto bg = parse_background(text);
  if (!bg) return bg.error();
  for (int c = 0; c < 3; ++c) options.background[c] = float((*bg)[c]);
  return Ok{};
}

void add_background_option(CLI::App* sub, std::string& background, const std::string& what) {
  sub->add_option("-b,--background", background,
                  what + ": an SVG colour (white, #rrggbb, #rgb, rgb(R, G, B))");
}

}  // namespace dcurves::cli
