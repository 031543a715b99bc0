// SPDX-License-Identifier: GPL-3.0-or-later
// Private: the parts of the video watercolor (include/dcurves/convert/
// watercolor.h), each tested on its own (tests/test_watercolor.cpp).
#pragma once

#include <dcurves/convert/watercolor.h>
#include <dcurves/export.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace dcurves::watercolor {

// A field of texture coordinates: uv[2k], uv[2k+1] at pixel k = y·W + x
// (screen pixels; the identity field is uv = (x, y)).
struct Field {
  int width = 0, height = 0;
  std::vector<float> uv;
};

// u = x.
DCURVES_TEST_API Field identity_field(int width, int height);

// One advection step (ch. 6 §2.1): out(x) = prev(x + v(x)) (bilinear); where
// p = x + v leaves [0, W−1]×[0, H−1], out(x) = prev(q) + J(q)·(p − q), q = p
// clamped, J the central-difference Jacobian of prev at the pixel nearest q
// (one-sided at the borders). A non-finite v counts as 0.
DCURVES_TEST_API void advect(const Field& prev, const MotionField& v, Field* out, int threads = 0);

// ξ of a Jacobian F = [[a, b], [c, d]] (∂u/∂x, ∂u/∂y; ∂v/∂x, ∂v/∂y), §2.3:
// σᵢ² = max(λᵢ, 1/λᵢ) for the eigenvalues λᵢ of FᵀF, ξ' = √(σ₁² + σ₂²),
// ξ = clamp((ξ' − √2)/(5 − √2), 0, 1); a singular F gives 1.
inline float distortion_of(float a, float b, float c, float d) {
  const float p = a * a + c * c, q = a * b + c * d, r = b * b + d * d;  // G = FᵀF
  const float m = 0.5f * (p + r), s = std::sqrt(0.25f * (p - r) * (p - r) + q * q);
  const float l1 = m + s, l2 = m - s;
  if (!(l2 > 1e-12f)) return 1.f;
  const float x2 = std::max(l1, 1.f / l1) + std::max(l2, 1.f / l2);
  const float xi = (std::sqrt(x2) - 1.41421356f) / (5.f - 1.41421356f);
  return xi < 0.f ? 0.f : xi > 1.f ? 1.f : xi;
}

// ξ at every pixel of a field (central differences, one-sided at borders).
DCURVES_TEST_API void distortion(const Field& u, std::vector<float>* xi, int threads = 0);

// The texture at continuous texel coordinates (s, t), bilinear, periodic;
// texel centres at integers. *ax, *ay: the sub-texel offset, in [0,1).
inline float sample_periodic(const GreyTexture& T, float s, float t, float* ax = nullptr, float* ay = nullptr) {
  const float W = float(T.width), H = float(T.height);
  float fs = s - W * std::floor(s / W), ft = t - H * std::floor(t / H);
  if (fs >= W) fs = 0;  // rounding of a tiny negative s
  if (ft >= H) ft = 0;
  const int i0 = int(fs), j0 = int(ft);
  const int i1 = i0 + 1 == T.width ? 0 : i0 + 1, j1 = j0 + 1 == T.height ? 0 : j0 + 1;
  const float fx = fs - float(i0), fy = ft - float(j0);
  const float* r0 = T.v.data() + std::size_t(j0) * T.width;
  const float* r1 = T.v.data() + std::size_t(j1) * T.width;
  const float top = r0[i0] + fx * (r0[i1] - r0[i0]), bot = r1[i0] + fx * (r1[i1] - r1[i0]);
  if (ax) *ax = fx, *ay = fy;
  return top + fy * (bot - top);
}

// A texture sampled bilinearly at fractional offset (fx, fy) has the
// variance V = Σ_ab w_a·w_b·ρ(c_a − c_b) over the four corners c (weights
// w), less than 1 between texels. The table holds 1/√V at fx, fy = i/16,
// i = 0..16 (17×17, row fy): multiplying a sample by it keeps every layer's
// variance 1 whatever its sub-texel position.
DCURVES_TEST_API std::vector<float> bilinear_inv_std(const GreyTexture& rho);

// sample_periodic(T, s, t) times the table's entry nearest its offset.
inline float sample_standardized(const GreyTexture& T, const std::vector<float>& inv_std, float s, float t) {
  float ax, ay;
  const float v = sample_periodic(T, s, t, &ax, &ay);
  return v * inv_std[std::size_t(int(ay * 16 + 0.5f)) * 17 + int(ax * 16 + 0.5f)];
}

// The normalised periodic autocorrelation ρ(Δ) = mean_x T(x)T(x+Δ) / mean_x
// T(x)² (Wiener–Khinchin: the inverse DFT of |T̂|²), ρ(0) = 1; same size.
DCURVES_TEST_API GreyTexture autocorrelation(const GreyTexture& T);

// T mirrored in both axes and shifted by half its size: the "visually
// similar but different" texture of the second pair (§2.5) when only one
// is given.
DCURVES_TEST_API GreyTexture mirrored_texture(const GreyTexture& T);

// Mean 0, RMS 1 in place (a constant texture becomes 0).
DCURVES_TEST_API void standardize(GreyTexture& T);

// The temporal weights of §2.4 at local phase s = ((t − φ) mod τ)/τ:
// h_f = cos²(π/2·s), h_r = sin²(π/2·s).
inline float h_forward(float s) {
  const float c = std::cos(1.57079633f * s);
  return c * c;
}
// ω_f of §2.4 from the two distortions and h_f (ω_r = 1 − ω_f).
inline float forward_weight_h(float xi_f, float xi_r, float hf) {
  const float hr = 1.f - hf;
  const float gf = 0.5f * (1.f - (xi_f - xi_r)), gr = 0.5f * (1.f - (xi_r - xi_f));
  const float wf = gf * hf, wr = gr * hr;
  return wf + wr > 0.f ? wf / (wf + wr) : 0.5f;
}
// The same at local phase s.
inline float forward_weight(float xi_f, float xi_r, float s) { return forward_weight_h(xi_f, xi_r, h_forward(s)); }

// (t − φ) mod τ in [0, τ).
inline long phase_of(long t, long phi, long tau) {
  const long r = (t - phi) % tau;
  return r < 0 ? r + tau : r;
}

}  // namespace dcurves::watercolor
