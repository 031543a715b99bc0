// SPDX-License-Identifier: GPL-3.0-or-later
// Large buffers on transparent huge pages: on this kind of machine a page
// fault costs microseconds, and a fresh 100 MB buffer would take 25000.
#pragma once

#include <dcurves/export.h>

#include <cstddef>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

namespace dcurves {

// Memory for large buffers (the renderer's grids, the intrinsic-image
// matrices). Blocks of 2 MiB or more are mapped 2 MiB-aligned with transparent huge pages requested
// (Linux, madvise(MADV_HUGEPAGE)): a fresh buffer then costs one page fault
// per 2 MiB instead of 512. Only whole 2 MiB pages inside the block are
// huge, so the resident size does not grow. Smaller blocks and other
// systems: operator new.
DCURVES_API void* big_alloc(std::size_t bytes);
DCURVES_API void big_free(void* p, std::size_t bytes) noexcept;
// The same request for the whole 2 MiB pages inside [p, p + bytes) of a
// buffer from elsewhere (before its first touch).
DCURVES_API void advise_huge(const void* p, std::size_t bytes) noexcept;

// Allocator over big_alloc(). Elements are default-initialized: resize(n)
// does not zero new floats (resize(n, v) and assign(n, v) do fill).
template <class T>
struct BigAlloc {
  using value_type = T;
  BigAlloc() = default;
  template <class U>
  BigAlloc(const BigAlloc<U>&) noexcept {}
  T* allocate(std::size_t n) { return static_cast<T*>(big_alloc(n * sizeof(T))); }
  void deallocate(T* p, std::size_t n) noexcept { big_free(p, n * sizeof(T)); }
  template <class U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... A>
  void construct(U* p, A&&... a) {
    ::new (static_cast<void*>(p)) U(std::forward<A>(a)...);
  }
  friend bool operator==(const BigAlloc&, const BigAlloc&) { return true; }
  friend bool operator!=(const BigAlloc&, const BigAlloc&) { return false; }
};

template <class T>
using BigVector = std::vector<T, BigAlloc<T>>;

}  // namespace dcurves
