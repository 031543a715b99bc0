// SPDX-License-Identifier: GPL-3.0-or-later
// Multigrid-preconditioned conjugate gradients for the system of grid.h
// (thesis ch. 3 §2.2.2), one channel at a time.
//  - Levels: cell-centred 2x2 aggregation (ceil) down to 1x1. A coarse cell
//    is an unknown when any child is free, fixed only when all are. Coarse
//    operator: the Galerkin sums of the piecewise-constant injection P0 on
//    the free unknowns, A_c = P0ᵀ A P0 scaled (an exact 5-point stencil
//    whose diagonal keeps the "leak" to fixed neighbours, so partly
//    constrained cells and narrow channels keep their coupling): edges
//    between unknowns × 1/2 (the scale of bilinear interpolation, Braess's
//    over-correction), leak edges × a scale per level (multigrid.cpp).
//  - Preconditioner: one symmetric cycle from level 1: red-black
//    Gauss-Seidel (red, black before; black, red after), bilinear
//    prolongation P to the free cells and restriction R = Pᵀ, exact solve
//    on 1x1; a W-cycle (each coarse level of at least 2048 cells visited
//    twice, a V-cycle below). Symmetric and SPD for any SPD coarse
//    operators (twice a convergent cycle is 2M - MAM), so CG converges
//    whatever their quality near the constraints; the scales above only set
//    the rate. The W-cycle keeps the step count from growing with the size
//    (the coarse levels' own error grows with their number: with a V-cycle
//    and the bound 2.25 it needed, zephyr.xml took 4, 6, 6, 7 steps at 256,
//    1024, 2048, 4096 px; 4, 4, 4, 5 now) at ~10 % more work per step. Why CG: as a stationary
//    iteration the same cycle depends on the leak scale (fish.xml at 2048
//    px: ρ ≈ 0.28 at 3/4 on every level, divergent at 0.6), and unscaled
//    Galerkin operators converge slowly (ρ ≈ 0.94 at 512 px).
//  - Start: full multigrid (the same cycles, as a stationary solver, on the
//    restricted problems: b summed over the free children / 2 (a line
//    density: keeps the height of a step), Dirichlet values entering
//    through the leaks as their leak-weighted average), or fine().u as it is
//    (warm start).
//  - Stopping rule: an a-posteriori estimate from the preconditioned
//    residual. After step k the cycle gives z_k = M r_k anyway (for step
//    k+1); the error e_k = A⁻¹ r_k = (MA)⁻¹ z_k, and the symmetric cycle
//    has MA's spectrum in (λ_min, 1], so in the energy norm
//    |e_k - z_k| <= (1-λ_min)/λ_min |z_k|: z_k is the error up to the
//    factor the preconditioner leaves. The solver stops when
//    kZetaBound·max |z_k| < tolerance and returns x_k + z_k (one more pass;
//    the correction never raises the energy error). kZetaBound = 1: the
//    max-norm ratio max |e_k - z_k| / max |z_k| measured over every step of
//    the 5 peer files at 256–2048 px is 0.77 (1.83 with a V-cycle;
//    bench/study_stopping, docs/PERFORMANCE.md); tests check the bound
//    against the direct solve and 10⁻⁴/255 solves. It may stop before the
//    first step (a warm start already close enough; cap: max_cycles). It costs nothing: z_k is needed for the next
//    step, and only the last one is extra. The earlier rule (a geometric
//    tail of the steps δ_k = max |α_k p_k|) was not a bound: a slow mode
//    surfacing late left 1.6 times its estimate on zephyr.xml at 2048 px,
//    hence its blunt 1.2·δ_k floor, which cost fish.xml a step at every
//    size. SolveReport (the slowest channel): cycles = CG steps (one cycle
//    each, plus the one that gives z_k), rho = (δ_k/δ_1)^(1/(k-1)).
//  - A grid without any fixed pixel (pure Neumann, singular): the initial
//    residual is projected to zero mean (the consistent part of b) and the
//    result normalized to zero mean.
//  - Threads: channels are solved in parallel, one thread each (no
//    barriers, so nothing spins on a loaded machine), as many at once as
//    there are threads; the channels left over (3 on 2 threads: one) are
//    split by rows, their passes fused into row pipelines. Results do not
//    depend on the thread count.
//  - Instruction sets: the kernels (multigrid_kernels.inc) are compiled for
//    the build's baseline and for AVX2 + FMA, chosen at run time
//    (best_isa()); the AVX2 build takes ~30 % less time on this project's
//    machine (docs/PERFORMANCE.md).
//  - Memory (bytes()), per fine pixel: ~9 B for the coarse operators and FMG
//    data, ~15 B per channel solved at once (r, z, p; coarse u, b): 39 B
//    with 2 threads, 54 B with 3 or more.
#pragma once

#include "grid.h"

#include <dcurves/export.h>

#include <cstddef>
#include <functional>
#include <vector>

// A second build of the kernels for AVX2 + FMA, chosen at run time
// (multigrid_avx2.cpp; dcurves/core/isa.h).
#include <dcurves/core/isa.h>

namespace dcurves::raster {

struct SolveReport {
  int cycles = 0;
  double error_estimate = 0;
  double rho = 0;
  bool converged = false;
};

class DCURVES_TEST_API Multigrid {
 public:
  // The finest level; the caller fills it, then calls build(). The
  // reference stays valid for the lifetime of the object.
  Grid& fine() { return fine_; }
  // Builds the coarse operators from fine().a; with `fmg_data` also the
  // restricted problems for the full-multigrid start.
  void build(bool fmg_data);
  // Solves in place on fine(). fmg: start by full multigrid (needs
  // build(true)); else start from fine().u as it is (warm start). preview:
  // stop after the start and two steps (no convergence test).
  SolveReport solve(double tolerance, bool fmg, bool preview, int max_cycles = 200);
  // Two solvers on grids of the same size, their channels solved side by
  // side, one thread each (the render's colour and blur map: 4 channels on
  // 2 threads take 2 channel solves, against 1.5 + a blur map split by
  // rows, which a second thread speeds up little). Uses a's work sets.
  // Falls back to a.solve() then b.solve() where the channels do not fill
  // the threads evenly.
  struct Params {
    double tolerance;
    bool fmg, preview;
    int max_cycles = 200;
  };
  static void solve_together(Multigrid& a, const Params& pa, SolveReport& ra, Multigrid& b, const Params& pb,
                             SolveReport& rb);
  int levels() const { return 1 + static_cast<int>(coarse_.size()); }
  // Bytes held by the coarse levels, CG vectors and scratch (not fine()).
  std::size_t bytes() const;
  // Exchanges the CG work sets with another solver. A solver that runs
  // after another one on a grid of the same size borrows its work sets
  // (the render's blur-map solve borrows the colour solve's) instead of
  // holding its own; swap back afterwards.
  void swap_work(Multigrid& other) noexcept { work_.swap(other.work_); }
  // Instruction set of the kernels: 0 the build's baseline, 1 AVX2 + FMA
  // (x86-64 with GCC or Clang). The default is the best this CPU runs
  // (DCURVES_ISA=0 in the environment forces the baseline). Results agree
  // to rounding (FMA, vector width of the sums), within any tolerance.
  static int best_isa();
  // Tests and studies: per channel, each CG step's δ_k = max |α_k p_k|, the
  // max |z_k| of its preconditioned residual z_k = M r_k, and α_k, β_k
  // (recorded while `tracing`).
  struct Trace {
    std::vector<double> delta, zmax, alpha, beta;
  };
  bool tracing = false;
  Trace trace[3];
  // Studies: > 0 stops by the rule's exit (x += z_k) after exactly this
  // many steps, whatever the estimate.
  int study_steps = 0;
  // Progress (the render's "diffusion" stage; may be empty): called after
  // each estimate of the stopping rule — the start's (steps 0) and each CG
  // step's — with the channel, the steps taken and the estimate. Called
  // from the thread solving that channel, so several channels may call it
  // at once; it only observes (the solution does not depend on it).
  std::function<void(int channel, int steps, double estimate)> on_estimate;
  int isa() const { return isa_; }
  // Tests: another instruction set (clamped to what the CPU runs).
  void set_isa(int isa) { isa_ = isa <= 0 ? 0 : best_isa(); }

  // A coarse level: padded arrays (one ghost ring, index (i+1)*S + j+1,
  // ghosts 0). Row equation at a free cell P:
  //   Σ_Q w_PQ u_Q - D_P u_P = b_P,  D_P = Σ_Q w_PQ + leak_P,
  // w_PQ on the edge to the east (we) and south (ws) neighbours.
  struct Level {
    int W = 0, H = 0, S = 0;
    Plane fb[3];  // FMG: b at free cells, Dirichlet value at fixed
    Plane idg;    // 1/D_P at free cells, 0 at fixed
    Plane dg;     // D_P at free cells, 0 at fixed
    Plane we, ws;
  };

 private:
  // What one channel's solve writes: CG vectors (fine size), the coarse
  // unknowns and right-hand sides (Level layout), scratch rows per thread.
  struct Work {
    Plane r, z, p;
    std::vector<double> rows;  // per-row sums, added in order (deterministic)
    std::vector<Plane> u, b;   // [l-1]: level l
    std::vector<float> scratch;
    std::size_t row = 0;
    int threads = 1;
    bool par(std::size_t n) const;  // split a level of n cells by rows?
    void resize(const Grid& f, const std::vector<Level>& coarse, int threads);
  };
  // The kernels, one specialization per instruction set (I: 0 baseline,
  // 1 AVX2 + FMA; multigrid_kernels.inc).
  template <int I>
  void build_isa(bool fmg_data);
  template <int I>
  SolveReport solve_channel(Work& w, int c, double tolerance, bool fmg, bool preview, int max_cycles);
  template <int I>
  void relax(Work& w, int l, float* u, const float* b, int color);
  template <int I>
  void restrict_residual(Work& w, int l, const float* u, const float* b);
  template <int I>
  void correct(Work& w, int l, float* u, bool solution);
  template <int I>
  void correct_row(const Work& w, int l, float* u, int i, bool solution, float* tp) const;
  template <int I>
  void vcycle(Work& w, int l, float* u, const float* b);
  SolveReport solve_one(Work& w, int c, double tolerance, bool fmg, bool preview, int max_cycles);
  Grid fine_;
  int isa_ = best_isa();
  std::vector<Level> coarse_;  // coarse_[l-1] is level l
  std::vector<Work> work_;     // one per channel solved at once
  Plane tmp_[14];  // build()'s per-level temporaries (released at its end)
  std::size_t nfixed_ = 0;
  bool fmg_ready_ = false;
};

}  // namespace dcurves::raster
