// SPDX-License-Identifier: GPL-3.0-or-later
// The mesh of thesis ch. 3 §5.2: a CGAL constrained Delaunay triangulation of
// the canvas with every curve, flattened adaptively, as constraints; Delaunay
// refinement with a size field (fine near curves) and CGAL's angle bound;
// then side duplication of curve vertices and the FEM solve (solve.cpp).
// All of CGAL lives in this file.
//
// Robustness: CGAL's own checks stay on in this file, Release included (no
// measurable cost on fish.xml; CGAL throws CGAL::Failure_exception when one
// fails). The mesh is built with the fast kernel first; where one of its
// approximate constructions breaks a precondition of the mesher (found on a
// 2008 file whose curves cross at many tiny angles: the rounded midpoint of
// a constrained edge lands outside both faces of the edge, and without the
// check the insertion corrupts the triangulation), it is rebuilt with exact
// constructions.
#undef NDEBUG
#undef CGAL_NDEBUG
#include "fem.h"

#include <dcurves/format/geometry.h>

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Constrained_triangulation_face_base_2.h>
#include <CGAL/Constrained_triangulation_plus_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <numeric>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

namespace dcurves {
namespace {

// One triangulation type per kernel: the fast one (exact predicates,
// double constructions; crossing constraints are split at an approximate
// intersection point) and the exact one (exact constructions: intersection
// points, edge midpoints and circumcenters are exact, ~10x slower on the
// peer files). The constraint hierarchy (Constrained_triangulation_plus_2)
// tracks every vertex inserted into a curve (intersections, refinement
// Steiner points), in order along the curve.
template <class K, class Itag>
struct Tri {
  using Vb = CGAL::Triangulation_vertex_base_with_info_2<std::uint32_t, K>;
  using Fbi = CGAL::Triangulation_face_base_with_info_2<std::uint32_t, K>;
  using Fbt = CGAL::Constrained_triangulation_face_base_2<K, Fbi>;
  using Fbc = CGAL::Constrained_Delaunay_triangulation_face_base_2<K, Fbt>;
  using Fb = CGAL::Delaunay_mesh_face_base_2<K, Fbc>;
  using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
  using CDT = CGAL::Constrained_triangulation_plus_2<CGAL::Constrained_Delaunay_triangulation_2<K, Tds, Itag>>;
};
using Fast = Tri<CGAL::Exact_predicates_inexact_constructions_kernel, CGAL::Exact_predicates_tag>::CDT;
using Exact = Tri<CGAL::Exact_predicates_exact_constructions_kernel, CGAL::Exact_intersections_tag>::CDT;

constexpr double kSnap = 1024;           // input points snapped to 1/1024 px
constexpr std::size_t kMaxPoints = 1u << 26;
constexpr double kGrade = 0.5;           // size growth per unit distance
constexpr double kMinEdge = 1.0 / 16;    // no shape refinement below (px)
constexpr double kMinArea = 1e-12;       // slivers below are dropped (px^2)

// A clipped, flattened part of one curve: points with arc-length fractions.
struct Piece {
  std::uint32_t curve = 0;
  std::vector<Vec2> p;
  std::vector<double> s;
  bool free_start = false, free_end = false;  // a true open end of the curve
};

double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }

// The nearest doubles of a (possibly exact) CGAL point.
Vec2 dpoint(const CGAL::Epick::Point_2& p) { return Vec2(p.x(), p.y()); }
Vec2 dpoint(const CGAL::Epeck::Point_2& p) {
  const auto& a = CGAL::approx(p);  // intervals: no exact evaluation
  return Vec2(CGAL::to_double(a.x()), CGAL::to_double(a.y()));
}

// Circumcenter in doubles (non-finite for collinear points).
Vec2 circumcenter(Vec2 a, Vec2 b, Vec2 c) {
  const Vec2 u = b - a, v = c - a;
  const double d = 2 * cross(u, v), uu = glm::dot(u, u), vv = glm::dot(v, v);
  return a + Vec2(v.y * uu - u.y * vv, u.x * vv - v.x * uu) / d;
}

// Adaptive flattening: splits at t = 1/2 until both inner control points are
// within tol of the chord's line (the cubic lies in its control hull, so it
// is within tol of that line). A part that runs back along the line (a cusp)
// is cut at the chord: following it would give constraints meeting at ~0°,
// on which Gabriel refinement cascades. Sub-cubics whose control hull misses
// the canvas are replaced by their chord (also outside). Emits end points
// with their local parameter t.
struct Flattener {
  double tol, w, h;
  std::vector<std::pair<Vec2, double>>* out;  // point, local t
  std::size_t budget;
  void run(const Cubic& c, double t0, double t1, int depth) {
    const Vec2 lo = glm::min(glm::min(c[0], c[1]), glm::min(c[2], c[3]));
    const Vec2 hi = glm::max(glm::max(c[0], c[1]), glm::max(c[2], c[3]));
    const bool outside = hi.x < -tol || hi.y < -tol || lo.x > w + tol || lo.y > h + tol;
    const Vec2 d = c[3] - c[0];
    const double len = std::hypot(d.x, d.y);
    double dev;
    if (len > 1e-12)
      dev = std::max(std::fabs(cross(d, c[1] - c[0])), std::fabs(cross(d, c[2] - c[0]))) / len;
    else
      dev = std::max(glm::length(c[1] - c[0]), glm::length(c[2] - c[0]));
    if (outside || dev <= tol || depth >= 20 || out->size() >= budget) {
      out->push_back({c[3], t1});
      return;
    }
    auto [a, b] = bezier_split(c, 0.5);
    const double tm = 0.5 * (t0 + t1);
    run(a, t0, tm, depth + 1);
    run(b, tm, t1, depth + 1);
  }
};

Vec2 snap(Vec2 p) { return glm::round(p * kSnap) / kSnap; }

// Liang–Barsky: the parameter range [u0, u1] of a + u (b - a) inside the
// canvas, false if empty.
bool clip(Vec2 a, Vec2 b, double w, double h, double& u0, double& u1) {
  u0 = 0, u1 = 1;
  const Vec2 d = b - a;
  const double pq[4][2] = {{-d.x, a.x}, {d.x, w - a.x}, {-d.y, a.y}, {d.y, h - a.y}};
  for (const auto& e : pq) {
    if (e[0] == 0) {
      if (e[1] < 0) return false;
    } else {
      const double r = e[1] / e[0];
      if (e[0] < 0) u0 = std::max(u0, r);
      else u1 = std::min(u1, r);
    }
  }
  return u0 <= u1;
}

Vec2 onto_canvas(Vec2 p, double w, double h) {
  const double eps = 1e-9 * std::max(w, h);
  auto fix = [eps](double v, double hi) {
    if (v < eps) return 0.0;
    if (v > hi - eps) return hi;
    return v;
  };
  return {fix(p.x, w), fix(p.y, h)};
}

// Extra curve points at arc distances 2, 1, 1/2, 1/4 px from a free end: the
// mesh is graded towards the tip, so the colour jump holds up to a fraction
// of a pixel from it (the solution has a sqrt singularity there).
void grade_end(Piece& pc, bool at_start) {
  if (pc.p.size() < 2) return;
  if (at_start) {  // work at the back
    std::reverse(pc.p.begin(), pc.p.end());
    std::reverse(pc.s.begin(), pc.s.end());
  }
  const std::size_t n = pc.p.size();
  std::vector<double> dist(n, 0);  // arc distance from the end
  for (std::size_t k = n - 1; k > 0; --k) dist[k - 1] = dist[k] + glm::length(pc.p[k] - pc.p[k - 1]);
  std::vector<Vec2> np;
  std::vector<double> ns;
  const double marks[] = {2, 1, 0.5, 0.25};
  for (std::size_t k = 0; k < n; ++k) {
    np.push_back(pc.p[k]);
    ns.push_back(pc.s[k]);
    if (k + 1 == n) break;
    for (double m : marks) {
      if (!(m < 0.45 * dist[0]) || !(m < dist[k] - 0.05) || !(m > dist[k + 1] + 0.05)) continue;
      const double u = (dist[k] - m) / (dist[k] - dist[k + 1]);
      const Vec2 q = glm::round((pc.p[k] + u * (pc.p[k + 1] - pc.p[k])) * kSnap) / kSnap;
      if (q == np.back() || q == pc.p[k + 1]) continue;
      np.push_back(q);
      ns.push_back(pc.s[k] + u * (pc.s[k + 1] - pc.s[k]));
    }
  }
  pc.p = std::move(np);
  pc.s = std::move(ns);
  if (at_start) {
    std::reverse(pc.p.begin(), pc.p.end());
    std::reverse(pc.s.begin(), pc.s.end());
  }
}

// Flattens, snaps and clips every curve.
Result<std::vector<Piece>> make_pieces(const Document& doc, const MeshOptions& o) {
  const double w = doc.canvas.width, h = doc.canvas.height;
  std::vector<Piece> pieces;
  std::vector<std::pair<Vec2, double>> flat;
  std::size_t total = 0;
  for (std::size_t ci = 0; ci < doc.curves.size(); ++ci) {
    const Curve& cv = doc.curves[ci];
    if (cv.segment_count() == 0) continue;
    ArcLength al(cv);
    std::vector<Vec2> p;
    std::vector<double> s;
    p.push_back(snap(cv.points[0]));
    s.push_back(0);
    for (std::size_t i = 0; i < cv.segment_count(); ++i) {
      flat.clear();
      Flattener f{o.flatten_tolerance, w, h, &flat, kMaxPoints - total};
      f.run(cv.segment(i), 0, 1, 0);
      total += flat.size();
      if (total >= kMaxPoints)
        return make_error(ErrorCode::Limit, "mesh: flattened curves exceed 2^26 points");
      for (auto& [q, t] : flat) {
        const Vec2 sq = snap(q);
        if (sq == p.back()) continue;
        p.push_back(sq);
        s.push_back(al.total() > 0 ? al.fraction({i, t}) : 0.0);
      }
    }
    if (p.size() < 2) continue;  // zero-length curve: no constraint
    const bool open = !(cv.closed || p.front() == p.back());
    // Clip each chord to the canvas; a run of inside chords is one piece.
    Piece cur;
    auto flush = [&] {
      if (cur.p.size() >= 2) pieces.push_back(std::move(cur));
      cur = Piece{};
    };
    for (std::size_t k = 0; k + 1 < p.size(); ++k) {
      double u0, u1;
      if (!clip(p[k], p[k + 1], w, h, u0, u1)) {
        flush();
        continue;
      }
      const Vec2 a = onto_canvas(p[k] + u0 * (p[k + 1] - p[k]), w, h);
      const Vec2 b = onto_canvas(p[k] + u1 * (p[k + 1] - p[k]), w, h);
      const double sa = s[k] + u0 * (s[k + 1] - s[k]), sb = s[k] + u1 * (s[k + 1] - s[k]);
      if (u0 > 0 || cur.p.empty()) {
        flush();
        cur.curve = std::uint32_t(ci);
        cur.p.push_back(a);
        cur.s.push_back(sa);
        cur.free_start = open && k == 0 && u0 == 0;
      }
      if (b != cur.p.back()) {
        cur.p.push_back(b);
        cur.s.push_back(sb);
      }
      if (u1 < 1) flush();
      else if (k + 2 == p.size()) cur.free_end = open;
    }
    flush();
  }
  for (Piece& pc : pieces) {
    if (pc.free_start) grade_end(pc, true);
    if (pc.free_end) grade_end(pc, false);
  }
  return pieces;
}

// Distance to the nearest curve on a grid (chamfer 1/sqrt2), as a size bound
// h(x) = min(far, near + kGrade * max(0, distance - cell)).
struct SizeField {
  double cell = 1, near = 4, far = 64;
  double extent = 1;  // max(width, height)
  int nx = 1, ny = 1;
  std::vector<float> d;  // cells
  void build(const std::vector<Piece>& pieces, double w, double h) {
    extent = std::max(w, h);
    cell = std::max(near, std::sqrt(w * h / 4e6));
    nx = std::max(1, int(std::ceil(w / cell)));
    ny = std::max(1, int(std::ceil(h / cell)));
    d.assign(std::size_t(nx) * ny, 1e30f);
    auto mark = [&](Vec2 q) {
      const int j = std::clamp(int(q.x / cell), 0, nx - 1), i = std::clamp(int(q.y / cell), 0, ny - 1);
      d[std::size_t(i) * nx + j] = 0;
    };
    for (const Piece& pc : pieces)
      for (std::size_t k = 0; k + 1 < pc.p.size(); ++k) {
        const double L = glm::length(pc.p[k + 1] - pc.p[k]);
        const int n = 1 + int(2 * L / cell);
        for (int m = 0; m <= n; ++m) mark(pc.p[k] + (pc.p[k + 1] - pc.p[k]) * (double(m) / n));
      }
    const float r2 = 1.41421356f;
    auto at = [&](int i, int j) -> float& { return d[std::size_t(i) * nx + j]; };
    for (int i = 0; i < ny; ++i)
      for (int j = 0; j < nx; ++j) {
        float& v = at(i, j);
        if (j > 0) v = std::min(v, at(i, j - 1) + 1);
        if (i > 0) {
          v = std::min(v, at(i - 1, j) + 1);
          if (j > 0) v = std::min(v, at(i - 1, j - 1) + r2);
          if (j + 1 < nx) v = std::min(v, at(i - 1, j + 1) + r2);
        }
      }
    for (int i = ny - 1; i >= 0; --i)
      for (int j = nx - 1; j >= 0; --j) {
        float& v = at(i, j);
        if (j + 1 < nx) v = std::min(v, at(i, j + 1) + 1);
        if (i + 1 < ny) {
          v = std::min(v, at(i + 1, j) + 1);
          if (j + 1 < nx) v = std::min(v, at(i + 1, j + 1) + r2);
          if (j > 0) v = std::min(v, at(i + 1, j - 1) + r2);
        }
      }
  }
  double operator()(double x, double y) const {
    const int j = std::clamp(int(x / cell), 0, nx - 1), i = std::clamp(int(y / cell), 0, ny - 1);
    const double dist = double(d[std::size_t(i) * nx + j]) * cell;
    if (dist > 1e20) return far;
    return std::min(far, near + kGrade * std::max(0.0, dist - cell));
  }
};

// CGAL mesh criteria with the local size bound of SizeField (the same
// Quality ordering as Delaunay_mesh_size_criteria_2: oversized first).
template <class CDT>
struct LocalCriteria {
  using Face_handle = typename CDT::Face_handle;
  using Quality = typename CGAL::Delaunay_mesh_size_criteria_2<CDT>::Quality;
  double B;
  const SizeField* field;
  struct Is_bad {
    double B;
    const SizeField* field;
    CGAL::Mesh_2::Face_badness operator()(const Quality& q) const {
      if (q.size() > 1) return CGAL::Mesh_2::IMPERATIVELY_BAD;
      return q.sine() < B ? CGAL::Mesh_2::BAD : CGAL::Mesh_2::NOT_BAD;
    }
    CGAL::Mesh_2::Face_badness operator()(const Face_handle& fh, Quality& q) const {
      const Vec2 pa = dpoint(fh->vertex(0)->point());
      const Vec2 pb = dpoint(fh->vertex(1)->point());
      const Vec2 pc = dpoint(fh->vertex(2)->point());
      const double a = glm::dot(pb - pc, pb - pc), b = glm::dot(pc - pa, pc - pa), c = glm::dot(pa - pb, pa - pb);
      double l1 = a, l2 = b, l3 = c;  // sorted descending: l1 >= l2 >= l3
      if (l1 < l2) std::swap(l1, l2);
      if (l2 < l3) std::swap(l2, l3);
      if (l1 < l2) std::swap(l1, l2);
      // A face so flat that its circumcenter (the point the mesher would
      // insert) is not finite or far off the canvas is left alone.
      const Vec2 cc = circumcenter(pa, pb, pc);
      const double m = field->extent;
      if (!(cc.x > -m && cc.x < 2 * m && cc.y > -m && cc.y < 2 * m)) return CGAL::Mesh_2::NOT_BAD;
      const double hx = (pa.x + pb.x + pc.x) / 3, hy = (pa.y + pb.y + pc.y) / 3;
      const double hb = (*field)(hx, hy);
      q.second = l1 / (hb * hb);
      if (q.size() > 1) {
        q.first = 1;
        return CGAL::Mesh_2::IMPERATIVELY_BAD;
      }
      const double area2 = cross(pb - pa, pc - pa);
      q.first = area2 * area2 / (l1 * l2);
      // Shape refinement stops at kMinEdge: near tiny input angles (curves
      // meeting almost tangentially) it would otherwise cascade.
      if (l3 < kMinEdge * kMinEdge) return CGAL::Mesh_2::NOT_BAD;
      return q.sine() < B ? CGAL::Mesh_2::BAD : CGAL::Mesh_2::NOT_BAD;
    }
  };
  Is_bad is_bad_object() const { return {B, field}; }
};

// What a curve edge knows: its curve and the arc-length fraction at each
// end, `from` being the end that comes first along the curve.
struct EdgeInfo {
  std::uint32_t curve = 0;
  std::uint32_t from = 0;
  double s_from = 0, s_to = 0;
};

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(a) << 32) | b;
}


template <class CDT>
Result<Mesh> build(const Document& doc, const MeshOptions& o, const std::vector<Piece>& pieces) {
  using Point = typename CDT::Point;
  using VH = typename CDT::Vertex_handle;
  using FH = typename CDT::Face_handle;
  const double W = doc.canvas.width, H = doc.canvas.height;
  CDT cdt;
  const Point corners[4] = {Point(0, 0), Point(W, 0), Point(W, H), Point(0, H)};
  cdt.insert_constraint(corners, corners + 4, true);
  std::vector<std::pair<typename CDT::Constraint_id, std::uint32_t>> cids;
  cids.reserve(pieces.size());
  {
    std::vector<Point> pts;
    // Crossings add vertices: n curves may cross O(n^2) times, so the guard
    // on constraint points (build_mesh) is checked again with them.
    const std::size_t limit = o.max_constraint_points + 4;
    for (std::uint32_t k = 0; k < pieces.size(); ++k) {
      pts.clear();
      for (const Vec2& q : pieces[k].p) pts.emplace_back(q.x, q.y);
      cids.emplace_back(cdt.insert_constraint(pts.begin(), pts.end()), k);
      if (cdt.number_of_vertices() > limit)
        return make_error(ErrorCode::Limit, "mesh: the curves cross each other so often that they make more than " +
                                                std::to_string(o.max_constraint_points) +
                                                " constraint points (the limit) with their crossings");
    }
  }

  SizeField field;
  field.near = o.near_curve_edge;
  field.far = o.max_edge > 0 ? o.max_edge : std::max(W, H) / 16;
  field.near = std::min(field.near, field.far);
  field.build(pieces, W, H);
  {
    LocalCriteria<CDT> crit{o.shape_bound, &field};
    CGAL::Delaunay_mesher_2<CDT, LocalCriteria<CDT>> mesher(cdt, crit);
    mesher.init();
    // Nearly touching constraints (closer than rounding, not sharing a
    // vertex) make Gabriel edge splitting cascade; a budget relative to the
    // input stops it (the mesh stays valid, the criteria stay unmet there).
    // Exact constructions resolve features down to any size, where the fast
    // kernel rounds them away, and cost ~10x per vertex: their budget is 1/8.
    const double per = std::is_same_v<CDT, Exact> ? 2.0 : 16.0;
    const double budget = std::min<double>(
        double(o.max_vertices),
        per * double(cdt.number_of_vertices()) + per * W * H / (field.near * field.near) + 4096);
    // A step may insert nothing (a dropped element); steps are bounded too.
    for (double steps = 0; !mesher.is_refinement_done() && double(cdt.number_of_vertices()) < budget &&
                           steps < 8 * budget;
         ++steps)
      mesher.step_by_step_refine_mesh();
  }

  // Number vertices and faces.
  std::uint32_t nv = 0, nfaces = 0;
  std::vector<VH> verts;
  verts.reserve(cdt.number_of_vertices());
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) {
    const Vec2 p = dpoint(v->point());
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
      return make_error(ErrorCode::Internal, "mesh: refinement produced a non-finite point");
    v->info() = nv++;
    verts.push_back(v);
  }
  std::vector<FH> faces;
  faces.reserve(cdt.number_of_faces());
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    f->info() = nfaces++;
    faces.push_back(f);
  }

  // Curve edges with their arc-length fractions, from the constraint
  // hierarchy: original points carry s, Steiner points (intersections,
  // refinement) get s by length along the curve between originals. Where
  // curves overlap, the later curve wins.
  std::unordered_map<std::uint64_t, EdgeInfo> edges;
  edges.reserve(cdt.number_of_vertices() / 2 + 16);
  {
    std::vector<VH> seq;
    std::vector<double> s;
    std::vector<char> known;
    for (const auto& [cid, pk] : cids) {
      const Piece& pc = pieces[pk];
      seq.assign(cdt.vertices_in_constraint_begin(cid), cdt.vertices_in_constraint_end(cid));
      const std::size_t m = seq.size();
      s.assign(m, 0);
      known.assign(m, 0);
      std::size_t j = 0;
      for (std::size_t k = 0; k < m; ++k) {
        if (j < pc.p.size() && seq[k]->point() == Point(pc.p[j].x, pc.p[j].y)) {
          s[k] = pc.s[j++];
          known[k] = 1;
        }
      }
      if (m == 0) continue;
      if (!known[0]) s[0] = pc.s.front(), known[0] = 1;
      if (!known[m - 1]) s[m - 1] = j > 0 ? pc.s[j - 1] : pc.s.back(), known[m - 1] = 1;
      for (std::size_t a = 0; a + 1 < m;) {
        std::size_t b = a + 1;
        while (!known[b]) ++b;
        if (b > a + 1) {
          std::vector<double> acc(b - a + 1, 0);
          for (std::size_t k = a + 1; k <= b; ++k) {
            acc[k - a] = acc[k - a - 1] + glm::length(dpoint(seq[k]->point()) - dpoint(seq[k - 1]->point()));
          }
          for (std::size_t k = a + 1; k < b; ++k)
            s[k] = s[a] + (s[b] - s[a]) * (acc.back() > 0 ? acc[k - a] / acc.back() : 0.0);
        }
        a = b;
      }
      for (std::size_t k = 0; k + 1 < m; ++k) {
        const std::uint32_t a = seq[k]->info(), b = seq[k + 1]->info();
        if (a == b) continue;
        edges[edge_key(a, b)] = EdgeInfo{pc.curve, a, s[k], s[k + 1]};
      }
    }
  }

  // Sectors: corners (face, i) of one vertex are joined across every
  // interior edge that is not a curve edge; each class is one output vertex.
  fem::UnionFind uf(std::size_t(nfaces) * 3);
  auto is_curve_edge = [&](FH f, int i) {
    if (!f->is_constrained(i)) return false;
    return edges.count(edge_key(f->vertex(CDT::ccw(i))->info(), f->vertex(CDT::cw(i))->info())) > 0;
  };
  for (FH f : faces)
    for (int i = 0; i < 3; ++i) {
      FH g = f->neighbor(i);
      if (cdt.is_infinite(g) || g->info() < f->info() || is_curve_edge(f, i)) continue;
      VH a = f->vertex(CDT::ccw(i)), b = f->vertex(CDT::cw(i));
      uf.unite(3 * f->info() + CDT::ccw(i), 3 * g->info() + g->index(a));
      uf.unite(3 * f->info() + CDT::cw(i), 3 * g->info() + g->index(b));
    }
  // Free ends: one curve edge and not on the border.
  std::vector<std::uint8_t> curve_degree(nv, 0);
  for (const auto& [key, e] : edges) {
    const std::uint32_t a = std::uint32_t(key >> 32), b = std::uint32_t(key);
    curve_degree[a] = std::uint8_t(std::min(255, curve_degree[a] + 1));
    curve_degree[b] = std::uint8_t(std::min(255, curve_degree[b] + 1));
  }
  std::vector<char> on_border(nv, 0);
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f)
    if (cdt.is_infinite(f))
      for (int i = 0; i < 3; ++i)
        if (!cdt.is_infinite(f->vertex(i))) on_border[f->vertex(i)->info()] = 1;

  Mesh mesh;
  mesh.canvas = doc.canvas;
  std::vector<std::uint32_t> out_of(std::size_t(nfaces) * 3, UINT32_MAX);
  std::vector<std::array<double, 5>> acc;  // r, g, b, sigma, count
  std::vector<char> fixed;
  for (std::uint32_t c = 0; c < 3 * nfaces; ++c) {
    const std::uint32_t r = uf.find(c);
    if (out_of[r] == UINT32_MAX) {
      out_of[r] = std::uint32_t(mesh.positions.size());
      const Vec2 p = dpoint(faces[c / 3]->vertex(int(c % 3))->point());
      mesh.positions.push_back(Vec2(std::clamp(p.x, 0.0, W), std::clamp(p.y, 0.0, H)));
      acc.push_back({0, 0, 0, 0, 0});
    }
    out_of[c] = out_of[r];
  }
  // Side colours seen from each corner: for a curve edge a->b (increasing
  // s) and the corner's face on its left (CGAL RIGHT_TURN, y down) the left
  // colour at the corner's vertex, else the right colour.
  for (FH f : faces)
    for (int k = 0; k < 3; ++k) {
      VH v = f->vertex(k);
      if (curve_degree[v->info()] == 0) continue;
      if (curve_degree[v->info()] == 1 && !on_border[v->info()]) continue;  // free end
      auto& A = acc[out_of[3 * f->info() + k]];
      for (int e : {CDT::ccw(k), CDT::cw(k)}) {
        VH w = f->vertex(CDT::cw(k) == e ? CDT::ccw(k) : CDT::cw(k));
        VH x = f->vertex(e);
        if (!f->is_constrained(e)) continue;
        auto it = edges.find(edge_key(v->info(), w->info()));
        if (it == edges.end()) continue;
        const EdgeInfo& ei = it->second;
        const bool forward = ei.from == v->info();
        const double s = forward ? ei.s_from : ei.s_to;
        const Point& pa = forward ? v->point() : w->point();
        const Point& pb = forward ? w->point() : v->point();
        const Curve& cv = doc.curves[ei.curve];
        const Rgb col = CGAL::orientation(pa, pb, x->point()) == CGAL::RIGHT_TURN ? cv.left_color(s)
                                                                                : cv.right_color(s);
        A[0] += col.r, A[1] += col.g, A[2] += col.b, A[3] += cv.blur_sigma(s), A[4] += 1;
      }
    }
  const std::size_t n = mesh.positions.size();
  fixed.assign(n, 0);
  std::vector<std::array<double, 4>> value(n, {0, 0, 0, 0});
  for (std::size_t v = 0; v < n; ++v)
    if (acc[v][4] > 0) {
      fixed[v] = 1;
      for (int c = 0; c < 4; ++c) value[v][c] = acc[v][c] / acc[v][4];
    }
  // Slivers of area <= kMinArea (CGAL may keep them where an approximate
  // intersection point or a tiny input angle leaves three nearly collinear
  // vertices) are dropped: they cover no pixel and would wreck the cotangent
  // weights.
  mesh.triangles.reserve(nfaces);
  for (FH f : faces) {
    const std::array<std::uint32_t, 3> t{out_of[3 * f->info()], out_of[3 * f->info() + 1],
                                         out_of[3 * f->info() + 2]};
    const Vec2 a = mesh.positions[t[0]], b = mesh.positions[t[1]], c = mesh.positions[t[2]];
    if (0.5 * cross(b - a, c - a) > kMinArea) mesh.triangles.push_back(t);
  }

  auto st = fem::solve(mesh, fixed, value);
  if (!st.ok()) return st.error();
  return mesh;
}

}  // namespace

Result<Mesh> build_mesh(const Document& doc, const MeshOptions& options) {
  const auto& o = options;
  if (!(o.flatten_tolerance > 0) || !std::isfinite(o.flatten_tolerance) || !(o.max_edge >= 0) ||
      !std::isfinite(o.max_edge) || !(o.shape_bound >= 0 && o.shape_bound <= 0.125) ||
      !(o.near_curve_edge > 0) || !std::isfinite(o.near_curve_edge) || o.max_vertices < 4)
    return make_error(ErrorCode::Argument,
                      "mesh: options need flatten_tolerance > 0, max_edge >= 0, shape_bound in "
                      "[0, 0.125], near_curve_edge > 0, max_vertices >= 4");
  const double W = doc.canvas.width, H = doc.canvas.height;
  if (!(W > 0 && H > 0) || !std::isfinite(W) || !std::isfinite(H))
    return make_error(ErrorCode::Argument, "mesh: canvas must be positive and finite");
  try {
    auto pieces = make_pieces(doc, o);
    if (!pieces.ok()) return pieces.error();
    std::size_t points = 0;
    for (const Piece& pc : *pieces) points += pc.p.size();
    if (points > o.max_constraint_points)
      return make_error(ErrorCode::Limit, "mesh: the curves flatten to " + std::to_string(points) +
                                              " constraint points, more than the limit of " +
                                              std::to_string(o.max_constraint_points));
    try {
      return build<Fast>(doc, o, *pieces);
    } catch (const CGAL::Failure_exception&) {
      // an approximate construction broke the mesher: exact constructions
    }
    return build<Exact>(doc, o, *pieces);
  } catch (const std::exception& e) {
    return make_error(ErrorCode::Internal, std::string("mesh: CGAL failure: ") + e.what());
  } catch (...) {
    return make_error(ErrorCode::Internal, "mesh: unknown failure");
  }
}

}  // namespace dcurves
