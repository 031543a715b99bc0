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

// The 4-neighbour cross, row by row (vectorized); out may be &in.
template <bool Dilate>
void morph_cross_t(const Plane& in, Plane* out) {
  const int w = in.width, h = in.height;
  Plane res = in;
  auto pick = [](std::uint8_t a, std::uint8_t b) { return Dilate ? (a > b ? a : b) : (a < b ? a : b); };
  for (int y = 0; y < h; ++y) {
    std::uint8_t* o = res.v.data() + std::size_t(y) * w;
    const std::uint8_t* r = in.v.data() + std::size_t(y) * w;
    for (int x = 1; x < w; ++x) o[x] = pick(o[x], r[x - 1]);
    for (int x = 0; x + 1 < w; ++x) o[x] = pick(o[x], r[x + 1]);
    if (y > 0)
      for (int x = 0; x < w; ++x) o[x] = pick(o[x], r[x - w]);
    if (y + 1 < h)
      for (int x = 0; x < w; ++x) o[x] = pick(o[x], r[x + w]);
  }
  *out = std::move(res);
}

void morph_cross(const Plane& in, Morph op, Plane* out) {
  if (op == Morph::Dilate)
    morph_cross_t<true>(in, out);
  else
    morph_cross_t<false>(in, out);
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

namespace {

template <bool Dilate>
inline std::uint8_t pick(std::uint8_t x, std::uint8_t y) {
  return Dilate ? (x > y ? x : y) : (x < y ? x : y);
}

// Row-wise van Herk / Gil-Werman: f holds m rows of n values; out row i =
// op of rows i … i+2a (the caller pads a neutral rows on each side), every
// column at once (the inner loops run along rows and vectorize).
template <bool Dilate>
void vhgw_rows(const std::uint8_t* f, int m, int n, int a, std::uint8_t* out, std::vector<std::uint8_t>& gbuf,
               std::vector<std::uint8_t>& hbuf) {
  const int L = 2 * a + 1;
  gbuf.resize(std::size_t(m) * n);
  hbuf.resize(std::size_t(m) * n);
  std::uint8_t* g = gbuf.data();
  std::uint8_t* h = hbuf.data();
  for (int b0 = 0; b0 < m; b0 += L) {
    const int b1 = std::min(m, b0 + L);
    std::copy_n(f + std::size_t(b0) * n, n, g + std::size_t(b0) * n);
    for (int i = b0 + 1; i < b1; ++i) {
      const std::uint8_t *gp = g + std::size_t(i - 1) * n, *fp = f + std::size_t(i) * n;
      std::uint8_t* gi = g + std::size_t(i) * n;
      for (int k = 0; k < n; ++k) gi[k] = pick<Dilate>(gp[k], fp[k]);
    }
    std::copy_n(f + std::size_t(b1 - 1) * n, n, h + std::size_t(b1 - 1) * n);
    for (int i = b1 - 2; i >= b0; --i) {
      const std::uint8_t *hn = h + std::size_t(i + 1) * n, *fp = f + std::size_t(i) * n;
      std::uint8_t* hi = h + std::size_t(i) * n;
      for (int k = 0; k < n; ++k) hi[k] = pick<Dilate>(hn[k], fp[k]);
    }
  }
  // The window [i, i+2a] spans at most two blocks: the suffix of i's block
  // and the prefix of the next.
  for (int i = 0; i + 2 * a < m; ++i) {
    const std::uint8_t *hi = h + std::size_t(i) * n, *gi = g + std::size_t(i + 2 * a) * n;
    std::uint8_t* o = out + std::size_t(i) * n;
    for (int k = 0; k < n; ++k) o[k] = pick<Dilate>(hi[k], gi[k]);
  }
}

// Short lines (a ≤ kDirectMax): out row y = op over i of row y+i shifted
// by i·dx, clipped to the plane: 2a vectorized row operations a pixel,
// cheaper than van Herk / Gil-Werman's three passes and copies.
constexpr int kDirectMax = 4;

template <bool Dilate>
void morph_line_direct(const Plane& in, int dx, int dy, int a, Plane* out) {
  const int w = in.width, h = in.height;
  Plane res = in;
  for (int y = 0; y < h; ++y) {
    std::uint8_t* o = res.v.data() + std::size_t(y) * w;
    for (int i = -a; i <= a; ++i) {
      if (i == 0) continue;
      const int yy = y + i * dy, sh = i * dx;
      if (yy < 0 || yy >= h) continue;
      const std::uint8_t* r = in.v.data() + std::size_t(yy) * w;
      const int x0 = std::max(0, -sh), x1 = std::min(w, w - sh);
      for (int x = x0; x < x1; ++x) o[x] = pick<Dilate>(o[x], r[x + sh]);
    }
  }
  *out = std::move(res);
}

template <bool Dilate>
void morph_line_t(const Plane& in, int dx, int dy, int a, Plane* out) {
  const int w = in.width, h = in.height;
  const std::uint8_t neutral = Dilate ? 0 : 255;
  std::vector<std::uint8_t> g, hb;
  if (a <= kDirectMax) {
    morph_line_direct<Dilate>(in, dx, dy, a, out);
    return;
  }
  if (dy == 0) {
    // Horizontal: each row is one line, the 1D recurrence along it.
    Plane res(w, h);
    const int m = w + 2 * a, L = 2 * a + 1;
    std::vector<std::uint8_t> f(m), gg(m), hh(m);
    for (int y = 0; y < h; ++y) {
      std::fill(f.begin(), f.begin() + a, neutral);
      std::copy_n(in.v.begin() + std::size_t(y) * w, w, f.begin() + a);
      std::fill(f.begin() + a + w, f.end(), neutral);
      for (int b0 = 0; b0 < m; b0 += L) {
        const int b1 = std::min(m, b0 + L);
        gg[b0] = f[b0];
        for (int i = b0 + 1; i < b1; ++i) gg[i] = pick<Dilate>(gg[i - 1], f[i]);
        hh[b1 - 1] = f[b1 - 1];
        for (int i = b1 - 2; i >= b0; --i) hh[i] = pick<Dilate>(hh[i + 1], f[i]);
      }
      std::uint8_t* o = res.v.data() + std::size_t(y) * w;
      for (int i = 0; i < w; ++i) o[i] = pick<Dilate>(hh[i], gg[i + 2 * a]);
    }
    *out = std::move(res);
    return;
  }
  // dy = 1: shear so that the lines become columns. u = x − y·dx is
  // constant along a line; F[y + a][u + off] = in(x, y), off making the
  // column index non-negative; a rows of neutral values above and below.
  const int n = w + (dx != 0 ? h - 1 : 0);
  const int off = dx > 0 ? h - 1 : 0;
  const int m = h + 2 * a;
  std::vector<std::uint8_t> F(std::size_t(m) * n, neutral), O(std::size_t(h) * n);
  for (int y = 0; y < h; ++y)
    std::copy_n(in.v.begin() + std::size_t(y) * w, w, F.begin() + std::size_t(y + a) * n + (off - y * dx));
  vhgw_rows<Dilate>(F.data(), m, n, a, O.data(), g, hb);
  Plane res(w, h);
  for (int y = 0; y < h; ++y)
    std::copy_n(O.begin() + std::size_t(y) * n + (off - y * dx), w, res.v.begin() + std::size_t(y) * w);
  *out = std::move(res);
}

}  // namespace

void morph_line(const Plane& in, int dx, int dy, int a, Morph op, Plane* out) {
  if (a <= 0 || in.width == 0 || in.height == 0) {
    *out = in;
    return;
  }
  if (op == Morph::Dilate)
    morph_line_t<true>(in, dx, dy, a, out);
  else
    morph_line_t<false>(in, dx, dy, a, out);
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
  for (std::size_t k = 0; k < std::size_t(w) * h; ++k)
    for (int c = 0; c < 3; ++c) m[3 * k + c] = f[c].v[k] * (1.f / 255.f);
  cv::Mat a(h, w, CV_32FC3, m.data());
  cv::blur(a, a, cv::Size(3, 3), cv::Point(-1, -1), cv::BORDER_REPLICATE);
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

int element_radius(int j, int h, int R, Taper taper) {
  const double u = double(std::abs(j)) / (h + 1);
  switch (taper) {
    case Taper::Round: return int(std::lround(R * std::sqrt(1 - u * u)));
    case Taper::Linear: return int(std::lround(R * (1 - u)));
    case Taper::None: break;
  }
  return R;
}

void prepare_slot(const Rgb8& frame, const ElementParams& e, Morph op, Slot* slot, int threads) {
  std::vector<int> radii;
  for (int j = 0; j <= e.h; ++j) radii.push_back(element_radius(j, e.h, e.R, e.taper));
  std::sort(radii.begin(), radii.end());
  radii.erase(std::unique(radii.begin(), radii.end()), radii.end());
  const std::size_t n = frame[0].v.size();
  std::vector<Rgb8> planes(radii.size());
  // One task per (radius, channel).
  parallel_for(radii.size() * 3, 1, [&](std::size_t b, std::size_t end) {
    for (std::size_t k = b; k < end; ++k) morph_disk(frame[k % 3], radii[k / 3], op, &planes[k / 3][k % 3]);
  }, threads);
  slot->packed.assign(std::size_t(e.R) + 1, {});
  for (std::size_t i = 0; i < radii.size(); ++i) {
    std::vector<std::uint32_t>& p = slot->packed[radii[i]];
    p.resize(n);
    const Rgb8& q = planes[i];
    for (std::size_t k = 0; k < n; ++k) p[k] = q[0].v[k] | std::uint32_t(q[1].v[k]) << 8 | std::uint32_t(q[2].v[k]) << 16;
  }
}

namespace {

// Bilinear lookup set-up at (x, y) inside [−0.5, w−0.5] × [−0.5, h−0.5]:
// the top-left sample index and the weights, clamped into the grid.
struct Tap {
  std::size_t i;
  float fx, fy;
};

// dx, dy: the offsets to the right and lower samples (0 on a 1-pixel side).
inline Tap tap(float x, float y, int w, int h) {
  x = x < 0 ? 0 : (x > float(w - 1) ? float(w - 1) : x);
  y = y < 0 ? 0 : (y > float(h - 1) ? float(h - 1) : y);
  int x0 = int(x), y0 = int(y);
  x0 = x0 > w - 2 ? std::max(0, w - 2) : x0;
  y0 = y0 > h - 2 ? std::max(0, h - 2) : y0;
  return {std::size_t(y0) * w + x0, x - x0, y - y0};
}

inline float lerp2(float a, float b, float c, float d, float fx, float fy) {
  const float u = a + fx * (b - a), v = c + fx * (d - c);
  return u + fy * (v - u);
}

template <bool Dilate>
void morph3d_t(const std::vector<const Slot*>& slots, const std::vector<Motion>& motions, const ElementParams& e,
               int w, int h, Rgb8* out, int threads) {
  const int H = e.h;
  std::vector<int> radius(2 * H + 1);
  for (int j = -H; j <= H; ++j) radius[j + H] = element_radius(j, H, e.R, e.taper);
  auto op = [](float a, float b) { return Dilate ? (a > b ? a : b) : (a < b ? a : b); };
  const std::size_t DX = w > 1 ? 1 : 0, DY = h > 1 ? std::size_t(w) : 0;
  parallel_for(std::size_t(h), 4, [&](std::size_t y0, std::size_t y1) {
    std::vector<float> acc(std::size_t(w) * 3), px(w), py(w);
    std::vector<Tap> taps(w);
    std::vector<std::uint8_t> alive(w);
    for (int y = int(y0); y < int(y1); ++y) {
      const std::size_t row = std::size_t(y) * w;
      {
        const std::uint32_t* m = slots[H]->packed[radius[H]].data() + row;
        for (int x = 0; x < w; ++x)
          for (int c = 0; c < 3; ++c) acc[3 * x + c] = float((m[x] >> (8 * c)) & 255u);
      }
      for (int dir = -1; dir <= 1; dir += 2) {
        for (int x = 0; x < w; ++x) px[x] = float(x), py[x] = float(y), alive[x] = 1, taps[x] = tap(x, y, w, h);
        for (int j = dir; std::abs(j) <= H; j += dir) {
          const Slot* s = slots[j + H];
          if (!s) break;
          const std::uint32_t* img = s->packed[radius[j + H]].data();
          if (!e.follow_flow) {
            for (int x = 0; x < w; ++x)
              for (int c = 0; c < 3; ++c)
                acc[3 * x + c] = op(acc[3 * x + c], float((img[row + x] >> (8 * c)) & 255u));
            continue;
          }
          // The step from frame t+j−dir to t+j: the flow is sampled where
          // the last step's image tap was.
          const Motion& mo = motions[j - dir + H];
          const Flow* f = dir > 0 ? mo.fwd : mo.bwd;
          const std::uint8_t* tr = dir > 0 ? (mo.trust_fwd ? mo.trust_fwd->data() : nullptr)
                                           : (mo.trust_bwd ? mo.trust_bwd->data() : nullptr);
          if (!f) break;
          const float* uv = f->uv.data();
          bool any = false;
          for (int x = 0; x < w; ++x) {
            if (!alive[x]) continue;
            float X = px[x], Y = py[x];
            if (tr) {
              const int ix = std::clamp(int(X + 0.5f), 0, w - 1), iy = std::clamp(int(Y + 0.5f), 0, h - 1);
              if (!tr[std::size_t(iy) * w + ix]) {
                alive[x] = 0;
                continue;
              }
            }
            const Tap t = taps[x];
            const std::size_t i00 = t.i, i01 = t.i + DX, i10 = t.i + DY, i11 = t.i + DY + DX;
            X += lerp2(uv[2 * i00], uv[2 * i01], uv[2 * i10], uv[2 * i11], t.fx, t.fy);
            Y += lerp2(uv[2 * i00 + 1], uv[2 * i01 + 1], uv[2 * i10 + 1], uv[2 * i11 + 1], t.fx, t.fy);
            if (!(X >= -0.5f && Y >= -0.5f && X <= w - 0.5f && Y <= h - 0.5f)) {
              alive[x] = 0;
              continue;
            }
            px[x] = X, py[x] = Y;
            const Tap q = tap(X, Y, w, h);
            taps[x] = q;
            const std::uint32_t a = img[q.i], b = img[q.i + DX], c = img[q.i + DY], d = img[q.i + DY + DX];
            for (int ch = 0; ch < 3; ++ch) {
              const int sh = 8 * ch;
              const float v = lerp2(float((a >> sh) & 255u), float((b >> sh) & 255u), float((c >> sh) & 255u),
                                    float((d >> sh) & 255u), q.fx, q.fy);
              acc[3 * x + ch] = op(acc[3 * x + ch], v);
            }
            any = true;
          }
          if (!any) break;
        }
      }
      for (int x = 0; x < w; ++x)
        for (int c = 0; c < 3; ++c) {
          const float v = acc[3 * x + c];
          (*out)[c].v[row + x] = std::uint8_t(v <= 0 ? 0 : (v >= 255 ? 255 : int(v + 0.5f)));
        }
    }
  }, threads);
}

}  // namespace

void morph3d(const std::vector<const Slot*>& slots, const std::vector<Motion>& motions, const ElementParams& e,
             Morph op, int w, int h, Rgb8* out, int threads) {
  for (auto& c : *out) c = Plane(w, h);
  if (op == Morph::Dilate)
    morph3d_t<true>(slots, motions, e, w, h, out, threads);
  else
    morph3d_t<false>(slots, motions, e, w, h, out, threads);
}

}  // namespace dcurves::video
