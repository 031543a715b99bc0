// SPDX-License-Identifier: GPL-3.0-or-later
// In-place preview refresh (spec §10): replaces the data of the one
// <image dcv:role="preview"> of an SVG file, or inserts one as the first
// child of the root covering the viewBox, and leaves the rest of the XML
// as it was parsed (comments, foreign namespaces, editor attributes):
// unlike a read + write through the Document, which keeps only what the
// format defines.
#include <dcurves/format/svg.h>

#include "base64.h"
#include "number.h"
#include "xml_util.h"

#include <pugixml.hpp>

#include <cctype>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace dcurves {

namespace {

constexpr const char* kSvgNs = "http://www.w3.org/2000/svg";
constexpr const char* kXlinkNs = "http://www.w3.org/1999/xlink";

// A usable prefix: an ASCII NCName ([A-Za-z_][A-Za-z0-9._-]*) not reserved;
// a declaration with another name is malformed and not used.
bool is_ncname(std::string_view p) {
  if (p.empty() || !(std::isalpha(static_cast<unsigned char>(p[0])) || p[0] == '_')) return false;
  // Names beginning with "xml" (any case) are reserved (Namespaces in XML §3).
  if (p.size() >= 3 && std::tolower(static_cast<unsigned char>(p[0])) == 'x' &&
      std::tolower(static_cast<unsigned char>(p[1])) == 'm' && std::tolower(static_cast<unsigned char>(p[2])) == 'l')
    return false;
  for (char c : p)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) return false;
  return true;
}

// The prefix bound to `uri` on the root ("" = none found).
std::string prefix_of(const pugi::xml_node& root, const char* uri) {
  for (pugi::xml_attribute a : root.attributes()) {
    const std::string_view n = a.name();
    if (n.substr(0, 6) == "xmlns:" && is_ncname(n.substr(6)) && std::string_view(a.value()) == uri)
      return std::string(n.substr(6));
  }
  return {};
}

// Every prefix the document uses or declares (element and attribute names).
void used_prefixes(const pugi::xml_node& n, std::set<std::string>& out) {
  auto add = [&](std::string_view name) {
    if (name.substr(0, 6) == "xmlns:") out.insert(std::string(name.substr(6)));
    else if (const std::size_t c = name.find(':'); c != std::string_view::npos)
      out.insert(std::string(name.substr(0, c)));
  };
  if (n.type() == pugi::node_element) {
    add(n.name());
    for (pugi::xml_attribute a : n.attributes()) add(a.name());
  }
  for (pugi::xml_node c : n.children()) used_prefixes(c, out);
}

// A prefix bound to `uri` on the root: an existing one, else `preferred`
// (or preferred1, preferred2, ... when that name is declared for another URI
// or used anywhere, even undeclared: binding it would change what those
// names mean), declared on the root.
std::string bind(pugi::xml_node& root, const char* uri, const std::string& preferred) {
  if (std::string p = prefix_of(root, uri); !p.empty()) return p;
  std::set<std::string> taken;
  used_prefixes(root, taken);
  std::string p = preferred;
  for (int k = 1; taken.count(p); ++k) p = preferred + std::to_string(k);
  root.append_attribute(("xmlns:" + p).c_str()) = uri;
  return p;
}

bool is_preview(const pugi::xml_node& n) {
  if (n.type() != pugi::node_element || detail::local_name(n.name()) != "image") return false;
  for (pugi::xml_attribute a : n.attributes())
    if (detail::local_name(a.name()) == "role" && std::string_view(a.name()).find(':') != std::string_view::npos &&
        detail::namespace_of(n, a.name(), true) == kNamespaceUri)
      return std::string_view(a.value()) == "preview";
  return false;
}

void collect(const pugi::xml_node& n, std::vector<pugi::xml_node>& out) {
  for (pugi::xml_node c : n.children()) {
    if (is_preview(c)) out.push_back(c);
    collect(c, out);
  }
}

// The first element with two attributes of one name (not well-formed XML,
// which pugixml does not check), or a null node.
pugi::xml_node duplicate_attribute(const pugi::xml_node& n) {
  if (n.type() == pugi::node_element) {
    std::set<std::string_view> seen;
    for (pugi::xml_attribute a : n.attributes())
      if (!seen.insert(a.name()).second) return n;
  }
  for (pugi::xml_node c : n.children())
    if (pugi::xml_node d = duplicate_attribute(c)) return d;
  return {};
}

}  // namespace

Result<std::string> set_svg_preview(std::string_view text, const Preview& preview,
                                    const std::string& source_name) {
  if (preview.mime != "image/png" && preview.mime != "image/jpeg")
    return make_error(ErrorCode::Argument, "a preview is a PNG or JPEG image, not " + preview.mime);
  if (preview.data.empty()) return make_error(ErrorCode::Argument, "the preview image is empty");
  const detail::SourceMap map(text, source_name);
  pugi::xml_document doc;
  // Keep everything the file has, as it is.
  const pugi::xml_parse_result pr =
      doc.load_buffer(text.data(), text.size(), pugi::parse_full | pugi::parse_ws_pcdata,
                      pugi::encoding_utf8);
  if (!pr)
    return map.error_at(static_cast<std::ptrdiff_t>(pr.offset), ErrorCode::Parse,
                        std::string("malformed XML: ") + pr.description());
  if (pugi::xml_node d = duplicate_attribute(doc))
    return map.error_at(d, ErrorCode::Parse, "an attribute is given twice on <" + std::string(d.name()) + ">");
  pugi::xml_node root = doc.document_element();
  if (!root || detail::local_name(root.name()) != "svg" ||
      detail::namespace_of(root, root.name(), false) != kSvgNs)
    return make_error(ErrorCode::Invalid, "the root element is not an SVG <svg>", source_name);
  std::vector<pugi::xml_node> found;
  collect(root, found);
  if (found.size() > 1)
    return map.error_at(found[1], ErrorCode::Invalid, "a second preview image (spec §10)");
  const std::string url = "data:" + preview.mime + ";base64," + detail::base64_encode(preview.data);

  if (!found.empty()) {
    // Replace the data; keep the element, its geometry and attribute order.
    pugi::xml_node img = found[0];
    bool set = false;
    for (pugi::xml_attribute a : img.attributes()) {
      const std::string_view local = detail::local_name(a.name());
      const bool xlink = std::string_view(a.name()).find(':') != std::string_view::npos &&
                         detail::namespace_of(img, a.name(), true) == kXlinkNs;
      if (local == "href" && (xlink || std::string_view(a.name()) == "href")) {
        a.set_value(url.c_str());
        set = true;
      }
    }
    if (!set) img.append_attribute("href") = url.c_str();
  } else {
    // Insert as the first child of the root, over the viewBox (or the
    // root's user space when there is none); its numbers written exactly.
    const std::string dcv = bind(root, kNamespaceUri, "dcv");
    const std::string xlink = bind(root, kXlinkNs, "xlink");
    double vb[4] = {0, 0, 0, 0};
    const std::string_view vbs = root.attribute("viewBox").value();
    std::size_t pos = 0;
    bool have_vb = !vbs.empty();
    for (int k = 0; k < 4 && have_vb; ++k) {
      detail::skip_comma_space(vbs, pos);
      have_vb = detail::parse_number(vbs, pos, vb[k]);
    }
    have_vb = have_vb && vb[2] > 0 && vb[3] > 0;
    const double x = have_vb ? vb[0] : 0, y = have_vb ? vb[1] : 0;
    const std::string W = have_vb ? detail::format_shortest(vb[2]) : root.attribute("width").value();
    const std::string H = have_vb ? detail::format_shortest(vb[3]) : root.attribute("height").value();
    pugi::xml_node img = root.prepend_child("image");
    img.append_attribute((dcv + ":role").c_str()) = "preview";
    img.append_attribute("x") = detail::format_shortest(x).c_str();
    img.append_attribute("y") = detail::format_shortest(y).c_str();
    img.append_attribute("width") = W.empty() ? "100%" : W.c_str();
    img.append_attribute("height") = H.empty() ? "100%" : H.c_str();
    img.append_attribute("preserveAspectRatio") = "none";
    img.append_attribute((xlink + ":href").c_str()) = url.c_str();
  }
  std::ostringstream out;
  doc.save(out, "", pugi::format_raw | pugi::format_no_declaration, pugi::encoding_utf8);
  // The file's own <?xml ...?> declaration is a node (parse_declaration)
  // and is written back; format_no_declaration only stops pugixml adding one.
  return out.str();
}

}  // namespace dcurves
