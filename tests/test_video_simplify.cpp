// SPDX-License-Identifier: GPL-3.0-or-later
// Video simplification (include/dcurves/convert/video.h, thesis Part II
// ch. 1): each part against a brute-force evaluation of its definition, then
// the whole filter on synthetic clips with a known motion.
#include <dcurves/convert/video.h>

#include "synthetic_video.h"
#include "video_morph.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <random>
#include <set>

namespace dcurves::video {
namespace {

Plane random_plane(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  Plane p(w, h);
  for (auto& v : p.v) v = std::uint8_t(rng() % 256);
  return p;
}

std::uint8_t brute(const Plane& in, int x, int y, const std::vector<std::array<int, 2>>& offs, Morph op) {
  int v = op == Morph::Dilate ? 0 : 255;
  for (const auto& b : offs) {
    const int xx = x + b[0], yy = y + b[1];
    if (xx < 0 || yy < 0 || xx >= in.width || yy >= in.height) continue;
    v = op == Morph::Dilate ? std::max<int>(v, in.at(xx, yy)) : std::min<int>(v, in.at(xx, yy));
  }
  return std::uint8_t(v);
}

// A smooth texture with features of all sizes (sum of sines), values 0–1.
float texture(double x, double y) {
  double s = 0;
  const double f[][3] = {{0.031, 0.017, 0.0}, {0.11, -0.07, 1.0}, {0.23, 0.19, 2.0}, {0.47, 0.41, 0.5}};
  for (const auto& k : f) s += std::sin(k[0] * x * 6.2831 + k[1] * y * 6.2831 + k[2]);
  return float(0.5 + 0.12 * s);
}

// Frame t of a clip panning by (vx, vy) px a frame: the texture sampled at
// x − t·v (so content moves by +v), plus seeded noise of σ noise (0–1).
Image pan_frame(int w, int h, int t, double vx, double vy, double noise, unsigned seed) {
  Image im;
  im.width = w, im.height = h;
  im.rgb.resize(std::size_t(w) * h * 3);
  std::mt19937 rng(seed * 7919u + unsigned(t));
  std::normal_distribution<float> n(0.f, float(noise));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float v = texture(x - t * vx, y - t * vy);
      float* p = im.pixel(y, x);
      p[0] = v + (noise > 0 ? n(rng) : 0.f);
      p[1] = 0.8f * v + 0.1f + (noise > 0 ? n(rng) : 0.f);
      p[2] = 1.f - v + (noise > 0 ? n(rng) : 0.f);
    }
  return im;
}

using testing::bilinear;
using testing::spots_frame;

// Mean squared change between frame t and frame t+1 sampled where the
// content of (x, y) went (next), over the frames [skip, n−skip) and the
// pixels `margin` px inside; and its PSNR.
template <class Next>
double motion_compensated_mse(const std::vector<Image>& v, Next next, int skip, int margin) {
  double s = 0;
  long n = 0;
  for (std::size_t t = skip; t + 1 + skip < v.size(); ++t)
    for (int y = margin; y < v[t].height - margin; ++y)
      for (int x = margin; x < v[t].width - margin; ++x) {
        double nx, ny;
        next(x, y, &nx, &ny);
        for (int c = 0; c < 3; ++c) {
          const double e = bilinear(v[t + 1], nx, ny, c) - v[t].pixel(y, x)[c];
          s += e * e, ++n;
        }
      }
  return s / n;
}

double psnr(double mse) { return 10 * std::log10(1 / mse); }

TEST(VideoMorph, LineMatchesBruteForce) {
  const Plane in = random_plane(23, 17, 1);
  for (auto d : std::vector<std::array<int, 2>>{{1, 0}, {0, 1}, {1, 1}, {-1, 1}})
    for (int a : {1, 2, 3, 6, 30})
      for (Morph op : {Morph::Dilate, Morph::Erode}) {
        Plane out;
        morph_line(in, d[0], d[1], a, op, &out);
        std::vector<std::array<int, 2>> offs;
        for (int i = -a; i <= a; ++i) offs.push_back({i * d[0], i * d[1]});
        for (int y = 0; y < in.height; ++y)
          for (int x = 0; x < in.width; ++x)
            ASSERT_EQ(out.at(x, y), brute(in, x, y, offs, op))
                << "direction " << d[0] << "," << d[1] << " a=" << a << " at " << x << "," << y;
      }
}

TEST(VideoMorph, DiskMatchesItsOffsets) {
  const Plane in = random_plane(31, 26, 2);
  for (int r = 0; r <= 9; ++r)
    for (Morph op : {Morph::Dilate, Morph::Erode}) {
      Plane out;
      morph_disk(in, r, op, &out);
      const auto offs = disk_offsets(r);
      for (int y = 0; y < in.height; ++y)
        for (int x = 0; x < in.width; ++x)
          ASSERT_EQ(out.at(x, y), brute(in, x, y, offs, op)) << "r=" << r << " at " << x << "," << y;
    }
}

// The octagons are close to Euclidean disks: symmetric, they hold every
// point within 0.92·r and none beyond 1.082·r + 0.5 (a regular octagon's
// corner is at r / cos 22.5°), and differ from the digital disk
// x² + y² ≤ r² + r in at most 6% of its points (+8 for rounding).
TEST(VideoMorph, DisksApproximateEuclideanDisks) {
  for (int r = 1; r <= 20; ++r) {
    const auto offs = disk_offsets(r);
    std::set<std::array<int, 2>> s(offs.begin(), offs.end());
    for (const auto& b : offs) {
      EXPECT_TRUE(s.count({-b[0], b[1]}) && s.count({b[0], -b[1]}) && s.count({b[1], b[0]})) << "r=" << r;
      EXPECT_LE(std::hypot(b[0], b[1]), 1.082 * r + 0.5) << "r=" << r << " offset " << b[0] << "," << b[1];
    }
    int disk = 0, diff = 0;
    for (int y = -2 * r; y <= 2 * r; ++y)
      for (int x = -2 * r; x <= 2 * r; ++x) {
        const bool in = x * x + y * y <= r * r + r;
        disk += in;
        diff += in != bool(s.count({x, y}));
        if (std::hypot(x, y) <= 0.92 * r) {
          EXPECT_TRUE(s.count({x, y})) << "r=" << r << " misses " << x << "," << y;
        }
      }
    if (r >= 2) {
      EXPECT_LE(diff, 0.06 * disk + 8) << "r=" << r;
    }
    if (r == 3 || r == 4) {
      EXPECT_EQ(diff, 0) << "r=" << r;
    }
  }
}

// Closing then opening (§2, Fig. 1.3f): features thinner than the disk go,
// dark and bright alike; a large shape keeps its inside.
TEST(VideoMorph, ClosingThenOpeningRemovesThinFeatures) {
  Image im;
  im.width = 60, im.height = 40;
  const float grey = 128 / 255.f;  // 8-bit exact
  im.rgb.assign(std::size_t(60) * 40 * 3, grey);
  auto fill = [&](int x0, int y0, int x1, int y1, float v) {
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x)
        for (int c = 0; c < 3; ++c) im.pixel(y, x)[c] = v;
  };
  fill(5, 2, 8, 38, 1.f);     // a bright line 3 px wide
  fill(12, 2, 14, 38, 0.f);   // a dark line 2 px wide
  fill(30, 10, 50, 30, 1.f);  // a bright 20×20 square
  auto out = simplify_frame(im, 7);
  ASSERT_TRUE(out) << out.error().message;
  for (int y = 0; y < 40; ++y) {
    EXPECT_EQ(out->pixel(y, 6)[0], grey) << "the bright line is gone at row " << y;
    EXPECT_EQ(out->pixel(y, 13)[0], grey) << "the dark line is gone at row " << y;
  }
  for (int y = 13; y < 27; ++y)
    for (int x = 33; x < 47; ++x) EXPECT_EQ(out->pixel(y, x)[0], 1.f) << x << "," << y;
  EXPECT_EQ(out->pixel(20, 25)[0], grey);
}

// DIS and Farnebäck recover a known sub-pixel pan, forward and backward.
TEST(VideoMorph, FlowRecoversAKnownPan) {
  const int w = 160, h = 120;
  const double vx = 2.5, vy = -1.25;
  const Plane a = grey(to_rgb8(pan_frame(w, h, 0, vx, vy, 0, 1)));
  const Plane b = grey(to_rgb8(pan_frame(w, h, 1, vx, vy, 0, 1)));
  for (OpticalFlowMethod m : {OpticalFlowMethod::Dis, OpticalFlowMethod::Farneback}) {
    FlowEstimator est(m);
    const Flow f = est(a, b), g = est(b, a);
    double eu = 0, ev = 0, gu = 0, gv = 0;
    int n = 0;
    for (int y = 20; y < h - 20; ++y)
      for (int x = 20; x < w - 20; ++x, ++n) {
        const std::size_t k = std::size_t(y) * w + x;
        eu += std::abs(f.uv[2 * k] - vx), ev += std::abs(f.uv[2 * k + 1] - vy);
        gu += std::abs(g.uv[2 * k] + vx), gv += std::abs(g.uv[2 * k + 1] + vy);
      }
    const char* name = m == OpticalFlowMethod::Dis ? "DIS" : "Farneback";
    EXPECT_LT(eu / n, 0.1) << name;
    EXPECT_LT(ev / n, 0.1) << name;
    EXPECT_LT(gu / n, 0.1) << name << " backward";
    EXPECT_LT(gv / n, 0.1) << name << " backward";
  }
}

TEST(VideoMorph, ElementTapers) {
  const int round[] = {2, 2, 3, 3, 3, 3, 3, 2, 2}, linear[] = {1, 1, 2, 2, 3, 2, 2, 1, 1};
  for (int j = -4; j <= 4; ++j) {
    EXPECT_EQ(element_radius(j, 4, 3, Taper::Round), round[j + 4]) << j;
    EXPECT_EQ(element_radius(j, 4, 3, Taper::Linear), linear[j + 4]) << j;
    EXPECT_EQ(element_radius(j, 4, 3, Taper::None), 3) << j;
  }
  EXPECT_EQ(element_radius(0, 0, 5, Taper::Round), 5);
  EXPECT_EQ(element_radius(0, 0, 5, Taper::Linear), 5);
}

// The outlier map: 0 where the 3×3 mean colour changes along the flow.
TEST(VideoMorph, TrustMapFlagsAColourChange) {
  const int w = 20, h = 16;
  Rgb8 a, b;
  for (auto& c : a) c = Plane(w, h, 100);
  b = a;
  for (int y = 6; y < 9; ++y)
    for (int x = 6; x < 9; ++x) b[0].v[std::size_t(y) * w + x] = 250;  // a red spot in b only
  Flow f;
  f.width = w, f.height = h;
  f.uv.assign(std::size_t(w) * h * 2, 0.f);
  f.uv[2 * (std::size_t(1) * w + 19)] = 3.f;  // (19,1) points off the frame
  const auto t = trust_map(box_means(a), box_means(b), f, 0.1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      // The spot's 3×3 means differ by (150/255)·(overlap/9) in red.
      const int ox = std::max(0, std::min(x + 1, 8) - std::max(x - 1, 6) + 1);
      const int oy = std::max(0, std::min(y + 1, 8) - std::max(y - 1, 6) + 1);
      const bool changed = 150.0 / 255 * ox * oy / 9 > 0.1;
      const bool off = x == 19 && y == 1;
      EXPECT_EQ(t[std::size_t(y) * w + x], (changed || off) ? 0 : 1) << x << "," << y;
    }
}

// The 3D operation against its definition on a clip moving by a whole pixel
// a frame (bilinear lookups exact): max over the frames of the element of
// the disk of radius r_j around x + j·v; and without the flow, around x.
TEST(VideoMorph, Morph3dMatchesTheDefinition) {
  const int w = 24, h = 18, H = 3;
  std::vector<Plane> frames;
  for (int s = 0; s < 2 * H + 1; ++s) frames.push_back(random_plane(w, h, 10 + s));
  const int vx = 1, vy = -1;
  Flow fwd, bwd;
  fwd.width = bwd.width = w, fwd.height = bwd.height = h;
  fwd.uv.resize(std::size_t(w) * h * 2), bwd.uv.resize(fwd.uv.size());
  for (std::size_t k = 0; k < std::size_t(w) * h; ++k)
    fwd.uv[2 * k] = vx, fwd.uv[2 * k + 1] = vy, bwd.uv[2 * k] = -vx, bwd.uv[2 * k + 1] = -vy;
  for (bool follow : {true, false})
    for (Taper taper : {Taper::Round, Taper::Linear, Taper::None})
      for (Morph op : {Morph::Dilate, Morph::Erode}) {
        ElementParams e{H, 3, taper, follow};
        std::vector<Slot> slots(2 * H + 1);
        std::vector<const Slot*> ptr;
        std::vector<Motion> motions(2 * H + 1);
        for (int s = 0; s < 2 * H + 1; ++s) {
          prepare_slot({frames[s], frames[s], frames[s]}, e, op, &slots[s]);
          ptr.push_back(&slots[s]);
          motions[s] = {&fwd, nullptr, &bwd, nullptr};
        }
        Rgb8 out;
        morph3d(ptr, motions, e, op, w, h, &out, 1);
        for (int y = 0; y < h; ++y)
          for (int x = 0; x < w; ++x) {
            // The walk stops at the first frame where the trajectory leaves
            // the frame, on each side separately.
            int want = op == Morph::Dilate ? 0 : 255;
            for (int dir = -1; dir <= 1; dir += 2)
              for (int j = (dir < 0 ? 0 : 1); std::abs(j) <= H; j += dir) {
                const int cx = x + (follow ? j * vx : 0), cy = y + (follow ? j * vy : 0);
                if (cx < 0 || cy < 0 || cx >= w || cy >= h) break;
                const int u = brute(frames[j + H], cx, cy, disk_offsets(element_radius(j, H, 3, taper)), op);
                want = op == Morph::Dilate ? std::max(want, u) : std::min(want, u);
              }
            ASSERT_EQ(out[0].at(x, y), want) << "follow " << follow << " taper " << int(taper) << " at " << x << "," << y;
          }
      }
}

// An untrusted step truncates the element there: the frames beyond it do
// not count, the frames before it all do (no holes).
TEST(VideoMorph, AnOutlierTruncatesTheElement) {
  const int w = 15, h = 11, H = 2;
  std::vector<Plane> frames(2 * H + 1, Plane(w, h, 50));
  frames[0].v[std::size_t(5) * w + 7] = 200;  // frame t−2: seen
  frames[4].v[std::size_t(5) * w + 7] = 220;  // frame t+2: behind the outlier
  Flow zero;
  zero.width = w, zero.height = h, zero.uv.assign(std::size_t(w) * h * 2, 0.f);
  std::vector<std::uint8_t> all(std::size_t(w) * h, 1), cut = all;
  for (auto& c : cut) c = 0;  // step t+1 → t+2 untrusted everywhere
  ElementParams e{H, 1, Taper::None, true};
  std::vector<Slot> slots(2 * H + 1);
  std::vector<const Slot*> ptr;
  std::vector<Motion> motions(2 * H + 1);
  for (int s = 0; s <= 2 * H; ++s) {
    prepare_slot({frames[s], frames[s], frames[s]}, e, Morph::Dilate, &slots[s]);
    ptr.push_back(&slots[s]);
    motions[s] = {&zero, s == H + 1 ? &cut : &all, &zero, &all};
  }
  Rgb8 out;
  morph3d(ptr, motions, e, Morph::Dilate, w, h, &out, 1);
  EXPECT_EQ(out[0].at(7, 5), 200);  // t−2 counts, t+2 does not
  EXPECT_EQ(out[0].at(8, 5), 200);  // the cross of radius 1
  EXPECT_EQ(out[0].at(9, 5), 50);
}

// A second implementation: the whole volume in memory, every pass over
// every frame by brute force (axis-aligned element, follow_flow = false),
// against the streaming filter — the window, its eviction and the end of
// the clip.
TEST(VideoSimplify, StreamingEqualsAWholeVolumeReference) {
  const int w = 21, h = 15, n = 13;
  VideoSimplifyOptions o;
  o.size = 5, o.frames = 5, o.follow_flow = false;
  const int H = 2, R = 2;
  std::vector<Image> clip;
  std::vector<Plane> vol;
  for (int t = 0; t < n; ++t) {
    clip.push_back(pan_frame(w, h, t, 0.7, 0.3, 0.08, 3));
    vol.push_back(to_rgb8(clip.back())[1]);
  }
  auto pass = [&](const std::vector<Plane>& in, Morph op) {
    std::vector<Plane> out(n, Plane(w, h));
    for (int t = 0; t < n; ++t)
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          int v = op == Morph::Dilate ? 0 : 255;
          for (int j = -H; j <= H; ++j) {
            if (t + j < 0 || t + j >= n) continue;
            const int u = brute(in[t + j], x, y, disk_offsets(element_radius(j, H, R, Taper::Round)), op);
            v = op == Morph::Dilate ? std::max(v, u) : std::min(v, u);
          }
          out[t].v[std::size_t(y) * w + x] = std::uint8_t(v);
        }
    return out;
  };
  const auto want = pass(pass(pass(pass(vol, Morph::Dilate), Morph::Erode), Morph::Erode), Morph::Dilate);
  auto got = simplify_video(clip, o);
  ASSERT_TRUE(got) << got.error().message;
  ASSERT_EQ(got->size(), std::size_t(n));
  for (int t = 0; t < n; ++t) {
    const Rgb8 g = to_rgb8((*got)[t]);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) ASSERT_EQ(g[1].at(x, y), want[t].at(x, y)) << "frame " << t << " at " << x << "," << y;
  }
}

// Every input frame comes out, for clips shorter and longer than the window,
// and the window does not grow with the length.
TEST(VideoSimplify, StreamsInBoundedMemory) {
  std::map<int, long> peak;
  for (int n : {1, 2, 5, 40, 80}) {
    auto s = VideoSimplifier::create(32, 24, {});
    ASSERT_TRUE(s);
    std::vector<Image> out;
    long most = 0;
    for (int t = 0; t < n; ++t) {
      ASSERT_TRUE(s->push(pan_frame(32, 24, t, 1, 0, 0.01, 5), &out));
      most = std::max(most, s->frames_buffered());
      // Output t is out once input t + 2(k−1) is in.
      EXPECT_EQ(long(out.size()), std::max(0, t + 1 - 16)) << "after frame " << t;
    }
    ASSERT_TRUE(s->finish(&out));
    EXPECT_EQ(int(out.size()), n);
    EXPECT_LE(most, 13 * 4 + 5) << n;  // video.h: 13·h + 5, h = 4
    peak[n] = most;
    if (n == 80) {
      EXPECT_EQ(s->stats().frames_out, 80);
    }
  }
  EXPECT_EQ(peak[40], peak[80]);
}

// The measures of thesis ch. 1 §3 on clips with a known motion and sensor
// noise (2/255): a pan and a zoom about the centre.
struct KnownMotion {
  const char* name;
  std::vector<Image> clip;
  std::function<void(double, double, double*, double*)> next;
};

std::vector<KnownMotion> known_motions() {
  const int w = 128, h = 96, n = 30;
  const double vx = 1.5, vy = 0.5, z = 1.01, cx = w / 2.0, cy = h / 2.0;
  KnownMotion pan{"pan", {}, [=](double x, double y, double* a, double* b) { *a = x + vx, *b = y + vy; }};
  KnownMotion zoom{"zoom", {}, [=](double x, double y, double* a, double* b) {
                     *a = cx + (x - cx) * z, *b = cy + (y - cy) * z;
                   }};
  for (int t = 0; t < n; ++t) {
    pan.clip.push_back(spots_frame(w, h, t, [&](double x, double y, int k, double* u, double* v) {
      *u = x - k * vx, *v = y - k * vy;
    }, 2 / 255.0));
    zoom.clip.push_back(spots_frame(w, h, t, [&](double x, double y, int k, double* u, double* v) {
      const double s = std::pow(z, -k);
      *u = cx + (x - cx) * s, *v = cy + (y - cy) * s;
    }, 2 / 255.0));
  }
  return {pan, zoom};
}

// Output frame t+1, moved back by the true flow, against output frame t:
// ≥ 35 dB (the frames where the element is whole, 12 px from the borders).
TEST(VideoSimplify, FollowsTheMotion) {
  for (const KnownMotion& m : known_motions()) {
    auto out = simplify_video(m.clip);
    ASSERT_TRUE(out) << out.error().message;
    const double db = psnr(motion_compensated_mse(*out, m.next, 9, 12));
    EXPECT_GE(db, 35) << m.name;
  }
}

// Flicker (§3, Fig. 1.4b): the motion-compensated mean squared change of
// the output is at least 3× below the per-frame 2D filter's with the same
// disk.
TEST(VideoSimplify, FlickersLessThanThePerFrameFilter) {
  VideoSimplifyOptions flat;
  flat.frames = 1;
  for (const KnownMotion& m : known_motions()) {
    auto out = simplify_video(m.clip), per_frame = simplify_video(m.clip, flat);
    ASSERT_TRUE(out && per_frame);
    const double a = motion_compensated_mse(*out, m.next, 9, 12), b = motion_compensated_mse(*per_frame, m.next, 9, 12);
    EXPECT_LE(3 * a, b) << m.name << ": 3D " << a << ", per frame " << b;
  }
}

// Occlusion (§3): a dark square crossing a static background at 3 px a
// frame. Pixels it uncovered k = 9 or more frames ago, 12 px (4 radii: the
// four passes' reach) or more from it now, match the background's own
// simplification within 3/255. The measure sees a ghost: a clip whose
// square leaves a dark trail 12 frames long fails it.
TEST(VideoSimplify, LeavesNoGhostBehindAnOccluder) {
  const int w = 160, h = 80, n = 36, side = 30, y0 = 25;
  std::vector<Image> bg, occ, trail;
  auto paint = [&](Image& f, int x0) {
    for (int y = y0; y < y0 + side; ++y)
      for (int x = std::max(0, x0); x < std::min(w, x0 + side); ++x)
        for (int c = 0; c < 3; ++c) f.pixel(y, x)[c] = 0.05f;
  };
  for (int t = 0; t < n; ++t) {
    bg.push_back(spots_frame(w, h, 0, [](double x, double y, int, double* u, double* v) { *u = x, *v = y; }, 0));
    occ.push_back(bg.back());
    paint(occ.back(), 5 + 3 * t);
    trail.push_back(occ.back());
    for (int k = 1; k <= 12 && k <= t; ++k) paint(trail.back(), 5 + 3 * (t - k));
  }
  auto ref = simplify_video(bg), got = simplify_video(occ), ghost = simplify_video(trail);
  ASSERT_TRUE(ref && got && ghost);
  auto worst = [&](const std::vector<Image>& out) {
    double e = 0;
    long count = 0;
    std::vector<int> last(std::size_t(w) * h, -1000);
    for (int t = 0; t < n; ++t) {
      const int x0 = 5 + 3 * t;
      for (int y = y0; y < y0 + side; ++y)
        for (int x = std::max(0, x0); x < std::min(w, x0 + side); ++x) last[std::size_t(y) * w + x] = t;
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const int l = last[std::size_t(y) * w + x];
          const int dx = std::max({x0 - x, x - (x0 + side - 1), 0}), dy = std::max({y0 - y, y - (y0 + side - 1), 0});
          if (l < 0 || t - l < 9 || std::max(dx, dy) < 12) continue;
          ++count;
          for (int c = 0; c < 3; ++c) e = std::max(e, 255.0 * std::abs(out[t].pixel(y, x)[c] - (*ref)[t].pixel(y, x)[c]));
        }
    }
    EXPECT_GT(count, 10000);
    return e;
  };
  EXPECT_LE(worst(*got), 3.0);
  EXPECT_GT(worst(*ghost), 30.0);
}

TEST(VideoSimplify, RejectsBadInput) {
  VideoSimplifyOptions o;
  o.size = 6;
  EXPECT_FALSE(VideoSimplifier::create(10, 10, o));
  o.size = 7, o.frames = 0;
  EXPECT_FALSE(VideoSimplifier::create(10, 10, o));
  o.frames = 9, o.threshold = 0;
  EXPECT_FALSE(VideoSimplifier::create(10, 10, o));
  EXPECT_FALSE(VideoSimplifier::create(0, 10, {}));
  auto s = VideoSimplifier::create(10, 10, {});
  ASSERT_TRUE(s);
  std::vector<Image> out;
  auto st = s->push(pan_frame(12, 10, 0, 0, 0, 0, 1), &out);
  ASSERT_FALSE(st);
  EXPECT_NE(st.error().message.find("12x10"), std::string::npos) << st.error().message;
  EXPECT_FALSE(simplify_video({}, {}));
}

}  // namespace
}  // namespace dcurves::video
