// SPDX-License-Identifier: GPL-3.0-or-later
// Linear finite elements on the side-duplicated mesh: cotangent stiffness
// matrix, Dirichlet values at curve vertex copies, natural (zero) Neumann
// condition at the canvas border. One LDLT factorization serves the four
// right-hand sides r, g, b and sigma (same fixed set, same matrix).
#include "fem.h"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <cmath>
#include <numeric>

namespace dcurves::fem {
namespace {


}  // namespace

Status solve(Mesh& mesh, const std::vector<char>& fixed, const std::vector<std::array<double, 4>>& value) {
  const std::size_t n = mesh.positions.size();
  mesh.colors.assign(n, Rgb(0));
  mesh.sigma.assign(n, 0.f);

  // Free components that touch no fixed vertex have no defined solution:
  // they stay 0 and leave the system.
  UnionFind uf(n);
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const auto a = t[k], b = t[(k + 1) % 3];
      if (!fixed[a] && !fixed[b]) uf.unite(a, b);
    }
  std::vector<char> anchored(n, 0);
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k)
      if (fixed[t[k]])
        for (int m = 1; m < 3; ++m)
          if (!fixed[t[(k + m) % 3]]) anchored[uf.find(t[(k + m) % 3])] = 1;
  std::vector<int> index(n, -1);
  int nf = 0;
  for (std::size_t v = 0; v < n; ++v) {
    if (fixed[v]) {
      mesh.colors[v] = Rgb(value[v][0], value[v][1], value[v][2]);
      mesh.sigma[v] = float(value[v][3]);
    } else if (anchored[uf.find(std::uint32_t(v))]) {
      index[v] = nf++;
    }
  }
  if (nf == 0) return Ok{};

  // Stiffness of a linear element: K_ij = -(cot theta_k)/2 for the edge ij
  // opposite corner k; the rows of free vertices form A x = b with the fixed
  // values moved to b.
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(mesh.triangles.size() * 9);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(nf, 4);
  for (const auto& t : mesh.triangles) {
    const Vec2 p[3] = {mesh.positions[t[0]], mesh.positions[t[1]], mesh.positions[t[2]]};
    for (int k = 0; k < 3; ++k) {
      const int i = (k + 1) % 3, j = (k + 2) % 3;
      const Vec2 a = p[i] - p[k], b = p[j] - p[k];
      const double cr = a.x * b.y - a.y * b.x;
      if (!(std::fabs(cr) > 0)) continue;
      const double w = 0.5 * (a.x * b.x + a.y * b.y) / std::fabs(cr);
      const int fi = index[t[i]], fj = index[t[j]];
      if (fi >= 0) trip.emplace_back(fi, fi, w);
      if (fj >= 0) trip.emplace_back(fj, fj, w);
      if (fi >= 0 && fj >= 0) {
        trip.emplace_back(fi, fj, -w);
        trip.emplace_back(fj, fi, -w);
      } else if (fi >= 0 && fixed[t[j]]) {
        for (int c = 0; c < 4; ++c) rhs(fi, c) += w * value[t[j]][c];
      } else if (fj >= 0 && fixed[t[i]]) {
        for (int c = 0; c < 4; ++c) rhs(fj, c) += w * value[t[i]][c];
      }
    }
  }
  Eigen::SparseMatrix<double> A(nf, nf);
  A.setFromTriplets(trip.begin(), trip.end());
  trip.clear();
  trip.shrink_to_fit();

  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
  ldlt.compute(A);
  Eigen::MatrixXd x;
  bool good = ldlt.info() == Eigen::Success;
  if (good) {
    x = ldlt.solve(rhs);
    good = ldlt.info() == Eigen::Success && x.allFinite();
  }
  if (!good) {
    // A component anchored only through zero-weight edges is singular: a
    // tiny diagonal shift (1e-10 of the mean diagonal) makes it definite.
    const double shift = 1e-10 * A.diagonal().cwiseAbs().mean() + 1e-300;
    for (int v = 0; v < nf; ++v) A.coeffRef(v, v) += shift;
    ldlt.compute(A);
    if (ldlt.info() != Eigen::Success)
      return make_error(ErrorCode::Internal, "mesh: FEM factorization failed");
    x = ldlt.solve(rhs);
    if (ldlt.info() != Eigen::Success || !x.allFinite())
      return make_error(ErrorCode::Internal, "mesh: FEM solve failed");
  }
  for (std::size_t v = 0; v < n; ++v)
    if (index[v] >= 0) {
      const int f = index[v];
      mesh.colors[v] = Rgb(x(f, 0), x(f, 1), x(f, 2));
      mesh.sigma[v] = float(std::max(0.0, x(f, 3)));
    }
  return Ok{};
}

}  // namespace dcurves::fem
