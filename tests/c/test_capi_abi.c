/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The growable C ABI (include/dcurves/dcurves.h, spec/capi.md), compiled as
 * C11: struct sizes, initializers, the error location. One behaviour per
 * case (main); exit status 0 when every check passes. */
#include <dcurves/dcurves.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"

/* Structs as a later header may have them: today's fields, then more. */
typedef struct {
  dcv_render_options v1;
  double added_double;
  int added_int, added_int2;
} future_render_options;
typedef struct {
  dcv_vectorize_options v1;
  int added[4];
} future_vectorize_options;
typedef struct {
  dcv_curve_info v1;
  double added_double;
  size_t added_size;
} future_curve_info;

static dcv_document* load(void) {
  dcv_document* doc = NULL;
  CHECK(dcv_document_load_memory(kSvg, strlen(kSvg), DCV_FORMAT_AUTO, &doc) == DCV_OK);
  return doc;
}

/* Every byte of p[0, n) is b. */
static int all(const void* p, size_t n, unsigned char b) {
  for (size_t k = 0; k < n; ++k)
    if (((const unsigned char*)p)[k] != b) return 0;
  return 1;
}

/* 32×24 RGBA, orange left of x = 16, blue right. */
static unsigned char* two_colours(void) { return two_colour_image(32, 24, 4 * 32); }

/* A struct_size below the first version's is refused, and nothing is read
 * beyond it or written. */
static void struct_too_small(const char* dir) {
  dcv_document* doc = load();
  int w = 0, h = 0;
  unsigned char px[4 * 32 * 16];
  const size_t sizes[] = {0, sizeof(size_t), sizeof(dcv_render_options) - 1};
  for (int k = 0; k < 3; ++k) {
    dcv_render_options o = DCV_RENDER_OPTIONS_INIT;
    o.struct_size = sizes[k];
    CHECK(dcv_render_size(doc, &o, &w, &h) == DCV_ERROR_ARGUMENT);
    CHECK(strstr(dcv_last_error(), "dcv_render_options: struct_size") != NULL);
    CHECK(dcv_render_rgba8(doc, &o, px, 4 * 32) == DCV_ERROR_ARGUMENT);
    CHECK(dcv_render_rgb_float(doc, &o, (float*)px, 12 * 32) == DCV_ERROR_ARGUMENT);
    memset(&o, 0xAB, sizeof o);
    CHECK(dcv_render_options_init_v1(&o, sizes[k]) == DCV_ERROR_ARGUMENT);
    CHECK(all(&o, sizeof o, 0xAB));
  }
  dcv_vectorize_options vo = DCV_VECTORIZE_OPTIONS_INIT;
  vo.struct_size = sizeof vo - 1;
  dcv_document* out = (dcv_document*)1;
  unsigned char* img = two_colours();
  CHECK(dcv_vectorize_rgba8(img, 32, 24, 4 * 32, &vo, &out) == DCV_ERROR_ARGUMENT && out == NULL);
  CHECK(strstr(dcv_last_error(), "dcv_vectorize_options: struct_size") != NULL);
  memset(&vo, 0xAB, sizeof vo);
  CHECK(dcv_vectorize_options_init_v1(&vo, sizeof vo - 1) == DCV_ERROR_ARGUMENT);
  CHECK(all(&vo, sizeof vo, 0xAB));
  dcv_curve_info info;
  memset(&info, 0xAB, sizeof info);
  CHECK(dcv_document_curve_v1(doc, 0, &info, sizeof info - 1) == DCV_ERROR_ARGUMENT);
  CHECK(strstr(dcv_last_error(), "dcv_curve_info: struct_size") != NULL);
  CHECK(all(&info, sizeof info, 0xAB));
  free(img);
  dcv_document_destroy(doc);
}

/* A struct_size above DCV_STRUCT_SIZE_MAX is refused; one of exactly
 * DCV_STRUCT_SIZE_MAX with a zeroed tail is not. */
static void struct_too_large(const char* dir) {
  dcv_document* doc = load();
  int w = 0, h = 0;
  unsigned char* buf = (unsigned char*)calloc(DCV_STRUCT_SIZE_MAX + 1, 1);
  dcv_render_options* o = (dcv_render_options*)(void*)buf;
  CHECK(dcv_render_options_init_v1(o, DCV_STRUCT_SIZE_MAX + 1) == DCV_ERROR_ARGUMENT);
  CHECK(all(buf, DCV_STRUCT_SIZE_MAX + 1, 0));
  CHECK(dcv_render_options_init_v1(o, DCV_STRUCT_SIZE_MAX) == DCV_OK);
  CHECK(dcv_render_size(doc, o, &w, &h) == DCV_OK && w == 32 && h == 16);
  o->struct_size = DCV_STRUCT_SIZE_MAX + 1;
  CHECK(dcv_render_size(doc, o, &w, &h) == DCV_ERROR_ARGUMENT);
  CHECK(strstr(dcv_last_error(), "DCV_STRUCT_SIZE_MAX") != NULL);
  o->struct_size = (size_t)-1;
  CHECK(dcv_render_size(doc, o, &w, &h) == DCV_ERROR_ARGUMENT);

  memset(buf, 0, DCV_STRUCT_SIZE_MAX + 1);
  dcv_vectorize_options* vo = (dcv_vectorize_options*)(void*)buf;
  CHECK(dcv_vectorize_options_init_v1(vo, DCV_STRUCT_SIZE_MAX + 1) == DCV_ERROR_ARGUMENT);
  CHECK(dcv_vectorize_options_init_v1(vo, sizeof *vo) == DCV_OK);
  vo->struct_size = DCV_STRUCT_SIZE_MAX + 1;
  unsigned char* img = two_colours();
  dcv_document* out = NULL;
  CHECK(dcv_vectorize_rgba8(img, 32, 24, 4 * 32, vo, &out) == DCV_ERROR_ARGUMENT && out == NULL);

  memset(buf, 0xAB, DCV_STRUCT_SIZE_MAX + 1);
  CHECK(dcv_document_curve_v1(doc, 0, (dcv_curve_info*)(void*)buf, DCV_STRUCT_SIZE_MAX + 1) ==
        DCV_ERROR_ARGUMENT);
  CHECK(all(buf, DCV_STRUCT_SIZE_MAX + 1, 0xAB));
  free(img);
  free(buf);
  dcv_document_destroy(doc);
}

/* A later caller's larger structs, their new fields at 0, work as today's. */
static void future_struct_accepted(const char* dir) {
  dcv_document* doc = load();
  future_render_options f;
  memset(&f, 0xAB, sizeof f);
  CHECK(dcv_render_options_init_v1(&f.v1, sizeof f) == DCV_OK);
  CHECK(f.v1.struct_size == sizeof f); /* the caller's size */
  CHECK(f.v1.blur == 1 && f.v1.tolerance == 0.5 / 255 && f.v1.width == 0);
  CHECK(f.added_double == 0 && f.added_int == 0 && f.added_int2 == 0); /* zeroed: "as before" */
  f.v1.width = 64;
  dcv_render_options o;
  dcv_render_options_init(&o);
  o.width = 64;
  int w = 0, h = 0;
  CHECK(dcv_render_size(doc, &f.v1, &w, &h) == DCV_OK && w == 64 && h == 32);
  unsigned char* a = (unsigned char*)malloc(4 * 64 * 32);
  unsigned char* b = (unsigned char*)malloc(4 * 64 * 32);
  CHECK(dcv_render_rgba8(doc, &f.v1, a, 4 * 64) == DCV_OK);
  CHECK(dcv_render_rgba8(doc, &o, b, 4 * 64) == DCV_OK);
  CHECK(memcmp(a, b, 4 * 64 * 32) == 0);
  free(a);
  free(b);

  future_curve_info fi;
  memset(&fi, 0xAB, sizeof fi);
  CHECK(dcv_document_curve_v1(doc, 0, &fi.v1, sizeof fi) == DCV_OK);
  CHECK(fi.v1.struct_size == sizeof(dcv_curve_info)); /* the bytes this library filled */
  CHECK(strcmp(fi.v1.id, "edge") == 0 && fi.v1.segments == 1 && fi.v1.closed == 0);
  CHECK(fi.v1.left_stops == 1 && fi.v1.right_stops == 1 && fi.v1.blur_stops == 1 && fi.v1.lifetime == 7);
  CHECK(fi.added_double == 0 && fi.added_size == 0);

  future_vectorize_options fv;
  memset(&fv, 0xAB, sizeof fv);
  CHECK(dcv_vectorize_options_init_v1(&fv.v1, sizeof fv) == DCV_OK);
  CHECK(fv.v1.struct_size == sizeof fv && fv.v1.scales == 30 && all(fv.added, sizeof fv.added, 0));
  fv.v1.scales = 8;
  fv.v1.color_fit = 2;
  dcv_vectorize_options vo;
  dcv_vectorize_options_init(&vo);
  vo.scales = 8;
  vo.color_fit = 2;
  unsigned char* img = two_colours();
  dcv_document *d1 = NULL, *d2 = NULL;
  CHECK(dcv_vectorize_rgba8(img, 32, 24, 4 * 32, &fv.v1, &d1) == DCV_OK);
  CHECK(dcv_vectorize_rgba8(img, 32, 24, 4 * 32, &vo, &d2) == DCV_OK);
  char *s1 = NULL, *s2 = NULL;
  size_t n1 = 0, n2 = 0;
  CHECK(dcv_document_save_memory(d1, DCV_FORMAT_SVG, &s1, &n1) == DCV_OK);
  CHECK(dcv_document_save_memory(d2, DCV_FORMAT_SVG, &s2, &n2) == DCV_OK);
  CHECK(s1 && s2 && n1 == n2 && memcmp(s1, s2, n1) == 0);
  dcv_free(s1);
  dcv_free(s2);
  dcv_document_destroy(d1);
  dcv_document_destroy(d2);
  free(img);
  dcv_document_destroy(doc);
}

/* A field this library does not know, set by a later caller, is refused
 * rather than ignored. */
static void unknown_field_refused(const char* dir) {
  dcv_document* doc = load();
  future_render_options f;
  memset(&f, 0, sizeof f);
  CHECK(dcv_render_options_init_v1(&f.v1, sizeof f) == DCV_OK);
  f.added_int2 = 1;
  int w = 0, h = 0;
  CHECK(dcv_render_size(doc, &f.v1, &w, &h) == DCV_ERROR_UNSUPPORTED);
  char expect[64];
  snprintf(expect, sizeof expect, "byte %zu is set", (size_t)((char*)&f.added_int2 - (char*)&f));
  CHECK(strstr(dcv_last_error(), expect) != NULL);
  future_vectorize_options fv;
  memset(&fv, 0, sizeof fv);
  CHECK(dcv_vectorize_options_init_v1(&fv.v1, sizeof fv) == DCV_OK);
  fv.added[3] = -1;
  unsigned char* img = two_colours();
  dcv_document* out = (dcv_document*)1;
  CHECK(dcv_vectorize_rgba8(img, 32, 24, 4 * 32, &fv.v1, &out) == DCV_ERROR_UNSUPPORTED && out == NULL);
  free(img);
  dcv_document_destroy(doc);
}

/* The DCV_*_INIT initializers hold what the dcv_*_init functions set. */
static void init_macros_match(const char* dir) {
  static const dcv_render_options r0 = DCV_RENDER_OPTIONS_INIT; /* a constant expression */
  dcv_render_options r;
  memset(&r, 0xAB, sizeof r);
  CHECK(dcv_render_options_init(&r) == DCV_OK);
  CHECK(r.struct_size == r0.struct_size && r.struct_size == sizeof r);
  CHECK(r.width == r0.width && r.height == r0.height && r.use_viewport == r0.use_viewport);
  CHECK(r.blur == r0.blur && r.renderer == r0.renderer && r.threads == r0.threads);
  CHECK(r.viewport_x == r0.viewport_x && r.viewport_y == r0.viewport_y &&
        r.viewport_width == r0.viewport_width && r.viewport_height == r0.viewport_height);
  CHECK(r.tolerance == r0.tolerance);
  dcv_vectorize_options v0 = DCV_VECTORIZE_OPTIONS_INIT, v;
  memset(&v, 0xAB, sizeof v);
  CHECK(dcv_vectorize_options_init(&v) == DCV_OK);
  CHECK(v.struct_size == v0.struct_size && v.struct_size == sizeof v);
  CHECK(v.scales == v0.scales && v.min_lifetime == v0.min_lifetime && v.despeckle == v0.despeckle);
  CHECK(v.blur == v0.blur && v.threads == v0.threads && v.color_fit == v0.color_fit);
  CHECK(dcv_render_options_init(NULL) == DCV_ERROR_ARGUMENT);
  CHECK(dcv_vectorize_options_init(NULL) == DCV_ERROR_ARGUMENT);
}

/* The location of a parse error, apart: the file, line and column that the
 * message shows. */
static void error_location_parse(const char* dir) {
  /* The end tag on line 3 does not match. */
  static const char bad[] =
      "<svg xmlns='http://www.w3.org/2000/svg' width='8' height='8'>\n"
      "  <rect width='8' height='8'/>\n"
      "  <path d='M 0,0 L 4,4'/></svgg>\n";
  dcv_document* doc = NULL;
  CHECK(dcv_document_load_memory(bad, strlen(bad), DCV_FORMAT_SVG, &doc) == DCV_ERROR_PARSE);
  const char* file = "x";
  int line = -1, column = -1;
  dcv_last_error_location(&file, &line, &column);
  CHECK(file != NULL && strcmp(file, "<memory>") == 0);
  CHECK(line == 3 && column > 0);
  char prefix[4200];
  snprintf(prefix, sizeof prefix, "<memory>:%d:%d: error: ", line, column);
  CHECK(strncmp(dcv_last_error(), prefix, strlen(prefix)) == 0);

  char path[4096];
  snprintf(path, sizeof path, "%s/test_capi_abi-%ld.svg", dir, (long)getpid());
  FILE* f = fopen(path, "wb");
  CHECK(f != NULL);
  if (!f) return;
  fputs(bad, f);
  fclose(f);
  CHECK(dcv_document_load_file(path, &doc) == DCV_ERROR_PARSE && doc == NULL);
  remove(path);
  dcv_last_error_location(&file, &line, &column);
  CHECK(file != NULL && strcmp(file, path) == 0);
  CHECK(line == 3 && column > 0);
  snprintf(prefix, sizeof prefix, "%s:%d:%d: error: ", path, line, column);
  CHECK(strncmp(dcv_last_error(), prefix, strlen(prefix)) == 0);
  /* The getters change nothing; unwanted parts may be NULL. */
  int again = 0;
  dcv_last_error_location(NULL, &again, NULL);
  CHECK(again == line);
  CHECK(strncmp(dcv_last_error(), prefix, strlen(prefix)) == 0);
  CHECK(strcmp(dcv_status_name(DCV_ERROR_PARSE), "parse") == 0 && dcv_version() != NULL);
  dcv_last_error_location(&file, &line, &column);
  CHECK(file != NULL && strcmp(file, path) == 0 && line == 3);
}

/* After a success, and after an error of no place, the location is
 * NULL, 0, 0. */
static void error_location_cleared(const char* dir) {
  dcv_document* doc = NULL;
  CHECK(dcv_document_load_memory("<svg\n\n<", 7, DCV_FORMAT_SVG, &doc) == DCV_ERROR_PARSE);
  const char* file = NULL;
  int line = 0, column = 0;
  dcv_last_error_location(&file, &line, &column);
  CHECK(line > 0);
  doc = load();
  CHECK(doc != NULL && strcmp(dcv_last_error(), "") == 0);
  file = "x";
  line = column = -1;
  dcv_last_error_location(&file, &line, &column);
  CHECK(file == NULL && line == 0 && column == 0);

  CHECK(dcv_document_curve(doc, 7, NULL) == DCV_ERROR_ARGUMENT && strlen(dcv_last_error()) > 0);
  file = "x";
  line = column = -1;
  dcv_last_error_location(&file, &line, &column);
  CHECK(file == NULL && line == 0 && column == 0);
  dcv_last_error_location(NULL, NULL, NULL);
  dcv_document_destroy(doc);
}

static const struct {
  const char* name;
  void (*run)(const char* dir);
} kCases[] = {
    {"struct-too-small", struct_too_small},
    {"struct-too-large", struct_too_large},
    {"future-struct-accepted", future_struct_accepted},
    {"unknown-field-refused", unknown_field_refused},
    {"init-macros-match", init_macros_match},
    {"error-location-parse", error_location_parse},
    {"error-location-cleared", error_location_cleared},
};

/* test_capi_abi CASE [TMPDIR]: that case. Without a case (no argument, or
 * options as a GoogleTest executable takes): every case, in $TMPDIR. */
int main(int argc, char** argv) {
  const size_t n = sizeof kCases / sizeof kCases[0];
  const char* name = argc > 1 && strncmp(argv[1], "--", 2) != 0 ? argv[1] : NULL;
  const char* dir = argc > 2 ? argv[2] : getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp";
  int ran = 0;
  for (size_t k = 0; k < n; ++k)
    if (!name || !strcmp(name, kCases[k].name)) {
      kCases[k].run(dir);
      ++ran;
    }
  if (!ran) {
    fprintf(stderr, "test_capi_abi: unknown case '%s'\n", name);
    return 2;
  }
  if (failures) {
    fprintf(stderr, "test_capi_abi.c: %d checks failed\n", failures);
    return 1;
  }
  printf("test_capi_abi.c: %d cases passed\n", ran);
  return 0;
}
