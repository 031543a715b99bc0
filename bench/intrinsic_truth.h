// SPDX-License-Identifier: GPL-3.0-or-later
// Ground truth for intrinsic images (thesis Part IV ch. 7 §5, Fig. 7.10,
// Table 7.1): a synthetic scene of known reflectance and illumination
// rendered by the scene module's rasterizer, scripted user strokes, the
// error measures, and two baselines to compare the solver with (luminance
// as illumination; a chromaticity Retinex with Poisson integration).
//
// Image formation. Per pixel and channel, linear light:
//     I = R·s,  s = ambient + Σ_lights c_l·max(0, n·l)·v_l,
// n the surface normal, l the unit direction to light l (a point light
// far from the scene, no fall-off), v_l ∈ {0, 1} its visibility from a
// shadow map (the occluders rasterized again from the light, depths
// compared), then s divided by its maximum over the image (and channels),
// so s ≤ 1 with s = 1 at the most lit pixel. White light: s is one scalar
// per pixel; coloured light: the lights and ambient have colours, s is RGB.
// The solver's input is I sRGB-encoded (float, not quantised).
#pragma once

#include <dcurves/core/image.h>
#include <dcurves/core/result.h>
#include <dcurves/format/strokes.h>
#include <dcurves/scene/gbuffer.h>
#include <dcurves/scene/scene.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace dcurves::bench {

// A per-pixel field of `channels` floats, row-major, k = i·width + j.
struct Field {
  int width = 0, height = 0, channels = 1;
  std::vector<float> v;
  float at(std::size_t k, int c) const { return v[k * std::size_t(channels) + std::size_t(channels == 1 ? 0 : c)]; }
};

struct TruthLight {
  glm::vec3 position{0.0f};          // world space
  std::array<float, 3> color{1, 1, 1};  // c_l before the normalisation
};

struct TruthSceneOptions {
  int width = 800, height = 600;
  bool colored_light = false;  // a warm key light, a cool fill and a bluish ambient
  // A PLY/OBJ/OFF mesh added as one more object (the Stanford bunny of
  // opencv-doc: bench::data_dir()/viz/data/bunny.ply); empty: none. Scaled
  // to 1.1 units high and set on the floor. Io error when missing.
  std::string bunny;
  int shadow_map = 0;  // the shadow maps' size in pixels; 0: 2·max(width, height), at least 1024
  int threads = 0;     // 0: default_threads()
};

// The scene's objects in order (scene.objects[k], gbuffer.object = k):
// floor, wall, red sphere, striped sphere, cube, then the bunny if any.
// Reflectances (linear): the floor a checker of orange and blue squares of
// 0.6 units; the wall solid noise between green and ochre; a uniform red
// sphere; a sphere of yellow and purple stripes; a cube of green and pink
// 0.3-unit checks; a uniform light blue bunny. Only the spheres, the cube
// and the bunny cast shadows (the floor and wall bound the scene).
// Every pixel sees a surface (object ≥ 0), so R > 0 and s ≥ the ambient
// (after normalisation) everywhere.
struct TruthScene {
  int width = 0, height = 0;
  Field reflectance;   // R, 3 channels, linear, in (0, 1]
  Field illumination;  // s, 1 channel (white light) or 3 (coloured), ≤ 1
  Field linear;        // I = R·s, 3 channels
  Image image;         // I sRGB-encoded: the solver's input
  std::array<float, 3> ambient{0, 0, 0};  // s of a pixel no light reaches (normalised)
  std::vector<TruthLight> lights;         // colours normalised like s
  scene::Scene scene;
  scene::Camera camera;
  scene::GBuffer gbuffer;  // the camera's view: object ids, normals, texture coordinates
};

// Errors: those of the rasterizer and of read_mesh (Io when `bunny` is
// missing); Argument for a size outside [16, 8192].
Result<TruthScene> make_truth_scene(const TruthSceneOptions& options = {});

// Scripted strokes, in the order a user draws them (§5 "User
// Interactions"): first one fixed-illumination stroke per object on its
// most lit pixels (a short straight line of 8–16 px along the direction
// where s varies least, s within 1 % under it and one reflectance where
// possible; under coloured light each channel peaks at its own place, and
// the least varying line or dot near the most lit pixel is taken), its
// value the mean ground-truth s under it, per channel. Then constant-
// reflectance strokes (one reflectance under the whole brush, placed where
// s varies most: across shadow and shading boundaries) alternating with
// constant-illumination strokes (s within 1 % under the whole brush, placed
// across the most reflectance edges): straight lines of 20–120 px, half of
// the candidates centred on a shading (resp. reflectance) edge, the best of
// 600 random candidates; each kind visits the objects in turn, leaving out
// those where it finds no place. Brushes are 5, 7 or 9 px; strokes keep 12
// px apart (4 px for fixed strokes); lengths, gaps and brushes scale with
// min(width, height)/600 (brushes at least 3 px). Every stroke is its own
// group (a distinct colour), except that fixed strokes of value 1 share one
// (one white brush). The script depends on the scene and `seed` only;
// `count` takes its first strokes, so the first k strokes are the same for
// every count ≥ k. Canvas = image size (canvas units are pixels).
struct ScriptOptions {
  int strokes = 50;         // strokes in the script (fewer when no placement is found)
  int count = 0;            // strokes returned: the first `count`; 0: all
  std::uint64_t seed = 1;   // placement
  // Table 7.1's alterations, drawn per stroke from perturb_seed in script
  // order (the same for every count):
  // Each stroke moved by a random offset of length ≤ move px (uniform in
  // the disk); a fixed stroke keeps the value of where it was placed.
  double move = 0;
  double value_error = 0;   // each fixed value × (1 + u), u uniform in [−value_error, value_error]
  bool values_one = false;  // every fixed value set to 1 (after the above)
  std::uint64_t perturb_seed = 1;
};
StrokeSet scripted_strokes(const TruthScene& truth, const ScriptOptions& options = {});

// Measures. Both take an estimate and the ground truth of the same size;
// a one-channel field against a three-channel one is compared channel by
// channel (the grey value for each). Argument error on other sizes.
//
// Per-pixel error: the mean over pixels and channels of |s − s_gt|, in
// percent of full light (s = 1). This is our reading of thesis Table 7.1's
// "average per-pixel error" (not defined further there).
Result<double> per_pixel_error(const Field& estimate, const Field& truth);
// Local mean squared error (Grosse, Johnson, Adelson, Freeman, "Ground
// truth dataset and baseline evaluations for intrinsic image algorithms",
// ICCV 2009): over windows of window×window pixels every `step` pixels
// (the top-left corners i, j = 0, step, … while the window fits), each
// channel of each window scaled by its least-squares best factor α
// (α = 0 when Σ estimate² ≤ 1e-5, as their code), the squared errors
// summed, divided by the same sum for an all-zero estimate (Σ truth²). So
// 0 = exact up to a local scale, 1 = no better than zero.
Result<double> lmse(const Field& estimate, const Field& truth, int window = 20, int step = 10);

// A linear field from an sRGB-encoded image (3 channels).
Field linear_field(const Image& image);
// The reflectance I/s (per channel; s clamped below at 1e-4).
Field reflectance_of(const Field& linear, const Field& illumination);
// A field as an sRGB-encoded image for figures (grey for one channel),
// values × gain.
Image field_image(const Field& f, float gain = 1.0f);

// Baselines: illumination estimates from the same input as the solver (the
// sRGB-encoded image, linearised) and the same fixed-illumination strokes:
// their pixels are `coverage` (cover_strokes(strokes, width, height), as
// the solver's IntrinsicSolver::solve(strokes, coverage)). Errors: Argument
// (an empty image; a coverage of another number of groups, or a pixel
// outside the image).
//
// Luminance: s = k·Y(I), Y the Rec. 709 luminance of linear I, k by least
// squares on the fixed pixels, k = Σ Y t / Σ Y² (t: the stroke value; per
// channel of t when colored, giving three channels); k = 1 without fixed
// strokes.
Result<Field> luminance_illumination(const Image& image, const StrokeSet& strokes, const StrokeCoverage& coverage,
                                     bool colored = false);

// Retinex (Horn's, with the chromaticity classifier of Tappen, Freeman and
// Adelson 2005): the difference of log I between 4-neighbours is a
// reflectance change when their chromaticities c = I/(I_r+I_g+I_b) differ by
// more than `threshold` (Euclidean), else illumination; the illumination
// differences of log Y (of each channel's log I when colored) are
// integrated by solve_poisson (Neumann borders, least squares), reflectance
// links set to 0; s = exp, scaled by least squares in log to the fixed
// pixels (log k = mean of log t − log s); without fixed strokes max s = 1.
struct RetinexOptions {
  // A middle value; on our scene (bench/quality_intrinsic) the smaller the
  // better under white light, where shading keeps the chromaticity exactly:
  // the quality program reports the best of 0.0003 … 0.1.
  double threshold = 0.02;
  bool colored = false;
};
Result<Field> retinex_illumination(const Image& image, const StrokeSet& strokes, const StrokeCoverage& coverage,
                                   const RetinexOptions& options = {});

}  // namespace dcurves::bench
