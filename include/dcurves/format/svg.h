// SPDX-License-Identifier: GPL-3.0-or-later
// Reader and writer of the dcurves SVG format (spec/format.md, version 1.0).
// The reader parses XML (pugixml) once and resolves it into a Document;
// nothing downstream sees XML.
#pragma once

#include <dcurves/export.h>
#include <dcurves/format/document.h>
#include <dcurves/core/result.h>

#include <string>
#include <string_view>
#include <vector>

namespace dcurves {

// The XML namespace of the extension. Elements and attributes are found by
// this URI, never by prefix. The writer binds it to the prefix "dcv".
inline constexpr const char* kNamespaceUri = "urn:dcurves:diffusion-curves";
inline constexpr const char* kFormatVersion = "1.0";
// The version of files with dcv:witness (spec §5.6): 1.1 plus the witness.
// Our writer labels a file with the lowest version whose vocabulary it uses.
inline constexpr const char* kWitnessFormatVersion = "1.2";

// Something the reader repaired, with its location:
// the file is valid (spec §5.6: a mirror baked into d by another editor).
struct DCURVES_API ReadWarning {
  std::string file;  // empty when not from a file
  int line = 0;      // 1-based; 0 = unknown
  int column = 0;    // 1-based; 0 = unknown
  std::string message;
  // "file:line:column: warning: message" (the parts that are known).
  std::string to_string() const;
};

struct SvgReadOptions {
  Limits limits{};
  // Error messages name this file; set by read_svg_file().
  std::string source_name = "<memory>";
  // When set, the reader appends its warnings here (default: none kept).
  std::vector<ReadWarning>* warnings = nullptr;
};

DCURVES_API Result<Document> read_svg(std::string_view text, const SvgReadOptions& opt = {});
DCURVES_API Result<Document> read_svg_file(const std::string& path, SvgReadOptions opt = {});

struct SvgWriteOptions {
  // Numbers are written exactly by default (-1): the shortest text that
  // reads back as the same double, so read(write(d)) == d. A value >= 0
  // rounds instead to at most that many digits after the decimal point
  // (smaller files, not lossless). The canvas size and keyframe times are
  // always written exactly (rounded, they could read back as 0 or as equal).
  // Coordinates (canvas pixels).
  int coord_precision = -1;
  // Stop positions, colour components written as color(srgb ...), blur
  // sigmas, lifetimes and easing parameters.
  int attr_precision = -1;
  // Emit each curve as a visible stroke for viewers without the extension.
  bool fallback_strokes = true;
  double fallback_stroke_width = 1.0;  // canvas pixels
  // Embed doc.preview (if any) as an <image> under the strokes.
  bool embed_preview = true;
  // Write dcv:witness on every path (spec §5.6), so that a later reader
  // can undo a mirror or reverse that another editor baked into d; the file
  // is then labelled kWitnessFormatVersion. Off: a 1.0 file (1.1 for an
  // animation) that older readers accept.
  bool witness = true;
};

// Deterministic: the same Document and options always give the same bytes,
// and write(read(write(d))) == write(d); with the default (exact) options
// also read(write(d)) == d.
DCURVES_API std::string write_svg(const Document& doc, const SvgWriteOptions& opt = {});
// Writes atomically (temporary file in the same folder, then rename).
DCURVES_API Status write_svg_file(const Document& doc, const std::string& path,
                                  const SvgWriteOptions& opt = {});

// Sets the preview of an SVG file's text (spec §10) and returns the new
// text: the data of its <image dcv:role="preview"> is replaced, or, without
// one, a preview is inserted as the root's first child covering the viewBox
// (namespace declarations added as needed). Everything else is kept as it
// was parsed: comments, foreign elements and attributes, whitespace (the
// XML is re-serialized, so quoting and character references may change).
// Errors: Parse (malformed XML), Invalid (not SVG, two previews), Argument
// (preview not PNG/JPEG or empty).
DCURVES_API Result<std::string> set_svg_preview(std::string_view svg_text, const Preview& preview,
                                                const std::string& source_name = "<memory>");

}  // namespace dcurves
