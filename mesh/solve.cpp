// SPDX-License-Identifier: GPL-3.0-or-later
// Linear finite elements on the side-duplicated mesh: cotangent stiffness
// matrix (negative edge weights dropped: the maximum principle), Dirichlet values at curve vertex copies, natural (zero) Neumann
// condition at the canvas border. One LDLT factorization serves the four
// right-hand sides r, g, b and sigma (same fixed set, same matrix).
#include "fem.h"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <algorithm>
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
  // opposite corner k, summed over the (one or two) triangles of the edge.
  // An edge whose summed weight is negative (opposite angles adding up to
  // more than pi: a non-Delaunay edge, or an obtuse angle opposite a curve
  // or border edge, where refinement stopped at its budget or at a tiny
  // input angle) gets weight 0. On a Delaunay mesh whose curve and border
  // edges are Gabriel nothing changes; elsewhere this keeps the discrete
  // maximum principle (every free value a convex combination of its
  // neighbours), so colours stay within the range of the curves' colours.
  struct EdgeWeight {
    std::uint32_t a, b;
    double w;
  };
  std::vector<EdgeWeight> ew;
  ew.reserve(mesh.triangles.size() * 3);
  for (const auto& t : mesh.triangles) {
    const Vec2 p[3] = {mesh.positions[t[0]], mesh.positions[t[1]], mesh.positions[t[2]]};
    for (int k = 0; k < 3; ++k) {
      const int i = (k + 1) % 3, j = (k + 2) % 3;
      if (index[t[i]] < 0 && index[t[j]] < 0) continue;
      const Vec2 a = p[i] - p[k], b = p[j] - p[k];
      const double cr = a.x * b.y - a.y * b.x;
      if (!(std::fabs(cr) > 0)) continue;
      ew.push_back({std::min(t[i], t[j]), std::max(t[i], t[j]), 0.5 * (a.x * b.x + a.y * b.y) / std::fabs(cr)});
    }
  }
  std::sort(ew.begin(), ew.end(), [](const EdgeWeight& x, const EdgeWeight& y) {
    return x.a != y.a ? x.a < y.a : x.b < y.b;
  });
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(ew.size() * 3);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(nf, 4);
  for (std::size_t e = 0; e < ew.size();) {
    const std::uint32_t vi = ew[e].a, vj = ew[e].b;
    double w = 0;
    for (; e < ew.size() && ew[e].a == vi && ew[e].b == vj; ++e) w += ew[e].w;
    if (!(w > 0)) continue;
    const int fi = index[vi], fj = index[vj];
    if (fi >= 0) trip.emplace_back(fi, fi, w);
    if (fj >= 0) trip.emplace_back(fj, fj, w);
    if (fi >= 0 && fj >= 0) {
      trip.emplace_back(fi, fj, -w);
      trip.emplace_back(fj, fi, -w);
    } else if (fi >= 0 && fixed[vj]) {
      for (int c = 0; c < 4; ++c) rhs(fi, c) += w * value[vj][c];
    } else if (fj >= 0 && fixed[vi]) {
      for (int c = 0; c < 4; ++c) rhs(fj, c) += w * value[vi][c];
    }
  }
  ew.clear();
  ew.shrink_to_fit();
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
