// SPDX-License-Identifier: GPL-3.0-or-later
#include <dcurves/core/isa.h>

#include <cstdlib>

namespace dcurves {

bool cpu_runs_avx2(bool fma) {
#if DCURVES_HAVE_AVX2
  static const int has = [] {
    const char* e = std::getenv("DCURVES_ISA");
    if (e && e[0] == '0' && e[1] == 0) return 0;
    __builtin_cpu_init();
    if (!__builtin_cpu_supports("avx2")) return 0;
    return __builtin_cpu_supports("fma") ? 2 : 1;
  }();
  return has == 2 || (has == 1 && !fma);
#else
  (void)fma;
  return false;
#endif
}

}  // namespace dcurves
