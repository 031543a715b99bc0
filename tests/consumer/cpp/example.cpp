// SPDX-License-Identifier: GPL-3.0-or-later
// Renders a diffusion-curve file to a PNG with the C++ API and prints its
// size and centre pixel (compared with the C example's output).
#include <dcurves/format/io.h>
#include <dcurves/image/image_io.h>
#include <dcurves/raster/render.h>

#include <cmath>
#include <cstdio>

int main(int argc, char** argv) {
  if (argc < 3) return 2;
  auto doc = dcurves::load_document(argv[1]);
  if (!doc) {
    std::fprintf(stderr, "%s\n", doc.error().to_string().c_str());
    return 1;
  }
  dcurves::RenderOptions o;
  o.width = 256;
  auto img = dcurves::render(*doc, o);
  if (!img) return 1;
  if (auto s = dcurves::write_image(*img, argv[2]); !s) {
    std::fprintf(stderr, "%s\n", s.error().to_string().c_str());
    return 1;
  }
  const float* c = img->pixel(img->height / 2, img->width / 2);
  std::printf("%zu curves, %dx%d, centre #%02x%02x%02x\n", doc->curves.size(), img->width,
              img->height, unsigned(std::lround(c[0] * 255)), unsigned(std::lround(c[1] * 255)),
              unsigned(std::lround(c[2] * 255)));
  return 0;
}
