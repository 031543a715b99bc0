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

// How an output file may be replaced.
struct FileWriteOptions {
  // Replace a file that has no write permission bit (mode & 0222 == 0) or
  // that access(W_OK) refuses; without it such a file is an Io error.
  bool force = false;
};

// Checks, before any work, that `path` can be written: its folder exists and
// is writable, it is not a folder, and (unless options.force) it is not a
// read-only file. Symbolic links are followed to their target.
DCURVES_API Status check_output_path(const std::string& path, const FileWriteOptions& options = {});

// The final path a write to `path` replaces: symbolic links (also dangling
// ones, and chains up to 40 long) followed to their target; `path` itself
// when it is not a link.
DCURVES_API std::string resolve_output_path(const std::string& path);

// True when a and b name the same existing file (same device and inode).
DCURVES_API bool same_file(const std::string& a, const std::string& b);

// Atomic replacement of a file: a hidden temporary file
// ".NAME.tmp-PID-N[SUFFIX]" in the folder of the resolved target, then, on
// commit(), the old file's mode (permission bits), owner and group given to
// the temporary file (where permitted: chown is tried for owner and group,
// then group alone), fsync, rename over the target, fsync of the folder.
// A new file gets 0666 & ~umask. A symbolic link stays a link: its target is
// replaced. The temporary file is registered for removal by the signal
// handlers of install_temp_cleanup_handlers(), and removed by the
// destructor unless committed.
class DCURVES_API AtomicFile {
 public:
  // `suffix` ends the temporary name (an extension, for writers that pick
  // the format by file name). Errors: those of check_output_path(), or Io
  // when the temporary file cannot be created.
  static Result<AtomicFile> create(const std::string& path, const FileWriteOptions& options = {},
                                   const std::string& suffix = {});
  AtomicFile(AtomicFile&&) noexcept;
  AtomicFile& operator=(AtomicFile&&) = delete;
  AtomicFile(const AtomicFile&) = delete;
  ~AtomicFile();

  // Open descriptor of the temporary file (-1 after close_fd()).
  int fd() const { return fd_; }
  // Closes the descriptor, for writers that open the temporary file by name.
  Status close_fd();
  const std::string& temp_path() const { return temp_; }
  const std::string& target_path() const { return target_; }
  // Writes all of `bytes` at the current offset (EINTR retried). A failed
  // write removes the temporary file; later calls fail.
  Status write(std::string_view bytes);
  Status write(const void* data, std::size_t size) {
    return write(std::string_view(static_cast<const char*>(data), size));
  }
  // Attributes, fsync, rename (see above). After a failure the temporary
  // file is gone and the target untouched.
  Status commit();
  // Removes the temporary file now (what the destructor does).
  void discard() noexcept;

 private:
  AtomicFile() = default;
  std::string path_, target_, temp_;
  int fd_ = -1;
  int slot_ = -1;
  bool had_target_ = false;
  unsigned mode_ = 0;
  unsigned uid_ = 0, gid_ = 0;
};

// All of `bytes` into `path` through an AtomicFile.
DCURVES_API Status write_file_atomic(const std::string& path, std::string_view bytes,
                                     const FileWriteOptions& options = {});

// Temporary paths to remove when the process is killed by SIGINT, SIGTERM
// or SIGHUP (at most 64 at a time). register_temp_path() returns a slot
// (-1 when full or the path is longer than 4095 bytes), release it with
// unregister_temp_path(). The handler unlinks every registered path with
// unlink(2) only, and empties and removes every registered folder with
// open, getdents64, unlinkat and rmdir (all async-signal-safe), restores
// the default action and
// re-raises the signal. install_temp_cleanup_handlers() installs it for the
// three signals (idempotent; the command-line tool calls it at start).
DCURVES_API int register_temp_path(const std::string& path);
// The same for a temporary folder of files (no subfolders): the handler
// unlinks its files, then removes it. Released by unregister_temp_path().
DCURVES_API int register_temp_folder(const std::string& path);
DCURVES_API void unregister_temp_path(int slot);
DCURVES_API void install_temp_cleanup_handlers();

}  // namespace dcurves
