// SPDX-License-Identifier: GPL-3.0-or-later
// The linear render model behind fit_colors() (include/dcurves/raster/
// colorfit.h): R maps stop colours to the rendered image, Rᵀ back. Private;
// tests/test_colorfit.cpp checks R against render() and ⟨R x, y⟩ = ⟨x, Rᵀ y⟩.
#pragma once

#include <dcurves/export.h>

#include "blur.h"
#include "constraints.h"
#include "multigrid.h"
#include "pipeline.h"

#include <dcurves/raster/colorfit.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace dcurves::raster {

// The stops interpolate() (format/document.cpp) blends at s: indices and
// weights, 1 or 2 of them.
DCURVES_TEST_API int stop_weights(const std::vector<ColorStop>& st, double s, std::size_t idx[2], double w[2]);

using Planes = std::vector<float>[3];

// The render of `doc` at W x H (the canvas scaled to it) as a linear map of
// its colour stops x (3 values per stop: curve by curve, left stops then
// right stops). Geometry, blur stops and the blur map are fixed at
// construction.
class DCURVES_TEST_API ColorModel {
 public:
  ColorModel(const Document& doc, int W, int H, const ColorFitOptions& o);

  std::size_t stops() const { return stops_; }
  std::size_t sources() const { return sources_; }
  std::vector<double> colors() const;
  void set_colors(const std::vector<double>& x);
  const Document& document() const { return work_; }
  // Per stop (3 values each): the source pixels it drives, weighted (a
  // proxy for the diagonal of RᵀR, the fit's preconditioner).
  std::vector<double> influence() const;
  // out = R x (planar, W·H per channel); tol: the solve's max error.
  void forward(const std::vector<double>& x, Planes& out, double tol);
  // grad = Rᵀ rho. The blur's adjoint is taken as the blur itself; λ =
  // A⁻¹ rho by `cycles` CG steps (relative tolerance 1e-3).
  void adjoint(const Planes& rho, std::vector<double>& grad, int cycles = 6);

 private:
  Document work_;
  int W_, H_;
  Frame fr_;
  double d_ = 3;
  std::vector<std::size_t> base_;
  std::size_t stops_ = 0, sources_ = 0;
  Multigrid mg_, ma_, mgb_;
  RasterScratch sc_;
  std::vector<float> sigma_, count_;
  // Per curve: the samples whose colour source the stencil kept, and where.
  struct Source {
    std::uint32_t sample;
    std::uint32_t side;
    std::size_t q;
  };
  std::vector<std::vector<Source>> kept_;
  std::vector<std::vector<float>> jump_g_;  // per curve: 3 floats per jump (antialias)
  std::vector<float> blur_work_;            // 6 planes for variable_blur
  Planes pre_, gq_;                         // adjoint(): Bᵀ rho, ∂E/∂C per source pixel
  BlurScratch blur_scratch_;

  // The constraint values of colours x on the fixed pattern (what
  // rasterize() writes, without re-rasterizing), and the anti-aliasing.
  void fill(const std::vector<double>& x);
  void antialias_jumps();
  void blur(Planes& p);
};

}  // namespace dcurves::raster
