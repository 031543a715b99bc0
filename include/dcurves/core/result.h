// SPDX-License-Identifier: GPL-3.0-or-later
// Errors are values: Result<T> holds either a T or an Error that names a code,
// the file, the line and column (1-based, 0 = unknown) and a message.
// Exceptions are reserved for broken internal invariants.
#pragma once

#include <dcurves/export.h>

#include <cassert>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>

namespace dcurves {

enum class ErrorCode : int {
  Ok = 0,
  Io = 1,             // file cannot be opened, read, written or renamed
  Parse = 2,          // malformed XML, path data, number, colour ...
  Invalid = 3,        // well-formed but semantically wrong (bad stop order ...)
  Limit = 4,          // exceeds a configured limit (canvas, curves, stops ...)
  Unsupported = 5,    // valid syntax this version does not implement
  Argument = 6,       // a bad argument to a library function
  Internal = 7,       // an internal failure reported as a value
  Memory = 8,         // not enough memory for the work (estimated, or allocation failed)
};

DCURVES_API const char* error_code_name(ErrorCode c);

// A number for a message: the shortest text that reads back to it
// (std::to_chars: "1e+300", "0.5", "65536", "1.0000001"), "nan" and
// "inf"/"-inf" spelled out; never hundreds of digits.
DCURVES_API std::string message_number(double v);

// "file:line:column: " with the parts that are known ("" without a file):
// the start of every error and warning message.
DCURVES_API std::string message_location(const std::string& file, int line, int column);

struct DCURVES_API Error {
  ErrorCode code = ErrorCode::Internal;
  std::string file;   // empty when not from a file
  int line = 0;       // 1-based; 0 = unknown
  int column = 0;     // 1-based; 0 = unknown
  std::string message;

  // "file:line:column: error: message" (the parts that are known).
  std::string to_string() const;
};

inline Error make_error(ErrorCode code, std::string message, std::string file = {},
                        int line = 0, int column = 0) {
  return Error{code, std::move(file), line, column, std::move(message)};
}

template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::move(value)) {}           // NOLINT: implicit by design
  Result(Error error) : v_(std::move(error)) {}       // NOLINT: implicit by design

  bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }

  T& value() & { check(); return std::get<0>(v_); }
  const T& value() const& { check(); return std::get<0>(v_); }
  T&& value() && { check(); return std::get<0>(std::move(v_)); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

  const Error& error() const {
    if (ok()) throw std::logic_error("dcurves::Result::error() on a value");
    return std::get<1>(v_);
  }

 private:
  void check() const {
    if (!ok()) throw std::logic_error("dcurves::Result::value() on an error: " +
                                      std::get<1>(v_).to_string());
  }
  std::variant<T, Error> v_;
};

// Result<void>: success or an Error.
struct Ok {};
template <>
class [[nodiscard]] Result<void> {
 public:
  Result() = default;
  Result(Ok) {}                                        // NOLINT
  Result(Error error) : err_(std::move(error)), ok_(false) {}  // NOLINT
  bool ok() const { return ok_; }
  explicit operator bool() const { return ok_; }
  const Error& error() const {
    if (ok_) throw std::logic_error("dcurves::Result::error() on a value");
    return err_;
  }

 private:
  Error err_;
  bool ok_ = true;
};

using Status = Result<void>;

}  // namespace dcurves
