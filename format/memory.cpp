// SPDX-License-Identifier: GPL-3.0-or-later
// Available memory: the smallest of MemAvailable, the address-space and data
// rlimits less what is in use, and the cgroup's limit less its usage.
#include <dcurves/format/memory.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/resource.h>
#include <unistd.h>
#if defined(__EMSCRIPTEN__)
#include <emscripten/heap.h>
#endif

namespace dcurves {

namespace {

std::uint64_t less(std::uint64_t limit, std::uint64_t used) { return limit > used ? limit - used : 0; }

// First unsigned number in a file ("max" or a missing file: none).
bool read_number(const std::string& path, std::uint64_t& v) {
  std::ifstream f(path);
  std::string s;
  if (!(f >> s) || s == "max") return false;
  try {
    v = std::stoull(s);
  } catch (...) {
    return false;
  }
  return true;
}

// Field `k` (0-based) of /proc/self/statm, bytes.
std::uint64_t statm_bytes(int k) {
  std::ifstream f("/proc/self/statm");
  std::uint64_t v = 0;
  for (int i = 0; i <= k; ++i)
    if (!(f >> v)) return 0;
  return v * std::uint64_t(::sysconf(_SC_PAGESIZE));
}

std::uint64_t cgroup_available() {
  std::ifstream f("/proc/self/cgroup");
  std::string line;
  std::uint64_t best = UINT64_MAX;
  while (std::getline(f, line)) {
    // "0::/path" (v2) or "N:memory:/path" (v1).
    const auto a = line.find(':'), b = line.find(':', a + 1);
    if (a == std::string::npos || b == std::string::npos) continue;
    const std::string ctl = line.substr(a + 1, b - a - 1), rel = line.substr(b + 1);
    std::uint64_t lim = 0, cur = 0;
    if (ctl.empty()) {
      for (std::string dir = "/sys/fs/cgroup" + (rel == "/" ? std::string() : rel);;) {
        if (read_number(dir + "/memory.max", lim)) {
          read_number(dir + "/memory.current", cur);
          best = std::min(best, less(lim, cur));
        }
        if (dir == "/sys/fs/cgroup") break;
        dir = dir.substr(0, dir.rfind('/'));
      }
    } else if (ctl.find("memory") != std::string::npos) {
      const std::string dir = "/sys/fs/cgroup/memory" + (rel == "/" ? std::string() : rel);
      if (read_number(dir + "/memory.limit_in_bytes", lim) && lim < (std::uint64_t(1) << 60)) {
        read_number(dir + "/memory.usage_in_bytes", cur);
        best = std::min(best, less(lim, cur));
      }
    }
  }
  return best;
}

struct LastJob {
  long long w = 0, h = 0;
  std::uint64_t bytes = 0;
  std::string what;
};
thread_local LastJob last_job;

std::string gigabytes(std::uint64_t b) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", double(b) / 1e9);
  return buf;
}

}  // namespace

std::uint64_t MemoryAvailable::bytes() const { return std::min({meminfo, address_space, data, cgroup}); }

MemoryAvailable available_memory() {
  MemoryAvailable m;
#if defined(__EMSCRIPTEN__)
  // WebAssembly: no /proc, no rlimits; the memory's maximum
  // (-sMAXIMUM_MEMORY) minus the heap's break stands for the address space.
  m.address_space = less(emscripten_get_heap_max(), std::uint64_t(reinterpret_cast<std::uintptr_t>(::sbrk(0))));
  return m;
#endif
  {
    std::ifstream f("/proc/meminfo");
    std::string key;
    std::uint64_t kb;
    std::string unit;
    while (f >> key >> kb) {
      std::getline(f, unit);
      if (key == "MemAvailable:") {
        m.meminfo = kb * 1024;
        break;
      }
    }
  }
  struct rlimit rl {};
  if (::getrlimit(RLIMIT_AS, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY)
    m.address_space = less(rl.rlim_cur, statm_bytes(0));
  if (::getrlimit(RLIMIT_DATA, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY)
    m.data = less(rl.rlim_cur, statm_bytes(5));
  m.cgroup = cgroup_available();
  return m;
}

std::uint64_t estimate_bytes(double bytes_per_pixel, long long width, long long height) {
  const double b = bytes_per_pixel * double(std::max(0LL, width)) * double(std::max(0LL, height));
  return b >= 1.8e19 ? UINT64_MAX : std::uint64_t(std::ceil(b));
}

Status check_memory(std::uint64_t bytes, long long width, long long height, const std::string& what,
                    std::uint64_t available) {
  last_job = LastJob{width, height, bytes, what};
  if (double(bytes) <= 0.95 * double(available)) return Ok{};
  return make_error(ErrorCode::Memory, "not enough memory for " + std::to_string(width) + "x" +
                                           std::to_string(height) + " " + what + " (needs ~" +
                                           gigabytes(bytes) + " GB, " + gigabytes(available) +
                                           " GB available)");
}

Status check_memory(std::uint64_t bytes, long long width, long long height, const std::string& what) {
  return check_memory(bytes, width, height, what, available_memory().bytes());
}

std::string out_of_memory_message() {
  const LastJob& j = last_job;
  if (j.w <= 0) return "not enough memory";
  return "not enough memory for " + std::to_string(j.w) + "x" + std::to_string(j.h) + " " + j.what +
         " (needs ~" + gigabytes(j.bytes) + " GB)";
}

}  // namespace dcurves
