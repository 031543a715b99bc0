// SPDX-License-Identifier: GPL-3.0-or-later
// The streaming video simplification (include/dcurves/convert/video.h):
// thesis Part II ch. 1 §3. Four passes — dilation, erosion (the closing),
// erosion, dilation (the opening) — each a 3D morphological operation of
// video_morph.h over a sliding window of frames.
#include <dcurves/convert/video.h>

#include "video_morph.h"

#include <dcurves/core/parallel.h>

#include <chrono>
#include <cmath>
#include <map>
#include <string>

namespace dcurves {

using namespace video;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct MotionData {
  Flow fwd, bwd;
  std::vector<std::uint8_t> trust_fwd, trust_bwd;
  bool has_fwd = false, has_bwd = false;
};

struct Pass {
  Morph op;
  std::map<long, Slot> in;  // input frames by index
  long received = 0;        // frames received so far
  long next_out = 0;        // the next frame this pass outputs
};

constexpr int kMaxSide = 16384;

}  // namespace

struct VideoSimplifier::Impl {
  VideoSimplifyOptions opt;
  ElementParams e;
  int width = 0, height = 0;
  std::unique_ptr<FlowEstimator> flow, flow_back;  // one per direction: both run at once
  Plane prev_grey;
  std::vector<float> prev_means;
  long n_in = 0;
  bool finished = false;
  std::map<long, MotionData> motion;
  // Closing (δ then ε), then opening (ε then δ): §2.
  Pass pass[4] = {{Morph::Dilate, {}, 0, 0}, {Morph::Erode, {}, 0, 0}, {Morph::Erode, {}, 0, 0},
                  {Morph::Dilate, {}, 0, 0}};
  VideoSimplifyStats stats;

  void feed(int k, const Rgb8& frame) {
    Pass& p = pass[k];
    prepare_slot(frame, e, p.op, &p.in[p.received], opt.threads);
    ++p.received;
  }

  // Runs every pass as far as its input allows; appends finished frames.
  void advance(std::vector<Image>* out) {
    const int H = e.h;
    for (int k = 0; k < 4; ++k) {
      Pass& p = pass[k];
      while (p.next_out < p.received) {
        const long t = p.next_out;
        const bool complete = finished && p.received == n_in;
        if (!(p.received > t + H || complete)) break;
        const auto t0 = std::chrono::steady_clock::now();
        std::vector<const Slot*> slots(2 * H + 1, nullptr);
        std::vector<Motion> motions(2 * H + 1);
        for (int j = -H; j <= H; ++j) {
          const long s = t + j;
          if (s < 0 || s >= p.received) continue;
          slots[j + H] = &p.in.at(s);
          auto m = motion.find(s);
          if (m == motion.end()) continue;
          Motion& mo = motions[j + H];
          if (m->second.has_fwd) mo.fwd = &m->second.fwd, mo.trust_fwd = &m->second.trust_fwd;
          if (m->second.has_bwd) mo.bwd = &m->second.bwd, mo.trust_bwd = &m->second.trust_bwd;
        }
        Rgb8 r;
        morph3d(slots, motions, e, p.op, width, height, &r, opt.threads);
        ++p.next_out;
        p.in.erase(p.in.begin(), p.in.lower_bound(t + 1 - H));
        if (k < 3) {
          feed(k + 1, r);
        } else {
          out->push_back(to_image(r));
          ++stats.frames_out;
          motion.erase(motion.begin(), motion.lower_bound(t + 1 - H));
        }
        stats.filter_seconds += seconds_since(t0);
        if (k == 3 && opt.progress) opt.progress(stats.frames_out);
      }
    }
  }
};

VideoSimplifier::VideoSimplifier() : impl_(std::make_unique<Impl>()) {}
VideoSimplifier::VideoSimplifier(VideoSimplifier&&) noexcept = default;
VideoSimplifier& VideoSimplifier::operator=(VideoSimplifier&&) noexcept = default;
VideoSimplifier::~VideoSimplifier() = default;

Result<VideoSimplifier> VideoSimplifier::create(int width, int height, const VideoSimplifyOptions& o) {
  if (o.size < 1 || o.size % 2 == 0 || o.size > 255)
    return make_error(ErrorCode::Argument, "the disk size must be an odd number of pixels, 1 to 255, not " +
                                               std::to_string(o.size));
  if (o.frames < 1 || o.frames % 2 == 0 || o.frames > 99)
    return make_error(ErrorCode::Argument,
                      "the element's frame count must be odd, 1 to 99, not " + std::to_string(o.frames));
  if (!(o.threshold > 0) || !std::isfinite(o.threshold))
    return make_error(ErrorCode::Argument, "the outlier threshold must be positive");
  if (width <= 0 || height <= 0 || width > kMaxSide || height > kMaxSide)
    return make_error(ErrorCode::Argument, "frames of " + std::to_string(width) + "x" + std::to_string(height) +
                                               " (each side 1 to " + std::to_string(kMaxSide) + ")");
  VideoSimplifier v;
  Impl& m = *v.impl_;
  m.opt = o;
  m.e.h = (o.frames - 1) / 2;
  m.e.R = (o.size - 1) / 2;
  m.e.taper = o.taper;
  m.e.follow_flow = o.follow_flow;
  m.width = width;
  m.height = height;
  if (o.follow_flow && m.e.h > 0) {
    m.flow = std::make_unique<FlowEstimator>(o.flow);
    m.flow_back = std::make_unique<FlowEstimator>(o.flow);
  }
  return v;
}

Status VideoSimplifier::push(const Image& frame, std::vector<Image>* out) {
  Impl& m = *impl_;
  if (m.finished) return make_error(ErrorCode::Argument, "push() after finish()");
  if (frame.width != m.width || frame.height != m.height ||
      frame.rgb.size() != std::size_t(m.width) * m.height * 3)
    return make_error(ErrorCode::Argument, "frame " + std::to_string(m.n_in) + " is " +
                                               std::to_string(frame.width) + "x" + std::to_string(frame.height) +
                                               ", the video " + std::to_string(m.width) + "x" +
                                               std::to_string(m.height));
  const Rgb8 f = to_rgb8(frame);
  const long n = m.n_in;
  if (m.flow) {
    const auto t0 = std::chrono::steady_clock::now();
    Plane g = grey(f);
    std::vector<float> means = box_means(f);
    if (n > 0) {
      MotionData& a = m.motion[n - 1];
      MotionData& b = m.motion[n];
      // The two directions at once (each flow is itself parallel inside
      // OpenCV; two at a time fill its serial parts).
      parallel_for(2, 1, [&](std::size_t k, std::size_t) {
        if (k == 0) {
          a.fwd = (*m.flow)(m.prev_grey, g);
          a.trust_fwd = trust_map(m.prev_means, means, a.fwd, m.opt.threshold);
        } else {
          b.bwd = (*m.flow_back)(g, m.prev_grey);
          b.trust_bwd = trust_map(means, m.prev_means, b.bwd, m.opt.threshold);
        }
      }, m.opt.threads);
      a.has_fwd = b.has_bwd = true;
    }
    m.prev_grey = std::move(g);
    m.prev_means = std::move(means);
    m.stats.flow_seconds += seconds_since(t0);
  }
  const auto t0 = std::chrono::steady_clock::now();
  m.feed(0, f);
  m.stats.filter_seconds += seconds_since(t0);
  ++m.n_in;
  ++m.stats.frames_in;
  m.advance(out);
  return Ok{};
}

Status VideoSimplifier::finish(std::vector<Image>* out) {
  Impl& m = *impl_;
  if (m.finished) return make_error(ErrorCode::Argument, "finish() called twice");
  m.finished = true;
  m.advance(out);
  return Ok{};
}

const VideoSimplifyStats& VideoSimplifier::stats() const { return impl_->stats; }

long VideoSimplifier::frames_buffered() const {
  long n = long(impl_->motion.size());
  for (const Pass& p : impl_->pass) n += long(p.in.size());
  return n;
}

Result<std::vector<Image>> simplify_video(const std::vector<Image>& frames, const VideoSimplifyOptions& options) {
  if (frames.empty()) return make_error(ErrorCode::Argument, "a video of no frames");
  auto s = VideoSimplifier::create(frames[0].width, frames[0].height, options);
  if (!s) return s.error();
  std::vector<Image> out;
  out.reserve(frames.size());
  for (const Image& f : frames)
    if (Status st = s->push(f, &out); !st) return st.error();
  if (Status st = s->finish(&out); !st) return st.error();
  return out;
}

Result<Image> simplify_frame(const Image& frame, int size) {
  VideoSimplifyOptions o;
  o.size = size;
  o.frames = 1;
  auto v = simplify_video({frame}, o);
  if (!v) return v.error();
  return std::move(v->front());
}

}  // namespace dcurves
