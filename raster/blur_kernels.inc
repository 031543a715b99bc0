// SPDX-License-Identifier: GPL-3.0-or-later
// The variable blur's kernels (blur.h, thesis ch. 3 §2.2.3), included once
// per instruction set (as multigrid_kernels.inc): blur.cpp (namespace
// isa0, the build's baseline) and blur_avx2.cpp (isa1, AVX2 + FMA);
// variable_blur() picks one at run time.
#ifndef DCURVES_BLUR_NS
#error "define DCURVES_BLUR_NS before including blur_kernels.inc"
#endif

namespace dcurves::raster::DCURVES_BLUR_NS {

namespace {

// sigma, or 0 for NaN and negative values, as a bit test: as a signed
// integer the bits of a float order like its value for positive floats;
// NaN (either sign) is above +inf in magnitude, negatives (and -0) have the
// sign bit.
inline float usable_sigma(float v) {
  const std::int32_t b = __builtin_bit_cast(std::int32_t, v);  // std::bit_cast (not in the web build's libc++)
  const bool ok = b > 0 && b <= 0x7f800000;  // +0 < v <= +inf
  return ok ? v : 0.f;
}

constexpr std::size_t kParallelMin = 16384;

std::vector<float> kernel(double sigma) {
  const int r = std::max(1, int(std::ceil(3 * sigma)));
  std::vector<float> k(2 * r + 1);
  double sum = 0;
  for (int i = -r; i <= r; ++i) sum += k[i + r] = float(std::exp(-0.5 * i * i / (sigma * sigma)));
  for (float& v : k) v = float(v / sum);
  return k;
}

struct Level {
  int W = 0, H = 0, f = 1;
  double var = 0;  // nominal variance, output px²
  float* c[3] = {nullptr, nullptr, nullptr};
};

// Row i of the separable blur of `src` (one plane, W x H, replicated border):
// vertical taps into ext[r .. r+W), padded by r replicated values each side,
// then horizontal taps into out[0..W).
// 8 floats in a vector register (two on SSE); loads and stores unaligned.
typedef float V8 __attribute__((vector_size(32)));
inline V8 load8(const float* p) {
  V8 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void store8(float* p, V8 v) { std::memcpy(p, &v, sizeof v); }

// out[j] = k[r]·x_r[j] + Σ_{m<r} k[m]·(x_m[j] + x_{2r-m}[j]) for j in
// [0, W) (the kernel is symmetric), 32 columns at a time in registers.
inline void taps(const float* const* x, const std::vector<float>& k, int W, float* out) {
  const int r = int(k.size() / 2);
  int j = 0;
  for (; j + 32 <= W; j += 32) {
    const V8 kc = V8{} + k[r];
    V8 a0 = kc * load8(x[r] + j), a1 = kc * load8(x[r] + j + 8);
    V8 a2 = kc * load8(x[r] + j + 16), a3 = kc * load8(x[r] + j + 24);
    for (int m = 0; m < r; ++m) {
      const V8 km = V8{} + k[m];
      const float *p = x[m] + j, *q = x[2 * r - m] + j;
      a0 += km * (load8(p) + load8(q));
      a1 += km * (load8(p + 8) + load8(q + 8));
      a2 += km * (load8(p + 16) + load8(q + 16));
      a3 += km * (load8(p + 24) + load8(q + 24));
    }
    store8(out + j, a0);
    store8(out + j + 8, a1);
    store8(out + j + 16, a2);
    store8(out + j + 24, a3);
  }
  for (; j < W; ++j) {
    float a = k[r] * x[r][j];
    for (int m = 0; m < r; ++m) a += k[m] * (x[m][j] + x[2 * r - m][j]);
    out[j] = a;
  }
}

void blur_row(const float* src, int W, int H, int i, const std::vector<float>& k, float* ext,
              float* out) {
  const int r = int(k.size() / 2);
  float* mid = ext + r;
  // Row pointers: on the stack for the pyramid's kernels (r <= 9, blur.h),
  // on the heap for the wider ones of gaussian_blur().
  const float* small[32];
  std::vector<const float*> wide(2 * r + 1 > 32 ? std::size_t(2 * r + 1) : 0);
  const float** x = wide.empty() ? small : wide.data();
  for (int m = 0; m <= 2 * r; ++m) x[m] = src + std::size_t(std::clamp(i + m - r, 0, H - 1)) * W;
  taps(x, k, W, mid);
  for (int j = 0; j < r; ++j) {
    ext[j] = mid[0];
    mid[W + j] = mid[W - 1];
  }
  for (int m = 0; m <= 2 * r; ++m) x[m] = ext + m;
  taps(x, k, W, out);
}
// dst = src blurred by k, then (decimate) 2x2 box-averaged.
void build_level(const Level& src, Level& dst, const std::vector<float>& k, bool decimate) {
  const int W = src.W, H = src.H, r = int(k.size() / 2);
  struct Rows {
    std::vector<float> ext, r0, r1;
  };
  std::vector<Rows> tmp(static_cast<std::size_t>(dcurves::max_threads()));  // per thread, made on first use
  dcurves::parallel_for_slot(std::size_t(dst.H), row_grain(W), [&](int t, std::size_t b, std::size_t e) {
    Rows& rw = tmp[std::size_t(t)];
    if (rw.ext.empty()) {
      rw.ext.resize(std::size_t(W) + 2 * r);
      rw.r0.resize(W);
      rw.r1.resize(W);
    }
    std::vector<float>&ext = rw.ext, &r0 = rw.r0, &r1 = rw.r1;
    for (int I = int(b); I < int(e); ++I) {
      for (int ch = 0; ch < 3; ++ch) {
        float* out = dst.c[ch] + std::size_t(I) * dst.W;
        if (!decimate) {
          blur_row(src.c[ch], W, H, I, k, ext.data(), out);
          continue;
        }
        blur_row(src.c[ch], W, H, 2 * I, k, ext.data(), r0.data());
        blur_row(src.c[ch], W, H, std::min(2 * I + 1, H - 1), k, ext.data(), r1.data());
        const int full = W / 2;
        for (int J = 0; J < full; ++J)
          out[J] = 0.25f * (r0[2 * J] + r0[2 * J + 1] + r1[2 * J] + r1[2 * J + 1]);
        if (full < dst.W) out[full] = 0.5f * (r0[W - 1] + r1[W - 1]);
      }
    }
  }, std::size_t(W) * H > kParallelMin ? 0 : 1);
}

// Weight of the level with variance vk between neighbours vm < vk < vp
// (vp = FLT_MAX on the top level) at pixel variance v: a tent in variance.
// iu = 1/(vk - vm), id = 1/(vp - vk).
inline float tent(float v, float vm, float vp, float iu, float id) {
  const float up = (v - vm) * iu, down = (vp - v) * id;
  return std::clamp(std::min(up, down), 0.f, 1.f);
}

// out += w_k·L (bilinear at L.f > 1) on rows whose variances reach level k;
// first: out = w_0·out + w_1·L instead (out holds level 0).
void accumulate(float* const out[3], int W, int H, const float* sigma, const Level& L, float vm,
                float vp, float vtop, bool first, const float* rmin, const float* rmax) {
  const float vk = float(L.var);
  const float iu = 1.f / (vk - vm), id = 1.f / (vp - vk), ik = 1.f / vk;
  const float f = float(L.f);
  const float inv = 1.f / f;
  // Column interpolation of level k, the same for every row: column
  // j = f·J + t lies at J + (t + 0.5)/f - 0.5 level pixels, between level
  // columns J + d_t and J + d_t + 1 (d_t = -1 or 0) at weight w_t, so each
  // phase t is a contiguous pass over the level row (padded by its edge
  // values: the replicated border).
  std::vector<int> dt(std::size_t(L.f));
  std::vector<float> wt(std::size_t(L.f));
  for (int t = 0; t < L.f; ++t) {
    const float x = (t + 0.5f) * inv - 0.5f;
    dt[std::size_t(t)] = x < 0.f ? -1 : 0;
    wt[std::size_t(t)] = x < 0.f ? x + 1.f : x;
  }
  struct Rows {
    std::vector<float> wk, w0, row, tmp;
  };
  std::vector<Rows> rows(static_cast<std::size_t>(dcurves::max_threads()));  // per thread, made on first use
  dcurves::parallel_for_slot(std::size_t(H), row_grain(W), [&](int t, std::size_t b, std::size_t e) {
    Rows& rw = rows[std::size_t(t)];
    if (rw.wk.empty()) {
      rw.wk.resize(W);
      rw.w0.resize(W);
      rw.row.resize(W);
      rw.tmp.resize(std::size_t(L.W) + 2);
    }
    std::vector<float>&wk = rw.wk, &w0 = rw.w0, &row = rw.row, &tmp = rw.tmp;
    for (int i = int(b); i < int(e); ++i) {
      if (first ? rmax[i] <= 0.f : (rmax[i] <= vm || rmin[i] >= vp)) continue;
      const float* __restrict s = sigma + std::size_t(i) * W;
      float* __restrict pk = wk.data();
      float* __restrict p0 = w0.data();
      // NaN and negative sigmas -> 0 (an ordered compare is false for NaN:
      // the blur files are built without -ffinite-math-only), large ones
      // (inf too) -> vtop; 8 columns at a time (GCC does not vectorize
      // this loop by itself), then the rest.
      int j = 0;
      {
        const V8 zero = V8{}, one = zero + 1.f, vt = zero + vtop, vmv = zero + vm, vpv = zero + vp;
        const V8 iuv = zero + iu, idv = zero + id, ikv = zero + ik;
        for (; j + 8 <= W; j += 8) {
          const V8 sj = load8(s + j);
          const V8 sq = sj * sj;
          const V8 v = sj > zero ? (sq < vt ? sq : vt) : zero;
          const V8 up = (v - vmv) * iuv, down = (vpv - v) * idv;
          V8 t = up < down ? up : down;
          t = t > zero ? t : zero;
          store8(pk + j, t < one ? t : one);
          V8 z = one - v * ikv;
          z = z > zero ? z : zero;
          store8(p0 + j, z < one ? z : one);
        }
      }
      for (; j < W; ++j) {
        const float sj = s[j];
        const float v = sj > 0.f ? std::min(sj * sj, vtop) : 0.f;
        const float up = (v - vm) * iu, down = (vp - v) * id;
        pk[j] = std::min(std::max(std::min(up, down), 0.f), 1.f);
        p0[j] = std::min(std::max(1.f - v * ik, 0.f), 1.f);
      }
      if (!first) std::fill(p0, p0 + W, 1.f);
      const float y = (i + 0.5f) * inv - 0.5f;
      const int y0 = int(std::floor(y));
      const float ty = y - float(y0);
      const std::size_t a = std::size_t(std::clamp(y0, 0, L.H - 1)) * L.W;
      const std::size_t b = std::size_t(std::clamp(y0 + 1, 0, L.H - 1)) * L.W;
      for (int ch = 0; ch < 3; ++ch) {
        float* o = out[ch] + std::size_t(i) * W;
        const float* lv = row.data();
        if (L.f == 1) {
          lv = L.c[ch] + std::size_t(i) * W;
        } else {
          const float* r0 = L.c[ch] + a;
          const float* r1 = L.c[ch] + b;
          float* tp = tmp.data() + 1;  // tp[-1 .. L.W]
          for (int J = 0; J < L.W; ++J) tp[J] = r0[J] + ty * (r1[J] - r0[J]);
          tp[-1] = tp[0];
          tp[L.W] = tp[L.W - 1];
          const int F = L.f;
          for (int t = 0; t < F; ++t) {
            const float w = wt[std::size_t(t)];
            const float* q = tp + dt[std::size_t(t)];
            float* rt = row.data() + t;
            const int n = (W - t + F - 1) / F;  // columns f·J + t < W
            for (int J = 0; J < n; ++J) rt[std::size_t(J) * F] = q[J] + w * (q[J + 1] - q[J]);
          }
        }
        for (int j = 0; j < W; ++j) o[j] = w0[j] * o[j] + wk[j] * lv[j];
      }
    }
  }, std::size_t(W) * H > kParallelMin ? 0 : 1);
}

// Nominal variances of the pyramid's levels for a W x H image: level 0 (the
// sharp image) up to the first whose sigma reaches smax, or to the first
// that is 1 x 1 pixel (every later level would equal it: a one-pixel image
// is unchanged by a blur with replicated borders and by the decimation).
inline std::vector<double> level_variances(int W, int H, double smax) {
  std::vector<double> var{0.0};
  int f = 1, w = W, h = H;
  while (std::sqrt(var.back()) < smax && (w > 1 || h > 1)) {
    const double s = 0.5 * std::pow(2.0, (int(var.size()) - 1) / 2.0);
    if (std::sqrt(s * s) >= 4.0 * f) {  // the decimation rule of variable_blur()
      f *= 2;
      w = (w + 1) / 2;
      h = (h + 1) / 2;
    }
    var.push_back(s * s);
  }
  return var;
}

}  // namespace


void variable_blur_isa(int W, int H, float* const planes[3], const float* sigma, float* const work[6],
                       BlurScratch& sc) {
  const std::size_t N = std::size_t(W) * H;
  // Per-row range of the sigmas (the levels a row needs); NaN counts as 0.
  std::vector<float> rmin(H), rmax(H);
  const float smax = dcurves::parallel_reduce(std::size_t(H), row_grain(W), 0.f, [&](std::size_t b, std::size_t e) {
    float m = 0.f;
    for (std::size_t i = b; i < e; ++i) {
      const float* s = sigma + i * W;
      float lo = std::numeric_limits<float>::infinity(), hi = 0.f;
      for (int j = 0; j < W; ++j) {
        const float v = usable_sigma(s[j]);  // NaN and negative: no blur
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
      rmin[i] = lo;
      rmax[i] = hi;
      m = std::max(m, hi);
    }
    return m;
  }, [](float a, float b) { return std::max(a, b); }, N > kParallelMin ? 0 : 1);
  if (smax < 0.05f) return;

  // Levels up to the first with sigma >= smax, or the first of one pixel:
  // larger sigmas (even infinite ones) take the top level, which is what
  // any larger sigma would give.
  const std::vector<double> var = level_variances(W, H, smax);
  const int K = int(var.size()) - 1;
  const float vtop = float(var[K]);
  for (int i = 0; i < H; ++i) {  // sigma ranges -> variance ranges, clamped to the top
    rmin[i] = std::min(rmin[i] * rmin[i], vtop);
    rmax[i] = std::min(rmax[i] * rmax[i], vtop);
  }

  Level prev;
  prev.W = W;
  prev.H = H;
  for (int c = 0; c < 3; ++c) prev.c[c] = planes[c];
  Level cur;
  // The sharp image is read until level 1 exists, then overwritten in place.
  Level sharp = prev;
  for (int k = 1; k <= K; ++k) {
    cur = Level{};
    cur.var = var[k];
    const bool decimate = std::sqrt(var[k]) >= 4.0 * prev.f;
    cur.f = decimate ? 2 * prev.f : prev.f;
    cur.W = decimate ? (prev.W + 1) / 2 : prev.W;
    cur.H = decimate ? (prev.H + 1) / 2 : prev.H;
    for (int c = 0; c < 3; ++c) {
      if (cur.f == 1) {
        cur.c[c] = work[3 * (k & 1) + c];
      } else {
        std::vector<float>& v = sc.coarse[k & 1][c];
        if (v.size() < std::size_t(cur.W) * cur.H) v.resize(std::size_t(cur.W) * cur.H);
        cur.c[c] = v.data();
      }
    }
    const double inc2 = var[k] - var[k - 1] - (decimate ? 0.25 * prev.f * prev.f : 0.0);
    build_level(prev, cur, kernel(std::sqrt(std::max(inc2, 1e-6)) / prev.f), decimate);
    const float vm = float(var[k - 1]);
    const float vp = k < K ? float(var[k + 1]) : std::numeric_limits<float>::max();
    accumulate(sharp.c, W, H, sigma, cur, vm, vp, vtop, k == 1, rmin.data(), rmax.data());
    prev = cur;
    if (sc.progress) sc.progress(sc.progress_context, double(k) / K);
  }
}

}  // namespace dcurves::raster::DCURVES_BLUR_NS
