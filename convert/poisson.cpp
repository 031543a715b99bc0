// SPDX-License-Identifier: GPL-3.0-or-later
// Exact Poisson reconstruction with Neumann borders (thesis ch. 2 §2, §3.3:
// arg min ∫(∇I − w)², i.e. ΔI = div w). The 5-point Laplacian with
// reflective borders is diagonal in the DCT-II basis cos(πk(j+½)/W), with
// eigenvalue 2cos(πk/W) − 2 per axis, so one forward and one inverse 2-D DCT
// solve it exactly (the thesis used the sine transform of [SCS90] with
// Dirichlet borders; Neumann borders need no boundary values). OpenCV's DCT
// takes even sizes only: an odd side is mirrored to twice its length, which
// is the same Neumann problem. With an anchor image a and λ > 0 the screened
// equation (Δ − λ)u = div w − λa is solved the same way (eigenvalue − λ).
#include <dcurves/convert/abstract.h>

#include <opencv2/core.hpp>

#include <cmath>
#include <numbers>

namespace dcurves {

Result<Image> solve_poisson(int width, int height, const std::vector<float>& gx,
                            const std::vector<float>& gy, const float mean[3], const Image* anchor,
                            double lambda) {
  if (width <= 0 || height <= 0)
    return make_error(ErrorCode::Argument, "solve_poisson: empty size");
  const std::size_t n = std::size_t(width) * height * 3;
  if (gx.size() != n || gy.size() != n)
    return make_error(ErrorCode::Argument, "solve_poisson: gx and gy need 3·W·H values");
  if (!(lambda >= 0) || !std::isfinite(lambda))
    return make_error(ErrorCode::Argument, "solve_poisson: lambda must be >= 0");
  const bool screened = anchor && lambda > 0;
  if (screened && (anchor->width != width || anchor->height != height || anchor->rgb.size() != n))
    return make_error(ErrorCode::Argument, "solve_poisson: the anchor is not of the field's size");
  const int w = width, h = height;
  const int W = w % 2 ? 2 * w : w, H = h % 2 ? 2 * h : h;  // even sizes for cv::dct
  // Eigenvalues of the Neumann Laplacian, per axis.
  std::vector<double> ex(W), ey(H);
  for (int k = 0; k < W; ++k) ex[k] = 2 * std::cos(std::numbers::pi * k / W) - 2;
  for (int k = 0; k < H; ++k) ey[k] = 2 * std::cos(std::numbers::pi * k / H) - 2;

  Image out;
  out.width = w;
  out.height = h;
  out.rgb.assign(n, 0.f);
  const double lambda_eff = screened ? lambda : 0.0;
  cv::Mat f(H, W, CV_64F), F;
  for (int c = 0; c < 3; ++c) {
    // div w, with the links beyond the borders at 0 (Neumann).
    for (int i = 0; i < h; ++i) {
      double* row = f.ptr<double>(i);
      for (int j = 0; j < w; ++j) {
        const std::size_t p = std::size_t(i) * w + j;
        double d = 0;
        if (j < w - 1) d += gx[3 * p + c];
        if (j > 0) d -= gx[3 * (p - 1) + c];
        if (i < h - 1) d += gy[3 * p + c];
        if (i > 0) d -= gy[3 * (p - w) + c];
        if (screened) d -= lambda * anchor->rgb[3 * p + c];  // (Δ − λ)u = div w − λ·a
        row[j] = d;
      }
      for (int j = w; j < W; ++j) row[j] = row[2 * w - 1 - j];  // mirror (odd w)
    }
    for (int i = h; i < H; ++i) f.row(2 * h - 1 - i).copyTo(f.row(i));  // mirror (odd h)
    cv::dct(f, F);
    for (int k = 0; k < H; ++k) {
      double* row = F.ptr<double>(k);
      for (int l = 0; l < W; ++l) {
        const double e = ey[k] + ex[l] - lambda_eff;
        row[l] = (!screened && k == 0 && l == 0) ? 0.0 : row[l] / e;
      }
    }
    cv::idct(F, f);
    // The DC term is free (Neumann): set the mean.
    double s = 0;
    for (int i = 0; i < h; ++i) {
      const double* row = f.ptr<double>(i);
      for (int j = 0; j < w; ++j) s += row[j];
    }
    const double shift = screened ? 0.0 : mean[c] - s / (double(w) * h);
    for (int i = 0; i < h; ++i) {
      const double* row = f.ptr<double>(i);
      for (int j = 0; j < w; ++j)
        out.rgb[3 * (std::size_t(i) * w + j) + c] = static_cast<float>(row[j] + shift);
    }
  }
  return out;
}

}  // namespace dcurves
