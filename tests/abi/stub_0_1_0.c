/* SPDX-License-Identifier: GPL-3.0-or-later */
/* A stand-in for the shared libdcurves_capi of 0.1.0: the same file name and
 * soname, exactly the functions of tests/abi/dcurves_0_1_0.h, each failing.
 * The swap test links the old consumer against it and runs it against
 * today's library (tests/CMakeLists.txt, Abi.SharedLibrarySwap). */
#include "dcurves_0_1_0.h"

#include <string.h>

const char* dcv_version(void) { return "stub"; }
int dcv_version_number(void) { return 0; }
const char* dcv_last_error(void) { return "the 0.1.0 stand-in library is loaded"; }
const char* dcv_status_name(dcv_status status) { return "stub"; }

dcv_status dcv_document_load_file(const char* path, dcv_document** out) { return DCV_ERROR_INTERNAL; }
dcv_status dcv_document_load_memory(const void* data, size_t size, dcv_format format, dcv_document** out) {
  return DCV_ERROR_INTERNAL;
}
dcv_status dcv_document_save_file(const dcv_document* doc, const char* path) { return DCV_ERROR_INTERNAL; }
dcv_status dcv_document_save_memory(const dcv_document* doc, dcv_format format, char** data, size_t* size) {
  return DCV_ERROR_INTERNAL;
}
void dcv_document_destroy(dcv_document* doc) {}
void dcv_free(void* p) {}
dcv_status dcv_document_canvas(const dcv_document* doc, double* width, double* height) {
  return DCV_ERROR_INTERNAL;
}
size_t dcv_document_curve_count(const dcv_document* doc) { return 0; }
dcv_status dcv_document_curve(const dcv_document* doc, size_t index, dcv_curve_info* info) {
  return DCV_ERROR_INTERNAL;
}
dcv_status dcv_document_curve_points(const dcv_document* doc, size_t index, double* xy, size_t capacity,
                                     size_t* count) {
  return DCV_ERROR_INTERNAL;
}

void dcv_render_options_init(dcv_render_options* options) { memset(options, 0, sizeof *options); }
dcv_status dcv_render_size(const dcv_document* doc, const dcv_render_options* options, int* width,
                           int* height) {
  return DCV_ERROR_INTERNAL;
}
dcv_status dcv_render_rgba8(const dcv_document* doc, const dcv_render_options* options, uint8_t* pixels,
                            size_t stride) {
  return DCV_ERROR_INTERNAL;
}
dcv_status dcv_render_rgb_float(const dcv_document* doc, const dcv_render_options* options, float* pixels,
                                size_t stride) {
  return DCV_ERROR_INTERNAL;
}

void dcv_vectorize_options_init(dcv_vectorize_options* options) { memset(options, 0, sizeof *options); }
dcv_status dcv_vectorize_rgba8(const uint8_t* pixels, int width, int height, size_t stride,
                               const dcv_vectorize_options* options, dcv_document** out) {
  return DCV_ERROR_INTERNAL;
}
