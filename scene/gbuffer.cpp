// SPDX-License-Identifier: GPL-3.0-or-later
// The G-buffer rasterizer (include/dcurves/scene/gbuffer.h; thesis Part III
// ch. 5 §2.3).
//
// Stages.
//  1. Setup (in scene order): each object's vertices to view space (model,
//     then camera.view()) and, in front of the near plane, to the screen as
//     project() does (f = 1/tan(fov_y/2)); its vertex normals to world space
//     (the inverse transpose of the model). Each triangle is clipped against
//     the near plane z_cam = near in view space (Sutherland–Hodgman on one
//     plane: 0, 1 or 2 triangles; attributes linear in view space, a new
//     vertex exactly on the plane), stored as a record in scratch_ and binned
//     into the bands of kBand rows its pixel-centre bounding box meets.
//  2. Visibility (parallel over bands): a band's triangles in record order.
//     Edge functions in double, each edge evaluated in one canonical
//     direction so the two triangles that share it see the same value, ties
//     by the top-left rule; per row the covered centres form an interval,
//     found exactly (narrow_span). The depth test on 1/z_cam (affine on
//     screen) keeps the largest, i.e. the smallest z_cam; strictly, so ties
//     keep the earlier record: the earlier object, then triangle. The buffer
//     holds 1/z_cam and the winning record's number meanwhile.
//  3. Resolve (same band task): per covered pixel, z_cam and the
//     perspective-correct texcoord and normal of its record (a/z_cam and
//     1/z_cam are affine on screen: a = (a/z)(p) / (1/z)(p)).
// Bands are independent and each runs in a fixed order, so the result does not
// depend on the thread count.
#include <dcurves/core/parallel.h>
#include <dcurves/scene/gbuffer.h>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/mat3x3.hpp>
#include <glm/trigonometric.hpp>
#include <glm/vec4.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <new>
#include <string>

namespace dcurves::scene {
namespace {

constexpr int kBand = 16;  // rows per band
constexpr int kSmall = 8;  // bounding boxes narrower than this: test each centre (else: spans)
// A record: per vertex (screen x, y, 1/z_cam, texcoord, world normal), then the
// world face normal.
constexpr std::size_t kVert = 9, kFace = 3 * kVert, kRec = kFace + 3;

// A vertex during clipping: view-space position, texcoord, world normal.
struct ClipVert {
  glm::vec3 p, tex, nrm;
};
ClipVert lerp(const ClipVert& a, const ClipVert& b, float t) {
  return {a.p + t * (b.p - a.p), a.tex + t * (b.tex - a.tex), a.nrm + t * (b.nrm - a.nrm)};
}

// A vertex on screen: pixel position, camera depth and its inverse.
struct Screen {
  float x = 0, y = 0, z = 0, iz = 0;
};

// Object and pixel-centre bounding box (rows i0..i1, columns j0..j1) of a record.
struct Meta {
  std::int32_t object, i0, i1, j0, j1;
};

// An edge function E(p) = d × (p − u) in a canonical direction: u is the
// lexicographically smaller endpoint, d = v − u. g = ±1 orients it so that
// g·E > 0 inside the triangle; `tie`: a centre on the edge (E = 0) is inside
// (top-left rule, y down: the inward normal g·(−dy, dx) points right, or down
// on a horizontal edge). The neighbour across the edge sees the same E and
// the opposite g, so exactly one of the two covers such a centre.
struct Edge {
  double ux, uy, dx, dy, g;
  bool tie;
  double row(double py) const { return dx * (py - uy); }
  double at(double row, double px) const { return g * (row - dy * (px - ux)); }
  bool inside(double e) const { return (e > 0.0) | ((e == 0.0) & tie); }  // branch-free
};
Edge make_edge(float ax, float ay, float bx, float by, double orientation) {
  const bool fwd = ax < bx || (ax == bx && ay < by);
  Edge e;
  e.ux = fwd ? ax : bx;
  e.uy = fwd ? ay : by;
  e.dx = double(fwd ? bx : ax) - e.ux;
  e.dy = double(fwd ? by : ay) - e.uy;
  e.g = fwd ? orientation : -orientation;
  const double nx = -e.g * e.dy, ny = e.g * e.dx;
  e.tie = nx > 0.0 || (nx == 0.0 && ny > 0.0);
  return e;
}

// Twice the signed screen area, (b − a) × (c − a); exactly 0 when two vertices coincide.
double area2(const float* x, const float* y) {
  return (double(x[1]) - x[0]) * (double(y[2]) - y[0]) - (double(y[1]) - y[0]) * (double(x[2]) - x[0]);
}

// An attribute affine on screen, anchored at vertex 0: q(p) = q0 + gx·(px − x0) + gy·(py − y0).
struct Plane {
  double q0, x0, y0, gx, gy;
  double row(double py) const { return q0 + gy * (py - y0); }
  double at(double row, double px) const { return row + gx * (px - x0); }
};
// The plane through (x_k, y_k, q_k); a2 = area2(x, y) != 0.
Plane plane(const float* x, const float* y, double q0, double q1, double q2, double a2) {
  const double x1 = double(x[1]) - x[0], y1 = double(y[1]) - y[0], x2 = double(x[2]) - x[0], y2 = double(y[2]) - y[0];
  return {q0, x[0], y[0], ((q1 - q0) * y2 - (q2 - q0) * y1) / a2, ((q2 - q0) * x1 - (q1 - q0) * x2) / a2};
}

// Narrows [lo, hi] to the columns j in [j0, j1] whose centres pass edge e on a
// row (`row` = e.row(py)). Each rounded step of e.at is monotone in px, so
// these columns form an interval: found from the estimated crossing
// px = ux + row/dy, then corrected with the exact test, so the span is
// exactly the set of centres that pass it.
void narrow_span(const Edge& e, double row, int j0, int j1, int& lo, int& hi) {
  auto in = [&](int j) { return e.inside(e.at(row, j + 0.5)); };
  const double slope = -e.g * e.dy;  // of g·E in px
  if (slope == 0.0) {
    if (!in(j0)) hi = lo - 1;
    return;
  }
  double jc = e.ux + row / e.dy - 0.5;  // the crossing, in columns
  if (!(jc >= j0 - 1.0)) jc = j0 - 1.0;
  if (!(jc <= j1 + 1.0)) jc = j1 + 1.0;
  if (slope > 0.0) {  // inside from some column on
    int l = std::max(int(std::ceil(jc)), j0);
    while (l > j0 && in(l - 1)) --l;
    while (l <= j1 && !in(l)) ++l;
    lo = std::max(lo, l);
  } else {  // inside up to some column
    int h = std::min(int(std::floor(jc)), j1);
    while (h < j1 && in(h + 1)) ++h;
    while (h >= j0 && !in(h)) --h;
    hi = std::min(hi, h);
  }
}

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

Status check_arguments(const Camera& c, int width, int height) {
  if (width < 1 || height < 1 || width > 32768 || height > 32768 ||
      std::int64_t(width) * height > (std::int64_t(1) << 28))
    return make_error(ErrorCode::Argument, "rasterize: size " + std::to_string(width) + "x" + std::to_string(height) +
                                               " outside [1, 32768]^2 or over 2^28 pixels");
  if (!finite(c.eye) || !finite(c.target) || !finite(c.up))
    return make_error(ErrorCode::Argument, "rasterize: the camera's eye, target or up is not finite");
  if (c.eye == c.target) return make_error(ErrorCode::Argument, "rasterize: the camera's eye equals its target");
  if (!(c.fov_y > 0.0f && c.fov_y < 180.0f))
    return make_error(ErrorCode::Argument, "rasterize: fov_y " + message_number(c.fov_y) + " outside (0, 180)");
  if (!(c.near > 0.0f)) return make_error(ErrorCode::Argument, "rasterize: near " + message_number(c.near) + " <= 0");
  if (!(c.far > c.near))
    return make_error(ErrorCode::Argument, "rasterize: far " + message_number(c.far) + " <= near " + message_number(c.near));
  const glm::mat4 v = c.view();
  for (int k = 0; k < 4; ++k)
    if (!finite(glm::vec3(v[k])))
      return make_error(ErrorCode::Argument, "rasterize: the camera's up is zero or parallel to its view direction");
  return Ok{};
}

Status render_impl(const Scene& scene, const Camera& camera, int W, int H, GBuffer& out, const RasterOptions& options,
                   std::vector<float>& rec, RasterStats& stats) {
  if (Status s = check_arguments(camera, W, H); !s) return s;
  ThreadCountScope threads(options.threads);
  for (std::size_t o = 0; o < scene.objects.size(); ++o) {
    const Object& ob = scene.objects[o];
    const std::size_t n = ob.mesh.positions.size();
    const std::string who = "rasterize: object " + std::to_string(o) + (ob.name.empty() ? "" : " (" + ob.name + ")");
    if (!ob.mesh.normals.empty() && ob.mesh.normals.size() != n)
      return make_error(ErrorCode::Invalid, who + ": " + std::to_string(ob.mesh.normals.size()) + " normals for " +
                                                std::to_string(n) + " vertices");
    if (!ob.rest.empty() && ob.rest.size() != n)
      return make_error(ErrorCode::Invalid, who + ": " + std::to_string(ob.rest.size()) + " rest positions for " +
                                                std::to_string(n) + " vertices");
    for (std::size_t t = 0; t < ob.mesh.triangles.size(); ++t) {
      const glm::uvec3& tri = ob.mesh.triangles[t];
      if (tri.x >= n || tri.y >= n || tri.z >= n)
        return make_error(ErrorCode::Invalid, who + ": triangle " + std::to_string(t) + " has a vertex index out of range");
    }
  }

  const glm::mat4 view = camera.view();
  const glm::mat3 to_world = glm::transpose(glm::mat3(view));  // view → world rotation
  const float f = 1.0f / std::tan(glm::radians(camera.fov_y) * 0.5f);
  const float aspect = float(W) / float(H);
  const float near = camera.near, far = camera.far;
  // project(): x = ½(f/aspect · x_view / z_cam + 1)·W, y = ½(1 − f · y_view / z_cam)·H.
  const float fx = f / aspect;
  auto to_screen = [&](const glm::vec3& p) {
    const float z = -p.z;
    return Screen{0.5f * (fx * p.x / z + 1.0f) * float(W), 0.5f * (1.0f - f * p.y / z) * float(H), z, 1.0f / z};
  };

  // 1. Setup.
  rec.clear();
  std::vector<Meta> meta;
  // A triangle to a record, unless it is beyond `far`, covers no pixel centre's
  // bounding box or has no area on screen.
  auto emit = [&](const Screen* sv[3], const glm::vec3* tex[3], const glm::vec3* nrm[3], const glm::vec3& face,
                  std::size_t o) {
    ++stats.triangles_in;
    if (sv[0]->z > far && sv[1]->z > far && sv[2]->z > far) return true;
    const float x[3] = {sv[0]->x, sv[1]->x, sv[2]->x}, y[3] = {sv[0]->y, sv[1]->y, sv[2]->y};
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(x[k]) || !std::isfinite(y[k])) return true;
    if (area2(x, y) == 0.0) return true;
    // Pixel centres (j + ½, i + ½) inside the bounding box.
    const double j0 = std::max(std::ceil(double(std::min({x[0], x[1], x[2]})) - 0.5), 0.0);
    const double j1 = std::min(std::floor(double(std::max({x[0], x[1], x[2]})) - 0.5), double(W - 1));
    const double i0 = std::max(std::ceil(double(std::min({y[0], y[1], y[2]})) - 0.5), 0.0);
    const double i1 = std::min(std::floor(double(std::max({y[0], y[1], y[2]})) - 0.5), double(H - 1));
    if (j0 > j1 || i0 > i1) return true;
    if (meta.size() >= std::size_t(std::numeric_limits<std::int32_t>::max())) return false;
    meta.push_back({std::int32_t(o), int(i0), int(i1), int(j0), int(j1)});
    const std::size_t r = rec.size();
    rec.resize(r + kRec);
    float* v = &rec[r];
    for (int k = 0; k < 3; ++k, v += kVert) {
      v[0] = x[k], v[1] = y[k], v[2] = sv[k]->iz;
      for (int a = 0; a < 3; ++a) v[3 + a] = (*tex[k])[a], v[6 + a] = (*nrm[k])[a];
    }
    for (int a = 0; a < 3; ++a) v[a] = face[a];
    return true;
  };
  std::vector<glm::vec3> vp, vn;  // one object's view positions and world normals
  std::vector<Screen> vs;         // and screen positions (where z_cam >= near)
  for (std::size_t o = 0; o < scene.objects.size(); ++o) {
    const Object& ob = scene.objects[o];
    const TriangleMesh& m = ob.mesh;
    const glm::mat4 mv = view * ob.model;
    const glm::mat3 nm = glm::inverseTranspose(glm::mat3(ob.model));
    const bool smooth = options.smooth_normals && !m.normals.empty();
    const std::size_t n = m.positions.size();
    vp.resize(n);
    vs.resize(n);
    vn.resize(smooth ? n : 0);
    std::atomic<bool> bad{false};
    parallel_for(n, 1 << 14, [&](std::size_t b, std::size_t e) {
      for (std::size_t v = b; v < e; ++v) {
        vp[v] = glm::vec3(mv * glm::vec4(m.positions[v], 1.0f));
        if (!finite(vp[v])) bad.store(true, std::memory_order_relaxed);
        if (-vp[v].z >= near) vs[v] = to_screen(vp[v]);
        if (smooth) vn[v] = nm * m.normals[v];
      }
    });
    if (bad.load())
      for (std::size_t v = 0; v < n; ++v)
        if (!finite(vp[v]))
          return make_error(ErrorCode::Invalid, "rasterize: object " + std::to_string(o) +
                                                    (ob.name.empty() ? "" : " (" + ob.name + ")") + ": vertex " +
                                                    std::to_string(v) + " is not finite after transformation");
    const std::vector<glm::vec3>& tex = ob.rest.empty() ? m.positions : ob.rest;

    for (const glm::uvec3& t : m.triangles) {
      const bool front[3] = {-vp[t.x].z >= near, -vp[t.y].z >= near, -vp[t.z].z >= near};
      if (!front[0] && !front[1] && !front[2]) continue;
      const glm::vec3 face = to_world * glm::cross(vp[t.y] - vp[t.x], vp[t.z] - vp[t.x]);
      if (front[0] && front[1] && front[2]) {
        const Screen* sv[3] = {&vs[t.x], &vs[t.y], &vs[t.z]};
        const glm::vec3* tx[3] = {&tex[t.x], &tex[t.y], &tex[t.z]};
        const glm::vec3* nr[3] = {smooth ? &vn[t.x] : &face, smooth ? &vn[t.y] : &face, smooth ? &vn[t.z] : &face};
        if (!emit(sv, tx, nr, face, o)) return make_error(ErrorCode::Memory, "rasterize: over 2^31 triangles");
        continue;
      }
      // Sutherland–Hodgman against z_cam = −z_view >= near.
      ClipVert poly[4];
      int np = 0;
      for (int k = 0; k < 3; ++k) {
        const unsigned ia = t[k], ib = t[(k + 1) % 3];
        const ClipVert a{vp[ia], tex[ia], smooth ? vn[ia] : face}, b{vp[ib], tex[ib], smooth ? vn[ib] : face};
        if (front[k]) poly[np++] = a;
        if (front[k] != front[(k + 1) % 3]) {
          poly[np] = lerp(a, b, (near + a.p.z) / (a.p.z - b.p.z));
          poly[np++].p.z = -near;
        }
      }
      Screen ps[4];
      for (int k = 0; k < np; ++k) ps[k] = to_screen(poly[k].p);
      for (int q = 1; q + 1 < np; ++q) {
        const Screen* sv[3] = {&ps[0], &ps[q], &ps[q + 1]};
        const glm::vec3* tx[3] = {&poly[0].tex, &poly[q].tex, &poly[q + 1].tex};
        const glm::vec3* nr[3] = {&poly[0].nrm, &poly[q].nrm, &poly[q + 1].nrm};
        if (!emit(sv, tx, nr, face, o)) return make_error(ErrorCode::Memory, "rasterize: over 2^31 triangles");
      }
    }
  }

  // Bins: the records of band b are entry[first[b] .. first[b+1]), in record order.
  const std::size_t bands = std::size_t((H + kBand - 1) / kBand);
  std::vector<std::uint32_t> first(bands + 1, 0), entry;
  for (const Meta& m : meta)
    for (int b = m.i0 / kBand; b <= m.i1 / kBand; ++b) ++first[std::size_t(b) + 1];
  for (std::size_t b = 0; b < bands; ++b) first[b + 1] += first[b];
  entry.resize(first[bands]);
  {
    std::vector<std::uint32_t> fill(first.begin(), first.end() - 1);
    for (std::size_t t = 0; t < meta.size(); ++t)
      for (int b = meta[t].i0 / kBand; b <= meta[t].i1 / kBand; ++b) entry[fill[std::size_t(b)]++] = std::uint32_t(t);
  }

  const std::size_t N = std::size_t(W) * std::size_t(H);
  out.width = W;
  out.height = H;
  out.depth.resize(N);
  out.texcoord.resize(N);
  out.normal.resize(N);
  out.object.resize(N);
  std::vector<std::uint8_t> drawn(meta.size(), 0);
  std::vector<std::size_t> fragments(bands, 0);
  const double inv_far = 1.0 / double(far);  // 1/z_cam >= inv_far: not beyond far

  parallel_for(bands, 1, [&](std::size_t b0, std::size_t b1) {
    for (std::size_t b = b0; b < b1; ++b) {
      const int r0 = int(b) * kBand, r1 = std::min(r0 + kBand, H);
      const std::size_t k0 = std::size_t(r0) * W, k1 = std::size_t(r1) * W;
      std::fill(out.depth.begin() + k0, out.depth.begin() + k1, 0.0f);  // 1/z_cam: nothing yet
      std::fill(out.object.begin() + k0, out.object.begin() + k1, -1);

      // 2. Visibility.
      std::size_t frags = 0;
      for (std::uint32_t e = first[b]; e < first[b + 1]; ++e) {
        const std::uint32_t t = entry[e];
        const float* r = &rec[std::size_t(t) * kRec];
        const float x[3] = {r[0], r[kVert], r[2 * kVert]}, y[3] = {r[1], r[kVert + 1], r[2 * kVert + 1]};
        const double a2 = area2(x, y);
        Edge ed[3];  // edge k: from vertex k+1 to vertex k+2
        for (int k = 0; k < 3; ++k)
          ed[k] = make_edge(x[(k + 1) % 3], y[(k + 1) % 3], x[(k + 2) % 3], y[(k + 2) % 3], a2 > 0.0 ? 1.0 : -1.0);
        const Plane iz = plane(x, y, r[2], r[kVert + 2], r[2 * kVert + 2], a2);
        const Meta& m = meta[t];
        const bool small = m.j1 - m.j0 < kSmall;
        std::size_t count = 0;
        for (int i = std::max(m.i0, r0); i <= std::min(m.i1, r1 - 1); ++i) {
          const double py = i + 0.5, q[3] = {ed[0].row(py), ed[1].row(py), ed[2].row(py)};
          int lo = m.j0, hi = m.j1;
          if (!small)
            for (int k = 0; k < 3 && lo <= hi; ++k) narrow_span(ed[k], q[k], m.j0, m.j1, lo, hi);
          float* depth = &out.depth[std::size_t(i) * W];
          std::int32_t* id = &out.object[std::size_t(i) * W];
          const double c = iz.row(py);
          for (int j = lo; j <= hi; ++j) {
            const double px = j + 0.5;
            // All three edge tests, without branches between them.
            if (small && (int(ed[0].inside(ed[0].at(q[0], px))) & int(ed[1].inside(ed[1].at(q[1], px))) &
                          int(ed[2].inside(ed[2].at(q[2], px)))) == 0)
              continue;
            const double w = iz.at(c, px);
            if (!(w >= inv_far)) continue;
            ++count;
            if (float(w) > depth[j]) {
              depth[j] = float(w);
              id[j] = std::int32_t(t);
            }
          }
        }
        if (count > 0) std::atomic_ref<std::uint8_t>(drawn[t]).store(1, std::memory_order_relaxed);
        frags += count;
      }
      fragments[b] = frags;

      // 3. Resolve: planes of 1/z, texcoord/z and normal/z of the record `cached`,
      // anchored at its vertex 0; the normal normalised, then turned to face the camera.
      std::int32_t cached = -1;
      double x0 = 0, y0 = 0, q0[7] = {}, gx[7] = {}, gy[7] = {};
      const glm::vec3 ray_dx = to_world[0] * (2.0f * aspect / (f * float(W)));
      for (int i = r0; i < r1; ++i) {
        const double py = i + 0.5;
        const glm::vec3 ray0 = to_world * glm::vec3((1.0f / float(W) - 1.0f) * aspect / f,
                                                    (1.0f - 2.0f * float(py) / float(H)) / f, -1.0f);
        for (int j = 0; j < W; ++j) {
          const std::size_t k = std::size_t(i) * W + j;
          const std::int32_t t = out.object[k];
          if (t < 0) {
            out.depth[k] = std::numeric_limits<float>::infinity();
            out.texcoord[k] = out.normal[k] = glm::vec3(0.0f);
            continue;
          }
          const float* r = &rec[std::size_t(t) * kRec];
          if (t != cached) {
            cached = t;
            x0 = r[0], y0 = r[1];
            const double x1 = r[kVert] - x0, y1 = r[kVert + 1] - y0, x2 = r[2 * kVert] - x0, y2 = r[2 * kVert + 1] - y0;
            const double inv = 1.0 / (x1 * y2 - y1 * x2);
            for (int a = 0; a < 7; ++a) {
              const int c = a == 0 ? 2 : a + 2;  // 1/z, then texcoord and normal (times 1/z)
              const double v0 = a == 0 ? r[2] : double(r[c]) * r[2];
              const double v1 = a == 0 ? r[kVert + 2] : double(r[kVert + c]) * r[kVert + 2];
              const double v2 = a == 0 ? r[2 * kVert + 2] : double(r[2 * kVert + c]) * r[2 * kVert + 2];
              q0[a] = v0;
              gx[a] = ((v1 - v0) * y2 - (v2 - v0) * y1) * inv;
              gy[a] = ((v2 - v0) * x1 - (v1 - v0) * x2) * inv;
            }
          }
          const double dx = j + 0.5 - x0, dy = py - y0;
          double v[7];
          for (int a = 0; a < 7; ++a) v[a] = q0[a] + gx[a] * dx + gy[a] * dy;
          const double z = 1.0 / v[0];
          glm::vec3 n{float(v[4] * z), float(v[5] * z), float(v[6] * z)};
          const float len = glm::length(n);
          n = std::isfinite(len) && len > 0.0f ? n / len : glm::normalize(glm::vec3(r[kFace], r[kFace + 1], r[kFace + 2]));
          // Face the camera: eye − p is along −(the world ray of the pixel centre).
          out.normal[k] = glm::dot(n, ray0 + float(j) * ray_dx) > 0.0f ? -n : n;
          out.texcoord[k] = glm::vec3(float(v[1] * z), float(v[2] * z), float(v[3] * z));
          out.depth[k] = float(std::max(z, double(near)));
          out.object[k] = meta[std::size_t(t)].object;
        }
      }
    }
  });

  stats.triangles_drawn = std::size_t(std::count(drawn.begin(), drawn.end(), std::uint8_t(1)));
  for (std::size_t c : fragments) stats.fragments += c;
  return Ok{};
}

}  // namespace

Status Rasterizer::render(const Scene& scene, const Camera& camera, int width, int height, GBuffer& out,
                          const RasterOptions& options) {
  stats_ = {};
  try {
    return render_impl(scene, camera, width, height, out, options, scratch_, stats_);
  } catch (const std::bad_alloc&) {
    return make_error(ErrorCode::Memory, "rasterize: out of memory for " + std::to_string(width) + "x" +
                                             std::to_string(height));
  }
}

Result<GBuffer> rasterize(const Scene& scene, const Camera& camera, int width, int height, const RasterOptions& options) {
  Rasterizer r;
  GBuffer g;
  if (Status s = r.render(scene, camera, width, height, g, options); !s) return s.error();
  return g;
}

}  // namespace dcurves::scene
