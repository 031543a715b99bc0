// SPDX-License-Identifier: GPL-3.0-or-later
// The mesh text format (spec/mesh.md): writer and bounded reader.
#include <dcurves/mesh/mesh.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string_view>

namespace dcurves {
namespace {

constexpr std::size_t kMaxCount = 50000000;

// Fixed-point, 6 decimals, trailing zeros and point removed, "-0" as "0".
void put(std::string& out, double v) {
  // Any finite double fits: at most 309 integer digits, sign, point and 6
  // decimals (found by fuzz_mesh_text: a 1e127 canvas did not fit 64 bytes).
  char buf[400];
  if (!std::isfinite(v)) v = 0;
  auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, 6);
  char* end = r.ptr;
  if (r.ec != std::errc{}) {  // unreachable for finite v
    out += '0';
    return;
  }
  char* dot = std::find(buf, end, '.');
  if (dot != end) {
    while (end > dot + 1 && end[-1] == '0') --end;
    if (end == dot + 1) end = dot;
  }
  std::string_view sv(buf, std::size_t(end - buf));
  if (sv == "-0") sv = "0";
  out += sv;
}

// The shortest form that reads back as exactly v (std::to_chars; may use an
// exponent): for the canvas size, which must stay positive (fuzz_mesh_text
// found a 2e-7 canvas written as 0 in fixed point).
void put_exact(std::string& out, double v) {
  char buf[64];
  if (!std::isfinite(v)) v = 0;
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  if (r.ec != std::errc{}) {  // unreachable: 24 characters at most
    out += '0';
    return;
  }
  std::string_view sv(buf, std::size_t(r.ptr - buf));
  if (sv == "-0") sv = "0";
  out += sv;
}

void put(std::string& out, std::uint64_t v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

class Reader {
 public:
  Reader(std::string_view text, const std::string& name) : t_(text), name_(name) {}

  // Next non-empty, non-comment line split into at most 8 fields.
  bool next(std::string_view* f, int& nf) {
    while (pos_ < t_.size()) {
      std::size_t e = t_.find('\n', pos_);
      if (e == std::string_view::npos) e = t_.size();
      std::string_view line = t_.substr(pos_, e - pos_);
      pos_ = e + 1;
      ++line_;
      nf = 0;
      std::size_t i = 0;
      while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
        if (i >= line.size()) break;
        std::size_t j = i;
        while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
        if (nf == 8) {
          nf = 9;
          break;
        }
        f[nf++] = line.substr(i, j - i);
        i = j;
      }
      if (nf == 0 || f[0][0] == '#') continue;
      return true;
    }
    ++line_;
    return false;
  }
  Error err(const std::string& m, ErrorCode c = ErrorCode::Parse) const {
    return make_error(c, "mesh text: " + m, name_, line_);
  }
  static bool num(std::string_view s, double& v) {
    auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    return r.ec == std::errc{} && r.ptr == s.data() + s.size() && std::isfinite(v);
  }
  static bool count(std::string_view s, std::uint64_t& v) {
    auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    return r.ec == std::errc{} && r.ptr == s.data() + s.size();
  }
  std::size_t remaining() const { return t_.size() - std::min(pos_, t_.size()); }

 private:
  std::string_view t_;
  const std::string& name_;
  std::size_t pos_ = 0;
  int line_ = 0;
};

}  // namespace

std::string write_mesh_text(const Mesh& m) {
  std::string out;
  out.reserve(64 + m.positions.size() * 56 + m.triangles.size() * 24);
  out += "dcurves-mesh 1\ncanvas ";
  put_exact(out, m.canvas.width);
  out += ' ';
  put_exact(out, m.canvas.height);
  out += "\nvertices ";
  put(out, std::uint64_t(m.positions.size()));
  out += '\n';
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    const Rgb c = v < m.colors.size() ? m.colors[v] : Rgb(0);
    const double s = v < m.sigma.size() ? double(m.sigma[v]) : 0.0;
    const double f[6] = {m.positions[v].x, m.positions[v].y, c.r, c.g, c.b, s};
    for (int k = 0; k < 6; ++k) {
      if (k) out += ' ';
      put(out, f[k]);
    }
    out += '\n';
  }
  out += "triangles ";
  put(out, std::uint64_t(m.triangles.size()));
  out += '\n';
  for (const auto& t : m.triangles) {
    put(out, std::uint64_t(t[0]));
    out += ' ';
    put(out, std::uint64_t(t[1]));
    out += ' ';
    put(out, std::uint64_t(t[2]));
    out += '\n';
  }
  return out;
}

Result<Mesh> read_mesh_text(std::string_view text, const std::string& source_name) {
  Reader r(text, source_name);
  std::string_view f[8];
  int nf = 0;
  Mesh m;
  if (!r.next(f, nf) || nf != 2 || f[0] != "dcurves-mesh")
    return r.err("expected the header line \"dcurves-mesh 1\"");
  if (f[1] != "1") return r.err("unsupported version " + std::string(f[1]), ErrorCode::Unsupported);
  if (!r.next(f, nf) || nf != 3 || f[0] != "canvas") return r.err("expected \"canvas W H\"");
  if (!Reader::num(f[1], m.canvas.width) || !Reader::num(f[2], m.canvas.height) ||
      !(m.canvas.width > 0) || !(m.canvas.height > 0))
    return r.err("canvas size must be two positive finite numbers", ErrorCode::Invalid);
  std::uint64_t n = 0;
  if (!r.next(f, nf) || nf != 2 || f[0] != "vertices" || !Reader::count(f[1], n))
    return r.err("expected \"vertices N\"");
  if (n > kMaxCount) return r.err("more than 50000000 vertices", ErrorCode::Limit);
  // Reserve no more than the text can hold (each vertex line >= 12 bytes).
  const std::size_t cap = std::min<std::uint64_t>(n, r.remaining() / 12 + 1);
  m.positions.reserve(cap);
  m.colors.reserve(cap);
  m.sigma.reserve(cap);
  for (std::uint64_t v = 0; v < n; ++v) {
    if (!r.next(f, nf)) return r.err("missing vertex lines");
    if (nf != 6) return r.err("a vertex line is \"x y r g b sigma\"");
    double x[6];
    for (int k = 0; k < 6; ++k)
      if (!Reader::num(f[k], x[k])) return r.err("bad number \"" + std::string(f[k]) + "\"");
    if (x[5] < 0) return r.err("negative sigma", ErrorCode::Invalid);
    // Sigma is stored as a float: a value beyond its range is not finite.
    if (!std::isfinite(float(x[5]))) return r.err("bad number \"" + std::string(f[5]) + "\"");
    m.positions.emplace_back(x[0], x[1]);
    m.colors.emplace_back(x[2], x[3], x[4]);
    m.sigma.push_back(float(x[5]));
  }
  std::uint64_t t = 0;
  if (!r.next(f, nf) || nf != 2 || f[0] != "triangles" || !Reader::count(f[1], t))
    return r.err("expected \"triangles M\"");
  if (t > kMaxCount) return r.err("more than 50000000 triangles", ErrorCode::Limit);
  m.triangles.reserve(std::min<std::uint64_t>(t, r.remaining() / 6 + 1));
  for (std::uint64_t k = 0; k < t; ++k) {
    if (!r.next(f, nf)) return r.err("missing triangle lines");
    if (nf != 3) return r.err("a triangle line is \"i j k\"");
    std::array<std::uint32_t, 3> tri{};
    for (int c = 0; c < 3; ++c) {
      std::uint64_t i = 0;
      if (!Reader::count(f[c], i)) return r.err("bad index \"" + std::string(f[c]) + "\"");
      if (i >= n) return r.err("vertex index " + std::string(f[c]) + " out of range", ErrorCode::Invalid);
      tri[c] = std::uint32_t(i);
    }
    m.triangles.push_back(tri);
  }
  if (r.next(f, nf)) return r.err("unexpected text after the last triangle");
  return m;
}

}  // namespace dcurves
