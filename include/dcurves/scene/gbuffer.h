// SPDX-License-Identifier: GPL-3.0-or-later
// A small multi-threaded CPU rasterizer (thesis Part III ch. 5 §2.3: what the
// vertex and fragment shaders see): per pixel, the nearest surface's
// texture coordinate, normal, camera depth and object.
//
// Contract. Pixel (i, j) samples the point at its centre (j + ½, i + ½)
// (scene.h). A triangle covers a pixel centre when the centre is inside it
// or on an edge by the top-left rule (D3D/OpenGL), so two triangles that
// share an edge cover each of its pixels exactly once. Triangles are clipped
// against the near plane (z_cam = near) before projection, so a camera inside
// a mesh or near it is defined; points beyond `far` are dropped.
// Attributes are interpolated perspective-correctly (barycentrics of the
// projected triangle divided by each vertex's z_cam, renormalised). The
// nearest fragment wins (smallest z_cam; ties: the earlier object, then the
// earlier triangle). Both faces are drawn (no culling); `normal` is flipped
// to face the camera.
#pragma once

#include <dcurves/core/result.h>
#include <dcurves/export.h>
#include <dcurves/scene/scene.h>

#include <glm/vec3.hpp>

#include <cstdint>
#include <limits>
#include <vector>

namespace dcurves::scene {

struct GBuffer {
  int width = 0, height = 0;
  // Row-major, row 0 at the top; k = i·width + j.
  std::vector<float> depth;          // camera depth z_cam; +inf where no surface
  std::vector<glm::vec3> texcoord;   // object-space (or rest-pose) position
  std::vector<glm::vec3> normal;     // world-space unit normal, facing the camera
  std::vector<std::int32_t> object;  // index in Scene::objects; −1 where none
  bool covered(std::size_t k) const { return object[k] >= 0; }
};

struct RasterOptions {
  int threads = 0;            // 0: default_threads()
  bool smooth_normals = true; // interpolate the vertex normals (false: face normals)
};

struct RasterStats {
  std::size_t triangles_in = 0;     // after near clipping, before screen culling
  std::size_t triangles_drawn = 0;  // covering at least one pixel centre
  std::size_t fragments = 0;        // depth tests
};

// Limits: width, height in [1, 32768] and width·height <= 2^28.
// Errors: Argument (size, camera: near <= 0, far <= near, eye == target, fov
// outside (0, 180), a non-finite eye, target or up, up zero or along the view
// direction), Invalid (a NaN or infinite vertex after transformation, a vertex
// index out of range, normals or rest not one per vertex), Memory.
class DCURVES_API Rasterizer {
 public:
  // Fills `out` (its buffers are reused between calls).
  Status render(const Scene& scene, const Camera& camera, int width, int height, GBuffer& out,
                const RasterOptions& options = {});
  const RasterStats& stats() const { return stats_; }

 private:
  RasterStats stats_;
  std::vector<float> scratch_;  // transformed, clipped triangles
};

// One-shot.
DCURVES_API Result<GBuffer> rasterize(const Scene& scene, const Camera& camera, int width, int height,
                                      const RasterOptions& options = {});

// Lambert shading of a world-space unit normal n with a directional light
// coming from `to_light` (unit, world space): ambient + (1 − ambient)·max(0, n·l).
inline float lambert(const glm::vec3& n, const glm::vec3& to_light, float ambient = 0.15f) {
  const float d = n.x * to_light.x + n.y * to_light.y + n.z * to_light.z;
  return ambient + (1.0f - ambient) * (d > 0.0f ? d : 0.0f);
}

// The default light of a camera: from above-left behind the viewer,
// to_light = normalize(−0.4·right + 0.6·up + 0.7·back) in world space
// (back = −view direction).
DCURVES_API glm::vec3 default_light(const Camera& camera);

}  // namespace dcurves::scene
