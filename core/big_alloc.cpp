// SPDX-License-Identifier: GPL-3.0-or-later
// Big buffers with transparent huge pages (include/dcurves/core/big_alloc.h).
#include <dcurves/core/big_alloc.h>

#include <cstdint>
#include <new>

#ifdef __linux__
#include <sys/mman.h>
#endif

namespace dcurves {

namespace {
constexpr std::size_t kHugePage = std::size_t(2) << 20;
#ifdef __linux__
#ifdef MADV_POPULATE_WRITE
constexpr int kPopulateWrite = MADV_POPULATE_WRITE;
#else
constexpr int kPopulateWrite = 23;  // Linux's value; EINVAL on older kernels
#endif
// Mapped length of a big block: whole 4 KiB pages, or whole 2 MiB pages
// when that wastes at most 1/16 of the block.
std::size_t map_length(std::size_t bytes) {
  const std::size_t small = (bytes + 4095) & ~std::size_t(4095);
  const std::size_t huge = (bytes + kHugePage - 1) & ~(kHugePage - 1);
  return huge - bytes <= bytes / 16 ? huge : small;
}
#endif
}  // namespace

void* big_alloc(std::size_t bytes) {
  if (bytes < kHugePage) return ::operator new(bytes);
#ifdef __linux__
  // Map 2 MiB more than needed, then unmap the ends so the block starts on
  // a 2 MiB boundary and the mapping covers it exactly.
  const std::size_t len = map_length(bytes);
  void* m = mmap(nullptr, len + kHugePage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (m == MAP_FAILED) throw std::bad_alloc();
  const std::uintptr_t b = reinterpret_cast<std::uintptr_t>(m);
  const std::uintptr_t a = (b + kHugePage - 1) & ~std::uintptr_t(kHugePage - 1);
  if (a > b) munmap(m, a - b);
  if (b + kHugePage > a) munmap(reinterpret_cast<void*>(a + len), b + kHugePage - a);
  madvise(reinterpret_cast<void*>(a), len, MADV_HUGEPAGE);  // a hint: may fail
  // Every block is written in full soon after: fault it in now, in one call
  // (Linux >= 5.14; a hint elsewhere), instead of one trap per 4 KiB page
  // of its tail beyond the last whole 2 MiB page.
  madvise(reinterpret_cast<void*>(a), len, kPopulateWrite);
  return reinterpret_cast<void*>(a);
#else
  return ::operator new(bytes, std::align_val_t(kHugePage));
#endif
}

void advise_huge(const void* p, std::size_t bytes) noexcept {
#ifdef __linux__
  const std::uintptr_t b = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t a = (b + kHugePage - 1) & ~std::uintptr_t(kHugePage - 1);
  const std::uintptr_t e = (b + bytes) & ~std::uintptr_t(kHugePage - 1);
  if (e > a) madvise(reinterpret_cast<void*>(a), e - a, MADV_HUGEPAGE);
#else
  (void)p;
  (void)bytes;
#endif
}

void big_free(void* p, std::size_t bytes) noexcept {
  if (!p) return;
  if (bytes < kHugePage) {
    ::operator delete(p);
    return;
  }
#ifdef __linux__
  munmap(p, map_length(bytes));
#else
  ::operator delete(p, std::align_val_t(kHugePage));
#endif
}

}  // namespace dcurves
