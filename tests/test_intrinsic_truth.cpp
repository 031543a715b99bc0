// SPDX-License-Identifier: GPL-3.0-or-later
// The intrinsic-image ground truth (bench/intrinsic_truth.h): the measures
// on analytic cases, the rendered scene against the image-formation model
// and against shadows found by ray-sphere tests, the scripted strokes
// against the ground truth, and the two baselines on images where their
// answer is known.
#include "intrinsic_truth.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>

using namespace dcurves;
using namespace dcurves::bench;

namespace {

Field field(int w, int h, int c, float v = 0) { return {w, h, c, std::vector<float>(std::size_t(w) * h * c, v)}; }

// ---- Measures ---------------------------------------------------------------

TEST(TruthMeasures, ExactEstimateHasNoError) {
  Field g = field(40, 30, 3);
  for (std::size_t i = 0; i < g.v.size(); ++i) g.v[i] = 0.1f + 0.8f * float((i * 37) % 101) / 101.0f;
  EXPECT_EQ(*per_pixel_error(g, g), 0.0);
  EXPECT_NEAR(*lmse(g, g), 0.0, 1e-12);
}

TEST(TruthMeasures, PerPixelErrorOfAKnownOffset) {
  Field g = field(10, 8, 3, 0.5f), e = g;
  for (std::size_t i = 0; i < e.v.size(); ++i) e.v[i] += (i % 2 ? 0.03f : -0.03f);
  EXPECT_NEAR(*per_pixel_error(e, g), 3.0, 1e-4);
  // A grey estimate against RGB truth: each channel against the grey value.
  Field rgb = field(10, 8, 3);
  for (std::size_t k = 0; k < 80; ++k) rgb.v[3 * k] = 0.4f, rgb.v[3 * k + 1] = 0.5f, rgb.v[3 * k + 2] = 0.6f;
  EXPECT_NEAR(*per_pixel_error(field(10, 8, 1, 0.5f), rgb), 100.0 * (0.1 + 0 + 0.1) / 3, 1e-4);
}

TEST(TruthMeasures, LmseIsInvariantToAGlobalScale) {
  Field g = field(64, 48, 1), e = g;
  for (std::size_t i = 0; i < g.v.size(); ++i) {
    g.v[i] = 0.2f + 0.7f * float((i * 13) % 17) / 17.0f;
    e.v[i] = g.v[i] * (1.0f + 0.2f * std::sin(float(i)));
  }
  Field e3 = e;
  for (float& v : e3.v) v *= 2.5f;
  Field g2 = g;
  for (float& v : g2.v) v *= 2.5f;
  EXPECT_NEAR(*lmse(g2, g), 0.0, 1e-12);
  const double base = *lmse(e, g);
  EXPECT_GT(base, 1e-4);
  EXPECT_NEAR(*lmse(e3, g), base, 1e-9);
}

// One 20×20 window: truth 1 on the left half, 2 on the right; estimate 1:
// α = (200·1 + 200·2)/400 = 1.5, Σ(g − αe)² = 400·0.25 = 100, Σ g² = 1000.
TEST(TruthMeasures, LmseOfAHandComputedWindow) {
  Field g = field(20, 20, 1), e = field(20, 20, 1, 1.0f);
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) g.v[std::size_t(i * 20 + j)] = j < 10 ? 1.0f : 2.0f;
  EXPECT_NEAR(*lmse(e, g), 0.1, 1e-9);
  EXPECT_NEAR(*lmse(field(20, 20, 1), g), 1.0, 1e-12);  // the all-zero estimate
}

TEST(TruthMeasures, DifferentSizesAreAnArgumentError) {
  auto r = per_pixel_error(field(10, 10, 1), field(10, 11, 1));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Argument);
  EXPECT_FALSE(lmse(field(10, 10, 1), field(11, 10, 1)).ok());
  EXPECT_FALSE(lmse(field(10, 10, 1), field(10, 10, 1), 20).ok());
}

// ---- The scene --------------------------------------------------------------

class TruthSceneTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    TruthSceneOptions o;
    o.width = 320;
    o.height = 240;
    auto t = make_truth_scene(o);
    ASSERT_TRUE(t.ok()) << t.error().to_string();
    white = std::make_unique<TruthScene>(std::move(*t));
    o.colored_light = true;
    auto c = make_truth_scene(o);
    ASSERT_TRUE(c.ok()) << c.error().to_string();
    colored = std::make_unique<TruthScene>(std::move(*c));
  }
  static void TearDownTestSuite() { white.reset(), colored.reset(); }
  static std::unique_ptr<TruthScene> white, colored;
};
std::unique_ptr<TruthScene> TruthSceneTest::white, TruthSceneTest::colored;

TEST_F(TruthSceneTest, ImageIsReflectanceTimesIllumination) {
  for (const TruthScene* t : {white.get(), colored.get()}) {
    EXPECT_EQ(t->illumination.channels, t == white.get() ? 1 : 3);
    const std::size_t N = std::size_t(t->width) * t->height;
    for (std::size_t k = 0; k < N; k += 37)
      for (int c = 0; c < 3; ++c) {
        const float r = t->reflectance.v[3 * k + c], s = t->illumination.at(k, c);
        ASSERT_GT(r, 0.0f);
        ASSERT_LE(r, 1.0f);
        ASSERT_GT(s, 0.0f);
        ASSERT_LE(s, 1.0f);
        ASSERT_NEAR(srgb_to_linear(t->image.rgb[3 * k + c]), r * s, 2e-6f + 1e-5f * r * s) << k;
      }
    EXPECT_EQ(*std::max_element(t->illumination.v.begin(), t->illumination.v.end()), 1.0f);
  }
}

TEST_F(TruthSceneTest, EveryPixelSeesASurface) {
  EXPECT_TRUE(std::all_of(white->gbuffer.object.begin(), white->gbuffer.object.end(), [](int o) { return o >= 0; }));
  for (int o = 0; o < 5; ++o)  // floor, wall, two spheres, cube
    EXPECT_GT(std::count(white->gbuffer.object.begin(), white->gbuffer.object.end(), o), 500) << o;
}

// On the floor (normal +y, world = object space), a point whose segment to
// the key light passes through a sphere is in its shadow: s is the ambient
// plus the fill light alone where the fill's segment clearly misses every
// occluder's bounding sphere; with both segments clear, both lights count.
TEST_F(TruthSceneTest, CastShadowsLeaveTheAmbientAndTheOtherLight) {
  const TruthScene& t = *white;
  struct Ball {
    glm::vec3 c;
    float r;
  };
  std::vector<Ball> spheres, bounds;
  for (std::size_t o = 2; o < t.scene.objects.size(); ++o) {
    const auto& ob = t.scene.objects[o];
    glm::vec3 c{0.0f};
    for (const auto& p : ob.mesh.positions) c += glm::vec3(ob.model * glm::vec4(p, 1.0f));
    c /= float(ob.mesh.positions.size());
    float r = 0;
    for (const auto& p : ob.mesh.positions) r = std::max(r, glm::length(glm::vec3(ob.model * glm::vec4(p, 1.0f)) - c));
    bounds.push_back({c, r});
    if (ob.name.find("sphere") != std::string::npos) spheres.push_back({c, ob.model[0][0]});
  }
  ASSERT_EQ(spheres.size(), 2u);
  const auto dist = [](const Ball& b, const glm::vec3& a, const glm::vec3& e) {
    const glm::vec3 d = e - a;
    const float u = std::clamp(glm::dot(b.c - a, d) / glm::dot(d, d), 0.0f, 1.0f);
    return glm::length(a + u * d - b.c);
  };
  const auto blocked = [&](const glm::vec3& x, const glm::vec3& l) {
    return std::any_of(spheres.begin(), spheres.end(), [&](const Ball& b) { return dist(b, x, l) < 0.95f * b.r; });
  };
  const auto clear = [&](const glm::vec3& x, const glm::vec3& l) {
    return std::all_of(bounds.begin(), bounds.end(), [&](const Ball& b) { return dist(b, x, l) > 1.02f * b.r + 0.05f; });
  };
  const glm::vec3 key = t.lights[0].position, fill = t.lights[1].position;
  const auto term = [&](const glm::vec3& x, const TruthLight& l) {
    return l.color[0] * std::max(0.0f, glm::normalize(l.position - x).y);
  };
  int shadowed = 0, lit = 0;
  for (std::size_t k = 0; k < t.gbuffer.object.size(); ++k) {
    if (t.gbuffer.object[k] != 0) continue;
    const glm::vec3 x = t.gbuffer.texcoord[k];
    const float s = t.illumination.v[k];
    if (blocked(x, key) && clear(x, fill)) {
      ++shadowed;
      ASSERT_NEAR(s, t.ambient[0] + term(x, t.lights[1]), 1e-5f) << k;
    } else if (clear(x, key) && clear(x, fill)) {
      ++lit;
      ASSERT_NEAR(s, t.ambient[0] + term(x, t.lights[0]) + term(x, t.lights[1]), 1e-5f) << k;
    }
  }
  EXPECT_GT(shadowed, 200);
  EXPECT_GT(lit, 10000);
}

// ---- Scripted strokes -------------------------------------------------------

// The pixels within width/2 of the stroke's segments (independent of
// cover_strokes).
std::vector<std::size_t> pixels_of(const Stroke& s, int W, int H) {
  std::vector<std::size_t> out;
  for (int i = 0; i < H; ++i)
    for (int j = 0; j < W; ++j)
      for (const auto& pl : s.polylines)
        for (std::size_t q = 0; q < pl.size(); ++q) {  // one point: a dot
          const glm::dvec2 p{j + 0.5, i + 0.5}, a = pl[q], d = pl[std::min(q + 1, pl.size() - 1)] - pl[q];
          const double u = glm::dot(d, d) > 0 ? std::clamp(glm::dot(p - a, d) / glm::dot(d, d), 0.0, 1.0) : 0.0;
          if (glm::length(a + u * d - p) <= 0.5 * s.width && (out.empty() || out.back() != std::size_t(i * W + j)))
            out.push_back(std::size_t(i * W + j));
        }
  return out;
}

TEST_F(TruthSceneTest, ScriptedStrokesLieOnTheImageAndMatchTheGroundTruth) {
  for (const TruthScene* t : {white.get(), colored.get()}) {
    ScriptOptions so;
    so.strokes = 30;
    const StrokeSet set = scripted_strokes(*t, so);
    EXPECT_EQ(set.width, t->width);
    EXPECT_EQ(set.height, t->height);
    ASSERT_EQ(set.strokes.size(), 30u);
    int kinds[3] = {0, 0, 0};
    for (std::size_t i = 0; i < set.strokes.size(); ++i) {
      const Stroke& s = set.strokes[i];
      const StrokeGroup& g = set.groups[std::size_t(s.group)];
      EXPECT_EQ(g.kind, s.kind);
      ++kinds[int(s.kind)];
      // One fixed stroke per object first.
      EXPECT_EQ(s.kind == StrokeKind::FixedIllumination, i < 5) << i;
      EXPECT_GE(s.width, 3.0);  // 5–9 px at 800×600, scaled (≥ 3) on this smaller image
      EXPECT_LE(s.width, 9.0);
      for (const auto& pl : s.polylines)
        for (const Vec2& p : pl) {
          EXPECT_GE(p.x - 0.5 * s.width, 0.0);
          EXPECT_GE(p.y - 0.5 * s.width, 0.0);
          EXPECT_LE(p.x + 0.5 * s.width, t->width);
          EXPECT_LE(p.y + 0.5 * s.width, t->height);
        }
      const auto px = pixels_of(s, t->width, t->height);
      ASSERT_FALSE(px.empty());
      for (int c = 0; c < 3; ++c) {
        float lo = 1e9f, hi = -1e9f;
        double mean = 0;
        for (std::size_t k : px) {
          const float v = t->illumination.at(k, c);
          lo = std::min(lo, v), hi = std::max(hi, v), mean += v;
        }
        mean /= double(px.size());
        if (s.kind == StrokeKind::FixedIllumination) {
          // Within 1 % under white light; coloured light peaks at another
          // place in each channel (the least varying place is taken).
          EXPECT_NEAR(g.value[std::size_t(c)], mean, 1e-5) << i;
          EXPECT_LE(hi - lo, (t == white.get() ? 0.0101f : 0.05f) * hi) << i;
          EXPECT_GT(mean, 0.6) << i;  // a lit place
        }
        if (s.kind == StrokeKind::ConstantIllumination) {
          EXPECT_LE(hi - lo, 0.0101f * hi) << i;
        }
        if (s.kind == StrokeKind::ConstantReflectance) {
          for (std::size_t k : px) ASSERT_EQ(t->reflectance.v[3 * k + c], t->reflectance.v[3 * px[0] + c]) << i;
        }
      }
    }
    EXPECT_GE(kinds[int(StrokeKind::ConstantReflectance)], 8);
    EXPECT_GE(kinds[int(StrokeKind::ConstantIllumination)], 8);
    EXPECT_EQ(set.groups.size(), set.strokes.size());  // every stroke its own constraint
  }
}

// What the solver sees: the script written as a stroke file and read back,
// covered by cover_strokes, gives the same pixels as the stroke geometry.
TEST_F(TruthSceneTest, ScriptedStrokesSurviveTheStrokeFile) {
  ScriptOptions so;
  so.strokes = 12;
  const StrokeSet set = scripted_strokes(*colored, so);
  auto back = read_strokes(write_strokes(set));
  ASSERT_TRUE(back.ok()) << back.error().to_string();
  ASSERT_EQ(back->strokes.size(), set.strokes.size());
  ASSERT_EQ(back->groups.size(), set.groups.size());
  auto cov = cover_strokes(*back, colored->width, colored->height);
  ASSERT_TRUE(cov.ok()) << cov.error().to_string();
  for (std::size_t i = 0; i < set.strokes.size(); ++i) {
    const Stroke &a = set.strokes[i], &b = back->strokes[i];
    EXPECT_EQ(a.kind, b.kind);
    const StrokeGroup &ga = set.groups[std::size_t(a.group)], &gb = back->groups[std::size_t(b.group)];
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(ga.value[std::size_t(c)], gb.value[std::size_t(c)], 1e-5) << i;
    const auto px = pixels_of(a, colored->width, colored->height);
    const auto& got = cov->pixels[std::size_t(b.group)];
    EXPECT_EQ(std::vector<std::size_t>(got.begin(), got.end()), px) << i;
  }
}

TEST_F(TruthSceneTest, ScriptIsDeterministicAndCountTakesItsFirstStrokes) {
  ScriptOptions so;
  so.strokes = 20;
  const StrokeSet all = scripted_strokes(*white, so);
  so.count = 8;
  const StrokeSet first = scripted_strokes(*white, so);
  ASSERT_EQ(first.strokes.size(), 8u);
  for (std::size_t i = 0; i < 8; ++i) {
    EXPECT_EQ(first.strokes[i].polylines, all.strokes[i].polylines);
    EXPECT_EQ(first.strokes[i].width, all.strokes[i].width);
    EXPECT_EQ(first.groups[std::size_t(first.strokes[i].group)].value, all.groups[std::size_t(all.strokes[i].group)].value);
  }
  so.seed = 2;
  so.count = 0;
  const StrokeSet other = scripted_strokes(*white, so);
  EXPECT_NE(other.strokes.back().polylines, all.strokes.back().polylines);
}

TEST_F(TruthSceneTest, PerturbationsStayWithinTheirBounds) {
  ScriptOptions so;
  so.strokes = 20;
  const StrokeSet base = scripted_strokes(*white, so);
  so.move = 15;
  const StrokeSet moved = scripted_strokes(*white, so);
  double longest = 0;
  for (std::size_t i = 0; i < base.strokes.size(); ++i) {
    const auto &a = base.strokes[i].polylines[0], &b = moved.strokes[i].polylines[0];
    ASSERT_EQ(a.size(), b.size());
    const glm::dvec2 d = b[0] - a[0];
    EXPECT_LE(glm::length(d), 15.0 + 1e-9);
    EXPECT_NEAR(glm::length(b.back() - a.back() - d), 0.0, 1e-9);  // a translation
    longest = std::max(longest, glm::length(d));
  }
  EXPECT_GT(longest, 5.0);
  so.move = 0;
  so.value_error = 0.05;
  const StrokeSet off = scripted_strokes(*white, so);
  bool changed = false;
  for (std::size_t i = 0; i < base.strokes.size(); ++i) {
    if (base.strokes[i].kind != StrokeKind::FixedIllumination) continue;
    const float v0 = base.groups[std::size_t(base.strokes[i].group)].value[0];
    const float v1 = off.groups[std::size_t(off.strokes[i].group)].value[0];
    EXPECT_GE(v1, 0.95f * v0 * (1 - 1e-6f));
    EXPECT_LE(v1, 1.05f * v0 * (1 + 1e-6f));
    changed |= std::abs(v1 - v0) > 1e-3f * v0;
  }
  EXPECT_TRUE(changed);
  so.value_error = 0;
  so.values_one = true;
  const StrokeSet ones = scripted_strokes(*white, so);
  int group = -1;
  for (const Stroke& s : ones.strokes)
    if (s.kind == StrokeKind::FixedIllumination) {
      EXPECT_EQ(ones.groups[std::size_t(s.group)].value, (std::array<float, 3>{1, 1, 1}));
      if (group < 0) group = s.group;
      EXPECT_EQ(s.group, group);  // one white brush
    }
}

// ---- Baselines --------------------------------------------------------------

struct Synthetic {
  Image image;
  Field s;
  StrokeSet strokes;
  StrokeCoverage coverage;
};

// I = R·s sRGB-encoded; one fixed stroke of value 1 (rows 5..6, columns
// 3..11) where s = 1.
Synthetic synthetic(int W, int H, const std::function<glm::vec3(int, int)>& refl,
                    const std::function<float(int, int)>& illum) {
  Synthetic z;
  z.image.width = W, z.image.height = H;
  z.image.rgb.resize(3 * std::size_t(W) * H);
  z.s = field(W, H, 1);
  for (int i = 0; i < H; ++i)
    for (int j = 0; j < W; ++j) {
      const std::size_t k = std::size_t(i) * W + j;
      const glm::vec3 r = refl(i, j);
      z.s.v[k] = illum(i, j);
      for (int c = 0; c < 3; ++c) z.image.rgb[3 * k + c] = linear_to_srgb(r[c] * z.s.v[k]);
    }
  z.strokes.width = W, z.strokes.height = H;
  Stroke st;
  st.kind = StrokeKind::FixedIllumination;
  st.width = 3;
  st.polylines = {{{3.0, 6.0}, {12.0, 6.0}}};
  z.strokes.strokes.push_back(st);
  StrokeGroup g;
  g.kind = StrokeKind::FixedIllumination;
  g.value = {1, 1, 1};
  z.strokes.groups.push_back(g);
  z.coverage.pixels.resize(1);
  for (int i = 5; i <= 6; ++i)
    for (int j = 3; j <= 11; ++j) z.coverage.pixels[0].push_back(std::uint32_t(i * W + j));
  return z;
}

// s = 1 in the stroke's corner, falling smoothly to 0.25 across the image.
float smooth_illumination(int i, int j, int W, int H) {
  const float u = float(j) / float(W - 1), v = float(i) / float(H - 1);
  const float d = std::clamp(std::hypot(u, v) - 0.3f, 0.0f, 1.0f);
  return 0.25f + 0.75f * (0.5f + 0.5f * std::cos(3.14159265f * d));
}

TEST(TruthBaselines, LuminanceIsExactForAGreyReflectance) {
  const int W = 64, H = 48;
  const Synthetic z = synthetic(W, H, [](int, int) { return glm::vec3(0.6f); },
                                [&](int i, int j) { return smooth_illumination(i, j, W, H); });
  auto s = luminance_illumination(z.image, z.strokes, z.coverage);
  ASSERT_TRUE(s.ok()) << s.error().to_string();
  ASSERT_EQ(s->channels, 1);
  EXPECT_LT(*per_pixel_error(*s, z.s), 1e-3);
  auto s3 = luminance_illumination(z.image, z.strokes, z.coverage, true);
  ASSERT_TRUE(s3.ok());
  EXPECT_EQ(s3->channels, 3);
  EXPECT_LT(*per_pixel_error(*s3, z.s), 1e-3);
}

TEST(TruthBaselines, ACoverageOfOtherStrokesIsAnArgumentError) {
  Synthetic z = synthetic(16, 16, [](int, int) { return glm::vec3(0.5f); }, [](int, int) { return 1.0f; });
  StrokeCoverage none;
  auto r = luminance_illumination(z.image, z.strokes, none);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Argument);
  z.coverage.pixels[0].push_back(16 * 16);
  EXPECT_FALSE(retinex_illumination(z.image, z.strokes, z.coverage).ok());
}

// A Mondrian: rectangles of saturated colours (distinct chromaticities) ×
// a smooth white illumination. Shading links keep their chromaticity
// exactly, so the classifier is right everywhere but on the links that
// cross a reflectance edge, where the shading's difference (up to 0.02 in
// log per pixel here) is lost: the integrated s is within 1.5 % per pixel
// on average; luminance, fooled by the colours, is far off (42 %).
TEST(TruthBaselines, RetinexRecoversTheIlluminationOfAMondrian) {
  const int W = 128, H = 96;
  const glm::vec3 palette[6] = {{0.8f, 0.2f, 0.15f}, {0.2f, 0.6f, 0.25f}, {0.2f, 0.3f, 0.8f},
                                {0.85f, 0.75f, 0.15f}, {0.6f, 0.2f, 0.7f}, {0.2f, 0.7f, 0.75f}};
  const auto refl = [&](int i, int j) {
    // Rectangles: a 5×4 grid with jittered, hashed boundaries.
    const int cx = (j * 5 + (i / 24) * 7) / W, cy = (i * 4 + (j / 32) * 5) / H;
    return palette[std::size_t((cx * 7 + cy * 3 + cx * cy) % 6)];
  };
  const Synthetic z = synthetic(W, H, refl, [&](int i, int j) { return smooth_illumination(i, j, W, H); });
  RetinexOptions ro;
  ro.threshold = 0.02;
  auto s = retinex_illumination(z.image, z.strokes, z.coverage, ro);
  ASSERT_TRUE(s.ok()) << s.error().to_string();
  const double retinex = *per_pixel_error(*s, z.s);
  EXPECT_LT(retinex, 1.5);  // measured 0.93 %
  auto lum = luminance_illumination(z.image, z.strokes, z.coverage);
  ASSERT_TRUE(lum.ok());
  EXPECT_GT(*per_pixel_error(*lum, z.s), 10 * retinex);
  // Colored: each channel integrated alone gives the same white s.
  ro.colored = true;
  auto s3 = retinex_illumination(z.image, z.strokes, z.coverage, ro);
  ASSERT_TRUE(s3.ok());
  EXPECT_LT(*per_pixel_error(*s3, z.s), 1.5);
}

}  // namespace
