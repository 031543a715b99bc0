// SPDX-License-Identifier: GPL-3.0-or-later
#include "xml_util.h"

#include <algorithm>
#include <cstring>

namespace dcurves::detail {

SourceMap::SourceMap(std::string_view text, std::string file) : file_(std::move(file)) {
  line_starts_.push_back(0);
  for (std::size_t i = 0; i < text.size(); ++i)
    if (text[i] == '\n') line_starts_.push_back(i + 1);
}

std::pair<int, int> SourceMap::locate(std::ptrdiff_t offset) const {
  if (offset < 0) return {0, 0};
  auto off = static_cast<std::size_t>(offset);
  auto it = std::upper_bound(line_starts_.begin(), line_starts_.end(), off);
  std::size_t line = static_cast<std::size_t>(it - line_starts_.begin());  // 1-based
  std::size_t col = off - line_starts_[line - 1] + 1;
  return {static_cast<int>(line), static_cast<int>(col)};
}

Error SourceMap::error_at(std::ptrdiff_t offset, ErrorCode code, std::string message) const {
  auto [l, c] = locate(offset);
  return make_error(code, std::move(message), file_, l, c);
}

Error SourceMap::error_at(const pugi::xml_node& n, ErrorCode code, std::string message) const {
  // offset_debug() points at the element name; step back to its '<'.
  std::ptrdiff_t off = n.offset_debug();
  if (off > 0) --off;
  return error_at(off, code, std::move(message));
}

Result<void> parse_xml(std::string_view text, const SourceMap& map, pugi::xml_document& doc) {
  // parse_default minus DOCTYPE content; entities beyond the five are errors.
  unsigned flags = pugi::parse_default & ~pugi::parse_doctype;
  pugi::xml_parse_result r = doc.load_buffer(text.data(), text.size(), flags, pugi::encoding_utf8);
  if (!r) return map.error_at(r.offset, ErrorCode::Parse, std::string("XML: ") + r.description());
  return Ok{};
}

std::string_view local_name(const char* qualified) {
  const char* colon = std::strchr(qualified, ':');
  return colon ? std::string_view(colon + 1) : std::string_view(qualified);
}

std::string namespace_of(const pugi::xml_node& n, const char* qualified, bool is_attribute) {
  const char* colon = std::strchr(qualified, ':');
  std::string attr;
  if (colon) {
    std::string prefix(qualified, static_cast<std::size_t>(colon - qualified));
    if (prefix == "xml") return "http://www.w3.org/XML/1998/namespace";
    if (prefix == "xmlns") return "http://www.w3.org/2000/xmlns/";
    attr = "xmlns:" + prefix;
  } else {
    if (is_attribute) return "";
    attr = "xmlns";
  }
  for (pugi::xml_node p = n; p; p = p.parent()) {
    if (p.type() != pugi::node_element) continue;
    if (pugi::xml_attribute a = p.attribute(attr.c_str())) return a.value();
  }
  return "";
}

}  // namespace dcurves::detail
