// SPDX-License-Identifier: GPL-3.0-or-later
#include "number.h"

#include <dcurves/core/charconv.h>

#include <charconv>
#include <cmath>

namespace dcurves::detail {

bool parse_number(std::string_view s, std::size_t& pos, double& out) {
  std::size_t i = pos;
  const std::size_t n = s.size();
  std::size_t start = i;
  if (i < n && (s[i] == '+' || s[i] == '-')) ++i;
  std::size_t digits = 0;
  while (i < n && s[i] >= '0' && s[i] <= '9') ++i, ++digits;
  if (i < n && s[i] == '.') {
    ++i;
    while (i < n && s[i] >= '0' && s[i] <= '9') ++i, ++digits;
  }
  if (digits == 0) return false;
  // Exponent only when followed by digits ("1e" leaves 'e' unread; "1em" too).
  if (i < n && (s[i] == 'e' || s[i] == 'E')) {
    std::size_t j = i + 1;
    if (j < n && (s[j] == '+' || s[j] == '-')) ++j;
    if (j < n && s[j] >= '0' && s[j] <= '9') {
      while (j < n && s[j] >= '0' && s[j] <= '9') ++j;
      i = j;
    }
  }
  std::size_t first = start;
  if (s[first] == '+') ++first;  // from_chars does not take '+'
  double v = 0;
  auto r = dcurves::from_chars(s.data() + first, s.data() + i, v);
  if (r.ec == std::errc::result_out_of_range) {
    // Underflow to a denormal/zero is harmless; overflow is an error.
    bool tiny = false;
    for (std::size_t k = first; k < i; ++k)
      if (s[k] == 'e' || s[k] == 'E') tiny = k + 1 < i && s[k + 1] == '-';
    if (!tiny) return false;
    v = 0;
  } else if (r.ec != std::errc() || r.ptr != s.data() + i) {
    return false;
  }
  if (!std::isfinite(v)) return false;
  out = v;
  pos = i;
  return true;
}

std::optional<double> parse_number_full(std::string_view s) {
  std::size_t pos = 0;
  skip_space(s, pos);
  double v;
  if (!parse_number(s, pos, v)) return std::nullopt;
  skip_space(s, pos);
  if (pos != s.size()) return std::nullopt;
  return v;
}

void skip_space(std::string_view s, std::size_t& pos) {
  while (pos < s.size() && is_xml_space(s[pos])) ++pos;
}

void skip_comma_space(std::string_view s, std::size_t& pos) {
  skip_space(s, pos);
  if (pos < s.size() && s[pos] == ',') {
    ++pos;
    skip_space(s, pos);
  }
}

void append_shortest(std::string& out, double v) {
  if (v == 0 || !std::isfinite(v)) {  // -0 too; non-finite: not reachable, keep the text valid
    out.append("0");
    return;
  }
  // The shortest digits that read back as v (std::to_chars without a
  // precision), positional in [1e-6, 2^53), an exponent outside (above 2^53
  // positional text would spell out the exact binary integer).
  char buf[64];
  const double a = std::abs(v);
  const auto fmt = a >= 1e-6 && a < 0x1p53 ? std::chars_format::fixed : std::chars_format::scientific;
  auto r = dcurves::to_chars(buf, buf + sizeof buf, v, fmt);
  if (r.ec != std::errc()) {
    out.append("0");
    return;
  }
  out.append(buf, static_cast<std::size_t>(r.ptr - buf));
}

void append_number(std::string& out, double v, int precision) {
  if (precision < 0) {
    append_shortest(out, v);
    return;
  }
  // Fixed notation of the largest double has 309 integer digits.
  char buf[309 + 64];
  if (precision > 40) precision = 40;
  auto r = dcurves::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, precision);
  if (r.ec != std::errc()) {  // not reachable for finite v; keep the text valid anyway
    out.append("0");
    return;
  }
  std::string_view t(buf, static_cast<std::size_t>(r.ptr - buf));
  if (t.find('.') != std::string_view::npos) {
    while (!t.empty() && t.back() == '0') t.remove_suffix(1);
    if (!t.empty() && t.back() == '.') t.remove_suffix(1);
  }
  if (t == "-0") t = "0";
  out.append(t);
}

std::string format_number(double v, int precision) {
  std::string s;
  append_number(s, v, precision);
  return s;
}

std::string format_shortest(double v) {
  std::string s;
  append_shortest(s, v);
  return s;
}

}  // namespace dcurves::detail
