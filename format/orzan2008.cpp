// SPDX-License-Identifier: GPL-3.0-or-later
// The 2008 prototype's <curve_set> XML (thesis ch. 3 §2.1 data structure:
// Bézier control points, left/right colour control points and blur control
// points placed along the curve by a parametric position).
//
// Mapping to the Document (checked on the five peer files):
//  - canvas point = (y, x): attribute x is the row, y the column. Canvas
//    width = image_width: fish.xml (image_width 695, image_height 462) has its
//    y attributes in [1, 693] and its x attributes in [-0.58, 465.2].
//  - colour = (B, G, R) / 255: attribute B holds red, R holds blue. Values
//    outside 0..255 are errors (the files hold integers; fractions pass).
//  - position: globalID = 10 (segment + t); converted to an arc-length
//    fraction with ArcLength::fraction_from_global(globalID / 10).
//  - left/right need no swap. In the file's (x, y) frame the left normal is
//    (-dy/dt, dx/dt). Canvas (X, Y) = (y, x), so the canvas tangent is
//    (tx, ty) = (dy/dt, dx/dt) and the file's left normal has canvas
//    components (X, Y) = (dx/dt, -dy/dt) = (ty, -tx): document.h's left normal.
//  - best_scale value = blur sigma in canvas pixels (the thesis's blur value
//    is the Gaussian sigma); lifetime = Curve::lifetime.
//  - nb_* attributes are ignored: the children are counted (real files may
//    disagree with their counts).
//  - a curve whose last control point equals its first (to 1e-9 pixel) is
//    closed; its last point is then set exactly to the first.
#include <dcurves/format/geometry.h>
#include <dcurves/format/io.h>
#include <dcurves/format/orzan2008.h>

#include "number.h"
#include "readers.h"
#include "xml_util.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace dcurves {

namespace {

using detail::SourceMap;

// A stop as read: its raw globalID and its colour or blur value.
struct RawStop {
  double id = 0;
  Rgb color{0};
  double sigma = 0;
};

// Reads a required numeric attribute of element e.
Result<double> number_attr(const SourceMap& map, const pugi::xml_node& e, const char* name) {
  pugi::xml_attribute a = e.attribute(name);
  if (!a)
    return map.error_at(e, ErrorCode::Invalid,
                        std::string("<") + e.name() + "> has no attribute " + name);
  std::optional<double> v = detail::parse_number_full(a.value());
  if (!v)
    return map.error_at(e, ErrorCode::Parse,
                        std::string("<") + e.name() + "> attribute " + name + "=\"" + a.value() +
                            "\" is not a number");
  return *v;
}

// The elements named `item` under the child set `set` of curve c, checked
// against the stop limit. A missing set is an empty one.
Result<std::vector<pugi::xml_node>> items(const SourceMap& map, const pugi::xml_node& c,
                                          const char* set, const char* item, std::size_t limit) {
  std::vector<pugi::xml_node> out;
  for (pugi::xml_node e = c.child(set).child(item); e; e = e.next_sibling(item)) {
    if (out.size() == limit)
      return map.error_at(e, ErrorCode::Limit,
                          std::string("more than ") + std::to_string(limit) + " <" + item +
                              "> elements in one curve");
    out.push_back(e);
  }
  return out;
}

// Stable sort by id (duplicates keep file order), then scale.
void order_ids(std::vector<RawStop>& stops, double scale) {
  std::stable_sort(stops.begin(), stops.end(),
                   [](const RawStop& a, const RawStop& b) { return a.id < b.id; });
  for (RawStop& s : stops) s.id *= scale;
}

Result<std::vector<RawStop>> read_colors(const SourceMap& map, const pugi::xml_node& c,
                                         const char* set, const char* item, const Limits& lim) {
  auto nodes = items(map, c, set, item, lim.max_stops_per_curve);
  if (!nodes) return nodes.error();
  if (nodes->empty())
    return map.error_at(c, ErrorCode::Invalid, std::string("curve has no <") + item + ">");
  std::vector<RawStop> out;
  out.reserve(nodes->size());
  for (const pugi::xml_node& e : *nodes) {
    RawStop s;
    // Attribute B is red, R is blue (the prototype's swap).
    static constexpr const char* kChannel[3] = {"B", "G", "R"};
    for (int k = 0; k < 3; ++k) {
      auto v = number_attr(map, e, kChannel[k]);
      if (!v) return v.error();
      if (*v < 0 || *v > 255)
        return map.error_at(e, ErrorCode::Invalid,
                            std::string("<") + item + "> " + kChannel[k] + " is outside 0..255");
      s.color[k] = *v / 255.0;
    }
    auto id = number_attr(map, e, "globalID");
    if (!id) return id.error();
    s.id = *id;
    out.push_back(s);
  }
  return out;
}

Result<std::vector<RawStop>> read_blur(const SourceMap& map, const pugi::xml_node& c,
                                       const Limits& lim) {
  auto nodes = items(map, c, "blur_points_set", "best_scale", lim.max_stops_per_curve);
  if (!nodes) return nodes.error();
  std::vector<RawStop> out;
  out.reserve(nodes->size());
  for (const pugi::xml_node& e : *nodes) {
    RawStop s;
    auto v = number_attr(map, e, "value");
    if (!v) return v.error();
    if (*v < 0) return map.error_at(e, ErrorCode::Invalid, "<best_scale> value is negative");
    s.sigma = *v;
    auto id = number_attr(map, e, "globalID");
    if (!id) return id.error();
    s.id = *id;
    out.push_back(s);
  }
  return out;
}

Result<Curve> read_curve(const SourceMap& map, const pugi::xml_node& c, std::size_t index,
                         const Limits& lim) {
  Curve curve;
  curve.id = "c";
  curve.id += std::to_string(index);
  // 3 x segments + 1 points; the cap keeps 3 x limit from overflowing.
  const std::size_t max_points = 3 * std::min(lim.max_segments_per_curve, std::numeric_limits<std::size_t>::max() / 4) + 1;
  for (pugi::xml_node p = c.child("control_points_set").child("control_point"); p;
       p = p.next_sibling("control_point")) {
    if (curve.points.size() == max_points)
      return map.error_at(p, ErrorCode::Limit,
                          "more than " + std::to_string(lim.max_segments_per_curve) +
                              " segments in one curve");
    auto x = number_attr(map, p, "x");
    if (!x) return x.error();
    auto y = number_attr(map, p, "y");
    if (!y) return y.error();
    // Checked before any arc length is measured (ArcLength below).
    if (std::abs(*x) > lim.max_coordinate || std::abs(*y) > lim.max_coordinate)
      return map.error_at(p, ErrorCode::Limit,
                          "<control_point> lies beyond the coordinate limit of " +
                              detail::format_shortest(lim.max_coordinate) + " px");
    curve.points.emplace_back(*y, *x);  // x is the row, y the column
  }
  const std::size_t np = curve.points.size();
  if (np < 4)
    return map.error_at(c, ErrorCode::Invalid,
                        "curve has " + std::to_string(np) + " control points, needs at least 4");
  if ((np - 1) % 3 != 0)
    return map.error_at(c, ErrorCode::Invalid,
                        "curve has " + std::to_string(np) +
                            " control points, a cubic Bézier spline needs 3k+1");
  Vec2 d = curve.points.back() - curve.points.front();
  if (std::abs(d.x) <= 1e-9 && std::abs(d.y) <= 1e-9) {
    curve.closed = true;
    curve.points.back() = curve.points.front();
  }
  if (c.attribute("lifetime")) {
    auto v = number_attr(map, c, "lifetime");
    if (!v) return v.error();
    if (*v < 0) return map.error_at(c, ErrorCode::Invalid, "curve lifetime is negative");
    curve.lifetime = *v;
  }

  auto left = read_colors(map, c, "left_colors_set", "left_color", lim);
  if (!left) return left.error();
  auto right = read_colors(map, c, "right_colors_set", "right_color", lim);
  if (!right) return right.error();
  auto blur = read_blur(map, c, lim);
  if (!blur) return blur.error();

  // Positions: the largest id of the curve decides the scale. When it is far
  // above 10 x segments (more than 1.5x: another tool's scale) every id is
  // rescaled so that it maps to 10 x segments; otherwise ids are used as they
  // are. Then sort (stable: duplicates keep file order, a step); the
  // conversion to a fraction clamps g = id / 10 to [0, segments].
  const double max_id = 10.0 * static_cast<double>(curve.segment_count());
  double largest = 0;
  for (const auto* set : {&*left, &*right, &*blur})
    for (const RawStop& s : *set) largest = std::max(largest, s.id);
  const double scale = largest > 1.5 * max_id ? max_id / largest : 1.0;
  const ArcLength al(curve);
  auto pos = [&](double id) { return al.fraction_from_global(id / 10.0); };
  order_ids(*left, scale);
  order_ids(*right, scale);
  order_ids(*blur, scale);
  for (const RawStop& s : *left) curve.left.push_back({pos(s.id), s.color});
  for (const RawStop& s : *right) curve.right.push_back({pos(s.id), s.color});
  for (const RawStop& s : *blur) curve.blur.push_back({pos(s.id), s.sigma});
  return curve;
}

// Appends ` name="v"` (precision: detail::append_number; kExact for every
// non-integer value, so numbers read back as written).
void attr(std::string& out, const char* name, double v, int precision) {
  out += ' ';
  out += name;
  out += "=\"";
  detail::append_number(out, v, precision);
  out += '"';
}

void write_color(std::string& out, const char* item, const ColorStop& s, const ArcLength& al) {
  auto byte = [](double c) { return std::round(std::clamp(c, 0.0, 1.0) * 255.0); };
  out += "   <";
  out += item;
  attr(out, "R", byte(s.color.b), 0);  // R holds blue, B holds red
  attr(out, "G", byte(s.color.g), 0);
  attr(out, "B", byte(s.color.r), 0);
  attr(out, "globalID", 10.0 * al.global_from_fraction(s.pos), detail::kExact);
  out += " />\n";
}

// `owned`, where given, holds `text` and is parsed in place.
Result<Document> read_impl(std::string_view text, std::string* owned, const Orzan2008ReadOptions& opt) {
  const Limits& lim = opt.limits;
  if (text.size() > lim.max_file_bytes)
    return make_error(ErrorCode::Limit,
                      "input is larger than the limit of " + std::to_string(lim.max_file_bytes) +
                          " bytes",
                      opt.source_name);
  SourceMap map(text, opt.source_name);
  pugi::xml_document xml;
  if (auto st = owned ? detail::parse_xml_inplace(*owned, map, xml) : detail::parse_xml(text, map, xml); !st)
    return st.error();
  pugi::xml_node root = xml.document_element();
  if (!root) return make_error(ErrorCode::Parse, "no root element", opt.source_name, 1, 1);
  if (std::strcmp(root.name(), "curve_set") != 0)
    return map.error_at(root, ErrorCode::Invalid,
                        std::string("root element is <") + root.name() + ">, expected <curve_set>");

  Document doc;
  auto w = number_attr(map, root, "image_width");
  if (!w) return w.error();
  auto h = number_attr(map, root, "image_height");
  if (!h) return h.error();
  if (!(*w > 0) || !(*h > 0))
    return map.error_at(root, ErrorCode::Invalid, "image_width and image_height must be positive");
  if (*w > lim.max_canvas_side || *h > lim.max_canvas_side || *w * *h > lim.max_canvas_pixels)
    return map.error_at(root, ErrorCode::Limit,
                        "canvas " + message_number(*w) + "x" + message_number(*h) +
                            " exceeds the limits (" + message_number(lim.max_canvas_side) + " per side, " +
                            message_number(lim.max_canvas_pixels) + " pixels)");
  doc.canvas = {*w, *h};

  for (pugi::xml_node c = root.child("curve"); c; c = c.next_sibling("curve")) {
    if (doc.curves.size() == lim.max_curves)
      return map.error_at(c, ErrorCode::Limit,
                          "more than " + std::to_string(lim.max_curves) + " curves");
    auto curve = read_curve(map, c, doc.curves.size(), lim);
    if (!curve) return curve.error();
    doc.curves.push_back(std::move(*curve));
  }

  if (auto st = validate(doc, lim); !st) {
    Error e = st.error();
    e.file = opt.source_name;
    return e;
  }
  return doc;
}

}  // namespace

Result<Document> read_orzan2008(std::string_view text, const Orzan2008ReadOptions& opt) {
  return read_impl(text, nullptr, opt);
}

namespace detail {
Result<Document> read_orzan2008_owned(std::string text, const Orzan2008ReadOptions& opt) {
  return read_impl(text, &text, opt);
}
}  // namespace detail

Result<Document> read_orzan2008_file(const std::string& path, Orzan2008ReadOptions opt) {
  auto text = read_document_text(path, opt.limits.max_file_bytes);
  if (!text) return text.error();
  opt.source_name = path;
  return detail::read_orzan2008_owned(std::move(*text), opt);
}

std::string write_orzan2008(const Document& doc) {
  std::string out = "<!DOCTYPE CurveSetXML>\n<curve_set";
  attr(out, "image_width", doc.canvas.width, detail::kExact);
  attr(out, "image_height", doc.canvas.height, detail::kExact);
  attr(out, "nb_curves", static_cast<double>(doc.curves.size()), 0);
  out += " >\n";
  for (const Curve& c : doc.curves) {
    const ArcLength al(c);
    out += " <curve";
    attr(out, "nb_control_points", static_cast<double>(c.points.size()), 0);
    attr(out, "nb_left_colors", static_cast<double>(c.left.size()), 0);
    attr(out, "nb_right_colors", static_cast<double>(c.right.size()), 0);
    attr(out, "nb_blur_points", static_cast<double>(c.blur.size()), 0);
    // An absent lifetime is left out (the reader then leaves it absent too).
    if (c.lifetime) attr(out, "lifetime", *c.lifetime, detail::kExact);
    out += " >\n  <control_points_set>\n";
    for (const Vec2& p : c.points) {
      out += "   <control_point";
      attr(out, "x", p.y, detail::kExact);  // x is the row
      attr(out, "y", p.x, detail::kExact);
      out += " />\n";
    }
    out += "  </control_points_set>\n  <left_colors_set>\n";
    for (const ColorStop& s : c.left) write_color(out, "left_color", s, al);
    out += "  </left_colors_set>\n  <right_colors_set>\n";
    for (const ColorStop& s : c.right) write_color(out, "right_color", s, al);
    // An empty blur list (sigma 0 everywhere) is written as an empty set.
    out += "  </right_colors_set>\n  <blur_points_set>\n";
    for (const BlurStop& b : c.blur) {
      out += "   <best_scale";
      attr(out, "value", b.sigma, detail::kExact);
      attr(out, "globalID", 10.0 * al.global_from_fraction(b.pos), detail::kExact);
      out += " />\n";
    }
    out += "  </blur_points_set>\n </curve>\n";
  }
  out += "</curve_set>\n";
  return out;
}

Status write_orzan2008_file(const Document& doc, const std::string& path) {
  return write_document_text(path, write_orzan2008(doc));
}

}  // namespace dcurves
