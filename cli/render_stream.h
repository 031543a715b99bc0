// SPDX-License-Identifier: GPL-3.0-or-later
// Renders too big for memory (render --tile-size, or beyond
// kStreamPixels): the image rendered tile by tile (one plan shared) and
// streamed to a PNG written row by row, a tiled TIFF, or a Deep Zoom
// pyramid (.dzi) whose every level is rendered at its own size.
#pragma once

#include "progress.h"

#include <dcurves/core/result.h>
#include <dcurves/format/document.h>
#include <dcurves/image/image_io.h>
#include <dcurves/raster/render.h>

#include <memory>
#include <string>

namespace dcurves::cli {

// A full image beyond this many pixels streams (.png, .tif, .tiff): 16 Mpx
// (4096²), where an in-memory render needs ~2 GB (120 B/px with the blur,
// docs/PERFORMANCE.md "Memory"); a streamed one stays near its tiles' ~0.6 GB.
inline constexpr long long kStreamPixels = 1LL << 24;
// The side of a streamed render's tiles unless --tile-size gives it.
inline constexpr int kStreamTileSide = 1024;

// Whether `path`'s format can be streamed (.png, .tif, .tiff, .dzi).
bool can_stream(const std::string& path);

struct StreamStats {
  int width = 0, height = 0;
  long long tiles = 0;  // renders made (every level's, for .dzi)
};

// Renders `doc` with `ro` (no tile, no viewport) to `path` tile by tile,
// tiles of about tile_side px a side. `plan`: the shared plan of the full
// image (null: made here; ignored for .dzi levels but the top one).
// Progress: a "tile" group with the tiles done, the render stages inside.
Result<StreamStats> render_streamed(const Document& doc, const RenderOptions& ro, const std::string& path,
                                    const ImageWriteOptions& wo, int tile_side,
                                    std::shared_ptr<const RenderPlan> plan, ProgressReporter* progress);

}  // namespace dcurves::cli
