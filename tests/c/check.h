/* SPDX-License-Identifier: GPL-3.0-or-later */
/* What the C API's C tests share: a CHECK that counts failures and prints
 * the library's last error, and their sample document. Include after
 * <dcurves/dcurves.h> (today's or the 0.1.0 header: both declare
 * dcv_last_error). */
#ifndef DCURVES_TESTS_C_CHECK_H
#define DCURVES_TESTS_C_CHECK_H

#include <stdio.h>
#include <stdlib.h>

static int failures = 0;
#define CHECK(cond)                                                                    \
  do {                                                                                 \
    if (!(cond)) {                                                                     \
      fprintf(stderr, "%s:%d: check failed: %s (last error: %s)\n", __FILE__, __LINE__, \
              #cond, dcv_last_error());                                                \
      ++failures;                                                                      \
    }                                                                                  \
  } while (0)

/* A vertical curve at x = 16 on a 32×16 canvas, walking down: its left
 * (+x, spec §6) is blue, its right (−x) red. */
static const char kSvg[] =
    "<svg xmlns='http://www.w3.org/2000/svg' xmlns:dcv='urn:dcurves:diffusion-curves'"
    " dcv:version='1.0' width='32' height='16' viewBox='0 0 32 16'>"
    "<path dcv:id='edge' d='M 16,-2 L 16,18' dcv:left='0 #0000ff' dcv:right='0 #ff0000'"
    " dcv:blur='0 0.8' dcv:lifetime='7'/></svg>";

/* A w×h RGBA image, orange left of x = w/2 and blue right, rows stride
 * bytes apart (the padding zeroed); free() it. */
static unsigned char* two_colour_image(int w, int h, size_t stride) {
  unsigned char* px = (unsigned char*)calloc(stride * (size_t)h, 1);
  if (!px) return NULL;
  for (int i = 0; i < h; ++i)
    for (int j = 0; j < w; ++j) {
      unsigned char* p = px + (size_t)i * stride + 4 * (size_t)j;
      p[0] = j < w / 2 ? 217 : 26;
      p[1] = j < w / 2 ? 64 : 77;
      p[2] = j < w / 2 ? 38 : 178;
      p[3] = 255;
    }
  return px;
}

#endif
