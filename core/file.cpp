// SPDX-License-Identifier: GPL-3.0-or-later
// Bounded reads, atomic writes and the temporary-file register
// (include/dcurves/core/file.h).
#include <dcurves/core/file.h>

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <mutex>
#include <random>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <unistd.h>

namespace dcurves {

namespace fs = std::filesystem;

Result<std::string> read_file(const std::string& path, std::size_t max_bytes) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return make_error(ErrorCode::Io, std::string("cannot open: ") + std::strerror(errno), path);
  struct stat st {};
  if (::fstat(::fileno(f), &st) == 0 && S_ISDIR(st.st_mode)) {
    std::fclose(f);
    return make_error(ErrorCode::Io, "is a directory, not a file", path);
  }
  // Read straight into the string, sized from fstat (a regular file's size
  // is a hint: it may change while read; pipes report 0), growing by
  // doubling past it. One byte beyond max_bytes is asked for, to detect a
  // file over the limit without reading all of it.
  std::string data;
  std::size_t used = 0;
  const std::size_t cap = max_bytes < SIZE_MAX / 2 ? max_bytes + 1 : SIZE_MAX / 2;
  const std::size_t hint = S_ISREG(st.st_mode) && st.st_size > 0 ? std::size_t(st.st_size) : 0;
  data.resize(std::min(cap, hint + 1));
  for (;;) {
    if (used == data.size()) {
      if (used >= cap) break;
      data.resize(std::min(cap, std::max<std::size_t>(2 * used, 1 << 16)));
    }
    const std::size_t n = std::fread(&data[used], 1, data.size() - used, f);
    used += n;
    if (n == 0) break;
  }
  if (used > max_bytes) {
    std::fclose(f);
    return make_error(ErrorCode::Limit,
                      "file is larger than the limit of " + std::to_string(max_bytes) + " bytes", path);
  }
  data.resize(used);
  const int e = std::ferror(f) ? errno : 0;
  const bool failed = std::ferror(f);
  std::fclose(f);
  if (failed)
    return make_error(ErrorCode::Io, std::string("read error: ") + std::strerror(e ? e : EIO), path);
  return data;
}

// ---- Temporary paths removed on SIGINT/SIGTERM/SIGHUP -------------------------

namespace {

// The head of a getdents64 record (struct linux_dirent64 of getdents(2)).
struct linux_dirent64_view {
  std::uint64_t d_ino;
  std::int64_t d_off;
  unsigned short d_reclen;
  unsigned char d_type;
  char d_name[1];
};

constexpr int kTempSlots = 64;
constexpr std::size_t kTempPathMax = 4096;
// A slot is free (0), being filled (1), a live file (2) or a live folder
// (3); the handler unlinks live files, and empties and removes live folders.
std::atomic<int> g_temp_state[kTempSlots];
char g_temp_path[kTempSlots][kTempPathMax];

// The files of a folder (not its subfolders) unlinked, then the folder:
// open, getdents64, unlinkat, close and rmdir only (async-signal-safe).
void remove_folder_in_handler(const char* path) {
#if defined(__linux__)
  const int fd = ::open(path, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) {
    alignas(8) char buf[4096];
    for (;;) {
      const long n = ::syscall(SYS_getdents64, fd, buf, sizeof buf);
      if (n <= 0) break;
      for (long off = 0; off < n;) {
        const auto* d = reinterpret_cast<const struct linux_dirent64_view*>(buf + off);
        const char* name = buf + off + offsetof(linux_dirent64_view, d_name);
        if (!(name[0] == '.' && (name[1] == 0 || (name[1] == '.' && name[2] == 0)))) ::unlinkat(fd, name, 0);
        off += d->d_reclen;
      }
    }
    ::close(fd);
  }
#endif  // elsewhere (WebAssembly: no signals) an empty folder only
  ::rmdir(path);
}

extern "C" void temp_cleanup_handler(int sig) {
  for (int i = 0; i < kTempSlots; ++i) {
    const int state = g_temp_state[i].load(std::memory_order_acquire);
    if (state == 2) ::unlink(g_temp_path[i]);
    if (state == 3) remove_folder_in_handler(g_temp_path[i]);
  }
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

int register_slot(const std::string& path, int live) {
  if (path.size() >= kTempPathMax) return -1;
  for (int i = 0; i < kTempSlots; ++i) {
    int expected = 0;
    if (g_temp_state[i].compare_exchange_strong(expected, 1, std::memory_order_acq_rel)) {
      std::memcpy(g_temp_path[i], path.c_str(), path.size() + 1);
      g_temp_state[i].store(live, std::memory_order_release);
      return i;
    }
  }
  return -1;
}

}  // namespace

int register_temp_path(const std::string& path) { return register_slot(path, 2); }

int register_temp_folder(const std::string& path) { return register_slot(path, 3); }

void unregister_temp_path(int slot) {
  if (slot >= 0 && slot < kTempSlots) g_temp_state[slot].store(0, std::memory_order_release);
}

void install_temp_cleanup_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
      struct sigaction old {};
      if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;  // nohup
      struct sigaction sa {};
      sa.sa_handler = temp_cleanup_handler;
      sigemptyset(&sa.sa_mask);
      sa.sa_flags = 0;
      ::sigaction(sig, &sa, nullptr);
    }
  });
}

// ---- Output paths and atomic replacement --------------------------------------

std::string resolve_output_path(const std::string& path) {
  fs::path p(path);
  std::error_code ec;
  for (int depth = 0; depth < 40; ++depth) {
    if (!fs::is_symlink(fs::symlink_status(p, ec))) break;
    fs::path link = fs::read_symlink(p, ec);
    if (ec) break;
    p = link.is_absolute() ? link : p.parent_path() / link;
  }
  return p.string();
}

bool same_file(const std::string& a, const std::string& b) {
  struct stat sa {}, sb {};
  if (::stat(a.c_str(), &sa) != 0 || ::stat(b.c_str(), &sb) != 0) return false;
  return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

namespace {

fs::path folder_of(const fs::path& p) { return p.has_parent_path() ? p.parent_path() : fs::path("."); }

}  // namespace

Status check_output_path(const std::string& path, const FileWriteOptions& o) {
  if (path.empty()) return make_error(ErrorCode::Argument, "empty output file name");
  const fs::path target(resolve_output_path(path));
  const fs::path dir = folder_of(target);
  struct stat ds {};
  if (::stat(dir.c_str(), &ds) != 0 || !S_ISDIR(ds.st_mode))
    return make_error(ErrorCode::Io, "output folder does not exist: " + dir.string(), path);
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    return make_error(ErrorCode::Io,
                      "output folder is not writable: " + dir.string() + " (" + std::strerror(errno) + ")",
                      path);
  struct stat ts {};
  if (::stat(target.c_str(), &ts) == 0) {
    if (S_ISDIR(ts.st_mode)) return make_error(ErrorCode::Io, "output is a directory", path);
    if (!o.force && ((ts.st_mode & 0222) == 0 || ::access(target.c_str(), W_OK) != 0))
      return make_error(ErrorCode::Io, "output file is read-only (give --force to replace it)", path);
  }
  return Ok{};
}

Result<AtomicFile> AtomicFile::create(const std::string& path, const FileWriteOptions& o,
                                      const std::string& suffix) {
  if (Status s = check_output_path(path, o); !s) return s.error();
  AtomicFile f;
  f.path_ = path;
  f.target_ = resolve_output_path(path);
  struct stat ts {};
  if (::stat(f.target_.c_str(), &ts) == 0) {
    f.had_target_ = true;
    f.mode_ = ts.st_mode & 07777;
    f.uid_ = ts.st_uid;
    f.gid_ = ts.st_gid;
  }
  const fs::path target(f.target_);
  static std::atomic<unsigned> serial{0};
  std::random_device rd;
  for (int attempt = 0; attempt < 16 && f.fd_ < 0; ++attempt) {
    f.temp_ = (folder_of(target) / ("." + target.filename().string() + ".tmp-" + std::to_string(::getpid()) +
                                    "-" + std::to_string(rd() & 0xffffff) + "-" +
                                    std::to_string(serial++) + suffix))
                  .string();
    f.slot_ = register_temp_path(f.temp_);
    f.fd_ = ::open(f.temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (f.fd_ < 0) {
      const int e = errno;
      unregister_temp_path(f.slot_);
      f.slot_ = -1;
      if (e != EEXIST)
        return make_error(ErrorCode::Io, std::string("cannot create a temporary file: ") + std::strerror(e),
                          path);
    }
  }
  if (f.fd_ < 0) return make_error(ErrorCode::Io, "cannot create a temporary file", path);
  return f;
}

AtomicFile::AtomicFile(AtomicFile&& o) noexcept
    : path_(std::move(o.path_)), target_(std::move(o.target_)), temp_(std::move(o.temp_)), fd_(o.fd_),
      slot_(o.slot_), had_target_(o.had_target_), mode_(o.mode_), uid_(o.uid_), gid_(o.gid_) {
  o.fd_ = -1;
  o.slot_ = -1;
  o.temp_.clear();
}

AtomicFile::~AtomicFile() { discard(); }

void AtomicFile::discard() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (!temp_.empty()) ::unlink(temp_.c_str());
  temp_.clear();
  unregister_temp_path(slot_);
  slot_ = -1;
}

Status AtomicFile::close_fd() {
  if (fd_ < 0) return Ok{};
  const int r = ::close(fd_);
  fd_ = -1;
  if (r != 0) {
    const int e = errno;
    discard();
    return make_error(ErrorCode::Io, std::string("write failed: ") + std::strerror(e), path_);
  }
  return Ok{};
}

Status AtomicFile::write(std::string_view bytes) {
  if (fd_ < 0) return make_error(ErrorCode::Internal, "write to a closed temporary file", path_);
  const char* p = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {
    ssize_t w = ::write(fd_, p, left);
    if (w < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      discard();
      return make_error(ErrorCode::Io, std::string("write failed: ") + std::strerror(e), path_);
    }
    p += w;
    left -= static_cast<std::size_t>(w);
  }
  return Ok{};
}

Status AtomicFile::commit() {
  if (temp_.empty()) return make_error(ErrorCode::Internal, "commit of a discarded temporary file", path_);
  auto fail = [&](const char* what) -> Status {
    const int e = errno;
    discard();
    return make_error(ErrorCode::Io, std::string(what) + std::strerror(e), path_);
  };
  if (fd_ < 0) {
    fd_ = ::open(temp_.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0) return fail("cannot reopen the temporary file: ");
  }
  if (had_target_) {
    // Owner and group first (chown may clear set-id bits), then the mode.
    if (::fchown(fd_, uid_, gid_) != 0) (void)!::fchown(fd_, uid_t(-1), gid_);
    if (::fchmod(fd_, mode_t(mode_)) != 0) return fail("cannot set the file mode: ");
  }
  if (::fsync(fd_) != 0) return fail("write failed: ");
  const int r = ::close(fd_);
  fd_ = -1;
  if (r != 0) return fail("write failed: ");
  if (std::rename(temp_.c_str(), target_.c_str()) != 0) return fail("cannot rename into place: ");
  temp_.clear();
  unregister_temp_path(slot_);
  slot_ = -1;
  // The rename is durable once the folder is synced.
  const int dfd = ::open(folder_of(fs::path(target_)).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    (void)::fsync(dfd);
    ::close(dfd);
  }
  return Ok{};
}

Status write_file_atomic(const std::string& path, std::string_view bytes, const FileWriteOptions& o) {
  auto f = AtomicFile::create(path, o);
  if (!f) return f.error();
  if (Status s = f->write(bytes); !s) return s;
  return f->commit();
}

}  // namespace dcurves
