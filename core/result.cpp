// SPDX-License-Identifier: GPL-3.0-or-later
#include <dcurves/core/result.h>

#include <dcurves/core/charconv.h>

#include <cmath>
#include <charconv>

namespace dcurves {

const char* error_code_name(ErrorCode c) {
  switch (c) {
    case ErrorCode::Ok: return "ok";
    case ErrorCode::Io: return "io";
    case ErrorCode::Parse: return "parse";
    case ErrorCode::Invalid: return "invalid";
    case ErrorCode::Limit: return "limit";
    case ErrorCode::Unsupported: return "unsupported";
    case ErrorCode::Argument: return "argument";
    case ErrorCode::Internal: return "internal";
    case ErrorCode::Memory: return "memory";
  }
  return "unknown";
}

std::string message_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  // Shortest text that reads back to v: "1e+300", "0.1", "268435456".
  char buf[64];
  const auto r = dcurves::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string message_location(const std::string& file, int line, int column) {
  if (file.empty()) return {};
  std::string s = file;
  if (line > 0) {
    s += ":" + std::to_string(line);
    if (column > 0) s += ":" + std::to_string(column);
  }
  return s + ": ";
}

std::string Error::to_string() const { return message_location(file, line, column) + "error: " + message; }

}  // namespace dcurves
