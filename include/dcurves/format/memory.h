// SPDX-License-Identifier: GPL-3.0-or-later
// Memory the process may still use, and the check every large job makes
// before it allocates: the bytes it needs (its measured bytes per pixel
// times the pixel count, docs/PERFORMANCE.md "Memory") against the memory
// available, with an ErrorCode::Memory error
// "not enough memory for W×H <job> (needs ~N GB, M GB available)".
#pragma once

#include <dcurves/export.h>
#include <dcurves/core/result.h>

#include <cstdint>
#include <string>

namespace dcurves {

// The parts of the estimate; each is UINT64_MAX when there is no such limit.
struct DCURVES_API MemoryAvailable {
  std::uint64_t meminfo = UINT64_MAX;       // /proc/meminfo MemAvailable
  std::uint64_t address_space = UINT64_MAX; // RLIMIT_AS minus the current VmSize (WebAssembly:
                                            // the maximum memory minus the heap break)
  std::uint64_t data = UINT64_MAX;          // RLIMIT_DATA minus the current data size
  std::uint64_t cgroup = UINT64_MAX;        // cgroup memory.max minus memory.current (v2; v1 too)
  // The smallest of the four.
  std::uint64_t bytes() const;
};
DCURVES_API MemoryAvailable available_memory();

// Peak bytes of the big jobs for a W×H image, from the measured constants
// below (peak resident set minus that of a 64×64 run, divided by the pixel
// count, rounded up; docs/PERFORMANCE.md gives the command that measured them).
inline constexpr double kRenderBytesPerPixel = 92;       // multigrid render, no blur (measured 89)
inline constexpr double kRenderBlurBytesPerPixel = 120;  // multigrid render with blur (measured 117)
inline constexpr double kDirectBytesPerPixel = 800;      // direct solver, at its 2^20 px limit (713)
inline constexpr double kVectorizeBytesPerPixel = 400;   // vectorize, sample-colors (378)
inline constexpr double kAbstractBytesPerPixel = 190;    // abstract, all modes (175)
DCURVES_API std::uint64_t estimate_bytes(double bytes_per_pixel, long long width, long long height);

// Ok when `bytes` fit in available_memory() (with a 5% margin);
// otherwise ErrorCode::Memory "not enough memory for WxH <what> (needs ~N
// GB, M GB available)".
DCURVES_API Status check_memory(std::uint64_t bytes, long long width, long long height,
                                const std::string& what);
// The same against a given amount (for tests).
DCURVES_API Status check_memory(std::uint64_t bytes, long long width, long long height,
                                const std::string& what, std::uint64_t available);

// "not enough memory for WxH <what> (needs ~N GB)" when an allocation failed
// anyway (the estimate is a model): the message the command line and the C
// API give for std::bad_alloc. Uses the size of the last check_memory() call
// on this thread, "not enough memory" alone when there was none.
DCURVES_API std::string out_of_memory_message();

}  // namespace dcurves
