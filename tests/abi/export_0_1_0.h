// SPDX-License-Identifier: GPL-3.0-or-later
// Test data: include/dcurves/export.h of dcurves 0.1.0, for dcurves_0_1_0.h.
// The export macros: every public symbol of every dcurves library carries
// DCURVES_API; everything else is hidden (-fvisibility=hidden).
//
// DCURVES_TEST_API marks internal functions and classes declared in a module's
// private headers (next to its sources) that the unit tests call. It is
// exported from a shared library, so tests/ links the same libraries as every
// other user, and is empty in a static build. It is never used in
// include/dcurves/ (not part of the API) and no module calls another
// module's DCURVES_TEST_API symbols (a module never includes another module's
// private header).
#pragma once

#if defined(DCURVES_STATIC)
#  define DCURVES_API
#  define DCURVES_TEST_API
#elif defined(_WIN32)
#  if defined(DCURVES_BUILDING)
#    define DCURVES_API __declspec(dllexport)
#  else
#    define DCURVES_API __declspec(dllimport)
#  endif
#  define DCURVES_TEST_API DCURVES_API
#else
#  define DCURVES_API __attribute__((visibility("default")))
#  define DCURVES_TEST_API DCURVES_API
#endif
