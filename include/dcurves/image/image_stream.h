// SPDX-License-Identifier: GPL-3.0-or-later
// Images too big for memory, written as they are rendered: the caller hands
// over rectangles of the W x H image (the tiles of a tiled render) band by
// band, and the writer keeps only the current band of full-width rows
// (quantized: W x band height x 3 bytes at 8 bits, twice that at 16).
//
// Formats: .png (libspng's progressive encoder, one row at a time, 8 or 16
// bit), .tif/.tiff (the OpenImageIO plugin: tiled TIFF, zip-compressed,
// BigTIFF beyond 2 GiB of pixels, 8 or 16 bit). Atomic like write_image():
// a temporary file beside the target, renamed by commit(); on any error
// (a full disk included) or without commit() nothing is left under the
// final name and an old file there is kept.
#pragma once

#include <dcurves/core/image.h>
#include <dcurves/core/result.h>
#include <dcurves/export.h>
#include <dcurves/image/image_io.h>

#include <memory>
#include <string>

namespace dcurves {

class DCURVES_API ImageStreamWriter {
 public:
  // A writer for a W x H image at `path` (.png, .tif, .tiff; options.bits 8
  // or 16, options.dpi and options.force as in write_image). Errors:
  // Argument (format, size), Io (the temporary file), Unsupported (TIFF
  // without the plugin).
  static Result<std::unique_ptr<ImageStreamWriter>> create(const std::string& path, int width, int height,
                                                          const ImageWriteOptions& options = {});
  ~ImageStreamWriter();

  // The pixels [x0, x0+w) x [y0, y0+h) of the image (w, h: tile's size).
  // Rectangles come band by band, top to bottom: each band is a run of rows
  // [y0, y0+h) covered, without overlap, by rectangles of that same y0 and
  // h (any order within the band); the next band starts at the last one's
  // end. A band's rows are encoded when the band is complete. Argument
  // error for a rectangle that breaks this rule; Io for a write failure
  // (the temporary file is then gone).
  Status write(const Image& tile, int x0, int y0);
  // Every row written: finishes the file and renames it to the target.
  Status commit();
  // Removes the temporary file (what the destructor does without commit).
  void discard();

  int width() const;
  int height() const;

  struct Impl;

 private:
  explicit ImageStreamWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// Deep Zoom (the .dzi of OpenSeadragon and other web viewers): NAME.dzi and
// NAME_files/LEVEL/COL_ROW.png. Level L (0 .. max_level, max_level =
// ceil(log2(max(W, H)))) is ceil(W / 2^(max_level−L)) x ceil(H / 2^(...));
// its tiles cover tile_size x tile_size px each, plus `overlap` px on each
// side that has a neighbour. The caller renders each level at its size
// (never downsampled) and hands it over band by band as for
// ImageStreamWriter. Everything goes to a temporary folder beside the
// target, renamed (with the .dzi, written atomically) by commit().
struct DeepZoomOptions {
  int tile_size = 254;
  int overlap = 1;
};
struct DeepZoomLevel {
  int level = 0, width = 0, height = 0;
};
// The levels of a W x H image, 0 (1 x 1) first.
DCURVES_API std::vector<DeepZoomLevel> deep_zoom_levels(int width, int height);
// The .dzi XML of a W x H image.
DCURVES_API std::string deep_zoom_xml(int width, int height, const DeepZoomOptions& options = {});

class DCURVES_API DeepZoomWriter {
 public:
  // `path` ends in .dzi. Errors: Argument (name, size, options), Io.
  static Result<std::unique_ptr<DeepZoomWriter>> create(const std::string& path, int width, int height,
                                                       const DeepZoomOptions& options = {}, bool force = false);
  ~DeepZoomWriter();
  // Starts level `level` (levels in any order, each once). Its rectangles
  // then go to write(), band by band as ImageStreamWriter::write().
  Status begin_level(int level);
  Status write(const Image& tile, int x0, int y0);
  // Every level written: the folder and the .dzi renamed into place.
  Status commit();
  void discard();

  struct Impl;

 private:
  explicit DeepZoomWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace dcurves
