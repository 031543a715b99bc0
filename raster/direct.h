// SPDX-License-Identifier: GPL-3.0-or-later
// Exact sparse solve of the system of grid.h (Eigen SimplicialLDLT): the
// reference for the multigrid solver. Rows, for each free pixel p:
//   n_p u_p - Σ_{free q} u_q = -b_p + Σ_{fixed q} C_q.
#pragma once

#include <dcurves/export.h>

#include "grid.h"

#include <dcurves/core/result.h>

namespace dcurves::raster {

// Solves in place (u at free pixels); fixed pixels keep their values. No
// fixed pixel at all: the zero-mean solution of the consistent part of b
// (as Multigrid::solve).
DCURVES_TEST_API Status solve_direct(Grid& g);

}  // namespace dcurves::raster
