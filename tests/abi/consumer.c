/* SPDX-License-Identifier: GPL-3.0-or-later */
/* A program that uses the whole C API by its plain names, compiled twice:
 * with DCV_ABI_OLD_HEADER against tests/abi/dcurves_0_1_0.h only (the
 * program built against 0.1.0: unsized structs, the 0.1.0 symbols), and
 * against today's include/dcurves/dcurves.h (sized structs, the *_v1
 * symbols). Both run against today's library. It checks what it gets and
 * prints a transcript: statuses, messages, sizes, curve data and pixel
 * hashes, which tests/abi/compare.cmake requires to be the same for both.
 * Arguments: a sample .svg, a folder for temporary files. Exit status 0
 * when every check passes. */
#ifdef DCV_ABI_OLD_HEADER
#include "dcurves_0_1_0.h"
#ifdef DCV_ABI_VERSION
#error "the old consumer sees today's header"
#endif
#else
#include <dcurves/dcurves.h>
#endif

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../c/check.h"

/* FNV-1a over bytes. */
static uint64_t hash(const void* data, size_t n) {
  const unsigned char* p = (const unsigned char*)data;
  uint64_t h = 14695981039346656037ull;
  for (size_t k = 0; k < n; ++k) h = (h ^ p[k]) * 1099511628211ull;
  return h;
}

/* One transcript line: a step, its status and the last error message. */
static void step(const char* what, dcv_status s) {
  printf("%s: %s \"%s\"\n", what, dcv_status_name(s), dcv_last_error());
}
/* The same for a step that must fail with status want. */
#define FAILS(what, call, want)  \
  do {                           \
    const dcv_status s_ = (call); \
    step(what, s_);              \
    CHECK(s_ == (want));         \
  } while (0)

static void query(const char* sample) {
  dcv_document* doc = NULL;
  dcv_status s = dcv_document_load_file(sample, &doc);
  step("load sample", s);
  CHECK(s == DCV_OK && doc != NULL);
  if (!doc) return;
  double w = 0, h = 0;
  CHECK(dcv_document_canvas(doc, &w, &h) == DCV_OK && w > 0 && h > 0);
  const size_t n = dcv_document_curve_count(doc);
  CHECK(n > 0);
  printf("sample: %gx%g, %zu curves\n", w, h, n);
  for (size_t i = 0; i < n; ++i) {
    dcv_curve_info info;
    memset(&info, 0xAB, sizeof info);
    s = dcv_document_curve(doc, i, &info);
    CHECK(s == DCV_OK && info.id != NULL);
    if (s != DCV_OK) continue;
    size_t count = 0;
    CHECK(dcv_document_curve_points(doc, i, NULL, 0, &count) == DCV_ERROR_ARGUMENT);
    CHECK(count == 3 * info.segments + 1);
    double* xy = (double*)malloc(2 * count * sizeof(double));
    CHECK(dcv_document_curve_points(doc, i, xy, 2 * count, &count) == DCV_OK);
    printf("curve %zu: id '%s', %zu segments, closed %d, stops %zu %zu %zu, lifetime %g, points %016llx\n", i,
           info.id, info.segments, info.closed, info.left_stops, info.right_stops, info.blur_stops,
           info.lifetime, (unsigned long long)hash(xy, 2 * count * sizeof(double)));
    free(xy);
  }
  dcv_curve_info info;
  FAILS("curve out of range", dcv_document_curve(doc, n, &info), DCV_ERROR_ARGUMENT);
  FAILS("curve of no document", dcv_document_curve(NULL, 0, &info), DCV_ERROR_ARGUMENT);
  FAILS("curve into NULL", dcv_document_curve(doc, 0, NULL), DCV_ERROR_ARGUMENT);
  dcv_document_destroy(doc);
}

static void render(void) {
  dcv_document* doc = NULL;
  CHECK(dcv_document_load_memory(kSvg, strlen(kSvg), DCV_FORMAT_AUTO, &doc) == DCV_OK);
  dcv_render_options o;
  dcv_render_options_init(&o);
  CHECK(o.width == 0 && o.height == 0 && o.use_viewport == 0 && o.blur == 1 &&
        o.renderer == DCV_RENDERER_MULTIGRID && o.tolerance == 0.5 / 255 && o.threads == 0);
  int w = 0, h = 0;
  CHECK(dcv_render_size(doc, &o, &w, &h) == DCV_OK && w == 32 && h == 16);
  CHECK(dcv_render_size(doc, NULL, &w, &h) == DCV_OK && w == 32 && h == 16);
  o.width = 64;
  CHECK(dcv_render_size(doc, &o, &w, &h) == DCV_OK && w == 64 && h == 32);
  o.width = 0;
  o.height = 8;
  CHECK(dcv_render_size(doc, &o, &w, &h) == DCV_OK && w == 16 && h == 8);
  o.height = 0;
  o.width = 64;
  o.threads = 1;

  /* 8 bits, a padded stride: red left, blue right, the padding untouched. */
  const size_t stride = 4 * 64 + 12;
  unsigned char* px = (unsigned char*)malloc(stride * 32);
  memset(px, 0xAB, stride * 32);
  CHECK(dcv_render_rgba8(doc, &o, px, stride) == DCV_OK);
  const unsigned char* row = px + 16 * stride;
  CHECK(row[4 * 4 + 0] > 240 && row[4 * 4 + 2] < 15 && row[4 * 4 + 3] == 255);
  CHECK(row[4 * 60 + 2] > 240 && row[4 * 60 + 0] < 15);
  CHECK(row[4 * 64] == 0xAB && row[stride - 1] == 0xAB);
  printf("rgba8 64x32: %016llx\n", (unsigned long long)hash(px, stride * 32));

  /* Floats: the same picture, unquantized. */
  float* f = (float*)malloc(sizeof(float) * 3 * 64 * 32);
  float* g = (float*)malloc(sizeof(float) * 3 * 64 * 32);
  CHECK(dcv_render_rgb_float(doc, &o, f, 12 * 64) == DCV_OK);
  int same = 1;
  for (int i = 0; i < 32; ++i)
    for (int j = 0; j < 64; ++j)
      for (int c = 0; c < 3; ++c) {
        float v = f[3 * (64 * i + j) + c];
        v = v < 0 ? 0 : v > 1 ? 1 : v;
        same &= px[i * stride + 4 * j + c] == (unsigned char)lroundf(v * 255.f);
      }
  CHECK(same);
  printf("float 64x32: %016llx\n", (unsigned long long)hash(f, sizeof(float) * 3 * 64 * 32));

  /* blur off: sharper beside the edge. */
  o.blur = 0;
  CHECK(dcv_render_rgb_float(doc, &o, g, 12 * 64) == DCV_OK);
  CHECK(g[3 * (16 * 64 + 30)] > f[3 * (16 * 64 + 30)]);
  printf("float no blur: %016llx\n", (unsigned long long)hash(g, sizeof(float) * 3 * 64 * 32));
  o.blur = 1;

  /* The direct solve: within the multigrid tolerance of it. */
  o.renderer = DCV_RENDERER_DIRECT;
  CHECK(dcv_render_rgb_float(doc, &o, g, 12 * 64) == DCV_OK);
  float worst = 0;
  for (int k = 0; k < 3 * 64 * 32; ++k) worst = fmaxf(worst, fabsf(f[k] - g[k]));
  CHECK(worst <= 0.5f / 255 + 1e-4f);
  printf("float direct: %016llx\n", (unsigned long long)hash(g, sizeof(float) * 3 * 64 * 32));
  o.renderer = DCV_RENDERER_MULTIGRID;

  /* A looser tolerance is read: a different picture, still close. */
  o.tolerance = 0.05;
  CHECK(dcv_render_rgb_float(doc, &o, g, 12 * 64) == DCV_OK);
  worst = 0;
  for (int k = 0; k < 3 * 64 * 32; ++k) worst = fmaxf(worst, fabsf(f[k] - g[k]));
  CHECK(worst > 0 && worst < 0.06f);
  printf("float tolerance 0.05: %016llx\n", (unsigned long long)hash(g, sizeof(float) * 3 * 64 * 32));
  o.tolerance = 0.5 / 255;

  /* The viewport: the right part only, all blue. */
  o.use_viewport = 1;
  o.viewport_x = 20;
  o.viewport_y = 0;
  o.viewport_width = 12;
  o.viewport_height = 16;
  o.width = 12;
  CHECK(dcv_render_size(doc, &o, &w, &h) == DCV_OK && w == 12 && h == 16);
  memset(px, 0, stride * 32);
  CHECK(dcv_render_rgba8(doc, &o, px, stride) == DCV_OK);
  CHECK(px[8 * stride + 4 * 6 + 2] > 240 && px[8 * stride + 4 * 6 + 0] < 15);
  printf("rgba8 viewport: %016llx\n", (unsigned long long)hash(px, stride * 16));

  /* The finite-element renderer, where built in. */
  o.use_viewport = 0;
  o.width = 64;
  const dcv_status fem = dcv_render_rgb_float(doc, &o, g, 12 * 64);
  CHECK(fem == DCV_OK || fem == DCV_ERROR_UNSUPPORTED);
  step("fem", fem);

  /* Error paths. */
  FAILS("short stride", dcv_render_rgba8(doc, &o, px, 4 * 64 - 1), DCV_ERROR_ARGUMENT);
  FAILS("float stride % 4", dcv_render_rgb_float(doc, &o, f, 12 * 64 + 2), DCV_ERROR_ARGUMENT);
  o.renderer = (dcv_renderer)9;
  FAILS("unknown renderer", dcv_render_rgb_float(doc, &o, g, 12 * 64), DCV_ERROR_ARGUMENT);
  o.renderer = DCV_RENDERER_MULTIGRID;
  o.tolerance = 0;
  FAILS("tolerance 0", dcv_render_rgba8(doc, &o, px, stride), DCV_ERROR_ARGUMENT);
  o.tolerance = 0.5 / 255;
  o.width = -1;
  FAILS("width -1", dcv_render_size(doc, &o, &w, &h), DCV_ERROR_ARGUMENT);
  FAILS("render no document", dcv_render_rgba8(NULL, NULL, px, stride), DCV_ERROR_ARGUMENT);
  FAILS("size into NULL", dcv_render_size(doc, NULL, NULL, &h), DCV_ERROR_ARGUMENT);
  dcv_render_options_init(NULL); /* a no-op */
  free(px);
  free(f);
  free(g);
  dcv_document_destroy(doc);
}

static void vectorize(void) {
  /* 48×32: orange left of x = 24, blue right; 8 bytes of row padding. */
  const int w = 48, h = 32;
  const size_t stride = 4 * 48 + 8;
  unsigned char* px = two_colour_image(w, h, stride);
  CHECK(px != NULL);
  if (!px) return;
  dcv_vectorize_options vo;
  dcv_vectorize_options_init(&vo);
  CHECK(vo.scales == 30 && vo.min_lifetime == 0 && vo.despeckle == 5 && vo.blur == 1 && vo.threads == 0 &&
        vo.color_fit == 16);
  vo.scales = 12;
  vo.threads = 1;
  vo.color_fit = 4;
  dcv_document* doc = NULL;
  dcv_status s = dcv_vectorize_rgba8(px, w, h, stride, &vo, &doc);
  step("vectorize", s);
  CHECK(s == DCV_OK && doc != NULL);
  if (doc) {
    double cw = 0, ch = 0;
    CHECK(dcv_document_canvas(doc, &cw, &ch) == DCV_OK && cw == 48 && ch == 32);
    CHECK(dcv_document_curve_count(doc) >= 1);
    dcv_curve_info info;
    CHECK(dcv_document_curve(doc, 0, &info) == DCV_OK && info.blur_stops > 0);
    char* text = NULL;
    size_t n = 0;
    CHECK(dcv_document_save_memory(doc, DCV_FORMAT_SVG, &text, &n) == DCV_OK);
    printf("vectorized: %zu curves, svg %016llx\n", dcv_document_curve_count(doc),
           (unsigned long long)hash(text, n));
    dcv_free(text);
    /* Rendered back with the defaults, the sides keep their colours. */
    unsigned char* back = (unsigned char*)malloc(4 * 48 * 32);
    CHECK(dcv_render_rgba8(doc, NULL, back, 4 * 48) == DCV_OK);
    const unsigned char* r = back + 4 * (16 * 48 + 6);
    CHECK(abs(r[0] - 217) <= 6 && abs(r[2] - 38) <= 6);
    r = back + 4 * (16 * 48 + 42);
    CHECK(abs(r[0] - 26) <= 6 && abs(r[2] - 178) <= 6);
    free(back);
    dcv_document_destroy(doc);
  }
  /* Without blur: no blur stops. */
  vo.blur = 0;
  CHECK(dcv_vectorize_rgba8(px, w, h, stride, &vo, &doc) == DCV_OK);
  if (doc) {
    dcv_curve_info info;
    CHECK(dcv_document_curve(doc, 0, &info) == DCV_OK && info.blur_stops == 0);
    dcv_document_destroy(doc);
  }
  vo.blur = 1;
  /* Every field is read: bad values are refused. */
  doc = (dcv_document*)1;
  vo.color_fit = -1;
  FAILS("color_fit -1", dcv_vectorize_rgba8(px, w, h, stride, &vo, &doc), DCV_ERROR_ARGUMENT);
  CHECK(doc == NULL);
  vo.color_fit = 4;
  vo.scales = 0;
  FAILS("scales 0", dcv_vectorize_rgba8(px, w, h, stride, &vo, &doc), DCV_ERROR_ARGUMENT);
  vo.scales = 12;
  vo.despeckle = -3;
  FAILS("despeckle -3", dcv_vectorize_rgba8(px, w, h, stride, &vo, &doc), DCV_ERROR_ARGUMENT);
  vo.despeckle = 5;
  vo.min_lifetime = -1;
  FAILS("min_lifetime -1", dcv_vectorize_rgba8(px, w, h, stride, &vo, &doc), DCV_ERROR_ARGUMENT);
  vo.min_lifetime = 0;
  FAILS("width 0", dcv_vectorize_rgba8(px, 0, h, stride, &vo, &doc), DCV_ERROR_ARGUMENT);
  FAILS("short stride", dcv_vectorize_rgba8(px, w, h, 4 * 48 - 4, &vo, &doc), DCV_ERROR_ARGUMENT);
  FAILS("no pixels", dcv_vectorize_rgba8(NULL, w, h, stride, NULL, &doc), DCV_ERROR_ARGUMENT);
  dcv_vectorize_options_init(NULL); /* a no-op */
  free(px);
}

static void errors(const char* dir) {
  dcv_document* doc = (dcv_document*)1;
  char path[4096];
  snprintf(path, sizeof path, "%s/no-such-file.svg", dir);
  CHECK(dcv_document_load_file(path, &doc) == DCV_ERROR_IO && doc == NULL);
  CHECK(strstr(dcv_last_error(), "no-such-file.svg") != NULL);
  printf("missing file: %s\n", dcv_status_name(DCV_ERROR_IO));
  static const char bad[] = "<svg xmlns='http://www.w3.org/2000/svg'>\n<path d='M 0 0 L'/>\n</svg";
  FAILS("malformed", dcv_document_load_memory(bad, strlen(bad), DCV_FORMAT_SVG, &doc), DCV_ERROR_PARSE);
  CHECK(strstr(dcv_last_error(), ":3:") != NULL); /* located: line 3 */
  CHECK(doc == NULL);
  FAILS("unknown format", dcv_document_load_memory(kSvg, strlen(kSvg), (dcv_format)7, &doc),
        DCV_ERROR_ARGUMENT);
  FAILS("load NULL", dcv_document_load_file(NULL, &doc), DCV_ERROR_ARGUMENT);
  CHECK(strcmp(dcv_status_name((dcv_status)99), "unknown") == 0);
}

int main(int argc, char** argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: consumer SAMPLE.svg TMPDIR\n");
    return 2;
  }
  /* A library at least as new as the header. */
  CHECK(dcv_version_number() >= DCV_VERSION_MAJOR * 10000 + DCV_VERSION_MINOR * 100 + DCV_VERSION_PATCH);
  printf("version %s\n", dcv_version());
  query(argv[1]);
  render();
  vectorize();
  errors(argv[2]);
  if (failures) {
    fprintf(stderr, "consumer.c: %d checks failed\n", failures);
    return 1;
  }
  return 0;
}
