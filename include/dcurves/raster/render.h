// SPDX-License-Identifier: GPL-3.0-or-later
// Raster renderer for diffusion curves (thesis ch. 3 §2.2): colour sources and
// gradient constraints rasterized at the output resolution, Poisson diffusion
// solved by multigrid (or an exact sparse solve), then the blur of §2.2.3.
//
// Output pixel (i, j) of a W x H render of the canvas rectangle
// [x0, x0+w] x [y0, y0+h] has its centre at (x0 + (j+.5) w/W, y0 + (i+.5) h/H).
#pragma once

#include <dcurves/export.h>
#include <dcurves/format/document.h>
#include <dcurves/core/image.h>
#include <dcurves/core/result.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace dcurves {

// A rectangle of the canvas, canvas pixels (y down).
struct Viewport {
  double x = 0, y = 0, width = 0, height = 0;
};

// One tile of a render cut into cols x rows equal parts (RenderOptions::tile).
// Of the W x H image the same options give without a tile, tile (col, row)
// holds the output pixels [col·W/cols, (col+1)·W/cols) x [row·H/rows,
// (row+1)·H/rows) (integer division). Rendered alone, in any order, on any
// machine, the tiles stitch into that full render: every pixel within the
// tolerance of it, blur included (docs/SCALE.md).
struct Tile {
  int col = 0, row = 0;
  int cols = 1, rows = 1;
};

struct RenderPlan;

enum class Solver { Multigrid, Direct };
// The direct solver's size limit, output pixels (W·H): its sparse LDLᵀ
// factor grows faster than the pixel count (docs/PERFORMANCE.md, "Memory").
inline constexpr long long kMaxDirectPixels = 1LL << 20;

struct RenderOptions {
  // Output size. At most one of width, height, scale is used (first non-zero
  // in that order); the other side keeps the aspect of the rendered rectangle.
  // All zero: the canvas's pixel size (or the viewport's size in canvas px).
  // Sizes from scale and from the canvas are rounded up (ceil), those from
  // the aspect ratio to the nearest.
  int width = 0;
  int height = 0;
  double scale = 0;                 // output px per canvas px
  std::optional<Viewport> viewport; // render only this window (§2.2.4)
  // Render only this tile of the full image (not with a viewport). The
  // image is the tile; width/height/scale give the full image's size, up to
  // 65536 px a side (any area; the tile itself obeys the usual limit).
  std::optional<Tile> tile;
  // What the tiles share (make_plan): the coarse solve of the whole canvas
  // and the blur map. Null: each tile render makes it itself (the same
  // result, at the cost of the coarse solve per tile). A plan made for
  // another document or other options is an Argument error.
  std::shared_ptr<const RenderPlan> plan;
  // Apply the blur of §2.2.3. A sigma beyond the image (about 2-3 times its
  // longer side, in output px: a huge blur or a huge zoom) averages the
  // whole image; every larger one gives that same result.
  bool blur = true;
  Solver solver = Solver::Multigrid;
  // Multigrid stops when its estimated max error (every channel, every pixel,
  // against the exact solution of the same discrete system) is below this.
  double tolerance = 0.5 / 255;
  // Colour-source distance d from the curve, output px (§2.2.1), in
  // [0, 1000]. One that leaves no colour source although curves cross the
  // image (below ~0.5 px every source falls on a curve pixel; beyond the
  // image every one falls outside) is an Argument error: the image would
  // be black.
  double offset = 3;
  int threads = 0;     // 0: all cores, or $DCURVES_THREADS (dcurves/core/parallel.h);
                       // the image does not depend on it
  bool preview = false;  // full-multigrid start + 2 steps, no convergence test
  // The colour of an image that no curve reaches (a file without curves, or
  // every curve outside the rendered rectangle): with no colour source the
  // diffusion is a constant, this one. sRGB-encoded, in [0,1].
  Rgb background{0, 0, 0};
  // Progress (may be empty): (stage, fraction of that stage done, 0..1).
  // Stages, in order: "constraints" (rasterizing the curves), "diffusion"
  // (the solve), "blur" (only when the image is blurred); with a viewport
  // the coarse solve of the whole canvas comes first as "coarse
  // constraints" and "coarse diffusion". Each stage is reported at 0 when
  // it begins and at 1 when it ends; fractions never decrease within a
  // stage. Diffusion in between (multigrid): per colour channel, 0.2 after
  // the full-multigrid start, then 0.2 + 0.8·log(e0/e)/log(e0/tolerance)
  // for the stopping rule's estimate e after each step (e0: the start's
  // estimate; --fast: 0.2 + 0.4 per step), the mean of the three channels;
  // reported when it grew by at least 1 %. Blur: pyramid levels built /
  // levels (about 10-20; the first ones, at full size, take longest). The
  // direct solver's diffusion reports only 0 and 1. Threads: called on the
  // calling thread or on the renderer's worker threads, one call at a time
  // (the renderer serializes them), a few dozen times per render; it must
  // be cheap and must not throw. The image does not depend on it.
  std::function<void(const char* stage, double fraction)> progress;
};

// What one render did (for tests, benchmarks and --verbose output).
struct RenderStats {
  int cycles = 0;            // CG steps, one multigrid cycle each (colour)
  double error_estimate = 0; // estimated max error at exit (colour)
  double rho = 0;            // measured contraction factor per step
  bool converged = false;
  int blur_cycles = 0;
  std::size_t sources = 0;   // Dirichlet (colour-source) pixels
  std::size_t dropped = 0;   // colour sources dropped by the stencil test
  double seconds_raster = 0, seconds_solve = 0, seconds_blur = 0;
  // The blur map's share of seconds_blur: with the multigrid renderer its
  // hierarchy's build only (its solve runs beside the colour channels and
  // is counted in seconds_solve), with the direct solver all of it.
  double seconds_blur_map = 0;
};

// A reusable renderer: keeps its buffers and multigrid hierarchy between
// calls, and the previous colour solution, which warm-starts the next solve
// of the same output size (animation).
class DCURVES_API Renderer {
 public:
  Renderer();
  ~Renderer();
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;

  Result<Image> render(const Document& doc, const RenderOptions& options);
  // make_plan() on this renderer's buffers.
  Result<RenderPlan> plan(const Document& doc, const RenderOptions& options);
  const RenderStats& stats() const;
  // Forget the previous solution (the next render starts cold).
  void reset();
  bool warm_start = true;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One-shot render.
DCURVES_API Result<Image> render(const Document& doc, const RenderOptions& options = {});

// The shared part of a tiled render (RenderOptions::tile; thesis §2.2.4
// applied to tiles): the colour diffusion and blur map of the whole canvas on
// a coarse grid of at most kPlanMaxSide px a side (the output's resolution
// below that), its colour sources at the output's canvas distance, from
// which every tile takes the Dirichlet values on its ring. At most 64 MB
// whatever the output size. Tiles are exact (within the tolerance of the
// untiled render) up to twice kPlanMaxSide; beyond, where the coarse grid
// cannot hold sources that close to the curves, they are an approximation
// whose measured error docs/SCALE.md gives.
inline constexpr int kPlanMaxSide = 2048;
struct RenderPlan {
  std::uint64_t key = 0;       // plan_key() of the document and options it was made for
  int width = 0, height = 0;   // the full image's size, output px
  int coarse_width = 0, coarse_height = 0;
  std::vector<float> color[3]; // coarse solution, row-major, sRGB-encoded
  std::vector<float> sigma;    // coarse blur map, canvas px; empty without blur
};
// The hash a plan is checked against: the document's curves and canvas, the
// full output size and every option that changes the pixels (offset,
// tolerance, blur, solver, preview, background); not threads, tile or progress.
DCURVES_API Result<std::uint64_t> plan_key(const Document& doc, const RenderOptions& options);
// The plan of a tiled render (options.tile and options.plan are ignored).
DCURVES_API Result<RenderPlan> make_plan(const Document& doc, const RenderOptions& options = {});
// A plan as bytes (a small binary format with a magic, a version and the
// key; floats little-endian) and back. Bad bytes: a Parse error.
DCURVES_API std::vector<std::uint8_t> plan_bytes(const RenderPlan& plan);
DCURVES_API Result<RenderPlan> plan_from_bytes(const std::uint8_t* data, std::size_t size);
// The pixel rectangle of a tile in the full W x H image: [x0, x1) x [y0, y1),
// or an Argument error (an index out of range, more tiles than pixels).
struct TileRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};
DCURVES_API Result<TileRect> tile_rect(const Tile& tile, int width, int height);

// Output size for a document and options (the size render() produces; with
// a tile, the full image's), or an Argument error.
struct OutputSize {
  int width = 0, height = 0;
};
DCURVES_API Result<OutputSize> output_size(const Document& doc, const RenderOptions& options);

// The blur step of render() (§2.2.3) on its own, for images made by other
// renderers (the mesh rasterizer): img blurred in place with a Gaussian of
// standard deviation sigma_px[i·W + j] output px at each pixel (same
// pyramid, same borders). Nothing happens when every sigma is below 0.05 px.
// Errors: Argument if sigma_px does not have W·H values, a value is negative
// or not finite, or threads < 0.
DCURVES_API Status apply_blur(Image& img, const std::vector<float>& sigma_px, int threads = 0);

}  // namespace dcurves
