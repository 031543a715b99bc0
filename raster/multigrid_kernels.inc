// SPDX-License-Identifier: GPL-3.0-or-later
// Multigrid kernels (thesis ch. 3 §2.2.2). Every kernel is a loop over rows
// (the thread pool: fixed chunks of rows) with a branch-free inner loop over columns that
// GCC vectorizes. Fine level: borders use a ghost equal to the pixel itself,
// so u_q - u_p = 0 there (Neumann) and a_p = 1/n_p keeps the update an exact
// Gauss-Seidel step. Coarse levels: a ghost ring with zero weights.
//
// Included once per instruction set, with DCURVES_MG_ISA naming it:
// multigrid.cpp (0: the baseline of the build) and multigrid_avx2.cpp
// (1: AVX2 + FMA, under a target pragma); Multigrid picks one at run time
// (multigrid.h). Each inclusion defines the Multigrid member
// specializations <DCURVES_MG_ISA> and its own internal-linkage kernels.
#ifndef DCURVES_MG_ISA
#error "define DCURVES_MG_ISA before including multigrid_kernels.inc"
#endif

namespace dcurves::raster {

// The stopping rule (multigrid.h): the error of x_k + z_k is at most
// kZetaBound · max |z_k|, z_k = M r_k. Measured over every step of the 5
// peer files at 256–2048 px (bench/study_stopping, W-cycle): max 0.77
// (face.xml, 2048 px, step 3); 1.0 leaves 30 %.
static constexpr double kZetaBound = 1.0;
static constexpr int kMinSteps = 0;
// Coarse levels of at least this many cells are visited twice (W-cycle).
static constexpr std::size_t kWCycleMinCells = 2048;

namespace {
// Scales of the Galerkin sums P0ᵀ A P0. Edges between unknowns: 1/2, the
// bilinear-interpolation Galerkin scale for smooth errors. Leak edges, per
// level: level 1: the fixed pixel centres lie ~3/4 of a coarse cell from
// the coarse centre, which gives 2/3 to 1; 3/4 has the lowest ρ. Levels 2
// and 3 (cells of 4 and 8 px, about the width of a curve's pair of source
// lines, 2·3 px apart): 1 and 0.6. With 3/4 there too, fish.xml at 4096 px
// (gaps open between curve ends) takes 6 steps (ρ 0.26) instead of 4
// (0.19); 1 alone costs a step at 256–512 px, which 0.6 on level 3
// restores. Levels 4+: 3/4. Tuned on fish.xml (0.95 or 1.05 on level 2,
// 0.55 or 0.65 on level 3 lose a step at 512 or 4096 px); any positive
// scales keep the preconditioner SPD.
constexpr float kEdge = 0.5f;
constexpr float kLeakScale[4] = {0.75f, 1.0f, 0.6f, 0.75f};  // level 1, 2, 3, 4+
inline float leak_scale(std::size_t level) { return kLeakScale[std::min<std::size_t>(level, 4) - 1]; }
constexpr float kLeak = kLeakScale[0];
// b is the divergence of jumps on curves, a line density: restricted as the
// sum over the children / 2, which keeps the height of a step.
constexpr float kLine = 0.5f;
// Parallel regions only pay off above this many pixels.
constexpr std::size_t kParallelMin = 16384;

inline float free_mask(float a) { return a > 0.f ? 1.f : 0.f; }

// max(m, v) into m, from any thread.
void atomic_max(std::atomic<float>& m, float v) {
  float cur = m.load(std::memory_order_relaxed);
  while (v > cur && !m.compare_exchange_weak(cur, v, std::memory_order_relaxed)) {
  }
}
}  // namespace


namespace {
// Level 1 from the fine grid (the sums of build() with unit weights; the
// leak edges of a free pixel are its fixed in-grid neighbours). Writes we,
// ws, fb, the free marker idg = 1, and the temporaries leak, B, LD.
void first_level(const Grid& f, Multigrid::Level& c, bool fmg, Plane& leak, Plane* B, Plane* LD) {
  const int W = f.W, H = f.H, C = f.channels;
  // Per fine row of the children, column by column (branch-free), then
  // summed over the 2x2 children: fm = fixed marker (rows 2I-1 .. 2I+2,
  // one zero column each side, zero rows outside the grid); nl = free ·
  // (number of fixed in-grid neighbours); for the full-multigrid data
  // bs = free · b, ld = free · Σ_fixed neighbours u, vl = fixed · u (as
  // selects, not products: u and b may hold anything where not read).
  dcurves::parallel_for(std::size_t(c.H), row_grain(f.W), [&](std::size_t I0, std::size_t I1) {
    // Rows of W + 3 floats: fm[t][j + 1] for j = -1 .. W + 1, the others
    // [j] for j = 0 .. W + 1 (zero beyond W - 1), so the loop over the
    // aggregates reads every child unconditionally.
    const std::size_t Wz = std::size_t(W), P = Wz + 3;
    std::vector<float> buf((6 + (fmg ? 2 * 3 * std::size_t(C) : 0)) * P, 0.f);
    float* fm[4] = {buf.data(), buf.data() + P, buf.data() + 2 * P, buf.data() + 3 * P};
    float* nl[2] = {buf.data() + 4 * P, buf.data() + 5 * P};
    auto row_of = [&](int r, int kind, int ch) { return buf.data() + (6 + (r * 3 + kind) * C + ch) * P; };
    auto fixed_row = [&](int i, float* out) {
      out[0] = out[W + 1] = out[W + 2] = 0.f;
      if (i < 0 || i >= H) {
        std::fill(out + 1, out + W + 1, 0.f);
        return;
      }
      const float* a = f.a.data() + std::size_t(i) * W;
      for (int j = 0; j < W; ++j) out[j + 1] = a[j] == 0.f ? 1.f : 0.f;
    };
    for (std::size_t Iz = I0; Iz < I1; ++Iz) {
      const int I = int(Iz);
      for (int t = 0; t < 4; ++t) fixed_row(2 * I - 1 + t, fm[t]);
      const bool ex[2] = {2 * I < H, 2 * I + 1 < H};
      if (!ex[1]) {  // no second child row: its sums are 0
        std::fill(nl[1], nl[1] + W, 0.f);
        if (fmg)
          for (int kind = 0; kind < 3; ++kind)
            for (int ch = 0; ch < C; ++ch) std::fill_n(row_of(1, kind, ch), W, 0.f);
      }
      for (int r = 0; r < 2; ++r) {
        if (!ex[r]) continue;
        const float* __restrict Fu = fm[r] + 1;
        const float* __restrict F = fm[r + 1] + 1;
        const float* __restrict Fd = fm[r + 2] + 1;
        float* __restrict nlr = nl[r];
        for (int j = 0; j < W; ++j) nlr[j] = (1.f - F[j]) * ((Fu[j] + Fd[j]) + (F[j - 1] + F[j + 1]));
        if (!fmg) continue;
        const int i = 2 * I + r;
        for (int ch = 0; ch < C; ++ch) {
          const float* u = f.u[ch].data() + std::size_t(i) * W;
          const float* uu = i > 0 ? u - W : u;  // Fu = 0 where there is no row
          const float* ud = i < H - 1 ? u + W : u;
          const float* bb = f.b[ch].data() + std::size_t(i) * W;
          float* __restrict bs = row_of(r, 0, ch);
          float* __restrict ld = row_of(r, 1, ch);
          float* __restrict vl = row_of(r, 2, ch);
          // Interior columns: every load unconditional, so the loop
          // vectorizes; the border columns have no neighbour on one side.
          auto col = [&](int j, float vl0, float vr0) {
            const float sum = ((Fu[j] > 0.f ? uu[j] : 0.f) + (Fd[j] > 0.f ? ud[j] : 0.f)) +
                              ((F[j - 1] > 0.f ? vl0 : 0.f) + (F[j + 1] > 0.f ? vr0 : 0.f));
            const bool free = F[j] == 0.f;
            bs[j] = free ? bb[j] : 0.f;
            ld[j] = free ? sum : 0.f;
            vl[j] = free ? 0.f : u[j];
          };
          col(0, 0.f, W > 1 ? u[1] : 0.f);
          for (int j = 1; j < W - 1; ++j) {
            const float vu = uu[j], vd = ud[j], vc = u[j], vl0 = u[j - 1], vr0 = u[j + 1], vb = bb[j];
            const float sum = ((Fu[j] > 0.f ? vu : 0.f) + (Fd[j] > 0.f ? vd : 0.f)) +
                              ((F[j - 1] > 0.f ? vl0 : 0.f) + (F[j + 1] > 0.f ? vr0 : 0.f));
            const bool free = F[j] == 0.f;
            bs[j] = free ? vb : 0.f;
            ld[j] = free ? sum : 0.f;
            vl[j] = free ? 0.f : vc;
          }
          if (W > 1) col(W - 1, u[W - 2], 0.f);
        }
      }
      // Children (2I+r, 2J+dj). East edge of the aggregate: children
      // (r, 2J+1) and pixels (2I+r, 2J+2) free; south: (1, 2J+dj) and
      // (2I+2, 2J+dj) free. Rows outside the grid have fm = 0 but do not
      // exist, hence ex[].
      const float* F0 = fm[1] + 1;
      const float* F1 = fm[2] + 1;
      const float* F2 = fm[3] + 1;
      const float e1 = ex[1] ? 1.f : 0.f;
      const float s2 = 2 * I + 2 < H ? 1.f : 0.f;
      const float* n0 = nl[0];
      const float* n1 = nl[1];
      float* we = c.we.data() + std::size_t(I + 1) * c.S + 1;
      float* ws = c.ws.data() + std::size_t(I + 1) * c.S + 1;
      float* lkq = leak.data() + std::size_t(I + 1) * c.S + 1;
      float* idg = c.idg.data() + std::size_t(I + 1) * c.S + 1;
      const int Wc = c.W;
      // A child column 2J+1 = W (odd W) is outside: its markers read 0 as
      // "fixed", which `two` removes from the free count.
      for (int J = 0; J < Wc; ++J) {
        const int j0 = 2 * J;
        const float two = j0 + 1 < W ? 1.f : 0.f;
        const float east = j0 + 2 < W ? 1.f : 0.f;
        const float f00 = 1.f - F0[j0], f01 = two * (1.f - F0[j0 + 1]);
        const float f10 = e1 * (1.f - F1[j0]), f11 = e1 * two * (1.f - F1[j0 + 1]);
        const float nfree = (f00 + f01) + (f10 + f11);
        const float lk = (n0[j0] + n0[j0 + 1]) + e1 * (n1[j0] + n1[j0 + 1]);
        we[J] = kEdge * (east * (f01 * (1.f - F0[j0 + 2]) + f11 * (1.f - F1[j0 + 2])));
        ws[J] = kEdge * (s2 * (f10 * (1.f - F2[j0]) + f11 * (1.f - F2[j0 + 1])));
        lkq[J] = nfree > 0.f ? kLeak * lk : 0.f;
        idg[J] = nfree > 0.f ? 1.f : 0.f;
      }
      if (fmg)
        for (int ch = 0; ch < C; ++ch) {
          const float *b0 = row_of(0, 0, ch), *l0 = row_of(0, 1, ch), *v0 = row_of(0, 2, ch);
          const float *b1 = row_of(1, 0, ch), *l1 = row_of(1, 1, ch), *v1 = row_of(1, 2, ch);
          float* Bq = B[ch].data() + std::size_t(I + 1) * c.S + 1;
          float* LDq = LD[ch].data() + std::size_t(I + 1) * c.S + 1;
          float* fbq = c.fb[ch].data() + std::size_t(I + 1) * c.S + 1;
          for (int J = 0; J < Wc; ++J) {
            const int j0 = 2 * J;
            const float two = j0 + 1 < W ? 1.f : 0.f;
            const float f00 = 1.f - F0[j0], f01 = two * (1.f - F0[j0 + 1]);
            const float f10 = e1 * (1.f - F1[j0]), f11 = e1 * two * (1.f - F1[j0 + 1]);
            const float nfree = (f00 + f01) + (f10 + f11);
            const float nall = (1.f + two) * (1.f + e1);
            const float bs = (b0[j0] + b0[j0 + 1]) + e1 * (b1[j0] + b1[j0 + 1]);
            const float ld = (l0[j0] + l0[j0 + 1]) + e1 * (l1[j0] + l1[j0 + 1]);
            const float val = (v0[j0] + v0[j0 + 1]) + e1 * (v1[j0] + v1[j0 + 1]);
            Bq[J] = kLine * bs;
            LDq[J] = kLeak * ld;
            fbq[J] = nfree > 0.f ? kLine * bs - kLeak * ld : val / std::max(nall - nfree, 1.f);
          }
        }
    }
  }, f.size() > kParallelMin ? 0 : 1);
}
}  // namespace

// Level l+1 from level l. Cell sums over the 2x2 children (those inside):
//   leak' = s Σ_free leak,   w'_PQ = kEdge Σ_{free-free child edges} w,
// s = leak_scale(l+1), and, for the full-multigrid problems, B' = kLine
// Σ_free B (restricted b) and LD' = s Σ_free LD (leak-weighted Dirichlet
// values): the coarse right-hand side is B' - LD', so a constant Dirichlet
// value is reproduced.
template <>
void Multigrid::build_isa<DCURVES_MG_ISA>(bool fmg_data) {
  const Grid& f = fine_;
  const int C = f.channels;
  nfixed_ = 0;
  for (float a : f.a) nfixed_ += a == 0.f;
  // Per-level temporaries of the cells of the finer level (leak, B, LD)
  // and of the level being built (nleak, nB, nLD), on big_alloc() (one
  // fault per 2 MiB, not zeroed: only the cells inside a level are written
  // and read), released at the end: the CG work sets that solve() then
  // allocates take their place, so the peak does not grow.
  Plane& leak = tmp_[0];
  Plane& nleak = tmp_[1];
  Plane* B = tmp_ + 2;
  Plane* nB = tmp_ + 5;
  Plane* LD = tmp_ + 8;
  Plane* nLD = tmp_ + 11;
  int Wf = f.W, Hf = f.H;
  std::size_t l = 0;
  while (Wf > 1 || Hf > 1) {
    if (coarse_.size() < l + 1) coarse_.emplace_back();
    Level& c = coarse_[l];
    const Level* p = l ? &coarse_[l - 1] : nullptr;
    c.W = (Wf + 1) / 2;
    c.H = (Hf + 1) / 2;
    c.S = c.W + 2;
    const std::size_t n = std::size_t(c.S) * (c.H + 2);
    // Every cell inside is written below; the ghost ring is zeroed here.
    auto ghosts0 = [&](Plane& v) {
      std::fill_n(v.data(), c.S, 0.f);
      std::fill_n(v.data() + std::size_t(c.H + 1) * c.S, c.S, 0.f);
      for (int I = 1; I <= c.H; ++I) v[std::size_t(I) * c.S] = v[std::size_t(I) * c.S + c.W + 1] = 0.f;
    };
    for (int ch = 0; ch < 3; ++ch) {
      c.fb[ch].resize(ch < C && fmg_data ? n : 0);
      if (ch < C && fmg_data) ghosts0(c.fb[ch]);
      nB[ch].resize(fmg_data ? n : 0);
      nLD[ch].resize(fmg_data ? n : 0);
    }
    for (Plane* v : {&c.idg, &c.dg, &c.we, &c.ws}) {
      v->resize(n);
      ghosts0(*v);
    }
    nleak.resize(n);
    // Cell (i, j) of the finer level: free?, its index, its east/south weight.
    auto fidx = [&](int i, int j) { return std::size_t(i + 1) * p->S + j + 1; };
    auto ffree = [&](int i, int j) { return p->dg[fidx(i, j)] > 0.f; };
    auto fwe = [&](int i, int j) { return p->we[fidx(i, j)]; };
    auto fws = [&](int i, int j) { return p->ws[fidx(i, j)]; };
    const float sl = leak_scale(l + 1);
    if (!p) first_level(f, c, fmg_data, nleak, nB, nLD);
    if (p) parallel_rows(c.H, row_grain(c.W), n > kParallelMin, [&](int I) {
      for (int J = 0; J < c.W; ++J) {
        const std::size_t q = std::size_t(I + 1) * c.S + J + 1;
        int nfree = 0, nfix = 0;
        float lk = 0, bs[3] = {0, 0, 0}, ld[3] = {0, 0, 0}, val[3] = {0, 0, 0};
        for (int i = 2 * I; i < std::min(2 * I + 2, Hf); ++i) {
          for (int j = 2 * J; j < std::min(2 * J + 2, Wf); ++j) {
            const std::size_t k = fidx(i, j);
            if (!ffree(i, j)) {
              ++nfix;
              if (fmg_data)
                for (int ch = 0; ch < C; ++ch) val[ch] += p->fb[ch][k];
              continue;
            }
            ++nfree;
            lk += leak[k];
            if (fmg_data)
              for (int ch = 0; ch < C; ++ch) {
                bs[ch] += B[ch][k];
                ld[ch] += LD[ch][k];
              }
          }
        }
        float we = 0, ws = 0;
        if (2 * J + 2 < Wf)
          for (int i = 2 * I; i < std::min(2 * I + 2, Hf); ++i)
            if (ffree(i, 2 * J + 1) && ffree(i, 2 * J + 2)) we += fwe(i, 2 * J + 1);
        if (2 * I + 2 < Hf)
          for (int j = 2 * J; j < std::min(2 * J + 2, Wf); ++j)
            if (ffree(2 * I + 1, j) && ffree(2 * I + 2, j)) ws += fws(2 * I + 1, j);
        c.we[q] = kEdge * we;
        c.ws[q] = kEdge * ws;
        nleak[q] = nfree ? sl * lk : 0.f;
        c.idg[q] = nfree ? 1.f : 0.f;  // free marker until the diagonal is known
        if (fmg_data)
          for (int ch = 0; ch < C; ++ch) {
            nB[ch][q] = kLine * bs[ch];
            nLD[ch][q] = sl * ld[ch];
            c.fb[ch][q] = nfree ? kLine * bs[ch] - sl * ld[ch] : val[ch] / float(nfix);
          }
      }
    });
    parallel_rows(c.H, row_grain(c.W), n > kParallelMin, [&](int I) {
      const std::size_t o = std::size_t(I + 1) * c.S + 1;
      const float *lk = nleak.data() + o, *we = c.we.data() + o, *ws = c.ws.data() + o;
      float *dg = c.dg.data() + o, *idg = c.idg.data() + o;
      for (int J = 0; J < c.W; ++J) {
        const float d = lk[J] + we[J] + we[J - 1] + ws[J] + ws[J - c.S];
        const bool fr = idg[J] != 0.f;  // the free marker, until here
        dg[J] = fr ? d : 0.f;
        // A free cell without any coupling (a 1x1 level of a grid without
        // fixed pixels) is singular: it gets no correction.
        idg[J] = fr && d > 0.f ? 1.f / d : 0.f;
      }
    });
    std::swap(leak, nleak);
    for (int ch = 0; ch < 3; ++ch) {
      std::swap(B[ch], nB[ch]);
      std::swap(LD[ch], nLD[ch]);
    }
    Wf = c.W;
    Hf = c.H;
    ++l;
  }
  coarse_.resize(l);
  fmg_ready_ = fmg_data;
  for (Plane& t : tmp_) Plane().swap(t);
}

namespace {
// Fine level, row i of a channel: out[j] = b - Σ(u_q - u_p) at free pixels,
// 0 at fixed ones (ghost = pixel at the border).
void fine_residual_row(const Grid& g, const float* u0, const float* b0, int i, float* out) {
  const int W = g.W, H = g.H;
  const std::size_t o = std::size_t(i) * W;
  const float* u = u0 + o;
  const float* up = i > 0 ? u - W : u;
  const float* dn = i < H - 1 ? u + W : u;
  const float* b = b0 + o;
  const float* a = g.a.data() + o;
  if (W == 1) {
    out[0] = free_mask(a[0]) * (b[0] - (up[0] + dn[0] - 2.f * u[0]));
    return;
  }
  out[0] = free_mask(a[0]) * (b[0] - (up[0] + dn[0] + u[1] - 3.f * u[0]));
  for (int j = 1; j < W - 1; ++j)
    out[j] = free_mask(a[j]) * (b[j] - (up[j] + dn[j] + u[j - 1] + u[j + 1] - 4.f * u[j]));
  const int j = W - 1;
  out[j] = free_mask(a[j]) * (b[j] - (up[j] + dn[j] + u[j - 1] - 3.f * u[j]));
}

// Coarse level, row i: out[j] = b - (Σ w u_Q - D u_P) at free cells, else 0.
inline void coarse_residual_cols(const float* __restrict u, const float* __restrict b,
                                 const float* __restrict dg, const float* __restrict we,
                                 const float* __restrict ws, int S, int W, float* __restrict out) {
  const float* wn = ws - S;
  for (int j = 0; j < W; ++j) {
    const float au =
        we[j - 1] * u[j - 1] + we[j] * u[j + 1] + wn[j] * u[j - S] + ws[j] * u[j + S] - dg[j] * u[j];
    out[j] = dg[j] > 0.f ? b[j] - au : 0.f;
  }
}
void coarse_residual_row(const Multigrid::Level& g, const float* u0, const float* b0, int i, float* out) {
  const std::size_t o = std::size_t(i + 1) * g.S + 1;
  coarse_residual_cols(u0 + o, b0 + o, g.dg.data() + o, g.we.data() + o, g.ws.data() + o, g.S, g.W, out);
}

// Row restriction, the transpose of interp_row's column step: x[-1..Wf+1]
// (x[-1] = x[0]; x[Wf] = x[Wf-1] for even Wf, else 0; x[Wf+1] = 0).
void hrestrict(float* x, int Wf, int Wc, float* y) {
  x[-1] = x[0];
  x[Wf] = (Wf & 1) ? 0.f : x[Wf - 1];
  x[Wf + 1] = 0.f;
  for (int J = 0; J < Wc; ++J)
    y[J] = 0.75f * (x[2 * J] + x[2 * J + 1]) + 0.25f * (x[2 * J - 1] + x[2 * J + 2]);
}

// Bilinear (cell-centred) interpolation of coarse values cu (level c) at finer row i into
// out[0..W): weights 3/4 on the parent, 1/4 on the nearer neighbour, clamped
// at the border (Neumann). tp: scratch of c.W + 2 floats.
void interp_row(const Multigrid::Level& c, const float* cu, int i, int W, float* tp, float* out) {
  const int I = i >> 1;
  const int I2 = (i & 1) ? std::min(I + 1, c.H - 1) : std::max(I - 1, 0);
  const float* c0 = cu + std::size_t(I + 1) * c.S + 1;
  const float* c1 = cu + std::size_t(I2 + 1) * c.S + 1;
  for (int J = 0; J < c.W; ++J) tp[J + 1] = 0.75f * c0[J] + 0.25f * c1[J];
  tp[0] = tp[1];
  tp[c.W + 1] = tp[c.W];
  const int Jfull = W / 2;
  for (int J = 0; J < Jfull; ++J) {
    out[2 * J] = 0.75f * tp[J + 1] + 0.25f * tp[J];
    out[2 * J + 1] = 0.75f * tp[J + 1] + 0.25f * tp[J + 2];
  }
  if (W & 1) out[W - 1] = 0.75f * tp[Jfull + 1] + 0.25f * tp[Jfull];
}
}  // namespace

namespace {
// Interior columns j = j0, j0+2, ... < j1 of a fine half sweep. In place: a
// pixel of one colour only reads pixels of the other colour.
inline void rb_interior(float* u, const float* __restrict up, const float* __restrict dn,
                        const float* __restrict a, const float* __restrict b, int j0, int j1) {
  for (int j = j0; j < j1; j += 2)
    u[j] += a[j] * (up[j] + dn[j] + u[j - 1] + u[j + 1] - 4.f * u[j] - b[j]);
}

// Fine half sweep on row i over the pixels with (i + j) & 1 == color:
// u += a (Σ u_q - n u - b).
inline void relax_fine_row(const Grid& g, float* u0, const float* b0, int i, int color) {
  const int W = g.W, H = g.H;
  const std::size_t o = std::size_t(i) * W;
  const float* a = g.a.data() + o;
  const int s = (i + color) & 1;  // columns j with (j & 1) == s are updated
  float* u = u0 + o;
  const float* up = i > 0 ? u - W : u;
  const float* dn = i < H - 1 ? u + W : u;
  const float* b = b0 + o;
  if (W == 1) {
    if (s == 0) u[0] += a[0] * (up[0] + dn[0] - 2.f * u[0] - b[0]);
    return;
  }
  if (s == 0) u[0] += a[0] * (up[0] + dn[0] + u[1] - 3.f * u[0] - b[0]);
  rb_interior(u, up, dn, a, b, s ? 1 : 2, W - 1);
  const int j = W - 1;
  if ((j & 1) == s) u[j] += a[j] * (up[j] + dn[j] + u[j - 1] - 3.f * u[j] - b[j]);
}

// Runs f(t, s, i) for the stages s = 0..S-1 of a row pipeline over rows
// [0, H) (t: the thread's index in its team, for scratch): stage s at row i
// may read rows i-1..i+1 as left by stage s-1 (and by itself only the
// colour it does not write). Each thread takes a contiguous block of rows
// and runs row i's stage 0 with row i-1's stage 1, ...; the rows whose
// dependencies reach a neighbouring block run after a barrier per stage.
template <class F>
void pipeline(int H, int S, bool par, F&& f) {
  dcurves::parallel_region(par ? 0 : 1, [&](int t, int nt, dcurves::Barrier& bar) {
    const int i0 = int(std::int64_t(H) * t / nt), i1 = int(std::int64_t(H) * (t + 1) / nt);
    auto deferred = [&](int s, int r) { return (i0 > 0 && r - s < i0) || (i1 < H && r + s > i1 - 1); };
    for (int i = i0; i < i1 + S - 1; ++i)
      for (int s = 0; s < S; ++s) {
        const int r = i - s;
        if (r >= i0 && r < i1 && !deferred(s, r)) f(t, s, r);
      }
    for (int s = 1; s < S; ++s) {
      bar.wait();
      for (int r = i0; r < i1; ++r)
        if (deferred(s, r)) f(t, s, r);
    }
  });
}
}  // namespace

namespace {
// Coarse half sweep on the columns j = s, s+2, ... < W of a row:
// u = (Σ w u_Q - b) / D at free cells (fixed cells keep u).
inline void coarse_rb_row(float* u, const float* __restrict un, const float* __restrict us,
                          const float* __restrict b, const float* __restrict idg,
                          const float* __restrict we, const float* __restrict ws,
                          const float* __restrict wn, int s, int W) {
  for (int j = s; j < W; j += 2) {
    const float v = idg[j] * (we[j - 1] * u[j - 1] + we[j] * u[j + 1] + wn[j] * un[j] + ws[j] * us[j] - b[j]);
    u[j] = idg[j] > 0.f ? v : u[j];
  }
}

// (A x)_p = Σ_q (x_q - x_p) at free pixels of fine row i, 0 at fixed ones.
inline void apply_row(const Grid& g, const float* x0, int i, float* __restrict out) {
  const int W = g.W, H = g.H;
  const std::size_t o = std::size_t(i) * W;
  const float* __restrict x = x0 + o;
  const float* __restrict up = i > 0 ? x - W : x;
  const float* __restrict dn = i < H - 1 ? x + W : x;
  const float* __restrict a = g.a.data() + o;
  if (W == 1) {
    out[0] = free_mask(a[0]) * (up[0] + dn[0] - 2.f * x[0]);
    return;
  }
  out[0] = free_mask(a[0]) * (up[0] + dn[0] + x[1] - 3.f * x[0]);
  for (int j = 1; j < W - 1; ++j)
    out[j] = free_mask(a[j]) * (up[j] + dn[j] + x[j - 1] + x[j + 1] - 4.f * x[j]);
  out[W - 1] = free_mask(a[W - 1]) * (up[W - 1] + dn[W - 1] + x[W - 2] - 3.f * x[W - 1]);
}

// One CG update of a row: x += α p, r -= α ap; then z = -a r on the red
// columns (j & 1 == c0), 0 on the black ones. Returns max |α p|.
float cg_update_row(float* __restrict x, float* __restrict r, float* __restrict z,
                    const float* __restrict p, const float* __restrict ap, const float* __restrict a,
                    float alpha, int c0, int W) {
  float m = 0.f;
#pragma omp simd reduction(max : m)
  for (int j = 0; j < W; ++j) {
    const float d = alpha * p[j];
    x[j] += d;
    r[j] -= alpha * ap[j];
    m = std::max(m, std::fabs(d));
  }
  for (int j = c0; j < W; j += 2) z[j] = -a[j] * r[j];
  for (int j = 1 - c0; j < W; j += 2) z[j] = 0.f;
  return m;
}

// Not inlined: every row sums with the same code (vector lanes, then the
// lanes), so the result does not depend on the call site or thread count.
[[gnu::noinline]] double dot(const float* __restrict u, const float* __restrict v, int W) {
  float s = 0.f;
#pragma omp simd reduction(+ : s)
  for (int j = 0; j < W; ++j) s += u[j] * v[j];
  return s;
}

float max_abs(const float* __restrict v, int W) {
  float m = 0.f;
#pragma omp simd reduction(max : m)
  for (int j = 0; j < W; ++j) m = std::max(m, std::fabs(v[j]));
  return m;
}

void add_row(float* __restrict x, const float* __restrict z, int W) {
  for (int j = 0; j < W; ++j) x[j] += z[j];
}

void axpy_row(float* __restrict p, const float* __restrict z, float beta, int W) {
  for (int j = 0; j < W; ++j) p[j] = z[j] + beta * p[j];
}

double mean(const float* v, std::size_t n) {
  double s = 0;
  for (std::size_t k = 0; k < n; ++k) s += v[k];
  return n ? s / double(n) : 0.0;
}
}  // namespace


// Red-black Gauss-Seidel half sweep on level l over the cells with
// (i + j) & 1 == color.
template <>
void Multigrid::relax<DCURVES_MG_ISA>(Work& w, int l, float* u0, const float* b0, int color) {
  if (l == 0) {
    parallel_rows(fine_.H, row_grain(fine_.W), w.par(fine_.size()), [&](int i) { relax_fine_row(fine_, u0, b0, i, color); });
    return;
  }
  const Level& g = coarse_[l - 1];
  const int W = g.W, H = g.H, S = g.S;
  parallel_rows(H, row_grain(W), w.par(std::size_t(W) * H), [&](int i) {
    const std::size_t o = std::size_t(i + 1) * S + 1;
    float* u = u0 + o;
    coarse_rb_row(u, u - S, u + S, b0 + o, g.idg.data() + o, g.we.data() + o, g.ws.data() + o,
                  g.ws.data() + o - S, (i + color) & 1, W);
  });
}

// Residual of level l, restricted by R = Pᵀ into level l+1's b (its u = 0).
// Coarse row I = 1/4 y(2I-1) + 3/4 y(2I) + 3/4 y(2I+1) + 1/4 y(2I+2), y the
// row-restricted residual rows (y(-1) = y(0); y(Hf) = y(Hf-1) for even Hf,
// else 0; y(Hf+1) = 0). Each thread keeps its last 4 rows y.
template <>
void Multigrid::restrict_residual<DCURVES_MG_ISA>(Work& w, int l, const float* u, const float* b) {
  const Level& c = coarse_[l];
  const int Wf = l ? coarse_[l - 1].W : fine_.W, Hf = l ? coarse_[l - 1].H : fine_.H;
  const int Wc = c.W;
  float* bc0 = w.b[l].data();
  float* uc0 = w.u[l].data();
  // Chunks of coarse rows (each starts its 4 rows y afresh: 2 extra fine
  // rows per chunk).
  const std::size_t grain = std::max<std::size_t>(4, 32768 / std::size_t(std::max(Wf, 1)));
  const bool par = w.par(std::size_t(Wf) * Hf);
  dcurves::parallel_for_slot(std::size_t(c.H), grain, [&](int t, std::size_t lo, std::size_t hi) {
    float* base = w.scratch.data() + w.row * t;
    float* x = base + 1;
    float* y[4];
    for (int k = 0; k < 4; ++k) y[k] = base + Wf + 4 + k * std::size_t(Wc);
    const int I0 = int(lo), I1 = int(hi);
    int have = 2 * I0 - 2;  // last row of y computed
    for (int I = I0; I < I1; ++I) {
      for (int i = std::max(have + 1, 2 * I - 1); i <= 2 * I + 2; ++i) {
        float* yi = y[(i + 1) & 3];
        const int src = i < 0 ? 0 : i < Hf ? i : (i == Hf && !(Hf & 1)) ? Hf - 1 : -1;
        if (src < 0) {
          std::fill(yi, yi + Wc, 0.f);
        } else {
          if (l) coarse_residual_row(coarse_[l - 1], u, b, src, x);
          else fine_residual_row(fine_, u, b, src, x);
          hrestrict(x, Wf, Wc, yi);
        }
        have = i;
      }
      const float* ya = y[(2 * I) & 3];
      const float* yb = y[(2 * I + 1) & 3];
      const float* yc = y[(2 * I + 2) & 3];
      const float* yd = y[(2 * I + 3) & 3];
      const std::size_t oc = std::size_t(I + 1) * c.S + 1;
      float* bc = bc0 + oc;
      float* uc = uc0 + oc;
      for (int J = 0; J < Wc; ++J) {
        bc[J] = 0.25f * (ya[J] + yd[J]) + 0.75f * (yb[J] + yc[J]);
        uc[J] = 0.f;
      }
    }
  }, par ? 0 : 1);
}

// Row i of level l from level l+1 at the free cells of level l: u += P e
// (correction) or u = P u_c (solution, full multigrid). tp: scratch rows.
template <>
void Multigrid::correct_row<DCURVES_MG_ISA>(const Work& w, int l, float* u0, int i, bool solution, float* tp) const {
  const Level& c = coarse_[l];
  const int W = l ? coarse_[l - 1].W : fine_.W;
  float* e = tp + c.W + 2;
  const std::size_t o = l ? std::size_t(i + 1) * coarse_[l - 1].S + 1 : std::size_t(i) * W;
  const float* m = (l ? coarse_[l - 1].dg.data() : fine_.a.data()) + o;
  interp_row(c, w.u[l].data(), i, W, tp, e);
  float* u = u0 + o;
  if (solution) {
    for (int j = 0; j < W; ++j) u[j] = m[j] > 0.f ? e[j] : u[j];
  } else {
    for (int j = 0; j < W; ++j) u[j] += free_mask(m[j]) * e[j];
  }
}

template <>
void Multigrid::correct<DCURVES_MG_ISA>(Work& w, int l, float* u0, bool solution) {
  const int H = l ? coarse_[l - 1].H : fine_.H;
  const std::size_t n = l ? std::size_t(coarse_[l - 1].W) * H : fine_.size();
  const int W = l ? coarse_[l - 1].W : fine_.W;
  dcurves::parallel_for_slot(std::size_t(H), row_grain(W), [&](int t, std::size_t b, std::size_t e) {
    float* tp = w.scratch.data() + w.row * t;
    for (std::size_t i = b; i < e; ++i) correct_row<DCURVES_MG_ISA>(w, l, u0, int(i), solution, tp);
  }, w.par(n) ? 0 : 1);
}

// One symmetric V(1,1) cycle on level l for Au = b: red, black, coarse
// correction, black, red. On the 1x1 level one step is exact.
template <>
void Multigrid::vcycle<DCURVES_MG_ISA>(Work& w, int l, float* u, const float* b) {
  if (l + 1 == levels()) {
    relax<DCURVES_MG_ISA>(w, l, u, b, 0);
    return;
  }
  relax<DCURVES_MG_ISA>(w, l, u, b, 0);
  relax<DCURVES_MG_ISA>(w, l, u, b, 1);
  restrict_residual<DCURVES_MG_ISA>(w, l, u, b);
  // W-cycle where the next level is not tiny (multigrid.h).
  const bool w_cycle = std::size_t(coarse_[l].W) * coarse_[l].H >= kWCycleMinCells;
  for (int g = 0; g < (w_cycle ? 2 : 1); ++g) vcycle<DCURVES_MG_ISA>(w, l + 1, w.u[l].data(), w.b[l].data());
  correct<DCURVES_MG_ISA>(w, l, u, false);
  relax<DCURVES_MG_ISA>(w, l, u, b, 1);
  relax<DCURVES_MG_ISA>(w, l, u, b, 0);
}

template <>
SolveReport Multigrid::solve_channel<DCURVES_MG_ISA>(Work& w, int ch, double tolerance, bool fmg, bool preview,
                                     int max_cycles) {
  SolveReport rep;
  Grid& g = fine_;
  const int W = g.W, H = g.H, L = levels();
  const std::size_t N = g.size();
  float* x = g.u[ch].data();
  float* b = g.b[ch].data();
  const bool par = w.par(N);
  const bool singular = nfixed_ == 0;
  if (fmg && fmg_ready_ && L > 1) {
    for (int l = 1; l < L; ++l) {
      const Level& c = coarse_[l - 1];
      float* u = w.u[l - 1].data();
      float* bb = w.b[l - 1].data();
      for (std::size_t k = 0; k < c.dg.size(); ++k) {
        bb[k] = c.fb[ch][k];
        u[k] = c.dg[k] > 0.f ? 0.f : c.fb[ch][k];
      }
    }
    relax<DCURVES_MG_ISA>(w, L - 1, w.u[L - 2].data(), w.b[L - 2].data(), 0);
    for (int l = L - 2; l >= 0; --l) {
      correct<DCURVES_MG_ISA>(w, l, l ? w.u[l - 1].data() : x, true);
      if (l > 0) vcycle<DCURVES_MG_ISA>(w, l, w.u[l - 1].data(), w.b[l - 1].data());
    }
  }
  float* r = w.r.data();
  float* z = w.z.data();
  float* p = w.p.data();
  double* rows = w.rows.data();  // per-row partial sums of the dot products
  const float* a = g.a.data();
  parallel_rows(H, row_grain(W), par, [&](int i) {
    const std::size_t o = std::size_t(i) * W;
    fine_residual_row(g, x, b, i, r + o);
    std::fill(p + o, p + o + W, 0.f);
  });
  if (singular) {  // pure Neumann: the consistent part of r (A p has zero mean)
    const float m = float(mean(r, N));
    for (std::size_t k = 0; k < N; ++k) r[k] -= m;
  }
  // Each step, fused into 3 passes over the fine level:
  //  A: x += α p, r -= α A p (δ = max |α p|); z = M r begins: from z = 0 the
  //     red half sweep is z = -a r, then the black one; then the residual
  //     r - A z restricted, the coarse levels;
  //  B: z += P e, black, red half sweeps, r·z;
  //  C: p = z + β p, then p·A p.
  double rz = 0, pAp = 0, first = 0;
  float alpha = 0.f;
  for (int k = 0; max_cycles > 0; ++k) {
    std::atomic<float> mx{0.f};
    pipeline(H, 2, par, [&](int t, int s, int i) {
      const std::size_t o = std::size_t(i) * W;
      if (s == 1) {
        relax_fine_row(g, z, r, i, 1);
        return;
      }
      float* ap = w.scratch.data() + w.row * t;
      apply_row(g, p, i, ap);
      atomic_max(mx, cg_update_row(x + o, r + o, z + o, p + o, ap, a + o, alpha, i & 1, W));
    });
    if (k > 0) {
      ++rep.cycles;
      const double d = mx.load();
      if (tracing) trace[ch].delta.push_back(d);
      if (d == 0) {  // r = 0: exact
        rep.converged = true;
        rep.error_estimate = 0;
        break;
      }
      if (rep.cycles == 1) first = d;
      else rep.rho = std::pow(d / first, 1.0 / (rep.cycles - 1));
      if ((preview && rep.cycles >= 2) || rep.cycles >= max_cycles) {
        rep.error_estimate = HUGE_VAL;  // not estimated: no preconditioned residual yet
        break;
      }
    }
    if (L > 1) {
      restrict_residual<DCURVES_MG_ISA>(w, 0, z, r);
      vcycle<DCURVES_MG_ISA>(w, 1, w.u[0].data(), w.b[0].data());
    }
    double rz1 = 0;
    std::atomic<float> zmx{0.f};
    pipeline(H, 3, par, [&](int t, int s, int i) {
      if (s == 0) {
        if (L > 1) correct_row<DCURVES_MG_ISA>(w, 0, z, i, false, w.scratch.data() + w.row * t);
      } else if (s == 1) {
        relax_fine_row(g, z, r, i, 1);
      } else {
        relax_fine_row(g, z, r, i, 0);
        const std::size_t o = std::size_t(i) * W;
        rows[i] = dot(r + o, z + o, W);
        atomic_max(zmx, max_abs(z + o, W));
      }
    });
    const double zeta = zmx.load();
    if (tracing) trace[ch].zmax.push_back(zeta);
    {
      // The stopping rule (multigrid.h): x_k + z_k is within
      // kZetaBound·max |z_k| of the solution (k = 0 too: the start, full
      // multigrid or the previous frame, may already be close enough).
      rep.error_estimate = kZetaBound * zeta;
      if (on_estimate) on_estimate(ch, rep.cycles, rep.error_estimate);
      if (study_steps > 0 ? rep.cycles == study_steps
                          : rep.cycles >= kMinSteps && rep.error_estimate < tolerance) {
        parallel_rows(H, row_grain(W), par, [&](int i) {
          const std::size_t o = std::size_t(i) * W;
          add_row(x + o, z + o, W);
        });
        rep.converged = true;
        break;
      }
    }
    for (int i = 0; i < H; ++i) rz1 += rows[i];  // in row order: deterministic
    const float beta = k > 0 ? float(rz1 / rz) : 0.f;
    if (tracing) trace[ch].beta.push_back(beta);
    rz = rz1;
    pAp = 0;
    pipeline(H, 2, par, [&](int t, int s, int i) {
      const std::size_t o = std::size_t(i) * W;
      if (s == 0) {
        axpy_row(p + o, z + o, beta, W);
        return;
      }
      float* ap = w.scratch.data() + w.row * t;
      apply_row(g, p, i, ap);
      rows[i] = dot(p + o, ap, W);
    });
    for (int i = 0; i < H; ++i) pAp += rows[i];
    // A and M are negative definite: r·Mr < 0 and p·Ap < 0 unless r = 0.
    if (!(pAp < 0) || !(rz < 0)) {
      rep.converged = true;
      rep.error_estimate = 0;
      break;
    }
    alpha = float(rz / pAp);
    if (tracing) trace[ch].alpha.push_back(alpha);
  }
  if (singular) {
    const float m = float(mean(x, N));
    for (std::size_t k = 0; k < N; ++k) x[k] -= m;
  }
  return rep;
}

}  // namespace dcurves::raster
