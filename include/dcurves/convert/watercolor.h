// SPDX-License-Identifier: GPL-3.0-or-later
// Watercolor for video (thesis Part III): pigment compositing over each frame
// (ch. 4 §1) with a pigment texture that follows the motion by bidirectional
// texture advection (ch. 6 §2).
//
// Compositing (ch. 4 §1, [BKTS06]): per channel of the sRGB-encoded colour C,
//     C' = C·(1 − (1 − C)·(d − 1)),
// d the pigment density, d = clamp(1 + pigment·B(x,t) + paper·Q(x), 0, 2):
// B the advected pigment texture, Q the paper grain (fixed on the screen: the
// paper does not move), both standardised (mean 0, RMS 1). d > 1 darkens,
// d < 1 lightens; d in [0,2] keeps C' in [C², C(2−C)] ⊂ [0,1].
//
// Advection (ch. 6 §2.1): a layer's texture coordinates u(x,t) (texels·scale,
// i.e. screen pixels at regeneration; u(x, t_regen) = x) are carried
// backwards along the flow v(x,t) = x_{t−1} − x_t:
//     u(x,t) = u(x + v(x,t), t−1)          (bilinear lookup),
// and where x + v leaves the frame, the footnote's rule
//     u(x,t) = u(q,t−1) + ∂u/∂x(q)·(x + v − q),  q = x + v clamped to the frame.
// The reverse layer runs the same recursion backwards in time with the
// forward flow x_{t+1} − x_t. Pixel centres are at integer coordinates.
//
// Bidirectional layers (§2.2–2.5): pair k (period τ_k, shift φ_k = ⌊k·τ₀/n⌋,
// n pairs) has a forward layer regenerated at t ≡ φ_k (mod τ_k) and advected
// forwards, and a reverse layer regenerated at the next such frame (or at the
// clip's last) and advected backwards. Distortion of a layer: F = ∂u/∂x
// (central differences), G = FᵀF with eigenvalues λ₁, λ₂, σᵢ = max(√λᵢ,
// 1/√λᵢ), ξ' = √(σ₁² + σ₂²), ξ = clamp((ξ' − √2)/(ξmax − √2), 0, 1),
// ξmax = 5 (§2.3). Weights (§2.4), s = ((t − φ_k) mod τ_k)/τ_k:
//     g_f = (1 − (ξ_f − ξ_r))/2,  g_r = (1 − (ξ_r − ξ_f))/2,
//     h_f = cos²(π/2·s),  h_r = sin²(π/2·s),
//     ω_f = g_f·h_f / (g_f·h_f + g_r·h_r),  ω_r = 1 − ω_f.
// Each pair samples its own texture (a different seed, or for a scanned
// texture the texture mirrored and shifted by half its size: §2.5), and the
// pairs are averaged.
//
// Contrast (§2.5 and beyond it): blending textures lowers their contrast
// (two uncorrelated layers at ω = ½ have RMS 1/√2). The thesis' second pair
// half a period out of phase makes the sum of squared weights constant for
// equal periods only; with normalize_contrast (the default) the blend is
// divided by its expected RMS,
//     B = Σ a_l T_l(u_l) / √(Σ a_l² + 2·Σ_pairs a_f a_r ρ(u_f − u_r)),
// a_l = ω_l / n, ρ the pair texture's autocorrelation (exact, by FFT), so
// every frame's texture has RMS 1 whatever the weights, for any periods.
#pragma once

#include <dcurves/convert/video.h>
#include <dcurves/core/image.h>
#include <dcurves/core/result.h>
#include <dcurves/export.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

namespace dcurves {

// A periodic grey texture, texel (x, y) at v[y·width + x], T(x + width, y) =
// T(x, y + height) = T(x, y). Pigment textures are standardised (mean 0,
// RMS 1).
struct GreyTexture {
  int width = 0, height = 0;
  std::vector<float> v;
};

// Periodic gradient noise (Perlin's, quintic fade, gradients at lattice
// points from a hash of (seed, i mod P, j mod P)), summed over octaves:
// octave o has cells of `cell`/2^o texels and amplitude gain^o. size must be
// a multiple of cell (so every octave tiles). Standardised. Argument error
// if size < 2, cell < 2, size % cell != 0 or octaves < 1.
DCURVES_API Result<GreyTexture> gradient_noise(int size, int cell, int octaves, double gain, std::uint64_t seed);

// The default pigment texture (ch. 4 §1): low-frequency turbulence (cells of
// 128 texels, 4 octaves, gain 0.5) plus high-frequency pigment grain (cells
// of 4 texels, 2 octaves), weights 0.8 and 0.6, standardised; size 512.
DCURVES_API GreyTexture pigment_texture(std::uint64_t seed);
// The default paper grain: cells of 8 texels (3 octaves, gain 0.6) plus
// cells of 32 at weight 0.4, standardised; size 512.
DCURVES_API GreyTexture paper_texture(std::uint64_t seed);

// A scanned texture made periodic: its Rec. 709 luma (of the sRGB values),
// less the smooth component of Moisan's periodic-plus-smooth decomposition
// (J. Math. Imaging Vis. 2011: the periodic component has the image's
// Laplacian inside and no seams across the borders), standardised.
// Argument error for an image under 2×2 or a constant one.
DCURVES_API Result<GreyTexture> periodic_texture(const Image& image);

// The compositing of ch. 4 §1 in place: C' = C·(1 − (1 − C)·(d − 1)) for
// every channel, d = density[i·W + j] clamped to [0, 2]. Argument error if
// density has not W·H values.
DCURVES_API Status composite_pigment(Image& image, const std::vector<float>& density);

// A dense motion field: pixel (x, y) of this frame is at (x + uv[2k],
// y + uv[2k+1]) in the other frame, k = y·width + x (OpenCV's convention).
struct MotionField {
  int width = 0, height = 0;
  std::vector<float> uv;
};

enum class Advection {
  Bidirectional,  // the thesis' scheme (§2.2–2.5): forward and reverse layers
  MaxBecker,      // baseline: per pair two forward layers τ/2 apart, weights
                  // sin²(π·s) and cos²(π·s) (Max & Becker 1995)
  ShowerDoor,     // baseline: the texture fixed on the screen, u = x
  EveryFrame,     // baseline: u = x + a random offset drawn each frame
};

struct WatercolorOptions {
  // The regeneration period of each pair of layers, frames, each ≥ 2; 1 to
  // 4 pairs. Default: 15 (corrects disocclusions fast) and 30 (keeps slow
  // motion visible), §2.5.
  std::vector<int> tau = {15, 30};
  Advection advection = Advection::Bidirectional;
  // Divide the blend by its expected RMS (see the top of this file). False:
  // the thesis' plain weighted sum.
  bool normalize_contrast = true;
  // Strength of the pigment texture and of the paper grain: the RMS of their
  // terms in d − 1. ≥ 0 (0: none).
  double pigment = 0.3;
  double paper = 0.15;
  // Screen pixels per texel (> 0): 2 makes the grains twice as large.
  double scale = 1;
  // The textures; empty: pigment_texture(seed + k) for pair k and
  // paper_texture(seed + 100). A given pigment texture is used for pair 0,
  // mirrored and shifted by half its size for the others.
  GreyTexture pigment_texture, paper_texture;
  std::uint64_t seed = 1;
  // Optical flow for push() without motion: DIS (preset MEDIUM) or Farnebäck.
  OpticalFlowMethod flow = OpticalFlowMethod::Dis;
  // Keep each output frame's blended texture B and displayed distortion
  // Σ ω_l ξ_l (for measures and figures).
  bool keep_layers = false;
  int threads = 0;  // 0: default_threads()
  // Called after each output frame with the number of frames out so far.
  std::function<void(long frames_out)> progress;
};

struct WatercolorFrame {
  Image image;
  std::vector<float> pigment;     // B (keep_layers only)
  std::vector<float> distortion;  // Σ ω_l ξ_l in [0,1] (keep_layers only)
};

struct WatercolorStats {
  long frames_in = 0, frames_out = 0;
  double flow_seconds = 0;       // optical flow, both directions
  double advection_seconds = 0;  // advection, distortion, blending and compositing
};

// The streaming filter. Output frame t is ready once the reverse layers of
// every pair reach it: when the frame that regenerates them has been pushed
// (at most max τ frames later), or at finish(). Held: at most max τ + 1
// frames with their flows, and the reverse fields of the pending periods
// (Σ τ_k): memory bounded whatever the clip's length (docs/WATERCOLOR.md).
class DCURVES_API WatercolorVideo {
 public:
  // Errors: Argument (tau empty, > 4 pairs or a period < 2, pigment, paper
  // or scale out of range, an empty or non-periodic-sized texture, a frame
  // size ≤ 0 or above 16384 on a side).
  static Result<WatercolorVideo> create(int width, int height, const WatercolorOptions& options = {});
  WatercolorVideo(WatercolorVideo&&) noexcept;
  WatercolorVideo& operator=(WatercolorVideo&&) noexcept;
  ~WatercolorVideo();

  // The next frame; the motion is the optical flow of `frame` (or of
  // `flow_source`, a frame of the same size, e.g. the unfiltered frame of a
  // simplified video). Appends the frames that became ready to *out.
  Status push(const Image& frame, std::vector<WatercolorFrame>* out);
  Status push(const Image& frame, const Image& flow_source, std::vector<WatercolorFrame>* out);
  // The next frame with its exact motion: `backward` maps it to the previous
  // frame (x_{t−1} − x_t; ignored for the first frame), `forward` to the next
  // (x_{t+1} − x_t; may be empty for the last). Fields of the frame's size.
  Status push(const Image& frame, const MotionField& backward, const MotionField& forward,
              std::vector<WatercolorFrame>* out);
  // The end of the clip: appends the remaining frames.
  Status finish(std::vector<WatercolorFrame>* out);
  const WatercolorStats& stats() const;
  // Frame-sized buffers held now (frames, flows, coordinate fields, and the
  // spare ones kept for reuse).
  long fields_held() const;

  struct Impl;

 private:
  WatercolorVideo();
  std::unique_ptr<Impl> impl_;
};

// One shot: the whole clip in, the watercolor clip out (optical flow).
DCURVES_API Result<std::vector<Image>> watercolor_video(const std::vector<Image>& frames,
                                                        const WatercolorOptions& options = {});

}  // namespace dcurves
