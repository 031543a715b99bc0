// SPDX-License-Identifier: GPL-3.0-or-later
// Scene files (include/dcurves/scene/scene.h, spec/scene.md): one object per
// line, a mesh placed by transforms composed in the order written
// (model = T_n ⋯ T_1: each transform applies after the previous ones, in
// world space), and its style (thesis Part III ch. 5 §3).
#include <dcurves/core/file.h>
#include <dcurves/scene/scene.h>

#include "scene_text.h"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/trigonometric.hpp>

#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace dcurves::scene {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kMaxObjects = 10000;

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// #RRGGBB or #RGB (#RGB = #RRGGBB with each digit doubled), in [0,1].
bool parse_color(const std::string& s, glm::vec3* out) {
  if (s.size() != 4 && s.size() != 7) return false;
  if (s[0] != '#') return false;
  int d[6];
  for (std::size_t i = 1; i < s.size(); ++i)
    if ((d[i - 1] = hex_digit(s[i])) < 0) return false;
  for (int c = 0; c < 3; ++c) {
    const int v = s.size() == 4 ? d[c] * 17 : d[2 * c] * 16 + d[2 * c + 1];
    (*out)[c] = float(v) / 255.0f;
  }
  return true;
}

bool known_style(const std::string& s) {
  return s == "watercolor" || s == "binary" || s == "collage" || s == "lambert" || s == "toon";
}
bool known_texture(const std::string& s) {
  return s == "noise" || s == "checker" || s == "hatching" || s == "stipple";
}

std::string resolve(const std::string& folder, const std::string& p) {
  const fs::path path(p);
  if (path.is_absolute() || folder.empty()) return path.lexically_normal().string();
  return (fs::path(folder) / path).lexically_normal().string();
}

}  // namespace

Result<Scene> parse_scene(const std::string& source, const std::string& folder, const std::string& name,
                          const MeshLimits& limits) {
  Scene scene;
  Error error;
  bool failed = false;
  auto fail = [&](ErrorCode code, std::string m, int line, int column) {
    error = make_error(code, std::move(m), name, line, column);
    failed = true;
    return false;
  };
  // Meshes read once per resolved path; the limits hold for the whole scene.
  std::map<std::string, TriangleMesh> cache;
  std::size_t vertices = 0, triangles = 0;
  text::for_each_line(source, [&](int ln, std::string_view line) {
    auto split = text::split_line(line, ln, name, "color");
    if (!split) {
      error = split.error();
      failed = true;
      return false;
    }
    const std::vector<text::Word>& w = *split;
    if (w.empty()) return true;
    if (w[0].text != "object")
      return fail(ErrorCode::Parse, "expected 'object', not '" + w[0].text + "'", ln, w[0].column);
    if (scene.objects.size() >= kMaxObjects)
      return fail(ErrorCode::Limit, "more than " + std::to_string(kMaxObjects) + " objects", ln, w[0].column);
    if (w.size() < 2)
      return fail(ErrorCode::Parse, "missing the mesh path", ln, static_cast<int>(line.size()) + 1);
    if (w[1].text.empty()) return fail(ErrorCode::Parse, "empty mesh path", ln, w[1].column);
    Object obj;
    std::size_t k = 2;
    auto number = [&](double* v, const char* what) { return text::next_number(w, k, v, what, ln, line.size(), fail); };
    auto is_number = [&](std::size_t i) {
      double v;
      return i < w.size() && text::parse_number(w[i].text, &v);
    };
    bool seen_style = false, seen_texture = false, seen_scale = false, seen_color = false;
    glm::dmat4 model(1.0);
    while (k < w.size()) {
      const text::Word& part = w[k++];
      const std::string& p = part.text;
      auto once = [&](bool* seen) {
        if (*seen) return fail(ErrorCode::Parse, p + " given twice", ln, part.column);
        *seen = true;
        return true;
      };
      if (p == "translate") {
        double x, y, z;
        if (!number(&x, "a translation") || !number(&y, "a translation") || !number(&z, "a translation"))
          return false;
        model = glm::translate(glm::dmat4(1.0), glm::dvec3(x, y, z)) * model;
      } else if (p == "rotate") {
        double deg, x, y, z;
        if (!number(&deg, "an angle in degrees") || !number(&x, "an axis coordinate") ||
            !number(&y, "an axis coordinate") || !number(&z, "an axis coordinate"))
          return false;
        const glm::dvec3 axis(x, y, z);
        const double len = glm::length(axis);
        if (!(len > 0) || !std::isfinite(len))
          return fail(ErrorCode::Invalid, "zero rotation axis", ln, part.column);
        // Counter-clockwise seen from the tip of the axis (right-hand rule).
        model = glm::rotate(glm::dmat4(1.0), glm::radians(deg), axis / len) * model;
      } else if (p == "scale") {
        double sx, sy, sz;
        if (!number(&sx, "a scale")) return false;
        sy = sz = sx;
        // Three numbers when the word after the first is a number.
        if (is_number(k) && (!number(&sy, "a scale") || !number(&sz, "a scale"))) return false;
        if (sx == 0 || sy == 0 || sz == 0) return fail(ErrorCode::Invalid, "zero scale", ln, part.column);
        model = glm::scale(glm::dmat4(1.0), glm::dvec3(sx, sy, sz)) * model;
      } else if (p == "style") {
        if (!once(&seen_style)) return false;
        if (k >= w.size()) return fail(ErrorCode::Parse, "missing a style name", ln, int(line.size()) + 1);
        if (!known_style(w[k].text))
          return fail(ErrorCode::Invalid,
                      "unknown style '" + w[k].text + "' (watercolor, binary, collage, lambert or toon)", ln,
                      w[k].column);
        obj.style.style = w[k++].text;
      } else if (p == "texture") {
        if (!once(&seen_texture)) return false;
        if (k >= w.size() || w[k].text.empty())
          return fail(ErrorCode::Parse, "missing a texture name or file", ln, int(line.size()) + 1);
        obj.style.texture = known_texture(w[k].text) ? w[k].text : resolve(folder, w[k].text);
        ++k;
      } else if (p == "texture-scale") {
        if (!once(&seen_scale)) return false;
        double s;
        if (!number(&s, "a texture scale")) return false;
        if (!(s > 0)) return fail(ErrorCode::Invalid, "texture-scale must be > 0", ln, w[k - 1].column);
        obj.style.texture_scale = float(s);
      } else if (p == "color") {
        if (!once(&seen_color)) return false;
        if (k >= w.size()) return fail(ErrorCode::Parse, "missing a colour", ln, int(line.size()) + 1);
        if (!parse_color(w[k].text, &obj.style.color))
          return fail(ErrorCode::Parse, "expected a colour #RRGGBB or #RGB, not '" + w[k].text + "'", ln,
                      w[k].column);
        ++k;
      } else {
        return fail(ErrorCode::Parse,
                    "expected translate, rotate, scale, style, texture, texture-scale or color, not '" + p + "'",
                    ln, part.column);
      }
    }
    obj.model = glm::mat4(model);
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r)
        if (!std::isfinite(obj.model[c][r]))
          return fail(ErrorCode::Invalid, "the transforms overflow float", ln, w[0].column);
    obj.name = fs::path(w[1].text).filename().string();
    const std::string mesh_path = resolve(folder, w[1].text);
    auto hit = cache.find(mesh_path);
    if (hit == cache.end()) {
      MeshLimits left;
      left.max_vertices = limits.max_vertices - std::min(vertices, limits.max_vertices);
      left.max_triangles = limits.max_triangles - std::min(triangles, limits.max_triangles);
      auto mesh = read_mesh(mesh_path, left);
      if (!mesh) {
        const Error& e = mesh.error();
        return fail(e.code, "object mesh: " + e.to_string(), ln, w[1].column);
      }
      hit = cache.emplace(mesh_path, std::move(*mesh)).first;
    } else if (hit->second.positions.size() > limits.max_vertices - std::min(vertices, limits.max_vertices) ||
               hit->second.triangles.size() > limits.max_triangles - std::min(triangles, limits.max_triangles)) {
      return fail(ErrorCode::Limit, "the scene's meshes exceed the vertex or triangle limit", ln, w[1].column);
    }
    vertices += hit->second.positions.size();
    triangles += hit->second.triangles.size();
    obj.mesh = hit->second;
    scene.objects.push_back(std::move(obj));
    return true;
  });
  if (failed) return error;
  if (scene.objects.empty()) return make_error(ErrorCode::Invalid, "no object in the scene", name);
  return scene;
}

Result<Scene> read_scene(const std::string& path, const MeshLimits& limits) {
  auto text = read_file(path, std::size_t(64) << 20);
  if (!text) return text.error();
  const std::string folder = fs::path(path).parent_path().string();
  return parse_scene(*text, folder.empty() ? std::string(".") : folder, path, limits);
}

}  // namespace dcurves::scene
