// SPDX-License-Identifier: GPL-3.0-or-later
// The streaming video watercolor (include/dcurves/convert/watercolor.h):
// bidirectional texture advection (thesis Part III ch. 6 §2) and pigment
// compositing (ch. 4 §1).
#include <dcurves/convert/watercolor.h>

#include "video_morph.h"
#include "watercolor_parts.h"

#include <dcurves/core/parallel.h>

#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <string>

namespace dcurves {

using namespace watercolor;

namespace watercolor {

Field identity_field(int width, int height) {
  Field f{width, height, std::vector<float>(2 * std::size_t(width) * height)};
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      float* p = f.uv.data() + 2 * (std::size_t(y) * width + x);
      p[0] = float(x);
      p[1] = float(y);
    }
  return f;
}

// Central-difference Jacobian of field f at pixel (x, y): a = ∂u/∂x,
// b = ∂u/∂y, c = ∂v/∂x, d = ∂v/∂y (one-sided at the borders).
static inline void jacobian(const Field& f, int x, int y, float* a, float* b, float* c, float* d) {
  const int W = f.width, H = f.height;
  const int x0 = x > 0 ? x - 1 : x, x1 = x < W - 1 ? x + 1 : x;
  const int y0 = y > 0 ? y - 1 : y, y1 = y < H - 1 ? y + 1 : y;
  const float* u = f.uv.data();
  const float ix = x1 > x0 ? 1.f / float(x1 - x0) : 0.f, iy = y1 > y0 ? 1.f / float(y1 - y0) : 0.f;
  const float* px0 = u + 2 * (std::size_t(y) * W + x0);
  const float* px1 = u + 2 * (std::size_t(y) * W + x1);
  const float* py0 = u + 2 * (std::size_t(y0) * W + x);
  const float* py1 = u + 2 * (std::size_t(y1) * W + x);
  *a = (px1[0] - px0[0]) * ix;
  *c = (px1[1] - px0[1]) * ix;
  *b = (py1[0] - py0[0]) * iy;
  *d = (py1[1] - py0[1]) * iy;
  if (x1 == x0) *a = 1, *c = 0;  // a 1-pixel-wide frame: no x derivative
  if (y1 == y0) *b = 0, *d = 1;
}

void advect(const Field& prev, const MotionField& v, Field* out, int threads) {
  const int W = prev.width, H = prev.height;
  out->width = W;
  out->height = H;
  out->uv.resize(prev.uv.size());
  const float* src = prev.uv.data();
  const float xmax = float(W - 1), ymax = float(H - 1);
  parallel_for(std::size_t(H), 8, [&](std::size_t yb, std::size_t ye) {
    for (int y = int(yb); y < int(ye); ++y) {
      const float* m = v.uv.data() + 2 * std::size_t(y) * W;
      float* o = out->uv.data() + 2 * std::size_t(y) * W;
      for (int x = 0; x < W; ++x) {
        float dx = m[2 * x], dy = m[2 * x + 1];
        if (!std::isfinite(dx) || !std::isfinite(dy)) dx = dy = 0;
        const float px = float(x) + dx, py = float(y) + dy;
        const float qx = px < 0 ? 0 : px > xmax ? xmax : px, qy = py < 0 ? 0 : py > ymax ? ymax : py;
        int i0 = int(qx), j0 = int(qy);
        if (i0 > W - 2) i0 = W > 1 ? W - 2 : 0;
        if (j0 > H - 2) j0 = H > 1 ? H - 2 : 0;
        const int i1 = W > 1 ? i0 + 1 : i0, j1 = H > 1 ? j0 + 1 : j0;
        const float ax = qx - float(i0), ay = qy - float(j0);
        const float* a = src + 2 * (std::size_t(j0) * W + i0);
        const float* b = src + 2 * (std::size_t(j0) * W + i1);
        const float* c = src + 2 * (std::size_t(j1) * W + i0);
        const float* d = src + 2 * (std::size_t(j1) * W + i1);
        for (int k = 0; k < 2; ++k) {
          const float top = a[k] + ax * (b[k] - a[k]), bot = c[k] + ax * (d[k] - c[k]);
          o[2 * x + k] = top + ay * (bot - top);
        }
        if (px != qx || py != qy) {  // the footnote's rule: extrapolate linearly
          float ja, jb, jc, jd;
          jacobian(prev, int(std::lround(qx)), int(std::lround(qy)), &ja, &jb, &jc, &jd);
          const float ex = px - qx, ey = py - qy;
          o[2 * x] += ja * ex + jb * ey;
          o[2 * x + 1] += jc * ex + jd * ey;
        }
      }
    }
  }, threads);
}

void distortion(const Field& u, std::vector<float>* xi, int threads) {
  const int W = u.width, H = u.height;
  xi->resize(std::size_t(W) * H);
  parallel_for(std::size_t(H), 8, [&](std::size_t yb, std::size_t ye) {
    for (int y = int(yb); y < int(ye); ++y)
      for (int x = 0; x < W; ++x) {
        float a, b, c, d;
        jacobian(u, x, y, &a, &b, &c, &d);
        (*xi)[std::size_t(y) * W + x] = distortion_of(a, b, c, d);
      }
  }, threads);
}

}  // namespace watercolor

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

constexpr int kMaxSide = 16384;

// One pair of layers (§2.2): its texture, period and shift, the forward
// layer's current field (and, for the Max & Becker baseline, the second
// forward layer's), and the reverse fields of the frames whose period is
// complete.
struct Pair {
  GreyTexture tex, rho;
  std::vector<float> inv_std;  // bilinear_inv_std(rho)
  bool pow2 = false;           // rho's sides are powers of two (wrap by mask)
  long tau = 15, phi = 0;
  Field fwd, fwd2;
  std::map<long, Field> rev;
  long ready = -1;       // reverse fields exist for frames <= ready
  long last_regen = -1;  // the last regeneration frame pushed
};

}  // namespace

struct WatercolorVideo::Impl {
  WatercolorOptions opt;
  int width = 0, height = 0;
  std::vector<Pair> pairs;
  GreyTexture paper;
  std::unique_ptr<video::FlowEstimator> flow, flow_back;
  video::Plane prev_grey;
  std::map<long, Image> frames;
  std::map<long, MotionField> bwd, fwd;  // b_t: t → t−1, f_t: t → t+1
  long n_in = 0, next_out = 0;
  bool finished = false;
  bool exact_motion = false, flow_motion = false;
  WatercolorStats stats;
  // The identity field, and per-frame scratch.
  Field identity, scratch;
  // Buffers of erased reverse fields and motions, reused: every buffer taken
  // is given back, so each pool is at most the number held at the peak.
  std::vector<Field> pool;
  std::vector<std::vector<float>> motion_pool;  // buffers of erased motion fields
  void store_motion(std::map<long, MotionField>& to, long t, const MotionField& m) {
    MotionField& d = to[t];
    if (d.uv.empty() && !motion_pool.empty()) {
      d.uv = std::move(motion_pool.back());
      motion_pool.pop_back();
    }
    d.width = m.width, d.height = m.height;
    d.uv.assign(m.uv.begin(), m.uv.end());
  }
  void drop_motion(std::map<long, MotionField>& from, long t) {
    auto it = from.find(t);
    if (it == from.end()) return;
    motion_pool.push_back(std::move(it->second.uv));
    from.erase(it);
  }
  Field take_buffer() {
    if (pool.empty()) return Field{};
    Field f = std::move(pool.back());
    pool.pop_back();
    return f;
  }
  std::vector<float> paper_term;  // paper·Q(x/scale): the paper does not move

  bool needs_flow() const { return opt.advection == Advection::Bidirectional || opt.advection == Advection::MaxBecker; }
  bool bidirectional() const { return opt.advection == Advection::Bidirectional; }
  bool is_regen(const Pair& p, long t) const { return phase_of(t, p.phi, p.tau) == 0; }

  // The reverse fields of the period that ends at frame e (a regeneration
  // frame, or the last frame at finish()): u_r(e) = x, then backwards
  // u_r(t) = u_r(t+1)(x + f_t(x)) down to the period's first frame.
  void reverse_period(Pair& p, long e) {
    const long start = std::max(0L, e - p.tau);
    const Field* u = &identity;
    if (!is_regen(p, e)) u = &(p.rev[e] = identity);
    for (long t = e - 1; t >= start && t > p.ready; --t) {
      Field& dst = p.rev[t] = take_buffer();
      advect(*u, fwd.at(t), &dst, opt.threads);
      u = &dst;
    }
    p.ready = e;
  }

  bool ready(long t) const {
    if (t >= n_in) return false;
    if (!bidirectional()) return true;
    for (const Pair& p : pairs)
      if (t > p.ready) return false;
    return true;
  }

  void compose(long t, WatercolorFrame* outf);

  void advance(std::vector<WatercolorFrame>* out) {
    while (ready(next_out)) {
      const auto t0 = std::chrono::steady_clock::now();
      const long t = next_out;
      WatercolorFrame f;
      compose(t, &f);
      frames.erase(t);
      drop_motion(bwd, t);
      drop_motion(fwd, t);
      for (Pair& p : pairs) {
        auto it = p.rev.find(t);
        if (it != p.rev.end()) {
          pool.push_back(std::move(it->second));
          p.rev.erase(it);
        }
      }
      ++next_out;
      ++stats.frames_out;
      stats.advection_seconds += seconds_since(t0);
      out->push_back(std::move(f));
      if (opt.progress) opt.progress(stats.frames_out);
    }
  }

  Status take(const Image& frame) {
    if (finished) return make_error(ErrorCode::Argument, "push() after finish()");
    if (frame.width != width || frame.height != height || frame.rgb.size() != std::size_t(width) * height * 3)
      return make_error(ErrorCode::Argument, "frame " + std::to_string(n_in) + " is " + std::to_string(frame.width) +
                                                 "x" + std::to_string(frame.height) + ", the video " +
                                                 std::to_string(width) + "x" + std::to_string(height));
    return Ok{};
  }

  // After frame n_in's image and motion are stored.
  void pushed(std::vector<WatercolorFrame>* out) {
    const long e = n_in++;
    ++stats.frames_in;
    if (bidirectional()) {
      const auto t0 = std::chrono::steady_clock::now();
      for (Pair& p : pairs)
        if (e > 0 && is_regen(p, e)) reverse_period(p, e);
      stats.advection_seconds += seconds_since(t0);
    }
    advance(out);
  }
};

void WatercolorVideo::Impl::compose(long t, WatercolorFrame* outf) {
  const int W = width, H = height;
  const std::size_t N = std::size_t(W) * H;
  const int n = int(pairs.size());
  const Advection mode = opt.advection;
  // The forward layers at frame t.
  for (Pair& p : pairs) {
    auto step = [&](Field& f, long phi) {
      if (t == 0 || phase_of(t, phi, p.tau) == 0 || f.uv.empty()) {
        f.width = W, f.height = H;
        f.uv = identity.uv;
      } else {
        advect(f, bwd.at(t), &scratch, opt.threads);
        std::swap(f, scratch);
      }
    };
    if (mode == Advection::Bidirectional || mode == Advection::MaxBecker) step(p.fwd, p.phi);
    if (mode == Advection::MaxBecker) step(p.fwd2, p.phi + p.tau / 2);
  }
  // Layers: (field, distortion, weight numerator or phase) per pair.
  struct Layer {
    const Field* u = nullptr;
    bool distorts = false;  // an advected layer (its ξ is computed)
    float dx = 0, dy = 0;   // a constant offset (EveryFrame)
  };
  std::vector<std::array<Layer, 2>> layers(n);
  std::vector<int> count(n, 1);
  std::vector<float> sphase(n), wa(n), wb(n);
  for (int k = 0; k < n; ++k) {
    Pair& p = pairs[k];
    sphase[k] = float(phase_of(t, p.phi, p.tau)) / float(p.tau);
    if (mode == Advection::Bidirectional) {
      layers[k][0] = {&p.fwd, true};
      if (phase_of(t, p.phi, p.tau) != 0) {
        layers[k][1] = {&p.rev.at(t), true};
        count[k] = 2;
      }
    } else if (mode == Advection::MaxBecker) {
      const float sa = sphase[k];
      const float sb = float(phase_of(t, p.phi + p.tau / 2, p.tau)) / float(p.tau);
      const float a = std::sin(float(M_PI) * sa), b = std::sin(float(M_PI) * sb);
      wa[k] = a * a / (a * a + b * b);
      wb[k] = 1 - wa[k];
      layers[k][0] = {&p.fwd, true};
      layers[k][1] = {&p.fwd2, true};
      count[k] = 2;
    } else {
      layers[k][0].u = &identity;
      if (mode == Advection::EveryFrame) {
        const std::uint64_t h = mix64(opt.seed * 1315423911ull + std::uint64_t(t) * 4 + std::uint64_t(k));
        layers[k][0].dx = float(double(h & 0xFFFFFFFFu) / 4294967296.0 * p.tex.width * opt.scale);
        layers[k][0].dy = float(double(h >> 32) / 4294967296.0 * p.tex.height * opt.scale);
      }
    }
  }
  outf->image = std::move(frames.at(t));
  if (opt.keep_layers) {
    outf->pigment.resize(N);
    outf->distortion.resize(N);
  }
  const float inv_scale = float(1 / opt.scale), inv_n = 1.f / float(n);
  const float pig = float(opt.pigment);
  const bool normalize = opt.normalize_contrast, keep = opt.keep_layers;
  std::vector<float> hf(n);
  for (int k = 0; k < n; ++k) hf[k] = h_forward(sphase[k]);
  // ξ of field u at (x, y); central differences, fast inside.
  auto xi_at = [W, H](const Field& u, int x, int y) {
    if (x > 0 && y > 0 && x < W - 1 && y < H - 1) {
      const float* c = u.uv.data() + 2 * (std::size_t(y) * W + x);
      const std::size_t r = 2 * std::size_t(W);
      return distortion_of(0.5f * (c[2] - c[-2]), 0.5f * (c[r] - c[-std::ptrdiff_t(r)]), 0.5f * (c[3] - c[-1]),
                           0.5f * (c[r + 1] - c[1 - std::ptrdiff_t(r)]));
    }
    float ja, jb, jc, jd;
    jacobian(u, x, y, &ja, &jb, &jc, &jd);
    return distortion_of(ja, jb, jc, jd);
  };
  float* rgb = outf->image.rgb.data();
  parallel_for(std::size_t(H), 8, [&](std::size_t yb, std::size_t ye) {
    for (int y = int(yb); y < int(ye); ++y)
      for (int x = 0; x < W; ++x) {
        const std::size_t i = std::size_t(y) * W + x;
        float sum = 0, var = 0, dist = 0;
        for (int k = 0; k < n; ++k) {
          const Pair& p = pairs[k];
          const Layer& A = layers[k][0];
          const float* ua = A.u->uv.data() + 2 * i;
          const float sa = (ua[0] + A.dx) * inv_scale, ta = (ua[1] + A.dy) * inv_scale;
          const float va = sample_standardized(p.tex, p.inv_std, sa, ta);
          const float xa = A.distorts ? xi_at(*A.u, x, y) : 0.f;
          if (count[k] == 1) {
            sum += inv_n * va;
            var += inv_n * inv_n;
            dist += inv_n * xa;
            continue;
          }
          const Layer& B = layers[k][1];
          const float* ub = B.u->uv.data() + 2 * i;
          const float sb = ub[0] * inv_scale, tb = ub[1] * inv_scale;
          const float vb = sample_standardized(p.tex, p.inv_std, sb, tb);
          const float xb = xi_at(*B.u, x, y);
          const float w = mode == Advection::Bidirectional ? forward_weight_h(xa, xb, hf[k]) : wa[k];
          const float a = inv_n * w, b = inv_n * (1 - w);
          sum += a * va + b * vb;
          dist += a * xa + b * xb;
          if (normalize) {
            int di = int(std::floor(sa - sb + 0.5f)), dj = int(std::floor(ta - tb + 0.5f));
            if (p.pow2) {
              di &= p.rho.width - 1, dj &= p.rho.height - 1;
            } else {
              di %= p.rho.width, dj %= p.rho.height;
              if (di < 0) di += p.rho.width;
              if (dj < 0) dj += p.rho.height;
            }
            var += a * a + b * b + 2 * a * b * p.rho.v[std::size_t(dj) * p.rho.width + di];
          } else {
            var += a * a + b * b;
          }
        }
        const float Bv = normalize ? sum / std::sqrt(std::max(var, 1e-12f)) : sum * std::sqrt(float(n));
        // C' = C·(1 − (1 − C)·(d − 1)), d clamped to [0, 2] (ch. 4 §1).
        float d1 = pig * Bv + paper_term[i];
        d1 = d1 < -1.f ? -1.f : d1 > 1.f ? 1.f : d1;
        float* c = rgb + 3 * i;
        for (int ch = 0; ch < 3; ++ch) c[ch] = c[ch] * (1.f - (1.f - c[ch]) * d1);
        if (keep) {
          outf->pigment[i] = Bv;
          outf->distortion[i] = dist;
        }
      }
  }, opt.threads);
}

WatercolorVideo::WatercolorVideo() : impl_(std::make_unique<Impl>()) {}
WatercolorVideo::WatercolorVideo(WatercolorVideo&&) noexcept = default;
WatercolorVideo& WatercolorVideo::operator=(WatercolorVideo&&) noexcept = default;
WatercolorVideo::~WatercolorVideo() = default;

namespace {

Status check_texture(const GreyTexture& T, const char* what) {
  if (T.v.empty()) return Ok{};
  if (T.width < 2 || T.height < 2 || T.width > kMaxSide || T.height > kMaxSide ||
      T.v.size() != std::size_t(T.width) * T.height)
    return make_error(ErrorCode::Argument, std::string("the ") + what + " texture is " + std::to_string(T.width) +
                                               "x" + std::to_string(T.height) + " with " +
                                               std::to_string(T.v.size()) + " values");
  for (float v : T.v)
    if (!std::isfinite(v)) return make_error(ErrorCode::Argument, std::string("the ") + what + " texture is not finite");
  return Ok{};
}

}  // namespace

Result<WatercolorVideo> WatercolorVideo::create(int width, int height, const WatercolorOptions& o) {
  if (o.tau.empty() || o.tau.size() > 4)
    return make_error(ErrorCode::Argument, "1 to 4 regeneration periods, not " + std::to_string(o.tau.size()));
  for (int tau : o.tau)
    if (tau < 2 || tau > 100000)
      return make_error(ErrorCode::Argument,
                        "a regeneration period must be 2 to 100000 frames, not " + std::to_string(tau));
  if (!(o.pigment >= 0 && o.pigment <= 10) || !(o.paper >= 0 && o.paper <= 10))
    return make_error(ErrorCode::Argument, "pigment and paper strengths must be 0 to 10");
  if (!(o.scale > 0 && o.scale <= 1000))
    return make_error(ErrorCode::Argument, "the texture scale must be in (0, 1000]");
  if (Status st = check_texture(o.pigment_texture, "pigment"); !st) return st.error();
  if (Status st = check_texture(o.paper_texture, "paper"); !st) return st.error();
  if (width <= 0 || height <= 0 || width > kMaxSide || height > kMaxSide)
    return make_error(ErrorCode::Argument, "frames of " + std::to_string(width) + "x" + std::to_string(height) +
                                               " (each side 1 to " + std::to_string(kMaxSide) + ")");
  WatercolorVideo v;
  Impl& m = *v.impl_;
  m.opt = o;
  m.width = width;
  m.height = height;
  const int n = int(o.tau.size());
  m.pairs.resize(n);
  for (int k = 0; k < n; ++k) {
    Pair& p = m.pairs[k];
    p.tau = o.tau[k];
    p.phi = long(k) * o.tau[0] / n;
    if (o.pigment_texture.v.empty()) {
      p.tex = pigment_texture(o.seed + std::uint64_t(k));
    } else {
      p.tex = k == 0 ? o.pigment_texture : mirrored_texture(o.pigment_texture);
      standardize(p.tex);
    }
    p.rho = autocorrelation(p.tex);
    p.inv_std = bilinear_inv_std(p.rho);
    p.pow2 = (p.rho.width & (p.rho.width - 1)) == 0 && (p.rho.height & (p.rho.height - 1)) == 0;
  }
  m.identity = identity_field(width, height);
  m.paper = o.paper_texture.v.empty() ? paper_texture(o.seed + 100) : o.paper_texture;
  standardize(m.paper);
  m.paper_term.resize(std::size_t(width) * height);
  const float inv_scale = float(1 / o.scale);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      m.paper_term[std::size_t(y) * width + x] =
          float(o.paper) * sample_periodic(m.paper, float(x) * inv_scale, float(y) * inv_scale);
  if (m.needs_flow()) {
    m.flow = std::make_unique<video::FlowEstimator>(o.flow);
    m.flow_back = std::make_unique<video::FlowEstimator>(o.flow);
  }
  return v;
}

Status WatercolorVideo::push(const Image& frame, std::vector<WatercolorFrame>* out) {
  return push(frame, frame, out);
}

Status WatercolorVideo::push(const Image& frame, const Image& flow_source, std::vector<WatercolorFrame>* out) {
  Impl& m = *impl_;
  if (Status st = m.take(frame); !st) return st;
  if (Status st = m.take(flow_source); !st) return st;
  if (m.exact_motion) return make_error(ErrorCode::Argument, "push() without motion after frames with motion");
  m.flow_motion = true;
  const long t = m.n_in;
  if (m.needs_flow()) {
    const auto t0 = std::chrono::steady_clock::now();
    video::Plane g = video::grey(video::to_rgb8(flow_source));
    if (t > 0) {
      video::Flow f, b;
      parallel_for(2, 1, [&](std::size_t k, std::size_t) {
        if (k == 0)
          f = (*m.flow)(m.prev_grey, g);
        else
          b = (*m.flow_back)(g, m.prev_grey);
      }, m.opt.threads);
      // Copied into reused buffers: fresh ones cost page faults every frame.
      m.store_motion(m.fwd, t - 1, MotionField{f.width, f.height, std::move(f.uv)});
      m.store_motion(m.bwd, t, MotionField{b.width, b.height, std::move(b.uv)});
    }
    m.prev_grey = std::move(g);
    m.stats.flow_seconds += seconds_since(t0);
  }
  m.frames[t] = frame;
  m.pushed(out);
  return Ok{};
}

Status WatercolorVideo::push(const Image& frame, const MotionField& backward, const MotionField& forward,
                             std::vector<WatercolorFrame>* out) {
  Impl& m = *impl_;
  if (Status st = m.take(frame); !st) return st;
  if (m.flow_motion) return make_error(ErrorCode::Argument, "push() with motion after frames without");
  const long t = m.n_in;
  const std::size_t n2 = 2 * std::size_t(m.width) * m.height;
  auto fits = [&](const MotionField& f) { return f.width == m.width && f.height == m.height && f.uv.size() == n2; };
  if (t > 0 && !fits(backward))
    return make_error(ErrorCode::Argument, "frame " + std::to_string(t) + ": the backward motion is not " +
                                               std::to_string(m.width) + "x" + std::to_string(m.height));
  if (!forward.uv.empty() && !fits(forward))
    return make_error(ErrorCode::Argument, "frame " + std::to_string(t) + ": the forward motion is not " +
                                               std::to_string(m.width) + "x" + std::to_string(m.height));
  m.exact_motion = true;
  if (t > 0) {
    if (m.bidirectional() && !m.fwd.count(t - 1))
      return make_error(ErrorCode::Argument, "frame " + std::to_string(t - 1) + " had no forward motion");
    m.store_motion(m.bwd, t, backward);
  }
  if (!forward.uv.empty()) m.store_motion(m.fwd, t, forward);
  m.frames[t] = frame;
  m.pushed(out);
  return Ok{};
}

Status WatercolorVideo::finish(std::vector<WatercolorFrame>* out) {
  Impl& m = *impl_;
  if (m.finished) return make_error(ErrorCode::Argument, "finish() called twice");
  m.finished = true;
  if (m.bidirectional() && m.n_in > 0) {
    const auto t0 = std::chrono::steady_clock::now();
    for (Pair& p : m.pairs)
      if (p.ready < m.n_in - 1) m.reverse_period(p, m.n_in - 1);
    m.stats.advection_seconds += seconds_since(t0);
  }
  m.advance(out);
  return Ok{};
}

const WatercolorStats& WatercolorVideo::stats() const { return impl_->stats; }

long WatercolorVideo::fields_held() const {
  const Impl& m = *impl_;
  long n = long(m.frames.size() + m.bwd.size() + m.fwd.size() + m.pool.size() + m.motion_pool.size());
  for (const Pair& p : m.pairs) n += long(p.rev.size()) + (p.fwd.uv.empty() ? 0 : 1) + (p.fwd2.uv.empty() ? 0 : 1);
  return n;
}

Result<std::vector<Image>> watercolor_video(const std::vector<Image>& frames, const WatercolorOptions& options) {
  if (frames.empty()) return make_error(ErrorCode::Argument, "a video of no frames");
  auto w = WatercolorVideo::create(frames[0].width, frames[0].height, options);
  if (!w) return w.error();
  std::vector<WatercolorFrame> out;
  for (const Image& f : frames)
    if (Status st = w->push(f, &out); !st) return st.error();
  if (Status st = w->finish(&out); !st) return st.error();
  std::vector<Image> images;
  images.reserve(out.size());
  for (WatercolorFrame& f : out) images.push_back(std::move(f.image));
  return images;
}

}  // namespace dcurves
