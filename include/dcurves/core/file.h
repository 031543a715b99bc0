// SPDX-License-Identifier: GPL-3.0-or-later
// File helpers shared by every reader and writer: bounded reads and atomic
// writes (temporary file in the destination folder, every write checked,
// fsync, rename), so a failed command never leaves a half-written output and
// never loses the previous file.
#pragma once

#include <dcurves/core/result.h>
#include <dcurves/export.h>

#include <cstddef>
#include <string>
#include <string_view>

namespace dcurves {

// The default bound of read_file (and of Limits::max_file_bytes): 256 MiB.
inline constexpr std::size_t kDefaultMaxFileBytes = std::size_t(256) << 20;

// The whole file, or Io (cannot open or read, a folder), Limit (larger than
// max_bytes).
DCURVES_API Result<std::string> read_file(const std::string& path,
                                          std::size_t max_bytes = kDefaultMaxFileBytes);

// A file written atomically. create() opens a temporary file beside `path`
// (".NAME.tmp-…" in the same folder); write() appends and checks every byte
// (a full disk is an Io error, never a short file); commit() flushes it to
// disk (fsync), closes it and renames it over `path`. Until commit succeeds
// the previous file at `path` is untouched; destroying an uncommitted
// AtomicFile removes the temporary file. After the first failed write every
// later call fails with the same error.
class DCURVES_API AtomicFile {
 public:
  static Result<AtomicFile> create(const std::string& path);
  AtomicFile(AtomicFile&& o) noexcept;
  AtomicFile& operator=(AtomicFile&& o) noexcept;
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();

  Status write(const void* data, std::size_t size);
  Status commit();
  // Removes the temporary file now (what the destructor does).
  void discard();
  const std::string& path() const { return path_; }
  const std::string& temp_path() const { return tmp_; }

 private:
  AtomicFile() = default;
  int fd_ = -1;
  std::string path_, tmp_;
  Error error_;
  bool failed_ = false;
};

// The whole of `bytes` written to `path` through an AtomicFile.
DCURVES_API Status write_file_atomic(const std::string& path, std::string_view bytes);

}  // namespace dcurves
