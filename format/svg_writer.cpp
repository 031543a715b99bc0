// SPDX-License-Identifier: GPL-3.0-or-later
// dcurves SVG writer: a fixed layout (2-space indent, '\n', fixed attribute
// order; numbers exact, or rounded to a fixed precision on request), so
// equal documents give equal bytes and write(read(write(d))) == write(d).
#include <dcurves/format/animation.h>
#include <dcurves/format/io.h>
#include <dcurves/format/svg.h>

#include "base64.h"
#include "number.h"
#include "svg_color.h"
#include "witness.h"

#include <string>
#include <vector>

namespace dcurves {

namespace {

// Appends s as XML attribute text (quotes, markup and line breaks escaped).
void append_escaped(std::string& out, std::string_view s) {
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\t': out += "&#9;"; break;
      case '\n': out += "&#10;"; break;
      case '\r': out += "&#13;"; break;
      default: out += c;
    }
  }
}

void attr(std::string& out, const char* name, std::string_view value) {
  out += ' ';
  out += name;
  out += "=\"";
  append_escaped(out, value);
  out += '"';
}

std::string number(double v, int precision) { return detail::format_number(v, precision); }

void append_point(std::string& out, const Vec2& p, int precision) {
  detail::append_number(out, p.x, precision);
  out += ',';
  detail::append_number(out, p.y, precision);
}

// "M x,y C x,y x,y x,y ..." with one C for all segments, then "Z" if closed.
std::string path_data(const Curve& c, int precision) {
  std::string d;
  if (c.points.empty()) return d;
  d += "M ";
  append_point(d, c.points[0], precision);
  if (c.points.size() > 1) d += " C";
  for (std::size_t i = 1; i < c.points.size(); ++i) {
    d += ' ';
    append_point(d, c.points[i], precision);
  }
  if (c.closed) d += " Z";
  return d;
}

// dcv:witness of the geometry as written in d (spec §5.6), so that a rounded
// file reads back to the same witness and rewrites to the same bytes.
std::string witness_text(const Curve& c, int precision) {
  if (precision < 0) return detail::format_witness(detail::witness_of(c.points));
  std::vector<Vec2> pts = c.points;
  for (Vec2& p : pts)
    for (double* v : {&p.x, &p.y}) {
      std::size_t pos = 0;
      if (!detail::parse_number(detail::format_number(*v, precision), pos, *v)) *v = 0;
    }
  return detail::format_witness(detail::witness_of(pts));
}

std::string color_stops(const std::vector<ColorStop>& stops, int precision) {
  std::string s;
  for (std::size_t i = 0; i < stops.size(); ++i) {
    if (i > 0) s += ';';
    detail::append_number(s, stops[i].pos, precision);
    s += ' ';
    detail::append_color(s, stops[i].color, precision);
  }
  return s;
}

std::string blur_stops(const std::vector<BlurStop>& stops, int precision) {
  std::string s;
  for (std::size_t i = 0; i < stops.size(); ++i) {
    if (i > 0) s += ';';
    detail::append_number(s, stops[i].pos, precision);
    s += ' ';
    detail::append_number(s, stops[i].sigma, precision);
  }
  return s;
}

// The XML declaration and the root start tag (spec §12). The size is exact
// whatever the precision: rounded, a small canvas would read back as 0.
std::string root_start(const Canvas& canvas, DiffusionSpace space, const char* version) {
  const std::string w = number(canvas.width, detail::kExact), h = number(canvas.height, detail::kExact);
  std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg";
  attr(out, "xmlns", "http://www.w3.org/2000/svg");
  attr(out, "xmlns:xlink", "http://www.w3.org/1999/xlink");
  attr(out, "xmlns:dcv", kNamespaceUri);
  attr(out, "dcv:version", version);
  attr(out, "dcv:space", diffusion_space_name(space));
  attr(out, "width", w);
  attr(out, "height", h);
  attr(out, "viewBox", "0 0 " + w + " " + h);
  out += ">\n";
  return out;
}

// The fallback-stroke group's attributes (spec §10).
void stroke_group_attrs(std::string& out) {
  attr(out, "fill", "none");
  attr(out, "stroke-linecap", "round");
  attr(out, "stroke-linejoin", "round");
}

// One <path> per curve, indented by four spaces.
void append_curves(std::string& out, const std::vector<Curve>& curves, const SvgWriteOptions& opt) {
  const int cp = opt.coord_precision, ap = opt.attr_precision;
  for (const Curve& c : curves) {
    out += "    <path";
    attr(out, "dcv:id", c.id);
    attr(out, "d", path_data(c, cp));
    attr(out, "dcv:left", color_stops(c.left, ap));
    attr(out, "dcv:right", color_stops(c.right, ap));
    if (!c.blur.empty()) attr(out, "dcv:blur", blur_stops(c.blur, ap));
    if (c.lifetime) attr(out, "dcv:lifetime", number(*c.lifetime, ap));
    if (opt.witness) attr(out, "dcv:witness", witness_text(c, cp));
    if (opt.fallback_strokes) {
      attr(out, "stroke", detail::hex_color((c.left_color(0.5) + c.right_color(0.5)) * 0.5));
      attr(out, "stroke-width", number(opt.fallback_stroke_width, cp));
    }
    out += "/>\n";
  }
}

}  // namespace

std::string write_svg(const Document& doc, const SvgWriteOptions& opt) {
  const std::string w = number(doc.canvas.width, detail::kExact);
  const std::string h = number(doc.canvas.height, detail::kExact);
  std::string out = root_start(doc.canvas, doc.space, opt.witness ? kWitnessFormatVersion : kFormatVersion);
  {  // ~20 bytes per number: one allocation instead of ~20 doublings
    std::size_t guess = out.size() + 256;
    for (const Curve& c : doc.curves)
      guess += 128 + 40 * c.points.size() + 64 * (c.left.size() + c.right.size()) + 40 * c.blur.size();
    if (doc.preview && opt.embed_preview) guess += doc.preview->data.size() * 4 / 3 + 256;
    out.reserve(guess);
  }
  if (doc.preview && opt.embed_preview) {
    out += "  <image";
    attr(out, "dcv:role", "preview");
    attr(out, "x", "0");
    attr(out, "y", "0");
    attr(out, "width", w);
    attr(out, "height", h);
    attr(out, "preserveAspectRatio", "none");
    attr(out, "xlink:href", "data:" + doc.preview->mime + ";base64," +
                                detail::base64_encode(doc.preview->data));
    out += "/>\n";
  }
  out += "  <g";
  stroke_group_attrs(out);
  out += ">\n";
  append_curves(out, doc.curves, opt);
  out += "  </g>\n</svg>\n";
  return out;
}

// One <g dcv:keyframe> per keyframe; all but the first display="none", so
// plain viewers show the first keyframe (spec §17 "Animation").
std::string write_animation(const Animation& anim, const SvgWriteOptions& opt) {
  std::string out =
      root_start(anim.canvas, anim.space, opt.witness ? kWitnessFormatVersion : kAnimationFormatVersion);
  for (std::size_t k = 0; k < anim.keyframes.size(); ++k) {
    const Keyframe& kf = anim.keyframes[k];
    out += "  <g";
    // Exact whatever the precision: rounded, close times would read back equal.
    attr(out, "dcv:keyframe", number(kf.time, detail::kExact));
    if (kf.easing.kind != Easing::Linear)
      attr(out, "dcv:easing", format_easing(kf.easing, opt.attr_precision));
    if (k > 0) attr(out, "display", "none");
    stroke_group_attrs(out);
    out += ">\n";
    append_curves(out, kf.curves, opt);
    out += "  </g>\n";
  }
  out += "</svg>\n";
  return out;
}

Status write_animation_file(const Animation& anim, const std::string& path, const SvgWriteOptions& opt) {
  return write_document_text(path, write_animation(anim, opt));
}

Status write_svg_file(const Document& doc, const std::string& path, const SvgWriteOptions& opt) {
  return write_document_text(path, write_svg(doc, opt));
}

}  // namespace dcurves
