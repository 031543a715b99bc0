// SPDX-License-Identifier: GPL-3.0-or-later
// pugixml helpers shared by the SVG and 2008 readers (private header):
// parsing text into a pugi::xml_document with errors as values, and mapping a
// node's byte offset back to a 1-based line and column for error messages.
#pragma once

#include <dcurves/core/result.h>

#include <pugixml.hpp>

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace dcurves::detail {

class SourceMap {
 public:
  SourceMap(std::string_view text, std::string file);
  // 1-based (line, column) of a byte offset; (0, 0) when unknown (< 0).
  std::pair<int, int> locate(std::ptrdiff_t offset) const;
  const std::string& file() const { return file_; }
  // An Error located at node n (its start tag).
  Error error_at(const pugi::xml_node& n, ErrorCode code, std::string message) const;
  // An Error located at a byte offset.
  Error error_at(std::ptrdiff_t offset, ErrorCode code, std::string message) const;

 private:
  std::vector<std::size_t> line_starts_;
  std::string file_;
};

// Parses XML (no DTD processing, no entity expansion beyond the XML five).
// Errors name the file, line and column of the failure.
// UTF-8 and XML-character checks pugixml does not make (spec §1): invalid
// UTF-8, characters outside XML's Char set (also as &#...; references) and
// entity references other than the five predefined ones are Parse errors
// at their line and column.
Result<void> check_xml_text(std::string_view text, const SourceMap& map);
Result<void> parse_xml(std::string_view text, const SourceMap& map, pugi::xml_document& doc);
// The same on a string the caller hands over: pugixml parses it in place
// (no copy; the text is overwritten and must outlive doc). `map` must have
// been built from the text before.
Result<void> parse_xml_inplace(std::string& text, const SourceMap& map, pugi::xml_document& doc);

// Local name of an element or attribute ("dcv:left" -> "left").
std::string_view local_name(const char* qualified);
// The namespace URI bound to the prefix of `qualified` on node n or its
// ancestors ("" for no prefix means the default namespace for elements and no
// namespace for attributes: pass is_attribute accordingly).
std::string namespace_of(const pugi::xml_node& n, const char* qualified, bool is_attribute);

}  // namespace dcurves::detail
