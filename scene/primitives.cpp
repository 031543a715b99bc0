// SPDX-License-Identifier: GPL-3.0-or-later
// Primitives with exact normals (include/dcurves/scene/scene.h) and the
// default light (include/dcurves/scene/gbuffer.h). Every triangle is
// counter-clockwise seen from the side its normal points to.
#include <dcurves/scene/gbuffer.h>
#include <dcurves/scene/scene.h>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace dcurves::scene {

// Rows r = 1..rings−1 at polar angle θ = π·r/rings from +y, segment s at
// azimuth φ = 2π·s/segments; direction (sinθ sinφ, cosθ, sinθ cosφ), whose
// azimuth turns counter-clockwise seen from +y. Two poles; 2·segments·(rings−1)
// triangles: a fan at each pole, two triangles per quad between rows.
TriangleMesh make_sphere(float radius, int rings, int segments) {
  rings = std::max(rings, 2);
  segments = std::max(segments, 3);
  TriangleMesh m;
  const auto rows = unsigned(rings - 1), segs = unsigned(segments);
  m.normals.reserve(std::size_t(rows) * segs + 2);
  m.normals.push_back({0.0f, 1.0f, 0.0f});
  for (unsigned r = 1; r <= rows; ++r) {
    const double th = std::numbers::pi * r / rings;
    for (unsigned s = 0; s < segs; ++s) {
      const double ph = 2.0 * std::numbers::pi * s / segments;
      m.normals.push_back(glm::vec3(glm::dvec3(std::sin(th) * std::sin(ph), std::cos(th), std::sin(th) * std::cos(ph))));
    }
  }
  m.normals.push_back({0.0f, -1.0f, 0.0f});
  // Normals are the unit directions; positions = radius · normal.
  m.positions.reserve(m.normals.size());
  for (const glm::vec3& n : m.normals) m.positions.push_back(radius * n);

  const unsigned south = rows * segs + 1;
  auto at = [segs](unsigned r, unsigned s) { return 1 + (r - 1) * segs + s % segs; };  // r in 1..rows
  m.triangles.reserve(2 * std::size_t(segs) * rows);
  for (unsigned s = 0; s < segs; ++s) m.triangles.push_back({0u, at(1, s), at(1, s + 1)});
  for (unsigned r = 1; r < rows; ++r)
    for (unsigned s = 0; s < segs; ++s) {
      m.triangles.push_back({at(r, s), at(r + 1, s), at(r + 1, s + 1)});
      m.triangles.push_back({at(r, s), at(r + 1, s + 1), at(r, s + 1)});
    }
  for (unsigned s = 0; s < segs; ++s) m.triangles.push_back({at(rows, s), south, at(rows, s + 1)});
  return m;
}

// Per face: normal n and tangents u, v with u × v = n; corners
// c + h(∓u ∓v) in counter-clockwise order seen from n.
TriangleMesh make_cube(float size) {
  const float h = 0.5f * size;
  const glm::vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  TriangleMesh m;
  for (int a = 0; a < 3; ++a)
    for (float sign : {1.0f, -1.0f}) {
      const glm::vec3 n = sign * axes[a];
      const glm::vec3 u = axes[(a + 1) % 3], v = glm::cross(n, u);  // u × v = n
      const auto base = unsigned(m.positions.size());
      for (const glm::vec2 c : {glm::vec2(-1, -1), glm::vec2(1, -1), glm::vec2(1, 1), glm::vec2(-1, 1)}) {
        m.positions.push_back(h * (n + c.x * u + c.y * v));
        m.normals.push_back(n);
      }
      m.triangles.push_back({base, base + 1, base + 2});
      m.triangles.push_back({base, base + 2, base + 3});
    }
  return m;
}

// Vertex (a, b) at (−h + size·a/n, 0, −h + size·b/n), index a·(n+1) + b; each
// cell split along its diagonal, both halves counter-clockwise seen from +y
// ((z-step) × (x-step) points to +y).
TriangleMesh make_plane(float size, int n) {
  n = std::max(n, 1);
  const float h = 0.5f * size;
  const auto k = unsigned(n) + 1;
  TriangleMesh m;
  m.positions.reserve(std::size_t(k) * k);
  for (unsigned a = 0; a < k; ++a)
    for (unsigned b = 0; b < k; ++b)
      m.positions.push_back({-h + size * float(a) / float(n), 0.0f, -h + size * float(b) / float(n)});
  m.normals.assign(m.positions.size(), glm::vec3(0.0f, 1.0f, 0.0f));
  m.triangles.reserve(2 * std::size_t(n) * n);
  for (unsigned a = 0; a < k - 1; ++a)
    for (unsigned b = 0; b < k - 1; ++b) {
      const unsigned p = a * k + b;  // (a, b); p + 1: z-step; p + k: x-step
      m.triangles.push_back({p, p + 1, p + k + 1});
      m.triangles.push_back({p, p + k + 1, p + k});
    }
  return m;
}

// The rows of the view rotation are the camera's right, up and back axes
// (glm::lookAt).
glm::vec3 default_light(const Camera& camera) {
  const glm::mat3 r = glm::transpose(glm::mat3(camera.view()));
  return glm::normalize(-0.4f * r[0] + 0.6f * r[1] + 0.7f * r[2]);
}

}  // namespace dcurves::scene
