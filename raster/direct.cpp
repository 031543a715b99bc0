// SPDX-License-Identifier: GPL-3.0-or-later
#include "direct.h"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <vector>

namespace dcurves::raster {

Status solve_direct(Grid& g) {
  const int W = g.W, H = g.H;
  const std::size_t N = g.size();
  std::vector<int> idx(N, -1);
  int n = 0;
  for (std::size_t p = 0; p < N; ++p)
    if (g.a[p] != 0.f) idx[p] = n++;
  if (n == 0) return Ok{};
  // No fixed pixel (pure Neumann): b projected to zero mean, pixel 0 pinned
  // to 0 (its equation then holds too), the result shifted to zero mean.
  const bool singular = std::size_t(n) == N;
  double bmean[3] = {0, 0, 0};
  if (singular) {
    for (int c = 0; c < g.channels; ++c) {
      for (std::size_t p = 0; p < N; ++p) bmean[c] += g.b[c][p];
      bmean[c] /= double(N);
    }
    idx[0] = -1;
    for (std::size_t p = 1; p < N; ++p) idx[p] = int(p) - 1;
    n = int(N) - 1;
    if (n == 0) {
      for (int c = 0; c < g.channels; ++c) g.u[c][0] = 0.f;
      return Ok{};
    }
  }
  // Value of a non-unknown neighbour q: its Dirichlet value (0 if pinned).
  auto fixed_value = [&](int c, std::size_t q) { return singular ? 0.0 : double(g.u[c][q]); };
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(std::size_t(n) * 5);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n, g.channels);
  for (int i = 0; i < H; ++i) {
    for (int j = 0; j < W; ++j) {
      const std::size_t p = std::size_t(i) * W + j;
      const int r = idx[p];
      if (r < 0) continue;
      int deg = 0;
      for (int c = 0; c < g.channels; ++c) rhs(r, c) = -(double(g.b[c][p]) - bmean[c]);
      const int ni[4] = {i - 1, i + 1, i, i}, nj[4] = {j, j, j - 1, j + 1};
      for (int k = 0; k < 4; ++k) {
        if (ni[k] < 0 || nj[k] < 0 || ni[k] >= H || nj[k] >= W) continue;
        ++deg;
        const std::size_t q = std::size_t(ni[k]) * W + nj[k];
        if (idx[q] >= 0) t.emplace_back(r, idx[q], -1.0);
        else
          for (int c = 0; c < g.channels; ++c) rhs(r, c) += fixed_value(c, q);
      }
      t.emplace_back(r, r, double(deg));
    }
  }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
  if (ldlt.info() != Eigen::Success)
    return make_error(ErrorCode::Internal, "direct solve: factorization failed");
  Eigen::MatrixXd x = ldlt.solve(rhs);
  if (ldlt.info() != Eigen::Success)
    return make_error(ErrorCode::Internal, "direct solve: solve failed");
  for (int c = 0; c < g.channels; ++c) {
    double mean = 0;
    if (singular) {
      for (int k = 0; k < n; ++k) mean += x(k, c);
      mean /= double(N);
      g.u[c][0] = float(-mean);
    }
    for (std::size_t p = 0; p < N; ++p)
      if (idx[p] >= 0) g.u[c][p] = float(x(idx[p], c) - mean);
  }
  return Ok{};
}

}  // namespace dcurves::raster
