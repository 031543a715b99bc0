// SPDX-License-Identifier: GPL-3.0-or-later
// The render pipeline (thesis ch. 3 §2.2): constraints -> diffusion -> blur,
// and the viewport scheme of §2.2.4.
#include <dcurves/raster/render.h>
#include <dcurves/core/charconv.h>
#include <dcurves/format/memory.h>

#include "blur.h"
#include "constraints.h"
#include "direct.h"
#include "multigrid.h"
#include "pipeline.h"
#include "rows.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <bit>
#include <cstring>
#include <mutex>
#include <type_traits>


namespace dcurves {

namespace {

using raster::Frame;
using raster::Grid;
using raster::kBlurMin;
using raster::kBlurTolerance;
using raster::max_document_sigma;
using raster::parallel_rows;
using raster::row_grain;
using raster::set_threads;
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

constexpr int kCoarseMaxSide = 1024;     // viewport: coarse solve's long side
constexpr double kTileMargin = 64;       // tile: px of margin beyond the tile (before the blur's)
constexpr double kTileMaxMargin = 512;   // tile: the most of it
// tile: the most of the blur's margin (6 sigma); a tile's grid is then at most
// its side + 2·(512 + 768) px a side (docs/SCALE.md: the memory bound).
constexpr double kTileMaxBlurMargin = 768;
constexpr double kPlanMinOffset = 1.5;   // plan: the smallest colour-source offset, coarse px
constexpr double kTileTolerance = 0.25;  // tile and plan: their solves' share of the tolerance

// A number for a message: the shortest text that reads back as v.
std::string shortest(double v) {
  char buf[32];
  auto r = dcurves::to_chars(buf, buf + sizeof buf, v);
  return r.ec == std::errc() ? std::string(buf, r.ptr) : std::string("?");
}

struct Rect {
  double x, y, w, h;
};

Result<Rect> render_rect(const Document& doc, const RenderOptions& o) {
  Rect r{0, 0, doc.canvas.width, doc.canvas.height};
  if (o.viewport) {
    const Viewport& v = *o.viewport;
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.width) ||
        !std::isfinite(v.height) || v.width <= 0 || v.height <= 0)
      return make_error(ErrorCode::Argument, "viewport width and height must be positive");
    r = {v.x, v.y, v.width, v.height};
  }
  if (!(r.w > 0) || !(r.h > 0) || !std::isfinite(r.w) || !std::isfinite(r.h))
    return make_error(ErrorCode::Argument, "the canvas has no area");
  return r;
}

}  // namespace

Result<OutputSize> output_size(const Document& doc, const RenderOptions& o) {
  if (o.tile && o.viewport)
    return make_error(ErrorCode::Argument, "a tile and a viewport cannot be combined (a tile is a part of the whole canvas)");
  auto rr = render_rect(doc, o);
  if (!rr) return rr.error();
  const Rect r = *rr;
  if (o.width < 0 || o.height < 0)
    return make_error(ErrorCode::Argument, "width and height must not be negative");
  if (!std::isfinite(o.scale) || o.scale < 0)
    return make_error(ErrorCode::Argument,
                      "scale must be a finite number >= 0, not " + message_number(o.scale));
  double W, H;
  if (o.width > 0) {
    W = o.width;
    H = std::max(1.0, std::round(o.width * r.h / r.w));
  } else if (o.height > 0) {
    H = o.height;
    W = std::max(1.0, std::round(o.height * r.w / r.h));
  } else if (o.scale > 0) {
    // Rounded up, as the canvas size below (and rsvg-convert's -z, -d):
    // scale 1 is the default size.
    W = std::max(1.0, std::ceil(r.w * o.scale - 1e-9));
    H = std::max(1.0, std::ceil(r.h * o.scale - 1e-9));
  } else {
    W = std::max(1.0, std::ceil(r.w - 1e-9));
    H = std::max(1.0, std::ceil(r.h - 1e-9));
  }
  if (o.tile) {
    // A tiled image: any area; each tile obeys the limit below (run()).
    if (W > 65536 || H > 65536)
      return make_error(ErrorCode::Limit, "a tiled image of " + message_number(W) + "x" + message_number(H) +
                                              " px exceeds the limit (65536 per side)");
    return OutputSize{int(W), int(H)};
  }
  if (W > 65536 || H > 65536 || W * H > 268435456.0)
    return make_error(ErrorCode::Limit, "output of " + message_number(W) + "x" + message_number(H) +
                                            " px exceeds the limit (65536 per side, 2^28 pixels; larger images: tiles)");
  return OutputSize{int(W), int(H)};
}

Result<TileRect> tile_rect(const Tile& t, int W, int H) {
  if (W <= 0 || H <= 0) return make_error(ErrorCode::Argument, "tile_rect: the image has no pixels");
  if (t.cols < 1 || t.rows < 1 || t.cols > W || t.rows > H)
    return make_error(ErrorCode::Argument, "a " + std::to_string(W) + "x" + std::to_string(H) + " px image cannot be cut into " +
                                               std::to_string(t.cols) + "x" + std::to_string(t.rows) +
                                               " tiles (1 to " + std::to_string(W) + " columns, 1 to " +
                                               std::to_string(H) + " rows)");
  if (t.col < 0 || t.col >= t.cols || t.row < 0 || t.row >= t.rows)
    return make_error(ErrorCode::Argument, "tile " + std::to_string(t.col) + "," + std::to_string(t.row) +
                                               " is out of range: columns 0 to " + std::to_string(t.cols - 1) +
                                               ", rows 0 to " + std::to_string(t.rows - 1));
  const auto cut = [](int i, int n, int size) { return int(std::int64_t(i) * size / n); };
  return TileRect{cut(t.col, t.cols, W), cut(t.row, t.rows, H), cut(t.col + 1, t.cols, W), cut(t.row + 1, t.rows, H)};
}

namespace {

// FNV-1a, 64 bits, over the bytes of plain values.
struct Hasher {
  std::uint64_t h = 1469598103934665603ull;
  void bytes(const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ c[i]) * 1099511628211ull;
  }
  template <class T>
  void operator()(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes(&v, sizeof v);
  }
};

}  // namespace

Result<std::uint64_t> plan_key(const Document& doc, const RenderOptions& o) {
  RenderOptions full = o;
  if (!full.tile) full.tile = Tile{};
  auto sz = output_size(doc, full);
  if (!sz) return sz.error();
  Hasher h;
  h(std::uint32_t(0x44435031));  // "DCP1"
  h(sz->width), h(sz->height);
  h(doc.canvas.width), h(doc.canvas.height), h(int(doc.space));
  h(o.offset), h(o.tolerance), h(o.blur), h(int(o.solver)), h(o.preview);
  h(o.background[0]), h(o.background[1]), h(o.background[2]);
  h(doc.curves.size());
  for (const Curve& c : doc.curves) {
    h(c.closed), h(c.points.size()), h(c.left.size()), h(c.right.size()), h(c.blur.size());
    for (const Vec2& p : c.points) h(p.x), h(p.y);
    for (const auto* stops : {&c.left, &c.right})
      for (const ColorStop& s : *stops) h(s.pos), h(s.color[0]), h(s.color[1]), h(s.color[2]);
    for (const BlurStop& b : c.blur) h(b.pos), h(b.sigma);
  }
  return h.h;
}

struct Renderer::Impl {
  raster::Multigrid mg, mgb;
  raster::RasterScratch scratch;
  raster::BlurScratch blur_scratch;
  RenderStats stats;
  std::vector<float> prev[3];
  int prevW = 0, prevH = 0;
  int checkedW = 0, checkedH = 0;  // size of the last memory check that passed
  std::mutex progress_mutex;       // serializes the calls of RenderOptions::progress

  void report(const RenderOptions& o, const char* stage, double fraction) {
    if (!o.progress) return;
    std::lock_guard<std::mutex> lock(progress_mutex);
    o.progress(stage, fraction);
  }

  // Values on the Dirichlet ring of a window solve (§2.2.4): a coarse
  // solution of the whole canvas, sampled bilinearly.
  struct Coarse {
    int W = 0, H = 0;
    double sx = 1, sy = 1;  // coarse px per canvas px
    std::vector<float> c[3];
    std::vector<float> sigma;  // blur map, coarse px -> converted on read
    bool has_sigma = false;
    float sample(const std::vector<float>& p, double x, double y) const {
      const double gx = x * sx - 0.5, gy = y * sy - 0.5;
      const int x0 = int(std::floor(gx)), y0 = int(std::floor(gy));
      const double tx = gx - x0, ty = gy - y0;
      auto at = [&](int i, int j) {
        return double(p[std::size_t(std::clamp(i, 0, H - 1)) * W + std::clamp(j, 0, W - 1)]);
      };
      const double top = at(y0, x0) + tx * (at(y0, x0 + 1) - at(y0, x0));
      const double bot = at(y0 + 1, x0) + tx * (at(y0 + 1, x0 + 1) - at(y0 + 1, x0));
      return float(top + ty * (bot - top));
    }
  };

  // Solves colour (and blur map when `want_blur`) on a GW x GH grid.
  // Result in mg.fine().u and, when blurred, mgb.fine().u[0] (grid px).
  Status solve_grid(const Document& doc, const Frame& fr, int GW, int GH,
                    const Coarse* ring, const RenderOptions& o, bool want_blur,
                    bool allow_warm, bool* have_blur, bool coarse_pass = false) {
    const char* const stage_raster = coarse_pass ? "coarse constraints" : "constraints";
    const char* const stage_solve = coarse_pass ? "coarse diffusion" : "diffusion";
    report(o, stage_raster, 0);
    Grid& g = mg.fine();
    g.resize(GW, GH, 3);
    Grid* bg = nullptr;
    if (want_blur) {
      bg = &mgb.fine();
      bg->resize(GW, GH, 1);
    }
    const double k = std::sqrt(fr.sx * fr.sy);  // output px per canvas px
    const double blur_cap = raster::kBlurCap * (fr.image_w > 0 ? raster::saturation_sigma(fr.image_w, fr.image_h)
                                                               : raster::saturation_sigma(GW, GH));  // as rasterize()
    if (ring) {
      // Preset the ring (the frame's sides): bilinear samples of the coarse solution.
      for (int i = 0; i < GH; ++i) {
        const bool full_row = ((fr.ring & Frame::kRingTop) && i == 0) || ((fr.ring & Frame::kRingBottom) && i == GH - 1);
        for (int j = 0; j < GW; ++j) {
          if (!full_row) {
            if (j == 1 && GW > 2) j = GW - 1;  // only the first and last columns
            if (!fr.on_ring(i, j, GW, GH)) continue;
          }
          const double x = fr.x0 + (j + fr.ox + 0.5) / fr.sx;
          const double y = fr.y0 + (i + fr.oy + 0.5) / fr.sy;
          const std::size_t q = std::size_t(i) * GW + j;
          for (int c = 0; c < 3; ++c) g.u[c][q] = ring->sample(ring->c[c], x, y);
          g.a[q] = 0.f;
          if (bg) {
            bg->u[0][q] =
                ring->has_sigma ? float(std::min(ring->sample(ring->sigma, x, y) * k, blur_cap)) : 0.f;
            bg->a[q] = 0.f;
          }
        }
      }
    }
    auto t0 = Clock::now();
    raster::RasterResult rr = raster::rasterize(doc, fr, o.offset, g, bg, k, scratch);
    stats.sources = rr.sources;
    stats.dropped = rr.dropped;
    stats.seconds_raster += since(t0);
    report(o, stage_raster, 1);
    // Curves on the grid but not one colour source (an offset below half a
    // pixel puts every source on a curve pixel, one beyond the image puts
    // them all outside): the result would be black, so it is refused. A
    // window solve (ring) gets its colours from the ring instead.
    if (!ring && rr.sources == 0 && rr.inside > 0)
      return make_error(ErrorCode::Argument,
                        "the colour-source offset of " + shortest(o.offset) +
                            " px leaves no colour source (of " + std::to_string(rr.dropped + rr.outside) +
                            " source samples, " + std::to_string(rr.dropped) +
                            " fall on curve or contested pixels and " + std::to_string(rr.outside) +
                            " outside the " + std::to_string(GW) + "x" + std::to_string(GH) +
                            " px image); use an offset of at least 1 px, well below the image size");
    *have_blur = bg && rr.max_sigma >= kBlurMin;
    if (!ring && rr.sources == 0) {
      // No curve on the grid (an empty file, or every curve outside the
      // image): no source and no jump, so the solution is a constant; it is
      // the background.
      for (int c = 0; c < 3; ++c) std::fill(g.u[c].begin(), g.u[c].end(), float(o.background[c]));
      *have_blur = false;
      stats.converged = true;
      return Ok{};
    }

    t0 = Clock::now();
    report(o, stage_solve, 0);
    if (o.solver == Solver::Direct) {
      Status s = raster::solve_direct(g);
      if (!s) return s;
      stats.converged = true;
    } else {
      const bool warm = allow_warm && prevW == GW && prevH == GH;
      if (warm) {
        const std::ptrdiff_t n = std::ptrdiff_t(g.size());
        parallel_rows(n, 8192, true, [&](std::ptrdiff_t p) {
          for (int c = 0; c < 3; ++c)
            if (g.a[p] != 0.f) g.u[c][p] = prev[c][p];
        });
      }
      mg.build(!warm);
      // Progress (RenderOptions::progress): per colour channel 0.2 after the
      // start, then the estimate's share of the way to the tolerance in log
      // scale; the mean of the channels, sent when it grew by 1 %.
      struct {
        double e0[3] = {-1, -1, -1}, f[3] = {0, 0, 0}, sent = 0;
      } pr;
      struct Unhook {
        raster::Multigrid& m;
        ~Unhook() { m.on_estimate = nullptr; }
      } unhook{mg};
      if (o.progress) {
        const int C = std::min(g.channels, 3);
        mg.on_estimate = [this, &o, &pr, C, stage_solve](int ch, int steps, double e) {
          if (ch < 0 || ch >= C) return;
          std::lock_guard<std::mutex> lock(progress_mutex);
          double f = 0.2;
          if (pr.e0[ch] < 0) pr.e0[ch] = e;
          else if (o.preview) f = 0.2 + 0.4 * steps;
          else if (e <= o.tolerance || pr.e0[ch] <= o.tolerance) f = 1;
          else if (e < pr.e0[ch]) f = 0.2 + 0.8 * std::log(pr.e0[ch] / e) / std::log(pr.e0[ch] / o.tolerance);
          pr.f[ch] = std::max(pr.f[ch], std::clamp(f, 0.0, 1.0));
          double mean = 0;
          for (int c = 0; c < C; ++c) mean += pr.f[c];
          mean /= C;
          if (mean >= pr.sent + 0.01) {
            pr.sent = mean;
            o.progress(stage_solve, std::min(mean, 0.999));
          }
        };
      }
      raster::SolveReport rep;
      if (*have_blur) {
        // The blur map's 1 channel is solved beside the 3 colour channels
        // (Multigrid::solve_together); its build is the blur phase's own
        // time, its solve is counted in the diffusion's.
        const auto tb = Clock::now();
        mgb.build(true);
        const double b = since(tb);
        stats.seconds_blur_map += b;
        stats.seconds_blur += b;
        stats.seconds_solve -= b;
        raster::SolveReport rb;
        raster::Multigrid::solve_together(mg, {o.tolerance, !warm, o.preview}, rep, mgb,
                                          {kBlurTolerance, true, o.preview}, rb);
        stats.blur_cycles = rb.cycles;
      } else {
        rep = mg.solve(o.tolerance, !warm, o.preview);
      }
      stats.cycles = rep.cycles;
      stats.error_estimate = rep.error_estimate;
      stats.rho = rep.rho;
      stats.converged = rep.converged;
    }
    stats.seconds_solve += since(t0);
    if (*have_blur && o.solver == Solver::Direct) {
      t0 = Clock::now();
      Status s = raster::solve_direct(*bg);
      if (!s) return s;
      stats.seconds_blur_map += since(t0);
      stats.seconds_blur += since(t0);
    }
    report(o, stage_solve, 1);
    return Ok{};
  }

  // The coarse solve of the whole canvas (§2.2.4) at most max_side px a
  // side and at most the output's scale, colour-source offset in coarse px:
  // the ring values of a viewport or a tile. Blur map in canvas px.
  // k: the output's px per canvas px; width: the output's width, where the
  // coarse grid may be the output's own (a plan), else 0.
  Status coarse_solve(const Document& doc, const RenderOptions& o, double k, bool want_blur, double max_side,
                      Coarse& out, int width = 0) {
    const double cs = std::min(k, max_side / std::max(doc.canvas.width, doc.canvas.height));
    RenderOptions co = o;
    co.viewport.reset();
    co.tile.reset();
    co.width = co.height = 0;
    co.scale = cs;
    if (width > 0 && cs >= k) co.width = width, co.scale = 0;  // exactly the output's grid
    co.blur = false;
    // A plan's coarse problem is the output's: colour sources at the same
    // canvas distance (while the coarse grid can hold them: at least
    // kPlanMinOffset px; the viewport keeps its offset in coarse px).
    if (max_side == kPlanMaxSide) co.offset = std::max(kPlanMinOffset, o.offset * cs / k);
    auto csz = output_size(doc, co);
    if (!csz) return csz.error();
    Frame cf;
    cf.sx = csz->width / doc.canvas.width;
    cf.sy = csz->height / doc.canvas.height;
    bool cb = false;
    if (Status s = solve_grid(doc, cf, csz->width, csz->height, nullptr, co, want_blur, false, &cb, true); !s) return s;
    out.W = csz->width;
    out.H = csz->height;
    out.sx = cf.sx;
    out.sy = cf.sy;
    for (int c = 0; c < 3; ++c) out.c[c] = mg.fine().u[c];
    out.has_sigma = cb;
    out.sigma.clear();
    if (cb) {
      out.sigma = mgb.fine().u[0];
      const float inv = float(1.0 / std::sqrt(cf.sx * cf.sy));  // -> canvas px
      for (float& v : out.sigma) v *= inv;
    }
    return Ok{};
  }

  Result<RenderPlan> plan(const Document& doc, const RenderOptions& o) {
    stats = RenderStats{};
    if (Status s = check_options(doc, o); !s) return s.error();
    RenderOptions t = o;
    t.tile = Tile{};
    t.plan.reset();
    auto key = plan_key(doc, t);
    if (!key) return key.error();
    auto sz = output_size(doc, t);
    if (!sz) return sz.error();
    set_threads(o.threads);
    Coarse c;
    const bool want_blur = o.blur && max_document_sigma(doc) > 0;
    t.tolerance = o.tolerance * kTileTolerance;  // as the tiles (run_tile)
    const double k = std::sqrt(sz->width / doc.canvas.width * (sz->height / doc.canvas.height));
    if (Status s = coarse_solve(doc, t, k, want_blur, kPlanMaxSide, c, sz->width); !s) return s.error();
    RenderPlan p;
    p.key = *key;
    p.width = sz->width;
    p.height = sz->height;
    p.coarse_width = c.W;
    p.coarse_height = c.H;
    for (int ch = 0; ch < 3; ++ch) p.color[ch] = std::move(c.c[ch]);
    if (c.has_sigma) p.sigma = std::move(c.sigma);
    return p;
  }

  // The direct solver's size limit and the memory check for a W x H grid
  // (what: how the message names it). Buffers of an earlier render of the
  // same size are reused: checked once per size.
  Status check_grid(const RenderOptions& o, int W, int H, bool want_blur, const char* what) {
    if (o.solver == Solver::Direct && double(W) * H > double(kMaxDirectPixels))
      return make_error(ErrorCode::Limit,
                        "the direct solver takes at most " + message_number(double(kMaxDirectPixels)) + " pixels (" +
                            what + std::to_string(W) + "x" + std::to_string(H) + " asked); use the multigrid renderer");
    if (W != checkedW || H != checkedH) {
      const double bpp = o.solver == Solver::Direct ? kDirectBytesPerPixel
                         : want_blur               ? kRenderBlurBytesPerPixel
                                                   : kRenderBytesPerPixel;
      if (Status m = check_memory(estimate_bytes(bpp, W, H), W, H, "render"); !m) return m.error();
      checkedW = W;
      checkedH = H;
    }
    return Ok{};
  }

  static Status check_options(const Document& doc, const RenderOptions& o) {
    if (!(o.tolerance > 0) || !std::isfinite(o.tolerance))
      return make_error(ErrorCode::Argument, "tolerance must be positive");
    if (!(o.offset >= 0) || !std::isfinite(o.offset) || o.offset > 1000)
      return make_error(ErrorCode::Argument, "offset must be in [0, 1000] px");
    if (o.threads < 0) return make_error(ErrorCode::Argument, "threads must not be negative");
    if (doc.space != DiffusionSpace::Srgb)
      return make_error(ErrorCode::Unsupported,
                        std::string("diffusion space '") + diffusion_space_name(doc.space) +
                            "' is not implemented by the raster renderer (only srgb)");
    return Ok{};
  }

  Result<Image> run(const Document& doc, const RenderOptions& o, bool warm_start) {
    if (o.tile) return run_tile(doc, o);
    stats = RenderStats{};
    if (Status s = check_options(doc, o); !s) return s.error();
    set_threads(o.threads);
    auto sz = output_size(doc, o);
    if (!sz) return sz.error();
    auto rr = render_rect(doc, o);
    const Rect r = *rr;
    const int W = sz->width, H = sz->height;
    const bool want_blur = o.blur && max_document_sigma(doc) > 0;
    if (Status c = check_grid(o, W, H, want_blur, ""); !c) return c.error();
    Frame fr;
    fr.sx = W / r.w;
    fr.sy = H / r.h;
    const double k = std::sqrt(fr.sx * fr.sy);

    int GW = W, GH = H, off = 0;
    Coarse coarse;
    const Coarse* ring = nullptr;
    if (o.viewport) {
      // §2.2.4: coarse solve of the whole canvas, then the window with a
      // Dirichlet ring from it. A margin around the window keeps the ring's
      // smoothing and the blur's border away from the visible pixels.
      if (Status s = coarse_solve(doc, o, k, want_blur, kCoarseMaxSide, coarse); !s) return s.error();
      // In double: 3·sigma·k overflows an int at a huge zoom (a 1e-9 px
      // viewport, or a blur of 8e8 px).
      double wide = 8;
      if (want_blur) wide += std::ceil(3 * max_document_sigma(doc) * k);
      const int margin = int(std::min(wide, 128.0));
      off = margin + 1;
      GW = W + 2 * off;
      GH = H + 2 * off;
      fr.x0 = r.x - margin / fr.sx;
      fr.y0 = r.y - margin / fr.sy;
      fr.ring = Frame::kRingAll;
      fr.ox = fr.oy = -1;  // the ring: image pixel −1
      ring = &coarse;
    }
    bool have_blur = false;
    Status s = solve_grid(doc, fr, GW, GH, ring, o, want_blur, warm_start && !o.viewport, &have_blur);
    if (!s) return s.error();
    Grid& g = mg.fine();
    if (warm_start && !o.viewport) {
      for (int c = 0; c < 3; ++c) prev[c].assign(g.u[c].begin(), g.u[c].end());
      prevW = GW;
      prevH = GH;
    }
    return finish(o, GW, GH, have_blur, off, off, W, H);
  }

  // After the solve of a GW x GH grid: anti-aliasing, the blur, and the
  // W x H image whose top-left pixel is grid pixel (offy, offx).
  Image finish(const RenderOptions& o, int GW, int GH, bool have_blur, int offx, int offy, int W, int H) {
    Grid& g = mg.fine();
    raster::antialias(g, scratch);
    if (have_blur) {
      report(o, "blur", 0);
      auto t0 = Clock::now();
      // The solves are done: their right-hand sides and coefficients serve
      // as the blur's full-size level buffers.
      Grid& bg = mgb.fine();
      float* const planes[3] = {g.u[0].data(), g.u[1].data(), g.u[2].data()};
      float* const work[6] = {g.b[0].data(), g.b[1].data(), g.b[2].data(),
                              g.a.data(),    bg.b[0].data(), bg.a.data()};
      struct BlurProgress {
        Impl* self;
        const RenderOptions* o;
      } bp{this, &o};
      if (o.progress) {
        blur_scratch.progress = [](void* c, double f) {
          auto* p = static_cast<BlurProgress*>(c);
          p->self->report(*p->o, "blur", std::min(f, 0.999));
        };
        blur_scratch.progress_context = &bp;
      }
      raster::variable_blur(GW, GH, planes, bg.u[0].data(), work, blur_scratch);
      blur_scratch.progress = nullptr;
      blur_scratch.progress_context = nullptr;
      stats.seconds_blur += since(t0);
      report(o, "blur", 1);
    }
    Image img;
    img.width = W;
    img.height = H;
    img.rgb.reserve(std::size_t(W) * H * 3);
    raster::advise_huge(img.rgb.data(), img.rgb.capacity() * sizeof(float));
    img.rgb.resize(std::size_t(W) * H * 3);
    parallel_rows(H, row_grain(W), std::size_t(W) * H > 16384, [&](int i) {
      const std::size_t src = std::size_t(i + offy) * GW + offx;
      float* dst = img.rgb.data() + std::size_t(i) * W * 3;
      for (int j = 0; j < W; ++j)
        for (int c = 0; c < 3; ++c) dst[3 * j + c] = g.u[c][src + j];
    });
    return img;
  }

  // One tile (RenderOptions::tile) of the full W x H render: the tile and a
  // margin, cut at the image's border, solved with a Dirichlet ring from the
  // plan's coarse solution on the sides inside the image (§2.2.4) and the
  // image's own border on the others; the grid's origin on a multiple of
  // the blur pyramid's coarsest decimation, so that its levels sample the
  // same points as the full render's.
  Result<Image> run_tile(const Document& doc, const RenderOptions& o) {
    stats = RenderStats{};
    if (Status s = check_options(doc, o); !s) return s.error();
    set_threads(o.threads);
    auto sz = output_size(doc, o);
    if (!sz) return sz.error();
    const int W = sz->width, H = sz->height;
    auto trr = tile_rect(*o.tile, W, H);
    if (!trr) return trr.error();
    const TileRect t = *trr;
    const int TW = t.x1 - t.x0, TH = t.y1 - t.y0;
    if (double(TW) * TH > 268435456.0)
      return make_error(ErrorCode::Limit, "a tile of " + std::to_string(TW) + "x" + std::to_string(TH) +
                                              " px exceeds the limit (2^28 pixels): use more tiles");
    std::shared_ptr<const RenderPlan> plan = o.plan;
    if (plan) {
      auto key = plan_key(doc, o);
      if (!key) return key.error();
      if (plan->width != W || plan->height != H)
        return make_error(ErrorCode::Argument, "the plan is for a " + std::to_string(plan->width) + "x" +
                                                   std::to_string(plan->height) + " px render, this one is " +
                                                   std::to_string(W) + "x" + std::to_string(H) + " px");
      if (plan->key != *key)
        return make_error(ErrorCode::Argument,
                          "the plan was made for another document or other render options (offset, tolerance, "
                          "blur, background): make it again for this render");
    } else {
      auto p = this->plan(doc, o);
      if (!p) return p.error();
      plan = std::make_shared<const RenderPlan>(std::move(*p));
    }
    const double sx = W / doc.canvas.width, sy = H / doc.canvas.height;
    const double k = std::sqrt(sx * sy);
    const bool want_blur = o.blur && max_document_sigma(doc) > 0;
    // Margin: the ring's error decays over kTileMargin px; the blur reads
    // up to ~6 sigma (its pyramid's support). Alignment: the pyramid's
    // decimation factor doubles with sigma (blur.h), so a power of two at
    // least the largest sigma in px keeps every level on the same samples.
    // The margin grows with the square of the plan's coarseness: 64 px where
    // the plan has the output's resolution, 256 px at half of it, at most
    // kTileMaxMargin, which bounds a tile's memory (measured: docs/SCALE.md).
    const double coarseness = std::max(1.0, double(W) / plan->coarse_width);
    double wide = std::min(kTileMargin * coarseness * coarseness, kTileMaxMargin);
    std::int64_t align = 1;
    if (want_blur) {
      const double smax = std::min(max_document_sigma(doc) * k, 4.0 * std::max(W, H));
      wide += std::min(std::ceil(6 * smax), kTileMaxBlurMargin);
      while (align < smax && align < 65536) align *= 2;
    }
    const std::int64_t margin = std::int64_t(std::min(wide, 1e6));
    // The grid's first and one-past-last image columns (rows), ring pixels
    // included: a side inside the image has a ring pixel outside the margin.
    const auto span = [&](int a, int b, int n, bool& lo_ring, bool& hi_ring) {
      std::int64_t lo = std::int64_t(a) - margin, hi = std::int64_t(b) + margin;
      lo = lo > 0 ? lo / align * align : 0;
      lo_ring = lo > 0;
      hi_ring = hi + 1 < n;
      hi = hi_ring ? hi + 1 : n;
      return std::pair<int, int>{int(lo), int(hi)};
    };
    bool rl, rr, rt, rb;
    const auto [cx0, cx1] = span(t.x0, t.x1, W, rl, rr);
    const auto [cy0, cy1] = span(t.y0, t.y1, H, rt, rb);
    const int GW = cx1 - cx0, GH = cy1 - cy0;
    if (Status c = check_grid(o, GW, GH, want_blur, "a tile's grid of "); !c) return c.error();
    Frame fr;
    fr.sx = sx;
    fr.sy = sy;
    fr.ring = (rl ? Frame::kRingLeft : 0u) | (rt ? Frame::kRingTop : 0u) | (rr ? Frame::kRingRight : 0u) |
              (rb ? Frame::kRingBottom : 0u);
    fr.ox = cx0;  // samples in the full image's coordinates, as its render's
    fr.oy = cy0;
    fr.image_w = W;
    fr.image_h = H;
    Coarse coarse;
    coarse.W = plan->coarse_width;
    coarse.H = plan->coarse_height;
    coarse.sx = coarse.W / doc.canvas.width;
    coarse.sy = coarse.H / doc.canvas.height;
    for (int c = 0; c < 3; ++c) coarse.c[c] = plan->color[c];
    coarse.has_sigma = !plan->sigma.empty();
    coarse.sigma = plan->sigma;
    // The tile and the plan solve to a quarter of the tolerance: the full
    // render is within the tolerance of the exact solution, so the tiles
    // are within 1.25 tolerances of it in the worst case and within the
    // tolerance wherever the full render's error is below 3/4 of its bound
    // (its estimate is an upper bound; docs/SCALE.md has the measured worst).
    RenderOptions ot = o;
    ot.tolerance = o.tolerance * kTileTolerance;
    bool have_blur = false;
    Status s = solve_grid(doc, fr, GW, GH, fr.ring ? &coarse : nullptr, ot, want_blur, false, &have_blur);
    if (!s) return s.error();
    return finish(o, GW, GH, have_blur, t.x0 - cx0, t.y0 - cy0, TW, TH);
  }
};

Status apply_blur(Image& img, const std::vector<float>& sigma_px, int threads) {
  const std::size_t N = std::size_t(img.width) * img.height;
  if (img.width <= 0 || img.height <= 0 || img.rgb.size() != 3 * N)
    return make_error(ErrorCode::Argument, "apply_blur: the image is empty or malformed");
  if (sigma_px.size() != N)
    return make_error(ErrorCode::Argument, "apply_blur: the sigma map must have one value per pixel");
  if (threads < 0) return make_error(ErrorCode::Argument, "threads must not be negative");
  float smax = 0;
  for (float s : sigma_px) {
    if (!(s >= 0) || !std::isfinite(s))
      return make_error(ErrorCode::Argument, "apply_blur: sigma values must be finite and >= 0");
    smax = std::max(smax, s);
  }
  if (smax < kBlurMin) return Ok{};
  set_threads(threads);
  // Planes and the blur's work planes in one buffer (not zeroed: all written).
  raster::BigVector<float> buf(9 * N);
  float* const planes[3] = {buf.data(), buf.data() + N, buf.data() + 2 * N};
  float* work[6];
  for (int k = 0; k < 6; ++k) work[k] = buf.data() + (3 + k) * N;
  parallel_rows(std::ptrdiff_t(N), 8192, N > 16384, [&](std::ptrdiff_t q) {
    for (int c = 0; c < 3; ++c) planes[c][q] = img.rgb[3 * q + c];
  });
  // The same pyramid as render()'s blur step.
  raster::BlurScratch scratch;
  raster::variable_blur(img.width, img.height, planes, sigma_px.data(), work, scratch);
  parallel_rows(std::ptrdiff_t(N), 8192, N > 16384, [&](std::ptrdiff_t q) {
    for (int c = 0; c < 3; ++c) img.rgb[3 * q + c] = planes[c][q];
  });
  return Ok{};
}

Renderer::Renderer() : impl_(std::make_unique<Impl>()) {}
Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

Result<Image> Renderer::render(const Document& doc, const RenderOptions& options) {
  return impl_->run(doc, options, warm_start);
}
namespace {
constexpr char kPlanMagic[8] = {'D', 'C', 'P', 'L', 'A', 'N', '\r', '\n'};
constexpr std::uint32_t kPlanVersion = 1;
template <class T>
void put_le(std::vector<std::uint8_t>& out, T v) {
  std::uint8_t b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) std::reverse(b, b + sizeof(T));
  out.insert(out.end(), b, b + sizeof(T));
}
template <class T>
T get_le(const std::uint8_t* p) {
  std::uint8_t b[sizeof(T)];
  std::memcpy(b, p, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) std::reverse(b, b + sizeof(T));
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}
}  // namespace

// Layout: magic (8 bytes), version u32, key u64, width, height,
// coarse_width, coarse_height (i32 each), flags u32 (bit 0: a blur map),
// then the colour planes and the blur map as f32, row-major. Little-endian.
std::vector<std::uint8_t> plan_bytes(const RenderPlan& p) {
  std::vector<std::uint8_t> out(kPlanMagic, kPlanMagic + 8);
  const std::size_t n = std::size_t(p.coarse_width) * p.coarse_height;
  out.reserve(44 + 4 * n * (p.sigma.empty() ? 3 : 4));
  put_le(out, kPlanVersion);
  put_le(out, p.key);
  for (std::int32_t v : {p.width, p.height, p.coarse_width, p.coarse_height}) put_le(out, v);
  put_le(out, std::uint32_t(p.sigma.empty() ? 0 : 1));
  for (int c = 0; c < 3; ++c)
    for (float v : p.color[c]) put_le(out, v);
  for (float v : p.sigma) put_le(out, v);
  return out;
}

Result<RenderPlan> plan_from_bytes(const std::uint8_t* d, std::size_t size) {
  const auto bad = [](const std::string& why) { return make_error(ErrorCode::Parse, "not a dcurves render plan: " + why); };
  if (size < 40 || std::memcmp(d, kPlanMagic, 8) != 0) return bad("no plan header");
  if (get_le<std::uint32_t>(d + 8) != kPlanVersion)
    return bad("version " + std::to_string(get_le<std::uint32_t>(d + 8)) + " (this build reads version 1)");
  RenderPlan p;
  p.key = get_le<std::uint64_t>(d + 12);
  p.width = get_le<std::int32_t>(d + 20);
  p.height = get_le<std::int32_t>(d + 24);
  p.coarse_width = get_le<std::int32_t>(d + 28);
  p.coarse_height = get_le<std::int32_t>(d + 32);
  const std::uint32_t flags = get_le<std::uint32_t>(d + 36);
  if (p.width < 1 || p.height < 1 || p.width > 65536 || p.height > 65536) return bad("image size out of range");
  if (p.coarse_width < 1 || p.coarse_height < 1 || p.coarse_width > 4 * kPlanMaxSide ||
      p.coarse_height > 4 * kPlanMaxSide)
    return bad("coarse size out of range");
  if (flags > 1) return bad("unknown flags");
  const std::size_t n = std::size_t(p.coarse_width) * p.coarse_height;
  const std::size_t planes = flags ? 4 : 3;
  if (size != 40 + 4 * n * planes) return bad("its size does not match its header (truncated?)");
  const std::uint8_t* q = d + 40;
  for (std::size_t c = 0; c < planes; ++c) {
    std::vector<float>& v = c < 3 ? p.color[c] : p.sigma;
    v.resize(n);
    for (std::size_t i = 0; i < n; ++i, q += 4) {
      v[i] = get_le<float>(q);
      if (!std::isfinite(v[i])) return bad("a value is not finite");
    }
  }
  return p;
}

Result<RenderPlan> Renderer::plan(const Document& doc, const RenderOptions& options) {
  return impl_->plan(doc, options);
}
Result<RenderPlan> make_plan(const Document& doc, const RenderOptions& options) {
  Renderer r;
  return r.plan(doc, options);
}
const RenderStats& Renderer::stats() const { return impl_->stats; }
void Renderer::reset() {
  impl_->prevW = impl_->prevH = 0;
  for (auto& p : impl_->prev) p.clear();
}

Result<Image> render(const Document& doc, const RenderOptions& options) {
  Renderer r;
  r.warm_start = false;
  return r.render(doc, options);
}

}  // namespace dcurves
