/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Every function of the C API (include/dcurves/dcurves.h), compiled as C
 * (C11), including the error paths. Exit status 0 when every check passes;
 * each failed check prints its line. Argument: a folder for temporary files. */
#include <dcurves/dcurves.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <unistd.h>

#include "check.h"

static void test_version(void) {
  CHECK(dcv_version_number() == DCV_VERSION_NUMBER);
  char buf[32];
  snprintf(buf, sizeof buf, "%d.%d.%d", DCV_VERSION_MAJOR, DCV_VERSION_MINOR, DCV_VERSION_PATCH);
  CHECK(strcmp(dcv_version(), buf) == 0);
  CHECK(strcmp(dcv_status_name(DCV_OK), "ok") == 0);
  CHECK(strcmp(dcv_status_name(DCV_ERROR_PARSE), "parse") == 0);
  CHECK(strcmp(dcv_status_name((dcv_status)99), "unknown") == 0);
}

static dcv_document* load_sample(void) {
  dcv_document* doc = NULL;
  CHECK(dcv_document_load_memory(kSvg, strlen(kSvg), DCV_FORMAT_AUTO, &doc) == DCV_OK);
  CHECK(doc != NULL);
  CHECK(strcmp(dcv_last_error(), "") == 0);
  return doc;
}

static void test_query(void) {
  dcv_document* doc = load_sample();
  double w = 0, h = 0;
  CHECK(dcv_document_canvas(doc, &w, &h) == DCV_OK && w == 32 && h == 16);
  CHECK(dcv_document_curve_count(doc) == 1);
  CHECK(dcv_document_curve_count(NULL) == 0);
  dcv_curve_info info;
  CHECK(dcv_document_curve(doc, 0, &info) == DCV_OK);
  CHECK(strcmp(info.id, "edge") == 0);
  CHECK(info.segments == 1 && info.closed == 0);
  CHECK(info.left_stops == 1 && info.right_stops == 1 && info.blur_stops == 1);
  CHECK(info.lifetime == 7);
  size_t n = 0;
  CHECK(dcv_document_curve_points(doc, 0, NULL, 0, &n) == DCV_ERROR_ARGUMENT && n == 4);
  double xy[8];
  CHECK(dcv_document_curve_points(doc, 0, xy, 8, &n) == DCV_OK && n == 4);
  CHECK(xy[0] == 16 && xy[1] == -2 && xy[6] == 16 && xy[7] == 18);
  /* Error paths. */
  CHECK(dcv_document_curve(doc, 1, &info) == DCV_ERROR_ARGUMENT);
  CHECK(strstr(dcv_last_error(), "out of range") != NULL);
  CHECK(dcv_document_curve(NULL, 0, &info) == DCV_ERROR_ARGUMENT);
  CHECK(dcv_document_canvas(doc, NULL, &h) == DCV_ERROR_ARGUMENT);
  CHECK(dcv_document_curve_points(doc, 5, xy, 8, &n) == DCV_ERROR_ARGUMENT);
  dcv_document_destroy(doc);
  dcv_document_destroy(NULL);
}

static void test_load_errors(const char* dir) {
  dcv_document* doc = (dcv_document*)1;
  char path[4096];
  snprintf(path, sizeof path, "%s/missing.svg", dir);
  CHECK(dcv_document_load_file(path, &doc) == DCV_ERROR_IO && doc == NULL);
  CHECK(strlen(dcv_last_error()) > 0);
  CHECK(dcv_document_load_memory("<svg", 4, DCV_FORMAT_SVG, &doc) == DCV_ERROR_PARSE && doc == NULL);
  CHECK(strstr(dcv_last_error(), "1:") != NULL); /* located: line 1 */
  CHECK(dcv_document_load_memory(kSvg, strlen(kSvg), (dcv_format)7, &doc) == DCV_ERROR_ARGUMENT);
  CHECK(dcv_document_load_memory(NULL, 3, DCV_FORMAT_SVG, &doc) == DCV_ERROR_ARGUMENT);
  CHECK(dcv_document_load_file(NULL, &doc) == DCV_ERROR_ARGUMENT);
  CHECK(dcv_document_load_file(path, NULL) == DCV_ERROR_ARGUMENT);
}

static void test_save(const char* dir) {
  dcv_document* doc = load_sample();
  char path[4096];
  snprintf(path, sizeof path, "%s/roundtrip.svg", dir);
  CHECK(dcv_document_save_file(doc, path) == DCV_OK);
  dcv_document* back = NULL;
  CHECK(dcv_document_load_file(path, &back) == DCV_OK);
  char *a = NULL, *b = NULL;
  size_t na = 0, nb = 0;
  CHECK(dcv_document_save_memory(doc, DCV_FORMAT_SVG, &a, &na) == DCV_OK);
  CHECK(dcv_document_save_memory(back, DCV_FORMAT_SVG, &b, &nb) == DCV_OK);
  CHECK(a && b && na == nb && memcmp(a, b, na) == 0 && a[na] == '\0'); /* unchanged round trip */
  dcv_free(a);
  dcv_free(b);
  CHECK(dcv_document_save_memory(doc, DCV_FORMAT_XML, &a, &na) == DCV_OK && na > 0);
  dcv_document* old = NULL;
  CHECK(dcv_document_load_memory(a, na, DCV_FORMAT_AUTO, &old) == DCV_OK); /* detected as 2008 XML */
  CHECK(dcv_document_curve_count(old) == 1);
  dcv_free(a);
  dcv_document_destroy(old);
  snprintf(path, sizeof path, "%s/no/such/folder/x.svg", dir);
  CHECK(dcv_document_save_file(doc, path) == DCV_ERROR_IO);
  snprintf(path, sizeof path, "%s/x.png", dir);
  CHECK(dcv_document_save_file(doc, path) != DCV_OK);
  CHECK(dcv_document_save_memory(NULL, DCV_FORMAT_SVG, &a, &na) == DCV_ERROR_ARGUMENT);
  dcv_free(NULL);
  dcv_document_destroy(back);
  dcv_document_destroy(doc);
}

static void test_render(void) {
  dcv_document* doc = load_sample();
  dcv_render_options o;
  dcv_render_options_init(&o);
  CHECK(o.blur == 1 && o.renderer == DCV_RENDERER_MULTIGRID && o.tolerance > 0);
  int w = 0, h = 0;
  CHECK(dcv_render_size(doc, &o, &w, &h) == DCV_OK && w == 32 && h == 16);
  o.width = 64;
  CHECK(dcv_render_size(doc, &o, &w, &h) == DCV_OK && w == 64 && h == 32);
  /* A padded stride: the bytes between rows stay untouched. */
  const size_t stride = 4 * 64 + 12;
  unsigned char* px = malloc(stride * 32);
  memset(px, 0xAB, stride * 32);
  CHECK(dcv_render_rgba8(doc, &o, px, stride) == DCV_OK);
  const unsigned char* row = px + 16 * stride;
  CHECK(row[4 * 4 + 0] > 240 && row[4 * 4 + 2] < 15 && row[4 * 4 + 3] == 255);   /* x = 2: red */
  CHECK(row[4 * 60 + 2] > 240 && row[4 * 60 + 0] < 15);                          /* x = 30: blue */
  CHECK(row[4 * 64] == 0xAB && row[stride - 1] == 0xAB);                         /* padding */
  CHECK(dcv_render_rgba8(doc, &o, px, 4 * 64 - 1) == DCV_ERROR_ARGUMENT);       /* short stride */
  /* Floats; blur off makes the edge sharper; direct solve ≈ multigrid. */
  float* f = malloc(sizeof(float) * 3 * 64 * 32);
  float* g = malloc(sizeof(float) * 3 * 64 * 32);
  CHECK(dcv_render_rgb_float(doc, &o, f, 12 * 64) == DCV_OK);
  o.blur = 0;
  CHECK(dcv_render_rgb_float(doc, &o, g, 12 * 64) == DCV_OK);
  const float* fr = f + 3 * (16 * 64 + 30); /* x = 15.25: just left of the curve */
  const float* gr = g + 3 * (16 * 64 + 30);
  CHECK(gr[0] > fr[0]); /* sharp: more red beside the edge than blurred */
  o.blur = 1;
  o.renderer = DCV_RENDERER_DIRECT;
  CHECK(dcv_render_rgb_float(doc, &o, g, 12 * 64) == DCV_OK);
  float worst = 0;
  for (int k = 0; k < 3 * 64 * 32; ++k) worst = fmaxf(worst, fabsf(f[k] - g[k]));
  CHECK(worst <= 0.5f / 255 + 1e-4f);
  CHECK(dcv_render_rgb_float(doc, &o, g, 12 * 64 + 2) == DCV_ERROR_ARGUMENT); /* stride % 4 */
  o.renderer = DCV_RENDERER_FEM;
  const dcv_status fem = dcv_render_rgb_float(doc, &o, g, 12 * 64);
  CHECK(fem == DCV_OK || fem == DCV_ERROR_UNSUPPORTED);
  o.renderer = (dcv_renderer)9;
  CHECK(dcv_render_rgb_float(doc, &o, g, 12 * 64) == DCV_ERROR_ARGUMENT);
  /* Viewport: the right half only, at 16×16: all blue. */
  dcv_render_options_init(&o);
  o.use_viewport = 1;
  o.viewport_x = 20;
  o.viewport_y = 0;
  o.viewport_width = 12;
  o.viewport_height = 16;
  o.width = 12;
  CHECK(dcv_render_size(doc, &o, &w, &h) == DCV_OK && w == 12 && h == 16);
  CHECK(dcv_render_rgba8(doc, &o, px, stride) == DCV_OK);
  CHECK(px[8 * stride + 4 * 6 + 2] > 240 && px[8 * stride + 4 * 6 + 0] < 15);
  o.width = -1;
  CHECK(dcv_render_size(doc, &o, &w, &h) == DCV_ERROR_ARGUMENT);
  CHECK(dcv_render_rgba8(NULL, NULL, px, stride) == DCV_ERROR_ARGUMENT);
  free(px);
  free(f);
  free(g);
  dcv_document_destroy(doc);
}

static void test_vectorize(void) {
  /* 64×48: orange left of x = 32, blue right; 8 bytes of row padding. */
  const int w = 64, h = 48;
  const size_t stride = 4 * 64 + 8;
  unsigned char* px = two_colour_image(w, h, stride);
  CHECK(px != NULL);
  if (!px) return;
  dcv_vectorize_options vo;
  dcv_vectorize_options_init(&vo);
  CHECK(vo.scales == 30 && vo.despeckle == 5 && vo.blur == 1 && vo.color_fit == 16);
  dcv_document* doc = NULL;
  CHECK(dcv_vectorize_rgba8(px, w, h, stride, &vo, &doc) == DCV_OK && doc != NULL);
  double cw = 0, ch = 0;
  CHECK(dcv_document_canvas(doc, &cw, &ch) == DCV_OK && cw == 64 && ch == 48);
  CHECK(dcv_document_curve_count(doc) >= 1);
  /* Rendered back, the two sides keep their colours. */
  dcv_render_options o;
  dcv_render_options_init(&o);
  unsigned char* back = malloc(4 * 64 * 48);
  CHECK(dcv_render_rgba8(doc, &o, back, 4 * 64) == DCV_OK);
  const unsigned char* r = back + 4 * (24 * 64 + 8);
  CHECK(abs(r[0] - 217) <= 4 && abs(r[2] - 38) <= 4);
  r = back + 4 * (24 * 64 + 56);
  CHECK(abs(r[0] - 26) <= 4 && abs(r[2] - 178) <= 4);
  free(back);
  dcv_document_destroy(doc);
  /* Error paths. */
  doc = (dcv_document*)1;
  CHECK(dcv_vectorize_rgba8(px, 0, h, stride, &vo, &doc) == DCV_ERROR_ARGUMENT && doc == NULL);
  CHECK(dcv_vectorize_rgba8(px, w, h, 4 * 64 - 4, &vo, &doc) == DCV_ERROR_ARGUMENT);
  CHECK(dcv_vectorize_rgba8(px, 100000, 100000, 400000, &vo, &doc) == DCV_ERROR_LIMIT);
  vo.color_fit = -1;
  CHECK(dcv_vectorize_rgba8(px, w, h, stride, &vo, &doc) == DCV_ERROR_ARGUMENT);
  vo.color_fit = 0;
  vo.scales = 0;
  CHECK(dcv_vectorize_rgba8(px, w, h, stride, &vo, &doc) == DCV_ERROR_ARGUMENT);
  CHECK(dcv_vectorize_rgba8(NULL, w, h, stride, NULL, &doc) == DCV_ERROR_ARGUMENT);
  free(px);
}

/* Out of memory is a status, not an abort: under an address-space limit of
 * the current size + 1 GiB, a 16384×8192 render (~16 GB) is refused before
 * anything is allocated. Run last: the limit stays. */
static void test_out_of_memory(void) {
  dcv_document* doc = NULL;
  CHECK(dcv_document_load_memory(kSvg, strlen(kSvg), DCV_FORMAT_AUTO, &doc) == DCV_OK);
  dcv_render_options o;
  dcv_render_options_init(&o);
  o.width = 16384;
  int w = 0, h = 0;
  CHECK(dcv_render_size(doc, &o, &w, &h) == DCV_OK && w == 16384 && h == 8192);
  const size_t stride = 4 * (size_t)w;
  unsigned char* px = malloc(stride * (size_t)h); /* not touched: no pages used */
  CHECK(px != NULL);
  FILE* f = fopen("/proc/self/statm", "r");
  unsigned long pages = 0;
  CHECK(f && fscanf(f, "%lu", &pages) == 1);
  if (f) fclose(f);
  struct rlimit rl;
  rl.rlim_cur = rl.rlim_max = (rlim_t)pages * (rlim_t)sysconf(_SC_PAGESIZE) + ((rlim_t)1 << 30);
  if (px && setrlimit(RLIMIT_AS, &rl) == 0) {
    CHECK(dcv_render_rgba8(doc, &o, px, stride) == DCV_ERROR_MEMORY);
    CHECK(strstr(dcv_last_error(), "not enough memory for 16384x8192 render (needs ~") != NULL);
    CHECK(strcmp(dcv_status_name(DCV_ERROR_MEMORY), "memory") == 0);
  }
  free(px);
  dcv_document_destroy(doc);
}

int main(int argc, char** argv) {
  const char* dir = argc > 1 ? argv[1] : ".";
  test_version();
  test_query();
  test_load_errors(dir);
  test_save(dir);
  test_render();
  test_vectorize();
  test_out_of_memory();
  if (failures) {
    fprintf(stderr, "test_capi.c: %d checks failed\n", failures);
    return 1;
  }
  printf("test_capi.c: all checks passed\n");
  return 0;
}
