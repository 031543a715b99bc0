// SPDX-License-Identifier: GPL-3.0-or-later
// The resolved diffusion-curve document (thesis ch. 3 §2.1): the one type that
// renderers, filters and writers read. Readers produce it already resolved:
//  - coordinates are absolute canvas pixels: the canvas is [0,width]x[0,height],
//    y down; pixel (i, j) covers [j, j+1] x [i, i+1] (viewBox and every
//    transform are already applied);
//  - geometry is cubic Béziers only: points has 3n+1 entries, joints shared;
//  - stop positions are fractions of the curve's arc length in [0,1], sorted;
//  - colours are decoded sRGB-encoded values in [0,1] (not linearised);
//  - blur sigmas are Gaussian standard deviations in canvas pixels.
// Left/right: for a walker following the curve in increasing parameter on the
// upright (y-down) canvas, the left side is on the left hand. With tangent
// T = (tx, ty) the left normal is (ty, -tx) in canvas coordinates.
#pragma once

#include <dcurves/export.h>
#include <dcurves/core/file.h>
#include <dcurves/core/result.h>
#include <dcurves/core/vec2.h>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace dcurves {

using Rgb = glm::dvec3;  // sRGB-encoded components in [0,1]

struct ColorStop {
  double pos = 0;  // arc-length fraction in [0,1]
  Rgb color{0, 0, 0};
  bool operator==(const ColorStop&) const = default;
};

struct BlurStop {
  double pos = 0;    // arc-length fraction in [0,1]
  double sigma = 0;  // Gaussian standard deviation, canvas pixels, >= 0
  bool operator==(const BlurStop&) const = default;
};

// The colour space in which colours are diffused (spec: dcv:space).
// Version 1.0 renderers implement Srgb (the thesis's choice); the others are
// reserved syntax that readers accept and renderers may refuse.
enum class DiffusionSpace { Srgb, LinearSrgb, Oklab };
DCURVES_API const char* diffusion_space_name(DiffusionSpace s);

struct DCURVES_API Curve {
  std::string id;             // stable id, unique within the document
  std::vector<Vec2> points;   // 3n+1 cubic Bézier control points, n >= 1
  bool closed = false;        // last point equals the first; drawn as a loop
  std::vector<ColorStop> left;   // >= 1 stop, sorted by pos
  std::vector<ColorStop> right;  // >= 1 stop, sorted by pos
  std::vector<BlurStop> blur;    // sorted by pos; empty means sigma 0
  std::optional<double> lifetime;  // importance from vectorization, >= 0

  std::size_t segment_count() const { return points.empty() ? 0 : (points.size() - 1) / 3; }
  std::array<Vec2, 4> segment(std::size_t i) const {
    return {points[3 * i], points[3 * i + 1], points[3 * i + 2], points[3 * i + 3]};
  }
  // Attribute values at arc-length fraction s (linear interpolation between
  // stops; constant beyond the first and last stop; a pair of stops at one
  // position makes a step, the later stop wins at that position).
  Rgb left_color(double s) const;
  Rgb right_color(double s) const;
  double blur_sigma(double s) const;

  bool operator==(const Curve&) const = default;
};

struct DCURVES_API Canvas {
  double width = 0;   // canvas pixels (> 0)
  double height = 0;  // canvas pixels (> 0)
  // Default raster size: ceil of the canvas size.
  int pixel_width() const;
  int pixel_height() const;
  bool operator==(const Canvas&) const = default;
};

// An embedded raster preview (the fallback for viewers without the extension).
struct Preview {
  std::string mime = "image/png";
  std::vector<std::uint8_t> data;  // encoded image bytes
  bool operator==(const Preview&) const = default;
};

struct DCURVES_API Document {
  Canvas canvas;
  DiffusionSpace space = DiffusionSpace::Srgb;
  std::vector<Curve> curves;
  std::optional<Preview> preview;

  bool operator==(const Document&) const = default;
};

// Limits on untrusted input; readers and validate() enforce them.
struct Limits {
  double max_canvas_side = 65536;          // canvas pixels, each side
  double max_canvas_pixels = 268435456.0;  // width*height (2^28)
  std::size_t max_curves = 1000000;
  std::size_t max_segments_per_curve = 1000000;
  std::size_t max_stops_per_curve = 65536; // each of left, right, blur
  std::size_t max_file_bytes = kDefaultMaxFileBytes; // 256 MiB
  // |x|, |y| of control points, canvas pixels. It bounds every segment's
  // length (< 6·sqrt(2)·max_coordinate), so arc lengths stay finite and
  // cheap; readers check it before measuring any length.
  double max_coordinate = 1e7;
  // Blur sigma, canvas pixels. A blur far beyond the largest canvas
  // (max_canvas_side) already averages the whole image, so nothing
  // renderable is refused.
  double max_blur = 1e7;
};

// Checks every invariant listed at the top of this header and the limits;
// the first violation is returned (file/line left empty: no source location).
DCURVES_API Status validate(const Document& doc, const Limits& limits = {});

// Sorts stops by position (stable), clamps positions to [0,1]. Used by
// importers of tolerant formats; our own reader rejects unsorted input.
DCURVES_API void normalize_stops(Curve& c);

}  // namespace dcurves
