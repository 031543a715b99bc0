// SPDX-License-Identifier: GPL-3.0-or-later
// The G-buffer rasterizer (thesis Part III ch. 5 §2.3): each case checks
// Rasterizer::render against an independent computation — rays through the
// pixel centres, built from the camera's axes, intersected analytically with
// spheres, boxes and planes (in double).
#include <dcurves/core/result.h>
#include <dcurves/scene/gbuffer.h>
#include <dcurves/scene/scene.h>

#include <gtest/gtest.h>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/trigonometric.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

namespace dcurves::scene {
namespace {

using glm::dvec3;

// The ray through screen position (x, y) (pixel centre (j + ½, i + ½)):
// origin, unit direction, and the camera depth per unit length along it.
struct Ray {
  dvec3 o, d;
  double depth_per_length;
  dvec3 at(double s) const { return o + s * d; }
};
Ray screen_ray(const Camera& c, int W, int H, double x, double y) {
  const dvec3 fw = glm::normalize(dvec3(c.target) - dvec3(c.eye));
  const dvec3 right = glm::normalize(glm::cross(fw, dvec3(c.up)));
  const dvec3 up = glm::cross(right, fw);
  const double t = std::tan(glm::radians(double(c.fov_y)) / 2);
  const double xn = 2 * x / W - 1, yn = 1 - 2 * y / H;
  const dvec3 d = fw + (xn * t * W / H) * right + (yn * t) * up;
  return {dvec3(c.eye), glm::normalize(d), 1 / glm::length(d)};
}
Ray pixel_ray(const Camera& c, int W, int H, int i, int j) { return screen_ray(c, W, H, j + 0.5, i + 0.5); }

// Distance along the ray to the sphere's first hit; nullopt on a miss.
std::optional<double> hit_sphere(const Ray& r, dvec3 c, double radius) {
  const dvec3 oc = r.o - c;
  const double b = glm::dot(oc, r.d), disc = b * b - (glm::dot(oc, oc) - radius * radius);
  if (disc < 0) return std::nullopt;
  return -b - std::sqrt(disc);
}
double ray_distance(const Ray& r, dvec3 c) { return glm::length(glm::cross(c - r.o, r.d)); }

// Slab intersection with the box [lo, hi]: entry and exit distances; nullopt on a miss.
struct Span {
  double in, out;
};
std::optional<Span> hit_box(const Ray& r, dvec3 lo, dvec3 hi) {
  double a = -1e300, b = 1e300;
  for (int k = 0; k < 3; ++k) {
    const double t0 = (lo[k] - r.o[k]) / r.d[k], t1 = (hi[k] - r.o[k]) / r.d[k];
    a = std::max(a, std::min(t0, t1));
    b = std::min(b, std::max(t0, t1));
  }
  if (a > b || b < 0) return std::nullopt;
  return Span{a, b};
}

// Distance to the plane dot(n, p) = dot(n, p0); nullopt when parallel or behind.
std::optional<double> hit_plane(const Ray& r, dvec3 p0, dvec3 n) {
  const double dn = glm::dot(r.d, n);
  if (dn == 0) return std::nullopt;
  const double s = glm::dot(p0 - r.o, n) / dn;
  if (!(s > 0)) return std::nullopt;
  return s;
}

Scene one(TriangleMesh m, glm::mat4 model = glm::mat4(1.0f)) {
  Scene s;
  s.objects.push_back({std::move(m), model, {}, {}, {}});
  return s;
}

Camera camera(glm::vec3 eye, glm::vec3 target, float fov = 40.0f) {
  Camera c;
  c.eye = eye;
  c.target = target;
  c.fov_y = fov;
  c.near = 0.05f;
  c.far = 100.0f;
  return c;
}

double angle(dvec3 a, dvec3 b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

// The fine sphere of the silhouette and shading cases. Its inscribed error
// bound: a point p = Σλ_k v_k of a triangle with vertices on the sphere has
// r² − |p|² = Σ_{k<l} λ_k λ_l |v_k − v_l|² <= L²/3 (L: the longest edge, at
// most the quad diagonal r·√(Δθ² + Δφ²)), so r − |p| <= r·ε with
// ε = (Δθ² + Δφ²)/2 (a margin of 1.5 over L²/(3r²)).
constexpr int kRings = 256, kSegments = 512;
const double kEps = (std::pow(std::numbers::pi / kRings, 2) + std::pow(2 * std::numbers::pi / kSegments, 2)) / 2;
const TriangleMesh& fine_sphere() {
  static const TriangleMesh m = make_sphere(1.0f, kRings, kSegments);
  return m;
}

TEST(Primitives, SphereNormalsAreExactAndTrianglesFaceOutwards) {
  const float r = 2.5f;
  const TriangleMesh m = make_sphere(r, 8, 12);
  EXPECT_EQ(m.triangles.size(), 2u * 12 * 7);
  ASSERT_EQ(m.normals.size(), m.positions.size());
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    EXPECT_NEAR(glm::length(m.normals[v]), 1.0f, 1e-6f);
    EXPECT_LT(glm::length(m.positions[v] / r - m.normals[v]), 1e-6f);
  }
  for (const glm::uvec3& t : m.triangles) {
    const dvec3 a = m.positions[t.x], b = m.positions[t.y], c = m.positions[t.z];
    EXPECT_GT(glm::dot(glm::cross(b - a, c - a), a + b + c), 0.0);  // CCW seen from outside
  }
}

TEST(Primitives, CubeAndPlaneFaceTheirNormals) {
  const TriangleMesh cube = make_cube(2.0f);
  ASSERT_EQ(cube.positions.size(), 24u);
  ASSERT_EQ(cube.triangles.size(), 12u);
  for (const glm::uvec3& t : cube.triangles) {
    const dvec3 a = cube.positions[t.x], b = cube.positions[t.y], c = cube.positions[t.z];
    const dvec3 n = glm::normalize(glm::cross(b - a, c - a));
    for (int k = 0; k < 3; ++k) {
      EXPECT_LT(glm::length(n - dvec3(cube.normals[t[k]])), 1e-6);
      EXPECT_NEAR(glm::dot(dvec3(cube.positions[t[k]]), n), 1.0, 1e-6);  // on the face at distance size/2
    }
  }
  const TriangleMesh plane = make_plane(3.0f, 5);
  EXPECT_EQ(plane.positions.size(), 36u);
  EXPECT_EQ(plane.triangles.size(), 50u);
  double area = 0;
  for (const glm::uvec3& t : plane.triangles) {
    const dvec3 a = plane.positions[t.x], b = plane.positions[t.y], c = plane.positions[t.z];
    const dvec3 n = glm::cross(b - a, c - a);
    EXPECT_GT(n.y, 0.0);
    area += 0.5 * n.y;
  }
  EXPECT_NEAR(area, 9.0, 1e-5);
}

TEST(Primitives, DefaultLightIsAboveLeftBehindTheViewer) {
  const Camera c = camera({2, 1, 4}, {0, 0.5f, 0});
  const dvec3 fw = glm::normalize(dvec3(c.target - c.eye)), right = glm::normalize(glm::cross(fw, dvec3(c.up)));
  const dvec3 up = glm::cross(right, fw);
  const dvec3 want = glm::normalize(-0.4 * right + 0.6 * up - 0.7 * fw);
  EXPECT_LT(glm::length(dvec3(default_light(c)) - want), 1e-6);
}

// Every pixel whose centre ray passes inside the sphere by the inscribed error
// is covered, every ray that misses it is not; the count is the disk's area.
TEST(GBuffer, SphereSilhouetteMatchesTheAnalyticDisk) {
  const int W = 200, H = 200;
  const Camera c = camera({0.3f, 0.5f, 4.0f}, {0, 0, 0});
  Rasterizer rast;
  GBuffer g;
  ASSERT_TRUE(rast.render(one(fine_sphere()), c, W, H, g).ok());
  std::size_t covered = 0, must = 0, mustnt = 0;
  for (int i = 0; i < H; ++i)
    for (int j = 0; j < W; ++j) {
      const std::size_t k = std::size_t(i) * W + j;
      const double dist = ray_distance(pixel_ray(c, W, H, i, j), dvec3(0));
      covered += g.covered(k);
      if (dist < 1 - kEps) {
        ++must;
        EXPECT_TRUE(g.covered(k)) << "hole at " << i << "," << j;
      } else if (dist > 1 + 1e-6) {
        ++mustnt;
        EXPECT_FALSE(g.covered(k)) << "outside at " << i << "," << j;
      }
    }
  EXPECT_GT(must, 10000u);
  EXPECT_GT(mustnt, 20000u);
  // The target is the sphere's centre, so its image is a disk of radius
  // f_px·tan(asin(r/d)); lattice-count error well under a tenth of the perimeter.
  const double d = glm::length(dvec3(c.eye)), fpx = (H / 2.0) / std::tan(glm::radians(20.0));
  const double rho = fpx * std::tan(std::asin(1 / d));
  EXPECT_NEAR(double(covered), std::numbers::pi * rho * rho, 0.1 * 2 * std::numbers::pi * rho);
  EXPECT_GT(rast.stats().fragments, covered);  // the back faces were tested too
}

// Away from the silhouette: the depth of the analytic hit (the polyhedron lies
// within r·ε inside the sphere: along a ray at incidence γ, r·ε/cos γ), the
// analytic normal (vertex normals = positions / r, so the perspective-correct
// interpolated normal points along the polyhedron's point: off by at most
// about ε·tan γ), and its Lambert shade.
TEST(GBuffer, SphereDepthNormalAndShadeMatchTheAnalyticSphere) {
  const int W = 160, H = 120;
  const Camera c = camera({-0.6f, 1.1f, 3.5f}, {0.1f, 0, 0});
  const glm::mat4 model = glm::translate(glm::mat4(1.0f), glm::vec3(0.2f, -0.1f, 0.3f)) *
                          glm::scale(glm::mat4(1.0f), glm::vec3(0.8f));
  const dvec3 centre(0.2, -0.1, 0.3);
  const double r = 0.8;
  const Result<GBuffer> g = rasterize(one(fine_sphere(), model), c, W, H);
  ASSERT_TRUE(g.ok());
  const glm::vec3 light = default_light(c);
  std::size_t checked = 0;
  double worst_normal = 0;
  for (int i = 0; i < H; ++i)
    for (int j = 0; j < W; ++j) {
      const Ray ray = pixel_ray(c, W, H, i, j);
      const double dist = ray_distance(ray, centre) / r;
      if (dist > 0.95) continue;
      const std::size_t k = std::size_t(i) * W + j;
      ASSERT_TRUE(g->covered(k));
      const double s = *hit_sphere(ray, centre, r), cos_g = std::sqrt(1 - dist * dist);
      const dvec3 n = glm::normalize(ray.at(s) - centre);
      EXPECT_NEAR(g->depth[k], s * ray.depth_per_length, r * kEps / cos_g + 1e-5) << i << "," << j;
      const double a = angle(dvec3(g->normal[k]), n), tol = 2 * kEps * dist / cos_g + 1e-4;
      worst_normal = std::max(worst_normal, a);
      EXPECT_LT(a, tol) << i << "," << j;
      EXPECT_NEAR(glm::length(g->normal[k]), 1.0f, 1e-5f);
      EXPECT_NEAR(lambert(g->normal[k], light), lambert(glm::vec3(n), light), 0.85 * tol + 1e-6);
      EXPECT_LT(glm::length(dvec3(g->texcoord[k]) - (ray.at(s) - centre) / r), kEps / cos_g + 1e-5);
      ++checked;
    }
  EXPECT_GT(checked, 2000u);
  std::printf("  worst normal error %.2e rad\n", worst_normal);
}

// Two boxes, each its own object; per pixel the analytic nearest entry wins.
// Rays within 0.01 px of a box edge (where jittered rays disagree) are skipped.
TEST(GBuffer, NearerCubeWinsInBothObjectOrders) {
  const int W = 180, H = 140;
  const Camera c = camera({2.5f, 2.0f, 5.0f}, {0.2f, 0.1f, -0.5f});
  const dvec3 ca(0, 0, 0), cb(0.6, 0.4, -1.4);
  const double ha = 0.5, hb = 0.7;
  const glm::mat4 ma = glm::translate(glm::mat4(1.0f), glm::vec3(ca)),
                  mb = glm::translate(glm::mat4(1.0f), glm::vec3(cb));
  // Expected owner (0: a, 1: b, −1: none) and depth of a screen position.
  auto expect = [&](double x, double y, double* depth) {
    const Ray ray = screen_ray(c, W, H, x, y);
    const auto a = hit_box(ray, ca - ha, ca + ha), b = hit_box(ray, cb - hb, cb + hb);
    int who = -1;
    double s = 0;
    if (a && (!b || a->in < b->in)) who = 0, s = a->in;
    else if (b) who = 1, s = b->in;
    if (depth) *depth = s * ray.depth_per_length;
    return who;
  };
  for (bool a_first : {true, false}) {
    Scene s;
    s.objects.push_back({make_cube(float(2 * (a_first ? ha : hb))), a_first ? ma : mb, {}, {}, {}});
    s.objects.push_back({make_cube(float(2 * (a_first ? hb : ha))), a_first ? mb : ma, {}, {}, {}});
    const Result<GBuffer> g = rasterize(s, c, W, H);
    ASSERT_TRUE(g.ok());
    std::size_t both = 0, checked = 0;
    for (int i = 0; i < H; ++i)
      for (int j = 0; j < W; ++j) {
        double depth = 0;
        const int who = expect(j + 0.5, i + 0.5, &depth);
        bool stable = true;
        const double jitter[4][2] = {{0.01, 0}, {-0.01, 0}, {0, 0.01}, {0, -0.01}};
        for (const auto& o : jitter) stable = stable && expect(j + 0.5 + o[0], i + 0.5 + o[1], nullptr) == who;
        if (!stable) continue;
        const std::size_t k = std::size_t(i) * W + j;
        const int want = who < 0 ? -1 : (a_first ? who : 1 - who);
        ASSERT_EQ(g->object[k], want) << i << "," << j;
        if (who >= 0) {
          EXPECT_NEAR(g->depth[k], depth, 1e-4 * depth);
        } else {
          EXPECT_EQ(g->depth[k], std::numeric_limits<float>::infinity());
        }
        const Ray ray = pixel_ray(c, W, H, i, j);
        both += who == 0 && hit_box(ray, cb - hb, cb + hb).has_value();
        ++checked;
      }
    EXPECT_GT(both, 200u);  // the overlap is real
    EXPECT_GT(checked, std::size_t(W * H * 9 / 10));
  }
}

// Equal depths: the earlier object wins, then the earlier triangle (two
// copies of a plane, and a mesh listing the same triangle twice).
TEST(GBuffer, DepthTiesGoToTheEarlierObjectAndTriangle) {
  const Camera c = camera({0.3f, 2, 2}, {0, 0, 0});
  Scene s = one(make_plane(2.0f, 3));
  s.objects.push_back(s.objects[0]);
  const Result<GBuffer> g = rasterize(s, c, 64, 48);
  ASSERT_TRUE(g.ok());
  EXPECT_GT(std::count(g->object.begin(), g->object.end(), 0), 500);
  EXPECT_EQ(std::count(g->object.begin(), g->object.end(), 1), 0);
  // The same triangle twice, the copy with other texture coordinates: the first one's show.
  TriangleMesh m;
  m.positions = {{-1, 0, -1}, {-1, 0, 1}, {1, 0, 1}, {-1, 0, -1}, {-1, 0, 1}, {1, 0, 1}};
  m.triangles = {{0, 1, 2}, {3, 4, 5}};
  Scene t = one(m);
  t.objects[0].rest = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {1, 1, 1}, {1, 1, 1}, {1, 1, 1}};
  const Result<GBuffer> h = rasterize(t, c, 64, 48);
  ASSERT_TRUE(h.ok());
  std::size_t covered = 0;
  for (std::size_t k = 0; k < h->object.size(); ++k) {
    if (!h->covered(k)) continue;
    ++covered;
    EXPECT_EQ(h->texcoord[k], glm::vec3(0.0f));
  }
  EXPECT_GT(covered, 200u);
}

// The plane's image: pixels whose ray hits the square inside a margin.
std::size_t check_plane_coverage(const Camera& c, int W, int H, const glm::mat4& model, float size, int n,
                                 std::size_t min_inside) {
  Rasterizer rast;
  GBuffer g;
  EXPECT_TRUE(rast.render(one(make_plane(size, n), model), c, W, H, g).ok());
  const glm::dmat4 inv = glm::inverse(glm::dmat4(model));
  const dvec3 p0 = glm::dvec3(glm::dmat4(model) * glm::dvec4(0, 0, 0, 1));
  const dvec3 nw = glm::inverseTranspose(glm::dmat3(glm::dmat4(model))) * dvec3(0, 1, 0);
  std::size_t covered = 0, inside = 0;
  for (int i = 0; i < H; ++i)
    for (int j = 0; j < W; ++j) {
      const std::size_t k = std::size_t(i) * W + j;
      covered += g.covered(k);
      const Ray ray = pixel_ray(c, W, H, i, j);
      const auto s = hit_plane(ray, p0, nw);
      if (!s) continue;
      const dvec3 q = dvec3(inv * glm::dvec4(ray.at(*s), 1));
      const double m = 0.5 * size - std::max(std::abs(q.x), std::abs(q.z));
      if (m > 1e-3 * size) {
        ++inside;
        EXPECT_TRUE(g.covered(k)) << "hole at " << i << "," << j;
      } else if (m < -1e-3 * size) {
        EXPECT_FALSE(g.covered(k)) << "outside at " << i << "," << j;
      }
    }
  EXPECT_GT(inside, min_inside);
  // One layer, no overdraw: every covered centre was tested exactly once.
  EXPECT_EQ(rast.stats().fragments, covered);
  EXPECT_EQ(rast.stats().triangles_in, std::size_t(2 * n * n));
  return covered;
}

// Top-left rule: the 2·37² triangles of a slanted grid cover every pixel
// centre inside it once (no hole, no double cover).
TEST(GBuffer, SharedEdgesCoverEachPixelOnce) {
  const Camera c = camera({0.4f, 1.6f, 2.4f}, {0.1f, 0, -0.2f}, 50.0f);
  const glm::mat4 model = glm::rotate(glm::mat4(1.0f), 0.3f, glm::vec3(0, 1, 0));
  check_plane_coverage(c, 241, 187, model, 3.0f, 37, 20000);
}

// The same seen head-on with an odd image: the grid lines x = 0 and z = 0
// through the optical axis project exactly onto the middle column and row of
// pixel centres, so those centres lie on edges (and the middle one on a
// vertex shared by six triangles).
TEST(GBuffer, PixelCentresOnEdgesAndVerticesAreCoveredOnce) {
  Camera c = camera({0, 3, 0}, {0, 0, 0}, 60.0f);
  c.up = {0, 0, -1};
  const int W = 101, H = 101;
  ASSERT_EQ(project(c, W, H, {0, 0, 0}).x, 50.5f);
  ASSERT_EQ(project(c, W, H, {0, 0, 0.5f}).x, 50.5f);
  ASSERT_EQ(project(c, W, H, {0.5f, 0, 0}).y, 50.5f);
  const std::size_t covered = check_plane_coverage(c, W, H, glm::mat4(1.0f), 2.0f, 36, 2500);
  EXPECT_LT(covered, std::size_t(W * H));
}

// A camera inside a cube sees its inside everywhere, at the analytic exit
// depth (>= near, finite): the triangles behind the camera are clipped away.
TEST(GBuffer, CameraInsideACubeSeesItsInside) {
  const int W = 128, H = 96;
  const Camera c = camera({0.2f, -0.3f, 0.4f}, {1.0f, 0.2f, -2.0f}, 90.0f);
  Rasterizer rast;
  GBuffer g;
  ASSERT_TRUE(rast.render(one(make_cube(2.0f)), c, W, H, g).ok());
  for (int i = 0; i < H; ++i)
    for (int j = 0; j < W; ++j) {
      const std::size_t k = std::size_t(i) * W + j;
      ASSERT_TRUE(g.covered(k)) << i << "," << j;
      ASSERT_TRUE(std::isfinite(g.depth[k]));
      EXPECT_GE(g.depth[k], c.near);
      const Ray ray = pixel_ray(c, W, H, i, j);
      const auto span = hit_box(ray, dvec3(-1), dvec3(1));
      ASSERT_TRUE(span.has_value());
      EXPECT_NEAR(g.depth[k], span->out * ray.depth_per_length, 1e-4);
      // The normal: the exit face's axis, turned to face the camera (the mesh's points outwards).
      const dvec3 q = ray.at(span->out), nrm = g.normal[k];
      int axis = 0;
      for (int a = 1; a < 3; ++a)
        if (std::abs(q[a]) > std::abs(q[axis])) axis = a;
      dvec3 want(0);
      want[axis] = q[axis] > 0 ? -1 : 1;
      if (std::abs(std::abs(q[axis]) - std::max(std::abs(q[(axis + 1) % 3]), std::abs(q[(axis + 2) % 3]))) > 1e-3) {
        EXPECT_LT(glm::length(nrm - want), 1e-5) << i << "," << j;
      }
    }
}

// One triangle from behind the camera to far in front: drawn exactly where its
// analytic camera depth is >= near (by a margin), at that depth.
TEST(GBuffer, TriangleCrossingTheNearPlaneIsClipped) {
  const int W = 120, H = 100;
  Camera c = camera({0, 0, 0}, {0, 0, -1}, 60.0f);
  c.near = 1.5f;
  TriangleMesh m;
  m.positions = {{-3, -1, -6}, {3, -1.2f, -6}, {0.5f, 0.8f, 2}};
  m.triangles = {{0, 1, 2}};
  Rasterizer rast;
  GBuffer g;
  ASSERT_TRUE(rast.render(one(m), c, W, H, g).ok());
  EXPECT_EQ(rast.stats().triangles_in, 2u);  // a quad after clipping
  const dvec3 a = m.positions[0], b = m.positions[1], p = m.positions[2];
  const dvec3 n = glm::normalize(glm::cross(b - a, p - a));
  std::size_t near_side = 0, drawn = 0;
  for (int i = 0; i < H; ++i)
    for (int j = 0; j < W; ++j) {
      const std::size_t k = std::size_t(i) * W + j;
      const Ray ray = pixel_ray(c, W, H, i, j);
      const auto s = hit_plane(ray, a, n);
      if (!s) {
        EXPECT_FALSE(g.covered(k));
        continue;
      }
      // Inside the triangle (by a margin)? Barycentric signs of the hit.
      const dvec3 q = ray.at(*s);
      const double e0 = glm::dot(glm::cross(b - a, q - a), n), e1 = glm::dot(glm::cross(p - b, q - b), n),
                   e2 = glm::dot(glm::cross(a - p, q - p), n);
      const double depth = *s * ray.depth_per_length, margin = 0.02;
      const bool in = std::min({e0, e1, e2}) > margin, out = std::min({e0, e1, e2}) < -margin;
      if (in && depth > c.near * (1 + 1e-3)) {
        EXPECT_TRUE(g.covered(k)) << i << "," << j;
        EXPECT_NEAR(g.depth[k], depth, 1e-4 * depth);
        ++drawn;
      }
      if (out || (in && depth < c.near * (1 - 1e-3))) {
        EXPECT_FALSE(g.covered(k)) << i << "," << j;
      }
      near_side += in && depth < c.near;
      if (g.covered(k)) {
        EXPECT_GE(g.depth[k], c.near);
      }
    }
  EXPECT_GT(near_side, 500u);  // the clipped part covers the screen's lower part
  EXPECT_GT(drawn, 1000u);
}

// Texture coordinates are object-space points, perspective-correct: on a
// steep plane, two big triangles, scaled, rotated and moved, the texcoord is
// model⁻¹ of the analytic world hit. (Affine interpolation across a depth ratio
// of several would be off by a large part of the plane.)
TEST(GBuffer, TexcoordIsTheObjectSpacePointPerspectiveCorrect) {
  const int W = 160, H = 120;
  const Camera c = camera({0, 0.6f, 3}, {0, 0, -2}, 50.0f);
  const glm::mat4 model = glm::translate(glm::mat4(1.0f), glm::vec3(0.1f, -0.2f, -2.0f)) *
                          glm::rotate(glm::mat4(1.0f), 0.4f, glm::vec3(0.2f, 1, 0.1f)) *
                          glm::scale(glm::mat4(1.0f), glm::vec3(1.5f, 1.0f, 3.0f));
  Scene s = one(make_plane(2.0f, 1), model);
  // The rest pose, when given, is what is interpolated: an affine map of the positions.
  Scene rest = s;
  for (const glm::vec3& p : rest.objects[0].mesh.positions) rest.objects[0].rest.push_back(2.0f * p + glm::vec3(1, 2, 3));
  const Result<GBuffer> g = rasterize(s, c, W, H), gr = rasterize(rest, c, W, H);
  ASSERT_TRUE(g.ok() && gr.ok());
  const glm::dmat4 inv = glm::inverse(glm::dmat4(model));
  const dvec3 p0 = glm::dvec3(glm::dmat4(model) * glm::dvec4(0, 0, 0, 1));
  const dvec3 nw = glm::inverseTranspose(glm::dmat3(glm::dmat4(model))) * dvec3(0, 1, 0);
  double dmin = 1e30, dmax = 0, worst = 0;
  std::size_t checked = 0;
  for (int i = 0; i < H; ++i)
    for (int j = 0; j < W; ++j) {
      const std::size_t k = std::size_t(i) * W + j;
      const Ray ray = pixel_ray(c, W, H, i, j);
      const auto sh = hit_plane(ray, p0, nw);
      if (!sh) continue;
      const dvec3 q = dvec3(inv * glm::dvec4(ray.at(*sh), 1));
      if (std::max(std::abs(q.x), std::abs(q.z)) > 0.99) continue;
      ASSERT_TRUE(g->covered(k));
      worst = std::max(worst, glm::length(dvec3(g->texcoord[k]) - q));
      EXPECT_LT(glm::length(dvec3(gr->texcoord[k]) - (2.0 * q + dvec3(1, 2, 3))), 2e-4);
      // The normal: the plane's, facing the camera.
      const dvec3 nn = glm::normalize(nw) * (glm::dot(nw, ray.d) > 0 ? -1.0 : 1.0);
      EXPECT_LT(angle(dvec3(g->normal[k]), nn), 1e-4);
      dmin = std::min(dmin, double(g->depth[k]));
      dmax = std::max(dmax, double(g->depth[k]));
      ++checked;
    }
  EXPECT_LT(worst, 1e-4);
  EXPECT_GT(checked, 3000u);
  EXPECT_GT(dmax / dmin, 3.0);  // steep enough that affine texcoords would be far off
}

Scene busy_scene() {
  Scene s;
  for (int k = 0; k < 6; ++k) {
    const glm::mat4 m = glm::translate(glm::mat4(1.0f), glm::vec3(-1.5f + 0.6f * k, 0.3f * std::sin(k), -0.4f * k)) *
                        glm::rotate(glm::mat4(1.0f), 0.5f * k, glm::vec3(1, 1, 0));
    s.objects.push_back({k % 2 ? make_cube(0.7f) : make_sphere(0.5f, 24, 48), m, {}, {}, {}});
  }
  s.objects.push_back({make_plane(8.0f, 9), glm::translate(glm::mat4(1.0f), glm::vec3(0, -0.8f, 0)), {}, {}, {}});
  return s;
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

TEST(GBuffer, OneAndTwoThreadsGiveIdenticalBuffers) {
  const Scene s = busy_scene();
  const Camera c = camera({0.5f, 1.5f, 4.0f}, {0, 0, -1});
  RasterOptions one_thread, two_threads;
  one_thread.threads = 1;
  two_threads.threads = 2;
  Rasterizer r1, r2;
  GBuffer a, b;
  ASSERT_TRUE(r1.render(s, c, 257, 193, a, one_thread).ok());
  ASSERT_TRUE(r2.render(s, c, 257, 193, b, two_threads).ok());
  EXPECT_TRUE(same_bits(a.depth, b.depth));
  EXPECT_TRUE(same_bits(a.texcoord, b.texcoord));
  EXPECT_TRUE(same_bits(a.normal, b.normal));
  EXPECT_TRUE(same_bits(a.object, b.object));
  EXPECT_EQ(r1.stats().fragments, r2.stats().fragments);
  EXPECT_EQ(r1.stats().triangles_drawn, r2.stats().triangles_drawn);
  EXPECT_GT(std::count(a.object.begin(), a.object.end(), 6), 1000);  // the floor shows
  // A second call of the same size reuses the buffers and gives the same result.
  const float* before = b.depth.data();
  ASSERT_TRUE(r2.render(s, c, 257, 193, b, one_thread).ok());
  EXPECT_EQ(b.depth.data(), before);
  EXPECT_TRUE(same_bits(a.depth, b.depth) && same_bits(a.texcoord, b.texcoord));
}

TEST(GBuffer, FlatNormalsAreTheFaceNormals) {
  const Camera c = camera({0.3f, 0.4f, 3}, {0, 0, 0});
  RasterOptions flat;
  flat.smooth_normals = false;
  const TriangleMesh m = make_sphere(1.0f, 6, 8);
  const Result<GBuffer> g = rasterize(one(m), c, 64, 64, flat);
  ASSERT_TRUE(g.ok());
  // Every covered pixel's normal is one of the triangles' planes' normals.
  std::size_t covered = 0;
  for (std::size_t k = 0; k < g->object.size(); ++k) {
    if (!g->covered(k)) continue;
    ++covered;
    double best = 10;
    for (const glm::uvec3& t : m.triangles) {
      const dvec3 a = m.positions[t.x], b = m.positions[t.y], p = m.positions[t.z];
      const dvec3 n = glm::cross(b - a, p - a);
      if (glm::length(n) > 1e-9) best = std::min(best, angle(dvec3(g->normal[k]), glm::normalize(n)));
    }
    EXPECT_LT(best, 1e-5);
  }
  EXPECT_GT(covered, 500u);
}

TEST(GBuffer, BadArgumentsAreErrors) {
  const Scene s = one(make_cube(1.0f));
  const Camera good = camera({0, 0, 3}, {0, 0, 0});
  auto code = [&](const Scene& sc, const Camera& c, int w, int h) {
    const Result<GBuffer> g = rasterize(sc, c, w, h);
    return g.ok() ? ErrorCode::Ok : g.error().code;
  };
  EXPECT_EQ(code(s, good, 16, 16), ErrorCode::Ok);
  EXPECT_EQ(code(s, good, 0, 16), ErrorCode::Argument);
  EXPECT_EQ(code(s, good, 16, 0), ErrorCode::Argument);
  EXPECT_EQ(code(s, good, -5, 16), ErrorCode::Argument);
  EXPECT_EQ(code(s, good, 32769, 1), ErrorCode::Argument);
  EXPECT_EQ(code(s, good, 20000, 20000), ErrorCode::Argument);  // over 2^28 pixels
  Camera c = good;
  c.near = 0;
  EXPECT_EQ(code(s, c, 16, 16), ErrorCode::Argument);
  c.near = -1;
  EXPECT_EQ(code(s, c, 16, 16), ErrorCode::Argument);
  c = good;
  c.far = c.near;
  EXPECT_EQ(code(s, c, 16, 16), ErrorCode::Argument);
  c = good;
  c.target = c.eye;
  EXPECT_EQ(code(s, c, 16, 16), ErrorCode::Argument);
  c = good;
  c.up = glm::vec3(0, 0, 1);  // along the view direction
  EXPECT_EQ(code(s, c, 16, 16), ErrorCode::Argument);
  for (float fov : {0.0f, 180.0f, -10.0f, std::numeric_limits<float>::quiet_NaN()}) {
    c = good;
    c.fov_y = fov;
    EXPECT_EQ(code(s, c, 16, 16), ErrorCode::Argument) << fov;
  }
  Scene bad = s;
  bad.objects[0].mesh.positions[5].y = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(code(bad, good, 16, 16), ErrorCode::Invalid);
  bad = s;
  bad.objects[0].model[3][0] = std::numeric_limits<float>::infinity();
  EXPECT_EQ(code(bad, good, 16, 16), ErrorCode::Invalid);
  bad = s;
  bad.objects[0].mesh.triangles[3].y = 24;
  EXPECT_EQ(code(bad, good, 16, 16), ErrorCode::Invalid);
  bad = s;
  bad.objects[0].rest.resize(3);
  EXPECT_EQ(code(bad, good, 16, 16), ErrorCode::Invalid);
  // An error leaves the rasterizer usable.
  Rasterizer r;
  GBuffer g;
  EXPECT_FALSE(r.render(bad, good, 16, 16, g).ok());
  EXPECT_TRUE(r.render(s, good, 16, 16, g).ok());
  EXPECT_GT(r.stats().triangles_drawn, 0u);
}

// A triangle of about 3 pixels: project() of its vertices bounds exactly the
// pixel centres it covers.
TEST(GBuffer, ProjectAgreesWithTheRasterizer) {
  const int W = 97, H = 83;
  const Camera c = camera({0.7f, 0.2f, 3}, {0, 0, 0}, 35.0f);
  TriangleMesh m;
  m.positions = {{0.31f, 0.12f, 0.2f}, {0.36f, 0.14f, 0.19f}, {0.33f, 0.17f, 0.25f}};
  m.triangles = {{0, 1, 2}};
  Rasterizer rast;
  GBuffer g;
  ASSERT_TRUE(rast.render(one(m), c, W, H, g).ok());
  Projected p[3];
  for (int k = 0; k < 3; ++k) p[k] = project(c, W, H, m.positions[k]);
  const auto edge = [](const Projected& a, const Projected& b, double x, double y) {
    return (double(b.x) - a.x) * (y - a.y) - (double(b.y) - a.y) * (x - a.x);
  };
  const double area = edge(p[0], p[1], p[2].x, p[2].y);
  ASSERT_GT(std::abs(area), 2.0);
  std::size_t covered = 0;
  for (int i = 0; i < H; ++i)
    for (int j = 0; j < W; ++j) {
      const double x = j + 0.5, y = i + 0.5;
      const double e[3] = {edge(p[1], p[2], x, y) / area, edge(p[2], p[0], x, y) / area,
                           edge(p[0], p[1], x, y) / area};
      const double lo = std::min({e[0], e[1], e[2]});
      const bool cov = g.covered(std::size_t(i) * W + j);
      covered += cov;
      if (lo > 1e-4) {
        EXPECT_TRUE(cov) << i << "," << j;
      } else if (lo < -1e-4) {
        EXPECT_FALSE(cov) << i << "," << j;
      }
    }
  EXPECT_GT(covered, 0u);
  EXPECT_EQ(rast.stats().triangles_drawn, 1u);
}

// Timing (not run by default): a sphere of about the bunny's size (3968
// triangles), and one of 100k, at 1280×1024, filling about 80% and 25% of it.
TEST(GBuffer, DISABLED_Timing) {
  for (float d : {2.6f, 4.5f}) {
    const Camera c = camera({0.2f, 0.3f, d}, {0, 0, 0});
    for (int rings : {32, 160}) {
      const Scene s = one(make_sphere(1.0f, rings, 2 * rings));
      for (int threads : {1, 2}) {
        RasterOptions o;
        o.threads = threads;
        Rasterizer r;
        GBuffer g;
        double best = 1e30;
        for (int rep = 0; rep < 20; ++rep) {
          const auto t0 = std::chrono::steady_clock::now();
          ASSERT_TRUE(r.render(s, c, 1280, 1024, g, o).ok());
          best = std::min(best, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        }
        const auto covered = std::count_if(g.object.begin(), g.object.end(), [](std::int32_t v) { return v >= 0; });
        std::printf("  %zu triangles, %.0f%% covered, %d thread(s): %.2f ms\n", s.objects[0].mesh.triangles.size(),
                    100.0 * double(covered) / double(g.object.size()), threads, best);
      }
    }
  }
}

}  // namespace
}  // namespace dcurves::scene
