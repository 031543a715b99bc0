// SPDX-License-Identifier: GPL-3.0-or-later
// The line reader shared by the camera path and scene file parsers
// (spec/scene.md): words with their 1-based columns, '#' comments, double-
// quoted words, strict finite numbers.
#pragma once

#include <dcurves/core/result.h>

#include <charconv>
#include <cmath>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace dcurves::scene::text {

struct Word {
  std::string text;
  int column = 0;  // 1-based byte column of its first character (of the quote)
};

// The words of one line (no '\n'). A word that starts with '#' starts a
// comment to the end of the line, except right after a word equal to
// `keep_hash_after` (the scene file's `color #RRGGBB`). A word in double
// quotes may hold spaces and '#' (no escapes). Parse on an unterminated
// quote; a '\r' before the end of the line is white space.
inline Result<std::vector<Word>> split_line(std::string_view line, int line_no, const std::string& name,
                                            std::string_view keep_hash_after = {}) {
  std::vector<Word> out;
  std::size_t i = 0;
  auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; };
  while (i < line.size()) {
    while (i < line.size() && space(line[i])) ++i;
    if (i >= line.size()) break;
    const int column = static_cast<int>(i) + 1;
    if (line[i] == '#' && (keep_hash_after.empty() || out.empty() || out.back().text != keep_hash_after)) break;
    if (line[i] == '"') {
      const std::size_t end = line.find('"', i + 1);
      if (end == std::string_view::npos)
        return make_error(ErrorCode::Parse, "unterminated quote", name, line_no, column);
      out.push_back({std::string(line.substr(i + 1, end - i - 1)), column});
      i = end + 1;
      continue;
    }
    std::size_t j = i;
    while (j < line.size() && !space(line[j])) ++j;
    out.push_back({std::string(line.substr(i, j - i)), column});
    i = j;
  }
  return out;
}

// A finite decimal number, the whole word (std::from_chars: no '+', no hex).
inline bool parse_number(const std::string& w, double* v) {
  const char* b = w.data();
  const char* e = b + w.size();
  if (b != e && *b == '+') ++b;  // "+1" is accepted too
  const auto r = std::from_chars(b, e, *v);
  return r.ec == std::errc() && r.ptr == e && b != e && std::isfinite(*v);
}

// Reads the number w[k] (then ++k) into *v, or calls fail(code, message,
// line, column) with Parse: "missing WHAT" at the line's end, or "expected
// WHAT, not 'word'" at the word. Returns what fail returns on an error.
template <class Fail>
bool next_number(const std::vector<Word>& w, std::size_t& k, double* v, const char* what, int line,
                 std::size_t line_size, Fail&& fail) {
  if (k >= w.size()) return fail(ErrorCode::Parse, std::string("missing ") + what, line, static_cast<int>(line_size) + 1);
  if (!parse_number(w[k].text, v))
    return fail(ErrorCode::Parse, std::string("expected ") + what + ", not '" + w[k].text + "'", line, w[k].column);
  ++k;
  return true;
}

// Calls f(line_number, line) for every line of `text` ('\n' separated).
template <class F>
void for_each_line(std::string_view text, F&& f) {
  std::size_t pos = 0;
  int line = 1;
  while (pos <= text.size()) {
    std::size_t eol = text.find('\n', pos);
    if (eol == std::string_view::npos) eol = text.size();
    if (!f(line, text.substr(pos, eol - pos))) return;
    if (eol == text.size()) return;
    pos = eol + 1;
    ++line;
  }
}

}  // namespace dcurves::scene::text
