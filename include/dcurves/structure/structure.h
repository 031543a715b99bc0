// SPDX-License-Identifier: GPL-3.0-or-later
// Scale-space structure extraction (thesis ch. 2 §3.1): multi-scale Canny
// edges on the Di Zenzo colour gradient of a Gaussian derivative scale space,
// edge lifetime (§3.1.2) and best scale (§3.1.3). The vectorizer (ch. 3 §3.3)
// and the abstraction filters (ch. 2 §3.3, §4) read the Structure.
//
// Pixel (i, j) (row i, column j) of the input has its centre at
// (j + 0.5, i + 0.5) in image coordinates (y down), as in the renderer.
//
// Units. All gradients are measured on the sRGB-encoded values (as given by
// read_image, in [0,1]) in "per pixel" units. The Canny detector at scale σ
// thresholds the edge strength
//     E_σ = √(2π) · σ₁^(1−γ) · σ^γ · √(λ₊ / 3),
// where λ₊ is the largest eigenvalue of the Di Zenzo structure tensor
// Σ_c ∇I_c ∇I_cᵀ (c = R, G, B) at scale σ and γ = canny_gamma. √(λ₊/3) is
// the RMS over the channels of the directional derivative, so E is a step
// contrast: an ideal grey step of amplitude A (every channel jumps by A) blurred
// by σ_b gives E_σ = A·σ₁^(1−γ)σ^γ / √(σ_b² + σ²), i.e. ≈ A (slightly less)
// for a sharp step at σ ≫ σ_b with γ = 1. A colour step gives ‖ΔRGB‖/√3.
// With γ = 1 (the default) E is scale-invariant for steps: a step above the
// threshold survives all scales until its neighbours interfere (case (b) of
// Fig. 2.6), fine texture dies fast, and blurry edges may be born at coarser
// scales (case (c)). γ = 0 thresholds the raw gradient (in the same unit at
// σ₁), under which a step of amplitude A dies near σ = σ₁·A / canny_high.
#pragma once

#include <dcurves/export.h>
#include <dcurves/core/result.h>
#include <dcurves/core/image.h>

#include <cstdint>
#include <functional>
#include <vector>

namespace dcurves {

// Options, with the thesis's defaults (potrace_param_t style).
struct StructureOptions {
  double sigma0 = 1.0;       // finest scale σ₁, pixels (> 0)
  double delta_sigma = 0.4;  // σ_{i+1} − σ_i (Bergholm: < 0.5 keeps edge shifts < 1 px; > 0)
  int scales = 30;           // N, the number of scales (1..1024); σ_N = σ₁ + (N−1)Δσ
  // Canny hysteresis thresholds on E_σ (see Units above: a grey-step
  // contrast in sRGB-encoded [0,1] units; 0 ≤ low ≤ high). At σ₁ a sharp
  // pixel step of amplitude A has E ≈ 0.88·A (its centre falls between two
  // pixel centres). The defaults keep the full detail a vectorizer wants
  // (most visible edges of a photo, JPEG noise and the finest texture
  // excluded): a sharp grey step of ≈ 17/255 starts an edge, one of
  // ≈ 7/255 continues it; the lifetime then ranks them. (The thesis's
  // 0.82 / 0.328, "for most images", are in its Matlab units; its low/high
  // ratio 0.4 is kept.)
  double canny_high = 0.06;
  double canny_low = 0.025;
  // γ of the Canny edge strength E_σ ∝ σ^γ (0 ≤ γ ≤ 1): 1 = scale-normalized
  // (default), 0 = raw gradient. Only coarse scales depend on it (E_σ₁ does not).
  double canny_gamma = 1.0;
  // An edge pixel at scale σ_i (i > 1) farther than this (Chebyshev distance,
  // pixels) from every edge of σ_{i−1} and from every edge already in the
  // finest mask is "born" at σ_i (case (c) of Fig. 2.6) and dragged down to
  // the finest mask at its birth position. ≥ 0.
  int birth_distance = 2;
  // Membership (§3.1.2) asks ‖P_σi(p) − p‖ < T_σi = σi/Δσ (the thesis) and,
  // when link_step > 0, also ‖P_σi(p) − P_σi−1(p)‖ ≤ link_step (pixels): the
  // projection must move continuously along scale (Bergholm: < 1 px per
  // Δσ < 0.5, plus a pixel of discretization). Without it (link_step ≤ 0)
  // the tolerance σ/Δσ (31 px at σ = 12.6) links most texture near a big
  // outline to that outline, and every such pixel lives through all scales.
  // Finite.
  double link_step = 2.0;
  bool keep_scales = false;     // keep every scale's edge mask (abstraction's shape mode)
  bool keep_gradients = false;  // fill Structure::gradients (contrast correction, §3.3)
  bool keep_projections = false;  // fill Structure::projection (shape abstraction, §4.2)
  // Threads for OpenCV and the per-pixel loops: 0 = OpenCV's current setting
  // (all cores by default). A positive value sets cv::setNumThreads for the
  // duration of the call (process-wide) and restores it afterwards.
  int threads = 0;
};

struct Structure {
  int width = 0, height = 0;
  std::vector<double> sigmas;        // σ_i, i = 0..N−1
  // Finest-scale edge mask C*_σ₁ (edges born at coarser scales dragged down,
  // §3.1.1): 1 on edge pixels, W·H, row-major.
  std::vector<std::uint8_t> edges;
  // On edge pixels: lifetime L(p) as a count of scales (1..N) the edge
  // survives through (membership m_σ(p) = 1); 0 elsewhere. A dragged edge
  // born at scale index b counts as a member at every scale ≤ b.
  std::vector<float> lifetime;
  // On edge pixels: best scale B(p), a σ in pixels (first local maximum of
  // √σ·|∇I| along scale at the projected positions); 0 elsewhere. Searched
  // over the scales where the edge is a member (from its birth scale to
  // its last living scale); an interior maximum is refined by the parabola
  // through it and its two neighbours (within ±Δσ/2); a maximum at the
  // birth scale gives that σ; when √σ·|∇I| only grows, the last living
  // scale. So σ₁ ≤ B ≤ σ_N. For a step blurred by σ_b ≥ σ₁, B ≈ σ_b
  // (Fig. 2.7).
  std::vector<float> best_scale;
  // On edge pixels: the Di Zenzo gradient direction at the finest scale
  // (unit vector, image coordinates, pointing towards increasing intensity),
  // 2 floats per pixel; 0 elsewhere. "Towards increasing intensity": the
  // sign that makes the Rec. 709 luma derivative positive, or, where that is
  // below 5% of the colour gradient (isoluminant edges), the sign of the
  // channel with the largest derivative along the axis. Dragged edges take
  // the direction at their birth scale (at the birth position).
  std::vector<float> normal;
  // On edge pixels: the sub-pixel edge point (x, y), image coordinates (the
  // pixel centre is (j + 0.5, i + 0.5)): the maximum of the edge strength
  // along the normal, from the parabola through the strengths at p − n, p
  // and p + n at the birth scale, within half a pixel of the centre along n.
  // 2 floats per pixel; 0 elsewhere.
  std::vector<float> position;
  // On edge pixels: the scale index (0..N−1) at which the edge was born:
  // 0 for edges of the finest Canny mask, b > 0 for dragged ones.
  std::vector<std::uint16_t> birth;
  // When keep_gradients: on edge pixels, the raw per-channel gradient
  // (∂R/∂x, ∂R/∂y, ∂G/∂x, ∂G/∂y, ∂B/∂x, ∂B/∂y), per pixel, of the
  // sRGB-encoded image at the best scale B(p), measured at the projected
  // position P_σ(p) (linearly interpolated between the two scales around a
  // refined B, each at its own projection); 6 floats per pixel, 0 elsewhere. For a step of amplitude
  // A blurred by σ_b, 2·B·√π·(∂I/∂n) ≈ A (contrast correction, §3.3).
  std::vector<float> gradients;
  // When keep_projections: on edge pixels, P_σ(p), the pixel of C_σ that p
  // projects onto at its last living scale σ = σ_{L(p)−1} (scale index
  // lifetime − 1), as the pixel centre (x, y) in image coordinates; 2 floats
  // per pixel, 0 elsewhere. A pixel that dies at the scale after its birth
  // (or lives only at the finest scale) projects onto itself. Multi-scale
  // shape abstraction (ch. 2 §4.2) draws each edge there.
  std::vector<float> projection;
  // When keep_scales: per scale, the edge mask C_σi (W·H bytes each; the
  // raw Canny mask, without dragged edges).
  std::vector<std::vector<std::uint8_t>> scale_edges;
};

// Progress callback: fraction done in [0,1], called once per scale; may be empty.
using ProgressFn = std::function<void(double)>;

// One-shot extraction. img: sRGB-encoded RGB in [0,1] (non-finite values
// become 0 after the first blur, so their neighbourhood gets edges).
// Errors: Argument (empty image, bad options).
DCURVES_API Result<Structure> extract_structure(const Image& img,
                                                const StructureOptions& options = {},
                                                const ProgressFn& progress = {});

}  // namespace dcurves
