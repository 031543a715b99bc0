// SPDX-License-Identifier: GPL-3.0-or-later
// The commands built on OpenCV's photo and video analysis (vectorize,
// sample-colors, abstract, simplify-video, watercolor, stylize-3d), and the
// photo decompositions (intrinsic, relight), live in the "vision" plugin
// (dcurves-vision.so), so the other commands start without loading OpenCV.
// Their --help text is here, shared by the placeholder the executable lists
// and the command itself.
#pragma once

namespace dcurves::cli {

inline constexpr const char* kVectorizeHelp =
    "Turn a photo (PNG, JPEG, or any format OpenImageIO reads: TIFF, EXR, WebP, ...) into\n"
      "diffusion "
      "curves on a canvas of the photo's size: multi-scale Canny edges of a Gaussian scale\n"
      "space, linked into pixel chains, fitted with Bezier curves (Potrace's method), with\n"
      "colours sampled on both sides and blur from each edge's best scale, then the colours\n"
      "fitted so that the render matches the photo (--color-fit). The defaults give full\n"
      "detail; --min-lifetime drops short-lived (detail) curves.";

inline constexpr const char* kSampleColorsHelp =
    "Assisted tracing (thesis ch. 3 §3.2): keep the curves' geometry and read their left and\n"
      "right colours and blur off a photo, which is stretched over the canvas. Outliers are\n"
      "rejected in CIE L*a*b*, the samples reduced to stops (Douglas-Peucker), and the stops'\n"
      "colours fitted so that the render at the photo's size matches it (--color-fit).";

inline constexpr const char* kAbstractHelp =
    "Simplify a photo along its scale-space structure (thesis ch. 2 §4): the multi-scale Canny\n"
      "edges are ranked by lifetime (the number of scales they survive); the kept edges' gradients\n"
      "are put back with their contrast (2·B·√π times the gradient at the best scale B) and the\n"
      "image rebuilt by an exact Poisson solve, then re-blurred with each edge's best scale.\n"
      "  --mode detail: remove the details, keeping the edges of lifetime >= --level (Fig. 2.9)\n"
      "  --mode shape:  draw each edge at its last scale: round big shapes, keep fine ones (Fig. 2.10)\n"
      "  --mode lines:  a line drawing (plain SVG), stroke width proportional to lifetime (Fig. 2.11)";

inline constexpr const char* kSimplifyVideoHelp =
    "Remove the detail of a video with temporal coherence (thesis Part II ch. 1): the thin\n"
      "features narrower than a disk of --size pixels (lines, speckles, texture; light and dark)\n"
      "go, by a morphological closing then an opening of each colour channel. The structuring\n"
      "element is a stack of --frames disks over consecutive frames that follows the optical\n"
      "flow, tapered (the disks shrink towards its first and last frames, so features appear and\n"
      "disappear gradually) and cut short in time where the motion is not trusted (--threshold).\n"
      "The thesis' default element is 7×7×9. A video or a frame pattern in, a video or a frame\n"
      "pattern out, streamed (memory independent of the length); size and frame rate kept.";

inline constexpr const char* kWatercolorHelp =
    "Render a video or a diffusion-curve animation as watercolor (thesis Part III): each\n"
      "frame is darkened and lightened by a pigment density (compositing of ch. 4 §1, after\n"
      "Bousseau et al. 2006) made of a pigment texture that follows the motion and a paper\n"
      "grain fixed on the screen. The pigment texture is advected by bidirectional texture\n"
      "advection (ch. 6 §2): per regeneration period --tau, a layer advected forwards and one\n"
      "backwards in time, blended by their distortion, so the texture sticks to the moving\n"
      "content without growing distorted. The motion is the optical flow of the frames, or for\n"
      "an animation the exact motion of its curves. --simplify first removes the detail (as\n"
      "simplify-video): the abstracted video with advected pigment of Fig. 6.4. Streamed\n"
      "(memory independent of the length); size and frame rate kept.";

inline constexpr const char* kStylize3dHelp =
    "Stylize a 3D scene with temporal coherence (thesis Part III ch. 5): meshes rendered along\n"
      "a camera path by a CPU rasterizer, shaded, and styled with solid textures carved in the\n"
      "objects (so the marks follow them) under an infinite zoom (so the marks keep their size\n"
      "on the screen at any distance: four octaves of the texture blended by the camera depth,\n"
      "§2.2). Styles: watercolor, binary (hatching, stippling), collage.";

inline constexpr const char* kIntrinsicHelp =
    "Split a photo I = s·R into an illumination s and a reflectance R from a few strokes (thesis\n"
      "Part IV ch. 7): in every small window the reflectances are assumed to lie on a plane, which\n"
      "makes s the minimum of a sparse least-squares energy; the strokes add what a photo cannot\n"
      "tell. The stroke file is an SVG of ordinary paths, drawn in any editor over the photo: each\n"
      "path says constant reflectance (its pixels have one colour under varying light), constant\n"
      "illumination (one light over varying colours) or fixed illumination with its value (1 =\n"
      "fully lit); paths of one kind and one stroke colour form one constraint (spec/strokes.md).\n"
      "Every part of the photo cut off by black needs a fixed stroke; where one has none, its\n"
      "brightest pixel is taken as fully lit, with a warning. Solved coarse to fine on a pyramid\n"
      "of the photo.";

inline constexpr const char* kRelightHelp =
    "Relight a photo: decompose it as `dcurves intrinsic` does (the same stroke file, spec/strokes.md,\n"
      "and options), then put its reflectance back under a new illumination s': the inverted\n"
      "illumination 1 - s (--invert: daylight to night, thesis Fig. 7.14), tinted (--tint) and\n"
      "scaled (--gain).";

struct VisionCommand {
  const char* name;
  const char* help;
};
inline constexpr VisionCommand kVisionCommands[] = {
    {"vectorize", kVectorizeHelp},
    {"sample-colors", kSampleColorsHelp},
    {"abstract", kAbstractHelp},
    {"simplify-video", kSimplifyVideoHelp},
    {"watercolor", kWatercolorHelp},
    {"stylize-3d", kStylize3dHelp},
    {"intrinsic", kIntrinsicHelp},
    {"relight", kRelightHelp},
};

}  // namespace dcurves::cli

// The plugin's entry point: runs `dcurves COMMAND ARGS...` (argv[1] is one of
// kVisionCommands) and returns the exit status.
extern "C" {
using DcurvesVisionMainFn = int (*)(int argc, char** argv);
}
