// SPDX-License-Identifier: GPL-3.0-or-later
// read_mesh (include/dcurves/scene/scene.h): CGAL::IO::read_polygon_soup,
// then our own checks. All of CGAL in the scene module lives in this file.
//
// Untrusted files. CGAL's readers size their buffers from counts in the file
// (a PLY list length, OFF's vertex and face counts) and PLY's reader does not
// tell a short file from a complete one in every case, so before CGAL reads a
// PLY file its header is parsed here and its body walked (binary: record by
// record; ASCII: word by word): a body shorter than the header says, a
// negative or impossible list length, or a count over the limits is refused
// first. For OFF the header's counts are checked against the limits and the
// file size. After CGAL: the counts read must be the header's (PLY), every
// coordinate finite in float, every face of 3 or more distinct in-range
// indices.
#include <dcurves/core/file.h>
#include <dcurves/scene/scene.h>

#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <filesystem>
#include <limits>
#include <new>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace dcurves::scene {
namespace {

namespace fs = std::filesystem;

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// ---- PLY header and body walk ---------------------------------------------

struct PlyProperty {
  bool list = false;
  int count_size = 0;   // bytes of a list's length (list only)
  bool count_signed = false;
  int size = 0;         // bytes of a scalar, or of one list item
};
struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};
struct PlyHeader {
  int format = 0;  // 0 ascii, 1 binary little endian, 2 binary big endian
  std::vector<PlyElement> elements;
  std::size_t body = 0;  // offset of the first byte after "end_header\n"
};

// Size in bytes and signedness of a PLY scalar type; 0 when unknown.
int ply_type_size(std::string_view t, bool* is_signed) {
  struct T {
    const char* a;
    const char* b;
    int size;
    bool sign;
  };
  static const T types[] = {{"char", "int8", 1, true},     {"uchar", "uint8", 1, false},
                            {"short", "int16", 2, true},   {"ushort", "uint16", 2, false},
                            {"int", "int32", 4, true},     {"uint", "uint32", 4, false},
                            {"float", "float32", 4, true}, {"double", "float64", 8, true}};
  for (const T& x : types)
    if (t == x.a || t == x.b) {
      if (is_signed) *is_signed = x.sign;
      return x.size;
    }
  return 0;
}

std::vector<std::string_view> words(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    std::size_t j = i;
    while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

Result<PlyHeader> parse_ply_header(std::string_view bytes, const std::string& path) {
  auto bad = [&](int line, const std::string& m) {
    return make_error(ErrorCode::Parse, "PLY header: " + m, path, line);
  };
  PlyHeader h;
  std::size_t pos = 0;
  bool have_format = false;
  for (int line = 1;; ++line) {
    const std::size_t eol = bytes.find('\n', pos);
    if (eol == std::string_view::npos) return bad(line, "no end_header");
    const std::string_view text = bytes.substr(pos, eol - pos);
    pos = eol + 1;
    const auto w = words(text);
    if (line == 1) {
      if (w.size() != 1 || w[0] != "ply") return bad(line, "not a PLY file (no 'ply' line)");
      continue;
    }
    if (w.empty()) continue;
    if (w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "end_header") break;
    if (w[0] == "format") {
      if (w.size() != 3) return bad(line, "bad format line");
      if (w[1] == "ascii") h.format = 0;
      else if (w[1] == "binary_little_endian") h.format = 1;
      else if (w[1] == "binary_big_endian") h.format = 2;
      else return bad(line, "unknown format '" + std::string(w[1]) + "'");
      have_format = true;
    } else if (w[0] == "element") {
      if (w.size() != 3) return bad(line, "bad element line");
      PlyElement e;
      e.name = std::string(w[1]);
      const auto r = std::from_chars(w[2].data(), w[2].data() + w[2].size(), e.count);
      if (r.ec != std::errc() || r.ptr != w[2].data() + w[2].size())
        return bad(line, "bad element count '" + std::string(w[2]) + "'");
      h.elements.push_back(std::move(e));
    } else if (w[0] == "property") {
      if (h.elements.empty()) return bad(line, "property before any element");
      PlyProperty p;
      if (w.size() == 5 && w[1] == "list") {
        p.list = true;
        p.count_size = ply_type_size(w[2], &p.count_signed);
        p.size = ply_type_size(w[3], nullptr);
        if (p.count_size == 0 || p.size == 0 || w[2] == "float" || w[2] == "float32" || w[2] == "double" ||
            w[2] == "float64")
          return bad(line, "bad list property types");
      } else if (w.size() == 3) {
        p.size = ply_type_size(w[1], nullptr);
        if (p.size == 0) return bad(line, "unknown property type '" + std::string(w[1]) + "'");
      } else {
        return bad(line, "bad property line");
      }
      h.elements.back().properties.push_back(p);
    } else {
      return bad(line, "unknown keyword '" + std::string(w[0]) + "'");
    }
  }
  if (!have_format) return bad(0, "no format line");
  h.body = pos;
  return h;
}

std::uint64_t read_count(const unsigned char* p, int size, bool is_signed, bool big, bool* negative) {
  std::uint64_t v = 0;
  for (int k = 0; k < size; ++k) v |= std::uint64_t(p[big ? size - 1 - k : k]) << (8 * k);
  *negative = is_signed && size < 8 && (v >> (8 * size - 1)) != 0;
  return v;
}

// Walks the body as the header describes it: Parse when it is shorter than
// that (truncated) or a list length is negative or larger than the rest of
// the file.
Status walk_ply_body(std::string_view bytes, const PlyHeader& h, const std::string& path) {
  auto truncated = [&](const PlyElement& e, std::uint64_t item) {
    return make_error(ErrorCode::Parse,
                      "truncated PLY file: the header announces " + std::to_string(e.count) + " " + e.name +
                          " elements, the file ends in number " + std::to_string(item),
                      path);
  };
  auto bad_list = [&](const PlyElement& e, std::uint64_t item) {
    return make_error(ErrorCode::Parse, "bad list length in " + e.name + " " + std::to_string(item), path);
  };
  const std::size_t n = bytes.size();
  std::size_t pos = h.body;
  if (h.format != 0) {
    const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
    for (const PlyElement& e : h.elements) {
      if (e.properties.empty() && e.count > 0)
        return make_error(ErrorCode::Parse, "PLY element " + e.name + " has no property", path);
      for (std::uint64_t item = 0; item < e.count; ++item)
        for (const PlyProperty& p : e.properties) {
          if (!p.list) {
            if (n - pos < std::size_t(p.size)) return truncated(e, item);
            pos += p.size;
            continue;
          }
          if (n - pos < std::size_t(p.count_size)) return truncated(e, item);
          bool negative = false;
          const std::uint64_t len = read_count(data + pos, p.count_size, p.count_signed, h.format == 2, &negative);
          pos += p.count_size;
          if (negative) return bad_list(e, item);
          if (len > (n - pos) / std::size_t(p.size)) return truncated(e, item);
          pos += len * p.size;
        }
    }
    return Ok{};
  }
  // ASCII: one word per scalar, a list is its length then that many words.
  auto next_word = [&](std::string_view* w) {
    while (pos < n && std::isspace(static_cast<unsigned char>(bytes[pos]))) ++pos;
    if (pos >= n) return false;
    const std::size_t b = pos;
    while (pos < n && !std::isspace(static_cast<unsigned char>(bytes[pos]))) ++pos;
    *w = bytes.substr(b, pos - b);
    return true;
  };
  std::string_view w;
  for (const PlyElement& e : h.elements) {
    if (e.properties.empty() && e.count > 0)
      return make_error(ErrorCode::Parse, "PLY element " + e.name + " has no property", path);
    for (std::uint64_t item = 0; item < e.count; ++item)
      for (const PlyProperty& p : e.properties) {
        if (!next_word(&w)) return truncated(e, item);
        if (!p.list) continue;
        std::uint64_t len = 0;
        const auto r = std::from_chars(w.data(), w.data() + w.size(), len);
        if (r.ec != std::errc() || r.ptr != w.data() + w.size()) return bad_list(e, item);
        // Each item takes 2 bytes at least (a digit and a separator).
        if (len > (n - pos) / 2 + 1) return truncated(e, item);
        for (std::uint64_t k = 0; k < len; ++k)
          if (!next_word(&w)) return truncated(e, item);
      }
  }
  return Ok{};
}

const PlyElement* find_element(const PlyHeader& h, const char* a, const char* b) {
  for (const PlyElement& e : h.elements)
    if (e.name == a || e.name == b) return &e;
  return nullptr;
}

// ---- OFF header counts ------------------------------------------------------

// The vertex and face counts of an OFF header ([ST][C][N][4][n]OFF [BINARY],
// then, for ASCII, the counts as words; '#' comments). False when they cannot
// be read here (CGAL then decides).
bool off_counts(std::string_view bytes, std::uint64_t* nv, std::uint64_t* nf) {
  std::size_t pos = 0;
  const std::size_t n = bytes.size();
  auto next_word = [&](std::string_view* w) {
    for (;;) {
      while (pos < n && std::isspace(static_cast<unsigned char>(bytes[pos]))) ++pos;
      if (pos < n && bytes[pos] == '#') {
        while (pos < n && bytes[pos] != '\n') ++pos;
        continue;
      }
      break;
    }
    if (pos >= n) return false;
    const std::size_t b = pos;
    while (pos < n && !std::isspace(static_cast<unsigned char>(bytes[pos]))) ++pos;
    *w = bytes.substr(b, pos - b);
    return true;
  };
  std::string_view w;
  if (!next_word(&w)) return false;
  if (w.size() < 3 || w.substr(w.size() - 3) != "OFF") return false;
  if (w.find('n') != std::string_view::npos) return false;  // nOFF: a dimension first
  const std::size_t after_keyword = pos;
  if (next_word(&w) && w == "BINARY") return false;  // binary counts: left to CGAL
  pos = after_keyword;
  std::uint64_t c[2];
  for (std::uint64_t& x : c) {
    if (!next_word(&w)) return false;
    const auto r = std::from_chars(w.data(), w.data() + w.size(), x);
    if (r.ec != std::errc() || r.ptr != w.data() + w.size()) return false;
  }
  *nv = c[0];
  *nf = c[1];
  return true;
}

// ---- read_mesh ----------------------------------------------------------------

Result<TriangleMesh> read_mesh_checked(const std::string& path, const MeshLimits& limits) {
  const std::string ext = lower(fs::path(path).extension().string());
  if (ext != ".ply" && ext != ".obj" && ext != ".off")
    return make_error(ErrorCode::Unsupported,
                      "unsupported mesh format '" + ext + "' (PLY, OBJ or OFF by the file extension)", path);
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) return make_error(ErrorCode::Io, "no such mesh file", path);
  if (fs::is_directory(st)) return make_error(ErrorCode::Io, "a folder, not a mesh file", path);
  auto bytes = read_file(path);
  if (!bytes) return bytes.error();

  std::uint64_t want_vertices = 0, want_faces = 0;
  bool counted = false;
  if (ext == ".ply") {
    auto h = parse_ply_header(*bytes, path);
    if (!h) return h.error();
    const PlyElement* v = find_element(*h, "vertex", "vertices");
    const PlyElement* f = find_element(*h, "face", "faces");
    want_vertices = v ? v->count : 0;
    want_faces = f ? f->count : 0;
    counted = true;
    if (want_vertices > limits.max_vertices)
      return make_error(ErrorCode::Limit, std::to_string(want_vertices) + " vertices, over the limit of " +
                                              std::to_string(limits.max_vertices), path);
    if (want_faces > limits.max_triangles)
      return make_error(ErrorCode::Limit, std::to_string(want_faces) + " faces, over the limit of " +
                                              std::to_string(limits.max_triangles) + " triangles", path);
    if (Status s = walk_ply_body(*bytes, *h, path); !s) return s.error();
  } else if (ext == ".off") {
    std::uint64_t nv = 0, nf = 0;
    if (off_counts(*bytes, &nv, &nf)) {
      if (nv > limits.max_vertices)
        return make_error(ErrorCode::Limit, std::to_string(nv) + " vertices, over the limit of " +
                                                std::to_string(limits.max_vertices), path);
      if (nf > limits.max_triangles)
        return make_error(ErrorCode::Limit, std::to_string(nf) + " faces, over the limit of " +
                                                std::to_string(limits.max_triangles) + " triangles", path);
      // A vertex takes 6 bytes at least ("0 0 0\n"), a triangle 8 ("3 0 1 2\n").
      const std::uint64_t size = bytes->size();
      if (nv > size / 6 || nf > size / 8 || nv * 6 + nf * 8 > size)
        return make_error(ErrorCode::Parse,
                          "truncated OFF file: the header announces " + std::to_string(nv) + " vertices and " +
                              std::to_string(nf) + " faces, more than its " + std::to_string(size) +
                              " bytes can hold",
                          path);
    }
  }
  bytes = std::string();  // CGAL reads the file again

  // CGAL's readers need a kernel point type (std::array is not one in CGAL 5.5).
  std::vector<CGAL::Simple_cartesian<double>::Point_3> points;
  std::vector<std::vector<std::size_t>> polygons;
  const bool read = CGAL::IO::read_polygon_soup(path, points, polygons, CGAL::parameters::verbose(false));
  const std::string format = ext == ".ply" ? "PLY" : ext == ".obj" ? "OBJ" : "OFF";
  if (!read)
    return make_error(ErrorCode::Parse, "CGAL cannot read it as " + format + " (malformed or truncated)", path);
  if (counted && (points.size() != want_vertices || polygons.size() != want_faces))
    return make_error(ErrorCode::Parse,
                      "read " + std::to_string(points.size()) + " vertices and " + std::to_string(polygons.size()) +
                          " faces of the " + std::to_string(want_vertices) + " and " + std::to_string(want_faces) +
                          " the header announces",
                      path);

  if (points.size() > limits.max_vertices || points.size() > std::numeric_limits<std::uint32_t>::max())
    return make_error(ErrorCode::Limit, std::to_string(points.size()) + " vertices, over the limit of " +
                                            std::to_string(limits.max_vertices), path);
  TriangleMesh mesh;
  mesh.positions.reserve(points.size());
  for (std::size_t v = 0; v < points.size(); ++v) {
    const double x = points[v].x(), y = points[v].y(), z = points[v].z();
    constexpr double kMax = std::numeric_limits<float>::max();
    if (!(std::abs(x) <= kMax && std::abs(y) <= kMax && std::abs(z) <= kMax))
      return make_error(ErrorCode::Parse,
                        "vertex " + std::to_string(v) + " (0-based) has a NaN or infinite coordinate (in float)",
                        path);
    mesh.positions.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
  }
  points = {};

  std::size_t triangles = 0;
  for (std::size_t f = 0; f < polygons.size(); ++f) {
    const auto& poly = polygons[f];
    const std::string face = "face " + std::to_string(f) + " (0-based)";
    if (poly.size() < 3)
      return make_error(ErrorCode::Invalid, face + " has " + std::to_string(poly.size()) + " vertices (3 at least)",
                        path);
    for (std::size_t k = 0; k < poly.size(); ++k) {
      if (poly[k] >= mesh.positions.size())
        return make_error(ErrorCode::Parse,
                          face + " has the vertex index " + std::to_string(static_cast<long long>(poly[k])) +
                              ", out of range (" + std::to_string(mesh.positions.size()) + " vertices)",
                          path);
    }
    // Repeated index: sorted copy for long polygons, pairs for short ones.
    bool repeated = false;
    if (poly.size() <= 16) {
      for (std::size_t a = 0; a < poly.size() && !repeated; ++a)
        for (std::size_t b = a + 1; b < poly.size(); ++b)
          if (poly[a] == poly[b]) repeated = true;
    } else {
      std::vector<std::size_t> s = poly;
      std::sort(s.begin(), s.end());
      repeated = std::adjacent_find(s.begin(), s.end()) != s.end();
    }
    if (repeated) return make_error(ErrorCode::Invalid, face + " repeats a vertex index", path);
    triangles += poly.size() - 2;
    if (triangles > limits.max_triangles)
      return make_error(ErrorCode::Limit, "more than " + std::to_string(limits.max_triangles) + " triangles", path);
  }
  if (triangles == 0) return make_error(ErrorCode::Invalid, "no triangle in the mesh", path);
  mesh.triangles.reserve(triangles);
  // Fan from the first vertex: (v0, v_k, v_k+1), k = 1 .. n-2.
  for (const auto& poly : polygons)
    for (std::size_t k = 1; k + 1 < poly.size(); ++k)
      mesh.triangles.emplace_back(static_cast<std::uint32_t>(poly[0]), static_cast<std::uint32_t>(poly[k]),
                                  static_cast<std::uint32_t>(poly[k + 1]));
  polygons = {};
  compute_normals(mesh);
  return mesh;
}

}  // namespace

Result<TriangleMesh> read_mesh(const std::string& path, const MeshLimits& limits) {
  try {
    return read_mesh_checked(path, limits);
  } catch (const std::bad_alloc&) {
    return make_error(ErrorCode::Memory, "not enough memory to read the mesh", path);
  } catch (const std::exception& e) {
    return make_error(ErrorCode::Parse, std::string("CGAL cannot read it: ") + e.what(), path);
  } catch (...) {
    return make_error(ErrorCode::Parse, "CGAL cannot read it", path);
  }
}

}  // namespace dcurves::scene
