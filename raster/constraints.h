// SPDX-License-Identifier: GPL-3.0-or-later
// Rasterization of diffusion-curve constraints at the output resolution
// (thesis ch. 3 §2.2.1), into the system of grid.h.
#pragma once

#include <dcurves/export.h>

#include "grid.h"

#include <dcurves/format/document.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace dcurves::raster {

// Canvas -> image mapping: image x = (canvas x - x0)·sx, likewise y; image
// pixel (i, j) covers [j, j+1] x [i, i+1]. The grid is the image's pixels
// from (oy, ox) on: grid pixel (i, j) is image pixel (i + oy, j + ox). Curve
// samples stay in image coordinates, so a tile's grid (x0 = y0 = 0, integer
// ox, oy) sees the same floating-point values as the full image's.
struct Frame {
  // Sides whose outermost pixel row or column is a preset Dirichlet ring
  // (a window solve, §2.2.4): bits of kRingLeft.. kRingBottom. A side
  // without a ring is the image's own border (no flux across it).
  enum : unsigned { kRingLeft = 1, kRingTop = 2, kRingRight = 4, kRingBottom = 8, kRingAll = 15 };
  double x0 = 0, y0 = 0;
  double sx = 1, sy = 1;  // grid px per canvas px
  int ox = 0, oy = 0;     // image pixel of grid pixel (0, 0)
  unsigned ring = 0;
  // The full image's size where the grid is a part of it (a tile), else 0:
  // the blur cap (kBlurCap) is the full image's.
  int image_w = 0, image_h = 0;
  int ring_left() const { return ring & kRingLeft ? 1 : 0; }
  int ring_top() const { return ring & kRingTop ? 1 : 0; }
  bool on_ring(int i, int j, int W, int H) const {
    return ((ring & kRingLeft) && j == 0) || ((ring & kRingTop) && i == 0) || ((ring & kRingRight) && j == W - 1) ||
           ((ring & kRingBottom) && i == H - 1);
  }
};

// Blur values are capped at this multiple of saturation_sigma(W, H)
// (blur.h): where every source is capped the map is saturated, and where
// capped and small sources mix, saturation still holds for weights of the
// capped ones down to 1/kBlurCap.
constexpr double kBlurCap = 4;

struct RasterResult {
  std::size_t sources = 0;  // fixed colour-source pixels
  std::size_t dropped = 0;  // source samples rejected by the stencil test
  std::size_t outside = 0;  // source samples off the grid (or on its preset ring)
  std::size_t inside = 0;   // curve samples on the grid
  double max_sigma = 0;     // largest blur value written, grid px
};

// One crossing of a curve with the segment between pixel centres p and q,
// at fraction t from p, prescribed jump g = u_q - u_p.
struct Crossing {
  std::uint32_t p, q;
  float t;
  float g[3];
};

// A flattened curve sample, grid coordinates.
struct Sample {
  float x, y;    // position
  float tx, ty;  // unit tangent (0,0 where undefined)
  float s;       // arc-length fraction
  std::int32_t connected;  // 1: the segment from the previous sample exists
};

// Where a jump's value comes from: g = ((1 - t)·J(s_{v-1}) + t·J(s_v))·sign,
// J = cl - cr, v the index of the segment's end sample (colorfit.cpp).
struct JumpSource {
  std::uint32_t v;
  float t;
  float sign;
};

// What one curve contributes, computed independently of the others.
struct CurveRaster {
  std::vector<Sample> samples;
  std::vector<Crossing> jumps;
  std::vector<std::uint8_t> aa;       // per jump: 1 where it crosses the dominant axis
  std::vector<JumpSource> sources;    // per jump, only with RasterScratch::keep_sources
};

// Reusable scratch buffers (kept between calls: no allocation in steady state).
struct RasterScratch {
  std::vector<std::int32_t> band, src;
  std::vector<CurveRaster> curves;
  std::vector<Crossing> crossings;  // those along the curve's dominant axis
  bool keep_sources = false;        // fill CurveRaster::sources
};

// The pixel a colour source of sample p lands on: p + d·N (side 0, left) or
// p - d·N (side 1); false outside the grid or on a preset ring.
inline bool source_pixel(const Sample& p, int side, double d, int W, int H, const Frame& fr,
                         std::size_t* q) {
  const double sgn = side == 0 ? 1.0 : -1.0;
  const double y = p.y - sgn * d * p.tx, x = p.x + sgn * d * p.ty;
  const int i = int(y) - (y < double(int(y))) - fr.oy, j = int(x) - (x < double(int(x))) - fr.ox;
  if (i < 0 || j < 0 || i >= H || j >= W) return false;
  if (fr.ring && fr.on_ring(i, j, W, H)) return false;
  *q = std::size_t(i) * W + j;
  return true;
}

// Edge anti-aliasing after the solve: the pixel that contains the curve
// takes the other side's colour in proportion to the part of its width
// beyond the curve (a box filter across the edge, along the axis the curve
// crosses most): u_p += max(0, 1/2 - t)·g, u_q -= max(0, t - 1/2)·g.
DCURVES_TEST_API void antialias(Grid& g, const RasterScratch& sc);

// Fills `color` (sized by the caller, 3 channels; the pixels of the frame's
// rings must already hold Dirichlet values with a = 0):
//  - colour sources: at each curve sample p (≤ 0.5 px apart), cl(s) at
//    p + d·N and cr(s) at p - d·N (N the left normal, d = offset px; s the
//    arc-length fraction, Gauss-Legendre on each flattened piece);
//  - stencil test: every curve claims, per side, the pixels within d - 0.5 px
//    along its normals, and the pixels it passes through block everyone. A
//    source is kept only where no other curve or side claims the pixel and
//    no other source lands; samples of one claimant on one pixel average;
//  - jumps g_pq = ±(cl - cr) on each pixel edge the curve crosses (exact
//    crossings of the flattened curve with the segment between the centres);
//  - no source at all: pixel (0,0) is fixed to 0 so the system is regular.
// Curves are processed in parallel (the core thread pool); the result does
// not depend on the thread count: the stencil's outcome is order-independent,
// and every floating-point sum over several curves is taken serially in
// curve order.
// With `blur` non-null (1 channel, same size) the pixels the curves pass
// through are fixed to min(sigma(s)·blur_scale, kBlurCap·saturation_sigma)
// (averaged), others free: a blur far beyond the image (a huge zoom) is
// one that averages it all, and the map's solve stays in float's range.
DCURVES_TEST_API RasterResult rasterize(const Document& doc, const Frame& frame, double offset, Grid& color,
                       Grid* blur, double blur_scale, RasterScratch& scratch);

// The whole canvas at `width` px (the height from the aspect ratio, at
// least 1), 3 channels, colour-source offset 3 px (RenderOptions' default),
// no blur: the colour grid a plain render builds. For tests and studies.
DCURVES_TEST_API RasterResult rasterize_canvas(const Document& doc, int width, Grid& color);

}  // namespace dcurves::raster
