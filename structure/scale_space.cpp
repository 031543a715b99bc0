// SPDX-License-Identifier: GPL-3.0-or-later
// Gaussian derivative scale space and Di Zenzo colour gradient (thesis ch. 2
// §2, §3.1.1 [Zen86]). The filters are OpenCV's; only the per-pixel tensor
// algebra is ours.
#include "scale_space.h"

#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace dcurves::structure_detail {

void blur_to(const cv::Mat& src, cv::Mat& dst, double from_sigma, double to_sigma) {
  const double s2 = to_sigma * to_sigma - from_sigma * from_sigma;
  if (!(s2 > 1e-12)) {
    if (&src != &dst) src.copyTo(dst);
    return;
  }
  const double s = std::sqrt(s2);
  // Radius ⌈3.5σ⌉: the truncated tail (< 5e-4 of the mass, renormalized by
  // OpenCV) changes the variance by < 0.5%; 4σ costs 15% more for nothing.
  const int r = std::max(1, static_cast<int>(std::ceil(3.5 * s)));
  cv::GaussianBlur(src, dst, cv::Size(2 * r + 1, 2 * r + 1), s, s, cv::BORDER_REFLECT);
}

void derivatives(const cv::Mat& L, cv::Mat& dx, cv::Mat& dy) {
  // filter2D correlates: dst(x) = Σ_t k(t)·src(x + t − 2).
  static const float taps[5] = {1.f / 12, -8.f / 12, 0.f, 8.f / 12, -1.f / 12};
  const cv::Mat kx(1, 5, CV_32F, const_cast<float*>(taps));
  const cv::Mat ky(5, 1, CV_32F, const_cast<float*>(taps));
  cv::filter2D(L, dx, CV_32F, kx, cv::Point(-1, -1), 0, cv::BORDER_REFLECT);
  cv::filter2D(L, dy, CV_32F, ky, cv::Point(-1, -1), 0, cv::BORDER_REFLECT);
}

DiZenzo di_zenzo(const float gx[3], const float gy[3]) {
  double gxx = 0, gyy = 0, gxy = 0;
  for (int c = 0; c < 3; ++c) {
    gxx += double(gx[c]) * gx[c];
    gyy += double(gy[c]) * gy[c];
    gxy += double(gx[c]) * gy[c];
  }
  const double d = gxx - gyy, r = std::sqrt(d * d + 4 * gxy * gxy);
  const double lam = 0.5 * (gxx + gyy + r);
  DiZenzo out;
  if (!(lam > 0)) return out;
  // θ = ½·atan2(2gxy, gxx − gyy) through the half-angle formulas.
  const double c2 = r > 0 ? d / r : 1.0, s2 = r > 0 ? 2 * gxy / r : 0.0;
  double nx = std::sqrt(std::max(0.0, 0.5 * (1 + c2)));
  double ny = std::copysign(std::sqrt(std::max(0.0, 0.5 * (1 - c2))), s2);
  double dn[3];
  int big = 0;
  for (int c = 0; c < 3; ++c) {
    dn[c] = gx[c] * nx + gy[c] * ny;
    if (std::abs(dn[c]) > std::abs(dn[big])) big = c;
  }
  const double m = std::sqrt(lam);
  const double luma = 0.2126 * dn[0] + 0.7152 * dn[1] + 0.0722 * dn[2];
  const double ref = std::abs(luma) >= 0.05 * m ? luma : dn[big];
  if (ref < 0) nx = -nx, ny = -ny;
  out.magnitude = static_cast<float>(m);
  out.nx = static_cast<float>(nx);
  out.ny = static_cast<float>(ny);
  return out;
}

void gradient_at_scale(const Image& img, double sigma, std::vector<float>* dx,
                       std::vector<float>* dy) {
  const cv::Mat in(img.height, img.width, CV_32FC3, const_cast<float*>(img.rgb.data()));
  cv::Mat L, gx, gy;
  blur_to(in, L, 0.0, sigma);
  derivatives(L, gx, gy);
  dx->assign(gx.ptr<float>(), gx.ptr<float>() + gx.total() * 3);
  dy->assign(gy.ptr<float>(), gy.ptr<float>() + gy.total() * 3);
}

void canny_input(const cv::Mat& dx, const cv::Mat& dy, double strength_factor, double k,
                 cv::Mat& mag, cv::Mat& cx, cv::Mat& cy) {
  const int h = dx.rows, w = dx.cols;
  mag.create(h, w, CV_32F);
  cx.create(h, w, CV_16S);
  cy.create(h, w, CV_16S);
  const float inv3 = 1.f / 3.f;
  const float kE = static_cast<float>(k * strength_factor);
  cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& rows) {
    for (int i = rows.start; i < rows.end; ++i) {
      const float* gx = dx.ptr<float>(i);
      const float* gy = dy.ptr<float>(i);
      float* m = mag.ptr<float>(i);
      short* ox = cx.ptr<short>(i);
      short* oy = cy.ptr<short>(i);
      int j = 0;
#if CV_SIMD128
      // OpenCV's universal intrinsics, 8 pixels a step (the scalar loop
      // below, line for line).
      const cv::v_float32x4 v0 = cv::v_setzero_f32(), v1 = cv::v_setall_f32(1.f),
                            vh = cv::v_setall_f32(0.5f), v4 = cv::v_setall_f32(4.f),
                            vi3 = cv::v_setall_f32(inv3), vk = cv::v_setall_f32(kE),
                            vmax = cv::v_setall_f32(32767.f), vtiny = cv::v_setall_f32(1e-30f);
      for (; j + 8 <= w; j += 8) {
        cv::v_int32x4 qx[2], qy[2];
        for (int u = 0; u < 2; ++u) {
          cv::v_float32x4 a0, a1, a2, b0, b1, b2;
          cv::v_load_deinterleave(gx + 3 * (j + 4 * u), a0, a1, a2);
          cv::v_load_deinterleave(gy + 3 * (j + 4 * u), b0, b1, b2);
          const cv::v_float32x4 gxx = a0 * a0 + a1 * a1 + a2 * a2;
          const cv::v_float32x4 gyy = b0 * b0 + b1 * b1 + b2 * b2;
          const cv::v_float32x4 gxy = a0 * b0 + a1 * b1 + a2 * b2;
          const cv::v_float32x4 d = gxx - gyy;
          const cv::v_float32x4 r = cv::v_sqrt(d * d + v4 * gxy * gxy);
          const cv::v_float32x4 mm = cv::v_sqrt(vh * (gxx + gyy + r) * vi3);
          cv::v_store(m + j + 4 * u, mm);
          const cv::v_float32x4 big = r > vtiny;
          const cv::v_float32x4 c2 = cv::v_select(big, d / cv::v_max(r, vtiny), v1);
          const cv::v_float32x4 cs = cv::v_sqrt(cv::v_max(v0, vh * (v1 + c2)));
          const cv::v_float32x4 sn = cv::v_sqrt(cv::v_max(v0, vh * (v1 - c2)));
          const cv::v_float32x4 e = vk * mm;
          const cv::v_float32x4 vx = cv::v_min(vmax, e * cs + vh);
          const cv::v_float32x4 vy = cv::v_min(vmax, e * sn + vh);
          qx[u] = cv::v_trunc(vx);
          qy[u] = cv::v_trunc(cv::v_select(gxy < v0, v0 - vy, vy));
        }
        cv::v_store(ox + j, cv::v_pack(qx[0], qx[1]));
        cv::v_store(oy + j, cv::v_pack(qy[0], qy[1]));
      }
#endif
      for (; j < w; ++j) {
        const float a0 = gx[3 * j], a1 = gx[3 * j + 1], a2 = gx[3 * j + 2];
        const float b0 = gy[3 * j], b1 = gy[3 * j + 1], b2 = gy[3 * j + 2];
        const float gxx = a0 * a0 + a1 * a1 + a2 * a2;
        const float gyy = b0 * b0 + b1 * b1 + b2 * b2;
        const float gxy = a0 * b0 + a1 * b1 + a2 * b2;
        const float d = gxx - gyy;
        const float r = std::sqrt(d * d + 4 * gxy * gxy);
        const float mm = std::sqrt(0.5f * (gxx + gyy + r) * inv3);  // √(λ₊/3)
        m[j] = mm;
        // Half-angle: cosθ = √((1 + cos2θ)/2), sinθ = ±√((1 − cos2θ)/2);
        // r = 0 (no gradient, or isotropic): θ = 0.
        const float c2 = r > 1e-30f ? d / r : 1.f;
        const float cs = std::sqrt(std::max(0.f, 0.5f * (1 + c2)));
        const float sn = std::sqrt(std::max(0.f, 0.5f * (1 - c2)));
        const float e = kE * mm;
        // Truncation of v + 0.5 (v ≥ 0): rounding to the nearest.
        const float vx = std::min(32767.f, e * cs + 0.5f);
        const float vy = std::min(32767.f, e * sn + 0.5f);
        ox[j] = static_cast<short>(static_cast<int>(vx));
        oy[j] = static_cast<short>(static_cast<int>(gxy < 0 ? -vy : vy));
      }
    }
  }, std::max(1.0, h / 32.0));
}

}  // namespace dcurves::structure_detail
