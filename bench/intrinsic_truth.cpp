// SPDX-License-Identifier: GPL-3.0-or-later
// Ground truth for intrinsic images: the scene, the scripted strokes, the
// measures and the baselines (bench/intrinsic_truth.h).
#include "intrinsic_truth.h"

#include <dcurves/convert/abstract.h>
#include <dcurves/core/parallel.h>
#include <dcurves/scene/solid.h>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat4x4.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace dcurves::bench {

namespace {

using glm::vec3;

// ---- The scene ------------------------------------------------------------

enum class Pattern { Uniform, CheckerXZ, Checker3, Stripes, Noise };

struct Material {
  Pattern pattern = Pattern::Uniform;
  vec3 a{0.5f}, b{0.5f};  // linear reflectances
  float cell = 1;          // checker cell / stripe width in object-space units; noise: periods per unit
  vec3 axis{0, 1, 0};      // stripes: across this unit direction
};

int parity(float x) { return int(std::floor(x)) & 1; }

// R at object-space point p. The 3D checker is offset by half a cell so
// that the cube's faces (at ±0.6 = ±2 cells) lie inside cells.
vec3 reflectance_at(const Material& m, const vec3& p, const scene::SolidTexture& noise) {
  switch (m.pattern) {
    case Pattern::Uniform: return m.a;
    case Pattern::CheckerXZ: return parity(p.x / m.cell) ^ parity(p.z / m.cell) ? m.b : m.a;
    case Pattern::Checker3:
      return parity(p.x / m.cell + 0.5f) ^ parity(p.y / m.cell + 0.5f) ^ parity(p.z / m.cell + 0.5f) ? m.b : m.a;
    case Pattern::Stripes: return parity(glm::dot(p, m.axis) / m.cell) ? m.b : m.a;
    case Pattern::Noise: {
      const float t = std::clamp(0.5f + 0.3f * noise.sample(m.cell * p), 0.0f, 1.0f);
      return m.a + t * (m.b - m.a);
    }
  }
  return m.a;
}

struct Built {
  scene::Scene scene;
  std::vector<Material> materials;
  std::vector<bool> convex;  // convex objects cannot shadow themselves
  std::size_t first_occluder = 2;
};

scene::Object object(scene::TriangleMesh mesh, const glm::mat4& model, const char* name) {
  scene::Object o;
  o.mesh = std::move(mesh);
  o.model = model;
  o.name = name;
  return o;
}

Result<Built> build_scene(const TruthSceneOptions& opt) {
  Built b;
  auto add = [&](scene::Object o, Material m, bool convex) {
    b.scene.objects.push_back(std::move(o));
    b.materials.push_back(m);
    b.convex.push_back(convex);
  };
  const glm::mat4 I(1.0f);
  add(object(scene::make_plane(30.0f, 8), I, "floor"),
      {Pattern::CheckerXZ, {0.75f, 0.42f, 0.18f}, {0.22f, 0.42f, 0.70f}, 0.6f}, true);
  add(object(scene::make_plane(30.0f, 8),
             glm::rotate(glm::translate(I, {0, 0, -3.5f}), glm::radians(90.0f), {1, 0, 0}), "wall"),
      {Pattern::Noise, {0.30f, 0.55f, 0.30f}, {0.72f, 0.55f, 0.22f}, 0.6f}, true);
  add(object(scene::make_sphere(1.0f), glm::scale(glm::translate(I, {-1.9f, 0.8f, -0.3f}), vec3(0.8f)), "red sphere"),
      {Pattern::Uniform, {0.80f, 0.14f, 0.11f}}, true);
  add(object(scene::make_sphere(1.0f), glm::scale(glm::translate(I, {1.9f, 0.65f, 0.5f}), vec3(0.65f)),
             "striped sphere"),
      {Pattern::Stripes, {0.85f, 0.68f, 0.08f}, {0.40f, 0.12f, 0.55f}, 0.25f, glm::normalize(vec3(0.3f, 1, 0.2f))},
      true);
  add(object(scene::make_cube(1.2f), glm::rotate(glm::translate(I, {0.1f, 0.6f, -1.4f}), glm::radians(30.0f), {0, 1, 0}),
             "cube"),
      {Pattern::Checker3, {0.15f, 0.58f, 0.28f}, {0.80f, 0.30f, 0.55f}, 0.3f}, true);
  if (!opt.bunny.empty()) {
    auto mesh = scene::read_mesh(opt.bunny);
    if (!mesh) return mesh.error();
    scene::Box box;
    for (const vec3& p : mesh->positions) box.lo = glm::min(box.lo, p), box.hi = glm::max(box.hi, p);
    const float k = 1.1f / std::max(box.hi.y - box.lo.y, 1e-9f);
    const vec3 c = box.center();
    const glm::mat4 model = glm::scale(glm::translate(I, {-0.2f, 0.0f, 1.0f}), vec3(k)) *
                            glm::translate(I, {-c.x, -box.lo.y, -c.z});
    add(object(std::move(*mesh), model, "bunny"), {Pattern::Uniform, {0.45f, 0.60f, 0.85f}}, false);
  }
  return b;
}

// A shadow map: the occluders seen from a light, fitted to their bounding
// sphere. Lookups by the pixel containing the projected point (as
// scene::project); outside the map: lit.
struct ShadowMap {
  scene::GBuffer g;
  glm::mat4 view{1.0f};
  float f = 1, texel = 0;  // focal length (NDC per unit at depth 1); texel size at depth 1
  int n = 0;
};

Result<ShadowMap> shadow_map(const scene::Scene& occluders, const vec3& light, int n, int threads) {
  ShadowMap m;
  m.n = n;
  const scene::Box box = scene::bounds(occluders);
  const vec3 c = box.center();
  const float r = 1.05f * box.radius(), dist = glm::length(light - c);
  scene::Camera cam;
  cam.eye = light;
  cam.target = c;
  const vec3 d = glm::normalize(c - light);
  cam.up = std::abs(d.y) > 0.99f ? vec3(0, 0, 1) : vec3(0, 1, 0);
  const float half = std::asin(std::min(r / dist, 0.99f));
  cam.fov_y = 2.0f * glm::degrees(half);
  cam.near = std::max(dist - r, 0.01f);
  cam.far = dist + r;
  scene::RasterOptions ro;
  ro.threads = threads;
  scene::Rasterizer rast;
  if (auto s = rast.render(occluders, cam, n, n, m.g, ro); !s) return s.error();
  m.view = cam.view();
  m.f = 1.0f / std::tan(half);
  m.texel = 2.0f / (m.f * float(n));
  return m;
}

// Visibility of world point x (object o, unit normal n) from light p.
bool visible(const ShadowMap& m, const Built& b, const vec3& x, const vec3& n, int o, const vec3& p) {
  const glm::vec4 v = m.view * glm::vec4(x, 1.0f);
  const float z = -v.z;
  if (!(z > 0.0f)) return true;
  const float px = 0.5f * (m.f * v.x / z + 1.0f) * float(m.n), py = 0.5f * (1.0f - m.f * v.y / z) * float(m.n);
  if (!(px >= 0.0f && py >= 0.0f && px < float(m.n) && py < float(m.n))) return true;
  const std::size_t t = std::size_t(int(py)) * std::size_t(m.n) + std::size_t(int(px));
  const float d = m.g.depth[t];
  if (!std::isfinite(d)) return true;
  const int mo = m.g.object[t] + int(b.first_occluder);
  if (mo == o && b.convex[std::size_t(o)]) return true;
  float bias = 1e-4f * z;
  if (mo == o) {  // a surface shadowing itself: slope-scaled bias
    const float c = std::clamp(glm::dot(n, glm::normalize(p - x)), 0.05f, 1.0f);
    bias += m.texel * z * (1.5f + std::min(2.0f * std::sqrt(1.0f - c * c) / c, 8.0f));
  }
  return d >= z - bias;
}

}  // namespace

Result<TruthScene> make_truth_scene(const TruthSceneOptions& opt) {
  if (opt.width < 16 || opt.height < 16 || opt.width > 8192 || opt.height > 8192)
    return make_error(ErrorCode::Argument, "make_truth_scene: size outside [16, 8192]");
  auto built = build_scene(opt);
  if (!built) return built.error();
  const Built& b = *built;
  TruthScene t;
  t.width = opt.width;
  t.height = opt.height;
  t.scene = b.scene;
  t.camera.eye = {0.0f, 2.6f, 7.5f};
  t.camera.target = {0.0f, 0.6f, -0.5f};
  t.camera.fov_y = 38.0f;
  t.camera.near = 0.1f;
  t.camera.far = 100.0f;
  scene::RasterOptions ro;
  ro.threads = opt.threads;
  scene::Rasterizer rast;
  if (auto s = rast.render(t.scene, t.camera, t.width, t.height, t.gbuffer, ro); !s) return s.error();

  // Lights: far point lights around the scene centre, key from the upper
  // left, fill from the right.
  const vec3 centre{0.0f, 0.5f, 0.0f};
  const vec3 key = centre + 30.0f * glm::normalize(vec3(-0.55f, 1.0f, 0.6f));
  const vec3 fill = centre + 30.0f * glm::normalize(vec3(1.0f, 0.6f, 0.5f));
  std::array<float, 3> ambient{0.12f, 0.12f, 0.12f};
  if (opt.colored_light) {
    t.lights = {{key, {0.90f, 0.62f, 0.32f}}, {fill, {0.12f, 0.28f, 0.55f}}};
    ambient = {0.05f, 0.08f, 0.16f};
  } else {
    t.lights = {{key, {0.8f, 0.8f, 0.8f}}, {fill, {0.3f, 0.3f, 0.3f}}};
  }
  scene::Scene occluders;
  for (std::size_t o = b.first_occluder; o < b.scene.objects.size(); ++o) occluders.objects.push_back(b.scene.objects[o]);
  const int n = opt.shadow_map > 0 ? opt.shadow_map : std::max(1024, 2 * std::max(opt.width, opt.height));
  std::vector<ShadowMap> maps;
  for (const TruthLight& l : t.lights) {
    auto m = shadow_map(occluders, l.position, n, opt.threads);
    if (!m) return m.error();
    maps.push_back(std::move(*m));
  }

  auto noise = scene::solid_noise(64, 16, 3, 0.5, 11);
  if (!noise) return noise.error();
  const std::size_t N = std::size_t(t.width) * std::size_t(t.height);
  const int C = opt.colored_light ? 3 : 1;
  t.reflectance = {t.width, t.height, 3, std::vector<float>(3 * N)};
  t.illumination = {t.width, t.height, C, std::vector<float>(std::size_t(C) * N)};
  parallel_for(N, 4096, [&](std::size_t k0, std::size_t k1) {
    for (std::size_t k = k0; k < k1; ++k) {
      const int o = t.gbuffer.object[k];
      if (o < 0) {  // no surface (not in the default view): black, s = 0
        for (int c = 0; c < 3; ++c) t.reflectance.v[3 * k + c] = 0.0f;
        for (int c = 0; c < C; ++c) t.illumination.v[std::size_t(C) * k + c] = 0.0f;
        continue;
      }
      const scene::Object& ob = b.scene.objects[std::size_t(o)];
      const vec3 q = t.gbuffer.texcoord[k];
      const vec3 x = vec3(ob.model * glm::vec4(q, 1.0f));
      const vec3 nrm = t.gbuffer.normal[k];
      const vec3 r = reflectance_at(b.materials[std::size_t(o)], q, *noise);
      float s[3] = {ambient[0], ambient[1], ambient[2]};
      for (std::size_t l = 0; l < t.lights.size(); ++l) {
        const float d = glm::dot(nrm, glm::normalize(t.lights[l].position - x));
        if (d <= 0.0f || !visible(maps[l], b, x, nrm, o, t.lights[l].position)) continue;
        for (int c = 0; c < 3; ++c) s[c] += t.lights[l].color[std::size_t(c)] * d;
      }
      for (int c = 0; c < 3; ++c) t.reflectance.v[3 * k + c] = r[c];
      for (int c = 0; c < C; ++c) t.illumination.v[std::size_t(C) * k + c] = s[c];
    }
  }, opt.threads);
  // Normalise: max s = 1.
  const float smax = *std::max_element(t.illumination.v.begin(), t.illumination.v.end());
  const float inv = smax > 0.0f ? 1.0f / smax : 1.0f;
  for (float& v : t.illumination.v) v = smax > 0.0f ? v / smax : v;  // the maximum becomes exactly 1
  for (int c = 0; c < 3; ++c) t.ambient[std::size_t(c)] = ambient[std::size_t(c)] * inv;
  for (TruthLight& l : t.lights)
    for (float& c : l.color) c *= inv;

  t.linear = {t.width, t.height, 3, std::vector<float>(3 * N)};
  t.image.width = t.width;
  t.image.height = t.height;
  t.image.rgb.resize(3 * N);
  for (std::size_t k = 0; k < N; ++k)
    for (int c = 0; c < 3; ++c) {
      const float v = t.reflectance.v[3 * k + c] * t.illumination.at(k, c);
      t.linear.v[3 * k + c] = v;
      t.image.rgb[3 * k + c] = linear_to_srgb(v);
    }
  return t;
}

// ---- Scripted strokes -----------------------------------------------------

namespace {

// splitmix64: the same sequence on every platform.
struct Rng {
  std::uint64_t state;
  explicit Rng(std::uint64_t seed) : state(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }                  // [0, 1)
  std::size_t below(std::size_t n) { return std::size_t(uniform() * double(n)); }  // [0, n)
};

struct Segment {
  Vec2 a, b;
  double width = 7;
};

double point_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double l2 = ab.x * ab.x + ab.y * ab.y;
  double t = l2 > 0 ? ((p.x - a.x) * ab.x + (p.y - a.y) * ab.y) / l2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const double dx = p.x - (a.x + t * ab.x), dy = p.y - (a.y + t * ab.y);
  return std::sqrt(dx * dx + dy * dy);
}

double cross(const Vec2& a, const Vec2& b) { return a.x * b.y - a.y * b.x; }

double segment_distance(const Segment& s, const Segment& t) {
  const Vec2 r = s.b - s.a, q = t.b - t.a;
  const double den = cross(r, q);
  if (den != 0) {
    const double u = cross(t.a - s.a, q) / den, v = cross(t.a - s.a, r) / den;
    if (u >= 0 && u <= 1 && v >= 0 && v <= 1) return 0;
  }
  return std::min({point_segment(s.a, t.a, t.b), point_segment(s.b, t.a, t.b), point_segment(t.a, s.a, s.b),
                   point_segment(t.b, s.a, s.b)});
}

// The pixels whose centres lie within width/2 of the segment (cover_strokes'
// rule for one straight stroke); false when the brush leaves the image.
bool cover(const Segment& s, int W, int H, std::vector<std::uint32_t>& out) {
  out.clear();
  const double r = 0.5 * s.width;
  const double x0 = std::min(s.a.x, s.b.x) - r, x1 = std::max(s.a.x, s.b.x) + r;
  const double y0 = std::min(s.a.y, s.b.y) - r, y1 = std::max(s.a.y, s.b.y) + r;
  if (x0 < 0 || y0 < 0 || x1 > W || y1 > H) return false;
  for (int i = std::max(0, int(std::floor(y0))); i <= std::min(H - 1, int(std::ceil(y1))); ++i)
    for (int j = std::max(0, int(std::floor(x0))); j <= std::min(W - 1, int(std::ceil(x1))); ++j)
      if (point_segment({j + 0.5, i + 0.5}, s.a, s.b) <= r) out.push_back(std::uint32_t(i * W + j));
  return !out.empty();
}

struct Script {
  Script(const TruthScene& scene, int w, int h) : t(scene), W(w), H(h) {}
  const TruthScene& t;
  int W, H;
  double scale = 1;  // lengths and gaps × min(W, H)/600
  std::vector<std::vector<std::uint32_t>> pixels;  // per object
  // Per object: pixels with a 4-neighbour of the same reflectance and s
  // differing by > 0.02 (shading edges), and pixels with a 4-neighbour of
  // another reflectance (> 0.02 in a channel) and s within 0.2 %
  // (reflectance edges): half of the candidate lines are centred there.
  std::vector<std::vector<std::uint32_t>> shading_edges, reflectance_edges;
  std::vector<Segment> placed;
  std::vector<std::uint32_t> px;  // scratch

  float lum(std::size_t k) const {
    const Field& s = t.illumination;
    return s.channels == 1 ? s.v[k] : (s.v[3 * k] + s.v[3 * k + 1] + s.v[3 * k + 2]) / 3.0f;
  }
  bool same_r(std::size_t k, std::size_t l, float tol = 1e-6f) const {
    for (int c = 0; c < 3; ++c)
      if (std::abs(t.reflectance.v[3 * k + c] - t.reflectance.v[3 * l + c]) > tol) return false;
    return true;
  }
  // max over channels of (max s − min s) / max s under the pixels.
  double s_variation(const std::vector<std::uint32_t>& p) const {
    double worst = 0;
    for (int c = 0; c < t.illumination.channels; ++c) {
      float lo = 1e30f, hi = -1e30f;
      for (std::uint32_t k : p) lo = std::min(lo, t.illumination.at(k, c)), hi = std::max(hi, t.illumination.at(k, c));
      worst = std::max(worst, double(hi - lo) / std::max(double(hi), 1e-9));
    }
    return worst;
  }
  bool one_object(const std::vector<std::uint32_t>& p, int o) const {
    for (std::uint32_t k : p)
      if (t.gbuffer.object[k] != o) return false;
    return true;
  }
  bool free_of_others(const Segment& s, double gap) const {
    for (const Segment& q : placed)
      if (segment_distance(s, q) < gap + 0.5 * (s.width + q.width)) return false;
    return true;
  }
  // 5, 7 or 9 px (× scale, at least 3 px).
  double brush(Rng& rng) const { return std::max(3.0, (5 + 2 * double(rng.below(3))) * scale); }
  static Segment around(Vec2 c, double angle, double length, double width) {
    const Vec2 d{0.5 * length * std::cos(angle), 0.5 * length * std::sin(angle)};
    return {c - d, c + d, width};
  }
  Vec2 centre(std::size_t k) const { return {double(k % std::size_t(W)) + 0.5, double(k / std::size_t(W)) + 0.5}; }

  // Fixed illumination on object o: among its 3000 most lit pixels, in order
  // of s down to 90 % of the most lit, the first where a line of the brush
  // in one of 8 directions stays on the object with s within 1 % under it
  // (the direction of least variation), preferring one reflectance under it
  // within 3 % of the most lit. Where there is none (under coloured light every channel peaks at
  // its own place), the line or dot of least variation among the pixels
  // within 5 % of the most lit.
  bool fixed(int o, Rng& rng, Segment& out) {
    const double length = scale * (8 + 8 * rng.uniform()), width = brush(rng);
    std::vector<std::uint32_t> cand = pixels[std::size_t(o)];
    if (cand.size() < 50) return false;
    const std::size_t m = std::min<std::size_t>(cand.size(), 3000);
    std::partial_sort(cand.begin(), cand.begin() + std::ptrdiff_t(m), cand.end(),
                      [&](std::uint32_t a, std::uint32_t b) { return lum(a) > lum(b) || (lum(a) == lum(b) && a < b); });
    const float top = lum(cand[0]);
    bool have = false;
    double fallback = 1e30;
    Segment least;
    for (std::size_t i = 0; i < m; ++i) {
      const std::uint32_t k = cand[i];
      if (lum(k) < (have ? 0.97f : 0.9f) * top) break;
      double best = 1e30;
      Segment bs;
      bool uniform = false;
      for (int d = 0; d <= 8; ++d) {  // d = 8: a dot
        const Segment s = around(centre(k), std::numbers::pi * d / 8, d < 8 ? length : 0.0, width);
        if (!free_of_others(s, 4 * scale) || !cover(s, W, H, px) || !one_object(px, o)) continue;
        const double v = s_variation(px);
        if (lum(k) >= 0.95f * top && v < fallback) fallback = v, least = s;
        if (d == 8 || v > 0.01 || v >= best) continue;
        best = v;
        bs = s;
        uniform = std::all_of(px.begin(), px.end(), [&](std::uint32_t l) { return same_r(k, l); });
      }
      if (best > 1) continue;
      if (!have) out = bs, have = true;
      if (uniform) {
        out = bs;
        return true;
      }
    }
    if (!have && fallback < 1e30) out = least, have = true;
    return have;
  }

  // A random line on object o: centre among its pixels (or its `edges`),
  // any angle, length in [20, 120] px, brush 5–9 px; `tries` candidates, the best by score
  // (−1: invalid).
  template <class Score>
  bool best_line(int o, const std::vector<std::uint32_t>& edges, Rng& rng, int tries, Score score, Segment& out) {
    const auto& p = pixels[std::size_t(o)];
    if (p.size() < 200) return false;
    double best = -1;
    for (int n = 0; n < tries; ++n) {
      const bool edge = rng.uniform() < 0.5 && !edges.empty();
      const std::uint32_t k = edge ? edges[rng.below(edges.size())] : p[rng.below(p.size())];
      const Segment s = around(centre(k), std::numbers::pi * rng.uniform(), scale * (20 + 100 * rng.uniform()),
                               brush(rng));
      if (!free_of_others(s, 12 * scale) || !cover(s, W, H, px)) continue;
      const double v = score(k, s, px);
      if (v > best) best = v, out = s;
    }
    return best >= 0;
  }

  // Constant reflectance: one reflectance (the centre's) under the brush;
  // score: the range of s under it, at least 0.02.
  bool reflectance(int o, Rng& rng, Segment& out) {
    return best_line(o, shading_edges[std::size_t(o)], rng, 600, [&](std::uint32_t k, const Segment& s, const std::vector<std::uint32_t>& p) {
      for (std::uint32_t l : p)
        if (!same_r(k, l)) return -1.0;
      float lo = 1e30f, hi = -1e30f;
      for (std::uint32_t l : p) lo = std::min(lo, lum(l)), hi = std::max(hi, lum(l));
      const double range = hi - lo;
      return range < 0.02 ? -1.0 : range + 1e-5 * glm::length(glm::dvec2(s.b.x - s.a.x, s.b.y - s.a.y));
    }, out);
  }

  // Constant illumination: s within 1 % under the brush; score: the
  // reflectance changes (> 0.02 in a channel) along the centre line, at
  // least 1.
  bool illumination(int o, Rng& rng, Segment& out) {
    return best_line(o, reflectance_edges[std::size_t(o)], rng, 600, [&](std::uint32_t, const Segment& s, const std::vector<std::uint32_t>& p) {
      if (s_variation(p) > 0.01) return -1.0;
      const double len = glm::length(glm::dvec2(s.b.x - s.a.x, s.b.y - s.a.y));
      int changes = 0;
      std::size_t prev = 0;
      for (int i = 0; i <= int(len); ++i) {
        const double u = len > 0 ? i / len : 0;
        const std::size_t k = std::size_t(int(s.a.y + u * (s.b.y - s.a.y))) * std::size_t(W) +
                              std::size_t(int(s.a.x + u * (s.b.x - s.a.x)));
        if (i > 0 && !same_r(k, prev, 0.02f)) ++changes;
        prev = k;
      }
      return changes < 1 ? -1.0 : changes + 1e-5 * len;
    }, out);
  }
};

std::array<float, 3> group_colour(StrokeKind kind, int index) {
  const float v = float(4 * (index % 60)) / 255.0f;
  switch (kind) {
    case StrokeKind::FixedIllumination: return {1.0f, 1.0f, 1.0f - v};
    case StrokeKind::ConstantReflectance: return {v, 0.5f * v, 1.0f};
    case StrokeKind::ConstantIllumination: return {1.0f, v, 0.5f * v};
  }
  return {0, 0, 0};
}

}  // namespace

StrokeSet scripted_strokes(const TruthScene& t, const ScriptOptions& opt) {
  Script sc(t, t.width, t.height);
  sc.scale = std::max(0.25, std::min(t.width, t.height) / 600.0);
  const std::size_t objs = t.scene.objects.size();
  sc.pixels.resize(objs);
  sc.shading_edges.resize(objs);
  sc.reflectance_edges.resize(objs);
  const auto W = std::size_t(t.width), H = std::size_t(t.height);
  for (std::size_t k = 0; k < W * H; ++k) {
    const int o = t.gbuffer.object[k];
    if (o < 0) continue;
    sc.pixels[std::size_t(o)].push_back(std::uint32_t(k));
    bool shading = false, refl = false;
    for (const std::size_t l : {k + 1, k + W}) {
      if ((l == k + 1 && (k + 1) % W == 0) || l >= W * H || t.gbuffer.object[l] != o) continue;
      const float ds = std::abs(sc.lum(k) - sc.lum(l));
      if (sc.same_r(k, l)) shading |= ds > 0.02f;
      else refl |= !sc.same_r(k, l, 0.02f) && ds <= 0.002f * std::max(sc.lum(k), sc.lum(l));
    }
    if (shading) sc.shading_edges[std::size_t(o)].push_back(std::uint32_t(k));
    if (refl) sc.reflectance_edges[std::size_t(o)].push_back(std::uint32_t(k));
  }
  const int objects = int(t.scene.objects.size());
  Rng rng(opt.seed);
  struct Placed {
    StrokeKind kind;
    Segment seg;
  };
  std::vector<Placed> script;
  const auto total = std::size_t(std::max(opt.strokes, 0));
  for (int o = 0; o < objects && script.size() < total; ++o) {
    Segment s;
    if (sc.fixed(o, rng, s)) script.push_back({StrokeKind::FixedIllumination, s}), sc.placed.push_back(s);
  }
  // Then R and S strokes alternately, each kind visiting the objects in turn
  // (an object where none fits is left out for that kind from then on).
  int next[2] = {0, 0};
  std::vector<char> out[2] = {std::vector<char>(objs, 0), std::vector<char>(objs, 0)};
  for (int kind = 0, failed = 0; script.size() < total && failed < 2; kind ^= 1) {
    bool ok = false;
    for (int tried = 0; tried < objects && !ok; ++tried) {
      const int o = next[kind]++ % objects;
      if (out[kind][std::size_t(o)]) continue;
      Segment s;
      ok = kind == 0 ? sc.reflectance(o, rng, s) : sc.illumination(o, rng, s);
      if (ok) {
        script.push_back({kind == 0 ? StrokeKind::ConstantReflectance : StrokeKind::ConstantIllumination, s});
        sc.placed.push_back(s);
      } else {
        out[kind][std::size_t(o)] = 1;
      }
    }
    failed = ok ? 0 : failed + 1;
  }

  StrokeSet set;
  set.width = t.width;
  set.height = t.height;
  Rng prng(opt.perturb_seed);
  const std::size_t count = opt.count > 0 ? std::min(script.size(), std::size_t(opt.count)) : script.size();
  int shared_one = -1;
  for (std::size_t i = 0; i < count; ++i) {
    const double u1 = prng.uniform(), u2 = prng.uniform(), u3 = prng.uniform();
    Segment s = script[i].seg;
    const Vec2 off{opt.move * std::sqrt(u1) * std::cos(2 * std::numbers::pi * u2),
                   opt.move * std::sqrt(u1) * std::sin(2 * std::numbers::pi * u2)};
    Stroke st;
    st.kind = script[i].kind;
    st.width = s.width;
    StrokeGroup g;
    g.kind = st.kind;
    g.color = group_colour(st.kind, int(i));
    if (st.kind == StrokeKind::FixedIllumination) {
      // The value: the mean ground truth under the stroke where it was placed.
      std::vector<std::uint32_t> p;
      cover(s, t.width, t.height, p);
      for (int c = 0; c < 3; ++c) {
        double sum = 0;
        for (std::uint32_t k : p) sum += t.illumination.at(k, c);
        g.value[std::size_t(c)] = float(sum / double(p.size()) * (1.0 + opt.value_error * (2 * u3 - 1)));
      }
      if (opt.values_one) g.value = {1, 1, 1}, g.color = {1, 1, 1};
    }
    st.polylines = {s.a == s.b ? std::vector<Vec2>{s.a + off} : std::vector<Vec2>{s.a + off, s.b + off}};
    if (opt.values_one && st.kind == StrokeKind::FixedIllumination && shared_one >= 0) {
      st.group = shared_one;
    } else {
      st.group = int(set.groups.size());
      if (opt.values_one && st.kind == StrokeKind::FixedIllumination) shared_one = st.group;
      set.groups.push_back(g);
    }
    set.strokes.push_back(std::move(st));
  }
  return set;
}

// ---- Measures -------------------------------------------------------------

namespace {
Status same_size(const Field& a, const Field& b, const char* what) {
  const auto n = [](const Field& f) { return std::size_t(f.width) * std::size_t(f.height) * std::size_t(f.channels); };
  if (a.width != b.width || a.height != b.height || a.width <= 0 || a.height <= 0 || n(a) != a.v.size() ||
      n(b) != b.v.size() || (a.channels != 1 && a.channels != 3) || (b.channels != 1 && b.channels != 3))
    return make_error(ErrorCode::Argument, std::string(what) + ": fields of different sizes");
  return Ok{};
}
}  // namespace

Result<double> per_pixel_error(const Field& e, const Field& g) {
  if (auto s = same_size(e, g, "per_pixel_error"); !s) return s.error();
  const int C = std::max(e.channels, g.channels);
  const std::size_t N = std::size_t(e.width) * std::size_t(e.height);
  double sum = 0;
  for (std::size_t k = 0; k < N; ++k)
    for (int c = 0; c < C; ++c) sum += std::abs(double(e.at(k, c)) - double(g.at(k, c)));
  return 100.0 * sum / (double(N) * C);
}

Result<double> lmse(const Field& e, const Field& g, int window, int step) {
  if (auto s = same_size(e, g, "lmse"); !s) return s.error();
  if (window < 1 || step < 1 || window > e.width || window > e.height)
    return make_error(ErrorCode::Argument, "lmse: window outside [1, image size] or step < 1");
  const int C = std::max(e.channels, g.channels), W = e.width;
  double ssq = 0, total = 0;
  for (int i0 = 0; i0 + window <= e.height; i0 += step)
    for (int j0 = 0; j0 + window <= W; j0 += step)
      for (int c = 0; c < C; ++c) {
        double ee = 0, eg = 0, gg = 0;
        for (int i = i0; i < i0 + window; ++i)
          for (int j = j0; j < j0 + window; ++j) {
            const std::size_t k = std::size_t(i) * std::size_t(W) + std::size_t(j);
            const double x = e.at(k, c), y = g.at(k, c);
            ee += x * x, eg += x * y, gg += y * y;
          }
        const double alpha = ee > 1e-5 ? eg / ee : 0.0;
        ssq += gg - 2 * alpha * eg + alpha * alpha * ee;  // Σ (g − αe)²
        total += gg;
      }
  return total > 0 ? ssq / total : 0.0;
}

Field linear_field(const Image& image) {
  Field f{image.width, image.height, 3, std::vector<float>(image.rgb.size())};
  for (std::size_t i = 0; i < image.rgb.size(); ++i) f.v[i] = srgb_to_linear(image.rgb[i]);
  return f;
}

Field reflectance_of(const Field& linear, const Field& s) {
  Field r{linear.width, linear.height, 3, std::vector<float>(linear.v.size())};
  for (std::size_t k = 0; k < r.v.size() / 3; ++k)
    for (int c = 0; c < 3; ++c) r.v[3 * k + c] = linear.v[3 * k + c] / std::max(s.at(k, c), 1e-4f);
  return r;
}

Image field_image(const Field& f, float gain) {
  Image im;
  im.width = f.width;
  im.height = f.height;
  const std::size_t N = std::size_t(f.width) * std::size_t(f.height);
  im.rgb.resize(3 * N);
  for (std::size_t k = 0; k < N; ++k)
    for (int c = 0; c < 3; ++c) im.rgb[3 * k + c] = linear_to_srgb(gain * f.at(k, c));
  return im;
}

// ---- Baselines ------------------------------------------------------------

namespace {

// (pixel, stroke value) for every pixel of every fixed-illumination group.
Result<std::vector<std::pair<std::uint32_t, std::array<float, 3>>>> fixed_pixels(const Image& image,
                                                                                const StrokeSet& strokes,
                                                                                const StrokeCoverage& cov) {
  const std::size_t n = std::size_t(std::max(image.width, 0)) * std::size_t(std::max(image.height, 0));
  if (n == 0 || image.rgb.size() != 3 * n) return make_error(ErrorCode::Argument, "baseline: empty image");
  if (cov.pixels.size() != strokes.groups.size())
    return make_error(ErrorCode::Argument, "baseline: the coverage is not of these strokes");
  std::vector<std::pair<std::uint32_t, std::array<float, 3>>> out;
  for (std::size_t g = 0; g < strokes.groups.size(); ++g)
    if (strokes.groups[g].kind == StrokeKind::FixedIllumination)
      for (std::uint32_t k : cov.pixels[g]) {
        if (k >= n) return make_error(ErrorCode::Argument, "baseline: a covered pixel outside the image");
        out.push_back({k, strokes.groups[g].value});
      }
  return out;
}

float luminance(const float* rgb) { return 0.2126f * rgb[0] + 0.7152f * rgb[1] + 0.0722f * rgb[2]; }

}  // namespace

Result<Field> luminance_illumination(const Image& image, const StrokeSet& strokes, const StrokeCoverage& coverage,
                                     bool colored) {
  auto fixed = fixed_pixels(image, strokes, coverage);
  if (!fixed) return fixed.error();
  const Field lin = linear_field(image);
  const std::size_t N = lin.v.size() / 3;
  std::vector<float> y(N);
  for (std::size_t k = 0; k < N; ++k) y[k] = luminance(&lin.v[3 * k]);
  const int C = colored ? 3 : 1;
  double gain[3] = {1, 1, 1};
  if (!fixed->empty()) {
    double yy = 0, yt[3] = {0, 0, 0};
    for (const auto& [k, t] : *fixed) {
      yy += double(y[k]) * y[k];
      const double tm = (double(t[0]) + t[1] + t[2]) / 3.0;
      for (int c = 0; c < 3; ++c) yt[c] += double(y[k]) * (colored ? t[std::size_t(c)] : tm);
    }
    if (yy > 0)
      for (int c = 0; c < 3; ++c) gain[c] = yt[c] / yy;
  }
  Field s{lin.width, lin.height, C, std::vector<float>(std::size_t(C) * N)};
  for (std::size_t k = 0; k < N; ++k)
    for (int c = 0; c < C; ++c) s.v[std::size_t(C) * k + c] = float(gain[c] * y[k]);
  return s;
}

Result<Field> retinex_illumination(const Image& image, const StrokeSet& strokes, const StrokeCoverage& coverage,
                                   const RetinexOptions& opt) {
  auto fixed = fixed_pixels(image, strokes, coverage);
  if (!fixed) return fixed.error();
  const Field lin = linear_field(image);
  const int W = lin.width, H = lin.height;
  const std::size_t N = lin.v.size() / 3;
  constexpr float tiny = 1e-6f;
  std::vector<float> logv(3 * N), chroma(3 * N);
  for (std::size_t k = 0; k < N; ++k) {
    const float* p = &lin.v[3 * k];
    const float sum = std::max(p[0], 0.0f) + std::max(p[1], 0.0f) + std::max(p[2], 0.0f);
    const float y = std::log(std::max(luminance(p), tiny));
    for (int c = 0; c < 3; ++c) {
      chroma[3 * k + c] = sum > 0 ? std::max(p[c], 0.0f) / sum : 1.0f / 3.0f;
      logv[3 * k + c] = opt.colored ? std::log(std::max(p[c], tiny)) : y;
    }
  }
  const auto illum_link = [&](std::size_t a, std::size_t b) {
    double d2 = 0;
    for (int c = 0; c < 3; ++c) d2 += double(chroma[3 * a + c] - chroma[3 * b + c]) * (chroma[3 * a + c] - chroma[3 * b + c]);
    return std::sqrt(d2) <= opt.threshold;
  };
  std::vector<float> gx(3 * N, 0.0f), gy(3 * N, 0.0f);
  for (int i = 0; i < H; ++i)
    for (int j = 0; j < W; ++j) {
      const std::size_t k = std::size_t(i) * std::size_t(W) + std::size_t(j);
      if (j + 1 < W && illum_link(k, k + 1))
        for (int c = 0; c < 3; ++c) gx[3 * k + c] = logv[3 * (k + 1) + c] - logv[3 * k + c];
      if (i + 1 < H && illum_link(k, k + std::size_t(W)))
        for (int c = 0; c < 3; ++c) gy[3 * k + c] = logv[3 * (k + std::size_t(W)) + c] - logv[3 * k + c];
    }
  const float mean[3] = {0, 0, 0};
  auto u = solve_poisson(W, H, gx, gy, mean);
  if (!u) return u.error();
  const int C = opt.colored ? 3 : 1;
  Field s{W, H, C, std::vector<float>(std::size_t(C) * N)};
  for (std::size_t k = 0; k < N; ++k)
    for (int c = 0; c < C; ++c) s.v[std::size_t(C) * k + c] = u->rgb[3 * k + c];  // log s, before the scale
  double logk[3] = {0, 0, 0};
  if (!fixed->empty()) {
    for (const auto& [k, t] : *fixed) {
      const double tm = (double(t[0]) + t[1] + t[2]) / 3.0;
      for (int c = 0; c < C; ++c)
        logk[c] += std::log(std::max(opt.colored ? double(t[std::size_t(c)]) : tm, 1e-9)) - s.v[std::size_t(C) * k + c];
    }
    for (double& v : logk) v /= double(fixed->size());
  } else {
    const float top = *std::max_element(s.v.begin(), s.v.end());
    for (double& v : logk) v = -top;
  }
  for (std::size_t k = 0; k < N; ++k)
    for (int c = 0; c < C; ++c) s.v[std::size_t(C) * k + c] = float(std::exp(s.v[std::size_t(C) * k + c] + logk[c]));
  return s;
}

}  // namespace dcurves::bench
