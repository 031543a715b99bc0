#include <dcurves/dcurves.h>
#include <stdio.h>
#include <stdlib.h>

int main(int argc, char** argv) {
  dcv_document* doc;
  if (argc < 2 || dcv_document_load_file(argv[1], &doc) != DCV_OK) {
    fprintf(stderr, "cannot load: %s\n", dcv_last_error());
    return 1;
  }
  dcv_render_options opt;
  dcv_render_options_init(&opt);
  opt.width = 256; /* the height keeps the aspect ratio */
  int w, h;
  dcv_render_size(doc, &opt, &w, &h);
  unsigned char* rgba = malloc((size_t)w * h * 4); /* caller-owned, stride 4·w */
  if (dcv_render_rgba8(doc, &opt, rgba, (size_t)w * 4) != DCV_OK) return 1;
  const unsigned char* c = rgba + ((size_t)(h / 2) * w + w / 2) * 4;
  printf("%s: %zu curves, %dx%d, centre #%02x%02x%02x\n", dcv_version(),
         dcv_document_curve_count(doc), w, h, c[0], c[1], c[2]);
  free(rgba);
  dcv_document_destroy(doc);
  return 0;
}
