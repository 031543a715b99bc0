// SPDX-License-Identifier: GPL-3.0-or-later
// Inline trilinear lookups of solid textures and the dynamic texture (private:
// solid.cpp and stylize.cpp; contract in include/dcurves/scene/solid.h).
#pragma once

#include <dcurves/scene/solid.h>

#include <cmath>

namespace dcurves::scene::detail {

// Trilinear, periodic, N a power of two; q in periods (texel centres at (t + ½)/N).
inline float trilinear(const SolidTexture& t, float qx, float qy, float qz) {
  const int n = t.size, m = n - 1;
  const float x = qx * float(n) - 0.5f, y = qy * float(n) - 0.5f, z = qz * float(n) - 0.5f;
  const float fx = std::floor(x), fy = std::floor(y), fz = std::floor(z);
  const float ax = x - fx, ay = y - fy, az = z - fz;
  // Wrap in 64 bits: coordinates far from the origin stay exact modulo N.
  const long long ix = static_cast<long long>(fx), iy = static_cast<long long>(fy),
                  iz = static_cast<long long>(fz);
  const int x0 = int(ix & m), x1 = int((ix + 1) & m);
  const int y0 = int(iy & m), y1 = int((iy + 1) & m);
  const int z0 = int(iz & m), z1 = int((iz + 1) & m);
  const float* v = t.v.data();
  const auto at = [&](int xx, int yy, int zz) { return v[(std::size_t(zz) * n + yy) * n + xx]; };
  const float c00 = at(x0, y0, z0) + ax * (at(x1, y0, z0) - at(x0, y0, z0));
  const float c10 = at(x0, y1, z0) + ax * (at(x1, y1, z0) - at(x0, y1, z0));
  const float c01 = at(x0, y0, z1) + ax * (at(x1, y0, z1) - at(x0, y0, z1));
  const float c11 = at(x0, y1, z1) + ax * (at(x1, y1, z1) - at(x0, y1, z1));
  const float c0 = c00 + ay * (c10 - c00), c1 = c01 + ay * (c11 - c01);
  return c0 + az * (c1 - c0);
}

// D(q, z) of ch. 5 §2.2 for a known zoom cycle.
inline float dynamic(const SolidTexture& t, const glm::vec3& q, const ZoomCycle& c) {
  float sum = 0.0f, rate = c.rate;
  for (int i = 0; i < 4; ++i, rate *= 2.0f) sum += c.alpha[i] * trilinear(t, q.x * rate, q.y * rate, q.z * rate);
  return sum;
}

// The fixed mapping's cycle (k = 0, s = 0): weights 0, ½, ⅓, ⅙.
inline ZoomCycle fixed_cycle() { return zoom_cycle(1.0f); }

}  // namespace dcurves::scene::detail
