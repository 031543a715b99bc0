// SPDX-License-Identifier: GPL-3.0-or-later
// Stroke files for intrinsic images (spec/strokes.md; thesis ch. 7 §3.2.1).
// Reading, in stages:
//  1. size limit, XML parse (pugixml), the root <svg> in the SVG namespace;
//  2. the canvas: the viewBox's size with its origin moved to (0,0), else
//     width/height;
//  3. the tree walk: <svg>/<g>/<a>/<switch> compose transforms and hand down
//     the constraint (dcv:constraint or a class dcv-*, the nearest element
//     that names one wins), dcv:illumination and the paint properties
//     (stroke, stroke-width, fill, color; a style declaration beats the
//     attribute of the same element); display:none hides a subtree;
//  4. each shape with a constraint: its outline as path data (one
//     conversion to cubics for every shape, svg_path), mapped to the
//     canvas, flattened to polylines within kTolerance, and grouped by
//     (kind, stroke colour, fixed value).
// Writing: one <g> per run of strokes of one group, paths of M/L segments
// with exact numbers. Coverage: see cover_strokes below.
#include <dcurves/format/strokes.h>
#include <dcurves/core/charconv.h>
#include <dcurves/format/io.h>
#include <dcurves/format/svg.h>

#include "number.h"
#include "svg_color.h"
#include "svg_path.h"
#include "svg_transform.h"
#include "svg_values.h"
#include "xml_util.h"

#include <pugixml.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <limits>
#include <map>
#include <optional>
#include <tuple>
#include <utility>

namespace dcurves {

namespace {

using detail::Affine;

constexpr const char* kSvgNs = "http://www.w3.org/2000/svg";
// Deeper element nesting is a Limit error (bounds the walk's recursion).
constexpr int kMaxDepth = 256;
// Curves are flattened to within this distance, canvas units.
constexpr double kTolerance = 0.05;
// |x|, |y| of control points and brush widths, canvas units (the format's
// Limits::max_coordinate): beyond, a Limit error.
constexpr double kMaxCoordinate = 1e7;

bool in_ns(const pugi::xml_node& n, const char* uri) {
  return detail::namespace_of(n, n.name(), false) == uri;
}

bool is_svg(const pugi::xml_node& n, std::string_view local) {
  return n.type() == pugi::node_element && detail::local_name(n.name()) == local && in_ns(n, kSvgNs);
}

bool is_ours(const pugi::xml_node& n, const pugi::xml_attribute& a) {
  return std::strchr(a.name(), ':') != nullptr && detail::namespace_of(n, a.name(), true) == kNamespaceUri;
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = char(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = char(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

const char* kind_word(StrokeKind k) {
  switch (k) {
    case StrokeKind::ConstantReflectance: return "reflectance";
    case StrokeKind::ConstantIllumination: return "illumination";
    case StrokeKind::FixedIllumination: return "fixed";
  }
  return "reflectance";
}

std::optional<StrokeKind> kind_of_word(std::string_view w) {
  if (w == "reflectance") return StrokeKind::ConstantReflectance;
  if (w == "illumination") return StrokeKind::ConstantIllumination;
  if (w == "fixed") return StrokeKind::FixedIllumination;
  return std::nullopt;
}

// The vocabulary of the diffusion-curve format (spec/format.md §4.4): ignored
// without a warning (a dcurves document's curves are not strokes).
bool is_format_attribute(std::string_view local) {
  static constexpr std::string_view kFormat[] = {"version", "space",    "id",     "left",  "right",  "blur",
                                                 "lifetime", "layer", "role", "keyframe", "easing", "witness"};
  return std::find(std::begin(kFormat), std::end(kFormat), local) != std::end(kFormat);
}

// A property value in effect and the element that declared it (null node:
// not declared anywhere, the initial value).
struct Decl {
  std::string value;
  pugi::xml_node node;
};

// What an element hands down to its children.
struct State {
  std::optional<StrokeKind> kind;
  std::array<float, 3> value{1, 1, 1};  // dcv:illumination
  Decl stroke, stroke_width, fill, color;
};

// A <paint>: none, currentColor or a colour.
struct Paint {
  enum Kind { None, Current, Color } kind = None;
  Rgb color{0, 0, 0};
};

// none | currentColor | colour | url(...) [fallback]. A colour is a CSS name,
// #rgb, #rrggbb, rgb() or color(srgb) (svg_color). Errors: Parse for a
// malformed colour, Invalid for a paint server without a fallback.
Result<Paint> parse_paint(std::string_view v) {
  v = detail::trim_view(v);
  if (v.substr(0, 4) == "url(") {
    const std::size_t close = v.find(')');
    std::string_view rest = close == std::string_view::npos ? std::string_view() : detail::trim_view(v.substr(close + 1));
    if (rest.empty())
      return make_error(ErrorCode::Invalid,
                        "a paint server (gradient or pattern) has no single colour: give a plain colour "
                        "(strokes are grouped by it) or a fallback after url(...)");
    v = rest;
  }
  if (iequals(v, "none")) return Paint{};
  if (iequals(v, "currentColor")) return Paint{Paint::Current, {0, 0, 0}};
  if (iequals(v, "transparent")) return Paint{Paint::Color, {0, 0, 0}};
  if (auto named = detail::named_color(v)) return Paint{Paint::Color, *named};
  std::string text(v);  // CSS function names are case-insensitive: RGB(...)
  for (char& ch : text) {
    if (ch == '(') break;
    if (ch >= 'A' && ch <= 'Z') ch = char(ch - 'A' + 'a');
  }
  v = text;
  std::size_t pos = 0;
  auto c = detail::parse_color(v, pos);
  if (!c) return c.error();
  detail::skip_space(v, pos);
  if (pos != v.size())
    return make_error(ErrorCode::Parse, "unexpected text after the colour at character " + std::to_string(pos));
  return Paint{Paint::Color, *c};
}

// dcv:illumination: one number or three (comma-wsp separated), each >= 0 and
// finite in single precision.
std::optional<std::array<float, 3>> parse_illumination(std::string_view s) {
  double v[3];
  int n = 0;
  std::size_t pos = 0;
  detail::skip_space(s, pos);
  while (pos < s.size()) {
    if (n == 3) return std::nullopt;
    if (n > 0) detail::skip_comma_space(s, pos);
    if (!detail::parse_number(s, pos, v[n])) return std::nullopt;
    ++n;
    detail::skip_space(s, pos);
  }
  if (n != 1 && n != 3) return std::nullopt;
  std::array<float, 3> out;
  for (int k = 0; k < 3; ++k) {
    out[std::size_t(k)] = static_cast<float>(v[n == 1 ? 0 : k]);
    if (!(out[std::size_t(k)] >= 0) || !std::isfinite(out[std::size_t(k)])) return std::nullopt;
  }
  return out;
}

// Appends the cubic p[0..3] (p[0] already in `out`) as n >= 1 chords of equal
// parameter steps h = 1/n. A chord deviates from the curve by at most
// h²/8 · max|B''| (linear interpolation), and B'' = 6((1−t)D0 + t·D1) with
// D0 = p0 − 2p1 + p2, D1 = p1 − 2p2 + p3, so n = ⌈√(3M / (4·tol))⌉ with
// M = max(|D0|, |D1|) keeps every point of the curve within tol of the
// polyline and every point of the polyline within tol of the curve. Lines
// (controls at 1/3 and 2/3) give M ≈ 0 and one chord. False when more than
// `budget` points would be needed.
bool flatten_cubic(const Vec2* p, double tol, std::size_t budget, std::vector<Vec2>& out) {
  const Vec2 d0 = p[0] - 2.0 * p[1] + p[2], d1 = p[1] - 2.0 * p[2] + p[3];
  const double m = std::max(std::hypot(d0.x, d0.y), std::hypot(d1.x, d1.y));
  const double nd = std::max(1.0, std::ceil(std::sqrt(0.75 * m / tol)));
  if (!(nd <= double(budget))) return false;
  const auto n = static_cast<std::size_t>(nd);
  for (std::size_t i = 1; i < n; ++i) {
    const double t = double(i) / double(n), u = 1 - t;
    out.push_back(u * u * u * p[0] + 3 * u * u * t * p[1] + 3 * u * t * t * p[2] + t * t * t * p[3]);
  }
  out.push_back(p[3]);
  return true;
}

class StrokeReader {
 public:
  StrokeReader(std::string_view text, const StrokeReadOptions& opt, std::vector<ReadWarning>* warnings)
      : text_(text), opt_(opt), warnings_(warnings), map_(text, opt.file) {}

  Result<StrokeSet> run() {
    if (text_.size() > kDefaultMaxFileBytes)
      return make_error(ErrorCode::Limit,
                        "file is larger than the limit of " + std::to_string(kDefaultMaxFileBytes) + " bytes",
                        opt_.file);
    if (auto st = detail::parse_xml(text_, map_, xml_); !st) return st.error();
    pugi::xml_node root = xml_.document_element();
    if (!root || !is_svg(root, "svg"))
      return map_.error_at(root, ErrorCode::Parse,
                           "not an SVG file (the root must be <svg> in the namespace " + std::string(kSvgNs) + ")");
    Affine view;
    if (auto st = read_canvas(root, view); !st) return st.error();
    State top;
    bool hidden = false;
    if (auto st = resolve(root, State{}, top, hidden); !st) return st.error();
    if (!hidden)
      if (auto st = walk(root, view, top, 1); !st) return st.error();
    return std::move(out_);
  }

 private:
  Error err(const pugi::xml_node& n, ErrorCode code, const std::string& msg) const {
    return map_.error_at(n, code, msg);
  }

  void warn(const pugi::xml_node& n, const std::string& msg) {
    if (!warnings_) return;
    std::ptrdiff_t off = n.offset_debug();
    if (off > 0) --off;
    auto [line, column] = map_.locate(off);
    warnings_->push_back({opt_.file, line, column, msg});
  }

  std::string tag(const pugi::xml_node& n) const { return "<" + std::string(n.name()) + ">"; }

  // Stage 2. The canvas is the viewBox's size, its origin mapped to (0,0)
  // (width, height and preserveAspectRatio then only size the picture in a
  // viewer); without a viewBox, width and height.
  Status read_canvas(const pugi::xml_node& root, Affine& view) {
    double size[2];
    if (pugi::xml_attribute a = root.attribute("viewBox")) {
      auto box = detail::parse_view_box(a.value());
      if (!box) return err(root, box.error().code, "attribute viewBox: " + box.error().message);
      size[0] = box->width;
      size[1] = box->height;
      if (box->x != 0 || box->y != 0) view = Affine::translate(-box->x, -box->y);
    } else {
      const char* names[2] = {"width", "height"};
      for (int i = 0; i < 2; ++i) {
        pugi::xml_attribute a = root.attribute(names[i]);
        if (!a)
          return err(root, ErrorCode::Invalid,
                     std::string("no canvas size: the root <svg> needs a viewBox, or width and height (") +
                         names[i] + " is missing)");
        auto len = detail::parse_length(a.value());
        if (!len)
          return err(root, len.error().code == ErrorCode::Parse ? ErrorCode::Parse : ErrorCode::Invalid,
                     std::string("attribute ") + names[i] + ": " + len.error().message +
                         (len.error().code == ErrorCode::Parse ? "" : " (no usable canvas size: add a viewBox)"));
        if (!(*len > 0)) return err(root, ErrorCode::Invalid, std::string("attribute ") + names[i] + ": must be > 0");
        size[i] = *len;
      }
    }
    if (!(size[0] <= opt_.max_canvas) || !(size[1] <= opt_.max_canvas))
      return err(root, ErrorCode::Limit,
                 "canvas " + message_number(size[0]) + "x" + message_number(size[1]) + " exceeds the limit of " +
                     message_number(opt_.max_canvas) + " per side");
    out_.width = size[0];
    out_.height = size[1];
    return Ok{};
  }

  // The element's own state from its parent's: properties it declares
  // (style beats attribute; "inherit" keeps the parent's), its constraint,
  // its dcv:illumination. hidden: display is none.
  Status resolve(const pugi::xml_node& n, const State& parent, State& s, bool& hidden) {
    s = parent;
    std::vector<detail::StyleDeclaration> style;
    if (pugi::xml_attribute a = n.attribute("style")) style = detail::parse_style(a.value());
    auto declared = [&](const char* name) -> std::optional<std::string> {
      for (auto it = style.rbegin(); it != style.rend(); ++it)
        if (it->name == name) return it->value;
      if (pugi::xml_attribute a = n.attribute(name)) return detail::trim(a.value());
      return std::nullopt;
    };
    auto set = [&](const char* name, Decl& d) {
      if (auto v = declared(name); v && !iequals(*v, "inherit")) d = {std::move(*v), n};
    };
    set("stroke", s.stroke);
    set("stroke-width", s.stroke_width);
    set("fill", s.fill);
    set("color", s.color);
    if (auto v = declared("display"); v && iequals(*v, "none")) hidden = true;

    std::optional<StrokeKind> kind;
    if (pugi::xml_attribute a = n.attribute("class")) {
      std::string_view cls = a.value();
      std::size_t pos = 0;
      while (pos < cls.size()) {
        detail::skip_space(cls, pos);
        const std::size_t b = pos;
        while (pos < cls.size() && !detail::is_xml_space(cls[pos])) ++pos;
        std::string_view word = cls.substr(b, pos - b);
        if (word.substr(0, 4) != "dcv-") continue;
        auto k = kind_of_word(word.substr(4));
        if (!k) continue;  // dcv-something-else: not a constraint
        if (kind && *kind != *k)
          return err(n, ErrorCode::Invalid,
                     "attribute class names two constraints (dcv-" + std::string(kind_word(*kind)) + " and " +
                         std::string(word) + ")");
        kind = k;
      }
    }
    for (pugi::xml_attribute a : n.attributes()) {
      if (!is_ours(n, a)) continue;
      const std::string_view local = detail::local_name(a.name());
      if (local == "constraint") {
        const std::string v = detail::trim(a.value());
        auto k = kind_of_word(v);
        if (!k)
          return err(n, ErrorCode::Invalid,
                     "attribute " + std::string(a.name()) + ": '" + v + "' is not reflectance, illumination or fixed");
        kind = k;  // the attribute beats the element's classes
      } else if (local == "illumination") {
        auto v = parse_illumination(a.value());
        if (!v)
          return err(n, ErrorCode::Invalid,
                     "attribute " + std::string(a.name()) + ": '" + detail::trim(a.value()) +
                         "' is not one or three numbers >= 0 (linear light, 1 = fully lit)");
        s.value = *v;
      } else if (!is_format_attribute(local)) {  // a typo of ours, most likely
        warn(n, "attribute " + std::string(a.name()) + " is not part of the stroke format: ignored");
      }
    }
    if (kind) s.kind = kind;
    return Ok{};
  }

  Result<Affine> transform_of(const pugi::xml_node& n) const {
    pugi::xml_attribute a = n.attribute("transform");
    if (!a) return Affine{};
    auto t = detail::parse_transform(a.value());
    if (!t) return err(n, t.error().code, "attribute transform: " + t.error().message);
    return *t;
  }

  static bool is_shape(std::string_view local) {
    return local == "path" || local == "polyline" || local == "polygon" || local == "line" || local == "circle" ||
           local == "ellipse" || local == "rect";
  }

  // Stage 3: the children of n, m mapping n's user space to the canvas.
  Status walk(const pugi::xml_node& n, const Affine& m, const State& state, int depth) {
    for (pugi::xml_node c : n.children()) {
      if (c.type() != pugi::node_element || !in_ns(c, kSvgNs)) continue;
      const std::string_view local = detail::local_name(c.name());
      const bool container = local == "g" || local == "a" || local == "switch";
      if (!container && !is_shape(local)) continue;  // defs, use, image, text, nested svg ...: not drawn strokes
      if (depth >= kMaxDepth)
        return err(c, ErrorCode::Limit, "elements are nested deeper than " + std::to_string(kMaxDepth) + " levels");
      State s;
      bool hidden = false;
      if (auto st = resolve(c, state, s, hidden); !st) return st;
      if (hidden) continue;
      auto t = transform_of(c);
      if (!t) return t.error();
      if (container) {
        if (auto st = walk(c, m * *t, s, depth + 1); !st) return st;
      } else if (auto st = read_shape(c, local, m * *t, s); !st) {
        return st;
      }
    }
    return Ok{};
  }

  // A length attribute of a basic shape (default 0 when absent).
  Result<double> length_attr(const pugi::xml_node& n, const char* name, double fallback = 0) const {
    pugi::xml_attribute a = n.attribute(name);
    if (!a) return fallback;
    auto v = detail::parse_length(a.value());
    if (!v)
      return err(n, v.error().code == ErrorCode::Parse ? ErrorCode::Parse : ErrorCode::Invalid,
                 std::string("attribute ") + name + ": " + v.error().message);
    return *v;
  }

  // The outline of a basic shape as path data in its user space (SVG 2
  // §10: rect with rx/ry, circle, ellipse, line, polyline, polygon); empty
  // when the shape draws nothing (a zero size). Numbers are written exactly,
  // so the path parser sees the shape's own values.
  Result<std::string> shape_data(const pugi::xml_node& n, std::string_view local) const {
    std::string d;
    auto num = [&](double v) { detail::append_shortest(d, v); };
    auto pt = [&](double x, double y) {
      num(x);
      d += ',';
      num(y);
    };
    // A quarter ellipse of radii (rx, ry) to (ex, ey), clockwise on the screen.
    auto arc = [&](double rx, double ry, double ex, double ey) {
      d += " A ";
      pt(rx, ry);
      d += " 0 0 1 ";
      pt(ex, ey);
    };
    if (local == "polyline" || local == "polygon") {
      std::string_view s = n.attribute("points").value();
      std::size_t pos = 0;
      detail::skip_space(s, pos);
      std::size_t count = 0;
      while (pos < s.size()) {
        double x, y;
        if (count > 0) detail::skip_comma_space(s, pos);
        if (!detail::parse_number(s, pos, x))
          return err(n, ErrorCode::Parse, "attribute points: expected a number at character " + std::to_string(pos));
        detail::skip_comma_space(s, pos);
        if (!detail::parse_number(s, pos, y))
          return err(n, ErrorCode::Parse,
                     "attribute points: expected a number (an odd count of numbers?) at character " +
                         std::to_string(pos));
        d += count == 0 ? "M " : " L ";
        pt(x, y);
        ++count;
        detail::skip_space(s, pos);
      }
      if (count < 2) return std::string();
      if (local == "polygon") d += " Z";
      return d;
    }
    if (local == "line") {
      double v[4];
      const char* names[4] = {"x1", "y1", "x2", "y2"};
      for (int i = 0; i < 4; ++i) {
        auto r = length_attr(n, names[i]);
        if (!r) return r.error();
        v[i] = *r;
      }
      d += "M ";
      pt(v[0], v[1]);
      d += " L ";
      pt(v[2], v[3]);
      return d;
    }
    if (local == "circle" || local == "ellipse") {
      auto cx = length_attr(n, "cx"), cy = length_attr(n, "cy");
      if (!cx) return cx.error();
      if (!cy) return cy.error();
      double rx, ry;
      if (local == "circle") {
        auto r = length_attr(n, "r");
        if (!r) return r.error();
        rx = ry = *r;
      } else {
        // SVG 2: an absent (auto) radius takes the other's value.
        const bool hx = bool(n.attribute("rx")), hy = bool(n.attribute("ry"));
        auto a = length_attr(n, "rx"), b = length_attr(n, "ry");
        if (!a) return a.error();
        if (!b) return b.error();
        rx = hx ? *a : *b;
        ry = hy ? *b : *a;
      }
      if (rx < 0 || ry < 0) return err(n, ErrorCode::Invalid, tag(n) + ": a radius is negative");
      if (rx == 0 || ry == 0) return std::string();
      const double x = *cx, y = *cy;
      d += "M ";
      pt(x + rx, y);
      arc(rx, ry, x, y + ry);
      arc(rx, ry, x - rx, y);
      arc(rx, ry, x, y - ry);
      arc(rx, ry, x + rx, y);
      d += " Z";
      return d;
    }
    // rect
    double v[4];
    const char* names[4] = {"x", "y", "width", "height"};
    for (int i = 0; i < 4; ++i) {
      auto r = length_attr(n, names[i]);
      if (!r) return r.error();
      v[i] = *r;
    }
    const double x = v[0], y = v[1], w = v[2], h = v[3];
    if (w < 0 || h < 0) return err(n, ErrorCode::Invalid, "<rect>: width or height is negative");
    if (w == 0 || h == 0) return std::string();
    const bool hx = bool(n.attribute("rx")), hy = bool(n.attribute("ry"));
    auto a = length_attr(n, "rx"), b = length_attr(n, "ry");
    if (!a) return a.error();
    if (!b) return b.error();
    double rx = hx ? *a : *b, ry = hy ? *b : *a;
    if (rx < 0 || ry < 0) return err(n, ErrorCode::Invalid, "<rect>: rx or ry is negative");
    rx = std::min(rx, w / 2);  // SVG 2 §10.2: clamped to half the side
    ry = std::min(ry, h / 2);
    if (rx == 0 || ry == 0) {
      d += "M ";
      pt(x, y);
      d += " H ";
      num(x + w);
      d += " V ";
      num(y + h);
      d += " H ";
      num(x);
      d += " Z";
      return d;
    }
    d += "M ";
    pt(x + rx, y);
    d += " H ";
    num(x + w - rx);
    arc(rx, ry, x + w, y + ry);
    d += " V ";
    num(y + h - ry);
    arc(rx, ry, x + w - rx, y + h);
    d += " H ";
    num(x + rx);
    arc(rx, ry, x, y + h - ry);
    d += " V ";
    num(y + ry);
    arc(rx, ry, x + rx, y);
    d += " Z";
    return d;
  }

  // The group colour: the stroke paint, none or absent as black,
  // currentColor as the color property.
  Result<Rgb> stroke_color(const State& s) const {
    if (s.stroke.node.empty()) return Rgb{0, 0, 0};
    auto p = parse_paint(s.stroke.value);
    if (!p) return err(s.stroke.node, p.error().code, "stroke: " + p.error().message);
    if (p->kind == Paint::Color) return p->color;
    if (p->kind == Paint::None || s.color.node.empty()) return Rgb{0, 0, 0};
    auto c = parse_paint(s.color.value);
    if (!c) return err(s.color.node, c.error().code, "color: " + c.error().message);
    if (c->kind != Paint::Color) return err(s.color.node, ErrorCode::Parse, "color: '" + s.color.value + "' is not a colour");
    return c->color;
  }

  Status read_shape(const pugi::xml_node& n, std::string_view local, const Affine& m, const State& s) {
    if (!s.kind) {
      warn(n, tag(n) + " has no constraint (dcv:constraint, or a class dcv-reflectance, dcv-illumination or "
                       "dcv-fixed, on it or a group around it): skipped");
      return Ok{};
    }
    const double det = m.det();
    if (!std::isfinite(det)) return err(n, ErrorCode::Invalid, "the element's total transform overflows");
    if (det == 0) {
      warn(n, tag(n) + ": its transform is singular (it draws nothing): skipped");
      return Ok{};
    }
    // Brush width.
    double sw = 1;
    if (!s.stroke_width.node.empty()) {
      auto v = detail::parse_length(s.stroke_width.value);
      if (!v)
        return err(s.stroke_width.node, v.error().code == ErrorCode::Parse ? ErrorCode::Parse : ErrorCode::Invalid,
                   "stroke-width: " + v.error().message);
      if (*v < 0) return err(s.stroke_width.node, ErrorCode::Invalid, "stroke-width: must be >= 0");
      sw = *v;
    }
    const double width = sw * std::sqrt(std::fabs(det));
    if (!(width > 0)) {
      warn(n, tag(n) + ": its stroke width is 0 (it covers nothing): skipped");
      return Ok{};
    }
    if (!(width <= kMaxCoordinate))
      return err(n, ErrorCode::Limit,
                 tag(n) + ": the brush width " + message_number(width) + " exceeds the limit of " +
                     message_number(kMaxCoordinate) + " canvas units");
    auto color = stroke_color(s);
    if (!color) return color.error();
    const bool fill = s.fill.node.empty() || !(iequals(s.fill.value, "none") || iequals(s.fill.value, "transparent"));

    // Geometry.
    std::string built;
    std::string_view data;
    const char* data_attr = "d";
    if (local == "path") {
      data = n.attribute("d").value();
    } else {
      auto d = shape_data(n, local);
      if (!d) return d.error();
      built = std::move(*d);
      data = built;
      data_attr = local == "polyline" || local == "polygon" ? "points" : nullptr;
    }
    // A subpath of more segments than points are left is a Limit error at
    // once (each segment flattens to >= 1 point).
    const std::size_t budget = opt_.max_points - std::min(points_, opt_.max_points);
    auto pieces = detail::parse_path_data(data, m, budget + (budget < SIZE_MAX));
    if (!pieces) {
      if (pieces.error().code == ErrorCode::Limit) return points_limit(n);
      return err(n, pieces.error().code,
                 (data_attr ? "attribute " + std::string(data_attr) + ": " : tag(n) + ": ") + pieces.error().message);
    }
    if (pieces->empty()) {
      warn(n, tag(n) + " draws nothing (no segment): skipped");
      return Ok{};
    }
    for (const detail::PathPiece& p : *pieces)
      for (const Vec2& q : p.points) {
        if (!std::isfinite(q.x) || !std::isfinite(q.y))
          return err(n, ErrorCode::Invalid, tag(n) + ": a coordinate overflows after the transform");
        if (std::fabs(q.x) > kMaxCoordinate || std::fabs(q.y) > kMaxCoordinate)
          return err(n, ErrorCode::Limit,
                     tag(n) + ": a control point lies beyond the coordinate limit of " + message_number(kMaxCoordinate) +
                         " canvas units (after the transform)");
      }
    if (out_.strokes.size() >= opt_.max_strokes)
      return err(n, ErrorCode::Limit, "more than " + std::to_string(opt_.max_strokes) + " strokes (the limit)");

    Stroke st;
    st.kind = *s.kind;
    st.width = width;
    for (const detail::PathPiece& p : *pieces) {
      std::vector<Vec2> line{p.points.front()};
      for (std::size_t i = 0; i + 3 < p.points.size(); i += 3)
        if (!flatten_cubic(&p.points[i], kTolerance, opt_.max_points - std::min(points_ + line.size(), opt_.max_points),
                           line))
          return points_limit(n);
      if (std::all_of(line.begin(), line.end(), [&](const Vec2& q) { return q == line.front(); }))
        line.resize(1);  // a zero-length subpath: a dot
      points_ += line.size();
      if (fill && p.closed && line.size() > 1) {
        st.fill_polygons.emplace_back(line.begin(), line.end() - 1);
        points_ += line.size() - 1;
        if (points_ > opt_.max_points) return points_limit(n);
      }
      st.polylines.push_back(std::move(line));
    }
    st.filled = !st.fill_polygons.empty();
    st.group = group_of(st.kind, *color, s.value);
    out_.strokes.push_back(std::move(st));
    return Ok{};
  }

  Error points_limit(const pugi::xml_node& n) const {
    return err(n, ErrorCode::Limit,
               "more than " + std::to_string(opt_.max_points) + " flattened points in all (the limit)");
  }

  // The group of (kind, colour, value): strokes of one kind and one stroke
  // colour share a constraint (§3.2.1), fixed ones also need equal values.
  int group_of(StrokeKind kind, const Rgb& c, const std::array<float, 3>& value) {
    StrokeGroup g;
    g.kind = kind;
    g.color = {static_cast<float>(c.r), static_cast<float>(c.g), static_cast<float>(c.b)};
    if (kind == StrokeKind::FixedIllumination) g.value = value;
    auto key = std::make_tuple(int(kind), g.color, g.value);
    auto [it, fresh] = groups_.emplace(key, int(out_.groups.size()));
    if (fresh) out_.groups.push_back(g);
    return it->second;
  }

  std::string_view text_;
  const StrokeReadOptions& opt_;
  std::vector<ReadWarning>* warnings_;
  detail::SourceMap map_;
  pugi::xml_document xml_;
  StrokeSet out_;
  std::size_t points_ = 0;  // flattened points so far
  std::map<std::tuple<int, std::array<float, 3>, std::array<float, 3>>, int> groups_;
};

// ---- writer ---------------------------------------------------------------

void attr(std::string& out, const char* name, std::string_view value) {
  out += ' ';
  out += name;
  out += "=\"";
  out += value;  // numbers, colours and keywords: nothing to escape
  out += '"';
}

std::string exact(double v) { return detail::format_shortest(v); }

// A float's shortest text ("0.9") when it reads back (as a double, then
// rounded to float) as the same float, else its exact double's text.
std::string exact_float(float v) {
  char buf[32];
  auto [end, ec] = dcurves::to_chars(buf, buf + sizeof buf, v);
  if (ec == std::errc()) {
    const std::string_view text(buf, std::size_t(end - buf));
    std::size_t pos = 0;
    double d;
    if (detail::parse_number(text, pos, d) && pos == text.size() && static_cast<float>(d) == v)
      return std::string(text);
  }
  return exact(v);
}

// Exact colour text: "#rrggbb" when every component is the float nearest a
// k/255, else color(srgb) with each float's exact value.
bool hex_exact(const std::array<float, 3>& c) {
  for (float v : c) {
    const double k = std::round(double(v) * 255.0);
    if (!(k >= 0 && k <= 255) || static_cast<float>(k / 255.0) != v) return false;
  }
  return true;
}

Rgb to_rgb(const std::array<float, 3>& c) { return Rgb{c[0], c[1], c[2]}; }

void append_point(std::string& d, const Vec2& p) {
  detail::append_shortest(d, p.x);
  d += ',';
  detail::append_shortest(d, p.y);
}

// "M p0 L p1 ... L pn": one point is written as a zero-length segment (a dot);
// closed: "... L p0 Z" for a fill polygon p0..pn.
void append_subpath(std::string& d, const std::vector<Vec2>& pts, bool closed) {
  if (pts.empty()) return;
  if (!d.empty()) d += ' ';
  d += "M ";
  append_point(d, pts[0]);
  for (std::size_t i = 1; i < pts.size(); ++i) {
    d += " L ";
    append_point(d, pts[i]);
  }
  if (pts.size() == 1 || closed) {
    d += " L ";
    append_point(d, pts[0]);
  }
  if (closed) d += " Z";
}

// The path data of a stroke. A polyline that is a fill polygon with its
// first point repeated is written closed, so that it reads back as both.
std::string stroke_data(const Stroke& s) {
  std::string d;
  std::size_t f = 0;
  for (const std::vector<Vec2>& line : s.polylines) {
    if (f < s.fill_polygons.size()) {
      const std::vector<Vec2>& poly = s.fill_polygons[f];
      if (!poly.empty() && line.size() == poly.size() + 1 && line.back() == line.front() &&
          std::equal(poly.begin(), poly.end(), line.begin())) {
        append_subpath(d, poly, true);
        ++f;
        continue;
      }
    }
    append_subpath(d, line, false);
  }
  for (; f < s.fill_polygons.size(); ++f) append_subpath(d, s.fill_polygons[f], true);
  return d;
}

// ---- coverage -------------------------------------------------------------

// The covered pixels of one group: the spans of each row, sorted and merged
// when the group is done (no image-sized buffer; the work is proportional to
// the spans).
class Marker {
 public:
  Marker(int width, int height) : w_(width), h_(height), spans_(std::size_t(height)) {}

  void span(int i, int j0, int j1) {
    if (j0 > j1) return;
    std::vector<std::pair<int, int>>& row = spans_[std::size_t(i)];
    if (row.empty()) {
      rows_.push_back(i);
    } else if (auto& last = row.back(); j0 <= last.second + 1 && j1 >= last.first - 1) {
      // Consecutive segments of a polyline overlap on most rows: one span.
      last = {std::min(last.first, j0), std::max(last.second, j1)};
      return;
    }
    row.emplace_back(j0, j1);
  }

  // The marked pixels, sorted, without repeats; the marker is then empty.
  std::vector<std::uint32_t> take() {
    std::sort(rows_.begin(), rows_.end());
    std::size_t count = 0;
    for (int i : rows_) {  // each row's spans sorted and merged
      std::vector<std::pair<int, int>>& row = spans_[std::size_t(i)];
      std::sort(row.begin(), row.end());
      std::size_t n = 0;
      for (const auto& sp : row)
        if (n > 0 && sp.first <= row[n - 1].second + 1) row[n - 1].second = std::max(row[n - 1].second, sp.second);
        else row[n++] = sp;
      row.resize(n);
      for (const auto& sp : row) count += std::size_t(sp.second - sp.first + 1);
    }
    std::vector<std::uint32_t> out;
    out.reserve(count);
    for (int i : rows_) {
      std::vector<std::pair<int, int>>& row = spans_[std::size_t(i)];
      const std::uint32_t base = std::uint32_t(i) * std::uint32_t(w_);
      for (const auto& [j0, j1] : row)
        for (int j = j0; j <= j1; ++j) out.push_back(base + std::uint32_t(j));
      row.clear();
    }
    rows_.clear();
    return out;
  }

  int width() const { return w_; }
  int height() const { return h_; }

 private:
  int w_, h_;
  std::vector<std::vector<std::pair<int, int>>> spans_;  // per row: [j0, j1] spans
  std::vector<int> rows_;                                // rows with a span
};

// ⌈v⌉ or ⌊v⌋ clamped to [lo, hi] (NaN: lo), without overflow.
int clamp_index(double v, int lo, int hi) {
  if (!(v > lo)) return lo;
  if (!(v < hi)) return hi;
  return static_cast<int>(v);
}

// The pixels whose centre c satisfies x(c) in [lo, hi] along one axis:
// centres at (j + ½)/scale, so j in [⌈lo·scale − ½⌉, ⌊hi·scale − ½⌋] ∩ [0, n−1].
std::pair<int, int> centre_range(double lo, double hi, double scale, int n) {
  return {clamp_index(std::ceil(lo * scale - 0.5), 0, n), clamp_index(std::floor(hi * scale - 0.5), -1, n - 1)};
}

// u in [lo_u, hi_u] with coef·u + c0 in [lo, hi].
void constrain(double coef, double c0, double lo, double hi, double& lo_u, double& hi_u) {
  if (coef == 0) {
    if (!(c0 >= lo && c0 <= hi)) lo_u = 1, hi_u = 0;
    return;
  }
  double a = (lo - c0) / coef, b = (hi - c0) / coef;
  if (a > b) std::swap(a, b);
  lo_u = std::max(lo_u, a);
  hi_u = std::min(hi_u, b);
}

struct Scale {
  double x, y;
};

// The capsule of segment ab and radius r (canvas units): on each pixel row
// its centres within r of the segment form one interval (the capsule is
// convex), the union of the two end discs' intervals and the band's
// {0 <= (p−a)·d <= |d|², |(p−a)×d| <= r|d|}, d = b − a. with_a false (a
// polyline's inner vertex, whose disc the previous segment covered): the
// span from the least to the greatest of the band's and b's disc's
// intervals, which the convex capsule still contains.
void cover_capsule(Vec2 a, Vec2 b, double r, bool with_a, Scale sc, Marker& mk) {
  const auto [i0, i1] = centre_range(std::min(a.y, b.y) - r, std::max(a.y, b.y) + r, sc.y, mk.height());
  const auto [j0, j1] = centre_range(std::min(a.x, b.x) - r, std::max(a.x, b.x) + r, sc.x, mk.width());
  if (i0 > i1 || j0 > j1) return;
  const Vec2 d = b - a;
  const double l2 = d.x * d.x + d.y * d.y, rl = r * std::sqrt(l2), r2 = r * r;
  for (int i = i0; i <= i1; ++i) {
    const double y = (i + 0.5) / sc.y;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    auto disc = [&](const Vec2& e) {
      const double dy = y - e.y, q = r2 - dy * dy;
      if (q >= 0) {
        const double h = std::sqrt(q);
        lo = std::min(lo, e.x - h);
        hi = std::max(hi, e.x + h);
      }
    };
    if (with_a) disc(a);
    disc(b);
    if (l2 > 0) {
      double ulo = -std::numeric_limits<double>::infinity(), uhi = -ulo;  // u = x − a.x
      constrain(d.x, d.y * (y - a.y), 0, l2, ulo, uhi);
      constrain(d.y, -d.x * (y - a.y), -rl, rl, ulo, uhi);
      if (ulo <= uhi) {
        lo = std::min(lo, a.x + ulo);
        hi = std::max(hi, a.x + uhi);
      }
    }
    if (lo <= hi) {
      const auto [c0, c1] = centre_range(lo, hi, sc.x, mk.width());
      mk.span(i, c0, c1);
    }
  }
}

// The inside of a stroke's fill polygons by the even-odd rule: per row, the
// edges crossing the line through the centres (an edge holds the rows
// ⌈y·s − ½⌉ from its lower end up to, not including, its upper end's, so a
// shared vertex counts once), sorted, paired; centres x with x0 <= x < x1.
void cover_fill(const std::vector<std::vector<Vec2>>& polygons, Scale sc, Marker& mk,
                std::vector<std::pair<int, double>>& xs) {
  xs.clear();
  auto row_of = [&](double y) { return std::ceil(y * sc.y - 0.5); };
  for (const std::vector<Vec2>& poly : polygons)
    for (std::size_t k = 0; k < poly.size(); ++k) {
      const Vec2 p = poly[k], q = poly[(k + 1) % poly.size()];
      const double rp = row_of(p.y), rq = row_of(q.y);
      if (rp == rq) continue;
      const int i0 = clamp_index(std::min(rp, rq), 0, mk.height());
      const int i1 = clamp_index(std::max(rp, rq) - 1, -1, mk.height() - 1);
      for (int i = i0; i <= i1; ++i) {
        const double y = (i + 0.5) / sc.y;
        xs.emplace_back(i, p.x + (y - p.y) * ((q.x - p.x) / (q.y - p.y)));
      }
    }
  std::sort(xs.begin(), xs.end());
  for (std::size_t k = 0; k < xs.size();) {
    std::size_t e = k;  // [k, e): one row's crossings, an even count
    while (e < xs.size() && xs[e].first == xs[k].first) ++e;
    for (std::size_t c = k; c + 1 < e; c += 2) {
      const int j0 = clamp_index(std::ceil(xs[c].second * sc.x - 0.5), 0, mk.width());
      const int j1 = clamp_index(std::ceil(xs[c + 1].second * sc.x - 0.5) - 1, -1, mk.width() - 1);
      mk.span(xs[c].first, j0, j1);
    }
    k = e;
  }
}

}  // namespace

Result<StrokeSet> read_strokes(std::string_view svg, const StrokeReadOptions& options,
                               std::vector<ReadWarning>* warnings) {
  return StrokeReader(svg, options, warnings).run();
}

Result<StrokeSet> read_strokes_file(const std::string& path, StrokeReadOptions options,
                                    std::vector<ReadWarning>* warnings) {
  auto text = read_document_text(path, kDefaultMaxFileBytes);
  if (!text) return text.error();
  options.file = path;
  return read_strokes(*text, options, warnings);
}

std::string write_strokes(const StrokeSet& set) {
  const std::string w = exact(set.width), h = exact(set.height);
  std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg";
  attr(out, "xmlns", kSvgNs);
  attr(out, "xmlns:dcv", kNamespaceUri);
  attr(out, "width", w);
  attr(out, "height", h);
  attr(out, "viewBox", "0 0 " + w + " " + h);
  attr(out, "preserveAspectRatio", "none");
  out += ">\n";
  for (std::size_t k = 0; k < set.strokes.size();) {
    const int gi = set.strokes[k].group;
    const StrokeGroup g = gi >= 0 && std::size_t(gi) < set.groups.size() ? set.groups[std::size_t(gi)] : StrokeGroup{};
    const bool hex = hex_exact(g.color);
    const std::string paint = detail::hex_color(to_rgb(g.color));
    out += "  <g";
    attr(out, "dcv:constraint", kind_word(g.kind));
    if (g.kind == StrokeKind::FixedIllumination) {
      std::string v = exact_float(g.value[0]);
      if (g.value[1] != g.value[0] || g.value[2] != g.value[0])
        v += ' ' + exact_float(g.value[1]) + ' ' + exact_float(g.value[2]);
      attr(out, "dcv:illumination", v);
    }
    attr(out, "stroke", paint);
    if (!hex)  // viewers without CSS Color 4 keep the attribute's nearest #rrggbb
      attr(out, "style", "stroke:color(srgb " + exact_float(g.color[0]) + ' ' + exact_float(g.color[1]) + ' ' +
                             exact_float(g.color[2]) + ')');
    attr(out, "fill", "none");
    attr(out, "stroke-linecap", "round");
    attr(out, "stroke-linejoin", "round");
    out += ">\n";
    for (; k < set.strokes.size() && set.strokes[k].group == gi; ++k) {
      const Stroke& s = set.strokes[k];
      out += "    <path";
      attr(out, "stroke-width", exact(s.width));
      if (!s.fill_polygons.empty()) {
        attr(out, "fill", paint);
        attr(out, "fill-rule", "evenodd");
      }
      attr(out, "d", stroke_data(s));
      out += "/>\n";
    }
    out += "  </g>\n";
  }
  out += "</svg>\n";
  return out;
}

// Per group, every stroke's segments as capsules (a one-point polyline: a
// disc) and its fill polygons, marked row by row; see cover_capsule and
// cover_fill. The work is proportional to the covered rows of each segment's
// bounding box, clipped to the image.
Result<StrokeCoverage> cover_strokes(const StrokeSet& set, int width, int height) {
  if (width <= 0 || height <= 0)
    return make_error(ErrorCode::Argument, "cover_strokes: the image size " + std::to_string(width) + "x" +
                                               std::to_string(height) + " is not positive");
  if (std::uint64_t(width) * std::uint64_t(height) > (std::uint64_t(1) << 32))
    return make_error(ErrorCode::Argument, "cover_strokes: the image has more than 2^32 pixels");
  if (!(set.width > 0) || !(set.height > 0) || !std::isfinite(set.width) || !std::isfinite(set.height))
    return make_error(ErrorCode::Argument, "cover_strokes: the stroke canvas " + message_number(set.width) + "x" +
                                               message_number(set.height) + " is not a positive size");
  const double ratio = (double(width) / height) / (set.width / set.height);
  if (!(ratio <= 1.01 && ratio >= 1 / 1.01))
    return make_error(ErrorCode::Argument,
                      "the stroke canvas " + message_number(set.width) + "x" + message_number(set.height) +
                          " has another aspect ratio than the " + std::to_string(width) + "x" + std::to_string(height) +
                          " image (more than 1% apart): were the strokes drawn on another picture?");
  const Scale sc{width / set.width, height / set.height};
  if (!std::isfinite(sc.x) || !std::isfinite(sc.y))
    return make_error(ErrorCode::Argument, "cover_strokes: the stroke canvas is too small for the image");
  std::vector<std::vector<std::size_t>> members(set.groups.size());
  for (std::size_t k = 0; k < set.strokes.size(); ++k) {
    const Stroke& s = set.strokes[k];
    if (s.group < 0 || std::size_t(s.group) >= set.groups.size())
      return make_error(ErrorCode::Argument, "cover_strokes: stroke " + std::to_string(k) + " names group " +
                                                 std::to_string(s.group) + " of " + std::to_string(set.groups.size()));
    if (!(s.width > 0) || !std::isfinite(s.width))
      return make_error(ErrorCode::Argument, "cover_strokes: stroke " + std::to_string(k) + " has width " +
                                                 message_number(s.width));
    for (const auto* lines : {&s.polylines, &s.fill_polygons})
      for (const std::vector<Vec2>& line : *lines)
        for (const Vec2& p : line)
          if (!std::isfinite(p.x) || !std::isfinite(p.y))
            return make_error(ErrorCode::Argument,
                              "cover_strokes: stroke " + std::to_string(k) + " has a coordinate that is not finite");
    members[std::size_t(s.group)].push_back(k);
  }
  StrokeCoverage out;
  out.scale_x = sc.x;
  out.scale_y = sc.y;
  out.pixels.resize(set.groups.size());
  Marker mk(width, height);
  std::vector<std::pair<int, double>> xs;
  for (std::size_t g = 0; g < set.groups.size(); ++g) {
    for (std::size_t k : members[g]) {
      const Stroke& s = set.strokes[k];
      const double r = s.width / 2;
      for (const std::vector<Vec2>& line : s.polylines) {
        if (line.size() == 1) cover_capsule(line[0], line[0], r, false, sc, mk);
        for (std::size_t i = 1; i < line.size(); ++i) cover_capsule(line[i - 1], line[i], r, i == 1, sc, mk);
      }
      if (s.filled) cover_fill(s.fill_polygons, sc, mk, xs);
    }
    out.pixels[g] = mk.take();
  }
  return out;
}

}  // namespace dcurves
