// SPDX-License-Identifier: GPL-3.0-or-later
// The parts of the video simplification (video_morph.h): 2D morphology by
// line decomposition, optical flow, outlier maps, the 3D element.
#include "video_morph.h"

#include <dcurves/core/parallel.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include <algorithm>
#include <cmath>
#include <set>

namespace dcurves::video {

Rgb8 to_rgb8(const Image& im) {
  Rgb8 p;
  for (auto& c : p) c = Plane(im.width, im.height);
  const std::size_t n = std::size_t(im.width) * im.height;
  for (std::size_t k = 0; k < n; ++k)
    for (int c = 0; c < 3; ++c) {
      const float v = im.rgb[3 * k + c];
      p[c].v[k] = std::uint8_t(std::lround(std::clamp(std::isfinite(v) ? v : 0.f, 0.f, 1.f) * 255.f));
    }
  return p;
}

Image to_image(const Rgb8& p) {
  Image im;
  im.width = p[0].width;
  im.height = p[0].height;
  const std::size_t n = std::size_t(im.width) * im.height;
  im.rgb.resize(3 * n);
  for (std::size_t k = 0; k < n; ++k)
    for (int c = 0; c < 3; ++c) im.rgb[3 * k + c] = p[c].v[k] / 255.f;
  return im;
}

namespace {

// Octagon half-lengths for r ≥ 3 (video_morph.h): a + 2b = r, and among
// those the (a, b) whose octagon {|x|, |y| ≤ a+2b, |x|+|y| ≤ 2a+2b} (the
// diagonal sum's holes are filled once a ≥ 1) differs in the fewest points
// from the digital disk x² + y² ≤ r² + r. Near b = r/(2+√2), a = √2·b
// (the regular octagon).
void octagon(int r, int* a, int* b) {
  long best = -1;
  for (int bb = 1; r - 2 * bb >= 1; ++bb) {
    const int aa = r - 2 * bb;
    long diff = 0;
    for (int y = -r - 1; y <= r + 1; ++y)
      for (int x = -r - 1; x <= r + 1; ++x) {
        const bool in_oct = std::abs(x) <= r && std::abs(y) <= r && std::abs(x) + std::abs(y) <= 2 * (aa + bb);
        const bool in_disk = long(x) * x + long(y) * y <= long(r) * r + r;
        diff += in_oct != in_disk;
      }
    if (best < 0 || diff < best) best = diff, *a = aa, *b = bb;
  }
}

using Offsets = std::vector<std::array<int, 2>>;

Offsets minkowski(const Offsets& x, const Offsets& y) {
  std::set<std::array<int, 2>> s;
  for (const auto& p : x)
    for (const auto& q : y) s.insert({p[0] + q[0], p[1] + q[1]});
  return {s.begin(), s.end()};
}

Offsets segment(int dx, int dy, int a) {
  Offsets s;
  for (int i = -a; i <= a; ++i) s.push_back({i * dx, i * dy});
  return s;
}

const Offsets kCross{{0, 0}, {1, 0}, {-1, 0}, {0, 1}, {0, -1}};

// The 4-neighbour cross, directly (5 reads a pixel); out may be &in.
void morph_cross(const Plane& in, Morph op, Plane* out) {
  const int w = in.width, h = in.height;
  Plane res(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t v = in.at(x, y);
      auto take = [&](int xx, int yy) {
        if (xx < 0 || yy < 0 || xx >= w || yy >= h) return;
        const std::uint8_t u = in.at(xx, yy);
        v = op == Morph::Dilate ? std::max(v, u) : std::min(v, u);
      };
      take(x - 1, y), take(x + 1, y), take(x, y - 1), take(x, y + 1);
      res.v[std::size_t(y) * w + x] = v;
    }
  *out = std::move(res);
}

}  // namespace

std::vector<std::array<int, 2>> disk_offsets(int r) {
  if (r <= 0) return {{0, 0}};
  if (r == 1) return kCross;
  if (r == 2) return minkowski(minkowski(segment(1, 0, 1), segment(0, 1, 1)), kCross);
  int a, b;
  octagon(r, &a, &b);
  return minkowski(minkowski(segment(1, 0, a), segment(0, 1, a)),
                   minkowski(segment(1, 1, b), segment(-1, 1, b)));
}

void morph_line(const Plane& in, int dx, int dy, int a, Morph op, Plane* out) {
  const int w = in.width, h = in.height;
  Plane res(w, h);
  if (a <= 0 || w == 0 || h == 0) {
    *out = in;
    return;
  }
  const std::uint8_t neutral = op == Morph::Dilate ? 0 : 255;
  const int L = 2 * a + 1;
  const int nmax = std::max(w, h);
  std::vector<std::uint8_t> f(nmax + 2 * a), g(f.size()), hs(f.size());
  std::vector<std::size_t> idx(nmax);
  auto inside = [&](int x, int y) { return x >= 0 && y >= 0 && x < w && y < h; };
  auto run = [&](int x0, int y0) {
    int n = 0;
    for (int x = x0, y = y0; inside(x, y); x += dx, y += dy) idx[n++] = std::size_t(y) * w + x;
    const int m = n + 2 * a;
    std::fill(f.begin(), f.begin() + a, neutral);
    for (int i = 0; i < n; ++i) f[a + i] = in.v[idx[i]];
    std::fill(f.begin() + a + n, f.begin() + m, neutral);
    // g: running extremum from each block's start; hs: to each block's end.
    for (int i = 0; i < m; ++i)
      g[i] = i % L == 0 ? f[i] : (op == Morph::Dilate ? std::max(g[i - 1], f[i]) : std::min(g[i - 1], f[i]));
    for (int i = m - 1; i >= 0; --i)
      hs[i] = (i % L == L - 1 || i == m - 1)
                  ? f[i]
                  : (op == Morph::Dilate ? std::max(hs[i + 1], f[i]) : std::min(hs[i + 1], f[i]));
    // The window [i, i+2a] of f spans at most two blocks.
    for (int i = 0; i < n; ++i)
      res.v[idx[i]] = op == Morph::Dilate ? std::max(hs[i], g[i + 2 * a]) : std::min(hs[i], g[i + 2 * a]);
  };
  // A line starts at each pixel whose predecessor p − d is outside.
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (!inside(x - dx, y - dy)) run(x, y);
  *out = std::move(res);
}

void morph_disk(const Plane& in, int r, Morph op, Plane* out) {
  if (r <= 0) {
    *out = in;
    return;
  }
  if (r == 1) {
    morph_cross(in, op, out);
    return;
  }
  // Padded by r with the neutral value, so that the sequential passes equal
  // the one pass of the whole element restricted to the plane (a partial sum
  // may leave the plane where the full offset does not).
  const int w = in.width, h = in.height, pw = w + 2 * r, ph = h + 2 * r;
  Plane p(pw, ph, op == Morph::Dilate ? 0 : 255);
  for (int y = 0; y < h; ++y)
    std::copy_n(in.v.begin() + std::size_t(y) * w, w, p.v.begin() + std::size_t(y + r) * pw + r);
  if (r == 2) {
    morph_line(p, 1, 0, 1, op, &p);
    morph_line(p, 0, 1, 1, op, &p);
    morph_cross(p, op, &p);
  } else {
    int a, b;
    octagon(r, &a, &b);
    morph_line(p, 1, 0, a, op, &p);
    morph_line(p, 0, 1, a, op, &p);
    morph_line(p, 1, 1, b, op, &p);
    morph_line(p, -1, 1, b, op, &p);
  }
  *out = Plane(w, h);
  for (int y = 0; y < h; ++y)
    std::copy_n(p.v.begin() + std::size_t(y + r) * pw + r, w, out->v.begin() + std::size_t(y) * w);
}

struct FlowEstimator::Impl {
  OpticalFlowMethod method;
  cv::Ptr<cv::DISOpticalFlow> dis;
};

FlowEstimator::FlowEstimator(OpticalFlowMethod method) : impl_(new Impl{method, {}}) {
  if (method == OpticalFlowMethod::Dis) impl_->dis = cv::DISOpticalFlow::create(cv::DISOpticalFlow::PRESET_MEDIUM);
}

FlowEstimator::~FlowEstimator() { delete impl_; }

Flow FlowEstimator::operator()(const Plane& from, const Plane& to) {
  const int w = from.width, h = from.height;
  cv::Mat a(h, w, CV_8UC1, const_cast<std::uint8_t*>(from.v.data()));
  cv::Mat b(h, w, CV_8UC1, const_cast<std::uint8_t*>(to.v.data()));
  Flow f;
  f.width = w;
  f.height = h;
  f.uv.assign(std::size_t(w) * h * 2, 0.f);
  cv::Mat m(h, w, CV_32FC2, f.uv.data());
  if (impl_->method == OpticalFlowMethod::Dis) {
    cv::Mat r;
    impl_->dis->calc(a, b, r);
    r.copyTo(m);
  } else {
    // pyramid 0.5, 3 levels, window 15, 3 iterations, poly_n 5, σ 1.2
    // (OpenCV's sample values).
    cv::Mat r;
    cv::calcOpticalFlowFarneback(a, b, r, 0.5, 3, 15, 3, 5, 1.2, 0);
    r.copyTo(m);
  }
  for (float& v : f.uv)
    if (!std::isfinite(v)) v = 0;
  return f;
}

Plane grey(const Rgb8& f) {
  const int w = f[0].width, h = f[0].height;
  Plane g(w, h);
  // OpenCV's RGB→GRAY: 0.299 R + 0.587 G + 0.114 B, rounded.
  for (std::size_t k = 0; k < g.v.size(); ++k)
    g.v[k] = std::uint8_t(std::lround(0.299 * f[0].v[k] + 0.587 * f[1].v[k] + 0.114 * f[2].v[k]));
  return g;
}

std::vector<float> box_means(const Rgb8& f) {
  const int w = f[0].width, h = f[0].height;
  std::vector<float> m(std::size_t(w) * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) {
        int s = 0;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx)
            s += f[c].at(std::clamp(x + dx, 0, w - 1), std::clamp(y + dy, 0, h - 1));
        m[3 * (std::size_t(y) * w + x) + c] = s / (9.f * 255.f);
      }
  return m;
}

namespace {

inline bool outside(float x, float y, int w, int h) {
  return !(x >= -0.5f && y >= -0.5f && x <= w - 0.5f && y <= h - 0.5f);
}

// Bilinear weights at (x, y), clamped into the pixel grid.
struct Bilinear {
  std::size_t i00, i01, i10, i11;
  float fx, fy;
  Bilinear(float x, float y, int w, int h) {
    x = std::clamp(x, 0.f, float(w - 1));
    y = std::clamp(y, 0.f, float(h - 1));
    const int x0 = std::min(int(x), w - 2 < 0 ? 0 : w - 2), y0 = std::min(int(y), h - 2 < 0 ? 0 : h - 2);
    const int x1 = std::min(x0 + 1, w - 1), y1 = std::min(y0 + 1, h - 1);
    fx = x - x0;
    fy = y - y0;
    i00 = std::size_t(y0) * w + x0, i01 = std::size_t(y0) * w + x1;
    i10 = std::size_t(y1) * w + x0, i11 = std::size_t(y1) * w + x1;
  }
  template <class T>
  float at(const T* p, int stride = 1, int c = 0) const {
    const float a = float(p[i00 * stride + c]) + fx * (float(p[i01 * stride + c]) - float(p[i00 * stride + c]));
    const float b = float(p[i10 * stride + c]) + fx * (float(p[i11 * stride + c]) - float(p[i10 * stride + c]));
    return a + fy * (b - a);
  }
};

}  // namespace

std::vector<std::uint8_t> trust_map(const std::vector<float>& means_from, const std::vector<float>& means_to,
                                    const Flow& flow, double threshold) {
  const int w = flow.width, h = flow.height;
  std::vector<std::uint8_t> t(std::size_t(w) * h, 0);
  const double t2 = threshold * threshold;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t k = std::size_t(y) * w + x;
      const float px = x + flow.uv[2 * k], py = y + flow.uv[2 * k + 1];
      if (outside(px, py, w, h)) continue;
      const Bilinear b(px, py, w, h);
      double d2 = 0;
      for (int c = 0; c < 3; ++c) {
        const double d = means_from[3 * k + c] - b.at(means_to.data(), 3, c);
        d2 += d * d;
      }
      t[k] = d2 <= t2;
    }
  return t;
}

int element_radius(int j, int h, int R, bool taper) {
  if (!taper) return R;
  return int(std::lround(double(R) * (h + 1 - std::abs(j)) / (h + 1)));
}

void prepare_slot(const Rgb8& frame, const ElementParams& e, Morph op, Slot* slot) {
  std::vector<int> radii;
  for (int j = 0; j <= e.h; ++j) radii.push_back(element_radius(j, e.h, e.R, e.taper));
  std::sort(radii.begin(), radii.end());
  radii.erase(std::unique(radii.begin(), radii.end()), radii.end());
  slot->by_radius.assign(std::size_t(e.R) + 1, Rgb8{});
  // One task per (radius, channel).
  const std::size_t tasks = radii.size() * 3;
  parallel_for(tasks, 1, [&](std::size_t b, std::size_t end) {
    for (std::size_t k = b; k < end; ++k) {
      const int r = radii[k / 3], c = int(k % 3);
      morph_disk(frame[c], r, op, &slot->by_radius[r][c]);
    }
  });
}

void morph3d(const std::vector<const Slot*>& slots, const std::vector<Motion>& motions, const ElementParams& e,
             Morph op, int w, int h, Rgb8* out, int threads) {
  const int H = e.h;
  for (auto& c : *out) c = Plane(w, h);
  std::vector<int> radius(2 * H + 1);
  for (int j = -H; j <= H; ++j) radius[j + H] = element_radius(j, H, e.R, e.taper);
  const bool dil = op == Morph::Dilate;
  parallel_for(std::size_t(h), 8, [&](std::size_t y0, std::size_t y1) {
    for (int y = int(y0); y < int(y1); ++y)
      for (int x = 0; x < w; ++x) {
        const std::size_t k = std::size_t(y) * w + x;
        float acc[3];
        {
          const Rgb8& m = slots[H]->by_radius[radius[H]];
          for (int c = 0; c < 3; ++c) acc[c] = m[c].v[k];
        }
        auto take = [&](const Rgb8& m, float px, float py) {
          const Bilinear b(px, py, w, h);
          for (int c = 0; c < 3; ++c) {
            const float v = b.at(m[c].v.data());
            acc[c] = dil ? std::max(acc[c], v) : std::min(acc[c], v);
          }
        };
        for (int dir = -1; dir <= 1; dir += 2) {
          float px = float(x), py = float(y);
          for (int j = dir; std::abs(j) <= H; j += dir) {
            const Slot* s = slots[j + H];
            if (!s) break;
            if (e.follow_flow) {
              // The step from frame t+j−dir to t+j.
              const Motion& mo = motions[j - dir + H];
              const Flow* f = dir > 0 ? mo.fwd : mo.bwd;
              const std::vector<std::uint8_t>* tr = dir > 0 ? mo.trust_fwd : mo.trust_bwd;
              if (!f) break;
              const int ix = std::clamp(int(std::lround(px)), 0, w - 1),
                        iy = std::clamp(int(std::lround(py)), 0, h - 1);
              if (tr && !(*tr)[std::size_t(iy) * w + ix]) break;
              const Bilinear b(px, py, w, h);
              px += b.at(f->uv.data(), 2, 0);
              py += b.at(f->uv.data(), 2, 1);
              if (outside(px, py, w, h)) break;
              take(s->by_radius[radius[j + H]], px, py);
            } else {
              const Rgb8& m = s->by_radius[radius[j + H]];
              for (int c = 0; c < 3; ++c) {
                const float v = m[c].v[k];
                acc[c] = dil ? std::max(acc[c], v) : std::min(acc[c], v);
              }
            }
          }
        }
        for (int c = 0; c < 3; ++c) (*out)[c].v[k] = std::uint8_t(std::lround(std::clamp(acc[c], 0.f, 255.f)));
      }
  }, threads);
}

}  // namespace dcurves::video
