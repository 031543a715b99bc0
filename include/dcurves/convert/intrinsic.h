// SPDX-License-Identifier: GPL-3.0-or-later
// User-assisted intrinsic images (thesis Part IV ch. 7): a photo I = s·R
// split into an illumination s and a reflectance R from a few strokes.
//
// Model (§3.1–3.2). In every w×w window W_k the reflectances lie on a plane
// a_k·R = 1, so s_j = a_k·I_j for j in W_k (eq. 7.4). Eliminating a_k from
//     e_k = Σ_{j∈W_k} (s_j − a_k·I_j)² + ε|a_k|²                  (7.6)
// gives e_k = |N_k S_k|², M_k the (n+3)×3 matrix of the window's colours
// over √ε·Id, N_k = Id − M_k(M_kᵀM_k)⁻¹M_kᵀ (7.8–7.9), and the sparse
//     F(s) = sᵀ L s,  L = Σ_k N_kᵀN_k scattered to the window's pixels (7.11–7.12)
// (only the top-left n×n block of N_kᵀN_k touches s). ε = 10⁻⁶.
// Strokes (§3.2.1), z(B) = 1/|B| for the pixels B of one constraint group:
//     U^R = Σ_{i∈B} z Σ_{j∈B} |s_i I_j − s_j I_i|²                (7.13–7.14)
//         = 2z(T·Σ s_i² − |Σ_i s_i I_i|²),  T = Σ_j |I_j|²
//     U^S = Σ_{i∈B} z Σ_{j∈B} (s_i − s_j)²  = 2(Σ s_i² − z(Σ s_i)²)  (7.15)
// (a diagonal plus a rank-3 or rank-1 term: the solver never forms the
// dense block), and fixed pixels s_i = t̄_i as hard constraints (7.16):
//     argmin_s F(s) + w(U^R + U^S), s_C = t̄,  w = 1.
// Coloured illumination (§3.3): one solve per channel c, with I_j^c in
// place of I_j in U^R and t̄_i^c.
//
// Solve. The system restricted to the free pixels is SPD (ε > 0). It is
// solved coarse to fine on a pyramid (§4): each level halves the image by
// the distribution-preserving downsampling (4×4 blocks → 2×2 k-means
// representatives in the layout nearest in L²); the coarsest level is
// solved exactly, and each finer level starts from the coarser level's
// a-vectors (a_k = (M_kᵀM_k)⁻¹M_kᵀS_k, eq. 7.8) upsampled bilinearly and
// applied, s↑ = a↑·I, then is refined by a few conjugate-gradient
// iterations preconditioned by the diagonal (matrix-free for the stroke
// terms). Constraints move down the pyramid with the pixels they cover.
//
// Colours. Image holds sRGB-encoded values (core/image.h); the model needs
// linear light, so the input is linearised by the sRGB transfer function
// (§5 "Inputs"), unless linear_input. Outputs are encoded back.
#pragma once

#include <dcurves/core/image.h>
#include <dcurves/core/result.h>
#include <dcurves/export.h>
#include <dcurves/format/strokes.h>

#include <array>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace dcurves {

struct IntrinsicOptions {
  int window = 3;        // w: odd, 3..15 (3: 25 non-zeros per row of L)
  double epsilon = 1e-6; // ε of eq. 7.6, > 0
  double weight = 1.0;   // w of eq. 7.16, ≥ 0
  bool colored = false;  // §3.3: one solve per channel (illumination is RGB)
  bool linear_input = false;  // the image is already linear light
  // Constant-reflectance strokes keep only their pixels of one material:
  // those within 0.06 (L1) of the stroke group's median chromaticity I/ΣI
  // (one reflectance has one chromaticity under white light, eq. 7.2), so a
  // stroke that strays over a material edge does not tie two reflectances
  // (the strokes moved by 15 px of Table 7.1). Not with colored, where the
  // strokes mark reflectance under changing light colour (§5).
  bool trim_reflectance = true;
  // Pyramid levels (§4): 1 = solve at full size only; 0 = automatic (halve
  // while the coarse image keeps ≥ 32 pixels on its short side, at most 6:
  // 5 levels at 800×600; the coarse levels act as larger windows, §4).
  int levels = 0;
  // The coarsest level is solved exactly (Eigen's sparse LDLᵀ) when it has
  // at most direct_max_pixels pixels, else by PCG until the residual's norm is below
  // tolerance × the right-hand side's, or max_iterations. Each finer level
  // starts from the upsampled a-vectors and is refined by at most
  // refine_iterations PCG iterations (thesis §4: "refined with a few
  // Gauss-Seidel iterations"), stopping early at the same tolerance; so
  // levels = 1 on a large image is the fully converged (slow) solution of
  // the finest windows, and the pyramid's result keeps the larger effective
  // windows of its coarse levels (§4, Fig. 7.9).
  double tolerance = 1e-6;
  int max_iterations = 5000;
  int refine_iterations = 20;
  std::size_t direct_max_pixels = 40000;
  // s is clamped below at this value when R = I/s is formed (R = 0 where
  // I = 0), and s ≥ 0 in the output.
  double min_illumination = 1e-4;
  int threads = 0;  // 0: default_threads(); the result does not depend on it
  // Called after each pyramid level with the level (levels−1 = coarsest
  // first … 0) and the illumination upsampled to full size (linear, one
  // or three channels per pixel); may be empty. For early feedback.
  std::function<void(int level, const std::vector<float>& illumination)> on_level;
};

struct IntrinsicStats {
  int levels = 0;
  std::vector<int> iterations;       // per level, finest first
  double residual = 0;               // relative residual at the finest level
  std::size_t nonzeros = 0;          // of L at the finest level
  std::size_t fixed_pixels = 0, reflectance_pixels = 0, illumination_pixels = 0;
  // Parts with no fixed pixel: their illumination has no scale (§5: "each
  // component needs a fixed stroke"). L carries illumination across any
  // coloured neighbourhood, reflectance edges included, and stops only
  // where I ≈ 0; so a part is a 4-connected region of pixels with ΣI ≥
  // 0.005 (linear), joined also by each reflectance or illumination group.
  // Parts of at least max(64, 0.5 % of the image) pixels are solved with
  // s = 1 fixed at their brightest pixel and listed here as that pixel
  // (k = i·width + j) with their size.
  std::vector<std::pair<std::size_t, std::size_t>> unconstrained;  // (pixel, pixel count)
  std::size_t strokes_outside = 0;   // strokes that cover no pixel of the image
  double matrix_seconds = 0, solve_seconds = 0;
};

struct Intrinsic {
  int width = 0, height = 0;
  int channels = 1;                // 1, or 3 when colored
  std::vector<float> illumination; // s, linear, channels per pixel, row-major
  Image reflectance;               // R = I/s, sRGB-encoded (linear when linear_input)
  bool linear = false;             // linear_input was set: reflectance holds linear values
  IntrinsicStats stats;
};

// Illumination as an image: s per channel (grey = three equal channels),
// sRGB-encoded (linear when `linear`), values above 1 kept.
DCURVES_API Image illumination_image(const Intrinsic& d, bool linear = false);
// Composes R·s' (per channel) back to an sRGB-encoded image: s' = s, or 1 − s
// when invert (thesis Fig. 7.14: daylight → night), each then multiplied by
// tint (linear RGB).
struct RelightOptions {
  bool invert = false;
  std::array<float, 3> tint{1, 1, 1};
  double gain = 1.0;  // s' ← gain·s'
};
DCURVES_API Image relight(const Intrinsic& d, const RelightOptions& options = {});

// Reusable: the matrices of an image are built once (set_image), then any
// set of strokes is solved against them (solve), as the thesis' interactive
// session adds strokes (§4 "Multigrid Solver").
class DCURVES_API IntrinsicSolver {
 public:
  IntrinsicSolver();
  ~IntrinsicSolver();
  IntrinsicSolver(IntrinsicSolver&&) noexcept;
  IntrinsicSolver& operator=(IntrinsicSolver&&) noexcept;

  // Errors: Argument (empty image, a bad option), Invalid (NaN or negative
  // values), Limit (more than 2^26 pixels), Memory.
  Status set_image(const Image& image, const IntrinsicOptions& options = {});
  // Errors: Argument (no image; strokes on a canvas of another aspect ratio,
  // see cover_strokes). Strokes on another size of the same aspect ratio are
  // scaled.
  Result<Intrinsic> solve(const StrokeSet& strokes);
  // The same with coverage already computed for this image's size.
  Result<Intrinsic> solve(const StrokeSet& strokes, const StrokeCoverage& coverage);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One-shot.
DCURVES_API Result<Intrinsic> decompose_intrinsic(const Image& image, const StrokeSet& strokes,
                                                  const IntrinsicOptions& options = {});

}  // namespace dcurves
