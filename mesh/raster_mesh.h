// SPDX-License-Identifier: GPL-3.0-or-later
// Private helpers shared by the mesh outputs (raster_mesh.cpp, pdf.cpp,
// svg_mesh.cpp).
#pragma once

#include <dcurves/export.h>

#include <dcurves/mesh/mesh.h>
#include <dcurves/raster/render.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace dcurves::meshout {

// Argument error unless the canvas is positive and finite, the per-vertex
// arrays have one entry per position, positions are finite and every
// triangle index is in range.
DCURVES_TEST_API Status check_mesh(const Mesh& mesh);

// Worker count: `threads`, or the hardware's when 0.
DCURVES_TEST_API int thread_count(int threads);

// A number for PDF/SVG text: at most `decimals` decimals, no trailing zeros,
// no exponent, "-0" written as "0".
DCURVES_TEST_API std::string number(double v, int decimals);

// How many triangles cover each pixel centre (saturating at 255), by the
// rasterizer's own coverage code: 1 everywhere on a mesh without cracks or
// overlaps (tests).
DCURVES_TEST_API Result<std::vector<std::uint8_t>> coverage_count(const Mesh& mesh, int width, int height,
                                                 const std::optional<Viewport>& rect, int threads);

}  // namespace dcurves::meshout
