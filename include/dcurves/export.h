// SPDX-License-Identifier: GPL-3.0-or-later
// The one export macro: every public symbol of every dcurves library carries
// DCURVES_API; everything else is hidden (-fvisibility=hidden).
#pragma once

#if defined(DCURVES_STATIC)
#  define DCURVES_API
#elif defined(_WIN32)
#  if defined(DCURVES_BUILDING)
#    define DCURVES_API __declspec(dllexport)
#  else
#    define DCURVES_API __declspec(dllimport)
#  endif
#else
#  define DCURVES_API __attribute__((visibility("default")))
#endif
