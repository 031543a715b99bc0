// SPDX-License-Identifier: GPL-3.0-or-later
// Bounds, normals, cameras and projection (include/dcurves/scene/scene.h).
#include <dcurves/scene/scene.h>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/trigonometric.hpp>

#include <algorithm>
#include <cmath>

namespace dcurves::scene {

float Box::radius() const { return empty() ? 0.0f : 0.5f * glm::length(hi - lo); }

Box bounds(const Scene& scene) {
  Box b;
  for (const Object& o : scene.objects)
    for (const glm::vec3& p : o.mesh.positions) {
      const glm::vec3 w = glm::vec3(o.model * glm::vec4(p, 1.0f));
      b.lo = glm::min(b.lo, w);
      b.hi = glm::max(b.hi, w);
    }
  return b;
}

void compute_normals(TriangleMesh& mesh) {
  std::vector<glm::dvec3> sum(mesh.positions.size(), glm::dvec3(0.0));
  for (const glm::uvec3& t : mesh.triangles) {
    const glm::dvec3 p[3] = {mesh.positions[t.x], mesh.positions[t.y], mesh.positions[t.z]};
    const glm::dvec3 n = glm::cross(p[1] - p[0], p[2] - p[0]);
    const double len = glm::length(n);
    if (!(len > 0.0)) continue;
    const glm::dvec3 u = n / len;
    for (int c = 0; c < 3; ++c) {
      const glm::dvec3 a = p[(c + 1) % 3] - p[c], b = p[(c + 2) % 3] - p[c];
      const double la = glm::length(a), lb = glm::length(b);
      if (!(la > 0.0 && lb > 0.0)) continue;
      const double angle = std::acos(std::clamp(glm::dot(a, b) / (la * lb), -1.0, 1.0));
      sum[t[c]] += angle * u;
    }
  }
  mesh.normals.resize(mesh.positions.size());
  for (std::size_t v = 0; v < sum.size(); ++v) {
    const double len = glm::length(sum[v]);
    mesh.normals[v] = len > 0.0 ? glm::vec3(sum[v] / len) : glm::vec3(0.0f, 0.0f, 1.0f);
  }
}

glm::mat4 Camera::view() const { return glm::lookAt(eye, target, up); }

glm::mat4 Camera::projection(float aspect) const {
  return glm::perspective(glm::radians(fov_y), aspect, near, far);
}

Projected project(const Camera& camera, int width, int height, const glm::vec3& world) {
  const glm::vec4 v = camera.view() * glm::vec4(world, 1.0f);
  Projected p;
  p.z_cam = -v.z;
  if (!(p.z_cam > 0.0f)) return p;
  // NDC from the focal length: y_ndc = f·y_view / z_cam, f = 1/tan(fov/2).
  const float f = 1.0f / std::tan(glm::radians(camera.fov_y) * 0.5f);
  const float aspect = static_cast<float>(width) / static_cast<float>(height);
  const float xn = f / aspect * v.x / p.z_cam, yn = f * v.y / p.z_cam;
  p.x = 0.5f * (xn + 1.0f) * static_cast<float>(width);
  p.y = 0.5f * (1.0f - yn) * static_cast<float>(height);
  return p;
}

}  // namespace dcurves::scene
