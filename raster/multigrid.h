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
//  - Preconditioner: a symmetric V(1,1) cycle: red-black Gauss-Seidel
//    (red, black before; black, red after), bilinear prolongation P to the
//    free cells and restriction R = Pᵀ, exact solve on 1x1. It is SPD for any
//    SPD coarse operators, so CG converges whatever their quality near the
//    constraints; the scales above only set the rate. Why CG: as a
//    stationary iteration the same cycle depends on the leak scale
//    (fish.xml at 2048 px: ρ ≈ 0.28 at 3/4 on every level, divergent at
//    0.6), and unscaled Galerkin operators converge slowly (ρ ≈ 0.94 at
//    512 px).
//  - Start: full multigrid (the same cycles, as a stationary solver, on the
//    restricted problems: b summed over the free children / 2 (a line
//    density: keeps the height of a step), Dirichlet values entering
//    through the leaks as their leak-weighted average), or fine().u as it is
//    (warm start).
//  - Stopping rule: δ_k = max |α_k p_k| is the max change of CG step k and
//    ρ = (δ_k/δ_1)^(1/(k-1)) the mean contraction per step. The remaining
//    max error is ≤ Σ_{j>k} δ_j ≈ δ_k ρ/(1-ρ) for a geometric tail; the
//    estimate is twice that, because single ratios δ_j/δ_{j-1} of CG
//    fluctuate (0.1 to 1.0 on the test files: neither the last ratios nor
//    their maximum is a usable ρ), and at least 1.2·δ_k (a slow mode that
//    surfaces late left up to 1.11·δ_k on the peer files at 2048–4096 px).
//    Checked against the direct solve (256–512 px) and a solve to 10⁻⁴/255
//    (2048 px) in tests/test_raster_solver.cpp. Steps stop when the estimate is below the
//    tolerance, at the earliest after 3 steps (cap: max_cycles).
//    SolveReport (the slowest channel): cycles = CG steps (one V-cycle
//    each), rho = ρ.
//  - A grid without any fixed pixel (pure Neumann, singular): the initial
//    residual is projected to zero mean (the consistent part of b) and the
//    result normalized to zero mean.
//  - Threads: channels are solved in parallel, one thread each (no
//    barriers, so nothing spins on a loaded machine); a single channel is
//    split by rows, its passes fused into row pipelines. Results do not
//    depend on the thread count.
//  - Memory (bytes()), per fine pixel: ~9 B for the coarse operators and FMG
//    data, ~15 B per channel solved at once (r, z, p; coarse u, b): 39 B
//    with 2 threads, 54 B with 3 or more.
#pragma once

#include "grid.h"

#include <dcurves/export.h>

#include <cstddef>
#include <vector>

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
  int levels() const { return 1 + static_cast<int>(coarse_.size()); }
  // Bytes held by the coarse levels, CG vectors and scratch (not fine()).
  std::size_t bytes() const;
  // Exchanges the CG work sets with another solver. A solver that runs
  // after another one on a grid of the same size borrows its work sets
  // (the render's blur-map solve borrows the colour solve's) instead of
  // holding its own; swap back afterwards.
  void swap_work(Multigrid& other) noexcept { work_.swap(other.work_); }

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
  SolveReport solve_channel(Work& w, int c, double tolerance, bool fmg, bool preview, int max_cycles);
  void relax(Work& w, int l, float* u, const float* b, int color);
  void restrict_residual(Work& w, int l, const float* u, const float* b);
  void correct(Work& w, int l, float* u, bool solution);
  void correct_row(const Work& w, int l, float* u, int i, bool solution, float* tp) const;
  void vcycle(Work& w, int l, float* u, const float* b);
  Grid fine_;
  std::vector<Level> coarse_;  // coarse_[l-1] is level l
  std::vector<Work> work_;     // one per channel solved at once
  std::size_t nfixed_ = 0;
  bool fmg_ready_ = false;
};

}  // namespace dcurves::raster
