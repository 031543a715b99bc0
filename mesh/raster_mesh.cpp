// SPDX-License-Identifier: GPL-3.0-or-later
// Triangle rasterizer for solved meshes (outputs.h): vertices snapped to
// 1/256 output px, exact integer edge functions, top-left fill rule, one
// exact span per triangle row; triangles are binned into cache-sized bands
// of rows, which threads take one at a time.
#include "raster_mesh.h"

#include <dcurves/core/parallel.h>
#include <dcurves/mesh/outputs.h>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/Sparse>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cstring>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <thread>
#include <unordered_map>

namespace dcurves {

namespace meshout {

Status check_mesh(const Mesh& m) {
  const double cw = m.canvas.width, ch = m.canvas.height;
  if (!(cw > 0) || !(ch > 0) || !std::isfinite(cw) || !std::isfinite(ch))
    return make_error(ErrorCode::Argument, "mesh: the canvas has no area");
  const std::size_t n = m.positions.size();
  if (m.colors.size() != n || m.sigma.size() != n)
    return make_error(ErrorCode::Argument, "mesh: positions, colors and sigma differ in size");
  for (const Vec2& p : m.positions)
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
      return make_error(ErrorCode::Argument, "mesh: a vertex position is not finite");
  for (const auto& t : m.triangles)
    for (std::uint32_t v : t)
      if (v >= n) return make_error(ErrorCode::Argument, "mesh: a triangle index is out of range");
  return Ok{};
}

int thread_count(int threads) {
  if (threads > 0) return threads;
  return std::min(dcurves::max_threads(), 256);
}

std::string number(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s = buf;
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

}  // namespace meshout

namespace {

constexpr std::int64_t kSub = 256;                       // fixed point: 1/256 px
constexpr double kMaxPx = double(std::int64_t(1) << 21);  // |coordinate| bound, px

// One triangle, set up for the output grid: corners in fixed point with
// pixel centre (i, j) at (256 j, 256 i), attributes (r, g, b, sigma).
struct Tri {
  std::int64_t X[3], Y[3];
  int i0 = 0, i1 = -1, j0 = 0, j1 = -1;  // candidate pixel rows/columns
  double invA = 0;
  float a[3][4];
  std::uint32_t id = 0;  // index in mesh.triangles
};

// Calls f(tri) for every triangle that may cover a pixel centre of rows
// [b0, b1) of the W x H grid over `r`, set up on the fly (no allocation).
// bary: attributes are the barycentric coordinates (corner k: unit vector
// k) instead of colour and sigma. False if a triangle in the image lies
// farther than kMaxPx (too zoomed for the fixed point).
// ids: only these triangles (n of them), else all.
template <class F>
bool for_each_tri(const Mesh& m, int W, int H, const Viewport& r, int b0, int b1, bool bary, F&& f,
                  const std::uint32_t* ids = nullptr, std::size_t n_ids = 0) {
  const double sx = W / r.width, sy = H / r.height;
  const std::size_t n = ids ? n_ids : m.triangles.size();
  bool ok = true;
  Tri s;
  for (std::size_t q = 0; q < n; ++q) {
    const std::size_t k = ids ? ids[q] : q;
    const auto& tri = m.triangles[k];
    double px[3], py[3];
    for (int c = 0; c < 3; ++c) {
      const Vec2 p = m.positions[tri[c]];
      px[c] = (p.x - r.x) * sx - 0.5;
      py[c] = (p.y - r.y) * sy - 0.5;
    }
    const double y0 = std::min({py[0], py[1], py[2]}), y1 = std::max({py[0], py[1], py[2]});
    if (y1 < b0 - 1 || y0 > b1) continue;  // no centre of the band can be inside
    const double x0 = std::min({px[0], px[1], px[2]}), x1 = std::max({px[0], px[1], px[2]});
    if (x1 < -1 || x0 > W) continue;
    if (std::max({-x0, x1, -y0, y1}) > kMaxPx) {
      ok = false;
      continue;
    }
    for (int c = 0; c < 3; ++c) {
      s.X[c] = std::llround(px[c] * kSub);
      s.Y[c] = std::llround(py[c] * kSub);
    }
    const std::int64_t A = (s.X[1] - s.X[0]) * (s.Y[2] - s.Y[0]) - (s.Y[1] - s.Y[0]) * (s.X[2] - s.X[0]);
    if (A <= 0) continue;  // degenerate (or folded by snapping): covers no centre
    auto ceil_div = [](std::int64_t v) { return v >= 0 ? (v + kSub - 1) / kSub : -((-v) / kSub); };
    auto floor_div = [](std::int64_t v) { return v >= 0 ? v / kSub : -((-v + kSub - 1) / kSub); };
    s.i0 = int(std::max<std::int64_t>(b0, ceil_div(std::min({s.Y[0], s.Y[1], s.Y[2]}))));
    s.i1 = int(std::min<std::int64_t>(std::min(H, b1) - 1, floor_div(std::max({s.Y[0], s.Y[1], s.Y[2]}))));
    s.j0 = int(std::max<std::int64_t>(0, ceil_div(std::min({s.X[0], s.X[1], s.X[2]}))));
    s.j1 = int(std::min<std::int64_t>(W - 1, floor_div(std::max({s.X[0], s.X[1], s.X[2]}))));
    if (s.i0 > s.i1 || s.j0 > s.j1) continue;
    s.invA = 1.0 / double(A);
    for (int c = 0; c < 3; ++c) {
      const Rgb& col = m.colors[tri[c]];
      s.a[c][0] = bary ? float(c == 0) : float(col.r);
      s.a[c][1] = bary ? float(c == 1) : float(col.g);
      s.a[c][2] = bary ? float(c == 2) : float(col.b);
      s.a[c][3] = bary ? 0.f : m.sigma[tri[c]];
    }
    s.id = std::uint32_t(k);
    f(static_cast<const Tri&>(s));
  }
  return ok;
}

// Calls span(i, lo, hi, base[4], slope[4]) for every row i in [b0, b1) of
// the triangle with covered centres j in [lo, hi]; attribute q at column j is
// base[q] + (j - lo) * slope[q].
template <class Span>
void raster_tri(const Tri& s, int b0, int b1, Span&& span) {
  const int i0 = std::max(s.i0, b0), i1 = std::min(s.i1, b1 - 1);
  if (i0 > i1) return;
  // Edge k is opposite corner k: from corner a = k+1 to b = k+2;
  // E_k(P) = cross(b - a, P - a) >= 0 inside; E_k / A is corner k's weight.
  std::int64_t dx[3], dy[3], sj[3], bias[3];
  double inv[3];  // 1 / sj: span bounds are estimated, then made exact
  double slope[4] = {0, 0, 0, 0};
  for (int k = 0; k < 3; ++k) {
    const int a = (k + 1) % 3, b = (k + 2) % 3;
    dx[k] = s.X[b] - s.X[a];
    dy[k] = s.Y[b] - s.Y[a];
    sj[k] = -dy[k] * kSub;
    inv[k] = sj[k] ? 1.0 / double(sj[k]) : 0.0;
    // Top-left rule: a centre on the edge belongs to this triangle iff the
    // edge points down, or exactly left (y down). A shared edge runs the
    // opposite way in the neighbour, so exactly one of the two takes it.
    bias[k] = (dy[k] > 0 || (dy[k] == 0 && dx[k] < 0)) ? 0 : -1;
    for (int q = 0; q < 4; ++q) slope[q] += double(s.a[k][q]) * double(sj[k]) * s.invA;
  }
  float fslope[4];
  for (int q = 0; q < 4; ++q) fslope[q] = float(slope[q]);
  for (int i = i0; i <= i1; ++i) {
    std::int64_t row[3];
    int lo = s.j0, hi = s.j1;
    for (int k = 0; k < 3; ++k) {
      const int a = (k + 1) % 3;
      // E_k at (column 0, row i).
      row[k] = dx[k] * (std::int64_t(i) * kSub - s.Y[a]) + dy[k] * s.X[a];
      const std::int64_t e = row[k] + bias[k], st = sj[k];
      auto in = [&](std::int64_t j) { return e + j * st >= 0; };
      if (st == 0) {
        if (e < 0) lo = hi + 1;
      } else if (st > 0) {
        // Smallest j with e + j st >= 0.
        double jd = std::ceil(-double(e) * inv[k]);
        jd = std::clamp(jd, double(lo) - 1, double(hi) + 1);
        std::int64_t j = std::int64_t(jd);
        while (j <= hi && !in(j)) ++j;
        while (j > lo && in(j - 1)) --j;
        lo = int(std::max<std::int64_t>(lo, j));
      } else {
        // Largest j with e + j st >= 0.
        double jd = std::floor(-double(e) * inv[k]);
        jd = std::clamp(jd, double(lo) - 1, double(hi) + 1);
        std::int64_t j = std::int64_t(jd);
        while (j >= lo && !in(j)) --j;
        while (j < hi && in(j + 1)) ++j;
        hi = int(std::min<std::int64_t>(hi, j));
      }
      if (lo > hi) break;
    }
    if (lo > hi) continue;
    float base[4];
    for (int q = 0; q < 4; ++q) {
      double v = 0;
      for (int k = 0; k < 3; ++k) v += double(s.a[k][q]) * double(row[k]);
      base[q] = float(v * s.invA + double(lo) * slope[q]);
    }
    span(i, lo, hi, base, fslope);
  }
}

// Triangles binned by bands of `rows` output rows, so that a thread fills
// one cache-sized band at a time (at 4096 px the image is 180 MB: in mesh
// order the triangles' writes miss the caches and cost 10x the pixels).
// Band b holds ids[start[b] .. start[b + 1]), every triangle whose candidate
// rows meet it, in mesh order.
struct Bands {
  int rows = 1, count = 1;
  std::vector<std::uint32_t> start, ids;
};

Bands bin_triangles(const Mesh& m, int W, int H, const Viewport& r) {
  Bands b;
  b.rows = std::max(16, 65536 / W);  // ~1 MB of colour and sigma per band
  b.count = (H + b.rows - 1) / b.rows;
  const double sx = W / r.width, sy = H / r.height;
  const std::size_t n = m.triangles.size();
  std::vector<std::int32_t> first(n, -1), last(n, -2);
  b.start.assign(std::size_t(b.count) + 1, 0);
  for (std::size_t k = 0; k < n; ++k) {
    const auto& t = m.triangles[k];
    double y0 = 1e300, y1 = -1e300, x0 = 1e300, x1 = -1e300;
    for (int c = 0; c < 3; ++c) {
      const Vec2 p = m.positions[t[c]];
      const double px = (p.x - r.x) * sx - 0.5, py = (p.y - r.y) * sy - 0.5;
      y0 = std::min(y0, py), y1 = std::max(y1, py), x0 = std::min(x0, px), x1 = std::max(x1, px);
    }
    // The same test as for_each_tri, one row of slack for the snapping.
    if (!(y1 >= -1 && y0 <= H && x1 >= -1 && x0 <= W)) continue;
    const int f = std::clamp(int(std::floor(std::max(y0, -1.0))) - 1, 0, H - 1) / b.rows;
    const int l = std::clamp(int(std::ceil(std::min(y1, double(H)))) + 1, 0, H - 1) / b.rows;
    first[k] = f, last[k] = l;
    for (int q = f; q <= l; ++q) ++b.start[std::size_t(q) + 1];
  }
  for (int q = 0; q < b.count; ++q) b.start[std::size_t(q) + 1] += b.start[std::size_t(q)];
  b.ids.resize(b.start.back());
  std::vector<std::uint32_t> fill(b.start.begin(), b.start.end() - 1);
  for (std::size_t k = 0; k < n; ++k)
    for (int q = first[k]; q <= last[k]; ++q) b.ids[fill[std::size_t(q)]++] = std::uint32_t(k);
  return b;
}

// Runs band(t, q) for every band q on up to T threads of the pool, bands
// taken in order; t < T: the thread's slot (per-thread scratch).
template <class F>
void for_each_band(int T, int count, F&& band) {
  dcurves::parallel_for_slot(std::size_t(std::max(count, 0)), 1, [&](int t, std::size_t b, std::size_t e) {
    for (std::size_t q = b; q < e; ++q) band(t, int(q));
  }, std::max(T, 1));
}

Result<Viewport> resolve_rect(const Mesh& mesh, const std::optional<Viewport>& rect) {
  Viewport r{0, 0, mesh.canvas.width, mesh.canvas.height};
  if (rect) {
    r = *rect;
    if (!std::isfinite(r.x) || !std::isfinite(r.y) || !std::isfinite(r.width) ||
        !std::isfinite(r.height) || !(r.width > 0) || !(r.height > 0))
      return make_error(ErrorCode::Argument, "viewport width and height must be positive");
  }
  return r;
}

Status check_size(int W, int H, int threads) {
  if (W <= 0 || H <= 0 || W > 65536 || H > 65536 || double(W) * H > 268435456.0)
    return make_error(ErrorCode::Argument, "mesh raster: size must be 1..65536 per side, 2^28 pixels at most");
  if (threads < 0) return make_error(ErrorCode::Argument, "threads must not be negative");
  return Ok{};
}

const char* kTooFar =
    "mesh raster: the viewport zooms so far that a triangle lies more than 2^21 px away";

}  // namespace

namespace meshout {

Result<std::vector<std::uint8_t>> coverage_count(const Mesh& mesh, int W, int H,
                                                 const std::optional<Viewport>& rect, int threads) {
  if (Status st = check_mesh(mesh); !st) return st.error();
  if (Status st = check_size(W, H, threads); !st) return st.error();
  auto r = resolve_rect(mesh, rect);
  if (!r) return r.error();
  const Bands bands = bin_triangles(mesh, W, H, *r);
  const int T = std::min(thread_count(threads), bands.count);
  std::vector<std::uint8_t> count(std::size_t(W) * H, 0);
  std::vector<char> far(T, 0);
  for_each_band(T, bands.count, [&](int t, int q) {
    const int b0 = q * bands.rows, b1 = std::min(H, b0 + bands.rows);
    const std::uint32_t* ids = bands.ids.data() + bands.start[q];
    if (!for_each_tri(mesh, W, H, *r, b0, b1, false, [&](const Tri& s) {
          raster_tri(s, b0, b1, [&](int i, int lo, int hi, const float*, const float*) {
            std::uint8_t* c = count.data() + std::size_t(i) * W;
            for (int j = lo; j <= hi; ++j) c[j] = std::uint8_t(std::min(255, c[j] + 1));
          });
        }, ids, bands.start[q + 1] - bands.start[q]))
      far[t] = 1;
  });
  if (std::count(far.begin(), far.end(), 1)) return make_error(ErrorCode::Limit, kTooFar);
  return count;
}

}  // namespace meshout

Status rasterize_mesh(const Mesh& mesh, int W, int H, MeshRaster& out, const std::optional<Viewport>& rect,
                      int threads) {
  if (Status st = meshout::check_mesh(mesh); !st) return st;
  if (Status st = check_size(W, H, threads); !st) return st;
  auto r = resolve_rect(mesh, rect);
  if (!r) return r.error();
  const Bands bands = bin_triangles(mesh, W, H, *r);
  const int T = std::min(meshout::thread_count(threads), bands.count);
  std::vector<char> far(T, 0);
  const std::size_t N = std::size_t(W) * H;
  // A new buffer comes zeroed; a reused one is cleared band by band.
  const bool fresh = out.image.rgb.size() != 3 * N || out.sigma.size() != N;
  out.image.width = W;
  out.image.height = H;
  if (fresh) {
    out.image.rgb.assign(3 * N, 0.f);
    out.sigma.assign(N, 0.f);
  }
  // A reused buffer: pixels no triangle covers (outside the mesh) must read
  // 0. Instead of clearing the band first (16 B a pixel), a byte mask of
  // the band records the spans written and the rest is cleared after.
  std::vector<std::vector<std::uint8_t>> masks(fresh ? 0 : T);
  for_each_band(T, bands.count, [&](int t, int band) {
    const int b0 = band * bands.rows, b1 = std::min(H, b0 + bands.rows);
    float* rgb = out.image.rgb.data();
    float* sig = out.sigma.data();
    std::uint8_t* covered = nullptr;
    if (!fresh) {
      masks[t].assign(std::size_t(b1 - b0) * W, 0);
      covered = masks[t].data();
    }
    const std::uint32_t* ids = bands.ids.data() + bands.start[band];
    const std::size_t n_ids = bands.start[band + 1] - bands.start[band];
    if (!for_each_tri(mesh, W, H, *r, b0, b1, false, [&](const Tri& s) {
      raster_tri(s, b0, b1, [&](int i, int lo, int hi, const float* base, const float* sl) {
        float* p = rgb + 3 * (std::size_t(i) * W + lo);
        float* q = sig + std::size_t(i) * W + lo;
        const int n = hi - lo + 1;
        if (covered) std::memset(covered + std::size_t(i - b0) * W + lo, 1, std::size_t(n));
        for (int k = 0; k < n; ++k) {
          const float f = float(k);
          p[3 * k + 0] = base[0] + f * sl[0];
          p[3 * k + 1] = base[1] + f * sl[1];
          p[3 * k + 2] = base[2] + f * sl[2];
          q[k] = std::max(0.f, base[3] + f * sl[3]);
        }
      });
        }, ids, n_ids))
      far[t] = 1;
    if (covered) {
      const std::size_t n = std::size_t(b1 - b0) * W, o = std::size_t(b0) * W;
      for (std::size_t k = 0; k < n; ++k)
        if (!covered[k]) {
          rgb[3 * (o + k)] = rgb[3 * (o + k) + 1] = rgb[3 * (o + k) + 2] = 0.f;
          sig[o + k] = 0.f;
        }
    }
  });
  if (std::count(far.begin(), far.end(), 1)) return make_error(ErrorCode::Limit, kTooFar);
  return Ok{};
}

Result<MeshRaster> rasterize_mesh(const Mesh& mesh, int W, int H, const std::optional<Viewport>& rect,
                                  int threads) {
  MeshRaster out;
  if (Status st = rasterize_mesh(mesh, W, H, out, rect, threads); !st) return st.error();
  return out;
}

Result<Image> render_mesh(const Mesh& mesh, const RenderOptions& o) {
  if (Status st = meshout::check_mesh(mesh); !st) return st.error();
  if (o.threads < 0) return make_error(ErrorCode::Argument, "threads must not be negative");
  Document d;
  d.canvas = mesh.canvas;
  auto sz = output_size(d, o);
  if (!sz) return sz.error();
  const Viewport r = o.viewport ? *o.viewport : Viewport{0, 0, mesh.canvas.width, mesh.canvas.height};
  const int W = sz->width, H = sz->height;
  const double sx = W / r.width, sy = H / r.height, k = std::sqrt(sx * sy);
  float smax = 0;
  for (float s : mesh.sigma) smax = std::max(smax, s);
  const bool blur = o.blur && smax * k >= 0.05;
  // A viewport gets a margin of whole output pixels inside the canvas, so
  // the blur sees the neighbourhood the full render would.
  int mx0 = 0, my0 = 0, mx1 = 0, my1 = 0;
  if (blur && o.viewport) {
    const int m = std::min(128, 8 + int(std::ceil(3 * smax * k)));
    auto room = [&](double canvas_px, double scale) {
      return std::clamp(int(std::floor(canvas_px * scale + 1e-9)), 0, m);
    };
    mx0 = room(r.x, sx);
    my0 = room(r.y, sy);
    mx1 = room(mesh.canvas.width - (r.x + r.width), sx);
    my1 = room(mesh.canvas.height - (r.y + r.height), sy);
  }
  const int GW = W + mx0 + mx1, GH = H + my0 + my1;
  const Viewport g{r.x - mx0 / sx, r.y - my0 / sy, GW / sx, GH / sy};
  auto ras = rasterize_mesh(mesh, GW, GH, g, o.threads);
  if (!ras) return ras.error();
  if (!blur) return std::move(ras->image);
  for (float& s : ras->sigma) s = float(s * k);
  if (Status st = apply_blur(ras->image, ras->sigma, o.threads); !st) return st.error();
  if (GW == W && GH == H) return std::move(ras->image);
  Image img;
  img.width = W;
  img.height = H;
  img.rgb.resize(std::size_t(W) * H * 3);
  for (int i = 0; i < H; ++i)
    std::copy_n(ras->image.pixel(i + my0, mx0), 3 * std::size_t(W), img.pixel(i, 0));
  return img;
}

Result<std::vector<Rgb>> export_colors(const Mesh& mesh, ExportBlur mode, int threads) {
  if (Status st = meshout::check_mesh(mesh); !st) return st.error();
  if (threads < 0) return make_error(ErrorCode::Argument, "threads must not be negative");
  float smax = 0;
  for (float s : mesh.sigma) smax = std::max(smax, s);
  if (mode == ExportBlur::None || smax < 0.025f) return mesh.colors;
  // The blurred FEM raster at 2 px per canvas px (longest side <= 4096).
  const double cw = mesh.canvas.width, ch = mesh.canvas.height;
  RenderOptions ro;
  ro.scale = std::min(2.0, 4096 / std::max(cw, ch));
  ro.threads = threads;
  auto img = render_mesh(mesh, ro);
  if (!img) return img.error();
  const double sx = img->width / cw, sy = img->height / ch;
  auto sample = [&](Vec2 p) {
    const double gx = std::clamp(p.x * sx - 0.5, 0.0, img->width - 1.0);
    const double gy = std::clamp(p.y * sy - 0.5, 0.0, img->height - 1.0);
    const int x0 = std::min(int(gx), img->width - 2 < 0 ? 0 : img->width - 2);
    const int y0 = std::min(int(gy), img->height - 2 < 0 ? 0 : img->height - 2);
    const int x1 = std::min(x0 + 1, img->width - 1), y1 = std::min(y0 + 1, img->height - 1);
    const double tx = gx - x0, ty = gy - y0;
    Rgb c;
    for (int q = 0; q < 3; ++q) {
      const double a = img->pixel(y0, x0)[q] + tx * (img->pixel(y0, x1)[q] - img->pixel(y0, x0)[q]);
      const double b = img->pixel(y1, x0)[q] + tx * (img->pixel(y1, x1)[q] - img->pixel(y1, x0)[q]);
      c[q] = a + ty * (b - a);
    }
    return c;
  };
  // A vertex that shares its position with another (a curve vertex, one
  // copy per side) samples inside its own side: a third of its mean edge
  // length towards the mean centroid of its triangles. Others sample at
  // their position.
  const std::size_t n = mesh.positions.size();
  struct Key {
    std::size_t operator()(const Vec2& p) const {
      return std::hash<double>()(p.x) * 1000003u ^ std::hash<double>()(p.y);
    }
  };
  std::unordered_map<Vec2, int, Key> seen;
  seen.reserve(n);
  for (const Vec2& p : mesh.positions) ++seen[p];
  std::vector<Vec2> dir(n, Vec2(0));
  std::vector<double> len(n, 0);
  std::vector<int> deg(n, 0);
  for (const auto& t : mesh.triangles) {
    const Vec2 c = (mesh.positions[t[0]] + mesh.positions[t[1]] + mesh.positions[t[2]]) / 3.0;
    for (int k = 0; k < 3; ++k) {
      const Vec2 p = mesh.positions[t[k]];
      dir[t[k]] += c - p;
      len[t[k]] += glm::length(mesh.positions[t[(k + 1) % 3]] - p) +
                   glm::length(mesh.positions[t[(k + 2) % 3]] - p);
      deg[t[k]] += 2;
    }
  }
  std::vector<Rgb> out(n);
  for (std::size_t v = 0; v < n; ++v) {
    Vec2 p = mesh.positions[v];
    const double dl = glm::length(dir[v]);
    if (seen[p] > 1 && dl > 0 && deg[v] > 0) p += dir[v] / dl * (len[v] / deg[v] / 3);
    out[v] = sample(p);
  }
  if (mode == ExportBlur::Sample) return out;

  // Fit: least squares over the raster's pixel centres, sum_p (sum_i c_i
  // lambda_i(p) - B(p))^2 + r sum_i (c_i - sample_i)^2, r = 0.05 (a vertex no
  // centre sees keeps its sample). Normal equations by conjugate gradients.
  const int W = img->width, H = img->height;
  std::vector<std::array<double, 6>> M(mesh.triangles.size(), std::array<double, 6>{});
  std::vector<std::array<double, 9>> b(mesh.triangles.size(), std::array<double, 9>{});
  for_each_tri(mesh, W, H, Viewport{0, 0, cw, ch}, 0, H, true, [&](const Tri& s) {
    raster_tri(s, 0, H, [&](int i, int lo, int hi, const float* base, const float* sl) {
      auto& m = M[s.id];
      auto& r = b[s.id];
      for (int j = lo; j <= hi; ++j) {
        const double t = j - lo, l0 = base[0] + t * sl[0], l1 = base[1] + t * sl[1], l2 = base[2] + t * sl[2];
        m[0] += l0 * l0, m[1] += l1 * l1, m[2] += l2 * l2, m[3] += l0 * l1, m[4] += l1 * l2, m[5] += l0 * l2;
        const float* px = img->pixel(i, j);
        for (int q = 0; q < 3; ++q) r[q] += l0 * px[q], r[3 + q] += l1 * px[q], r[6 + q] += l2 * px[q];
      }
    });
  });
  constexpr double kReg = 0.05;
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(mesh.triangles.size() * 9 + n);
  Eigen::MatrixXd rhs(static_cast<Eigen::Index>(n), 3), guess(static_cast<Eigen::Index>(n), 3);
  for (std::size_t v = 0; v < n; ++v)
    for (int q = 0; q < 3; ++q) {
      rhs(Eigen::Index(v), q) = kReg * out[v][q];
      guess(Eigen::Index(v), q) = out[v][q];
    }
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    const auto& m = M[t];
    const double e[3][3] = {{m[0], m[3], m[5]}, {m[3], m[1], m[4]}, {m[5], m[4], m[2]}};
    for (int a = 0; a < 3; ++a) {
      for (int c = 0; c < 3; ++c)
        if (e[a][c] != 0) trip.emplace_back(int(tri[a]), int(tri[c]), e[a][c]);
      for (int q = 0; q < 3; ++q) rhs(tri[a], q) += b[t][3 * a + q];
    }
  }
  for (std::size_t v = 0; v < n; ++v) trip.emplace_back(int(v), int(v), kReg);
  const Eigen::Index N = Eigen::Index(n);
  Eigen::SparseMatrix<double> A(N, N);
  A.setFromTriplets(trip.begin(), trip.end());
  Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper> cg;
  cg.setTolerance(1e-7);
  cg.setMaxIterations(1000);
  cg.compute(A);
  if (cg.info() != Eigen::Success) return make_error(ErrorCode::Internal, "export colours: fit failed");
  const Eigen::MatrixXd x = cg.solveWithGuess(rhs, guess);
  for (std::size_t v = 0; v < n; ++v)
    for (int q = 0; q < 3; ++q) out[v][q] = std::clamp(x(Eigen::Index(v), q), 0.0, 1.0);
  return out;
}

}  // namespace dcurves
