// SPDX-License-Identifier: GPL-3.0-or-later
// Bounded reads and atomic writes (include/dcurves/core/file.h).
#include <dcurves/core/file.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <random>
#include <sys/stat.h>
#include <unistd.h>

namespace dcurves {

namespace fs = std::filesystem;

namespace {

Error io_error(const std::string& path, const std::string& what, int err) {
  return make_error(ErrorCode::Io, what + ": " + std::strerror(err), path);
}

}  // namespace

Result<std::string> read_file(const std::string& path, std::size_t max_bytes) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return io_error(path, "cannot open", errno);
  struct stat st {};
  if (::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) {
    ::close(fd);
    return make_error(ErrorCode::Io, "is a directory, not a file", path);
  }
  std::string data;
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      ::close(fd);
      return io_error(path, "read error", e);
    }
    if (n == 0) break;
    if (data.size() + std::size_t(n) > max_bytes) {
      ::close(fd);
      return make_error(ErrorCode::Limit,
                        "file is larger than the limit of " + std::to_string(max_bytes) + " bytes",
                        path);
    }
    data.append(buf, std::size_t(n));
  }
  ::close(fd);
  return data;
}

Result<AtomicFile> AtomicFile::create(const std::string& path) {
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (target.filename().empty())
    return make_error(ErrorCode::Io, "the output path names no file", path);
  if (!fs::is_directory(dir, ec))
    return make_error(ErrorCode::Io, "output folder does not exist: " + dir.string(), path);
  if (fs::is_directory(target, ec))
    return make_error(ErrorCode::Io, "is a directory, not a file", path);
  static std::atomic<unsigned> serial{0};
  std::random_device rd;
  AtomicFile f;
  f.path_ = path;
  // The extension is kept last so tools that sniff by name see the same one.
  f.tmp_ = (dir / ("." + target.stem().string() + ".tmp-" + std::to_string(::getpid()) + "-" +
                   std::to_string(rd() & 0xffffff) + "-" + std::to_string(serial++) +
                   target.extension().string()))
               .string();
  f.fd_ = ::open(f.tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (f.fd_ < 0) return io_error(path, "cannot create a file in " + dir.string(), errno);
  return f;
}

AtomicFile::AtomicFile(AtomicFile&& o) noexcept
    : fd_(o.fd_), path_(std::move(o.path_)), tmp_(std::move(o.tmp_)), error_(std::move(o.error_)),
      failed_(o.failed_) {
  o.fd_ = -1;
  o.tmp_.clear();
}

AtomicFile& AtomicFile::operator=(AtomicFile&& o) noexcept {
  if (this != &o) {
    discard();
    fd_ = o.fd_;
    path_ = std::move(o.path_);
    tmp_ = std::move(o.tmp_);
    error_ = std::move(o.error_);
    failed_ = o.failed_;
    o.fd_ = -1;
    o.tmp_.clear();
  }
  return *this;
}

AtomicFile::~AtomicFile() { discard(); }

void AtomicFile::discard() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (!tmp_.empty()) ::unlink(tmp_.c_str());
  tmp_.clear();
}

Status AtomicFile::write(const void* data, std::size_t size) {
  if (failed_) return error_;
  if (fd_ < 0) return make_error(ErrorCode::Io, "write after commit", path_);
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t w = ::write(fd_, p, size);
    if (w < 0) {
      if (errno == EINTR) continue;
      failed_ = true;
      error_ = io_error(path_, "write failed", errno);
      return error_;
    }
    p += w;
    size -= std::size_t(w);
  }
  return Ok{};
}

Status AtomicFile::commit() {
  if (failed_) {
    discard();
    return error_;
  }
  if (fd_ < 0) return make_error(ErrorCode::Io, "commit of a closed file", path_);
  // fsync reports the write-back errors (ENOSPC, EIO) that write() may not.
  if (::fsync(fd_) != 0) {
    const int e = errno;
    discard();
    return io_error(path_, "write failed", e);
  }
  const int rc = ::close(fd_);
  fd_ = -1;
  if (rc != 0) {
    const int e = errno;
    discard();
    return io_error(path_, "write failed", e);
  }
  if (::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const int e = errno;
    discard();
    return io_error(path_, "cannot rename into place", e);
  }
  tmp_.clear();
  return Ok{};
}

Status write_file_atomic(const std::string& path, std::string_view bytes) {
  auto f = AtomicFile::create(path);
  if (!f) return f.error();
  if (Status s = f->write(bytes.data(), bytes.size()); !s) return s;
  return f->commit();
}

}  // namespace dcurves
