// SPDX-License-Identifier: GPL-3.0-or-later
// User strokes for intrinsic images (thesis Part IV ch. 7 §3.2.1): an SVG
// file of ordinary paths, each marking pixels of constant reflectance,
// constant illumination, or a fixed illumination value (spec/strokes.md).
// Reading resolves everything the solver needs: the kind, the constraint
// group (strokes of the same kind and the same stroke colour share one
// constraint, §3.2.1), the brush width and the centre lines, flattened to
// polylines in canvas coordinates (x right, y down, the canvas from (0,0) to
// (width,height); transforms and the viewBox applied). Nothing after the
// reader looks at XML.
#pragma once

#include <dcurves/core/result.h>
#include <dcurves/core/vec2.h>
#include <dcurves/export.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace dcurves {

struct ReadWarning;  // <dcurves/format/svg.h>

enum class StrokeKind : std::uint8_t {
  ConstantReflectance,   // §3.2.1 eq. 7.13–7.14: pixels of one reflectance
  ConstantIllumination,  // eq. 7.15: pixels of one illumination
  FixedIllumination,     // hard constraint s = value (eq. 7.16)
};

struct Stroke {
  StrokeKind kind = StrokeKind::ConstantReflectance;
  int group = 0;  // index into StrokeSet::groups
  // Centre lines in canvas units: each polyline has ≥ 1 point (one point:
  // a dot of the brush's size); curves are flattened to within 0.05 units.
  std::vector<std::vector<Vec2>> polylines;
  double width = 1;  // brush diameter in canvas units (stroke-width × transform scale), > 0
  // Closed subpaths with a fill other than none also cover their inside.
  bool filled = false;
  std::vector<std::vector<Vec2>> fill_polygons;  // the filled subpaths, closed implicitly
};

// One constraint: every stroke of one kind and one stroke colour.
struct StrokeGroup {
  StrokeKind kind = StrokeKind::ConstantReflectance;
  std::array<float, 3> color{0, 0, 0};  // the stroke paint, sRGB-encoded in [0,1]
  // FixedIllumination only: the illumination value per channel (linear light,
  // 1 = fully lit); a single number in the file gives three equal values.
  std::array<float, 3> value{1, 1, 1};
};

struct StrokeSet {
  double width = 0, height = 0;  // the canvas (viewBox size, else width/height), > 0
  std::vector<Stroke> strokes;   // document order
  std::vector<StrokeGroup> groups;
};

struct StrokeReadOptions {
  std::size_t max_strokes = 100000;       // Limit beyond
  std::size_t max_points = 10000000;      // flattened points in all, Limit beyond
  double max_canvas = 1 << 20;            // canvas width or height, Limit beyond
  std::string file;                       // names the file in errors and warnings
};

// Errors: Parse (XML, path data, numbers, colours), Invalid (no usable
// canvas size, a bad dcv:constraint or dcv:illumination value), Limit.
// Paths with no constraint are skipped with a warning.
DCURVES_API Result<StrokeSet> read_strokes(std::string_view svg, const StrokeReadOptions& options = {},
                                           std::vector<ReadWarning>* warnings = nullptr);
DCURVES_API Result<StrokeSet> read_strokes_file(const std::string& path, StrokeReadOptions options = {},
                                                std::vector<ReadWarning>* warnings = nullptr);
// The strokes as an SVG that read_strokes reads back to the same set (paths
// of straight segments, a <g> per group); for scripted strokes.
DCURVES_API std::string write_strokes(const StrokeSet& strokes);

// The pixels each group covers on a width×height image (pixel (i,j) has its
// centre at canvas ((j+½)/scale_x, (i+½)/scale_y), scale = image/canvas
// size): within
// width/2 of a centre line (in canvas units), or inside a filled polygon (even-odd). Sorted
// k = i·width + j, no repeats; strokes outside the image cover nothing.
// Argument when the canvas's aspect ratio differs from the image's by more
// than 1 % (the strokes were drawn on another picture).
struct StrokeCoverage {
  std::vector<std::vector<std::uint32_t>> pixels;  // per group
  double scale_x = 1, scale_y = 1;                  // image pixels per canvas unit
};
DCURVES_API Result<StrokeCoverage> cover_strokes(const StrokeSet& strokes, int width, int height);

}  // namespace dcurves
