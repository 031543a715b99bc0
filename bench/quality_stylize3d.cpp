// SPDX-License-Identifier: GPL-3.0-or-later
// Measures of the dynamic solid textures (thesis Part III ch. 5), printed
// and written as CSV, SVG plots and figures (scripts/quality-stylize3d;
// docs/STYLIZE3D.md):
//  texel size: along the dolly (camera depth 8× to 1×), the dominant
//    screen-space frequency of the texture on the object — its RMS
//    frequency f = √(E|∇D|²) / (2π·σ_D), cycles per pixel, over pixel pairs
//    inside one object (Rice's formula for a stationary random texture) —
//    with the infinite zoom and with a fixed solid mapping (Fig. 5.4);
//  sticking: on the orbit, the texture of frame t+1 against frame t moved
//    by the exact screen motion (each pixel's object point, projected with
//    frame t's camera), PSNR where the point is visible in both frames,
//    for the dynamic texture, a fixed solid texture and a texture fixed on
//    the screen; the texture is shown as it darkens a mid-grey watercolor
//    (0.5·(1 − 0.5·d), d = pigment·D: the style's compositing, ch. 4 §1);
//  figures: the styles on the bunny and a scene, and the dolly strip.
#include <dcurves/convert/watercolor.h>
#include <dcurves/image/image_io.h>
#include <dcurves/scene/stylize.h>

#include <glm/geometric.hpp>

#include "bench_data.h"
#include "scene_measures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

using namespace dcurves;
using namespace dcurves::scene;

namespace {

Scene load_bunny() {
  auto m = read_mesh((bench::data_dir() / "viz/data/bunny.ply").string());
  if (!m) {
    std::fprintf(stderr, "quality_stylize3d: %s\n", m.error().to_string().c_str());
    std::exit(1);
  }
  Scene s;
  Object o;
  o.mesh = std::move(*m);
  o.name = "bunny";
  s.objects.push_back(std::move(o));
  return s;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// An SVG line plot: x = camera depth / framing distance (log scale), y = frequency.
void write_plot(const std::string& path, const std::vector<double>& depth, const std::vector<double>& zoom,
                const std::vector<double>& fixed) {
  const double W = 640, H = 400, L = 70, R = 20, T = 30, B = 50;
  double ymax = 0;
  for (double v : zoom) ymax = std::max(ymax, v);
  for (double v : fixed) ymax = std::max(ymax, v);
  ymax *= 1.1;
  const auto px = [&](double dz) { return L + (std::log2(dz) / 3.0) * (W - L - R); };
  const auto py = [&](double f) { return H - B - f / ymax * (H - T - B); };
  std::ofstream o(path);
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H << "' font-family='sans-serif' font-size='13'>\n";
  o << "<rect width='100%' height='100%' fill='white'/>\n";
  o << "<line x1='" << L << "' y1='" << H - B << "' x2='" << W - R << "' y2='" << H - B << "' stroke='black'/>\n";
  o << "<line x1='" << L << "' y1='" << T << "' x2='" << L << "' y2='" << H - B << "' stroke='black'/>\n";
  for (int e = 0; e <= 3; ++e)
    o << "<text x='" << px(std::exp2(e)) - 5 << "' y='" << H - B + 18 << "'>" << (1 << e) << "</text>\n";
  o << "<text x='" << (W / 2 - 120) << "' y='" << H - 10 << "'>camera depth / framing distance (log)</text>\n";
  for (int i = 0; i <= 4; ++i) {
    const double f = ymax * i / 4.4;
    char b[32];
    std::snprintf(b, sizeof b, "%.3f", f);
    o << "<text x='5' y='" << py(f) + 4 << "'>" << b << "</text>\n";
  }
  o << "<text x='" << L + 10 << "' y='" << T - 10 << "'>texture frequency on screen, cycles/px (RMS)</text>\n";
  const auto line = [&](const std::vector<double>& v, const char* colour, const char* label, double ly) {
    o << "<polyline fill='none' stroke='" << colour << "' stroke-width='2' points='";
    for (std::size_t i = 0; i < v.size(); ++i) o << px(depth[i]) << ',' << py(v[i]) << ' ';
    o << "'/>\n<text x='" << W - R - 190 << "' y='" << ly << "' fill='" << colour << "'>" << label << "</text>\n";
  };
  line(zoom, "#1f5fbf", "infinite zoom", T + 20);
  line(fixed, "#c0392b", "fixed solid texture", T + 40);
  o << "</svg>\n";
}

int texel_size(const std::string& out, int W, int H, int frames) {
  Scene sc = load_bunny();
  const CameraPath path = dolly_path(bounds(sc), frames);
  std::vector<double> depth, fz, ff;
  const double d0 = glm::length(path.at(frames - 1).eye - bounds(sc).center());
  std::vector<float> tex, var;
  std::vector<Image> strip;
  // Camera depth of the centre at the nearest frame, in object radii (the zoom's unit).
  const float near_depth = glm::length(path.at(frames - 1).eye - bounds(sc).center()) / bounds(sc).radius();
  for (int f = 0; f < frames; ++f) {
    const Camera cam = path.at(f);
    depth.push_back(glm::length(cam.eye - bounds(sc).center()) / d0);
    for (Mapping m : {Mapping::InfiniteZoom, Mapping::Fixed}) {
      StylizeOptions o;
      o.style.style = Style::Watercolor;
      o.style.mapping = m;
      // The fixed mapping is the zoom's texture at the nearest frame.
      o.style.fixed_depth = near_depth;
      o.style.texture_scale = 1.0f;
      Stylizer st(o);
      Image img;
      if (!st.render(sc, cam, W, H, img)) return 1;
      if (!st.texture_image(sc, tex, &var)) return 1;
      (m == Mapping::Fixed ? ff : fz).push_back(testing::rms_frequency(st.gbuffer(), tex, var));
    }
  }
  // The strips (Fig. 5.4): far, middle, near (columns), each a 256×256 crop
  // at native pixels around the bunny's centre in a 1024×820 frame; the
  // infinite zoom on top, the fixed mapping below; the noise, and a solid
  // checkerboard (Fig. 5.2).
  const int rw = 1024, rh = 820, sw = 256, sh = 256;
  for (const char* texture : {"noise", "checker"})
    for (int f : {0, frames / 2, frames - 1})
      for (Mapping m : {Mapping::InfiniteZoom, Mapping::Fixed}) {
        StylizeOptions o;
        o.style.mapping = m;
        o.style.fixed_depth = near_depth;
        o.style.texture = texture;
        o.style.texture_scale = 3.0f;
        o.style.paper = 0;
        o.style.pigment = std::string(texture) == "checker" ? 1.0f : 0.5f;
        const Camera cam = path.at(f);
        auto img = stylize(sc, cam, rw, rh, o);
        if (!img) return 1;
        const Projected c = project(cam, rw, rh, bounds(sc).center());
        const int x0 = std::clamp(int(c.x) - sw / 2, 0, rw - sw), y0 = std::clamp(int(c.y) - sh / 2, 0, rh - sh);
        Image crop;
        crop.width = sw, crop.height = sh;
        crop.rgb.resize(3 * std::size_t(sw) * sh);
        for (int y = 0; y < sh; ++y) std::memcpy(crop.pixel(y, 0), img->pixel(y0 + y, x0), sizeof(float) * 3 * sw);
        strip.push_back(std::move(crop));
      }
  const auto ratio = [](const std::vector<double>& v) {
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    return *hi / std::max(*lo, 1e-12);
  };
  std::printf("texel size along the dolly (%d frames, %dx%d, depth 8x to 1x):\n", frames, W, H);
  std::printf("  infinite zoom: RMS frequency %.4f..%.4f cycles/px, max/min %.2f\n",
              *std::min_element(fz.begin(), fz.end()), *std::max_element(fz.begin(), fz.end()), ratio(fz));
  std::printf("  fixed mapping: RMS frequency %.4f..%.4f cycles/px, max/min %.2f\n",
              *std::min_element(ff.begin(), ff.end()), *std::max_element(ff.begin(), ff.end()), ratio(ff));
  if (!out.empty()) {
    std::ofstream csv(out + "/texel-size.csv");
    csv << "depth_ratio,zoom_cycles_per_px,fixed_cycles_per_px\n";
    for (std::size_t i = 0; i < depth.size(); ++i) csv << depth[i] << ',' << fz[i] << ',' << ff[i] << '\n';
    write_plot(out + "/texel-size.svg", depth, fz, ff);
    // Strips: far, middle, near (columns); zoom on top, fixed below.
    for (int t = 0; t < 2; ++t) {
      Image s;
      s.width = 3 * sw;
      s.height = 2 * sh;
      s.rgb.assign(3 * std::size_t(s.width) * s.height, 1.0f);
      for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 2; ++r) {
          const Image& im = strip[std::size_t(6 * t + 2 * c + r)];
          for (int y = 0; y < sh; ++y) std::memcpy(s.pixel(r * sh + y, c * sw), im.pixel(y, 0), sizeof(float) * 3 * sw);
        }
      if (!write_image(s, out + (t == 0 ? "/dolly-noise.jpg" : "/dolly-checker.png"))) return 1;
    }
  }
  return 0;
}

int sticking(int W, int H, int frames) {
  Scene sc = load_bunny();
  const CameraPath path = orbit_path(bounds(sc), frames);
  StyleOptions so;
  const GreyTexture paper = paper_texture(101);
  const auto shown = [&](float d) { return 0.5f * (1.0f - 0.5f * std::clamp(so.pigment * d, -1.0f, 1.0f)); };
  for (Mapping m : {Mapping::InfiniteZoom, Mapping::Fixed}) {
    StylizeOptions o;
    o.style.mapping = m;
    Stylizer st(o);
    GBuffer prev;
    std::vector<float> prev_a, tex;
    std::vector<double> psnr, psnr_screen;
    for (int f = 0; f <= frames; ++f) {
      const Camera cam = path.at(f), cam_prev = path.at(f - 1);
      Image img;
      if (!st.render(sc, cam, W, H, img) || !st.texture_image(sc, tex)) return 1;
      const GBuffer& g = st.gbuffer();
      std::vector<float> a(tex.size());
      for (std::size_t k = 0; k < a.size(); ++k) a[k] = shown(tex[k]);
      if (f > 0) {
        // A texture fixed on the screen: the paper grain at the pixel.
        const auto S = [&](float sx, float sy) {
          const int xi = ((int(std::floor(sx)) % paper.width) + paper.width) % paper.width;
          const int yi = ((int(std::floor(sy)) % paper.height) + paper.height) % paper.height;
          return shown(paper.v[std::size_t(yi) * paper.width + xi]);
        };
        double se_s = 0;
        long n = 0;
        const double mse = testing::moved_mse(g, a, prev, prev_a, {sc.objects[0].model}, cam_prev, &n,
                                              [&](std::size_t k, float px, float py) {
                                                const float e = S(float(k % W), float(k / W)) - S(px - 0.5f, py - 0.5f);
                                                se_s += double(e) * e;
                                              });
        if (n > 0) {
          psnr.push_back(10 * std::log10(1.0 / (mse + 1e-20)));
          psnr_screen.push_back(10 * std::log10(1.0 / (se_s / n + 1e-20)));
        }
      }
      prev = g;
      prev_a = std::move(a);
    }
    std::printf("sticking on the orbit (%d frames, %dx%d), %s: PSNR t+1 vs t moved, median %.1f dB, min %.1f dB;"
                " a screen-space texture: median %.1f dB\n",
                frames, W, H, m == Mapping::Fixed ? "fixed solid texture" : "infinite zoom", median(psnr),
                *std::min_element(psnr.begin(), psnr.end()), median(psnr_screen));
  }
  return 0;
}

// The styles on the bunny and on a scene of primitives.
int figures(const std::string& out, int W, int H) {
  Scene bunny = load_bunny();
  const Camera cam = orbit_path(bounds(bunny), 60).at(8);
  const Style styles[] = {Style::Lambert, Style::Watercolor, Style::Binary, Style::Collage};
  for (Style s : styles) {
    StylizeOptions o;
    o.style.style = s;
    auto img = stylize(bunny, cam, W, H, o);
    const bool binary = s == Style::Binary;
    if (!img || !write_image(*img, out + "/bunny-" + style_name(s) + (binary ? ".png" : ".jpg"))) return 1;
  }
  StylizeOptions so;
  so.style.style = Style::Binary;
  so.style.texture = "stipple";
  auto img = stylize(bunny, cam, W, H, so);
  if (!img || !write_image(*img, out + "/bunny-stipple.png")) return 1;
  // A scene: a sphere, a cube and a floor, one style each (Fig. 5.6(c)).
  Scene sc;
  Object floor, sphere, cube;
  floor.mesh = make_plane(6.0f, 8);
  floor.model = glm::mat4(1.0f);
  floor.style.style = "watercolor";
  floor.style.color = {0.85f, 0.78f, 0.62f};
  sphere.mesh = make_sphere(1.0f, 48, 96);
  sphere.model = glm::mat4(1.0f);
  sphere.model[3] = glm::vec4(-1.2f, 1.0f, 0.0f, 1.0f);
  sphere.style.style = "watercolor";
  sphere.style.color = {0.75f, 0.35f, 0.3f};
  cube.mesh = make_cube(1.4f);
  cube.model = glm::mat4(1.0f);
  cube.model[3] = glm::vec4(1.3f, 0.7f, 0.4f, 1.0f);
  cube.style.style = "collage";
  cube.style.color = {0.35f, 0.55f, 0.8f};
  sc.objects = {floor, sphere, cube};
  Camera c;
  c.eye = {2.5f, 3.2f, 6.5f};
  c.target = {0.0f, 0.6f, 0.0f};
  auto im2 = stylize(sc, c, W, H, StylizeOptions{});
  if (!im2 || !write_image(*im2, out + "/scene-mixed.jpg")) return 1;
  sc.objects[0].style.style = sc.objects[1].style.style = sc.objects[2].style.style = "binary";
  sc.objects[1].style.texture = "stipple";
  auto im3 = stylize(sc, c, W, H, StylizeOptions{});
  if (!im3 || !write_image(*im3, out + "/scene-binary.png")) return 1;
  // An orbit strip: frames 0, 4, 8, 12 of 60, watercolor (the marks turn
  // with the bunny).
  {
    const CameraPath orbit = orbit_path(bounds(bunny), 60);
    Stylizer st{StylizeOptions{}};
    const int w = 320, h = 256;
    Image s;
    s.width = 4 * w;
    s.height = h;
    s.rgb.assign(3 * std::size_t(s.width) * h, 1.0f);
    for (int i = 0; i < 4; ++i) {
      Image f;
      if (!st.render(bunny, orbit.at(4 * i), w, h, f)) return 1;
      for (int y = 0; y < h; ++y) std::memcpy(s.pixel(y, i * w), f.pixel(y, 0), sizeof(float) * 3 * w);
    }
    if (!write_image(s, out + "/orbit-strip.jpg")) return 1;
  }
  std::printf("figures written to %s\n", out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string mode = argc > 1 ? argv[1] : "all", out = argc > 2 ? argv[2] : "";
  int rc = 0;
  if (mode == "texel" || mode == "all") rc |= texel_size(out, 1280, 1024, 25);
  if (mode == "stick" || mode == "all") rc |= sticking(640, 512, 120);
  if ((mode == "figures" || mode == "all") && !out.empty()) rc |= figures(out, 640, 512);
  return rc;
}
