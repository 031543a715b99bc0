// SPDX-License-Identifier: GPL-3.0-or-later
// The portable floating-point <charconv> (include/dcurves/core/charconv.h):
// shortest digits by trying 1, 2, … significant digits with snprintf("%.*e")
// until strtod (strtof) reads the text back as the same value.
#include <dcurves/core/charconv.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <algorithm>
#include <cstring>
#include <string>

namespace dcurves::portable {
namespace {

// Shortest decimal form of v (finite): sign, significant digits d1…dn (no
// trailing zeros), decimal exponent e (v = d1.d2…dn · 10^e).
struct Digits {
  bool negative = false;
  char d[32] = {};
  int n = 0;
  int e = 0;
};

template <class T>
Digits shortest(T v) {
  Digits r;
  r.negative = std::signbit(v);
  char buf[64];
  const int maxp = sizeof(T) == 4 ? 9 : 17;
  for (int p = 1; p <= maxp; ++p) {
    std::snprintf(buf, sizeof buf, "%.*e", p - 1, double(v));
    const bool back = sizeof(T) == 4 ? std::strtof(buf, nullptr) == float(v) : std::strtod(buf, nullptr) == double(v);
    if (back || p == maxp) break;
  }
  // buf: [-]d[.ddd]e±XX
  const char* s = buf + (buf[0] == '-');
  for (; *s && *s != 'e'; ++s)
    if (*s != '.') r.d[r.n++] = *s;
  r.e = std::atoi(s + 1);
  while (r.n > 1 && r.d[r.n - 1] == '0') --r.n;
  if (r.n == 1 && r.d[0] == '0') r.e = 0;
  return r;
}

std::string scientific(const Digits& g) {
  std::string s = g.negative ? "-" : "";
  s += g.d[0];
  if (g.n > 1) {
    s += '.';
    s.append(g.d + 1, std::size_t(g.n - 1));
  }
  char ex[16];
  std::snprintf(ex, sizeof ex, "e%c%02d", g.e < 0 ? '-' : '+', std::abs(g.e));
  return s + ex;
}

// Positional text of the shortest digits; an integer value is spelled out
// exactly (printf "%.0f"), as std::to_chars does.
template <class T>
std::string fixed(const Digits& g, T v) {
  if (g.e >= g.n - 1) {
    char buf[400];
    std::snprintf(buf, sizeof buf, "%.0f", double(v));
    return buf;
  }
  std::string s = g.negative ? "-" : "";
  if (g.e >= 0) {
    s.append(g.d, std::size_t(g.e + 1));
    s += '.';
    s.append(g.d + g.e + 1, std::size_t(g.n - g.e - 1));
  } else {
    s += "0.";
    s.append(std::size_t(-g.e - 1), '0');
    s.append(g.d, std::size_t(g.n));
  }
  return s;
}

std::to_chars_result put(char* first, char* last, const std::string& s) {
  if (std::ptrdiff_t(s.size()) > last - first) return {last, std::errc::value_too_large};
  std::memcpy(first, s.data(), s.size());
  return {first + s.size(), std::errc()};
}

std::string special(double v) { return std::isnan(v) ? (std::signbit(v) ? "-nan" : "nan") : (v < 0 ? "-inf" : "inf"); }

template <class T>
std::to_chars_result plain(char* first, char* last, T v) {
  if (!std::isfinite(v)) return put(first, last, special(double(v)));
  const Digits g = shortest(v);
  const std::string f = fixed(g, v), e = scientific(g);
  return put(first, last, f.size() <= e.size() ? f : e);
}

}  // namespace

std::to_chars_result to_chars(char* first, char* last, double v) { return plain(first, last, v); }
std::to_chars_result to_chars(char* first, char* last, float v) { return plain(first, last, v); }

std::to_chars_result to_chars(char* first, char* last, double v, std::chars_format fmt) {
  if (!std::isfinite(v)) return put(first, last, special(v));
  const Digits g = shortest(v);
  if (fmt == std::chars_format::fixed) return put(first, last, fixed(g, v));
  if (fmt == std::chars_format::scientific) return put(first, last, scientific(g));
  return plain(first, last, v);
}

std::to_chars_result to_chars(char* first, char* last, double v, std::chars_format fmt, int precision) {
  if (!std::isfinite(v)) return put(first, last, special(v));
  std::string s(400 + std::size_t(std::max(precision, 0)), '\0');
  const char* spec = fmt == std::chars_format::fixed ? "%.*f" : fmt == std::chars_format::scientific ? "%.*e" : "%.*g";
  const int n = std::snprintf(s.data(), s.size(), spec, std::max(precision, 0), v);
  s.resize(std::size_t(std::max(n, 0)));
  return put(first, last, s);
}

std::from_chars_result from_chars(const char* first, const char* last, double& v) {
  const char* p = first;
  if (p < last && *p == '-') ++p;
  int digits = 0;
  while (p < last && *p >= '0' && *p <= '9') ++p, ++digits;
  if (p < last && *p == '.') {
    ++p;
    while (p < last && *p >= '0' && *p <= '9') ++p, ++digits;
  }
  if (digits == 0) return {first, std::errc::invalid_argument};
  if (p < last && (*p == 'e' || *p == 'E')) {
    const char* q = p + 1;
    if (q < last && (*q == '+' || *q == '-')) ++q;
    if (q < last && *q >= '0' && *q <= '9') {
      while (q < last && *q >= '0' && *q <= '9') ++q;
      p = q;
    }
  }
  const std::string text(first, p);
  errno = 0;
  const double r = std::strtod(text.c_str(), nullptr);
  // ERANGE: overflow (±HUGE_VAL) or underflow. A subnormal result is a
  // value std::from_chars gives; only 0 and infinity are out of range.
  if (errno == ERANGE && (r == 0 || std::isinf(r))) return {p, std::errc::result_out_of_range};
  v = r;
  return {p, std::errc()};
}

}  // namespace dcurves::portable
