// SPDX-License-Identifier: GPL-3.0-or-later
// The linear finite-element system between build.cpp (CGAL, the mesh) and
// solve.cpp (Eigen, the solve); private header.
#pragma once

#include <dcurves/mesh/mesh.h>

#include <algorithm>
#include <array>
#include <numeric>
#include <cstdint>
#include <vector>

namespace dcurves::fem {

// Disjoint sets with path halving; the smaller index represents a set.
struct UnionFind {
  std::vector<std::uint32_t> p;
  explicit UnionFind(std::size_t n) : p(n) { std::iota(p.begin(), p.end(), 0u); }
  std::uint32_t find(std::uint32_t a) {
    while (p[a] != a) a = p[a] = p[p[a]];
    return a;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a), b = find(b);
    if (a != b) p[std::max(a, b)] = std::min(a, b);
  }
};


// mesh.positions and mesh.triangles filled; fixed[v] marks Dirichlet
// vertices with value[v] = (r, g, b, sigma). Fills mesh.colors and
// mesh.sigma: fixed vertices keep their value, free ones solve the
// cotangent-Laplace equation sum_j w_ij (u_j - u_i) = 0 (zero Neumann at the
// border, natural in FEM), with negative edge weights w_ij set to 0 so that
// every free value lies within the range of the fixed ones. A connected free component with no fixed
// neighbour is set to 0 (the raster renderer's empty-document black).
// Errors: Internal if the factorization fails.
Status solve(Mesh& mesh, const std::vector<char>& fixed, const std::vector<std::array<double, 4>>& value);

}  // namespace dcurves::fem
