// SPDX-License-Identifier: GPL-3.0-or-later
// 3D scenes for the dynamic solid textures (thesis Part III ch. 5): triangle
// meshes, objects placed in a world, perspective cameras and camera paths.
//
// Conventions. Right-handed world, y up. A camera looks from `eye` at
// `target`; its view space has x right, y up, the view direction along −z,
// and the camera depth of a point is z_cam = −z_view (> 0 in front). The
// image has W×H pixels, row 0 at the top; pixel (row i, column j) has its
// centre at screen position (j + ½, i + ½), i.e. at NDC
// x = 2(j + ½)/W − 1, y = 1 − 2(i + ½)/H. fov_y is the full vertical field
// of view; the horizontal one follows from the aspect W/H (square pixels).
#pragma once

#include <dcurves/core/result.h>
#include <dcurves/export.h>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace dcurves::scene {

// An indexed triangle mesh. Triangles are counter-clockwise seen from the
// side their normal points to. normals: one unit normal per vertex (empty:
// flat shading from each triangle's plane).
struct TriangleMesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::uvec3> triangles;
  std::vector<glm::vec3> normals;
};

// Limits on what read_mesh accepts (untrusted files).
struct MeshLimits {
  std::size_t max_vertices = 20'000'000;
  std::size_t max_triangles = 40'000'000;
};

// Reads a PLY (ASCII or binary), OBJ or OFF file (by its extension, any
// case) with CGAL::IO::read_polygon_soup: a polygon soup, so non-manifold
// and non-oriented meshes are read as they are (each face drawn on its own).
// Polygons of more than 3 vertices are split into a fan (v0, v_k, v_k+1).
// Then compute_normals. A PLY body shorter than its header says is an error,
// never a shorter mesh (spec/scene.md §6).
// Errors: Io (missing, unreadable), Parse (CGAL refuses it: truncated,
// malformed; a NaN or infinite coordinate, or one outside float range, with
// the vertex number; an out-of-range index, with the face number), Invalid
// (a face of fewer than 3 vertices or with a repeated index, with the face
// number; no triangle), Limit (over `limits`), Unsupported (other extension).
// Numbers in messages are 0-based. No exception escapes (Memory when an
// allocation fails).
DCURVES_API Result<TriangleMesh> read_mesh(const std::string& path, const MeshLimits& limits = {});

// Per-vertex normals: the angle-weighted sum of the incident triangles'
// normals, normalised (a vertex of zero-area triangles only gets (0,0,1)).
DCURVES_API void compute_normals(TriangleMesh& mesh);

// Primitives (for tests, figures and scenes), centred at the origin, with
// exact normals. A UV sphere of `rings` latitude bands × `segments`
// longitude sectors (normals = positions / radius); a cube of edge `size`
// (24 vertices, face normals); a square in the plane y = 0 of edge `size`,
// normal +y, cut into n×n cells.
DCURVES_API TriangleMesh make_sphere(float radius, int rings = 64, int segments = 128);
DCURVES_API TriangleMesh make_cube(float size);
DCURVES_API TriangleMesh make_plane(float size, int n = 1);

// An axis-aligned box; empty when lo > hi.
struct DCURVES_API Box {
  glm::vec3 lo{1e30f}, hi{-1e30f};
  bool empty() const { return lo.x > hi.x; }
  glm::vec3 center() const { return 0.5f * (lo + hi); }
  float radius() const;  // half the diagonal
};

// How an object is drawn (ch. 5 §3). Empty strings and negative numbers
// mean "the command's default".
struct ObjectStyle {
  std::string style;          // "watercolor", "binary", "collage", "lambert", "toon"
  std::string texture;        // "noise", "checker", "hatching", "stipple", or a file
  float texture_scale = -1;   // solid-texture periods per object-space unit
  glm::vec3 color{-1.0f};     // base colour, sRGB in [0,1]
};

// An object: a mesh placed in the world by `model`. Texture coordinates are
// the object-space positions (mesh.positions), or `rest` (one per vertex:
// the undeformed pose of a deforming mesh, §2.3) when it is not empty.
struct Object {
  TriangleMesh mesh;
  glm::mat4 model{1.0f};
  std::vector<glm::vec3> rest;
  ObjectStyle style;
  std::string name;  // for messages (the file name)
};

struct Scene {
  std::vector<Object> objects;
};

// The world-space bounds of all the objects' vertices.
DCURVES_API Box bounds(const Scene& scene);

struct DCURVES_API Camera {
  glm::vec3 eye{0.0f, 0.0f, 5.0f};
  glm::vec3 target{0.0f};
  glm::vec3 up{0.0f, 1.0f, 0.0f};
  float fov_y = 40.0f;   // degrees, full vertical angle
  float near = 0.01f;    // near clipping distance (camera depth), > 0
  float far = 1000.0f;   // far clipping distance, > near

  glm::mat4 view() const;                    // world → view (glm::lookAt)
  glm::mat4 projection(float aspect) const;  // view → clip (glm::perspective, OpenGL NDC)
};

// Screen position (x right, y down, pixel units as above) and camera depth of
// a world point; z_cam <= 0 when it is not in front of the camera.
struct Projected {
  float x = 0, y = 0, z_cam = 0;
};
DCURVES_API Projected project(const Camera& camera, int width, int height, const glm::vec3& world);

// A camera path: keyframes at increasing times (frame numbers, may be
// fractional), interpolated linearly in eye, target, up and fov_y (Catmull-
// Rom when `smooth`: Hermite with tangents (P_k+1 − P_k−1)/(t_k+1 − t_k−1),
// one-sided at the ends), near and far always linearly; clamped before the
// first and after the last. An empty path gives Camera{}.
struct CameraKey {
  double time = 0;
  Camera camera;
};
struct DCURVES_API CameraPath {
  std::vector<CameraKey> keys;
  bool smooth = false;
  Camera at(double time) const;
};

// Built-in paths over `frames` frames (frame f at time f), framing the scene
// bounds b (centre c, radius r) with the default fov_y:
//  orbit: one turn around the vertical axis through c, at the distance that
//         fits the sphere (c, r) with a margin (d = 1.05·r / sin(fov_y/2)),
//         from a 20° elevation; frame f at angle 2π·f/frames.
//  dolly: along the fixed line from c + d·8·v to c + d·v (v: the orbit's
//         first viewing direction reversed), so the camera depth of c goes from
//         8d to d; the depth of frame f is geometric: 8d · 8^(−f/(frames−1)).
// near/far from the distances (far = depth + 2r, near = max(depth − 2r, 1e-3·far)).
// θ for the orbit is measured from +z toward +x. An empty box or a point is
// framed as the unit sphere at c (at 0 when empty); frames < 1 gives no key;
// one dolly frame is at depth_ratio·d; depth_ratio <= 0 or not finite means 8.
// depth_ratio is the general 8 above: depth ratio·d · ratio^(−f/(frames−1)).
DCURVES_API CameraPath orbit_path(const Box& b, int frames);
DCURVES_API CameraPath dolly_path(const Box& b, int frames, double depth_ratio = 8.0);

// Reads a camera path file (spec/scene.md): '#' comments, then lines
//   smooth
//   key TIME eye X Y Z target X Y Z [up X Y Z] [fov DEG] [near N] [far F]
// in any order of the named parts after TIME. Errors: Io, Parse (with line
// and column), Invalid (times not increasing, eye == target, up parallel to
// the view direction, fov outside (0, 180), near <= 0 or far <= near),
// Limit (more than 100000 keys); also Invalid when there is no key.
// parse_camera_path reads text (`name` for messages).
DCURVES_API Result<CameraPath> read_camera_path(const std::string& path);
DCURVES_API Result<CameraPath> parse_camera_path(const std::string& text, const std::string& name = {});

// Reads a scene file (spec/scene.md): '#' comments, then one object per line
//   object PATH [translate X Y Z] [rotate DEG AX AY AZ] [scale S | scale SX SY SZ]
//          [style NAME] [texture NAME|FILE] [texture-scale K] [color #RRGGBB]
// PATH (double quotes allow spaces) and a texture FILE relative to the scene
// file's folder; transforms apply in the order written (each one after the
// previous ones, in world space: model = T_last ⋯ T_first). Errors: those of
// read_mesh (with the scene file's line and PATH's column; the message names
// the mesh), Parse, Invalid (empty scene, a zero scale or rotation axis, an
// unknown style, texture-scale <= 0), Limit (more than 10000 objects, or the
// meshes together over `limits`). A mesh used twice is read once.
DCURVES_API Result<Scene> read_scene(const std::string& path, const MeshLimits& limits = {});
DCURVES_API Result<Scene> parse_scene(const std::string& text, const std::string& folder,
                                      const std::string& name = {}, const MeshLimits& limits = {});

}  // namespace dcurves::scene
