// SPDX-License-Identifier: GPL-3.0-or-later
// Measures of the dynamic solid textures shared by their tests and
// bench/quality_stylize3d.cpp (thesis Part III ch. 5 §2.4).
#pragma once

#include <dcurves/scene/gbuffer.h>

#include <glm/vec4.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace dcurves::testing {

// The RMS frequency of a texture image d (cycles per pixel) over pixel pairs
// inside one object: √(E|∇d|²) / (2π·σ_d), Rice's formula for the dominant
// frequency of a stationary random texture, σ_d² the texture's own variance
// at each pixel (`variance`, Stylizer::texture_image) — the sample variance
// of a small object that shows less than a period would be too small. Pairs
// across an occlusion (depths differing by > 2 %) are left out. 0 with too
// few pixels.
inline double rms_frequency(const scene::GBuffer& g, const std::vector<float>& d, const std::vector<float>& variance) {
  const int W = g.width, H = g.height;
  double s = 0, gx = 0, gy = 0;
  long n = 0, nx = 0, ny = 0;
  const auto same = [&](std::size_t a, std::size_t b) {
    return g.object[a] >= 0 && g.object[a] == g.object[b] && std::fabs(g.depth[a] - g.depth[b]) < 0.02f * g.depth[a];
  };
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const std::size_t k = std::size_t(y) * W + x;
      if (g.object[k] < 0) continue;
      s += variance[k], ++n;
      if (x + 1 < W && same(k, k + 1)) gx += double(d[k + 1] - d[k]) * (d[k + 1] - d[k]), ++nx;
      if (y + 1 < H && same(k, k + W)) gy += double(d[k + W] - d[k]) * (d[k + W] - d[k]), ++ny;
    }
  if (n < 100 || nx < 50 || ny < 50) return 0;
  const double var = s / n;
  return std::sqrt(gx / nx + gy / ny) / (2 * M_PI * std::sqrt(std::max(var, 1e-12)));
}

// Bilinear lookup of image a (W×H) at screen position (x, y), pixel centres at +½.
inline float bilinear_at(const std::vector<float>& a, int W, int H, float x, float y) {
  const float u = x - 0.5f, v = y - 0.5f;
  const int i = int(std::floor(u)), j = int(std::floor(v));
  const float fu = u - float(i), fv = v - float(j);
  const auto at = [&](int xx, int yy) {
    xx = std::clamp(xx, 0, W - 1), yy = std::clamp(yy, 0, H - 1);
    return a[std::size_t(yy) * W + xx];
  };
  return (1 - fv) * ((1 - fu) * at(i, j) + fu * at(i + 1, j)) + fv * ((1 - fu) * at(i, j + 1) + fu * at(i + 1, j + 1));
}

// Frame t+1 against frame t moved by the exact screen motion: for each
// pixel of `next` (G-buffer gn, values an), its object point is placed in
// the world by the scene's model matrices `models_prev` of frame t and
// projected with frame t's camera; where the four pixels around that
// position in frame t (gp) show the same object at that depth (±1 %), the
// squared difference to frame t's values ap there (bilinear) is summed.
// Calls f(k, x, y) for each such pixel k with its frame-t position.
// Returns the mean squared error (0 and *count = 0 with no such pixel).
template <class F>
double moved_mse(const scene::GBuffer& gn, const std::vector<float>& an, const scene::GBuffer& gp,
                 const std::vector<float>& ap, const std::vector<glm::mat4>& models_prev,
                 const scene::Camera& cam_prev, long* count, F&& f) {
  const int W = gn.width, H = gn.height;
  double se = 0;
  long n = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const std::size_t k = std::size_t(y) * W + x;
      const int ob = gn.object[k];
      if (ob < 0) continue;
      const glm::vec3 world = glm::vec3(models_prev[std::size_t(ob)] * glm::vec4(gn.texcoord[k], 1.0f));
      const scene::Projected p = scene::project(cam_prev, W, H, world);
      const int i0 = int(std::floor(p.x - 0.5f)), j0 = int(std::floor(p.y - 0.5f));
      if (!(p.z_cam > 0) || i0 < 0 || j0 < 0 || i0 + 1 >= W || j0 + 1 >= H) continue;
      bool vis = true;
      for (int dj = 0; dj < 2 && vis; ++dj)
        for (int di = 0; di < 2; ++di) {
          const std::size_t q = std::size_t(j0 + dj) * W + i0 + di;
          if (gp.object[q] != ob || std::fabs(gp.depth[q] - p.z_cam) > 0.01f * p.z_cam) {
            vis = false;
            break;
          }
        }
      if (!vis) continue;
      const float e = an[k] - bilinear_at(ap, W, H, p.x, p.y);
      se += double(e) * e;
      f(k, p.x, p.y);
      ++n;
    }
  *count = n;
  return n ? se / double(n) : 0.0;
}

}  // namespace dcurves::testing
