// SPDX-License-Identifier: GPL-3.0-or-later
// In-place preview refresh (spec §10): replaces the data of the one
// <image dcv:role="preview"> of an SVG file, or inserts one as the first
// child of the root covering the viewBox, and leaves the rest of the XML
// byte for byte (prolog, comments, foreign namespaces, editor attributes,
// line ends): unlike a read + write through the Document, which keeps only
// what the format defines.
#include <dcurves/format/svg.h>

#include "base64.h"
#include "number.h"
#include "xml_util.h"

#include <pugixml.hpp>

#include <cctype>
#include <iterator>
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

// The start tag of an element in the source text, from the offset of its
// name (pugixml's offset_debug()): where its attributes end (the '/' of
// "/>" or the '>') and each attribute's name and value range.
struct StartTag {
  std::size_t end = 0;
  bool self_closing = false;
  struct Attr {
    std::string_view name;
    std::size_t value_begin, value_end;
  };
  std::vector<Attr> attrs;
};

bool scan_start_tag(std::string_view t, std::ptrdiff_t name_at, StartTag& st) {
  if (name_at <= 0 || std::size_t(name_at) >= t.size() || t[std::size_t(name_at) - 1] != '<') return false;
  std::size_t i = std::size_t(name_at);
  auto space = [&](char c) { return detail::is_xml_space(c); };
  auto name_end = [&](std::size_t k) {
    while (k < t.size() && !space(t[k]) && t[k] != '=' && t[k] != '>' && t[k] != '/') ++k;
    return k;
  };
  i = name_end(i);
  for (;;) {
    while (i < t.size() && space(t[i])) ++i;
    if (i >= t.size()) return false;
    if (t[i] == '>') {
      st.end = i;
      return true;
    }
    if (t[i] == '/') {
      if (i + 1 >= t.size() || t[i + 1] != '>') return false;
      st.end = i;
      st.self_closing = true;
      return true;
    }
    const std::size_t n0 = i;
    i = name_end(i);
    const std::string_view name = t.substr(n0, i - n0);
    while (i < t.size() && space(t[i])) ++i;
    if (i >= t.size() || t[i] != '=') return false;
    ++i;
    while (i < t.size() && space(t[i])) ++i;
    if (i >= t.size() || (t[i] != '"' && t[i] != '\'')) return false;
    const char q = t[i];
    const std::size_t v0 = ++i;
    i = t.find(q, i);
    if (i == std::string_view::npos) return false;
    st.attrs.push_back({name, v0, i});
    ++i;
  }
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

  // The bytes outside the edited element stay as they were (XML
  // declaration, line ends, final newline): the change is spliced into the
  // source text at the offsets pugixml reports. Should a tag not scan (it
  // always does for text pugixml parsed), the DOM is written instead.
  std::string text_out(text);
  bool spliced = false;
  if (!found.empty()) {
    // Replace the data; keep the element, its geometry and attribute order.
    pugi::xml_node img = found[0];
    const std::ptrdiff_t img_at = img.offset_debug();  // before any edit
    std::set<std::string> href_names;
    for (pugi::xml_attribute a : img.attributes()) {
      const std::string_view local = detail::local_name(a.name());
      const bool xlink = std::string_view(a.name()).find(':') != std::string_view::npos &&
                         detail::namespace_of(img, a.name(), true) == kXlinkNs;
      if (local == "href" && (xlink || std::string_view(a.name()) == "href")) {
        a.set_value(url.c_str());
        href_names.insert(a.name());
      }
    }
    if (href_names.empty()) img.append_attribute("href") = url.c_str();
    StartTag tag;
    if (scan_start_tag(text, img_at, tag)) {
      spliced = true;
      if (href_names.empty()) {
        text_out.insert(tag.end, " href=\"" + url + "\"");
      } else {
        for (auto it = tag.attrs.rbegin(); it != tag.attrs.rend(); ++it)
          if (href_names.count(std::string(it->name)))
            text_out.replace(it->value_begin, it->value_end - it->value_begin, url);
      }
    }
  } else {
    // Insert as the first child of the root, over the viewBox (or the
    // root's user space when there is none); its numbers written exactly.
    const std::ptrdiff_t root_at = root.offset_debug();  // before any edit
    const std::size_t attrs_before = std::size_t(std::distance(root.attributes_begin(), root.attributes_end()));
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
    StartTag tag;
    if (scan_start_tag(text, root_at, tag)) {
      spliced = true;
      std::ostringstream element;
      img.print(element, "", pugi::format_raw, pugi::encoding_utf8);
      std::string decls;
      std::size_t k = 0;
      for (pugi::xml_attribute a : root.attributes())
        if (k++ >= attrs_before) decls += " " + std::string(a.name()) + "=\"" + a.value() + "\"";
      if (tag.self_closing) {
        // <svg .../> becomes <svg ...><image .../></svg>.
        text_out.replace(tag.end, 2, ">" + element.str() + "</" + std::string(root.name()) + ">");
      } else {
        text_out.insert(tag.end + 1, element.str());
      }
      text_out.insert(tag.end, decls);
    }
  }
  if (spliced) return text_out;
  std::ostringstream out;
  doc.save(out, "", pugi::format_raw | pugi::format_no_declaration, pugi::encoding_utf8);
  // The file's own <?xml ...?> declaration is a node (parse_declaration)
  // and is written back; format_no_declaration only stops pugixml adding one.
  return out.str();
}

}  // namespace dcurves
