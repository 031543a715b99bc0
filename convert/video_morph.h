// SPDX-License-Identifier: GPL-3.0-or-later
// Private: the parts of the video simplification (include/dcurves/convert/
// video.h), each tested on its own (tests/test_video_simplify.cpp).
#pragma once

#include <dcurves/convert/video.h>
#include <dcurves/export.h>

#include <array>
#include <cstdint>
#include <vector>

namespace dcurves::video {

enum class Morph { Dilate, Erode };

// One 8-bit channel, row-major.
struct Plane {
  int width = 0, height = 0;
  std::vector<std::uint8_t> v;
  Plane() = default;
  Plane(int w, int h, std::uint8_t fill = 0) : width(w), height(h), v(std::size_t(w) * h, fill) {}
  std::uint8_t at(int x, int y) const { return v[std::size_t(y) * width + x]; }
};
using Rgb8 = std::array<Plane, 3>;

// Image (sRGB floats) ↔ planar 8-bit: round(clamp(v, 0, 1)·255) and v/255.
DCURVES_TEST_API Rgb8 to_rgb8(const Image& im);
DCURVES_TEST_API Image to_image(const Rgb8& p);

// The structuring element of radius r as offsets (dx, dy), r ≥ 0:
//   r = 0: the pixel; r = 1: the 4-neighbour cross; r = 2: the 3×3 square
//   ⊕ the cross (the digital disk x²+y² ≤ 6);
//   r ≥ 3: the octagon H(a) ⊕ V(a) ⊕ D(b) ⊕ D'(b) of line segments of
//   half-lengths a (horizontal, vertical) and b (the two diagonals),
//   a + 2b = r (the axis extent), chosen as the closest to the digital disk
//   x² + y² ≤ r² + r (equal to it for r = 3, 4; within ~6% of its points
//   above); near a = √2·b, the regular octagon. Corners at most 1.082·r + 0.5.
DCURVES_TEST_API std::vector<std::array<int, 2>> disk_offsets(int r);

// Dilation (max) or erosion (min) along one digital line: out(p) = op over
// |i| ≤ a of in(p + i·(dx, dy)), the points inside the plane only; (dx, dy)
// is (1,0), (0,1), (1,1) or (−1,1). van Herk (1992) and Gil & Werman (1993):
// block-wise prefix and suffix extrema, 3 comparisons per pixel whatever a.
DCURVES_TEST_API void morph_line(const Plane& in, int dx, int dy, int a, Morph op, Plane* out);

// 2D dilation: out(x) = max over b in disk_offsets(r), x+b inside, of in(x+b);
// erosion with min (the disks are symmetric, so this is δ_B and ε_B of
// thesis ch. 1 §2). For r ≥ 3 four line passes: cost independent of r.
DCURVES_TEST_API void morph_disk(const Plane& in, int r, Morph op, Plane* out);

// A flow field: uv[2·(y·w + x)], uv[…+1]: frame s pixel x ↦ x + (u, v) in
// the other frame (OpenCV's convention: from(x) ≈ to(x + uv(x))).
struct Flow {
  int width = 0, height = 0;
  std::vector<float> uv;
};

// The flow from `from` to `to` (grey planes of one size).
class DCURVES_TEST_API FlowEstimator {
 public:
  explicit FlowEstimator(OpticalFlowMethod method);
  ~FlowEstimator();
  FlowEstimator(const FlowEstimator&) = delete;
  FlowEstimator& operator=(const FlowEstimator&) = delete;
  Flow operator()(const Plane& from, const Plane& to);

 private:
  struct Impl;
  Impl* impl_;
};

// Rec. 601 grey (OpenCV's RGB→GRAY) of an 8-bit frame, for the flow.
DCURVES_TEST_API Plane grey(const Rgb8& f);

// 3×3 means of the frame's RGB (values 0–1, borders replicated): 3 floats a pixel.
DCURVES_TEST_API std::vector<float> box_means(const Rgb8& f);

// Outlier map of a flow (§3): 1 where ‖m_from(x) − m_to(x + uv(x))‖₂ ≤
// threshold (m: box_means, bilinear at the far end) and x + uv(x) is inside
// the frame, else 0.
DCURVES_TEST_API std::vector<std::uint8_t> trust_map(const std::vector<float>& means_from, const std::vector<float>& means_to,
                                    const Flow& flow, double threshold);

// r_j of the element (video.h) at frame offset j, |j| ≤ h.
DCURVES_TEST_API int element_radius(int j, int h, int R, Taper taper);

// A frame of a pass's input with its disk-filtered versions, by radius
// (only the radii the element uses are filled), each pixel packed as
// R | G << 8 | B << 16 (one load per bilinear tap).
struct Slot {
  std::vector<std::vector<std::uint32_t>> packed;
};
// The motion out of frame s: forward (s → s+1) and backward (s → s−1)
// flows with their outlier maps; null where there is none.
struct Motion {
  const Flow* fwd = nullptr;
  const std::vector<std::uint8_t>* trust_fwd = nullptr;
  const Flow* bwd = nullptr;
  const std::vector<std::uint8_t>* trust_bwd = nullptr;
};

struct ElementParams {
  int h = 4;            // half extent in frames: k = 2h+1
  int R = 3;            // middle radius
  Taper taper = Taper::Round;
  bool follow_flow = true;
};

// Fills slot->packed for the radii of the element, from the frame, on
// `threads` threads (0: max_threads()).
DCURVES_TEST_API void prepare_slot(const Rgb8& frame, const ElementParams& e, Morph op, Slot* slot, int threads = 0);

// The 3D dilation or erosion of frame t (video.h): slots[j + h] is frame
// t+j's slot or null (outside the clip), motions likewise (motion of frame
// t+j). out gets the result.
DCURVES_TEST_API void morph3d(const std::vector<const Slot*>& slots, const std::vector<Motion>& motions, const ElementParams& e,
             Morph op, int width, int height, Rgb8* out, int threads);

}  // namespace dcurves::video
