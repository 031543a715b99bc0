// SPDX-License-Identifier: GPL-3.0-or-later
#include "svg_transform.h"

#include "number.h"

#include <cmath>
#include <numbers>
#include <string>

namespace dcurves::detail {

Affine Affine::rotate(double degrees) {
  // Exact values at multiples of 90 degrees, so rotate(90) maps integers to integers.
  double q = degrees / 90.0;
  double c, s;
  if (q == std::floor(q) && std::fabs(q) < 1e15) {
    static constexpr double kCos[4] = {1, 0, -1, 0};
    static constexpr double kSin[4] = {0, 1, 0, -1};
    long long k = static_cast<long long>(q) % 4;
    if (k < 0) k += 4;
    c = kCos[k];
    s = kSin[k];
  } else {
    double r = degrees * std::numbers::pi / 180.0;
    c = std::cos(r);
    s = std::sin(r);
  }
  return {c, s, -s, c, 0, 0};
}

Affine operator*(const Affine& l, const Affine& r) {
  return {l.a * r.a + l.c * r.b,       l.b * r.a + l.d * r.b,
          l.a * r.c + l.c * r.d,       l.b * r.c + l.d * r.d,
          l.a * r.e + l.c * r.f + l.e, l.b * r.e + l.d * r.f + l.f};
}

namespace {

Error syntax(const std::string& what, std::size_t pos) {
  return make_error(ErrorCode::Parse, "transform: " + what + " at character " + std::to_string(pos));
}

bool starts_with_at(std::string_view s, std::size_t pos, std::string_view word) {
  return s.substr(pos, word.size()) == word;
}

}  // namespace

Result<Affine> parse_transform(std::string_view s) {
  struct Kind {
    std::string_view name;
    int min_args, max_args;  // max_args 3 for rotate: 1 or 3, never 2
  };
  static constexpr Kind kKinds[] = {{"matrix", 6, 6}, {"translate", 1, 2}, {"scale", 1, 2},
                                    {"rotate", 1, 3}, {"skewX", 1, 1},     {"skewY", 1, 1}};
  Affine total;
  std::size_t pos = 0;
  skip_space(s, pos);
  bool first = true;
  while (pos < s.size()) {
    if (!first) {
      skip_comma_space(s, pos);
      if (pos >= s.size()) return syntax("expected a transform after ','", pos);
    }
    first = false;
    const Kind* kind = nullptr;
    for (const Kind& k : kKinds)
      if (starts_with_at(s, pos, k.name)) kind = &k;
    if (!kind) return syntax("expected matrix, translate, scale, rotate, skewX or skewY", pos);
    pos += kind->name.size();
    skip_space(s, pos);
    if (pos >= s.size() || s[pos] != '(') return syntax("expected '('", pos);
    ++pos;
    skip_space(s, pos);
    double v[6];
    int n = 0;
    while (true) {
      bool comma = false;
      if (n > 0 && pos < s.size() && s[pos] == ',') {
        comma = true;
        ++pos;
        skip_space(s, pos);
      }
      if (!comma && pos < s.size() && s[pos] == ')') break;
      if (!comma && n > 0 && pos >= s.size()) return syntax("expected ')'", pos);
      std::size_t at = pos;
      double x;
      if (!parse_number(s, pos, x)) return syntax("expected a number", pos);
      if (n == kind->max_args) return syntax("too many arguments to " + std::string(kind->name), at);
      v[n++] = x;
      skip_space(s, pos);
    }
    if (n < kind->min_args || (kind->name == "rotate" && n == 2))
      return syntax("wrong number of arguments to " + std::string(kind->name), pos);
    ++pos;  // ')'
    Affine m;
    const double deg = std::numbers::pi / 180.0;
    if (kind->name == "matrix") m = {v[0], v[1], v[2], v[3], v[4], v[5]};
    else if (kind->name == "translate") m = Affine::translate(v[0], n == 2 ? v[1] : 0);
    else if (kind->name == "scale") m = Affine::scale(v[0], n == 2 ? v[1] : v[0]);
    else if (kind->name == "rotate")
      m = n == 3 ? Affine::translate(v[1], v[2]) * Affine::rotate(v[0]) * Affine::translate(-v[1], -v[2])
                 : Affine::rotate(v[0]);
    else if (kind->name == "skewX") m = {1, 0, std::tan(v[0] * deg), 1, 0, 0};
    else m = {1, std::tan(v[0] * deg), 0, 1, 0, 0};
    total = total * m;
    skip_space(s, pos);
  }
  return total;
}

}  // namespace dcurves::detail
