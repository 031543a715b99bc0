// SPDX-License-Identifier: GPL-3.0-or-later
// dcurves SVG reader (spec/format.md, version 1.0). Stages:
//  1. size limit, XML parse (pugixml);
//  2. the root: SVG namespace, dcv:version, dcv:space, canvas size, viewBox
//     and preserveAspectRatio -> the view transform;
//  3. a vocabulary pass over every element: unknown elements or attributes
//     of our namespace (found by URI, never by prefix) are errors;
//  4. the tree walk: <g>/<a>/<switch> compose transforms, <path> elements
//     with dcv:left and dcv:right become curves (resolved to canvas pixels;
//     a dcv:witness undoes a mirror or reverse baked into d, spec §5.6),
//     an <image dcv:role="preview"> becomes the preview, a
//     <g dcv:keyframe="TIME"> starts a keyframe (format 1.1, spec §17);
//  5. validate() on the result.
#include <dcurves/format/animation.h>
#include <dcurves/format/geometry.h>
#include <dcurves/format/io.h>
#include <dcurves/format/svg.h>

#include "base64.h"
#include "number.h"
#include "svg_color.h"
#include "svg_path.h"
#include "svg_transform.h"
#include "svg_values.h"
#include "witness.h"
#include "xml_util.h"

#include <pugixml.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace dcurves {

namespace {

using detail::Affine;
using detail::trim;

constexpr const char* kSvgNs = "http://www.w3.org/2000/svg";
constexpr const char* kXlinkNs = "http://www.w3.org/1999/xlink";
// Deeper element nesting is rejected (bounds the recursion of stage 4).
constexpr int kMaxDepth = 256;

bool in_ns(const pugi::xml_node& n, const char* uri) {
  return detail::namespace_of(n, n.name(), false) == uri;
}

bool is_svg(const pugi::xml_node& n, std::string_view local) {
  return n.type() == pugi::node_element && detail::local_name(n.name()) == local && in_ns(n, kSvgNs);
}

bool is_ours(const pugi::xml_node& n, const pugi::xml_attribute& a) {
  return std::strchr(a.name(), ':') != nullptr &&
         detail::namespace_of(n, a.name(), true) == kNamespaceUri;
}

// The attribute of our namespace with this local name (null if absent).
pugi::xml_attribute ext_attr(const pugi::xml_node& n, std::string_view local) {
  for (pugi::xml_attribute a : n.attributes())
    if (detail::local_name(a.name()) == local && is_ours(n, a)) return a;
  return {};
}

// An attribute without namespace (e.g. width, d, transform).
pugi::xml_attribute plain_attr(const pugi::xml_node& n, const char* name) {
  return n.attribute(name);
}

bool is_id_token(std::string_view s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
          c == '.' || c == ':' || c == '-'))
      return false;
  return true;
}

// The value of sorted stops just before position s: where stops coincide at
// s, the earliest of them (Curve's interpolation gives the value just after:
// the latest). Used for the end of a split piece.
template <class Stop, class Get>
auto value_before(const std::vector<Stop>& stops, double s, Get get) {
  auto it = std::lower_bound(stops.begin(), stops.end(), s,
                             [](const Stop& st, double v) { return st.pos < v; });
  if (it == stops.begin()) return get(stops.front());
  if (it == stops.end()) return get(stops.back());
  if (it->pos == s) return get(*it);
  const Stop& a = *(it - 1);
  const Stop& b = *it;
  return get(a) + (get(b) - get(a)) * ((s - a.pos) / (b.pos - a.pos));
}

class Reader {
 public:
  Reader(std::string_view text, const SvgReadOptions& opt)
      : text_(text), opt_(opt), map_(text, opt.source_name) {}

  // A static document; a file with keyframe groups is Unsupported here.
  Result<Document> run() {
    if (auto st = parse(); !st) return st.error();
    if (!frames_.empty())
      return err(frames_.front().node, ErrorCode::Unsupported,
                 "the file is an animation of " + std::to_string(frames_.size()) +
                     " keyframes (spec §17): read it as an animation (dcurves animate)");
    doc_.curves = std::move(loose_.kf.curves);
    if (auto st = validate(doc_, opt_.limits); !st) {
      Error e = st.error();
      e.file = opt_.source_name;
      return e;
    }
    return std::move(doc_);
  }

  // An animation; a file without keyframe groups is one keyframe at time 0.
  Result<Animation> run_animation() {
    if (auto st = parse(); !st) return st.error();
    Animation a;
    a.canvas = doc_.canvas;
    a.space = doc_.space;
    if (frames_.empty()) frames_.push_back(std::move(loose_));
    for (Frame& f : frames_) a.keyframes.push_back(std::move(f.kf));
    if (auto st = validate(a, opt_.limits); !st) {
      Error e = st.error();
      e.file = opt_.source_name;
      return e;
    }
    return a;
  }

 private:
  // Stages 1-4.
  Status parse() {
    const Limits& lim = opt_.limits;
    if (text_.size() > lim.max_file_bytes)
      return make_error(ErrorCode::Limit,
                        "file is larger than the limit of " + std::to_string(lim.max_file_bytes) +
                            " bytes",
                        opt_.source_name);
    if (auto st = detail::parse_xml(text_, map_, xml_); !st) return st.error();
    pugi::xml_node root = xml_.document_element();
    if (!root || !is_svg(root, "svg"))
      return map_.error_at(root, ErrorCode::Parse,
                           "not an SVG file (the root must be <svg> in the namespace " +
                               std::string(kSvgNs) + ")");
    if (auto st = check_vocabulary(root); !st) return st.error();
    Affine view;
    if (auto st = read_root(root, view); !st) return st.error();
    if (auto st = walk(root, view); !st) return st.error();
    if (!frames_.empty() && !loose_.kf.curves.empty())
      return err(loose_.node, ErrorCode::Invalid,
                 "a curve outside the keyframe groups (in a file with <g dcv:keyframe> groups "
                 "every curve belongs to one)");
    return Ok{};
  }

  Error err(const pugi::xml_node& n, ErrorCode code, const std::string& msg) const {
    return map_.error_at(n, code, msg);
  }
  // An error from a value parser, located at n and naming the attribute.
  Error attr_err(const pugi::xml_node& n, const pugi::xml_attribute& a, const Error& e) const {
    return err(n, e.code, "attribute " + std::string(a.name()) + ": " + e.message);
  }

  // Stage 3: our namespace's vocabulary, on every element of the document.
  Status check_vocabulary(const pugi::xml_node& root) {
    struct Frame {
      pugi::xml_node node;
      int depth;
    };
    std::vector<Frame> stack{{root, 1}};
    while (!stack.empty()) {
      auto [n, depth] = stack.back();
      stack.pop_back();
      if (depth > kMaxDepth)
        return err(n, ErrorCode::Limit,
                   "elements are nested deeper than " + std::to_string(kMaxDepth) + " levels");
      std::string_view local = detail::local_name(n.name());
      if (in_ns(n, kNamespaceUri)) {
        if (local == "keyframes" || local == "keyframe")
          return err(n, ErrorCode::Unsupported,
                     "<dcv:" + std::string(local) +
                         "> elements are not part of the format: keyframes are <g dcv:keyframe=\"TIME\"> "
                         "groups (spec §17)");
        return err(n, ErrorCode::Invalid,
                   "unknown element <" + std::string(n.name()) + "> in the namespace " +
                       kNamespaceUri);
      }
      const bool svg = in_ns(n, kSvgNs);
      std::vector<std::string_view> seen;
      for (pugi::xml_attribute a : n.attributes()) {
        if (!is_ours(n, a)) continue;
        std::string_view name = detail::local_name(a.name());
        if (!allowed(n == root, svg ? local : std::string_view(), name)) {
          static constexpr std::string_view kKnown[] = {"version", "space", "id",     "left",
                                                        "right",   "blur",  "lifetime", "layer",
                                                        "role",    "keyframe", "easing", "witness"};
          bool known = std::find(std::begin(kKnown), std::end(kKnown), name) != std::end(kKnown);
          return err(n, ErrorCode::Invalid,
                     known ? "attribute " + std::string(a.name()) + " is not allowed on <" +
                                 std::string(n.name()) + ">"
                           : "unknown attribute " + std::string(a.name()) +
                                 " in the namespace " + kNamespaceUri);
        }
        if (std::find(seen.begin(), seen.end(), name) != seen.end())
          return err(n, ErrorCode::Invalid, "attribute " + std::string(a.name()) + " given twice");
        seen.push_back(name);
      }
      for (pugi::xml_node c = n.last_child(); c; c = c.previous_sibling())
        if (c.type() == pugi::node_element) stack.push_back({c, depth + 1});
    }
    return Ok{};
  }

  // Where each of our attributes may appear (svg_local: the element's local
  // name when it is in the SVG namespace, else empty).
  static bool allowed(bool is_root, std::string_view svg_local, std::string_view attr) {
    if (attr == "version" || attr == "space") return is_root;
    if (attr == "id" || attr == "left" || attr == "right" || attr == "blur" || attr == "lifetime" ||
        attr == "witness")
      return svg_local == "path";
    if (attr == "layer" || attr == "keyframe" || attr == "easing") return svg_local == "g";
    if (attr == "role") return svg_local == "image";
    return false;
  }

  // Stage 2: version, space, canvas and the viewBox -> viewport transform.
  Status read_root(const pugi::xml_node& root, Affine& view) {
    if (pugi::xml_attribute a = ext_attr(root, "version")) {
      std::string v = trim(a.value());
      std::size_t dot = v.find('.');
      auto digits = [](std::string_view s) {
        return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
      };
      if (dot == std::string::npos || !digits(std::string_view(v).substr(0, dot)) ||
          !digits(std::string_view(v).substr(dot + 1)))
        return err(root, ErrorCode::Parse,
                   "attribute " + std::string(a.name()) + ": '" + v + "' is not a version M.N");
      std::string_view major = std::string_view(v).substr(0, dot);
      while (major.size() > 1 && major.front() == '0') major.remove_prefix(1);
      if (major != "1" && major != "0")
        return err(root, ErrorCode::Unsupported,
                   "format version " + v + " is not supported (this reader implements " +
                       kFormatVersion + ")");
    }
    if (pugi::xml_attribute a = ext_attr(root, "space")) {
      std::string v = trim(a.value());
      if (v == "srgb") doc_.space = DiffusionSpace::Srgb;
      else if (v == "linear-srgb") doc_.space = DiffusionSpace::LinearSrgb;
      else if (v == "oklab") doc_.space = DiffusionSpace::Oklab;
      else
        return err(root, ErrorCode::Invalid,
                   "attribute " + std::string(a.name()) + ": '" + v +
                       "' is not srgb, linear-srgb or oklab");
    }
    // viewBox.
    bool has_vb = false;
    double vb[4] = {0, 0, 0, 0};
    if (pugi::xml_attribute a = plain_attr(root, "viewBox")) {
      auto box = detail::parse_view_box(a.value());
      if (!box) return attr_err(root, a, box.error());
      vb[0] = box->x;
      vb[1] = box->y;
      vb[2] = box->width;
      vb[3] = box->height;
      has_vb = true;
    }
    double size[2];
    const char* names[2] = {"width", "height"};
    for (int i = 0; i < 2; ++i) {
      pugi::xml_attribute a = plain_attr(root, names[i]);
      if (!a) {
        if (!has_vb)
          return err(root, ErrorCode::Invalid,
                     std::string("the root <svg> needs ") + names[i] + " or a viewBox");
        size[i] = vb[2 + i];
        continue;
      }
      auto len = detail::parse_length(a.value());
      if (!len) return attr_err(root, a, len.error());
      if (!(*len > 0)) return err(root, ErrorCode::Invalid, std::string("attribute ") + names[i] + ": must be > 0");
      size[i] = *len;
    }
    const Limits& lim = opt_.limits;
    if (size[0] > lim.max_canvas_side || size[1] > lim.max_canvas_side ||
        size[0] * size[1] > lim.max_canvas_pixels)
      return err(root, ErrorCode::Limit,
                 "canvas " + message_number(size[0]) + "x" + message_number(size[1]) +
                     " exceeds the limits (" + message_number(lim.max_canvas_side) + " per side, " +
                     message_number(lim.max_canvas_pixels) + " pixels)");
    doc_.canvas = {size[0], size[1]};
    if (has_vb) {
      auto par = parse_aspect(plain_attr(root, "preserveAspectRatio").value());
      if (!par) return attr_err(root, plain_attr(root, "preserveAspectRatio"), par.error());
      view = view_transform(vb, size, *par);
    }
    return Ok{};
  }

  struct Aspect {
    int ax = 1, ay = 1;  // 0 = Min, 1 = Mid, 2 = Max; ax < 0 = none
    bool slice = false;
  };

  static Result<Aspect> parse_aspect(std::string_view s) {
    std::vector<std::string> words;
    std::size_t pos = 0;
    while (true) {
      detail::skip_space(s, pos);
      if (pos == s.size()) break;
      std::size_t b = pos;
      while (pos < s.size() && !detail::is_xml_space(s[pos])) ++pos;
      words.emplace_back(s.substr(b, pos - b));
    }
    Aspect r;
    std::size_t i = 0;
    if (i < words.size() && words[i] == "defer") ++i;
    auto bad = make_error(ErrorCode::Parse,
                          "expected [defer] none|xMinYMin..xMaxYMax [meet|slice]");
    if (i == words.size()) return words.empty() ? Result<Aspect>(r) : Result<Aspect>(bad);
    const std::string& al = words[i++];
    if (al == "none") {
      r.ax = -1;
    } else {
      auto axis = [](std::string_view w) { return w == "Min" ? 0 : w == "Mid" ? 1 : w == "Max" ? 2 : -1; };
      if (al.size() != 8 || al[0] != 'x' || al[4] != 'Y') return bad;
      r.ax = axis(std::string_view(al).substr(1, 3));
      r.ay = axis(std::string_view(al).substr(5, 3));
      if (r.ax < 0 || r.ay < 0) return bad;
    }
    if (i < words.size()) {
      if (words[i] == "slice") r.slice = true;
      else if (words[i] != "meet") return bad;
      ++i;
    }
    if (i != words.size()) return bad;
    return r;
  }

  // SVG 2 §8.2 "equivalent transform of an SVG viewport".
  static Affine view_transform(const double vb[4], const double size[2], const Aspect& par) {
    double sx = size[0] / vb[2], sy = size[1] / vb[3];
    if (par.ax >= 0) {
      sx = sy = par.slice ? std::max(sx, sy) : std::min(sx, sy);
    }
    double tx = -vb[0] * sx, ty = -vb[1] * sy;
    if (par.ax >= 0) {
      tx += (size[0] - vb[2] * sx) * 0.5 * par.ax;
      ty += (size[1] - vb[3] * sy) * 0.5 * par.ay;
    }
    return {sx, 0, 0, sy, tx, ty};
  }

  // Stage 4: the tree walk under `n`, with `m` mapping n's user space to canvas.
  Status walk(const pugi::xml_node& n, const Affine& m) {
    for (pugi::xml_node c : n.children()) {
      if (c.type() != pugi::node_element || !in_ns(c, kSvgNs)) continue;
      std::string_view local = detail::local_name(c.name());
      if (local == "g" || local == "a" || local == "switch") {
        auto t = transform_of(c);
        if (!t) return t.error();
        const int outer = cur_;
        if (auto st = begin_keyframe(c); !st) return st;
        if (auto st = walk(c, m * *t); !st) return st;
        cur_ = outer;
      } else if (local == "path") {
        if (auto st = read_path(c, m); !st) return st;
      } else if (local == "image") {
        if (auto st = read_image(c); !st) return st;
      } else if (local == "svg") {
        if (pugi::xml_node p = find_curve(c))
          return err(p, ErrorCode::Unsupported,
                     "diffusion curves inside a nested <svg> are not supported");
      }
      // defs, symbol, clipPath, mask, pattern, marker, use and the rest: ignored.
    }
    return Ok{};
  }

  // A <g dcv:keyframe="TIME" [dcv:easing="E"]> opens a keyframe: the curves
  // under it belong to it (spec §17 "Animation").
  Status begin_keyframe(const pugi::xml_node& g) {
    pugi::xml_attribute time = ext_attr(g, "keyframe"), easing = ext_attr(g, "easing");
    if (!time) {
      if (easing)
        return err(g, ErrorCode::Invalid,
                   "attribute " + std::string(easing.name()) + " needs dcv:keyframe on the same element");
      return Ok{};
    }
    if (cur_ >= 0)
      return err(g, ErrorCode::Invalid, "a keyframe group inside another keyframe group");
    Frame f;
    f.node = g;
    auto t = detail::parse_number_full(time.value());
    if (!t) return err(g, ErrorCode::Parse, "attribute " + std::string(time.name()) + ": expected a time (a number)");
    f.kf.time = *t;
    if (!frames_.empty() && !(f.kf.time > frames_.back().kf.time))
      return err(g, ErrorCode::Invalid,
                 "keyframe times must increase: " + message_number(f.kf.time) + " after " +
                     message_number(frames_.back().kf.time));
    if (easing) {
      auto e = parse_easing(easing.value());
      if (!e) return attr_err(g, easing, e.error());
      f.kf.easing = *e;
    }
    frames_.push_back(std::move(f));
    cur_ = int(frames_.size()) - 1;
    return Ok{};
  }

  static pugi::xml_node find_curve(const pugi::xml_node& n) {
    for (pugi::xml_node c : n.children()) {
      if (c.type() != pugi::node_element) continue;
      if (is_svg(c, "path") && (ext_attr(c, "left") || ext_attr(c, "right"))) return c;
      if (pugi::xml_node p = find_curve(c)) return p;
    }
    return {};
  }

  Result<Affine> transform_of(const pugi::xml_node& n) const {
    pugi::xml_attribute a = plain_attr(n, "transform");
    if (!a) return Affine{};
    auto t = detail::parse_transform(a.value());
    if (!t) return attr_err(n, a, t.error());
    return *t;
  }

  Status read_path(const pugi::xml_node& n, const Affine& parent) {
    pugi::xml_attribute left = ext_attr(n, "left"), right = ext_attr(n, "right");
    if (!left && !right) return Ok{};  // an ordinary path
    if (!left || !right)
      return err(n, ErrorCode::Invalid,
                 std::string("a diffusion curve needs both dcv:left and dcv:right (dcv:") +
                     (left ? "right" : "left") + " is missing)");
    const Limits& lim = opt_.limits;
    auto t = transform_of(n);
    if (!t) return t.error();
    const Affine m = parent * *t;
    const double det = m.det();
    if (det == 0) return err(n, ErrorCode::Invalid, "the path's total transform is singular");
    if (!std::isfinite(det))
      return err(n, ErrorCode::Invalid, "the path's total transform overflows");
    pugi::xml_attribute d = plain_attr(n, "d");
    auto pieces = detail::parse_path_data(d.value(), m, lim.max_segments_per_curve);
    if (!pieces) return attr_err(n, d, pieces.error());
    if (pieces->empty()) return err(n, ErrorCode::Invalid, "path has no segments");
    for (const detail::PathPiece& p : *pieces)
      for (const Vec2& q : p.points)
        if (!std::isfinite(q.x) || !std::isfinite(q.y))
          return err(n, ErrorCode::Invalid, "attribute d: a coordinate overflows after the transform");
        else if (std::abs(q.x) > lim.max_coordinate || std::abs(q.y) > lim.max_coordinate)
          // Checked here, before the arc lengths of split() are measured.
          return err(n, ErrorCode::Limit,
                     "attribute d: a control point lies beyond the coordinate limit of " +
                         detail::format_shortest(lim.max_coordinate) + " px (after the transform)");

    Curve proto;
    auto l = detail::parse_color_stops(left.value(), lim.max_stops_per_curve);
    if (!l) return attr_err(n, left, l.error());
    auto r = detail::parse_color_stops(right.value(), lim.max_stops_per_curve);
    if (!r) return attr_err(n, right, r.error());
    proto.left = std::move(*l);
    proto.right = std::move(*r);
    if (det < 0) std::swap(proto.left, proto.right);  // a mirror keeps sides on the geometry
    if (pugi::xml_attribute b = ext_attr(n, "blur")) {
      auto bl = detail::parse_blur_stops(b.value(), lim.max_stops_per_curve);
      if (!bl) return attr_err(n, b, bl.error());
      const double scale = std::sqrt(std::fabs(det));
      for (BlurStop& s : *bl) s.sigma *= scale;
      proto.blur = std::move(*bl);
    }
    if (pugi::xml_attribute a = ext_attr(n, "lifetime")) {
      auto v = detail::parse_number_full(a.value());
      if (!v) return err(n, ErrorCode::Parse, "attribute " + std::string(a.name()) + ": expected a number");
      if (*v < 0) return err(n, ErrorCode::Invalid, "attribute " + std::string(a.name()) + ": must be >= 0");
      proto.lifetime = *v;
    }
    Frame& frame = cur_ >= 0 ? frames_[std::size_t(cur_)] : loose_;
    std::map<std::string, std::pair<int, int>>& ids = frame.ids;
    std::vector<Curve>& curves_out = frame.kf.curves;  // this frame's curves
    if (cur_ < 0 && curves_out.empty()) loose_.node = n;
    std::string id;
    if (pugi::xml_attribute a = ext_attr(n, "id")) {
      id = trim(a.value());
      if (!is_id_token(id))
        return err(n, ErrorCode::Invalid,
                   "attribute " + std::string(a.name()) + ": '" + id + "' is not an id ([A-Za-z0-9_.:-]+)");
      // An editor's duplicate (Inkscape copies dcv:id verbatim but gives the
      // copy a fresh SVG id): a repeated dcv:id yields to an unused SVG id
      // (spec §9 rule 3).
      if (ids.count(id))
        if (pugi::xml_attribute s = plain_attr(n, "id")) {
          std::string alt = trim(s.value());
          if (is_id_token(alt) && !ids.count(alt)) id = alt;
        }
    } else if (pugi::xml_attribute a = plain_attr(n, "id")) {
      id = trim(a.value());
      if (!is_id_token(id))
        return err(n, ErrorCode::Invalid,
                   "attribute id: '" + id + "' is not a curve id ([A-Za-z0-9_.:-]+); set dcv:id");
    } else {
      id = "c" + std::to_string(curves_out.size());
    }

    if (pugi::xml_attribute w = ext_attr(n, "witness"))
      if (auto st = check_witness(n, w, *pieces, m, id, proto); !st) return st;

    std::vector<Curve> curves = split(std::move(*pieces), proto, id);
    for (Curve& c : curves) {
      auto [it, fresh] = ids.emplace(c.id, map_.locate(n.offset_debug() - 1));
      if (!fresh)
        return err(n, ErrorCode::Invalid,
                   "duplicate curve id '" + c.id + "' (first used by the element at line " +
                       std::to_string(it->second.first) + ", column " +
                       std::to_string(it->second.second) + ")");
      if (curves_out.size() == lim.max_curves)
        return err(n, ErrorCode::Limit,
                   "more than " + std::to_string(lim.max_curves) + " curves (the limit)");
      curves_out.push_back(std::move(c));
    }
    return Ok{};
  }

  // Spec §5.6: the witness of d as written (the path's user space, where §6
  // defines the sides, so transforms are undone) against the stored one. A
  // mirror or reverse baked into d behind our back is undone on the sides
  // and stops of `proto` (the whole path's), with a warning.
  Status check_witness(const pugi::xml_node& n, const pugi::xml_attribute& w,
                       const std::vector<detail::PathPiece>& pieces, const Affine& m,
                       const std::string& id, Curve& proto) {
    auto stored = detail::parse_witness(w.value());
    if (!stored) return attr_err(n, w, stored.error());
    const double det = m.det();
    const Affine inv{m.d / det, -m.b / det, -m.c / det, m.a / det, 0, 0};
    const Vec2 t = inv.apply({m.e, m.f});
    const Affine back{inv.a, inv.b, inv.c, inv.d, -t.x, -t.y};
    detail::WitnessSum sum;
    for (const detail::PathPiece& p : pieces) {
      if (m == Affine{}) {
        sum.add(p.points);
        continue;
      }
      std::vector<Vec2> user = p.points;
      for (Vec2& q : user) q = back.apply(q);
      sum.add(user);
    }
    const char* what = nullptr;
    switch (detail::compare_witness(*stored, sum.result())) {
      case detail::WitnessVerdict::Mirrored:
        std::swap(proto.left, proto.right);
        what = "its geometry was mirrored (d rewritten by an editor) without swapping dcv:left "
               "and dcv:right: the sides were swapped back";
        break;
      case detail::WitnessVerdict::Reversed:
        std::swap(proto.left, proto.right);
        reverse_stops(proto);
        what = "its drawing direction was reversed (d rewritten by an editor) without swapping "
               "the sides and reversing the stops: sides swapped, stop positions s -> 1 - s";
        break;
      case detail::WitnessVerdict::MirroredReversed:
        reverse_stops(proto);
        what = "its geometry was mirrored and reversed (d rewritten by an editor): stop positions "
               "s -> 1 - s, sides kept";
        break;
      default: break;  // unchanged, edited or undecidable: nothing to undo
    }
    if (what && opt_.warnings) {
      auto [line, column] = map_.locate(n.offset_debug() - 1);
      opt_.warnings->push_back({opt_.source_name, line, column,
                                "curve '" + id + "': " + what + " (dcv:witness, spec §5.6)"});
    }
    return Ok{};
  }

  // Spec §11 rule 3: positions s -> 1 - s, the lists reversed.
  static void reverse_stops(Curve& c) {
    auto flip = [](auto& stops) {
      std::reverse(stops.begin(), stops.end());
      for (auto& st : stops) st.pos = 1 - st.pos;
    };
    flip(c.left);
    flip(c.right);
    flip(c.blur);
  }

  // One curve per subpath. With several, stop positions are fractions of the
  // whole path's arc length and each piece gets its interval's share.
  static std::vector<Curve> split(std::vector<detail::PathPiece> pieces, const Curve& proto,
                                  const std::string& id) {
    std::vector<Curve> out;
    if (pieces.size() == 1) {
      Curve c = proto;
      c.id = id;
      c.points = std::move(pieces[0].points);
      c.closed = pieces[0].closed;
      out.push_back(std::move(c));
      return out;
    }
    std::vector<double> len;
    double total = 0;
    for (const detail::PathPiece& p : pieces) {
      Curve tmp;
      tmp.points = p.points;
      len.push_back(ArcLength(tmp).total());
      total += len.back();
    }
    double done = 0;
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      Curve c;
      c.id = k == 0 ? id : id + "." + std::to_string(k + 1);
      c.points = std::move(pieces[k].points);
      c.closed = pieces[k].closed;
      c.lifetime = proto.lifetime;
      // Zero total length: every piece reads the stops from 0.
      double a = total > 0 ? done / total : 0;
      double b = total > 0 ? std::min(1.0, (done + len[k]) / total) : 0;
      if (k + 1 == pieces.size() && total > 0) b = 1;
      done += len[k];
      c.left = restrict(proto.left, a, b, &Curve::left_color, proto);
      c.right = restrict(proto.right, a, b, &Curve::right_color, proto);
      c.blur = restrict_blur(proto.blur, a, b, proto);
      out.push_back(std::move(c));
    }
    return out;
  }

  // The stops of [a, b] (fractions of the whole path) remapped to [0, 1]:
  // the value just after a, the stops strictly inside, the value just before b.
  template <class Stop, class Get>
  static std::vector<Stop> restrict_generic(const std::vector<Stop>& stops, double a, double b,
                                            Get value_after) {
    std::vector<Stop> out;
    if (stops.empty()) return out;
    auto get = [](const Stop& s) {
      if constexpr (std::is_same_v<Stop, ColorStop>) return s.color;
      else return s.sigma;
    };
    auto make = [](double pos, auto v) {
      Stop s;
      s.pos = pos;
      if constexpr (std::is_same_v<Stop, ColorStop>) s.color = v;
      else s.sigma = v;
      return s;
    };
    out.push_back(make(0, value_after(a)));
    if (b <= a) return out;
    for (const Stop& s : stops)
      if (s.pos > a && s.pos < b) out.push_back(make(std::clamp((s.pos - a) / (b - a), 0.0, 1.0), get(s)));
    out.push_back(make(1, value_before(stops, b, get)));
    return out;
  }

  static std::vector<ColorStop> restrict(const std::vector<ColorStop>& stops, double a, double b,
                                         Rgb (Curve::*side)(double) const, const Curve& proto) {
    return restrict_generic(stops, a, b, [&](double s) { return (proto.*side)(s); });
  }
  static std::vector<BlurStop> restrict_blur(const std::vector<BlurStop>& stops, double a, double b,
                                             const Curve& proto) {
    return restrict_generic(stops, a, b, [&](double s) { return proto.blur_sigma(s); });
  }

  Status read_image(const pugi::xml_node& n) {
    pugi::xml_attribute role = ext_attr(n, "role");
    if (!role) return Ok{};  // an ordinary image
    if (trim(role.value()) != "preview")
      return err(n, ErrorCode::Invalid,
                 "attribute " + std::string(role.name()) + ": '" + role.value() + "' is not 'preview'");
    if (doc_.preview) return err(n, ErrorCode::Invalid, "more than one preview image");
    pugi::xml_attribute href = plain_attr(n, "href");
    if (!href)
      for (pugi::xml_attribute a : n.attributes())
        if (detail::local_name(a.name()) == "href" && std::strchr(a.name(), ':') &&
            detail::namespace_of(n, a.name(), true) == kXlinkNs)
          href = a;
    if (!href) return err(n, ErrorCode::Invalid, "the preview image has no href");
    std::string_view v = href.value();
    std::size_t comma = v.find(',');
    std::string head = trim(v.substr(0, comma == std::string_view::npos ? v.size() : comma));
    Preview p;
    if (head == "data:image/png;base64") p.mime = "image/png";
    else if (head == "data:image/jpeg;base64") p.mime = "image/jpeg";
    else
      return err(n, ErrorCode::Unsupported,
                 "attribute " + std::string(href.name()) +
                     ": the preview must be a data:image/png;base64 or data:image/jpeg;base64 URI");
    auto bytes = detail::base64_decode(v.substr(comma + 1));
    if (!bytes)
      return err(n, ErrorCode::Parse, "attribute " + std::string(href.name()) + ": bad base64 data");
    if (bytes->empty()) return err(n, ErrorCode::Invalid, "the preview image is empty");
    // The data must be what the URL says: PNG or JPEG signature (spec §10).
    const bool png = bytes->size() >= 8 && std::memcmp(bytes->data(), "\x89PNG\r\n\x1a\n", 8) == 0;
    const bool jpeg = bytes->size() >= 3 && std::memcmp(bytes->data(), "\xff\xd8\xff", 3) == 0;
    if (p.mime == "image/png" ? !png : !jpeg)
      return err(n, ErrorCode::Invalid,
                 std::string("the preview data is not a ") + (p.mime == "image/png" ? "PNG" : "JPEG") + " image");
    p.data = std::move(*bytes);
    doc_.preview = std::move(p);
    return Ok{};
  }

  std::string_view text_;
  const SvgReadOptions& opt_;
  detail::SourceMap map_;
  // Owns every node that frames_ refers to: it lives as long as the Reader,
  // so errors raised after the walk can still point at their element.
  pugi::xml_document xml_;
  Document doc_;  // canvas, space, preview; the curves are in the frames
  // The curves of one keyframe group, or the loose curves outside any.
  struct Frame {
    Keyframe kf;
    std::map<std::string, std::pair<int, int>> ids;  // curve id -> line, column
    pugi::xml_node node;  // the group; for the loose curves, the first one
  };
  std::vector<Frame> frames_;
  Frame loose_;
  int cur_ = -1;  // the open keyframe group (index into frames_), -1: none
};

}  // namespace

std::string ReadWarning::to_string() const { return message_location(file, line, column) + "warning: " + message; }

Result<Document> read_svg(std::string_view text, const SvgReadOptions& opt) {
  return Reader(text, opt).run();
}

Result<Document> read_svg_file(const std::string& path, SvgReadOptions opt) {
  auto text = read_document_text(path, opt.limits.max_file_bytes);
  if (!text) return text.error();
  opt.source_name = path;
  return read_svg(*text, opt);
}

Result<Animation> read_animation(std::string_view text, const SvgReadOptions& opt) {
  return Reader(text, opt).run_animation();
}

Result<Animation> read_animation_file(const std::string& path, SvgReadOptions opt) {
  auto text = read_document_text(path, opt.limits.max_file_bytes);
  if (!text) return text.error();
  opt.source_name = path;
  return read_animation(*text, opt);
}

}  // namespace dcurves
