// SPDX-License-Identifier: GPL-3.0-or-later
// Finite-element diffusion curves on a triangle mesh (thesis ch. 3 §5.2, the
// future work this module builds): the canvas is triangulated with every
// curve as a constraint, each curve side gets its own vertices, and the
// diffusion is solved with linear finite elements, so the image can be drawn
// at any resolution by plain triangle rasterization (or by any PDF viewer).
#pragma once

#include <dcurves/export.h>
#include <dcurves/format/document.h>
#include <dcurves/core/result.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace dcurves {

// A solved mesh: per-vertex colour (sRGB-encoded, the diffusion space of
// format 1.0) and blur sigma (canvas pixels). Vertices at a curve are
// duplicated, one copy per side, so a triangle's three corners always carry
// the colours of the side the triangle lies on. Triangles have positive
// orientation in canvas coordinates: cross(p1 - p0, p2 - p0) > 0 with y down
// (clockwise as seen on screen). Coordinates are canvas pixels.
struct Mesh {
  Canvas canvas;
  std::vector<Vec2> positions;
  std::vector<Rgb> colors;
  std::vector<float> sigma;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

struct MeshOptions {
  // Curves are flattened adaptively so that no chord deviates from the curve
  // by more than this (canvas pixels).
  double flatten_tolerance = 0.1;
  // Delaunay refinement: no triangle edge longer than this (canvas pixels;
  // 0 = max(width, height) / 16) and CGAL's shape bound B, a lower bound on
  // the squared sine of each triangle's smallest angle, in [0, 0.125]:
  // 0.05 = sin²(12.9°); CGAL's default 0.125 = sin²(20.7°) is the largest
  // value for which refinement is guaranteed to end, and costs ~2x the
  // time for no visible gain on the peer samples. Triangles at small input
  // angles (crossings) and those with an edge under 1/16 px may stay below.
  double max_edge = 0;
  double shape_bound = 0.05;
  // Near curves the size bound tightens to this (canvas pixels) and grows
  // as near_curve_edge + (distance to the nearest curve) / 2 away from them,
  // so that the mesh is fine near curves and coarse in smooth regions.
  double near_curve_edge = 8;
  // Refinement stops once the mesh has this many CGAL vertices (before side
  // duplication), or 16 x (its vertices before refinement) + 16 x canvas
  // area / near_curve_edge² + 4096 if fewer: a bound on time and memory for
  // adversarial input (nearly touching curves make edge splitting cascade).
  // The mesh is valid either way; only the size and shape criteria may be
  // unmet.
  std::size_t max_vertices = 2000000;
  // Size guard, checked after flattening and clipping, before any
  // triangulation, and again as the curves are inserted: more constraint
  // points (flattened curve points inside the canvas, over all curves; then
  // with the crossings of curves added) than this is a Limit error. Build
  // time and memory grow with them (refinement may add up to 16 vertices
  // per input point); the 2008 peer files stay under 30 000. A curve of
  // 10^6 segments used to run past 120 s and 7 GB; 1 000 curves spanning
  // the canvas cross ~200 000 times.
  std::size_t max_constraint_points = 1u << 18;
};

// Triangulates and solves. The domain is the canvas rectangle; curve parts
// outside it are clipped away. Errors: Argument for bad options or canvas,
// Limit if the flattened curves exceed 2^26 points or the clipped ones
// max_constraint_points, Internal if CGAL or the solve fails; degenerate input (zero-length segments, duplicate points,
// crossings, curves on the border, no curves) is handled, never an error.
// Side rules (spec/mesh.md §Build): each curve vertex gets one copy per
// sector of its star between curve edges; a copy is fixed to the mean of the
// side colours (and blur sigmas) of the curve edges bounding its sector,
// which at a plain curve point is exactly that side's colour; the free end
// of an open curve (one curve edge, not on the border) is not fixed. With no
// curves every vertex is 0 (black), like the raster renderer.
DCURVES_API Result<Mesh> build_mesh(const Document& doc, const MeshOptions& options = {});

// A small documented text format for embedding (spec/mesh.md):
// "dcurves-mesh 1", canvas, vertex lines "x y r g b sigma", triangle lines.
DCURVES_API std::string write_mesh_text(const Mesh& mesh);
DCURVES_API Result<Mesh> read_mesh_text(std::string_view text, const std::string& source_name = "<memory>");

}  // namespace dcurves
