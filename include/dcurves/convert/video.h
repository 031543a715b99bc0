// SPDX-License-Identifier: GPL-3.0-or-later
// Temporally coherent detail removal for video (thesis Part II, ch. 1):
// greyscale morphology per channel, one closing then one opening (§2), with
// a spatiotemporal structuring element that follows the optical flow (§3).
//
// The element centred on pixel x of frame t is a stack of disks over the k
// frames t−h … t+h (k = 2h+1): the disk of frame t+j has radius r_j and is
// centred on p_j, the position of x carried along the flow,
//     p_0 = x,  p_{j+1} = p_j + F_{t+j}(p_j),  p_{j−1} = p_j + B_{t+j}(p_j),
// F_s the forward flow (frame s → s+1), B_s the backward one (s → s−1), both
// sampled bilinearly. Taper (§3, Fig. 1.5): the disks shrink towards the
// element's ends, so features appear and disappear gradually; by default
// (Taper::Round) as a ball's slices, r_j = round(R·√(1 − (j/(h+1))²)),
// R = (size−1)/2 (7×7×9: radii 2 2 3 3 3 3 3 2 2). Taper::Linear, a double
// cone r_j = round(R·(h+1−|j|)/(h+1)) (1 1 2 2 3 2 2 1 1), shrinks more and
// flickers more: docs/PERFORMANCE.md compares them.
// Outliers (§3): a step s → s±1 is trusted where the 3×3 mean RGB colours
// (values 0–1) at its two ends differ by at most `threshold` (L2); the first
// untrusted step truncates the element in time there (no holes in it). The
// element also ends at the video's first and last frame and where the
// trajectory leaves the frame.
// The 3D dilation at (x,t) is the maximum over j of the 2D disk dilation of
// frame t+j sampled (bilinearly) at p_j; erosion likewise with the minimum.
// Where the flow is consistent (F and B inverse) the element of (x,t) holds
// (y,s) exactly when the element of (y,s) holds (x,t): this gathering
// dilation is then the adjoint of the erosion, and the opening and closing
// are the usual ones.
// Values are 8-bit (frames are rounded to 1/255 on input): minimum and
// maximum commute with the sRGB curve, so the result does not depend on the
// colour encoding except through the bilinear lookups.
#pragma once

#include <dcurves/core/image.h>
#include <dcurves/core/result.h>
#include <dcurves/export.h>

#include <functional>
#include <memory>
#include <vector>

namespace dcurves {

enum class OpticalFlowMethod {
  Dis,        // cv::DISOpticalFlow, preset MEDIUM (Kroeger et al. 2016)
  Farneback,  // cv::calcOpticalFlowFarneback (Farnebäck 2003)
};

enum class Taper {
  Round,   // r_j = round(R·√(1 − (j/(h+1))²)): a ball's slices (default)
  Linear,  // r_j = round(R·(h+1−|j|)/(h+1)): a double cone
  None,    // r_j = R: a constant-width element (Fig. 1.4c, for comparison)
};

struct VideoSimplifyOptions {
  // Diameter in pixels of the disk at the element's middle frame: an odd
  // number ≥ 1 (1: no spatial extent). Thin features narrower than it go.
  int size = 7;
  // Temporal extent k of the element in frames: odd, ≥ 1 (1: the per-frame
  // 2D filter). The thesis' default element is 7×7×9.
  int frames = 9;
  OpticalFlowMethod flow = OpticalFlowMethod::Dis;
  // Outlier threshold: the L2 distance between the 3×3 mean RGB colours
  // (values 0–1) at the two ends of a flow vector above which the motion is
  // not trusted. > 0; large values trust every vector.
  double threshold = 0.1;
  // How the disks shrink towards the element's first and last frames (§3).
  Taper taper = Taper::Round;
  // Translate the disks along the flow (§3); false: an axis-aligned stack
  // that ignores the motion (for comparison). No flow is computed then.
  bool follow_flow = true;
  // Threads for the filter and the flow (0: default_threads()).
  int threads = 0;
  // Called after each output frame with the number of frames written so far
  // (the total is unknown while streaming). May be empty.
  std::function<void(long frames_out)> progress;
};

// Where the time went (seconds of wall clock, summed over the frames).
struct VideoSimplifyStats {
  long frames_in = 0, frames_out = 0;
  double flow_seconds = 0;    // optical flow, both directions, and the outlier maps
  double filter_seconds = 0;  // the four 3D morphological passes
};

// The streaming filter: frames are pushed once, in order; each pass keeps a
// window of 2h+1 frames (h = (k−1)/2) with their disk-filtered versions,
// and the flows of the 5h+1 frames they span are kept: at most 13·h + 5
// frame-sized buffers (frames_buffered()), whatever the video's length. Output frame t is
// ready once input frame t + 2(k−1) has been pushed (or at finish()).
class DCURVES_API VideoSimplifier {
 public:
  // Errors: Argument (size, frames, threshold, a frame size ≤ 0 or above
  // 16384 on a side).
  static Result<VideoSimplifier> create(int width, int height, const VideoSimplifyOptions& options = {});
  VideoSimplifier(VideoSimplifier&&) noexcept;
  VideoSimplifier& operator=(VideoSimplifier&&) noexcept;
  ~VideoSimplifier();

  // The video's next frame (of the created size); appends the output frames
  // that became ready to *out, in order. Error: Argument (another size, or
  // after finish()).
  Status push(const Image& frame, std::vector<Image>* out);
  // The end of the video: appends the remaining output frames to *out.
  Status finish(std::vector<Image>* out);
  const VideoSimplifyStats& stats() const;
  // Frame-sized buffers held now (each pass's frames, each frame's flows):
  // at most 13·h + 5 whatever the length.
  long frames_buffered() const;

  struct Impl;

 private:
  VideoSimplifier();
  std::unique_ptr<Impl> impl_;
};

// One shot: the whole clip (frames of one size) in, the simplified clip out.
DCURVES_API Result<std::vector<Image>> simplify_video(const std::vector<Image>& frames,
                                                      const VideoSimplifyOptions& options = {});

// The per-frame 2D filter (§2, Fig. 1.3f): closing then opening with the disk
// of diameter `size` (odd ≥ 1) used at the element's middle frame.
DCURVES_API Result<Image> simplify_frame(const Image& frame, int size = 7);

}  // namespace dcurves
