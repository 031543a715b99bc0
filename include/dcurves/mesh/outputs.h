// SPDX-License-Identifier: GPL-3.0-or-later
// Outputs of a solved mesh (mesh.h): raster images at any size, a PDF page
// with a Gouraud-shaded triangle mesh (shading type 4), and a plain SVG of
// flat triangles (spec/format.md "PDF and mesh exports").
#pragma once

#include <dcurves/export.h>
#include <dcurves/core/result.h>
#include <dcurves/mesh/mesh.h>
#include <dcurves/raster/render.h>

#include <optional>
#include <string>
#include <vector>

namespace dcurves {

// Colour and blur sigma of a W x H raster of the rectangle `rect` (canvas
// px; default the whole canvas), output pixel (i, j) sampled at its centre
// (x0 + (j+.5) w/W, y0 + (i+.5) h/H) as render() does. Each centre takes the
// barycentric interpolation of its triangle's corners; coverage follows the
// top-left rule on vertices snapped to 1/256 output px, so every centre in
// the mesh is drawn by exactly one triangle. Centres outside every triangle
// keep the value 0 (sigma 0).
struct MeshRaster {
  Image image;
  std::vector<float> sigma;  // canvas px, row-major like image
};
// Errors: Argument for a bad size, rect or mesh (an index out of range,
// mismatched array sizes), threads < 0. threads = 0: all hardware threads.
DCURVES_API Result<MeshRaster> rasterize_mesh(const Mesh& mesh, int width, int height,
                                              const std::optional<Viewport>& rect = {},
                                              int threads = 0);
// Same, into `out`, whose buffers are reused when the size is unchanged
// (repeated renders skip the allocation and its page faults, which cost
// more than the rasterization itself at 4096 px).
DCURVES_API Status rasterize_mesh(const Mesh& mesh, int width, int height, MeshRaster& out,
                                  const std::optional<Viewport>& rect = {}, int threads = 0);

// The FEM renderer: rasterize_mesh at the size render() would give for the
// mesh's canvas (width/height/scale/viewport as in RenderOptions), then,
// unless options.blur is false, apply_blur with sigma scaled to output px
// (a margin around a viewport keeps the blur's border out of the image, as
// in render()). solver, tolerance, offset and preview are ignored.
DCURVES_API Result<Image> render_mesh(const Mesh& mesh, const RenderOptions& options = {});

// How blur reaches the vector exports, which cannot blur. Fit and Sample
// work from the blurred FEM raster at 2 output px per canvas px (longest
// side <= 4096); a mesh without blur keeps its colours in every mode.
enum class ExportBlur {
  // Least-squares fit of the mesh's linear interpolation to that raster's
  // pixel centres, each vertex pulled weakly (weight 0.05 of one centre)
  // towards its Sample colour. The default: closest to the raster on every
  // peer sample (spec/format.md §18).
  Fit,
  // Each vertex takes the raster's colour at its position; a curve vertex
  // (a copy per side at one position) samples a third of its mean edge
  // length into its own side, so sharp edges stay sharp.
  Sample,
  // The unblurred diffusion colours of the mesh.
  None,
};

// The vertex colours the exports use (one per mesh vertex).
DCURVES_API Result<std::vector<Rgb>> export_colors(const Mesh& mesh, ExportBlur blur,
                                                   int threads = 0);

struct PdfOptions {
  ExportBlur blur = ExportBlur::Fit;
  bool compress = true;  // FlateDecode the shading stream
  int threads = 0;
};
// A one-page PDF 1.4: the page is the canvas at 1 canvas px = 1 pt (scaled
// down to fit 14400 pt, PDF's usual page limit, on the longer side), painted
// by `sh` with one shading type 4 (free-form Gouraud triangles: 32-bit
// coordinates, 16-bit DeviceRGB components, flag 0 on every vertex).
DCURVES_API Result<std::string> write_mesh_pdf(const Mesh& mesh, const PdfOptions& options = {});

struct MeshSvgOptions {
  ExportBlur blur = ExportBlur::Fit;
  // Splitting, off by default (max_split 1; our meshes are fine near
  // curves): a triangle whose corner colours differ by more than step (max
  // over channels, 0..1) is split into n² similar triangles, n = ceil(diff /
  // step) <= max_split, each filled with the colour at its centroid.
  double step = 3.0 / 255;
  int max_split = 1;
  // Seams: anti-aliased abutting triangles let the background through their
  // shared edges. Each triangle is also stroked in its own colour, this wide
  // (canvas px; 0: no stroke); with underlay the stroked triangles form a
  // first layer under an exact copy without stroke (twice the size, no
  // stroke spills across curves), else the stroke is on the only copy.
  double stroke = 1;
  bool underlay = true;
  int threads = 0;
};
// A plain SVG 1.1 of flat-filled triangles (no dcv extension; fill and
// stroke are currentColor, each path's colour its color attribute), viewBox
// the canvas. Errors: Argument for a bad mesh or options.
DCURVES_API Result<std::string> write_mesh_svg(const Mesh& mesh, const MeshSvgOptions& options = {});

}  // namespace dcurves
