// SPDX-License-Identifier: GPL-3.0-or-later
// The styles of the dynamic solid textures (thesis Part III ch. 5 §3;
// include/dcurves/scene/stylize.h), checked against their formulas and the
// properties the chapter claims: marks stick to the objects and keep their
// screen size along a dolly.
#include <dcurves/scene/stylize.h>

#include <gtest/gtest.h>

#include "scene_measures.h"
#include "testing.h"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>

namespace {

using namespace dcurves;
using namespace dcurves::scene;

float decode1(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }
float encode1(float c) { return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f; }

// A square facing the camera, filling the middle of the view.
Scene wall() {
  Scene s;
  Object o;
  o.mesh = make_plane(4.0f, 4);
  o.model = glm::rotate(glm::mat4(1.0f), glm::radians(90.0f), glm::vec3(1, 0, 0));  // normal +y → +z
  o.name = "wall";
  s.objects.push_back(o);
  return s;
}

Camera facing() {
  Camera c;
  c.eye = {0, 0, 4};
  c.target = {0, 0, 0};
  return c;
}

Scene ball(float r = 1.0f) {
  Scene s;
  Object o;
  o.mesh = make_sphere(r, 64, 128);
  o.name = "ball";
  s.objects.push_back(o);
  return s;
}

// A ball and a wall in each textured style: what the instruction-set test renders.
std::vector<Image> isa_frames() {
  std::vector<Image> out;
  for (Style style : {Style::Watercolor, Style::Binary, Style::Collage, Style::Lambert}) {
    Scene s = ball(0.8f);
    Scene w = wall();
    w.objects[0].model = glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, -1.5f)) * w.objects[0].model;
    s.objects.push_back(w.objects[0]);
    StylizeOptions o;
    o.style.style = style;
    Stylizer st(o);
    Image img;
    EXPECT_TRUE(st.render(s, facing(), 200, 150, img));
    out.push_back(std::move(img));
  }
  return out;
}

// Run by BaselineAndAvx2ShadingAgree in a child process with DCURVES_ISA=0.
TEST(Stylize, IsaChild) {
  const char* out = std::getenv("DCURVES_STYLIZE_ISA_OUT");
  if (!out) GTEST_SKIP() << "run by Stylize.BaselineAndAvx2ShadingAgree";
  std::ofstream f(out, std::ios::binary);
  for (const Image& img : isa_frames())
    f.write(reinterpret_cast<const char*>(img.rgb.data()), std::streamsize(img.rgb.size() * sizeof(float)));
}

// The shading loop has an AVX2 + FMA build (stylize_avx2.cpp) beside the
// baseline one (DCURVES_ISA=0 forces it): every style gives the same image
// up to float rounding (and the binary style's threshold, exactly hit).
TEST(Stylize, BaselineAndAvx2ShadingAgree) {
  const std::filesystem::path out = dcurves::testing::temp_dir() / "stylize-isa0.f32";
  ASSERT_EQ(dcurves::testing::run_self("Stylize.IsaChild",
                                       {"DCURVES_ISA=0", "DCURVES_STYLIZE_ISA_OUT=" + out.string()}),
            0);
  std::ifstream f(out, std::ios::binary);
  const char* names[] = {"watercolor", "binary", "collage", "lambert"};
  int i = 0;
  double any = 0;
  for (const Image& img : isa_frames()) {
    std::vector<float> base(img.rgb.size());
    ASSERT_TRUE(f.read(reinterpret_cast<char*>(base.data()), std::streamsize(base.size() * sizeof(float))));
    double worst = 0;
    std::size_t differ = 0;
    for (std::size_t k = 0; k < base.size(); ++k) {
      const double d = std::fabs(double(base[k]) - img.rgb[k]);
      worst = std::max(worst, d);
      differ += d > 1e-4;
    }
    if (i == 1) EXPECT_LE(differ, base.size() / 1000) << names[i];  // ink or paper at the threshold
    else EXPECT_LT(worst, 1e-4) << names[i];
    any = std::max(any, worst);
    ++i;
  }
  EXPECT_EQ(i, 4);
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) {
    EXPECT_GT(any, 0.0) << "the same bits: was the AVX2 build used?";
  }
}

// C' = C·(1 − (1 − C)·pigment·D) with C the Lambert-shaded colour (ch. 4 §1).
TEST(Stylize, WatercolorIsTheCompositingFormula) {
  const Scene s = wall();
  StylizeOptions o;
  o.style.paper = 0;
  o.style.color = {0.6f, 0.4f, 0.2f};
  Stylizer st(o);
  Image img;
  ASSERT_TRUE(st.render(s, facing(), 160, 120, img));
  std::vector<float> d;
  ASSERT_TRUE(st.texture_image(s, d));
  const GBuffer& g = st.gbuffer();
  const glm::vec3 l = default_light(facing());
  int checked = 0;
  double max_err = 0, spread = 0;
  for (std::size_t k = 0; k < d.size(); ++k) {
    if (g.object[k] < 0) continue;
    const float t = lambert(g.normal[k], l, o.style.ambient);
    for (int ch = 0; ch < 3; ++ch) {
      const float c = encode1(decode1(o.style.color[ch]) * t);
      const float want = c * (1 - (1 - c) * std::clamp(o.style.pigment * d[k], -1.0f, 1.0f));
      max_err = std::max(max_err, double(std::fabs(img.rgb[3 * k + ch] - want)));
      spread = std::max(spread, double(std::fabs(img.rgb[3 * k + ch] - c)));
    }
    ++checked;
  }
  EXPECT_GT(checked, 5000);
  EXPECT_LT(max_err, 2e-4);  // the sRGB table's error
  EXPECT_GT(spread, 0.02);   // the texture shows
}

// The background stays the paper, and the paper grain is fixed on the screen.
TEST(Stylize, WatercolorPaperIsFixedOnTheScreen) {
  const Scene s = wall();
  StylizeOptions o;
  o.style.pigment = 0;
  o.style.paper = 0.3f;
  Stylizer st(o);
  Image a, b;
  Camera c1 = facing(), c2 = facing();
  c2.eye.x += 0.2f, c2.target.x += 0.2f;  // the wall moves on the screen
  ASSERT_TRUE(st.render(s, c1, 160, 120, a));
  const GBuffer g1 = st.gbuffer();
  ASSERT_TRUE(st.render(s, c2, 160, 120, b));
  const GBuffer& g2 = st.gbuffer();
  // Where both frames show the wall (flat shading: the same colour), the
  // pixels are equal: the grain did not move with the wall.
  long same = 0, n = 0;
  for (std::size_t k = 0; k < g1.object.size(); ++k) {
    if (g1.object[k] < 0) {
      EXPECT_EQ(a.rgb[3 * k], 1.0f);
      continue;
    }
    if (g2.object[k] < 0) continue;
    ++n;
    same += std::fabs(a.rgb[3 * k] - b.rgb[3 * k]) < 1e-6f;
  }
  EXPECT_GT(n, 5000);
  EXPECT_EQ(same, n);
}

// Binary: a uniform tone t inks about a fraction 1 − t (the equaliser).
TEST(Stylize, BinaryInksTheToneFraction) {
  const Scene s = wall();
  for (float ambient : {0.0f, 0.6f}) {
    StylizeOptions o;
    o.style.style = Style::Binary;
    o.style.texture = "noise";
    o.style.texture_scale = 6;
    o.style.ambient = ambient;
    Stylizer st(o);
    Image img;
    ASSERT_TRUE(st.render(s, facing(), 320, 240, img));
    const GBuffer& g = st.gbuffer();
    const float t = lambert(g.normal[g.normal.size() / 2 + 160], default_light(facing()), ambient);
    long ink = 0, n = 0;
    for (std::size_t k = 0; k < g.object.size(); ++k) {
      if (g.object[k] < 0) continue;
      ++n;
      const bool is_ink = img.rgb[3 * k] == o.style.ink.x;
      const bool is_paper = img.rgb[3 * k] == o.style.background.x;
      ASSERT_TRUE(is_ink || is_paper);
      ink += is_ink;
    }
    EXPECT_NEAR(double(ink) / double(n), 1.0 - t, 0.06) << "tone " << t;
  }
}

// Collage: the tones are strips of their own colour, with white borders.
TEST(Stylize, CollageStripsWithWhiteBorders) {
  const Scene s = ball();
  Camera c;
  c.eye = {0, 0, 4};
  StylizeOptions o;
  o.style.style = Style::Collage;
  o.style.pigment = 0;  // plain strips: their colours can be listed
  o.style.border = 0;
  Image plain, bordered;
  ASSERT_TRUE(Stylizer(o).render(s, c, 200, 200, plain));
  std::set<int> colours;
  long white_plain = 0;
  for (std::size_t k = 0; k < plain.rgb.size() / 3; ++k) {
    const float* p = &plain.rgb[3 * k];
    if (p[0] == 1.0f && p[1] == 1.0f && p[2] == 1.0f) {
      ++white_plain;
      continue;
    }
    colours.insert(int(std::lround(p[2] * 1000)));
  }
  EXPECT_EQ(colours.size(), 3u);  // three tones
  o.style.border = 2;
  Stylizer st(o);
  ASSERT_TRUE(st.render(s, c, 200, 200, bordered));
  long white = 0;
  for (std::size_t k = 0; k < bordered.rgb.size() / 3; ++k)
    white += bordered.rgb[3 * k] == 1.0f && bordered.rgb[3 * k + 2] == 1.0f;
  // Each of the two tone boundaries across the ball gets a band ~2·border wide.
  EXPECT_GT(white - white_plain, 2 * 100);
  EXPECT_LT(white - white_plain, 2 * 2 * 4 * 200);
}

// The marks stick to a turning object (the exact screen motion from the
// G-buffer), where a texture fixed on the screen does not.
TEST(Stylize, TextureSticksToATurningObject) {
  Scene s = ball();
  StylizeOptions o;
  Stylizer st(o);
  Camera c;
  c.eye = {0, 0.5f, 4};
  const int W = 320, H = 240;
  GBuffer prev;
  std::vector<float> prev_d, d;
  std::vector<glm::mat4> prev_model;
  for (int f = 0; f < 3; ++f) {
    s.objects[0].model = glm::rotate(glm::mat4(1.0f), glm::radians(2.0f * f), glm::vec3(0.2f, 1, 0));
    Image img;
    ASSERT_TRUE(st.render(s, c, W, H, img));
    ASSERT_TRUE(st.texture_image(s, d));
    if (f > 0) {
      long n = 0;
      const double mse = dcurves::testing::moved_mse(st.gbuffer(), d, prev, prev_d, prev_model, c, &n, [](auto...) {});
      ASSERT_GT(n, 10000);
      // D has unit variance: 35 dB on the texture as a watercolor shows it
      // (amplitude 0.5·0.5·pigment = 0.075) is an error of 0.0178/0.075 in D.
      const double psnr_shown = 10 * std::log10(1.0 / (mse * 0.075 * 0.075));
      EXPECT_GT(psnr_shown, 35.0);
      // Unmoved comparison (a texture fixed on the screen would see this).
      double se = 0;
      long m = 0;
      for (std::size_t k = 0; k < d.size(); ++k)
        if (st.gbuffer().object[k] >= 0 && prev.object[k] >= 0) se += double(d[k] - prev_d[k]) * (d[k] - prev_d[k]), ++m;
      EXPECT_GT(se / m, 10 * mse);
    }
    prev = st.gbuffer();
    prev_d = d;
    prev_model = {s.objects[0].model};
  }
}

// The infinite zoom keeps the texture's screen frequency within 2× over an
// 8× dolly; a fixed mapping's grows with the depth.
TEST(Stylize, InfiniteZoomKeepsTheTexelSize) {
  const Scene s = ball();
  const CameraPath path = dolly_path(bounds(s), 7);
  for (Mapping m : {Mapping::InfiniteZoom, Mapping::Fixed}) {
    StylizeOptions o;
    o.style.mapping = m;
    o.style.texture_scale = 0.5f;  // coarse: the far end stays below Nyquist
    // The fixed mapping: the zoom's texture at the nearest frame.
    o.style.fixed_depth = glm::length(path.at(6).eye - bounds(s).center()) / bounds(s).radius();
    Stylizer st(o);
    std::vector<double> f;
    std::vector<float> d, var;
    for (int k = 0; k < 7; ++k) {
      Image img;
      ASSERT_TRUE(st.render(s, path.at(k), 480, 480, img));
      ASSERT_TRUE(st.texture_image(s, d, &var));
      f.push_back(dcurves::testing::rms_frequency(st.gbuffer(), d, var));
      ASSERT_GT(f.back(), 0.0);
    }
    const double ratio = *std::max_element(f.begin(), f.end()) / *std::min_element(f.begin(), f.end());
    if (m == Mapping::InfiniteZoom)
      EXPECT_LE(ratio, 2.0);
    else
      EXPECT_GT(ratio, 5.0);
    EXPECT_GT(f.front(), 0.0);
  }
}

// Each object may have its own style; bad styles are Argument errors.
TEST(Stylize, PerObjectStylesAndErrors) {
  Scene s = ball();
  s.objects.push_back(s.objects[0]);
  s.objects[1].model = glm::translate(glm::mat4(1.0f), glm::vec3(2.5f, 0, 0));
  s.objects[0].style.style = "binary";
  s.objects[1].style.style = "lambert";
  Camera c;
  c.eye = {1.25f, 0, 7};
  c.target = {1.25f, 0, 0};
  Stylizer st{StylizeOptions{}};
  Image img;
  ASSERT_TRUE(st.render(s, c, 240, 120, img));
  const StyleOptions d;
  long grey = 0, binary_other = 0;
  for (std::size_t k = 0; k < img.rgb.size() / 3; ++k) {
    const int o = st.gbuffer().object[k];
    const float r = img.rgb[3 * k];
    if (o == 0) binary_other += !(r == d.ink.x || r == d.background.x);
    if (o == 1) grey += r > 0.05f && r < 0.95f;
  }
  EXPECT_EQ(binary_other, 0);
  EXPECT_GT(grey, 1000);
  s.objects[1].style.style = "pastel";
  auto bad = Stylizer(StylizeOptions{}).render(s, c, 240, 120, img);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().code, ErrorCode::Argument);
  s.objects[1].style.style = "watercolor";
  s.objects[1].style.texture = (dcurves::testing::temp_dir() / "missing%03d.png").string();
  auto missing = Stylizer(StylizeOptions{}).render(s, c, 240, 120, img);
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, ErrorCode::Io);
  StylizeOptions tones;
  tones.style.tones = 1;
  EXPECT_FALSE(Stylizer(tones).render(ball(), c, 32, 32, img));
}

}  // namespace
