// SPDX-License-Identifier: GPL-3.0-or-later
#include "svg_values.h"

#include "number.h"

#include <utility>

namespace dcurves::detail {

std::string_view trim_view(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && is_xml_space(s[b])) ++b;
  while (e > b && is_xml_space(s[e - 1])) --e;
  return s.substr(b, e - b);
}

std::string trim(std::string_view s) { return std::string(trim_view(s)); }

Result<double> parse_length(std::string_view s) {
  std::size_t pos = 0;
  skip_space(s, pos);
  double v;
  if (!parse_number(s, pos, v))
    return make_error(ErrorCode::Parse, "expected a length (a number with an optional unit)");
  std::string unit = trim(s.substr(pos));
  static const std::pair<const char*, double> kUnits[] = {
      {"", 1.0},           {"px", 1.0},         {"in", 96.0},      {"cm", 96.0 / 2.54},
      {"mm", 96.0 / 25.4}, {"pt", 96.0 / 72.0}, {"pc", 96.0 / 6.0}};
  for (const auto& [name, scale] : kUnits)
    if (unit == name) return v * scale;
  if (unit == "%" || unit == "em" || unit == "ex")
    return make_error(ErrorCode::Unsupported,
                      "unit '" + unit + "' is not supported (use px, in, cm, mm, pt or pc)");
  return make_error(ErrorCode::Parse, "unknown unit '" + unit + "'");
}

Result<ViewBox> parse_view_box(std::string_view s) {
  double vb[4] = {0, 0, 0, 0};
  std::size_t pos = 0;
  skip_space(s, pos);
  for (int i = 0; i < 4; ++i) {
    if (i > 0) skip_comma_space(s, pos);
    if (!parse_number(s, pos, vb[i]))
      return make_error(ErrorCode::Parse, "expected 4 numbers (min-x min-y width height)");
  }
  skip_space(s, pos);
  if (pos != s.size()) return make_error(ErrorCode::Parse, "unexpected text after 4 numbers");
  if (!(vb[2] > 0) || !(vb[3] > 0)) return make_error(ErrorCode::Invalid, "width and height must be > 0");
  return ViewBox{vb[0], vb[1], vb[2], vb[3]};
}

std::vector<StyleDeclaration> parse_style(std::string_view s) {
  std::vector<StyleDeclaration> out;
  std::string decl;  // the current declaration, comments removed
  auto finish = [&] {
    std::string_view d = decl;
    const std::size_t colon = d.find(':');
    if (colon != std::string_view::npos) {
      std::string name = trim(d.substr(0, colon));
      std::string_view value = trim_view(d.substr(colon + 1));
      if (const std::size_t bang = value.rfind('!'); bang != std::string_view::npos &&
                                                    trim_view(value.substr(bang + 1)) == "important")
        value = trim_view(value.substr(0, bang));
      for (char& c : name)
        if (c >= 'A' && c <= 'Z') c = char(c - 'A' + 'a');
      if (!name.empty()) out.push_back({std::move(name), std::string(value)});
    }
    decl.clear();
  };
  int depth = 0;   // parentheses
  char quote = 0;  // the open quote, 0: none
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '/' && i + 1 < s.size() && s[i + 1] == '*') {
      const std::size_t end = s.find("*/", i + 2);
      i = end == std::string_view::npos ? s.size() : end + 1;
      decl += ' ';
      continue;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '(') {
      ++depth;
    } else if (c == ')') {
      if (depth > 0) --depth;
    } else if (c == ';' && depth == 0) {
      finish();
      continue;
    }
    decl += c;
  }
  finish();
  return out;
}

}  // namespace dcurves::detail
