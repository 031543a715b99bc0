/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Test data: include/dcurves/dcurves.h of dcurves 0.1.0 (ABI generation 0,
 * structs without a size), the header of the old callers in tests/abi.
 * Unchanged but for its export.h include: the copy beside it. */
/* The dcurves C API, for embedding in programs and editors written in any
 * language with a C FFI. Opaque handles with create/destroy pairs, integer
 * status codes with a per-thread message getter, caller-owned pixel buffers
 * with an explicit stride. No C++ exception crosses this interface: a
 * failure inside becomes DCV_ERROR_INTERNAL, a failed allocation
 * DCV_ERROR_MEMORY.
 *
 * Conventions (spec/format.md): canvas pixels, y down; colours are
 * sRGB-encoded; rendered pixel (i, j) has its centre at canvas point
 * (x0 + (j + 0.5)·w/W, y0 + (i + 0.5)·h/H) for the rendered rectangle
 * (x0, y0, w, h) and output size W×H. */
#ifndef DCURVES_DCURVES_H
#define DCURVES_DCURVES_H

#include "export_0_1_0.h"

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Compile-time version; dcv_version() gives the library's at run time. */
#define DCV_VERSION_MAJOR 0
#define DCV_VERSION_MINOR 1
#define DCV_VERSION_PATCH 0
#define DCV_VERSION_NUMBER (DCV_VERSION_MAJOR * 10000 + DCV_VERSION_MINOR * 100 + DCV_VERSION_PATCH)

/* The enums are ints on both sides: C++ gets a fixed underlying type, so
 * that any int a C caller passes is a valid value (and rejected as
 * DCV_ERROR_ARGUMENT when unknown) rather than undefined behaviour. */
#ifdef __cplusplus
#define DCV_ENUM(name) enum name : int
#else
#define DCV_ENUM(name) enum name
#endif

/* Status codes: the values of dcurves::ErrorCode. */
typedef DCV_ENUM(dcv_status) {
  DCV_OK = 0,
  DCV_ERROR_IO = 1,          /* file cannot be opened, read, written or renamed */
  DCV_ERROR_PARSE = 2,       /* malformed XML, path data, number, colour ... */
  DCV_ERROR_INVALID = 3,     /* well-formed but semantically wrong */
  DCV_ERROR_LIMIT = 4,       /* exceeds a limit (canvas, curves, stops, pixels) */
  DCV_ERROR_UNSUPPORTED = 5, /* valid syntax this version does not implement */
  DCV_ERROR_ARGUMENT = 6,    /* a bad argument (NULL handle, size, option) */
  DCV_ERROR_INTERNAL = 7,    /* an internal failure */
  DCV_ERROR_MEMORY = 8       /* not enough memory: refused by the estimate made before
                                allocating, or an allocation failed */
} dcv_status;

/* Run-time version: "MAJOR.MINOR.PATCH" and MAJOR·10000 + MINOR·100 + PATCH. */
DCURVES_API const char* dcv_version(void);
DCURVES_API int dcv_version_number(void);

/* The message of the last failed call on this thread ("" after a success):
 * "file:line:column: error: message" with the parts that are known. Valid
 * until the next dcv_ call on the same thread. */
DCURVES_API const char* dcv_last_error(void);
/* A short name of a status ("ok", "io", "parse", ...). */
DCURVES_API const char* dcv_status_name(dcv_status status);

/* ---- Documents ---------------------------------------------------------- */

typedef struct dcv_document dcv_document; /* opaque */

/* File formats. */
typedef DCV_ENUM(dcv_format) {
  DCV_FORMAT_AUTO = 0, /* by extension (paths) or by content (memory) */
  DCV_FORMAT_SVG = 1,  /* our SVG extension */
  DCV_FORMAT_XML = 2   /* the 2008 prototype format */
} dcv_format;

/* Loads a .svg or 2008 .xml file. On success *out is a new document (free
 * it with dcv_document_destroy); on failure *out is NULL. */
DCURVES_API dcv_status dcv_document_load_file(const char* path, dcv_document** out);
/* The same from bytes in memory (not NUL-terminated; the bytes are copied). */
DCURVES_API dcv_status dcv_document_load_memory(const void* data, size_t size, dcv_format format,
                                                dcv_document** out);
/* Writes a document: by extension (.svg, .xml), atomically. */
DCURVES_API dcv_status dcv_document_save_file(const dcv_document* doc, const char* path);
/* Encodes a document in memory. On success *data (free with dcv_free) holds
 * *size bytes, NUL-terminated for convenience (not counted in *size). */
DCURVES_API dcv_status dcv_document_save_memory(const dcv_document* doc, dcv_format format,
                                                char** data, size_t* size);
DCURVES_API void dcv_document_destroy(dcv_document* doc); /* NULL is a no-op */
DCURVES_API void dcv_free(void* p);                       /* NULL is a no-op */

/* Canvas size in canvas pixels. */
DCURVES_API dcv_status dcv_document_canvas(const dcv_document* doc, double* width, double* height);
/* Number of curves (0 for a NULL document). */
DCURVES_API size_t dcv_document_curve_count(const dcv_document* doc);

typedef struct dcv_curve_info {
  const char* id;       /* valid while the document lives */
  size_t segments;      /* cubic Bézier segments; points = 3·segments + 1 */
  int closed;           /* 1 when the curve is a loop */
  size_t left_stops, right_stops, blur_stops;
  double lifetime;      /* -1 when absent */
} dcv_curve_info;
DCURVES_API dcv_status dcv_document_curve(const dcv_document* doc, size_t index, dcv_curve_info* info);
/* Copies the curve's control points, x y interleaved, into xy (capacity
 * doubles); *count receives the number of points (3·segments + 1). With a
 * too small capacity nothing is copied and DCV_ERROR_ARGUMENT is returned
 * (with *count set), so a NULL xy with capacity 0 asks for the size. */
DCURVES_API dcv_status dcv_document_curve_points(const dcv_document* doc, size_t index, double* xy,
                                                 size_t capacity, size_t* count);

/* ---- Rendering ---------------------------------------------------------- */

typedef DCV_ENUM(dcv_renderer) {
  DCV_RENDERER_MULTIGRID = 0, /* the default: iterative, to the tolerance */
  DCV_RENDERER_DIRECT = 1,    /* exact sparse solve (slow; the reference) */
  DCV_RENDERER_FEM = 2        /* finite elements on a triangle mesh (when built in) */
} dcv_renderer;

typedef struct dcv_render_options {
  int width, height;        /* output size; 0 and 0: the canvas (or viewport) size,
                               one of them 0: keep the aspect ratio */
  int use_viewport;         /* 1: render only the rectangle below */
  double viewport_x, viewport_y, viewport_width, viewport_height; /* canvas px */
  int blur;                 /* 1 (default): apply the curves' blur */
  dcv_renderer renderer;
  double tolerance;         /* multigrid: max error, in [0,1] units (default 0.5/255) */
  int threads;              /* 0 (default): all cores */
} dcv_render_options;

/* Fills *options with the defaults. */
DCURVES_API void dcv_render_options_init(dcv_render_options* options);
/* The output size a render with these options has. */
DCURVES_API dcv_status dcv_render_size(const dcv_document* doc, const dcv_render_options* options,
                                       int* width, int* height);
/* Renders into a caller-owned buffer of the size dcv_render_size() gives:
 * rows of width·4 bytes R, G, B, A (A = 255), sRGB-encoded, stride bytes
 * apart (stride ≥ 4·width). */
DCURVES_API dcv_status dcv_render_rgba8(const dcv_document* doc, const dcv_render_options* options,
                                        uint8_t* pixels, size_t stride);
/* The same as floats: R, G, B sRGB-encoded (not linear), unclamped,
 * rows stride bytes apart (stride ≥ 12·width, a multiple of 4). */
DCURVES_API dcv_status dcv_render_rgb_float(const dcv_document* doc, const dcv_render_options* options,
                                            float* pixels, size_t stride);

/* ---- Vectorizing -------------------------------------------------------- */

typedef struct dcv_vectorize_options {
  int scales;            /* scale-space scales (default 30) */
  double min_lifetime;   /* drop curves living fewer scales (default 0: keep all) */
  int despeckle;         /* drop pixel chains shorter than this (default 5) */
  int blur;              /* 1 (default): write blur stops */
  int threads;           /* 0 (default): all cores */
  int color_fit;         /* steps of the least-squares colour fit (default 16;
                            0: the sampled colours), 0..1000 */
} dcv_vectorize_options;

DCURVES_API void dcv_vectorize_options_init(dcv_vectorize_options* options);
/* Turns an image in a caller-owned buffer (rows of width·4 bytes RGBA,
 * sRGB-encoded, alpha composited over white, stride bytes apart) into a new
 * document on a canvas of the image's size. */
DCURVES_API dcv_status dcv_vectorize_rgba8(const uint8_t* pixels, int width, int height, size_t stride,
                                           const dcv_vectorize_options* options, dcv_document** out);

#ifdef __cplusplus
}
#endif

#endif /* DCURVES_DCURVES_H */
