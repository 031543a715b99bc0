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
#include <dcurves/format/result.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace dcurves {

// A rectangle of the canvas, canvas pixels (y down).
struct Viewport {
  double x = 0, y = 0, width = 0, height = 0;
};

enum class Solver { Multigrid, Direct };
// The direct solver's size limit, output pixels (W·H): its sparse LDLᵀ
// factor grows faster than the pixel count (docs/PERFORMANCE.md, "Memory").
inline constexpr long long kMaxDirectPixels = 1LL << 20;

struct RenderOptions {
  // Output size. At most one of width, height, scale is used (first non-zero
  // in that order); the other side keeps the aspect of the rendered rectangle.
  // All zero: the canvas's pixel size (or the viewport's size in canvas px).
  int width = 0;
  int height = 0;
  double scale = 0;                 // output px per canvas px
  std::optional<Viewport> viewport; // render only this window (§2.2.4)
  bool blur = true;                 // apply the blur of §2.2.3
  Solver solver = Solver::Multigrid;
  // Multigrid stops when its estimated max error (every channel, every pixel,
  // against the exact solution of the same discrete system) is below this.
  double tolerance = 0.5 / 255;
  double offset = 3;   // colour-source distance d from the curve, output px (§2.2.1)
  int threads = 0;     // 0: the OpenMP default (OMP_NUM_THREADS, else all cores);
                       // the image does not depend on it
  bool preview = false;  // full-multigrid start + 2 steps, no convergence test
};

// Row-major, top row first, 3 floats per pixel, sRGB-encoded (not clamped:
// EXR keeps any overshoot; 8/16-bit writers clamp to [0,1]).
struct Image {
  int width = 0;
  int height = 0;
  std::vector<float> rgb;
  float* pixel(int i, int j) { return rgb.data() + 3 * (static_cast<std::size_t>(i) * width + j); }
  const float* pixel(int i, int j) const {
    return rgb.data() + 3 * (static_cast<std::size_t>(i) * width + j);
  }
};

// What one render did (for tests, benchmarks and --verbose output).
struct RenderStats {
  int cycles = 0;            // multigrid V-cycles on the finest level (colour)
  double error_estimate = 0; // estimated max error at exit (colour)
  double rho = 0;            // measured contraction factor per V-cycle
  bool converged = false;
  int blur_cycles = 0;
  std::size_t sources = 0;   // Dirichlet (colour-source) pixels
  std::size_t dropped = 0;   // colour sources dropped by the stencil test
  double seconds_raster = 0, seconds_solve = 0, seconds_blur = 0;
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

// Output size for a document and options (the size render() produces), or an
// Argument error.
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

struct ImageWriteOptions {
  int bits = 8;  // PNG/TIFF: 8 or 16; EXR: 16 (half; 8 too) or 32 (float)
  bool force = false;  // replace a read-only file (FileWriteOptions::force)
};

// Writes by extension (.png, .tif/.tiff, .exr; libpng, libtiff, OpenEXR),
// atomically (AtomicFile of format/io.h: temporary file in the target's
// folder, then rename; the replaced file's mode, owner and symbolic links
// kept; nothing is left on error; a read-only file is refused unless force). PNG/TIFF store the sRGB-encoded values,
// round(clamp(v)·(2^bits−1)), zlib level 2; EXR stores linear values (sRGB
// EOTF applied), half (bits 8 or 16) or float (32), ZIP.
DCURVES_API Status write_image(const Image& image, const std::string& path,
                               const ImageWriteOptions& options = {});
// Reading bitmaps (the vectorizer's and filters' input).
struct ImageReadOptions {
  long long max_pixels = 1LL << 26;  // width·height limit for untrusted files (64 Mpx)
  int max_side = 32768;              // each side
};
// Reads the first subimage of any file OpenImageIO can open into sRGB-encoded
// float RGB in [0,1]: grey is replicated, alpha is composited over white,
// channels beyond the fourth are ignored; float files whose colour space is
// linear (EXR, or oiio:ColorSpace "linear") are encoded with the sRGB OETF.
// Errors: Io (missing or unreadable file, decoder failure), Limit (a side or
// the pixel count beyond the options), Invalid (0×0 or no channels).
DCURVES_API Result<Image> read_image(const std::string& path, const ImageReadOptions& options = {});
// The same from encoded bytes in memory (any format OpenImageIO reads from
// memory: PNG, JPEG, TIFF, EXR, ...).
DCURVES_API Result<Image> decode_image(const std::uint8_t* data, std::size_t size,
                                       const ImageReadOptions& options = {});

// PNG bytes in memory (8 or 16 bit).
DCURVES_API Result<std::vector<std::uint8_t>> encode_png(const Image& image, int bits = 8);

}  // namespace dcurves
