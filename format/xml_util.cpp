// SPDX-License-Identifier: GPL-3.0-or-later
#include "xml_util.h"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstdio>
#include <cstring>

namespace dcurves::detail {

SourceMap::SourceMap(std::string_view text, std::string file) : file_(std::move(file)) {
  line_starts_.push_back(0);
  line_starts_.reserve(text.size() / 32 + 1);
  for (const char* p = text.data(), *end = p + text.size();
       !text.empty() && (p = static_cast<const char*>(std::memchr(p, '\n', std::size_t(end - p)))) != nullptr;)
    line_starts_.push_back(std::size_t(++p - text.data()));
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

namespace {

// XML 1.0 Char: #x9 | #xA | #xD | [#x20-#xD7FF] | [#xE000-#xFFFD] | [#x10000-#x10FFFF].
bool is_xml_char(std::uint32_t c) {
  return c == 0x9 || c == 0xA || c == 0xD || (c >= 0x20 && c <= 0xD7FF) || (c >= 0xE000 && c <= 0xFFFD) ||
         (c >= 0x10000 && c <= 0x10FFFF);
}

// Decodes one UTF-8 sequence at s[i] (shortest form only, no surrogates);
// returns its length, 0 when invalid.
std::size_t utf8_decode(std::string_view s, std::size_t i, std::uint32_t& cp) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[i + k]); };
  const unsigned char c = b(0);
  std::size_t len;
  std::uint32_t min;
  if (c < 0x80) return cp = c, 1;
  if ((c & 0xE0) == 0xC0) len = 2, cp = c & 0x1F, min = 0x80;
  else if ((c & 0xF0) == 0xE0) len = 3, cp = c & 0x0F, min = 0x800;
  else if ((c & 0xF8) == 0xF0) len = 4, cp = c & 0x07, min = 0x10000;
  else return 0;
  if (i + len > s.size()) return 0;
  for (std::size_t k = 1; k < len; ++k) {
    if ((b(k) & 0xC0) != 0x80) return 0;
    cp = (cp << 6) | (b(k) & 0x3F);
  }
  if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return 0;
  return len;
}

bool starts_with(std::string_view s, std::size_t i, std::string_view p) { return s.substr(i, p.size()) == p; }

}  // namespace

Result<void> check_xml_text(std::string_view text, const SourceMap& map) {
  // Every byte sequence is UTF-8 and every character an XML Char (spec §1.1).
  std::size_t i = starts_with(text, 0, "\xEF\xBB\xBF") ? 3 : 0;
  const std::size_t start = i;
  for (std::uint32_t cp = 0; i < text.size();) {
    // Fast path: 8 bytes of printable ASCII (0x20..0x7F) at a time.
    if (i + 8 <= text.size()) {
      std::uint64_t w;
      std::memcpy(&w, text.data() + i, 8);
      constexpr std::uint64_t k01 = 0x0101010101010101u, k80 = 0x8080808080808080u;
      if (((w | ((w - 0x20 * k01) & ~w)) & k80) == 0) {  // no byte >= 0x80, none < 0x20
        i += 8;
        continue;
      }
    }
    const std::size_t len = utf8_decode(text, i, cp);
    if (len == 0) return map.error_at(std::ptrdiff_t(i), ErrorCode::Parse, "invalid UTF-8 byte sequence");
    if (!is_xml_char(cp)) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "character U+%04X is not allowed in XML", unsigned(cp));
      return map.error_at(std::ptrdiff_t(i), ErrorCode::Parse, buf);
    }
    i += len;
  }
  // References outside comments, CDATA sections, processing instructions
  // and the DOCTYPE: the five predefined entities and character references
  // to XML Chars only (spec §1.3).
  for (i = start; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '<') {
      if (i + 1 < text.size() && text[i + 1] != '!' && text[i + 1] != '?') continue;  // a tag
      std::size_t end = std::string_view::npos;
      if (starts_with(text, i, "<!--")) end = text.find("-->", i + 4);
      else if (starts_with(text, i, "<![CDATA[")) end = text.find("]]>", i + 9);
      else if (starts_with(text, i, "<?")) end = text.find("?>", i + 2);
      else if (starts_with(text, i, "<!DOCTYPE")) {
        const std::size_t gt = text.find('>', i), lb = text.find('[', i);
        end = lb < gt ? text.find("]", lb) : gt;
        if (end != std::string_view::npos) end = text.find('>', end);
      } else {
        continue;
      }
      if (end == std::string_view::npos) break;  // unterminated: pugixml reports it
      i = end;
      continue;
    }
    if (c != '&') continue;
    const std::size_t semi = text.find(';', i);
    const std::string_view ref =
        semi == std::string_view::npos || semi - i > 40 ? std::string_view() : text.substr(i + 1, semi - i - 1);
    if (ref.empty())
      return map.error_at(std::ptrdiff_t(i), ErrorCode::Parse, "'&' does not start a reference (write &amp;)");
    if (ref[0] == '#') {
      const bool hex = ref.size() > 1 && ref[1] == 'x';
      const std::string_view digits = ref.substr(hex ? 2 : 1);
      std::uint32_t v = 0;
      bool ok = !digits.empty();
      for (char d : digits) {
        const int k = std::isdigit(static_cast<unsigned char>(d)) ? d - '0'
                      : hex && std::isxdigit(static_cast<unsigned char>(d))
                          ? std::tolower(static_cast<unsigned char>(d)) - 'a' + 10
                          : -1;
        if (k < 0 || v > 0x10FFFF) {
          ok = false;
          break;
        }
        v = v * (hex ? 16 : 10) + std::uint32_t(k);
      }
      if (!ok || !is_xml_char(v))
        return map.error_at(std::ptrdiff_t(i), ErrorCode::Parse,
                            "character reference &" + std::string(ref) + "; is not an XML character");
    } else if (ref != "lt" && ref != "gt" && ref != "amp" && ref != "apos" && ref != "quot") {
      return map.error_at(std::ptrdiff_t(i), ErrorCode::Parse,
                          "undefined entity &" + std::string(ref) + "; (only the five XML entities are defined)");
    }
    i = semi;
  }
  return Ok{};
}

Result<void> parse_xml(std::string_view text, const SourceMap& map, pugi::xml_document& doc) {
  if (auto st = check_xml_text(text, map); !st) return st;
  // parse_default minus DOCTYPE content; entities beyond the five are errors.
  unsigned flags = pugi::parse_default & ~pugi::parse_doctype;
  pugi::xml_parse_result r = doc.load_buffer(text.data(), text.size(), flags, pugi::encoding_utf8);
  if (!r) return map.error_at(r.offset, ErrorCode::Parse, std::string("XML: ") + r.description());
  return Ok{};
}

Result<void> parse_xml_inplace(std::string& text, const SourceMap& map, pugi::xml_document& doc) {
  if (auto st = check_xml_text(text, map); !st) return st;
  unsigned flags = pugi::parse_default & ~pugi::parse_doctype;
  // With the string's own terminating NUL (writing NUL there is allowed),
  // as pugixml's copying load_buffer has: a buffer without one makes
  // pugixml parse its last character specially, and errors at the end of
  // the text would then be reported one column off.
  pugi::xml_parse_result r = doc.load_buffer_inplace(text.data(), text.size() + 1, flags, pugi::encoding_utf8);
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
