// SPDX-License-Identifier: GPL-3.0-or-later
// Potrace-style curve fitting for open and closed pixel chains.
//
// Re-implemented for dcurves from P. Selinger, "Potrace: a polygon-based
// tracing algorithm" (2003); section numbers below are the paper's.
//
//  Stage 1  §2.2.1  straight subpaths: lon[i] = the furthest k such that the
//                   subpath i..k is straight.
//  Stage 2  §2.2.2-2.2.4  the optimal polygon: vertices are chain points, an
//                   edge i->j is "possible" when the subpath i-1..j+1 is
//                   straight; fewest edges, ties broken by the least total
//                   penalty P(i,j) = |v_j - v_i| * RMS distance of the points
//                   i..j to the line v_i v_j (computed from prefix sums).
//  Stage 3  §2.3.1  vertex adjustment: each vertex moves to the point that
//                   minimises the summed squared distance to the least-squares
//                   lines of its two edges, constrained to the unit square
//                   (half-side 1/2, L-infinity) around the original vertex.
//  Stage 4  §2.3.2-2.3.3  smoothing and corners: one segment per vertex,
//                   joined at edge midpoints; alpha = 4/3 (1 - 1/dd) where dd
//                   is the vertex's distance to the segment's chord measured
//                   in units of the unit square's extent; alpha >= alphamax
//                   makes a corner (two straight lines), otherwise a cubic
//                   Bézier with control points at fraction alpha (clamped to
//                   [0.55, 1]) of the way from the joints to the vertex.
//  Stage 5  §2.4    curve optimisation (opticurve): runs of segments are
//                   replaced by one Bézier when they are corner-free, turn the
//                   same way (convex), bend less than 179 degrees in total,
//                   and the replacement (area-preserving alpha) stays within
//                   opttolerance of every polygon edge and of every original
//                   segment's apex; dynamic programming picks the fewest
//                   segments, then the least penalty.
//
// Differences from potrace (whose paths are closed 4-connected boundaries on
// the pixel-corner lattice):
//  * Straightness (Stage 1).  A subpath is straight when
//     (a) its steps do not use all four axis directions (potrace's rule; the
//         x and y components of a diagonal step both count), and
//     (b) some straight line meets the closed L-infinity box of half-side 1/2
//         around every point (the paper's definition).  We test (b) exactly,
//         not with potrace's constraint cone through the first point: the
//         lines y = a x + b with a in [0,1] meeting the box of (x_j, y_j)
//         are those with |a x_j + b - y_j| <= (1 + a)/2, i.e. two linear
//         constraints in (a, b); the feasible (a, b) region is a convex
//         polygon clipped point by point, kept for each of the four slope
//         classes (|slope| <= 1 in x or in y, either sign).  For 8-connected
//         pixel-centre chains (b) holds exactly for digital straight segments
//         (a digital line's pixels are within 1/2 of the true line); for
//         lattice boundary paths it is the paper's condition.
//     (c) no step points backwards: every step direction used makes an angle
//         of at most 120 degrees with the chord (guards against spurs and
//         chains that double back, which (a)-(b) alone would call straight).
//  * Open chains.  No wraparound; the polygon starts and ends at the chain's
//    end points, which stay fixed (no vertex adjustment) and become the curve's
//    end points.  Near the ends "i-1..j+1" is clipped to the chain.  The first
//    and last segments run from the end point itself (not the first edge's
//    midpoint) to the next joint; the corner decision still uses potrace's
//    midpoint formula, the Bézier shape the general formula for its chord.
//  * Closed chains may be 8-connected pixel chains or potrace boundary paths;
//    as in potrace the polygon contains point 0.  Before curve optimisation the
//    segment sequence is rotated to start after a corner (when there is one),
//    so that the fixed start joint costs no join.
//  * Output: a corner's outgoing line and the next corner's incoming line are
//    collinear (they meet at an edge midpoint) and are written as one line, so
//    alphamax = 0 yields exactly the adjusted polygon.
//
// Work bounds (n points, L = longest straight subpath <= kMaxStraight points,
// m polygon edges): Stage 1 is O(n L) (each start extends its run until the
// test fails; runs are cut after kMaxStraight points, so very long straight
// chains stay linear in n, with extra collinear vertices); Stage 2 evaluates
// only edges compatible with the fewest-edge count (layered dynamic
// programming over potrace's seg0/seg1 ranges), at most O(n L); Stage 5 is
// O(m K^2) with K <= kMaxJoin segments joined at once.  Nothing is O(n^3).
#include <dcurves/vectorize/fit.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace dcurves {
namespace {

constexpr int kMaxStraight = 1024;  // points in one straight subpath (work bound)
constexpr int kMaxJoin = 128;       // segments replaced by one Bézier (work bound)
constexpr double kMaxCoord = 1e7;   // |coordinate| accepted (keeps products finite)
constexpr double kCos179 = -0.99984769515639124;  // cos(179 degrees)

double cross(const Vec2& a, const Vec2& b) { return a.x * b.y - a.y * b.x; }
double dot(const Vec2& a, const Vec2& b) { return a.x * b.x + a.y * b.y; }
int sgn(double v) { return (v > 0) - (v < 0); }
Vec2 mid(const Vec2& a, const Vec2& b) { return 0.5 * (a + b); }
bool finite(const Vec2& p) { return std::isfinite(p.x) && std::isfinite(p.y); }

Vec2 bezier(double t, const Vec2& p0, const Vec2& p1, const Vec2& p2, const Vec2& p3) {
  const double s = 1 - t;
  return s * s * s * p0 + 3 * s * s * t * p1 + 3 * s * t * t * p2 + t * t * t * p3;
}

// ---------------------------------------------------------------------------
// Stage 1: straight subpaths.

// Lines w = a u + b with a in [0, 1] that meet the box of half-side 1/2 around
// every point added so far; (u, w) are coordinates relative to the run's
// first point, so |b| <= 1.  The feasible (a, b) set is a convex polygon.
class SlopeClass {
 public:
  void reset() {
    n_ = 4;
    poly_[0] = {0, -1};
    poly_[1] = {1, -1};
    poly_[2] = {1, 1};
    poly_[3] = {0, 1};
    add(0, 0);
  }
  bool alive() const { return n_ > 0; }
  void add(double u, double w) {
    clip(u - 0.5, 1.0, w + 0.5);       // a u + b - w <= (1 + a) / 2
    clip(-(u + 0.5), -1.0, 0.5 - w);   // w - a u - b <= (1 + a) / 2
  }

 private:
  static constexpr double kEps = 1e-9;   // closed boxes, with a little slack
  static constexpr double kSame = 1e-12; // vertices this close are merged
  static constexpr int kMaxVertices = 48;  // conservative cut (not seen in practice)

  // Keeps {(a, b) : ca a + cb b <= rhs} (Sutherland-Hodgman on a convex polygon).
  void clip(double ca, double cb, double rhs) {
    if (n_ == 0) return;
    int m = 0;
    auto push = [&](const Vec2& v) {
      if (m > 0 && std::abs(v.x - tmp_[m - 1].x) <= kSame && std::abs(v.y - tmp_[m - 1].y) <= kSame)
        return;
      if (m < kMaxVertices + 1) tmp_[m++] = v;
    };
    for (int i = 0; i < n_; ++i) {
      const Vec2& cur = poly_[i];
      const Vec2& nxt = poly_[i + 1 < n_ ? i + 1 : 0];
      const double fc = ca * cur.x + cb * cur.y - rhs;
      const double fn = ca * nxt.x + cb * nxt.y - rhs;
      // Vertices within kEps of the line count as on it: kept, and no
      // intersection is computed next to them (no near-duplicate vertices).
      if (fc <= kEps) push(cur);
      if ((fc < -kEps && fn > kEps) || (fc > kEps && fn < -kEps))
        push(cur + (fc / (fc - fn)) * (nxt - cur));
    }
    while (m > 1 && std::abs(tmp_[m - 1].x - tmp_[0].x) <= kSame &&
           std::abs(tmp_[m - 1].y - tmp_[0].y) <= kSame)
      --m;
    n_ = m > kMaxVertices ? 0 : m;
    std::copy(tmp_.begin(), tmp_.begin() + n_, poly_.begin());
  }

  std::array<Vec2, kMaxVertices + 1> poly_{}, tmp_{};
  int n_ = 0;
};

// Incremental straightness test of a run start..k (conditions (a)-(c) above).
class StraightRun {
 public:
  void reset(const Vec2& start) {
    start_ = start;
    axes_ = 0;
    dirs_ = 0;
    for (auto& c : classes_) c.reset();
  }
  // Extends the run by point p (previous point prev); false when the run with
  // p is no longer straight (the state is then unspecified).
  bool add(const Vec2& prev, const Vec2& p) {
    const Vec2 step = p - prev;
    const int sx = sgn(step.x), sy = sgn(step.y);
    axes_ |= (sx > 0 ? 1u : 0u) | (sx < 0 ? 2u : 0u) | (sy > 0 ? 4u : 0u) | (sy < 0 ? 8u : 0u);
    if (axes_ == 15u) return false;  // (a) all four directions occur
    dirs_ |= 1u << ((sx + 1) * 3 + (sy + 1));
    const Vec2 d = p - start_;
    if (std::max(std::abs(d.x), std::abs(d.y)) >= 2) {  // (c) no backward step
      const double d2 = dot(d, d);
      for (int code = 0; code < 9; ++code) {
        if (!(dirs_ & (1u << code)) || code == 4) continue;
        const Vec2 u(code / 3 - 1, code % 3 - 1);
        const double ud = dot(u, d);  // cos(u, d) < -1/2 ?
        if (ud < 0 && ud * ud > 0.25 * dot(u, u) * d2) return false;
      }
    }
    // (b) a line through all boxes, in one of four slope classes.
    classes_[0].add(d.x, d.y);
    classes_[1].add(-d.x, d.y);
    classes_[2].add(d.y, d.x);
    classes_[3].add(-d.y, d.x);
    return classes_[0].alive() || classes_[1].alive() || classes_[2].alive() ||
           classes_[3].alive();
  }

 private:
  Vec2 start_{0, 0};
  unsigned axes_ = 0, dirs_ = 0;
  std::array<SlopeClass, 4> classes_;
};

// lon[s] (s < n; absolute index into the unrolled points P): the furthest k
// with s..k straight, made non-decreasing (for closed chains lon[s] < s + n,
// and lon is continued periodically: lon[s + n] = lon[s] + n).
std::vector<int> straight_subpaths(const std::vector<Vec2>& P, int n, bool closed) {
  std::vector<int> lon(n, 0);
  StraightRun run;
  const int starts = closed ? n : n - 1;
  for (int s = 0; s < starts; ++s) {
    int limit = closed ? s + n - 1 : n - 1;
    limit = std::min(limit, s + kMaxStraight - 1);
    run.reset(P[s]);
    int last = s + 1;  // two points are always straight
    for (int k = s + 1; k <= limit; ++k) {
      if (!run.add(P[k - 1], P[k])) break;
      last = k;
    }
    lon[s] = last;
  }
  if (!closed) {
    lon[n - 1] = n - 1;
    for (int s = n - 2; s >= 0; --s) lon[s] = std::min(lon[s], lon[s + 1]);
  } else {
    for (int pass = 0; pass < 2; ++pass)
      for (int s = n - 1; s >= 0; --s) {
        const int next = s + 1 < n ? lon[s + 1] : lon[0] + n;
        lon[s] = std::max(s + 1, std::min(lon[s], next));
      }
  }
  return lon;
}

// ---------------------------------------------------------------------------
// Stage 2: the optimal polygon.

// Prefix sums of x, y, x^2, xy, y^2 over the unrolled points.
struct Sums {
  std::vector<std::array<double, 5>> s;
  explicit Sums(const std::vector<Vec2>& P) : s(P.size() + 1, {0, 0, 0, 0, 0}) {
    for (std::size_t i = 0; i < P.size(); ++i) {
      const Vec2& p = P[i];
      s[i + 1] = {s[i][0] + p.x, s[i][1] + p.y, s[i][2] + p.x * p.x, s[i][3] + p.x * p.y,
                  s[i][4] + p.y * p.y};
    }
  }
  // Sums over points i..j inclusive.
  std::array<double, 5> range(int i, int j) const {
    std::array<double, 5> r{};
    for (int c = 0; c < 5; ++c) r[c] = s[j + 1][c] - s[i][c];
    return r;
  }
};

// |v_j - v_i| times the RMS distance of points i..j to the line v_i v_j.
double penalty(const std::vector<Vec2>& P, const Sums& sums, int i, int j) {
  const auto r = sums.range(i, j);
  const double k = j - i + 1;
  const Vec2 m = mid(P[i], P[j]);
  const Vec2 nrm(-(P[j].y - P[i].y), P[j].x - P[i].x);  // normal, |nrm| = |v_j - v_i|
  const double a = r[2] / k - 2 * m.x * r[0] / k + m.x * m.x;
  const double b = r[3] / k - m.x * r[1] / k - m.y * r[0] / k + m.x * m.y;
  const double c = r[4] / k - 2 * m.y * r[1] / k + m.y * m.y;
  const double s = nrm.x * nrm.x * a + 2 * nrm.x * nrm.y * b + nrm.y * nrm.y * c;
  return std::sqrt(std::max(0.0, s));
}

// Polygon vertex indices into P: open: po[0] = 0 .. po[m] = n-1; closed:
// po[0] = 0 .. po[m] = n (point 0 again).  The edge i -> j is possible for
// i < j <= clip0[i] (clip0 is non-decreasing).  The fewest edges m follow
// greedily; the k-th vertex of any m-edge polygon lies in [seg1[k], seg0[k]]
// (furthest reach from the start with k edges, nearest start of the rest),
// and the penalty is minimised layer by layer over those ranges only, so a
// long straight chain costs O(n), not O(n L).
std::vector<int> optimal_polygon(const std::vector<Vec2>& P, const Sums& sums,
                                 const std::vector<int>& lon, int n, bool closed) {
  const int last = closed ? n : n - 1;
  // Furthest straight end from unrolled start t (t >= -1).
  auto lon_at = [&](int t) { return t < 0 ? lon[t + n] - n : lon[t]; };
  std::vector<int> clip0(last), clip1(last + 1, 0);
  for (int i = 0; i < last; ++i) {
    int c;
    if (closed) {
      c = std::min(last, lon_at(i - 1) - 1);  // i-1 .. j+1 straight
    } else {
      const int l = lon[std::max(i - 1, 0)];
      c = l >= n - 1 ? n - 1 : l - 1;  // the chain's end needs no j+1
    }
    clip0[i] = std::max(c, i + 1);
    if (i > 0) clip0[i] = std::max(clip0[i], clip0[i - 1]);  // (already monotone)
  }
  for (int i = 0, j = 1; i < last; ++i)
    while (j <= clip0[i]) clip1[j++] = i;  // clip1[j] = min{i : clip0[i] >= j}
  std::vector<int> seg0{0};
  while (seg0.back() < last) seg0.push_back(clip0[seg0.back()]);
  const int m = static_cast<int>(seg0.size()) - 1;
  std::vector<int> seg1(m + 1);
  seg1[m] = last;
  for (int k = m; k > 0; --k) seg1[k - 1] = clip1[seg1[k]];
  seg1[0] = 0;

  std::vector<double> pen(last + 1, 0.0);
  std::vector<int> prev(last + 1, 0);
  for (int k = 1; k <= m; ++k)
    for (int i = seg1[k]; i <= seg0[k]; ++i) {
      double best = -1;
      for (int p = std::min(seg0[k - 1], i - 1); p >= clip1[i]; --p) {
        const double v = pen[p] + penalty(P, sums, p, i);
        if (best < 0 || v < best) {
          best = v;
          prev[i] = p;
        }
      }
      pen[i] = best;
    }
  std::vector<int> po(m + 1);
  for (int k = m, i = last; k >= 0; --k) {
    po[k] = i;
    i = prev[i];
  }
  po[0] = 0;
  return po;
}

// ---------------------------------------------------------------------------
// Stage 3: vertex adjustment.

// q(z) = xx X^2 + 2 xy X Y + yy Y^2 + 2 x X + 2 y Y + c.
struct Quad {
  double xx = 0, xy = 0, yy = 0, x = 0, y = 0, c = 0;
  double operator()(const Vec2& z) const {
    return xx * z.x * z.x + 2 * xy * z.x * z.y + yy * z.y * z.y + 2 * x * z.x + 2 * y * z.y + c;
  }
  Quad operator+(const Quad& o) const {
    return {xx + o.xx, xy + o.xy, yy + o.yy, x + o.x, y + o.y, c + o.c};
  }
};

// Squared distance to the least-squares line of points i..j.
Quad line_fit(const std::vector<Vec2>& P, const Sums& sums, int i, int j) {
  const auto r = sums.range(i, j);
  const double k = j - i + 1;
  const Vec2 ctr(r[0] / k, r[1] / k);
  const double a = r[2] / k - ctr.x * ctr.x;
  const double b = r[3] / k - ctr.x * ctr.y;
  const double c = r[4] / k - ctr.y * ctr.y;
  const double lambda = 0.5 * (a + c) + std::sqrt(0.25 * (a - c) * (a - c) + b * b);
  // Eigenvector of the larger eigenvalue: (b, lambda - a) or (lambda - c, b).
  Vec2 dir(b, lambda - a);
  const Vec2 alt(lambda - c, b);
  if (dot(alt, alt) > dot(dir, dir)) dir = alt;
  double len = std::sqrt(dot(dir, dir));
  if (!(len > 1e-12 * (a + c)) || !std::isfinite(len)) {  // isotropic: use the chord
    dir = P[j] - P[i];
    len = std::sqrt(dot(dir, dir));
  }
  Quad q;
  if (!(len > 0)) return q;
  const Vec2 nrm(-dir.y / len, dir.x / len);
  const double off = dot(nrm, ctr);
  q.xx = nrm.x * nrm.x;
  q.xy = nrm.x * nrm.y;
  q.yy = nrm.y * nrm.y;
  q.x = -off * nrm.x;
  q.y = -off * nrm.y;
  q.c = off * off;
  return q;
}

// Minimiser of q over the box |z - s|_inf <= h.
Vec2 minimize_in_box(const Quad& q, const Vec2& s, double h) {
  const double tr = q.xx + q.yy;
  if (!(tr > 0)) return s;
  const double det = q.xx * q.yy - q.xy * q.xy;
  Vec2 z;
  if (det > 1e-10 * tr * tr) {
    z = Vec2((-q.x * q.yy + q.y * q.xy) / det, (-q.y * q.xx + q.x * q.xy) / det);
  } else {
    // Rank one (parallel lines): the minimisers form a line; take the point of
    // it nearest s.
    Vec2 w = q.xx >= q.yy ? Vec2(q.xx, q.xy) : Vec2(q.xy, q.yy);
    w /= std::sqrt(dot(w, w));
    const Vec2 g(q.xx * s.x + q.xy * s.y + q.x, q.xy * s.x + q.yy * s.y + q.y);
    z = s - (dot(w, g) / tr) * w;
  }
  if (finite(z) && std::abs(z.x - s.x) <= h && std::abs(z.y - s.y) <= h) return z;
  // On the boundary: minimise along each side (clamped), keep the best.
  Vec2 best = s;
  double best_val = std::numeric_limits<double>::infinity();
  auto consider = [&](const Vec2& c) {
    const double v = q(c);
    if (v < best_val) {
      best_val = v;
      best = c;
    }
  };
  for (int side = 0; side < 2; ++side) {
    const double X = s.x + (side ? h : -h);
    consider({X, s.y - h});
    consider({X, s.y + h});
    if (q.yy > 0) consider({X, std::clamp(-(q.xy * X + q.y) / q.yy, s.y - h, s.y + h)});
    const double Y = s.y + (side ? h : -h);
    consider({s.x - h, Y});
    consider({s.x + h, Y});
    if (q.xx > 0) consider({std::clamp(-(q.xy * Y + q.x) / q.xx, s.x - h, s.x + h), Y});
  }
  return best;
}

// ---------------------------------------------------------------------------
// Stage 4: smoothing and corners.

// One segment of the curve: from joint p0 to joint p3 around polygon vertex v.
struct Segment {
  Vec2 p0, v, p3;
  double alpha = 0;  // Bézier controls at p0 + alpha (v - p0), p3 + alpha (v - p3)
  bool corner = false;
};

// Potrace's alpha for the segment p0 -> p3 around v: dd is the distance of v
// to the chord p0 p3 divided by the extent of the unit square around v in the
// chord's normal direction; the curve then touches that square.
double alpha_of(const Vec2& p0, const Vec2& v, const Vec2& p3) {
  const Vec2 ch = p3 - p0;
  const double den = std::abs(ch.x) + std::abs(ch.y);
  if (!(den > 0)) return 4.0 / 3.0;
  const double dd = 2 * std::abs(cross(v - p0, ch)) / den;
  return dd > 1 ? (1 - 1 / dd) / 0.75 : 0.0;
}

// ---------------------------------------------------------------------------
// Stage 5: curve optimisation.

struct Joined {
  Vec2 c1, c2;
  double pen = 0;
};

// The t in [0,1] where the Bézier's tangent is parallel to q1 - q0, or -1.
double tangent_param(const Vec2& p0, const Vec2& p1, const Vec2& p2, const Vec2& p3,
                     const Vec2& q0, const Vec2& q1) {
  const Vec2 dq = q1 - q0;
  const double A = cross(p1 - p0, dq), B = cross(p2 - p1, dq), C = cross(p3 - p2, dq);
  // (1-t)^2 A + 2 (1-t) t B + t^2 C = a t^2 + b t + c
  const double a = A - 2 * B + C, b = -2 * A + 2 * B, c = A;
  double r1 = -1, r2 = -1;
  if (a == 0) {
    if (b == 0) return -1;
    r1 = -c / b;
  } else {
    const double d = b * b - 4 * a * c;
    if (d < 0) return -1;
    const double qq = -0.5 * (b + (b >= 0 ? 1 : -1) * std::sqrt(d));
    r1 = qq / a;
    if (qq != 0) r2 = c / qq;
  }
  if (r1 >= 0 && r1 <= 1) return r1;
  if (r2 >= 0 && r2 <= 1) return r2;
  return -1;
}

class Optimizer {
 public:
  Optimizer(const std::vector<Segment>& segs, double tolerance)
      : S_(segs), tol_(tolerance), M_(static_cast<int>(segs.size())) {
    conv_.resize(M_);
    area_.assign(M_ + 1, 0.0);
    origin_ = S_.empty() ? Vec2(0, 0) : S_[0].p0;
    for (int s = 0; s < M_; ++s) {
      const Segment& g = S_[s];
      conv_[s] = g.corner ? 0 : sgn(cross(g.v - g.p0, g.p3 - g.v));
      // Area between the segment and its chord, plus the fan triangle.
      const double bulge = g.corner ? 0.5 * cross(g.v - g.p0, g.p3 - g.p0)
                                    : 0.3 * g.alpha * (4 - g.alpha) * 0.5 *
                                          cross(g.v - g.p0, g.p3 - g.p0);
      area_[s + 1] = area_[s] + 0.5 * cross(g.p0 - origin_, g.p3 - origin_) + bulge;
    }
  }

  // One Bézier replacing segments a..b (a < b), or nothing.
  std::optional<Joined> join(int a, int b) const {
    const int conv = conv_[a];
    if (conv == 0) return std::nullopt;
    const Vec2 e0 = S_[a].v - S_[a].p0;
    const double l0 = std::sqrt(dot(e0, e0));
    for (int k = a + 1; k <= b; ++k) {
      if (conv_[k] != conv) return std::nullopt;
      const Vec2 ek = S_[k].p3 - S_[k].v;
      if (sgn(cross(e0, ek)) != conv) return std::nullopt;
      if (dot(e0, ek) < l0 * std::sqrt(dot(ek, ek)) * kCos179) return std::nullopt;
    }
    const Vec2 p0 = S_[a].p0, p1 = S_[a].v, p2 = S_[b].v, p3 = S_[b].p3;
    const double area =
        area_[b + 1] - area_[a] - 0.5 * cross(p0 - origin_, p3 - origin_);
    // Tangent lines p0p1 and p3p2 meet at o = p0 + t (p1 - p0) = p3 + s (p2 - p3).
    const double A1 = cross(p1 - p0, p2 - p0);
    const double A2 = cross(p1 - p0, p3 - p0);
    const double A3 = cross(p2 - p0, p3 - p0);
    const double A4 = A1 + A3 - A2;
    if (A2 == A1 || A3 == A4) return std::nullopt;
    const double t = A3 / (A3 - A4);
    const double s = A2 / (A2 - A1);
    const double A = 0.5 * A2 * t;  // area of the triangle p0, o, p3
    if (A == 0 || !std::isfinite(A)) return std::nullopt;
    const double R = area / A;
    const double disc = 4 - R / 0.3;
    if (!(disc >= 0)) return std::nullopt;
    const double alpha = 2 - std::sqrt(disc);  // 0.3 alpha (4 - alpha) = R
    if (!(alpha > 0) || !std::isfinite(t) || !std::isfinite(s)) return std::nullopt;
    Joined out;
    out.c1 = p0 + (t * alpha) * (p1 - p0);
    out.c2 = p3 + (s * alpha) * (p2 - p3);
    if (!finite(out.c1) || !finite(out.c2)) return std::nullopt;
    // Close to every polygon edge between the joined vertices ...
    for (int k = a; k < b; ++k) {
      const Vec2 q0 = S_[k].v, q1 = S_[k + 1].v;
      const double tt = tangent_param(p0, out.c1, out.c2, p3, q0, q1);
      if (tt < 0) return std::nullopt;
      const Vec2 pt = bezier(tt, p0, out.c1, out.c2, p3);
      const double d = std::sqrt(dot(q1 - q0, q1 - q0));
      if (!(d > 0)) return std::nullopt;
      const double d1 = cross(q1 - q0, pt - q0) / d;
      if (std::abs(d1) > tol_) return std::nullopt;
      if (dot(q1 - q0, pt - q0) < 0 || dot(q0 - q1, pt - q1) < 0) return std::nullopt;
      out.pen += d1 * d1;
    }
    // ... and not much inside any original segment's apex.
    for (int k = a; k <= b; ++k) {
      const Vec2 q0 = S_[k].p0, q1 = S_[k].p3;
      const double tt = tangent_param(p0, out.c1, out.c2, p3, q0, q1);
      if (tt < 0) return std::nullopt;
      const Vec2 pt = bezier(tt, p0, out.c1, out.c2, p3);
      const double d = std::sqrt(dot(q1 - q0, q1 - q0));
      if (!(d > 0)) return std::nullopt;
      double d1 = cross(q1 - q0, pt - q0) / d;
      double d2 = 0.75 * S_[k].alpha * cross(q1 - q0, S_[k].v - q0) / d;
      if (d2 < 0) {
        d1 = -d1;
        d2 = -d2;
      }
      if (d1 < d2 - tol_) return std::nullopt;
      if (d1 < d2) out.pen += (d1 - d2) * (d1 - d2);
    }
    return out;
  }

  // Output pieces: (first segment, last segment, joined curve if last > first).
  struct Piece {
    int first, last;
    Joined curve;
  };
  std::vector<Piece> run() const {
    std::vector<int> count(M_ + 1, 0), prev(M_ + 1, 0);
    std::vector<double> pen(M_ + 1, 0.0);
    std::vector<Joined> via(M_ + 1);
    for (int e = 1; e <= M_; ++e) {
      count[e] = count[e - 1] + 1;
      pen[e] = pen[e - 1];
      prev[e] = e - 1;
      for (int st = e - 2; st >= std::max(0, e - kMaxJoin); --st) {
        const auto j = join(st, e - 1);
        if (!j) break;
        const int c = count[st] + 1;
        const double p = pen[st] + j->pen;
        if (c < count[e] || (c == count[e] && p < pen[e])) {
          count[e] = c;
          pen[e] = p;
          prev[e] = st;
          via[e] = *j;
        }
      }
    }
    std::vector<Piece> pieces;
    for (int e = M_; e > 0; e = prev[e]) pieces.push_back({prev[e], e - 1, via[e]});
    std::reverse(pieces.begin(), pieces.end());
    return pieces;
  }

 private:
  const std::vector<Segment>& S_;
  double tol_;
  int M_;
  std::vector<int> conv_;
  std::vector<double> area_;
  Vec2 origin_{0, 0};
};

// ---------------------------------------------------------------------------

void push_line(std::vector<Vec2>& pts, const Vec2& a, const Vec2& b) {
  pts.push_back(a + (b - a) / 3.0);
  pts.push_back(a + 2.0 * (b - a) / 3.0);
  pts.push_back(b);
}

FittedCurve degenerate(const Vec2& p, bool closed) { return {{p, p, p, p}, closed, 0}; }

// Straight lines through the given vertices (fallback; never expected).
FittedCurve polyline(const std::vector<Vec2>& v, bool closed) {
  FittedCurve fc;
  fc.closed = closed;
  fc.points.push_back(v[0]);
  for (std::size_t i = 1; i < v.size(); ++i) push_line(fc.points, v[i - 1], v[i]);
  if (closed) push_line(fc.points, v.back(), v[0]);
  return fc;
}

}  // namespace

namespace {
Result<FittedCurve> fit_half_pixel(const std::vector<Vec2>& chain, bool closed,
                                   const FitOptions& options);
}  // namespace

// A tolerance h other than potrace's 1/2 is the same algorithm on the chain
// scaled by 1/(2h) (every tolerance of the paper is a length: the boxes of
// §2.2 and §2.3, the alpha of §2.3.2 relative to the unit square, and
// opttolerance, which is scaled with it so that it stays in input units).
Result<FittedCurve> fit_chain(const std::vector<Vec2>& chain, bool closed,
                              const FitOptions& options) {
  if (!(options.tolerance > 0) || !std::isfinite(options.tolerance))
    return make_error(ErrorCode::Argument, "fit_chain: tolerance must be finite and > 0");
  if (options.tolerance == 0.5 || chain.empty()) return fit_half_pixel(chain, closed, options);
  for (const Vec2& p : chain)
    if (!finite(p) || std::abs(p.x) > kMaxCoord || std::abs(p.y) > kMaxCoord)
      return make_error(ErrorCode::Argument, "fit_chain: coordinates must be finite and within +-1e7");
  const double k = 0.5 / options.tolerance;
  const Vec2 o = chain.front();
  std::vector<Vec2> scaled(chain.size());
  for (std::size_t i = 0; i < chain.size(); ++i) scaled[i] = (chain[i] - o) * k;
  FitOptions so = options;
  so.opttolerance = options.opttolerance * k;
  auto r = fit_half_pixel(scaled, closed, so);
  if (!r) return r;
  for (Vec2& p : r->points) p = p / k + o;
  return r;
}

namespace {

Result<FittedCurve> fit_half_pixel(const std::vector<Vec2>& chain, bool closed,
                                   const FitOptions& options) {
  if (chain.size() < 2)
    return make_error(ErrorCode::Argument, "fit_chain: a chain needs at least 2 points, got " +
                                               std::to_string(chain.size()));
  if (!std::isfinite(options.alphamax))
    return make_error(ErrorCode::Argument, "fit_chain: alphamax must be finite");
  if (!(options.opttolerance >= 0) || !std::isfinite(options.opttolerance))
    return make_error(ErrorCode::Argument, "fit_chain: opttolerance must be finite and >= 0");
  for (const Vec2& p : chain)
    if (!finite(p) || std::abs(p.x) > kMaxCoord || std::abs(p.y) > kMaxCoord)
      return make_error(ErrorCode::Argument,
                        "fit_chain: coordinates must be finite and within +-1e7");

  // Drop repeated points (and, for closed chains, a repeated first point).
  std::vector<Vec2> pts;
  pts.reserve(chain.size());
  for (const Vec2& p : chain)
    if (pts.empty() || p != pts.back()) pts.push_back(p);
  if (closed)
    while (pts.size() > 1 && pts.back() == pts.front()) pts.pop_back();
  const int n = static_cast<int>(pts.size());
  if (n == 1) return degenerate(pts[0], closed);

  // Work relative to the first point (precision of the prefix sums).
  const Vec2 origin = pts[0];
  std::vector<Vec2> P(closed ? 2 * n : n);
  for (std::size_t i = 0; i < P.size(); ++i) P[i] = pts[i % n] - origin;

  // Stages 1-2.
  const std::vector<int> lon = straight_subpaths(P, n, closed);
  const Sums sums(P);
  const std::vector<int> po = optimal_polygon(P, sums, lon, n, closed);
  const int m = static_cast<int>(po.size()) - 1;  // polygon edges

  // Stage 3: vertices (open: m + 1 with fixed ends; closed: m).
  const int nv = closed ? m : m + 1;
  std::vector<Quad> edge(m);
  for (int e = 0; e < m; ++e) edge[e] = line_fit(P, sums, po[e], po[e + 1]);
  std::vector<Vec2> V(nv);
  for (int i = 0; i < nv; ++i) {
    const Vec2 s = P[po[i]];
    const bool fixed_end = !closed && (i == 0 || i == m);
    V[i] = fixed_end ? s : minimize_in_box(edge[(i - 1 + m) % m] + edge[i], s, 0.5);
    if (!finite(V[i])) V[i] = s;
  }

  FittedCurve out;
  out.closed = closed;
  if (!closed && m == 1) {  // one straight edge
    out.points.push_back(pts.front());
    push_line(out.points, P[0] + origin, P[n - 1] + origin);
    out.points.back() = pts.back();
    return out;
  }

  // Stage 4: one segment per (interior) vertex.
  std::vector<Vec2> joint;  // joint[k] .. joint[k+1] is segment k
  std::vector<int> vert;    // vertex of segment k
  if (closed) {
    for (int j = 0; j < m; ++j) joint.push_back(mid(V[(j - 1 + m) % m], V[j]));
    for (int j = 0; j < m; ++j) vert.push_back(j);
  } else {
    joint.push_back(V[0]);
    for (int j = 1; j <= m - 2; ++j) joint.push_back(mid(V[j], V[j + 1]));
    for (int j = 1; j <= m - 1; ++j) vert.push_back(j);
  }
  const int M = static_cast<int>(vert.size());
  std::vector<Segment> segs(M);
  for (int k = 0; k < M; ++k) {
    const int j = vert[k];
    Segment& g = segs[k];
    g.p0 = joint[k];
    g.p3 = closed ? joint[(k + 1) % M] : (k + 1 < M ? joint[k + 1] : V[m]);
    g.v = V[j];
    const Vec2 prev_v = closed ? V[(j - 1 + nv) % nv] : V[j - 1];
    const Vec2 next_v = closed ? V[(j + 1) % nv] : V[j + 1];
    const double alpha_corner = alpha_of(mid(prev_v, g.v), g.v, mid(g.v, next_v));
    g.corner = alpha_corner >= options.alphamax;
    g.alpha = std::clamp(alpha_of(g.p0, g.v, g.p3), 0.55, 1.0);
  }
  if (closed) {  // start after a corner, if any (see the header comment)
    for (int k = 0; k < M; ++k)
      if (segs[k].corner) {
        std::rotate(segs.begin(), segs.begin() + (k + 1) % M, segs.end());
        break;
      }
  }

  // Stage 5.
  std::vector<Optimizer::Piece> pieces;
  Optimizer opt(segs, options.opttolerance);
  if (options.opticurve && M >= 2) {
    pieces = opt.run();
  } else {
    for (int k = 0; k < M; ++k) pieces.push_back({k, k, {}});
  }

  // Output primitives. A corner's second line and the next corner's first
  // line meet at an edge midpoint and are collinear: merged into one line, so
  // that with alphamax = 0 the output is exactly the polygon.
  struct Prim {
    Vec2 a, c1, c2, b;
    int kind;  // 0 Bézier, 1 line into a corner, 2 line out of a corner, 3 line
  };
  auto line = [](const Vec2& a, const Vec2& b, int kind) {
    return Prim{a, a + (b - a) / 3.0, a + 2.0 * (b - a) / 3.0, b, kind};
  };
  std::vector<Prim> prims;
  for (const auto& pc : pieces) {
    const Segment& a = segs[pc.first];
    const Segment& b = segs[pc.last];
    if (pc.last > pc.first) {
      prims.push_back({a.p0, pc.curve.c1, pc.curve.c2, b.p3, 0});
    } else if (a.corner) {
      ++out.corners;
      prims.push_back(line(a.p0, a.v, 1));
      prims.push_back(line(a.v, a.p3, 2));
    } else {
      prims.push_back({a.p0, a.p0 + a.alpha * (a.v - a.p0), a.p3 + a.alpha * (a.v - a.p3), a.p3, 0});
    }
  }
  std::vector<Prim> merged;
  for (std::size_t i = 0; i < prims.size(); ++i) {
    if (prims[i].kind == 2 && i + 1 < prims.size() && prims[i + 1].kind == 1) {
      merged.push_back(line(prims[i].a, prims[i + 1].b, 3));
      ++i;
    } else {
      merged.push_back(prims[i]);
    }
  }
  if (closed && merged.size() >= 3 && merged.back().kind == 2 && merged.front().kind == 1) {
    const Prim joined = line(merged.back().a, merged.front().b, 3);
    merged.pop_back();
    merged.front() = joined;
  }
  out.points.push_back(merged.front().a + origin);
  for (const Prim& pr : merged) {
    out.points.push_back(pr.c1 + origin);
    out.points.push_back(pr.c2 + origin);
    out.points.push_back(pr.b + origin);
  }
  if (closed) {
    out.points.back() = out.points.front();
  } else {
    out.points.front() = pts.front();
    out.points.back() = pts.back();
  }
  for (const Vec2& p : out.points)
    if (!finite(p)) {  // never expected: fall back to the polygon
      std::vector<Vec2> poly;
      for (int i = 0; i < nv; ++i) poly.push_back(V[i] + origin);
      return polyline(poly, closed);
    }
  return out;
}

}  // namespace

}  // namespace dcurves
