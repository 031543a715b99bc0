// SPDX-License-Identifier: GPL-3.0-or-later
// Constraint rasterization (thesis ch. 3 §2.2.1). See constraints.h.
#include "constraints.h"
#include "rows.h"
#include "blur.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>

namespace dcurves::raster {

namespace {

constexpr std::int32_t kNone = -1;
constexpr std::int32_t kBlock = -2;  // a curve pixel, or claimed by two claimants
constexpr std::size_t kParallelMin = 16384;

using Bez = std::array<Vec2, 4>;

inline double norm(Vec2 d) { return std::sqrt(d.x * d.x + d.y * d.y); }

// Adaptive flattening of one curve into grid-coordinate samples.
struct Flattener {
  double x0, y0, x1, y1, margin, sx, sy;  // the grid's box, image coordinates
  std::vector<Sample>* out;
  // The current segment in canvas coordinates and the canvas arc length
  // before it: a sample's arc length is base + seg_length(canvas, t), from
  // the canvas curve and the sample's parameter only, so any grid (a tile,
  // the full image) gives the same value to the bit.
  std::array<Vec2, 4> canvas{};
  double base = 0;
  bool need_start = true;

  // Canvas arc length of the canvas cubic c over [0, t]: 8-point
  // Gauss-Legendre.
  static double seg_length(const std::array<Vec2, 4>& c, double t) {
    static constexpr double x8[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                                     -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                                     0.7966664774136267,  0.9602898564975363};
    static constexpr double w8[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                                     0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                                     0.2223810344533745, 0.1012285362903763};
    const Vec2 d0 = 3.0 * (c[1] - c[0]), d1 = 3.0 * (c[2] - c[1]), d2 = 3.0 * (c[3] - c[2]);
    double len = 0;
    for (int k = 0; k < 8; ++k) {
      const double u = 0.5 * t * (x8[k] + 1), m = 1 - u;
      const Vec2 d = m * m * d0 + 2 * m * u * d1 + u * u * d2;
      len += w8[k] * std::sqrt(d.x * d.x + d.y * d.y);
    }
    return 0.5 * t * len;
  }

  static Vec2 unit_or_zero(Vec2 d) {
    const double n = norm(d);
    return n > 1e-12 ? d / n : Vec2(0, 0);
  }
  static Vec2 start_tangent(const Bez& b) {
    for (int k = 1; k < 4; ++k)
      if (norm(b[k] - b[0]) > 1e-9) return unit_or_zero(b[k] - b[0]);
    return {0, 0};
  }
  static Vec2 end_tangent(const Bez& b) {
    for (int k = 2; k >= 0; --k)
      if (norm(b[3] - b[k]) > 1e-9) return unit_or_zero(b[3] - b[k]);
    return {0, 0};
  }

  // Piece b of the current segment, its parameters [t0, t1].
  void piece(const Bez& b, int depth, double t0, double t1) {
    const double minx = std::min({b[0].x, b[1].x, b[2].x, b[3].x});
    const double maxx = std::max({b[0].x, b[1].x, b[2].x, b[3].x});
    const double miny = std::min({b[0].y, b[1].y, b[2].y, b[3].y});
    const double maxy = std::max({b[0].y, b[1].y, b[2].y, b[3].y});
    if (maxx < x0 - margin || minx > x1 + margin || maxy < y0 - margin || miny > y1 + margin) {
      need_start = true;  // outside the grid
      return;
    }
    const double poly = norm(b[1] - b[0]) + norm(b[2] - b[1]) + norm(b[3] - b[2]);
    const Vec2 ch = b[3] - b[0];
    const double cl = norm(ch);
    double flat = 0;
    if (cl > 1e-12) {
      for (int k = 1; k < 3; ++k) {
        const Vec2 v = b[k] - b[0];
        flat = std::max(flat, std::fabs(v.x * ch.y - v.y * ch.x) / cl);
      }
    } else {
      flat = std::max(norm(b[1] - b[0]), norm(b[2] - b[0]));
    }
    if (depth < 40 && (poly > 0.5 || flat > 0.05)) {
      // de Casteljau split at t = 1/2.
      const Vec2 p01 = 0.5 * (b[0] + b[1]), p12 = 0.5 * (b[1] + b[2]), p23 = 0.5 * (b[2] + b[3]);
      const Vec2 p012 = 0.5 * (p01 + p12), p123 = 0.5 * (p12 + p23), m = 0.5 * (p012 + p123);
      const double tm = 0.5 * (t0 + t1);
      piece({b[0], p01, p012, m}, depth + 1, t0, tm);
      piece({m, p123, p23, b[3]}, depth + 1, tm, t1);
      return;
    }
    if (need_start) {
      const Vec2 t = start_tangent(b);
      out->push_back({float(b[0].x), float(b[0].y), float(t.x), float(t.y), float(base + seg_length(canvas, t0)), 0});
      need_start = false;
    }
    const Vec2 t = end_tangent(b);
    out->push_back({float(b[3].x), float(b[3].y), float(t.x), float(t.y), float(base + seg_length(canvas, t1)), 1});
  }
};

// floor() for |v| < 2^31 without a libm call (no SSE4.1 round at -O3 x86-64).
inline int ifloor(double v) {
  const int i = int(v);
  return i - (v < double(i));
}

inline bool inside(int i, int j, int W, int H) { return i >= 0 && j >= 0 && i < H && j < W; }

// Band claim of pixel o by claimant id (order-independent outcome: kNone,
// the single claimant, or kBlock).
// Relaxed atomic access to a plain int32 (std::atomic_ref; the GCC/Clang
// builtins, since the browser build's libc++ has no atomic_ref).
inline std::int32_t load_relaxed(const std::int32_t& o) { return __atomic_load_n(&o, __ATOMIC_RELAXED); }
inline void store_relaxed(std::int32_t& o, std::int32_t v) { __atomic_store_n(&o, v, __ATOMIC_RELAXED); }
inline bool cas_relaxed(std::int32_t& o, std::int32_t& expected, std::int32_t v) {
  return __atomic_compare_exchange_n(&o, &expected, v, true, __ATOMIC_RELAXED, __ATOMIC_RELAXED);
}

inline void claim(std::int32_t& o, std::int32_t id) {
  std::int32_t cur = load_relaxed(o);
  while (cur != id && cur != kBlock) {
    const std::int32_t next = cur == kNone ? id : kBlock;
    if (cas_relaxed(o, cur, next)) return;
  }
}

// Source attempt of claimant id on pixel o; true when it turns the pixel
// from another claimant's into kBlock (a dropped source, counted once).
inline bool place(std::int32_t& o, std::int32_t id) {
  std::int32_t cur = load_relaxed(o);
  while (cur != id && cur != kBlock) {
    const std::int32_t next = cur == kNone ? id : kBlock;
    if (cas_relaxed(o, cur, next)) return next == kBlock;
  }
  return false;
}

// Flattens curve k, claims its bands and blocks its pixels, and lists the
// jumps on the pixel edges its flattened segments cross.
void raster_curve(const Curve& cv, std::size_t k, const Frame& fr, double d, int W, int H,
                  std::int32_t* band, bool keep_sources, CurveRaster& out) {
  out.samples.clear();
  out.jumps.clear();
  out.aa.clear();
  out.sources.clear();
  const int ox = fr.ox, oy = fr.oy;
  Flattener f{double(ox), double(oy), double(ox + W), double(oy + H), d + 2, fr.sx, fr.sy, &out.samples};
  for (std::size_t sgi = 0; sgi < cv.segment_count(); ++sgi) {
    Bez b;
    for (int m = 0; m < 4; ++m) {
      const Vec2& p = cv.points[3 * sgi + m];
      f.canvas[m] = p;
      b[m] = Vec2((p.x - fr.x0) * fr.sx, (p.y - fr.y0) * fr.sy);
    }
    f.piece(b, 0, 0.0, 1.0);
    f.base += Flattener::seg_length(f.canvas, 1.0);
  }
  const double total = f.base;
  for (Sample& v : out.samples) v.s = total > 0 ? float(std::clamp(v.s / total, 0.0, 1.0)) : 0.f;

  const int steps = ifloor((d - 0.5) / 0.5 + 1e-9);  // t = 0.5 .. d - 0.5
  const std::int32_t idl = std::int32_t(2 * k), idr = idl + 1;
  auto claim_at = [&](double x, double y, std::int32_t id) {
    const int i = ifloor(y) - oy, j = ifloor(x) - ox;
    if (inside(i, j, W, H)) claim(band[std::size_t(i) * W + j], id);
  };
  for (const Sample& p : out.samples) {
    const int i = ifloor(p.y) - oy, j = ifloor(p.x) - ox;
    if (inside(i, j, W, H))
      store_relaxed(band[std::size_t(i) * W + j], kBlock);
    const double nx = p.ty, ny = -p.tx;  // left normal
    if (nx == 0 && ny == 0) continue;
    for (int s = 1; s <= steps; ++s) {
      const double t = 0.5 * s;
      claim_at(p.x + t * nx, p.y + t * ny, idl);
      claim_at(p.x - t * nx, p.y - t * ny, idr);
    }
  }

  Rgb jprev(0);
  const std::vector<Sample>& S = out.samples;
  std::size_t v = 0;
  auto push = [&](std::size_t p, std::size_t q, double t, double ts, double sgn, const Rgb& g,
                  bool aa) {
    out.jumps.push_back({std::uint32_t(p), std::uint32_t(q), float(t), {float(g[0]), float(g[1]), float(g[2])}});
    out.aa.push_back(aa);
    if (keep_sources) out.sources.push_back({std::uint32_t(v), float(ts), float(sgn)});
  };
  for (v = 0; v < S.size(); ++v) {
    const Sample& B = S[v];
    const Rgb jb = cv.left_color(B.s) - cv.right_color(B.s);
    if (B.connected && v > 0) {
      const Sample& A = S[v - 1];
      const double ax = A.x, ay = A.y, bx = B.x, by = B.y;
      const bool ydom = std::fabs(by - ay) >= std::fabs(bx - ax);
      // Row lines y = i + 0.5: edges (i, j)-(i, j+1), jump (cl-cr)·sign(dy).
      if (ay != by) {
        const double lo = std::min(ay, by), hi = std::max(ay, by);
        const int i0 = std::max(oy, int(std::ceil(lo - 0.5))), i1 = std::min(oy + H - 1, ifloor(hi - 0.5));
        const double sgn = by > ay ? 1.0 : -1.0;
        for (int i = i0; i <= i1; ++i) {
          const double cy = i + 0.5;
          if ((ay < cy) == (by < cy)) continue;
          const double t = (cy - ay) / (by - ay);
          const double x = ax + t * (bx - ax);
          const int j = ifloor(x - 0.5);
          if (j < ox || j >= ox + W - 1) continue;
          const std::size_t p = std::size_t(i - oy) * W + (j - ox);
          push(p, p + 1, x - (j + 0.5), t, sgn, (jprev + (jb - jprev) * t) * sgn, ydom);
        }
      }
      // Column lines x = j + 0.5: edges (i, j)-(i+1, j), jump -(cl-cr)·sign(dx).
      if (ax != bx) {
        const double lo = std::min(ax, bx), hi = std::max(ax, bx);
        const int j0 = std::max(ox, int(std::ceil(lo - 0.5))), j1 = std::min(ox + W - 1, ifloor(hi - 0.5));
        const double sgn = bx > ax ? -1.0 : 1.0;
        for (int j = j0; j <= j1; ++j) {
          const double cx = j + 0.5;
          if ((ax < cx) == (bx < cx)) continue;
          const double t = (cx - ax) / (bx - ax);
          const double y = ay + t * (by - ay);
          const int i = ifloor(y - 0.5);
          if (i < oy || i >= oy + H - 1) continue;
          const std::size_t p = std::size_t(i - oy) * W + (j - ox);
          push(p, p + W, y - (i + 0.5), t, sgn, (jprev + (jb - jprev) * t) * sgn, !ydom);
        }
      }
    }
    jprev = jb;
  }
}

}  // namespace

RasterResult rasterize(const Document& doc, const Frame& fr, double offset, Grid& g, Grid* blur,
                       double blur_scale, RasterScratch& sc) {
  RasterResult res;
  const int W = g.W, H = g.H;
  const std::size_t N = g.size();
  const bool ring = fr.ring != 0;
  auto on_ring = [&](int i, int j) { return ring && fr.on_ring(i, j, W, H); };
  const double d = std::max(0.0, offset);
  const std::size_t nc = doc.curves.size();
  const bool par = N > kParallelMin;

  // 0. Clear: stencil, unknowns, right-hand sides; a counts sources until
  // step 3 (the preset ring keeps its u and a).
  sc.band.resize(N);
  sc.src.resize(N);
  parallel_rows(H, row_grain(W), par, [&](int i) {
    const std::size_t o = std::size_t(i) * W;
    std::fill_n(sc.band.data() + o, W, kNone);
    std::fill_n(sc.src.data() + o, W, kNone);
    for (int c = 0; c < 3; ++c) std::fill_n(g.b[c].data() + o, W, 0.f);
    const int j0 = fr.ring_left();
    const int j1 = fr.ring & Frame::kRingRight ? W - 1 : W;
    if ((i == 0 && (fr.ring & Frame::kRingTop)) || (i == H - 1 && (fr.ring & Frame::kRingBottom))) return;
    for (int c = 0; c < 3; ++c) std::fill(g.u[c].data() + o + j0, g.u[c].data() + o + j1, 0.f);
    std::fill(g.a.data() + o + j0, g.a.data() + o + j1, 0.f);
    if (blur) {
      std::fill_n(blur->b[0].data() + o, W, 0.f);
      std::fill(blur->u[0].data() + o + j0, blur->u[0].data() + o + j1, 0.f);
      std::fill(blur->a.data() + o + j0, blur->a.data() + o + j1, 0.f);
    }
  });
  if (blur) {  // the ring rows' b (skipped above)
    if (fr.ring & Frame::kRingTop) std::fill_n(blur->b[0].data(), W, 0.f);
    if (fr.ring & Frame::kRingBottom) std::fill_n(blur->b[0].data() + std::size_t(H - 1) * W, W, 0.f);
  }

  // 1. Per curve: samples, band claims and blocks, jumps.
  if (sc.curves.size() < nc) sc.curves.resize(nc);
  parallel_rows(nc, 4, par, [&](std::size_t k) {
    raster_curve(doc.curves[k], k, fr, d, W, H, sc.band.data(), sc.keep_sources, sc.curves[k]);
  });

  // 2. Colour-source placement at distance d (stencil test).
  auto target = [&](const Sample& p, int side, std::size_t* q) {
    return source_pixel(p, side, d, W, H, fr, q);
  };
  struct Counts {
    std::size_t dropped = 0, outside = 0, in_grid = 0;
  };
  const Counts c = dcurves::parallel_reduce(nc, 4, Counts{}, [&](std::size_t k0, std::size_t k1) {
    Counts n;
    for (std::size_t k = k0; k < k1; ++k)
      for (const Sample& p : sc.curves[k].samples) {
        n.in_grid += inside(ifloor(p.y) - fr.oy, ifloor(p.x) - fr.ox, W, H);
        if (p.tx == 0 && p.ty == 0) continue;
        for (int side = 0; side < 2; ++side) {
          std::size_t q;
          if (!target(p, side, &q)) {
            ++n.outside;
            continue;
          }
          const std::int32_t id = std::int32_t(2 * k + side);
          if (sc.band[q] != kNone && sc.band[q] != id) ++n.dropped;
          else n.dropped += place(sc.src[q], id);
        }
      }
    return n;
  }, [](Counts a, Counts b) { return Counts{a.dropped + b.dropped, a.outside + b.outside, a.in_grid + b.in_grid}; },
     par ? 0 : 1);
  res.dropped = c.dropped;
  res.outside = c.outside;
  res.inside = c.in_grid;

  // 3. Accumulate the kept sources: a pixel's sources all come from one
  // claimant, hence one curve, so its sum is taken by one thread in order.
  parallel_rows(nc, 4, par, [&](std::size_t k) {
    const Curve& cv = doc.curves[k];
    for (const Sample& p : sc.curves[k].samples) {
      if (p.tx == 0 && p.ty == 0) continue;
      for (int side = 0; side < 2; ++side) {
        std::size_t q;
        if (!target(p, side, &q) || sc.src[q] != std::int32_t(2 * k + side)) continue;
        const Rgb col = side == 0 ? cv.left_color(p.s) : cv.right_color(p.s);
        for (int c = 0; c < 3; ++c) g.u[c][q] += float(col[c]);
        g.a[q] += 1.f;
      }
    }
  });

  // 4. Resolve: fixed pixels hold the averaged source, free pixels a = 1/n.
  res.sources = dcurves::parallel_reduce(std::size_t(H), row_grain(W), std::size_t(0), [&](std::size_t i0, std::size_t i1) {
    std::size_t sources = 0;
    for (int i = int(i0); i < int(i1); ++i)
      for (int j = 0; j < W; ++j) {
        if (on_ring(i, j)) continue;
        const std::size_t q = std::size_t(i) * W + j;
        if (sc.src[q] >= 0) {
          const float inv = 1.f / g.a[q];
          for (int c = 0; c < 3; ++c) g.u[c][q] *= inv;
          g.a[q] = 0.f;
          ++sources;
        } else {
          for (int c = 0; c < 3; ++c) g.u[c][q] = 0.f;
          const int n = g.neighbours(i, j);
          g.a[q] = n ? 1.f / float(n) : 0.f;
        }
      }
    return sources;
  }, [](std::size_t a, std::size_t b) { return a + b; }, par ? 0 : 1);
  if (res.sources == 0 && !ring && N > 0) {
    g.a[0] = 0.f;  // regular system: pixel (0,0) fixed to 0 (black)
    for (int c = 0; c < 3; ++c) g.u[c][0] = 0.f;
  }

  // 5. Jumps, summed in curve order; the dominant-axis ones kept for antialias().
  sc.crossings.clear();
  for (std::size_t k = 0; k < nc; ++k) {
    const CurveRaster& cr = sc.curves[k];
    for (std::size_t x = 0; x < cr.jumps.size(); ++x) {
      const Crossing& j = cr.jumps[x];
      for (int c = 0; c < 3; ++c) {
        g.b[c][j.p] += j.g[c];
        g.b[c][j.q] -= j.g[c];
      }
      if (cr.aa[x]) sc.crossings.push_back(j);
    }
  }

  // 6. Blur values on the pixels the curves pass through (§2.2.3), summed
  // in curve order; a counts them until resolved.
  if (blur) {
    Grid& bg = *blur;
    const double cap = kBlurCap * (fr.image_w > 0 ? saturation_sigma(fr.image_w, fr.image_h) : saturation_sigma(W, H));
    auto value = [&](double sigma) { return float(std::min(sigma * blur_scale, cap)); };
    for (std::size_t k = 0; k < nc; ++k) {
      const Curve& cv = doc.curves[k];
      const bool constant = cv.blur.size() <= 1;
      const float s0 = value(cv.blur_sigma(0));
      for (const Sample& p : sc.curves[k].samples) {
        const int i = ifloor(p.y) - fr.oy, j = ifloor(p.x) - fr.ox;
        if (!inside(i, j, W, H) || on_ring(i, j)) continue;
        const std::size_t q = std::size_t(i) * W + j;
        bg.u[0][q] += constant ? s0 : value(cv.blur_sigma(p.s));
        bg.a[q] += 1.f;
      }
    }
    struct MaxAny {
      float smax = 0;
      int any = 0;
    };
    const MaxAny ma = dcurves::parallel_reduce(std::size_t(H), row_grain(W), MaxAny{}, [&](std::size_t i0, std::size_t i1) {
      MaxAny m;
      for (int i = int(i0); i < int(i1); ++i)
        for (int j = 0; j < W; ++j) {
          const std::size_t q = std::size_t(i) * W + j;
          if (on_ring(i, j)) {
            m.smax = std::max(m.smax, bg.u[0][q]);
            continue;
          }
          if (bg.a[q] > 0) {
            bg.u[0][q] /= bg.a[q];
            bg.a[q] = 0.f;
            m.smax = std::max(m.smax, bg.u[0][q]);
            m.any = 1;
          } else {
            const int n = bg.neighbours(i, j);
            bg.a[q] = n ? 1.f / float(n) : 0.f;
          }
        }
      return m;
    }, [](MaxAny a, MaxAny b) { return MaxAny{std::max(a.smax, b.smax), std::max(a.any, b.any)}; }, par ? 0 : 1);
    const float smax = ma.smax;
    const int any = ma.any;
    res.max_sigma = smax;
    if (!any && !ring && N > 0) bg.a[0] = 0.f;
  }
  return res;
}

void antialias(Grid& g, const RasterScratch& sc) {
  for (const Crossing& x : sc.crossings) {
    const float wp = std::max(0.f, 0.5f - x.t), wq = std::max(0.f, x.t - 0.5f);
    for (int c = 0; c < 3; ++c) {
      g.u[c][x.p] += wp * x.g[c];
      g.u[c][x.q] -= wq * x.g[c];
    }
  }
}

RasterResult rasterize_canvas(const Document& doc, int width, Grid& g) {
  Frame fr;
  fr.sx = fr.sy = width / doc.canvas.width;
  const int height = std::max(1, int(std::lround(width * doc.canvas.height / doc.canvas.width)));
  g.resize(width, height, 3);
  RasterScratch sc;
  return rasterize(doc, fr, 3, g, nullptr, 1, sc);
}

}  // namespace dcurves::raster
