// SPDX-License-Identifier: GPL-3.0-or-later
// Pixel chains from a binary edge mask (thesis ch. 3 §3.3, "we connect
// pixel-chains from the edge map"): redundant pixels are removed so that
// lines are 8-connected and one pixel thin, then traced into chains that end at free ends and at
// junctions (a junction pixel ends every chain that meets it, so curves
// meeting there share that point); what is left are closed loops.
// Public: the abstraction filters (convert/) trace their edges with it too.
#pragma once

#include <dcurves/export.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace dcurves::chains {

struct Pixel {
  int x = 0, y = 0;  // column, row
  bool operator==(const Pixel&) const = default;
};

struct Chain {
  std::vector<Pixel> pixels;  // consecutive pixels are 8-neighbours
  bool closed = false;        // the last pixel is an 8-neighbour of the first
};

struct ChainStats {
  std::size_t pixels = 0;     // mask pixels after thinning
  std::size_t dropped_short = 0;
};

// mask: W·H bytes, non-zero = edge. Chains with fewer than min_pixels pixels
// are dropped (despeckle). Deterministic: chains come in raster order of
// their first pixel.
DCURVES_API std::vector<Chain> trace_chains(const std::uint8_t* mask, int width, int height, int min_pixels,
                                ChainStats* stats = nullptr);

}  // namespace dcurves::chains
