// SPDX-License-Identifier: GPL-3.0-or-later
// User-assisted intrinsic images (thesis Part IV ch. 7). The model, the
// stroke energies and the solve are described in
// include/dcurves/convert/intrinsic.h; the stages here:
//   linearise → pyramid (§4, distribution-preserving downsampling) →
//   per level: L (eq. 7.11) → strokes moved down the pyramid →
//   coarse-to-fine PCG with a-vector upsampling (§4 "Upsampling") →
//   R = I/s (§5).
#include <dcurves/convert/intrinsic.h>
#include "intrinsic_parts.h"
#include <dcurves/core/big_alloc.h>
#include <dcurves/core/parallel.h>
#include <dcurves/structure/thread_scope.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <opencv2/core.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <new>
#include <numeric>
#include <utility>

namespace dcurves {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

constexpr std::size_t kGrain = 2048;  // pixels per parallel chunk
constexpr std::size_t kMaxPixels = std::size_t(1) << 26;
constexpr int kMinAutoSide = 32;  // automatic levels: the coarsest short side (docs/INTRINSIC.md: the measures)
constexpr int kMaxLevels = 6;

using Vec3d = std::array<double, 3>;

double dot3(const double* a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// Inverse of a symmetric positive definite 3×3 (row-major, 9 entries), by
// Cholesky: XᵀX + ε·Id of a one-colour window has eigenvalues (λ, ε, ε), and
// the cofactor formula's determinant λε² would lose most of its digits.
void inverse_sym3(const double m[9], double out[9]) {
  const Eigen::Matrix3d M = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(m);
  const Eigen::Matrix3d G = M.llt().solve(Eigen::Matrix3d::Identity());
  Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> o(out);
  o = G;
}

// One level of the pyramid: the image and the windows' matrices.
struct Level {
  int w = 0, h = 0;
  std::vector<double> I;  // linear RGB, 3 per pixel
  int r = 1;              // window radius: windows are (2r+1)²
  int span = 5;           // 4r+1: L couples pixels up to 2r apart
  BigVector<double> G;    // (M_kᵀM_k)⁻¹ per window centre k (9 each; interior centres only)
  std::vector<double> diagL;  // L_pp
  // L written out (coarsest level only, for its direct solve): row p as a
  // span×span stencil, L[p·span² + (dy+2r)·span + dx+2r].
  std::vector<double> L;
  // This level's pixel → the next coarser level's pixel holding its
  // k-means representative (empty at the coarsest).
  std::vector<std::uint32_t> up;
  mutable BigVector<double> scratch_a, scratch_b, scratch_c;  // 3 per pixel, for apply_L
  std::size_t n() const { return std::size_t(w) * h; }
  bool interior(int i, int j) const { return i >= r && i < h - r && j >= r && j < w - r; }
};

// G_k = (XᵀX + ε·Id)⁻¹ for the windows k whose (2r+1)² pixels lie in the
// image (eq. 7.8: M_kᵀM_k, the √ε rows giving ε·Id), and L's diagonal.
void build_windows(Level& lv, double eps) {
  const int w = lv.w, h = lv.h, r = lv.r;
  const std::size_t n = lv.n();
  lv.G.assign(9 * n, 0.0);
  lv.diagL.assign(n, 0.0);
  const double* I = lv.I.data();
  parallel_for(n, kGrain, [&](std::size_t b, std::size_t e) {
    for (std::size_t k = b; k < e; ++k) {
      const int ci = int(k / w), cj = int(k % w);
      if (!lv.interior(ci, cj)) continue;
      double m[9] = {eps, 0, 0, 0, eps, 0, 0, 0, eps};
      for (int qi = ci - r; qi <= ci + r; ++qi)
        for (int qj = cj - r; qj <= cj + r; ++qj) {
          const double* c = I + 3 * (std::size_t(qi) * w + qj);
          for (int u = 0; u < 3; ++u)
            for (int v = 0; v < 3; ++v) m[3 * u + v] += c[u] * c[v];
        }
      inverse_sym3(m, &lv.G[9 * k]);
    }
  });
  parallel_for(n, kGrain, [&](std::size_t b, std::size_t e) {
    for (std::size_t p = b; p < e; ++p) {
      const int pi = int(p / w), pj = int(p % w);
      const double* Ip = I + 3 * p;
      double d = 0;
      for (int ci = std::max(pi - r, r); ci <= std::min(pi + r, h - 1 - r); ++ci)
        for (int cj = std::max(pj - r, r); cj <= std::min(pj + r, w - 1 - r); ++cj) {
          const double* Gk = &lv.G[9 * (std::size_t(ci) * w + cj)];
          const double g[3] = {dot3(Gk, Ip), dot3(Gk + 3, Ip), dot3(Gk + 6, Ip)};
          d += 1.0 - dot3(g, Ip);
        }
      lv.diagL[p] = d;
    }
  });
  lv.scratch_a.resize(3 * n);
  lv.scratch_b.resize(3 * n);
  lv.scratch_c.resize(3 * n);
}

// L written out (eq. 7.11). For a window k with colours X (n×3), N_kᵀN_k =
// N_k (an orthogonal projector) and its pixel block is Id − X G_k Xᵀ; rows
// are gathered (each sums over the windows containing its pixel), so the
// assembly runs in parallel without write conflicts.
void build_explicit(Level& lv) {
  const int w = lv.w, h = lv.h, r = lv.r, sp = lv.span;
  const std::size_t n = lv.n(), s2 = std::size_t(sp) * sp;
  lv.L.assign(s2 * n, 0.0);
  const double* I = lv.I.data();
  parallel_for(n, kGrain, [&](std::size_t b, std::size_t e) {
    for (std::size_t p = b; p < e; ++p) {
      const int pi = int(p / w), pj = int(p % w);
      const double* Ip = I + 3 * p;
      double* row = &lv.L[s2 * p];
      for (int ci = std::max(pi - r, r); ci <= std::min(pi + r, h - 1 - r); ++ci)
        for (int cj = std::max(pj - r, r); cj <= std::min(pj + r, w - 1 - r); ++cj) {
          const double* Gk = &lv.G[9 * (std::size_t(ci) * w + cj)];
          const double g[3] = {dot3(Gk, Ip), dot3(Gk + 3, Ip), dot3(Gk + 6, Ip)};
          for (int qi = ci - r; qi <= ci + r; ++qi) {
            double* out = row + std::size_t(qi - pi + 2 * r) * sp + (cj - r - pj + 2 * r);
            const double* Iq = I + 3 * (std::size_t(qi) * w + (cj - r));
            for (int t = 0; t < 2 * r + 1; ++t, Iq += 3) out[t] -= dot3(g, Iq);
          }
          row[std::size_t(2 * r) * sp + 2 * r] += 1.0;  // δ_pp
        }
    }
  });
}

// out = the sum of a 3-channel field over the (2r+1)² box around each pixel,
// clipped to the image (separable: rows into tmp, then columns).
void box_sum3(const double* in, double* tmp, double* out, int w, int h, int r) {
  parallel_for(std::size_t(h), 16, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      const double* src = in + 3 * i * w;
      double* dst = tmp + 3 * i * w;
      double acc[3] = {0, 0, 0};
      for (int j = 0; j < std::min(r, w); ++j)
        for (int c = 0; c < 3; ++c) acc[c] += src[3 * j + c];
      for (int j = 0; j < w; ++j) {
        if (j + r < w)
          for (int c = 0; c < 3; ++c) acc[c] += src[3 * (j + r) + c];
        if (j - r - 1 >= 0)
          for (int c = 0; c < 3; ++c) acc[c] -= src[3 * (j - r - 1) + c];
        for (int c = 0; c < 3; ++c) dst[3 * j + c] = acc[c];
      }
    }
  });
  parallel_for(std::size_t(h), 16, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      double* dst = out + 3 * i * w;
      const int i0 = std::max(0, int(i) - r), i1 = std::min(h - 1, int(i) + r);
      std::fill(dst, dst + 3 * std::size_t(w), 0.0);
      for (int q = i0; q <= i1; ++q) {
        const double* src = tmp + 3 * std::size_t(q) * w;
        for (int k = 0; k < 3 * w; ++k) dst[k] += src[k];
      }
    }
  });
}

// y = L x, matrix-free (the idea of He, Sun and Tang's large-kernel matting
// Laplacian, CVPR 2010): with N_k's pixel block Id − X G_k Xᵀ,
//     (L x)_p = c_p x_p − I_p · Σ_{k∋p} g_k,   g_k = G_k Σ_{j∈W_k} I_j x_j,
// c_p the number of windows containing p; both sums are box sums, so the
// cost per pixel does not depend on the window size.
void apply_L(const Level& lv, const double* x, double* y) {
  const int w = lv.w, h = lv.h, r = lv.r;
  const std::size_t n = lv.n();
  double* a = lv.scratch_a.data();
  double* b = lv.scratch_b.data();
  const double* I = lv.I.data();
  parallel_for(n, kGrain, [&](std::size_t lo, std::size_t hi) {
    for (std::size_t p = lo; p < hi; ++p)
      for (int c = 0; c < 3; ++c) a[3 * p + c] = I[3 * p + c] * x[p];
  });
  double* tmp = lv.scratch_c.data();
  box_sum3(a, tmp, b, w, h, r);  // b_k = Σ_{j∈W_k} I_j x_j
  parallel_for(n, kGrain, [&](std::size_t lo, std::size_t hi) {
    for (std::size_t k = lo; k < hi; ++k) {
      const int ci = int(k / w), cj = int(k % w);
      double* g = a + 3 * k;
      if (!lv.interior(ci, cj)) {
        g[0] = g[1] = g[2] = 0.0;
        continue;
      }
      const double* Gk = &lv.G[9 * k];
      const double* m = b + 3 * k;
      g[0] = dot3(Gk, m), g[1] = dot3(Gk + 3, m), g[2] = dot3(Gk + 6, m);
    }
  });
  box_sum3(a, tmp, b, w, h, r);  // b_p = Σ_{k∋p} g_k
  parallel_for(n, kGrain, [&](std::size_t lo, std::size_t hi) {
    for (std::size_t p = lo; p < hi; ++p) {
      const int pi = int(p / w), pj = int(p % w);
      const int cnt = (std::min(pi + r, h - 1 - r) - std::max(pi - r, r) + 1) *
                      (std::min(pj + r, w - 1 - r) - std::max(pj - r, r) + 1);
      y[p] = double(std::max(cnt, 0)) * x[p] - dot3(I + 3 * p, b + 3 * p);
    }
  });
}

// The distribution-preserving downsampling of §4 (Fig. 7.8): each 4×4 block
// (w = 4, clamped at the image's border) → 2×2 pixels (v = 2, p = 2): the
// block's colours clustered into 4 by k-means (k-means++ seeding, seeded by
// the block's index, so the result is deterministic), and the 4 centres
// laid out in the permutation of the 2×2 positions that minimises the L²
// distance to the block (each position stands for its 2×2 quadrant).
// Returns the coarse level's image; fills `fine.up`.
Level downsample(Level& fine) {
  Level c;
  const int bw = (fine.w + 3) / 4, bh = (fine.h + 3) / 4;
  c.w = 2 * bw;
  c.h = 2 * bh;
  c.r = fine.r;
  c.span = fine.span;
  c.I.assign(3 * c.n(), 0.0);
  fine.up.assign(fine.n(), 0);
  static const std::array<std::array<int, 4>, 24> perms = [] {
    std::array<std::array<int, 4>, 24> p{};
    std::array<int, 4> a{0, 1, 2, 3};
    for (int k = 0; k < 24; ++k) {
      p[k] = a;
      std::next_permutation(a.begin(), a.end());
    }
    return p;
  }();
  CvThreadScope one(1);  // 16-point problems: OpenCV's own threads only cost
  parallel_for(std::size_t(bw) * bh, 64, [&](std::size_t b, std::size_t e) {
    cv::Mat pts(16, 3, CV_32F), labels, centers;
    for (std::size_t blk = b; blk < e; ++blk) {
      const int bi = int(blk / bw), bj = int(blk % bw);
      int idx[16];
      int quadrant[16];
      for (int u = 0; u < 4; ++u)
        for (int v = 0; v < 4; ++v) {
          const int i = std::min(4 * bi + u, fine.h - 1), j = std::min(4 * bj + v, fine.w - 1);
          const int t = 4 * u + v;
          idx[t] = i * fine.w + j;
          quadrant[t] = 2 * (u / 2) + v / 2;
          const double* px = &fine.I[3 * std::size_t(idx[t])];
          for (int ch = 0; ch < 3; ++ch) pts.at<float>(t, ch) = float(px[ch]);
        }
      cv::theRNG().state = 0x9E3779B97F4A7C15ull ^ (std::uint64_t(blk) * 0x2545F4914F6CDD1Dull + 1);
      cv::kmeans(pts, 4, labels, cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 20, 1e-7), 1,
                 cv::KMEANS_PP_CENTERS, centers);
      // cost[q][k]: the block's quadrant q drawn with centre k.
      double cost[4][4] = {};
      for (int t = 0; t < 16; ++t) {
        const double* px = &fine.I[3 * std::size_t(idx[t])];
        for (int k = 0; k < 4; ++k) {
          double d = 0;
          for (int ch = 0; ch < 3; ++ch) {
            const double x = px[ch] - centers.at<float>(k, ch);
            d += x * x;
          }
          cost[quadrant[t]][k] += d;
        }
      }
      int best = 0;
      double best_cost = std::numeric_limits<double>::infinity();
      for (int k = 0; k < 24; ++k) {
        const double s = cost[0][perms[k][0]] + cost[1][perms[k][1]] + cost[2][perms[k][2]] + cost[3][perms[k][3]];
        if (s < best_cost) best_cost = s, best = k;
      }
      std::uint32_t pos_of[4];  // centre → coarse pixel
      for (int q = 0; q < 4; ++q) {
        const int ci = 2 * bi + q / 2, cj = 2 * bj + q % 2;
        const std::uint32_t cp = std::uint32_t(ci * c.w + cj);
        pos_of[perms[best][q]] = cp;
        for (int ch = 0; ch < 3; ++ch) c.I[3 * std::size_t(cp) + ch] = centers.at<float>(perms[best][q], ch);
      }
      // Border blocks read clamped pixels more than once: the last write
      // of a pixel is its own (the same) label, so up[] is well defined.
      for (int t = 0; t < 16; ++t) fine.up[std::size_t(idx[t])] = pos_of[labels.at<int>(t)];
    }
  });
  return c;
}

// A constraint group on one level.
struct Group {
  StrokeKind kind = StrokeKind::ConstantReflectance;
  std::vector<std::uint32_t> px;  // sorted, unique
  std::array<double, 3> value{1, 1, 1};
};

// The constraints of one level.
struct Constraints {
  std::vector<Group> groups;      // reflectance and illumination only
  std::vector<std::uint8_t> fixed;  // per pixel
  std::vector<double> value;      // 3 per pixel (fixed pixels)
};

// Moves constraints one level down the pyramid through `up`: a coarse pixel
// belongs to a group when one of its fine pixels does; a fixed coarse
// pixel's value is the mean of its fixed fine pixels'.
Constraints coarsen(const Constraints& f, const std::vector<std::uint32_t>& up, std::size_t coarse_n) {
  Constraints c;
  c.groups.reserve(f.groups.size());
  for (const Group& g : f.groups) {
    Group d;
    d.kind = g.kind;
    d.px.reserve(g.px.size() / 2 + 1);
    for (std::uint32_t p : g.px) d.px.push_back(up[p]);
    std::sort(d.px.begin(), d.px.end());
    d.px.erase(std::unique(d.px.begin(), d.px.end()), d.px.end());
    c.groups.push_back(std::move(d));
  }
  c.fixed.assign(coarse_n, 0);
  c.value.assign(3 * coarse_n, 0.0);
  std::vector<int> count(coarse_n, 0);
  for (std::size_t p = 0; p < f.fixed.size(); ++p) {
    if (!f.fixed[p]) continue;
    const std::uint32_t q = up[p];
    c.fixed[q] = 1;
    ++count[q];
    for (int ch = 0; ch < 3; ++ch) c.value[3 * q + ch] += f.value[3 * p + ch];
  }
  for (std::size_t q = 0; q < coarse_n; ++q)
    if (count[q] > 1)
      for (int ch = 0; ch < 3; ++ch) c.value[3 * q + ch] /= count[q];
  return c;
}

// The operator A = L + w·Σ_g Q_g of one channel (ch = −1: the monochrome
// model, all three colour channels in U^R), restricted to the free pixels:
// the stroke terms are applied as a diagonal plus their low rank part
// (see intrinsic.h), never as a dense block.
struct Operator {
  const Level* lv = nullptr;
  const Constraints* cons = nullptr;
  int ch = -1;
  double weight = 1;
  std::vector<double> diag;  // diag(A)
  std::vector<Vec3d> T;      // per group: Σ_j |I_j|² (mono: [0]) or per channel

  void init(const Level& level, const Constraints& c, int channel, double w) {
    lv = &level;
    cons = &c;
    ch = channel;
    weight = w;
    diag = level.diagL;
    T.assign(c.groups.size(), Vec3d{0, 0, 0});
    for (std::size_t g = 0; g < c.groups.size(); ++g) {
      const Group& gr = c.groups[g];
      if (gr.px.empty()) continue;
      const double z = 1.0 / double(gr.px.size());
      if (gr.kind == StrokeKind::ConstantIllumination) {
        for (std::uint32_t p : gr.px) diag[p] += weight * 2.0 * (1.0 - z);
        continue;
      }
      Vec3d t{0, 0, 0};
      for (std::uint32_t p : gr.px)
        for (int k = 0; k < 3; ++k) t[k] += level.I[3 * p + k] * level.I[3 * p + k];
      T[g] = t;
      for (std::uint32_t p : gr.px) {
        const double* Ip = &level.I[3 * p];
        const double tt = ch < 0 ? t[0] + t[1] + t[2] : t[ch];
        const double ii = ch < 0 ? dot3(Ip, Ip) : Ip[ch] * Ip[ch];
        diag[p] += weight * 2.0 * z * (tt - ii);
      }
    }
    for (double& d : diag)
      if (!(d > 1e-300)) d = 1.0;
  }

  // y = A x over the whole level (the caller zeroes fixed entries).
  void apply(const double* x, double* y) const {
    apply_L(*lv, x, y);
    const double* I = lv->I.data();
    for (std::size_t g = 0; g < cons->groups.size(); ++g) {
      const Group& gr = cons->groups[g];
      if (gr.px.empty()) continue;
      const double z = 1.0 / double(gr.px.size());
      if (gr.kind == StrokeKind::ConstantIllumination) {
        double sx = 0;
        for (std::uint32_t p : gr.px) sx += x[p];
        for (std::uint32_t p : gr.px) y[p] += weight * 2.0 * (x[p] - z * sx);
        continue;
      }
      if (ch < 0) {
        double m[3] = {0, 0, 0};
        for (std::uint32_t p : gr.px)
          for (int k = 0; k < 3; ++k) m[k] += x[p] * I[3 * p + k];
        const double t = T[g][0] + T[g][1] + T[g][2];
        for (std::uint32_t p : gr.px) y[p] += weight * 2.0 * z * (t * x[p] - dot3(&I[3 * p], m));
      } else {
        double m = 0;
        for (std::uint32_t p : gr.px) m += x[p] * I[3 * p + ch];
        for (std::uint32_t p : gr.px) y[p] += weight * 2.0 * z * (T[g][ch] * x[p] - I[3 * p + ch] * m);
      }
    }
  }
};

using Vec = BigVector<double>;

double dot(const Vec& a, const Vec& b) {
  return parallel_reduce(
      a.size(), kGrain, 0.0,
      [&](std::size_t lo, std::size_t hi) {
        double s = 0;
        for (std::size_t k = lo; k < hi; ++k) s += a[k] * b[k];
        return s;
      },
      [](double u, double v) { return u + v; });
}

// Preconditioned (Jacobi) conjugate gradients on the free pixels: x holds the
// start on entry (fixed entries = their values), the solution on return.
// Returns the iterations; *residual = |r|/|b| at the end.
struct CgWork {
  Vec t, b, r, z, p, q, xf;
  void reserve(std::size_t n) {
    for (Vec* v : {&t, &b, &r, &z, &p, &q, &xf}) v->reserve(n);
  }
};

int solve_cg(const Operator& op, const Constraints& cons, int ch, std::vector<double>& x, double tol, int max_it,
             double* residual, CgWork& wk) {
  const std::size_t n = x.size();
  const auto& fixed = cons.fixed;
  for (Vec* v : {&wk.t, &wk.b, &wk.r, &wk.z, &wk.p, &wk.q, &wk.xf}) v->resize(n);
  Vec &t = wk.t, &b = wk.b, &r = wk.r, &z = wk.z, &p = wk.p, &q = wk.q, &xf = wk.xf;
  std::fill(t.begin(), t.end(), 0.0);
  // b = −A_FC t̄
  for (std::size_t k = 0; k < n; ++k)
    if (fixed[k]) t[k] = cons.value[3 * k + (ch < 0 ? 0 : ch)];
  op.apply(t.data(), b.data());
  for (std::size_t k = 0; k < n; ++k) b[k] = fixed[k] ? 0.0 : -b[k];
  const double bnorm = std::sqrt(dot(b, b));
  for (std::size_t k = 0; k < n; ++k) xf[k] = fixed[k] ? 0.0 : x[k];
  op.apply(xf.data(), q.data());
  for (std::size_t k = 0; k < n; ++k) r[k] = fixed[k] ? 0.0 : b[k] - q[k];
  int it = 0;
  double rnorm = std::sqrt(dot(r, r));
  if (bnorm == 0.0) {
    std::fill(xf.begin(), xf.end(), 0.0);
    rnorm = 0;
  } else {
    for (std::size_t k = 0; k < n; ++k) z[k] = r[k] / op.diag[k];
    std::copy(z.begin(), z.end(), p.begin());
    double rz = dot(r, z);
    while (rnorm > tol * bnorm && it < max_it) {
      for (std::size_t k = 0; k < n; ++k)
        if (fixed[k]) p[k] = 0.0;
      op.apply(p.data(), q.data());
      for (std::size_t k = 0; k < n; ++k)
        if (fixed[k]) q[k] = 0.0;
      const double pq = dot(p, q);
      if (!(pq > 0)) break;  // breakdown: A is not positive on p (round-off)
      const double alpha = rz / pq;
      parallel_for(n, kGrain, [&](std::size_t lo, std::size_t hi) {
        for (std::size_t k = lo; k < hi; ++k) {
          xf[k] += alpha * p[k];
          r[k] -= alpha * q[k];
          z[k] = r[k] / op.diag[k];
        }
      });
      const double rz1 = dot(r, z);
      const double beta = rz1 / rz;
      rz = rz1;
      parallel_for(n, kGrain, [&](std::size_t lo, std::size_t hi) {
        for (std::size_t k = lo; k < hi; ++k) p[k] = z[k] + beta * p[k];
      });
      rnorm = std::sqrt(dot(r, r));
      ++it;
    }
  }
  for (std::size_t k = 0; k < n; ++k) x[k] = fixed[k] ? t[k] : xf[k];
  if (residual) *residual = bnorm > 0 ? rnorm / bnorm : 0.0;
  return it;
}

// The coarsest level's exact solve: A_FF x_F = −A_FC t̄ assembled as a sparse
// matrix (the stroke groups' blocks written out: they are small at that
// level) and factored by Eigen's simplicial LDLᵀ (AMD ordering). False when
// the factorisation fails (the caller falls back to PCG).
bool solve_direct(const Operator& op, const Constraints& cons, int ch, std::vector<double>& x) {
  const Level& lv = *op.lv;
  const std::size_t n = lv.n(), s2 = std::size_t(lv.span) * lv.span;
  const int w = lv.w, h = lv.h, R = 2 * lv.r, sp = lv.span;
  std::vector<int> col(n, -1);
  int nf = 0;
  for (std::size_t p = 0; p < n; ++p)
    if (!cons.fixed[p]) col[p] = nf++;
  if (nf == 0) {
    for (std::size_t p = 0; p < n; ++p) x[p] = cons.value[3 * p + (ch < 0 ? 0 : ch)];
    return true;
  }
  auto tv = [&](std::size_t p) { return cons.value[3 * p + (ch < 0 ? 0 : ch)]; };
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(n * s2 / 2);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(nf);
  for (std::size_t p = 0; p < n; ++p) {
    const int pi = int(p / w), pj = int(p % w);
    for (int dy = -R; dy <= R; ++dy)
      for (int dx = -R; dx <= R; ++dx) {
        const int qi = pi + dy, qj = pj + dx;
        if (qi < 0 || qi >= h || qj < 0 || qj >= w) continue;
        const double v = lv.L[s2 * p + std::size_t(dy + R) * sp + dx + R];
        if (v == 0.0) continue;
        const std::size_t q = std::size_t(qi) * w + qj;
        if (col[p] < 0) continue;
        if (col[q] >= 0) {
          if (col[q] <= col[p]) trip.emplace_back(col[p], col[q], v);
        } else {
          b[col[p]] -= v * tv(q);
        }
      }
  }
  const double* I = lv.I.data();
  for (std::size_t g = 0; g < cons.groups.size(); ++g) {
    const Group& gr = cons.groups[g];
    if (gr.px.empty()) continue;
    const double z = 1.0 / double(gr.px.size()), wt = op.weight;
    for (std::uint32_t i : gr.px)
      for (std::uint32_t j : gr.px) {
        double v;
        if (gr.kind == StrokeKind::ConstantIllumination) {
          v = wt * 2.0 * ((i == j ? 1.0 : 0.0) - z);
        } else {
          const double t = ch < 0 ? op.T[g][0] + op.T[g][1] + op.T[g][2] : op.T[g][ch];
          const double ii = ch < 0 ? dot3(&I[3 * i], &I[3 * j]) : I[3 * i + ch] * I[3 * j + ch];
          v = wt * 2.0 * z * ((i == j ? t : 0.0) - ii);
        }
        if (col[i] < 0) continue;
        if (col[j] >= 0) {
          if (col[j] <= col[i]) trip.emplace_back(col[i], col[j], v);
        } else {
          b[col[i]] -= v * tv(j);
        }
      }
  }
  Eigen::SparseMatrix<double> A(nf, nf);
  A.setFromTriplets(trip.begin(), trip.end());  // lower triangle; duplicates summed
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower> ldlt(A);
  if (ldlt.info() != Eigen::Success) return false;
  const Eigen::VectorXd xf = ldlt.solve(b);
  if (ldlt.info() != Eigen::Success || !xf.allFinite()) return false;
  for (std::size_t p = 0; p < n; ++p) x[p] = col[p] >= 0 ? xf[col[p]] : tv(p);
  return true;
}

// a_k = G_k Σ_{j∈W_k} s_j I_j (eq. 7.8 with the fitted s), per pixel p from
// the window centred at p clamped to the interior.
std::vector<double> a_vectors(const Level& lv, const std::vector<double>& s) {
  const int w = lv.w, h = lv.h, r = lv.r;
  std::vector<double> a(3 * lv.n());
  parallel_for(lv.n(), kGrain, [&](std::size_t b, std::size_t e) {
    for (std::size_t p = b; p < e; ++p) {
      const int ci = std::clamp(int(p / w), r, h - 1 - r), cj = std::clamp(int(p % w), r, w - 1 - r);
      double m[3] = {0, 0, 0};
      for (int qi = ci - r; qi <= ci + r; ++qi)
        for (int qj = cj - r; qj <= cj + r; ++qj) {
          const std::size_t q = std::size_t(qi) * w + qj;
          for (int k = 0; k < 3; ++k) m[k] += s[q] * lv.I[3 * q + k];
        }
      const double* G = &lv.G[9 * (std::size_t(ci) * w + cj)];
      for (int k = 0; k < 3; ++k) a[3 * p + k] = dot3(G + 3 * k, m);
    }
  });
  return a;
}

// s↑ = a↑·I (§4 "Upsampling"): the coarse a-vectors, bilinear at the fine
// pixel's centre (coarse pixel q covers fine pixels 2q, 2q+1 per axis:
// u = (j + ½)/f − ½ with f = 2^levels), dotted with the fine colours.
void upsample_a(const std::vector<double>& a, int cw, int ch_, int factor, const Level& fine, double* s) {
  const int w = fine.w;
  parallel_for(fine.n(), kGrain, [&](std::size_t b, std::size_t e) {
    for (std::size_t p = b; p < e; ++p) {
      const int i = int(p / w), j = int(p % w);
      const double u = (j + 0.5) / factor - 0.5, v = (i + 0.5) / factor - 0.5;
      const double uc = std::clamp(u, 0.0, double(cw - 1)), vc = std::clamp(v, 0.0, double(ch_ - 1));
      const int j0 = std::min(int(uc), cw - 1), i0 = std::min(int(vc), ch_ - 1);
      const int j1 = std::min(j0 + 1, cw - 1), i1 = std::min(i0 + 1, ch_ - 1);
      const double fx = uc - j0, fy = vc - i0;
      const double* a00 = &a[3 * (std::size_t(i0) * cw + j0)];
      const double* a01 = &a[3 * (std::size_t(i0) * cw + j1)];
      const double* a10 = &a[3 * (std::size_t(i1) * cw + j0)];
      const double* a11 = &a[3 * (std::size_t(i1) * cw + j1)];
      double av[3];
      for (int k = 0; k < 3; ++k)
        av[k] = (1 - fy) * ((1 - fx) * a00[k] + fx * a01[k]) + fy * ((1 - fx) * a10[k] + fx * a11[k]);
      s[p] = dot3(av, &fine.I[3 * p]);
    }
  });
}

// A constant-reflectance group keeps only its pixels of the group's
// material: under white light one reflectance has one chromaticity c =
// I/ΣI (eq. 7.2), so pixels whose c is farther than kTrimChroma (L1) from
// the group's per-channel median c, or too dark to tell, lie on another
// material (a stroke that strayed over an edge) and would pull s towards
// the two materials' colour ratio.
constexpr double kTrimChroma = 0.06;
void trim_to_material(const Level& lv, std::vector<std::uint32_t>& px) {
  if (px.size() < 3) return;
  std::vector<std::array<double, 3>> c(px.size());
  std::array<std::vector<double>, 3> ch;
  for (std::size_t k = 0; k < px.size(); ++k) {
    const double* I = &lv.I[3 * px[k]];
    const double sum = I[0] + I[1] + I[2];
    for (int q = 0; q < 3; ++q) {
      c[k][q] = sum > 0 ? I[q] / sum : -1.0;
      if (sum >= 0.005) ch[q].push_back(c[k][q]);
    }
  }
  if (ch[0].empty()) return;
  double med[3];
  for (int q = 0; q < 3; ++q) {
    auto mid = ch[q].begin() + std::ptrdiff_t(ch[q].size() / 2);
    std::nth_element(ch[q].begin(), mid, ch[q].end());
    med[q] = *mid;
  }
  std::size_t out = 0;
  for (std::size_t k = 0; k < px.size(); ++k) {
    const double d = std::fabs(c[k][0] - med[0]) + std::fabs(c[k][1] - med[1]) + std::fabs(c[k][2] - med[2]);
    if (d <= kTrimChroma) px[out++] = px[k];
  }
  px.resize(out);
}

struct UnionFind {
  std::vector<std::uint32_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void join(std::uint32_t a, std::uint32_t b) {
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

constexpr double kDarkSum = 0.005;  // ΣI (linear) below: too dark to carry a colour (≈ 5/255 in sRGB)
constexpr double kMinPartFraction = 0.005;
constexpr std::size_t kMinPartPixels = 64;

}  // namespace

struct IntrinsicSolver::Impl {
  IntrinsicOptions opt;
  std::vector<Level> levels;  // [0] full size
  std::vector<float> linear;  // the input, linear RGB
  double matrix_seconds = 0;
};

IntrinsicSolver::IntrinsicSolver() : impl_(std::make_unique<Impl>()) {}
IntrinsicSolver::~IntrinsicSolver() = default;
IntrinsicSolver::IntrinsicSolver(IntrinsicSolver&&) noexcept = default;
IntrinsicSolver& IntrinsicSolver::operator=(IntrinsicSolver&&) noexcept = default;

Status IntrinsicSolver::set_image(const Image& image, const IntrinsicOptions& o) {
  impl_->levels.clear();
  if (image.width <= 0 || image.height <= 0 || image.rgb.size() != 3 * std::size_t(image.width) * image.height)
    return make_error(ErrorCode::Argument, "intrinsic: empty image, or its pixels do not match its size");
  if (o.window < 3 || o.window > 15 || o.window % 2 == 0)
    return make_error(ErrorCode::Argument, "intrinsic: window must be odd, 3 to 15 (got " +
                                               std::to_string(o.window) + ")");
  if (!(o.epsilon > 0) || !std::isfinite(o.epsilon) || !(o.weight >= 0) || !std::isfinite(o.weight) ||
      o.levels < 0 || o.levels > kMaxLevels || !(o.tolerance > 0) || o.max_iterations < 1 ||
      !(o.min_illumination > 0))
    return make_error(ErrorCode::Argument,
                      "intrinsic: epsilon and tolerance must be > 0, weight >= 0, levels 0 to 6, "
                      "max_iterations >= 1, min_illumination > 0");
  const std::size_t n = std::size_t(image.width) * image.height;
  if (n > kMaxPixels)
    return make_error(ErrorCode::Limit, "intrinsic: the image has more than 2^26 pixels");
  if (image.width < o.window || image.height < o.window)
    return make_error(ErrorCode::Argument, "intrinsic: the image is smaller than one window");
  const std::size_t span = 2 * std::size_t(o.window) - 1;
  // L (span² doubles per pixel) at all levels: 4/3 of the first.
  const double bytes = double(n) * (double(span * span) + 9 + 3 + 16) * 8 * 4 / 3;
  if (bytes > 16e9)
    return make_error(ErrorCode::Memory, "intrinsic: the matrices would need " + message_number(bytes / 1e9) +
                                             " GB; use a smaller window or image");
  for (float v : image.rgb)
    if (!std::isfinite(v) || v < 0)
      return make_error(ErrorCode::Invalid, "intrinsic: the image has a negative or non-finite value");
  const auto t0 = Clock::now();
  ThreadCountScope threads(o.threads);
  try {
    impl_->opt = o;
    impl_->linear.resize(image.rgb.size());
    for (std::size_t k = 0; k < image.rgb.size(); ++k)
      impl_->linear[k] = o.linear_input ? image.rgb[k] : srgb_to_linear(image.rgb[k]);
    int nlev = o.levels;
    if (nlev == 0) {
      nlev = 1;
      int side = std::min(image.width, image.height);
      while (nlev < kMaxLevels && side / 2 >= kMinAutoSide) side /= 2, ++nlev;
    }
    Level base;
    base.w = image.width;
    base.h = image.height;
    base.r = o.window / 2;
    base.span = int(span);
    base.I.assign(impl_->linear.begin(), impl_->linear.end());
    impl_->levels.push_back(std::move(base));
    for (int l = 1; l < nlev; ++l) {
      Level& f = impl_->levels.back();
      if (std::min(f.w, f.h) / 2 < 2 * o.window) break;  // too small to hold windows
      Level c = downsample(f);
      impl_->levels.push_back(std::move(c));
    }
    for (Level& lv : impl_->levels) build_windows(lv, o.epsilon);
    if (impl_->levels.back().n() <= o.direct_max_pixels) build_explicit(impl_->levels.back());
  } catch (const std::bad_alloc&) {
    impl_->levels.clear();
    return make_error(ErrorCode::Memory, "intrinsic: out of memory building the matrices");
  }
  impl_->matrix_seconds = seconds_since(t0);
  return {};
}

Result<Intrinsic> IntrinsicSolver::solve(const StrokeSet& strokes) {
  if (impl_->levels.empty()) return make_error(ErrorCode::Argument, "intrinsic: no image set");
  auto cov = cover_strokes(strokes, impl_->levels[0].w, impl_->levels[0].h);
  if (!cov) return cov.error();
  return solve(strokes, cov.value());
}

Result<Intrinsic> IntrinsicSolver::solve(const StrokeSet& strokes, const StrokeCoverage& coverage) {
  if (impl_->levels.empty()) return make_error(ErrorCode::Argument, "intrinsic: no image set");
  const IntrinsicOptions& o = impl_->opt;
  const Level& fine = impl_->levels[0];
  const std::size_t n = fine.n();
  if (coverage.pixels.size() != strokes.groups.size())
    return make_error(ErrorCode::Argument, "intrinsic: the coverage does not match the strokes' groups");
  const auto t0 = Clock::now();
  ThreadCountScope threads(o.threads);
  Intrinsic out;
  out.width = fine.w;
  out.height = fine.h;
  out.channels = o.colored ? 3 : 1;
  out.linear = o.linear_input;
  IntrinsicStats& st = out.stats;
  st.matrix_seconds = impl_->matrix_seconds;
  // Structural non-zeros of L: row p couples the pixels of the windows
  // containing p.
  for (int i = 0; i < fine.h; ++i)
    for (int j = 0; j < fine.w; ++j) {
      const int r = fine.r;
      const auto extent = [r](int x, int size) {
        const int c0 = std::max(x - r, r), c1 = std::min(x + r, size - 1 - r);
        return c1 < c0 ? 0 : (c1 + r) - (c0 - r) + 1;
      };
      st.nonzeros += std::size_t(extent(i, fine.h)) * std::size_t(extent(j, fine.w));
    }

  // Strokes outside: no point of a stroke's brush within the canvas.
  for (const Stroke& s : strokes.strokes) {
    bool inside = false;
    const double hw = s.width / 2;
    for (const auto& pl : s.polylines)
      for (const Vec2& p : pl)
        inside |= p.x >= -hw && p.y >= -hw && p.x <= strokes.width + hw && p.y <= strokes.height + hw;
    for (const auto& pg : s.fill_polygons)
      for (const Vec2& p : pg) inside |= p.x >= 0 && p.y >= 0 && p.x <= strokes.width && p.y <= strokes.height;
    st.strokes_outside += !inside;
  }

  // Level-0 constraints.
  Constraints c0;
  c0.fixed.assign(n, 0);
  c0.value.assign(3 * n, 0.0);
  std::vector<int> fixed_count(n, 0);
  for (std::size_t g = 0; g < strokes.groups.size(); ++g) {
    const StrokeGroup& sg = strokes.groups[g];
    const auto& px = coverage.pixels[g];
    for (std::uint32_t p : px)
      if (p >= n) return make_error(ErrorCode::Argument, "intrinsic: the coverage is not for this image's size");
    if (sg.kind == StrokeKind::FixedIllumination) {
      for (std::uint32_t p : px) {
        c0.fixed[p] = 1;
        ++fixed_count[p];
        for (int k = 0; k < 3; ++k) c0.value[3 * p + k] += std::max(0.0f, sg.value[k]);
      }
    } else if (!px.empty()) {
      Group gr;
      gr.kind = sg.kind;
      gr.px = px;
      if (sg.kind == StrokeKind::ConstantReflectance && o.trim_reflectance && !o.colored)
        trim_to_material(fine, gr.px);
      (sg.kind == StrokeKind::ConstantReflectance ? st.reflectance_pixels : st.illumination_pixels) += gr.px.size();
      c0.groups.push_back(std::move(gr));
    }
  }
  for (std::size_t p = 0; p < n; ++p) {
    if (fixed_count[p] > 1)
      for (int k = 0; k < 3; ++k) c0.value[3 * p + k] /= fixed_count[p];
    st.fixed_pixels += c0.fixed[p];
  }

  // Parts with no fixed pixel. L couples every pixel to its windows' pixels
  // through their colours (L_pq = δ_pq − I_pᵀG_kI_q summed over windows), so
  // it propagates illumination across any non-black neighbourhood, a
  // reflectance edge included (the two colours span the window's plane);
  // it stops only where I ≈ 0, which fits any a. A part is therefore a
  // 4-connected region of non-dark pixels (ΣI ≥ kDarkSum), joined also by
  // every reflectance or illumination group; one of at least
  // max(kMinPartPixels, kMinPartFraction·n) pixels with no fixed pixel gets
  // s = 1 at its brightest pixel (what the thesis' user does first, §5
  // "User Interactions": "each component needs a fixed stroke"), and is
  // reported.
  {
    const double* I = fine.I.data();
    std::vector<std::uint8_t> dark(n);
    for (std::size_t p = 0; p < n; ++p) dark[p] = I[3 * p] + I[3 * p + 1] + I[3 * p + 2] < kDarkSum;
    auto near = [&](std::size_t a, std::size_t b) { return !dark[a] && !dark[b]; };
    UnionFind uf(n);
    for (int i = 0; i < fine.h; ++i)
      for (int j = 0; j < fine.w; ++j) {
        const std::size_t p = std::size_t(i) * fine.w + j;
        if (j + 1 < fine.w && near(p, p + 1)) uf.join(std::uint32_t(p), std::uint32_t(p + 1));
        if (i + 1 < fine.h && near(p, p + fine.w)) uf.join(std::uint32_t(p), std::uint32_t(p + fine.w));
      }
    for (const Group& g : c0.groups)
      for (std::size_t k = 1; k < g.px.size(); ++k) uf.join(g.px[0], g.px[k]);
    std::vector<std::uint32_t> size(n, 0), brightest(n, 0);
    std::vector<std::uint8_t> has_fixed(n, 0);
    for (std::size_t p = 0; p < n; ++p) {
      if (dark[p]) continue;
      const std::uint32_t root = uf.find(std::uint32_t(p));
      if (size[root]++ == 0) brightest[root] = std::uint32_t(p);
      const auto lum = [&](std::size_t q) { return 0.2126 * I[3 * q] + 0.7152 * I[3 * q + 1] + 0.0722 * I[3 * q + 2]; };
      if (lum(p) > lum(brightest[root])) brightest[root] = std::uint32_t(p);
      has_fixed[root] |= c0.fixed[p];
    }
    const std::size_t min_size = std::max<std::size_t>(kMinPartPixels, std::size_t(kMinPartFraction * double(n)));
    for (std::size_t p = 0; p < n; ++p) {
      if (uf.parent[p] != p || has_fixed[p] || size[p] < min_size) continue;
      const std::uint32_t b = brightest[p];
      c0.fixed[b] = 1;
      for (int k = 0; k < 3; ++k) c0.value[3 * b + k] = 1.0;
      st.unconstrained.emplace_back(b, size[p]);
    }
  }

  // The constraints at every level.
  const int nlev = int(impl_->levels.size());
  std::vector<Constraints> cons(nlev);
  cons[0] = std::move(c0);
  for (int l = 1; l < nlev; ++l) cons[l] = coarsen(cons[l - 1], impl_->levels[l - 1].up, impl_->levels[l].n());
  st.levels = nlev;
  st.iterations.assign(nlev, 0);

  // Coarse to fine, per channel.
  const int nch = o.colored ? 3 : 1;
  out.illumination.assign(std::size_t(nch) * n, 0.0f);
  std::vector<std::vector<double>> prev_a(nch);  // the last level's a-vectors, per channel
  std::vector<std::vector<double>> sol(nch);
  CgWork work;
  work.reserve(n);
  try {
    for (int l = nlev - 1; l >= 0; --l) {
      const Level& lv = impl_->levels[l];
      for (int c = 0; c < nch; ++c) {
        const int ch = o.colored ? c : -1;
        Operator op;
        op.init(lv, cons[l], ch, o.weight);
        std::vector<double> x(lv.n(), 0.0);
        if (l + 1 < nlev) {
          const Level& cl = impl_->levels[l + 1];
          upsample_a(prev_a[c], cl.w, cl.h, 2, lv, x.data());
        } else {
          // Start: the mean fixed value, for lack of anything better.
          double sum = 0;
          std::size_t cnt = 0;
          for (std::size_t p = 0; p < lv.n(); ++p)
            if (cons[l].fixed[p]) sum += cons[l].value[3 * p + (ch < 0 ? 0 : ch)], ++cnt;
          std::fill(x.begin(), x.end(), cnt ? sum / double(cnt) : 1.0);
        }
        double res = 0;
        int it = 0;
        const bool coarsest = l == nlev - 1;
        if (!(coarsest && !lv.L.empty() && solve_direct(op, cons[l], ch, x)))
          it = solve_cg(op, cons[l], ch, x, o.tolerance, coarsest ? o.max_iterations : o.refine_iterations, &res, work);
        st.iterations[l] += it;
        if (l == 0) st.residual = std::max(st.residual, res);
        if (l > 0) prev_a[c] = a_vectors(lv, x);
        sol[c] = std::move(x);
      }
      if (o.on_level) {
        std::vector<float> full(std::size_t(nch) * n);
        std::vector<double> s(n);
        for (int c = 0; c < nch; ++c) {
          if (l == 0) {
            for (std::size_t p = 0; p < n; ++p) s[p] = sol[c][p];
          } else {
            upsample_a(prev_a[c], lv.w, lv.h, 1 << l, fine, s.data());
          }
          for (std::size_t p = 0; p < n; ++p) full[nch * p + c] = float(std::max(0.0, s[p]));
        }
        o.on_level(l, full);
      }
    }
  } catch (const std::bad_alloc&) {
    return make_error(ErrorCode::Memory, "intrinsic: out of memory in the solve");
  }
  for (std::size_t p = 0; p < n; ++p)
    for (int c = 0; c < nch; ++c) out.illumination[nch * p + c] = float(std::max(0.0, sol[c][p]));

  // R = I / s (§5), guarded.
  out.reflectance.width = fine.w;
  out.reflectance.height = fine.h;
  out.reflectance.rgb.resize(3 * n);
  const float smin = float(o.min_illumination);
  for (std::size_t p = 0; p < n; ++p)
    for (int k = 0; k < 3; ++k) {
      const float I = impl_->linear[3 * p + k];
      const float s = std::max(out.illumination[nch * p + (nch == 3 ? k : 0)], smin);
      const float R = I > 0 ? I / s : 0.0f;
      out.reflectance.rgb[3 * p + k] = o.linear_input ? R : linear_to_srgb(R);
    }
  st.solve_seconds = seconds_since(t0);
  return out;
}

Result<Intrinsic> decompose_intrinsic(const Image& image, const StrokeSet& strokes, const IntrinsicOptions& options) {
  IntrinsicSolver solver;
  if (Status s = solver.set_image(image, options); !s) return s.error();
  return solver.solve(strokes);
}

namespace {
// s at pixel p for colour channel k (a grey illumination serves every channel).
float illumination_at(const Intrinsic& d, std::size_t p, int k) {
  return d.illumination[std::size_t(d.channels) * p + std::size_t(d.channels == 3 ? k : 0)];
}
Image image_like(const Intrinsic& d) {
  Image im;
  im.width = d.width;
  im.height = d.height;
  im.rgb.resize(3 * std::size_t(d.width) * d.height);
  return im;
}
}  // namespace

Image illumination_image(const Intrinsic& d, bool linear) {
  Image im = image_like(d);
  for (std::size_t p = 0; p < im.rgb.size() / 3; ++p)
    for (int k = 0; k < 3; ++k) {
      const float s = illumination_at(d, p, k);
      im.rgb[3 * p + k] = linear ? s : linear_to_srgb(s);
    }
  return im;
}

Image relight(const Intrinsic& d, const RelightOptions& o) {
  Image im = image_like(d);
  for (std::size_t p = 0; p < im.rgb.size() / 3; ++p)
    for (int k = 0; k < 3; ++k) {
      float s = illumination_at(d, p, k);
      if (o.invert) s = 1.0f - s;
      s = std::max(0.0f, float(o.gain) * s * o.tint[k]);
      const float Re = d.reflectance.rgb[3 * p + k];
      const float R = d.linear ? Re : srgb_to_linear(Re);
      const float v = R * s;
      im.rgb[3 * p + k] = d.linear ? v : linear_to_srgb(v);
    }
  return im;
}

}  // namespace dcurves

namespace dcurves::detail {

void distribution_downsample(const std::vector<double>& rgb, int w, int h, std::vector<double>& coarse, int& cw,
                             int& ch, std::vector<std::uint32_t>& up) {
  Level f;
  f.w = w;
  f.h = h;
  f.I = rgb;
  Level c = downsample(f);
  coarse = std::move(c.I);
  cw = c.w;
  ch = c.h;
  up = std::move(f.up);
}

namespace {
Level windows_of(const std::vector<double>& rgb, int w, int h, int r, double eps) {
  Level lv;
  lv.w = w;
  lv.h = h;
  lv.r = r;
  lv.span = 4 * r + 1;
  lv.I = rgb;
  build_windows(lv, eps);
  return lv;
}
}  // namespace

std::vector<double> dense_matting_matrix(const std::vector<double>& rgb, int w, int h, int r, double eps) {
  Level lv = windows_of(rgb, w, h, r, eps);
  build_explicit(lv);
  const std::size_t n = lv.n(), s2 = std::size_t(lv.span) * lv.span;
  std::vector<double> A(n * n, 0.0);
  for (std::size_t p = 0; p < n; ++p)
    for (int dy = -2 * r; dy <= 2 * r; ++dy)
      for (int dx = -2 * r; dx <= 2 * r; ++dx) {
        const int qi = int(p / w) + dy, qj = int(p % w) + dx;
        if (qi < 0 || qi >= h || qj < 0 || qj >= w) continue;
        A[p * n + std::size_t(qi) * w + qj] = lv.L[s2 * p + std::size_t(dy + 2 * r) * lv.span + dx + 2 * r];
      }
  return A;
}

std::vector<double> matting_apply(const std::vector<double>& rgb, int w, int h, int r, double eps,
                                  const std::vector<double>& x) {
  Level lv = windows_of(rgb, w, h, r, eps);
  std::vector<double> y(lv.n());
  apply_L(lv, x.data(), y.data());
  return y;
}

std::vector<double> matting_diagonal(const std::vector<double>& rgb, int w, int h, int r, double eps) {
  Level lv = windows_of(rgb, w, h, r, eps);
  return lv.diagL;
}

}  // namespace dcurves::detail
