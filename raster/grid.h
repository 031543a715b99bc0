// SPDX-License-Identifier: GPL-3.0-or-later
// The discrete diffusion system on one pixel grid (thesis ch. 3 §2.2.2).
//
// Unknown u_p per pixel and channel. Neighbours q of p: the 4-neighbours that
// lie inside the grid (Neumann border: no flux through the canvas edge).
// Gradient constraints are stored on pixel EDGES (a staggered w): g_pq is the
// prescribed jump u_q - u_p across the edge p-q, the integral of
// w = (cl - cr)·N along the segment between the two pixel centres. The
// right-hand side is its divergence b_p = Σ_q g_pq. The system:
//   free pixel p:       Σ_q (u_q - u_p) = b_p        (Δu = div w)
//   Dirichlet pixel p:  u_p = C_p                    (colour source)
// A straight edge between two constant colours is satisfied exactly: the step
// sits on the pixel edge the curve crosses, one pixel wide and symmetric.
#pragma once

#include <dcurves/core/big_alloc.h>
#include <dcurves/export.h>

#include <cstddef>
#include <cstdint>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

namespace dcurves::raster {

// The big buffers' allocator (huge pages): <dcurves/core/big_alloc.h>.
using dcurves::advise_huge;
using dcurves::big_alloc;
using dcurves::big_free;
using dcurves::BigAlloc;
using dcurves::BigVector;

// A float plane: a BigVector that copies to and from std::vector<float>.
struct Plane : BigVector<float> {
  using BigVector<float>::BigVector;
  Plane() = default;
  Plane(const std::vector<float>& v) : BigVector<float>(v.begin(), v.end()) {}
  Plane& operator=(const std::vector<float>& v) {
    assign(v.begin(), v.end());
    return *this;
  }
  operator std::vector<float>() const { return std::vector<float>(begin(), end()); }
};

struct DCURVES_TEST_API Grid {
  int W = 0, H = 0;
  int channels = 0;
  Plane u[3];  // unknowns; Dirichlet values at fixed pixels
  Plane b[3];  // right-hand side b_p (ignored at fixed pixels)
  Plane a;     // 1/n_p at free pixels, 0 at fixed (Dirichlet) pixels

  std::size_t size() const { return static_cast<std::size_t>(W) * H; }
  void resize(int w, int h, int ch);
  // Number of in-grid neighbours of pixel (i, j).
  int neighbours(int i, int j) const {
    return (i > 0) + (i < H - 1) + (j > 0) + (j < W - 1);
  }
};

}  // namespace dcurves::raster
