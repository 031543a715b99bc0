// SPDX-License-Identifier: GPL-3.0-or-later
// The multigrid solver (thesis ch. 3 §2.2.2): big buffers, the work sets,
// and the dispatch to the kernels of multigrid_kernels.inc compiled for
// this CPU.
#include "multigrid.h"
#include "rows.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include <atomic>
#include <cstdlib>


namespace dcurves::raster {

void Grid::resize(int w, int h, int ch) {
  W = w;
  H = h;
  channels = ch;
  // Contents are left as they are, new elements not zeroed: every user
  // writes all of u, b and a.
  const std::size_t n = size();
  for (int c = 0; c < 3; ++c) {
    u[c].resize(c < ch ? n : 0);
    b[c].resize(c < ch ? n : 0);
  }
  a.resize(n);
}

}  // namespace dcurves::raster

#define DCURVES_MG_ISA 0
#include "multigrid_kernels.inc"
#undef DCURVES_MG_ISA

namespace dcurves::raster {

#if DCURVES_HAVE_AVX2
// Defined in multigrid_avx2.cpp.
template <>
void Multigrid::build_isa<1>(bool fmg_data);
template <>
SolveReport Multigrid::solve_channel<1>(Work& w, int c, double tolerance, bool fmg, bool preview, int max_cycles);
#endif

int Multigrid::best_isa() { return cpu_runs_avx2() ? 1 : 0; }

void Multigrid::build(bool fmg_data) {
#if DCURVES_HAVE_AVX2
  if (isa_ == 1) return build_isa<1>(fmg_data);
#endif
  build_isa<0>(fmg_data);
}

SolveReport Multigrid::solve_one(Work& w, int c, double tolerance, bool fmg, bool preview, int max_cycles) {
#if DCURVES_HAVE_AVX2
  if (isa_ == 1) return solve_channel<1>(w, c, tolerance, fmg, preview, max_cycles);
#endif
  return solve_channel<0>(w, c, tolerance, fmg, preview, max_cycles);
}

bool Multigrid::Work::par(std::size_t n) const { return threads > 1 && n > kParallelMin; }

void Multigrid::Work::resize(const Grid& f, const std::vector<Level>& coarse, int threads) {
  for (auto* v : {&r, &z, &p}) v->resize(f.size());
  rows.resize(std::size_t(f.H));
  u.resize(coarse.size());
  b.resize(coarse.size());
  for (std::size_t l = 0; l < coarse.size(); ++l) {
    const std::size_t n = std::size_t(coarse[l].S) * (coarse[l].H + 2);
    // Zeroed when the size changes: the ghosts stay 0 (nothing writes
    // them), every cell inside is written before it is read.
    if (u[l].size() != n) u[l].assign(n, 0.f);
    if (b[l].size() != n) b[l].assign(n, 0.f);
  }
  // Per thread: a residual row and 4 restricted rows, or interpolation rows.
  row = 3 * std::size_t(f.W) + 64;
  scratch.resize(row * std::size_t(threads));
}

std::size_t Multigrid::bytes() const {
  std::size_t n = 0;
  for (const Level& L : coarse_) {
    n += L.idg.capacity() + L.dg.capacity() + L.we.capacity() + L.ws.capacity();
    for (int c = 0; c < 3; ++c) n += L.fb[c].capacity();
  }
  for (const Work& w : work_) {
    n += w.r.capacity() + w.z.capacity() + w.p.capacity() + w.scratch.capacity() + 2 * w.rows.capacity();
    for (std::size_t l = 0; l < w.u.size(); ++l) n += w.u[l].capacity() + w.b[l].capacity();
  }
  return n * sizeof(float);
}

namespace {
SolveReport slowest(const SolveReport* reps, int n) {
  SolveReport rep;
  rep.converged = true;
  for (int c = 0; c < n; ++c) {
    rep.cycles = std::max(rep.cycles, reps[c].cycles);
    rep.error_estimate = std::max(rep.error_estimate, reps[c].error_estimate);
    rep.rho = std::max(rep.rho, reps[c].rho);
    rep.converged = rep.converged && reps[c].converged;
  }
  return rep;
}
}  // namespace

void Multigrid::solve_together(Multigrid& a, const Params& pa, SolveReport& ra, Multigrid& b, const Params& pb,
                               SolveReport& rb) {
  const int Ca = a.fine_.channels, Cb = b.fine_.channels, N = Ca + Cb, T = dcurves::max_threads();
  bool same = a.fine_.W == b.fine_.W && a.fine_.H == b.fine_.H && a.coarse_.size() == b.coarse_.size();
  for (std::size_t l = 0; same && l < a.coarse_.size(); ++l)
    same = a.coarse_[l].W == b.coarse_[l].W && a.coarse_[l].H == b.coarse_[l].H;
  if (!same || T < 2 || N % T != 0 || a.tracing || b.tracing || a.study_steps || b.study_steps) {
    ra = a.solve(pa.tolerance, pa.fmg, pa.preview, pa.max_cycles);
    b.swap_work(a);  // b borrows a's work sets (same size)
    rb = b.solve(pb.tolerance, pb.fmg, pb.preview, pb.max_cycles);
    b.swap_work(a);
    return;
  }
  if (int(a.work_.size()) < T) a.work_.resize(T);
  for (int t = 0; t < T; ++t) {
    a.work_[t].threads = 1;
    a.work_[t].resize(a.fine_, a.coarse_, 1);
  }
  SolveReport reps[6];
  dcurves::parallel_for_slot(std::size_t(N), 1, [&](int t, std::size_t lo, std::size_t hi) {
    for (std::size_t k = lo; k < hi; ++k) {
      Work& w = a.work_[std::size_t(t)];
      const int c = int(k);
      reps[k] = c < Ca ? a.solve_one(w, c, pa.tolerance, pa.fmg, pa.preview, pa.max_cycles)
                       : b.solve_one(w, c - Ca, pb.tolerance, pb.fmg, pb.preview, pb.max_cycles);
    }
  }, T);
  ra = slowest(reps, Ca);
  rb = slowest(reps + Ca, Cb);
}

SolveReport Multigrid::solve(double tolerance, bool fmg, bool preview, int max_cycles) {
  const int C = fine_.channels, T = dcurves::max_threads();
  if (tracing)
    for (Trace& t : trace) t = Trace{};
  // Channels in parallel, one thread each (no barriers), as many at once as
  // there are threads; the channels left over (C mod T) are then split by
  // rows over all threads, so 3 channels on 2 threads take 1.5 channel
  // solves, not 2.
  const int teams = std::max(1, std::min(C, T));
  const int whole = C <= T ? C : C - C % T;  // channels solved one per thread
  // Work sets beyond `teams` are kept (they may be another solver's, lent by
  // swap_work()).
  if (int(work_.size()) < teams) work_.resize(teams);
  SolveReport reps[3];
  if (whole > 0) {
    for (int t = 0; t < teams; ++t) {
      Work& w = work_[t];
      w.threads = teams > 1 ? 1 : T;
      w.resize(fine_, coarse_, w.threads);
    }
    dcurves::parallel_for_slot(std::size_t(whole), 1, [&](int t, std::size_t b, std::size_t e) {
      for (std::size_t c = b; c < e; ++c)
        reps[c] = solve_one(work_[t], int(c), tolerance, fmg, preview, max_cycles);
    }, teams);
  }
  if (whole < C) {
    Work& w = work_[0];
    w.threads = T;
    w.resize(fine_, coarse_, T);
    for (int c = whole; c < C; ++c) reps[c] = solve_one(w, c, tolerance, fmg, preview, max_cycles);
  }
  return slowest(reps, C);
}

}  // namespace dcurves::raster
