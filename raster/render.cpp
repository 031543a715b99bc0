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
#include <mutex>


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
  if (W > 65536 || H > 65536 || W * H > 268435456.0)
    return make_error(ErrorCode::Limit, "output of " + message_number(W) + "x" + message_number(H) +
                                            " px exceeds the limit (65536 per side, 2^28 pixels)");
  return OutputSize{int(W), int(H)};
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
    const double blur_cap = raster::kBlurCap * raster::saturation_sigma(GW, GH);  // as rasterize()
    if (ring) {
      // Preset the ring: bilinear samples of the coarse solution.
      for (int i = 0; i < GH; ++i) {
        const int step = i == 0 || i == GH - 1 ? 1 : GW - 1;
        for (int j = 0; j < GW; j += step) {
          const double x = fr.x0 + (j - fr.ring_left() + 0.5) / fr.sx;
          const double y = fr.y0 + (i - fr.ring_top() + 0.5) / fr.sy;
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

  Result<Image> run(const Document& doc, const RenderOptions& o, bool warm_start) {
    stats = RenderStats{};
    if (!(o.tolerance > 0) || !std::isfinite(o.tolerance))
      return make_error(ErrorCode::Argument, "tolerance must be positive");
    if (!(o.offset >= 0) || !std::isfinite(o.offset) || o.offset > 1000)
      return make_error(ErrorCode::Argument, "offset must be in [0, 1000] px");
    if (o.threads < 0) return make_error(ErrorCode::Argument, "threads must not be negative");
    if (doc.space != DiffusionSpace::Srgb)
      return make_error(ErrorCode::Unsupported,
                        std::string("diffusion space '") + diffusion_space_name(doc.space) +
                            "' is not implemented by the raster renderer (only srgb)");
    set_threads(o.threads);
    auto sz = output_size(doc, o);
    if (!sz) return sz.error();
    auto rr = render_rect(doc, o);
    const Rect r = *rr;
    const int W = sz->width, H = sz->height;
    if (o.solver == Solver::Direct && double(W) * H > double(kMaxDirectPixels))
      return make_error(ErrorCode::Limit,
                        "the direct solver takes at most " + message_number(double(kMaxDirectPixels)) +
                            " pixels (" + std::to_string(W) + "x" + std::to_string(H) +
                            " asked); use the multigrid renderer");
    const bool want_blur = o.blur && max_document_sigma(doc) > 0;
    if (W != checkedW || H != checkedH) {
      // Buffers of an earlier render of the same size are reused: checked once per size.
      const double bpp = o.solver == Solver::Direct ? kDirectBytesPerPixel
                         : want_blur               ? kRenderBlurBytesPerPixel
                                                   : kRenderBytesPerPixel;
      if (Status m = check_memory(estimate_bytes(bpp, W, H), W, H, "render"); !m) return m.error();
      checkedW = W;
      checkedH = H;
    }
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
      const double cs = std::min(k, kCoarseMaxSide / std::max(doc.canvas.width, doc.canvas.height));
      RenderOptions co = o;
      co.viewport.reset();
      co.width = co.height = 0;
      co.scale = cs;
      co.blur = false;
      auto csz = output_size(doc, co);
      if (!csz) return csz.error();
      Frame cf;
      cf.sx = csz->width / doc.canvas.width;
      cf.sy = csz->height / doc.canvas.height;
      bool cb = false;
      Status s = solve_grid(doc, cf, csz->width, csz->height, nullptr, co, want_blur, false, &cb, true);
      if (!s) return s.error();
      coarse.W = csz->width;
      coarse.H = csz->height;
      coarse.sx = cf.sx;
      coarse.sy = cf.sy;
      for (int c = 0; c < 3; ++c) coarse.c[c] = mg.fine().u[c];
      if (cb) {
        coarse.has_sigma = true;
        coarse.sigma = mgb.fine().u[0];
        const float inv = float(1.0 / std::sqrt(cf.sx * cf.sy));  // -> canvas px
        for (float& v : coarse.sigma) v *= inv;
      }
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
      const std::size_t src = std::size_t(i + off) * GW + off;
      float* dst = img.rgb.data() + std::size_t(i) * W * 3;
      for (int j = 0; j < W; ++j)
        for (int c = 0; c < 3; ++c) dst[3 * j + c] = g.u[c][src + j];
    });
    return img;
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
