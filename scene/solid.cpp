// SPDX-License-Identifier: GPL-3.0-or-later
// Solid textures and the dynamic solid texture (thesis Part III ch. 5 §2;
// contract in include/dcurves/scene/solid.h).
#include <dcurves/scene/solid.h>

#include <dcurves/core/image.h>
#include <dcurves/image/frames.h>

#include "solid_sample.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

namespace dcurves::scene {
namespace {

bool power_of_two(int n) { return n > 0 && (n & (n - 1)) == 0; }

std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Perlin's improved noise gradients (the 12 cube-edge directions).
constexpr float kGrad[12][3] = {{1, 1, 0}, {-1, 1, 0}, {1, -1, 0}, {-1, -1, 0}, {1, 0, 1}, {-1, 0, 1},
                                {1, 0, -1}, {-1, 0, -1}, {0, 1, 1}, {0, -1, 1}, {0, 1, -1}, {0, -1, -1}};

float fade(float t) { return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f); }

// One octave of periodic gradient noise at point (x, y, z) in cells, period P cells.
float perlin(float x, float y, float z, int period, std::uint64_t seed) {
  const int xi = int(std::floor(x)), yi = int(std::floor(y)), zi = int(std::floor(z));
  const float fx = x - float(xi), fy = y - float(yi), fz = z - float(zi);
  const auto grad = [&](int i, int j, int k, float dx, float dy, float dz) {
    const auto w = [period](int a) { return std::uint64_t(((a % period) + period) % period); };
    const std::uint64_t h = splitmix(seed ^ splitmix(w(i) + 1024 * (w(j) + 1024 * w(k))));
    const float* g = kGrad[h % 12];
    return g[0] * dx + g[1] * dy + g[2] * dz;
  };
  const float u = fade(fx), v = fade(fy), w = fade(fz);
  float c[2][2][2];
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      for (int d = 0; d < 2; ++d) c[a][b][d] = grad(xi + a, yi + b, zi + d, fx - a, fy - b, fz - d);
  const auto lerp = [](float a, float b, float t) { return a + t * (b - a); };
  const float x00 = lerp(c[0][0][0], c[1][0][0], u), x10 = lerp(c[0][1][0], c[1][1][0], u);
  const float x01 = lerp(c[0][0][1], c[1][0][1], u), x11 = lerp(c[0][1][1], c[1][1][1], u);
  return lerp(lerp(x00, x10, v), lerp(x01, x11, v), w);
}

SolidTexture blank(int size) {
  SolidTexture t;
  t.size = size;
  t.v.assign(std::size_t(size) * size * size, 0.0f);
  return t;
}

template <class F>
void fill(SolidTexture& t, F&& f) {
  const int n = t.size;
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x)
        t.v[(std::size_t(z) * n + y) * n + x] = f((x + 0.5f) / n, (y + 0.5f) / n, (z + 0.5f) / n);
}

}  // namespace

float SolidTexture::sample(const glm::vec3& q) const { return detail::trilinear(*this, q.x, q.y, q.z); }

void standardize(SolidTexture& t) {
  if (t.v.empty()) return;
  double s = 0, s2 = 0;
  for (float x : t.v) s += x;
  const double mean = s / double(t.v.size());
  for (float x : t.v) s2 += (x - mean) * (x - mean);
  const double sd = std::sqrt(s2 / double(t.v.size()));
  for (float& x : t.v) x = sd > 1e-12 ? float((x - mean) / sd) : 0.0f;
}

Result<SolidTexture> solid_noise(int size, int cell, int octaves, double gain, std::uint64_t seed) {
  if (!power_of_two(size) || size < 4 || size > 512 || cell < 1 || size % cell != 0 || octaves < 1 ||
      octaves > 16 || (cell >> (octaves - 1)) < 1)
    return make_error(ErrorCode::Argument, "solid_noise: size " + std::to_string(size) + ", cell " +
                                               std::to_string(cell) + ", octaves " + std::to_string(octaves) +
                                               ": size must be a power of two in [4, 512], cell divide it and "
                                               "cell/2^(octaves-1) be at least 1");
  SolidTexture t = blank(size);
  double amp = 1.0;
  for (int o = 0; o < octaves; ++o, amp *= gain) {
    const int c = cell >> o;
    const int period = size / c;
    const std::uint64_t s = splitmix(seed * 131 + std::uint64_t(o));
    const float a = float(amp);
    fill(t, [&, prev = t.v.begin()](float x, float y, float z) mutable {
      const float v = *prev + a * perlin(x * period, y * period, z * period, period, s);
      ++prev;
      return v;
    });
  }
  standardize(t);
  return t;
}

SolidTexture solid_hatching(int size, int lines) {
  SolidTexture t = blank(size);
  const auto saw = [](float u) { return 1.0f - 2.0f * std::fabs(u - std::round(u)); };  // 1 on a plane
  fill(t, [&](float x, float y, float z) {
    const float h1 = saw((x + y + z) * float(lines));
    const float h2 = saw((x - y) * float(lines));
    return std::max(h1, 0.5f * h2);
  });
  return t;
}

SolidTexture solid_stipple(int size, int dots, std::uint64_t seed) {
  // One jittered point per cell of the dots³ grid.
  std::vector<glm::vec3> pts(std::size_t(dots) * dots * dots);
  std::mt19937_64 rng(splitmix(seed));
  std::uniform_real_distribution<float> u(0.15f, 0.85f);
  for (auto& p : pts) p = glm::vec3(u(rng), u(rng), u(rng));
  SolidTexture t = blank(size);
  const float cell = 1.0f / float(dots);
  fill(t, [&](float x, float y, float z) {
    const int cx = int(x * dots), cy = int(y * dots), cz = int(z * dots);
    float best = 1e9f;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int ix = cx + dx, iy = cy + dy, iz = cz + dz;
          const auto w = [dots](int a) { return ((a % dots) + dots) % dots; };
          const glm::vec3& o = pts[(std::size_t(w(iz)) * dots + w(iy)) * dots + w(ix)];
          const float px = (float(ix) + o.x) * cell, py = (float(iy) + o.y) * cell, pz = (float(iz) + o.z) * cell;
          best = std::min(best, (px - x) * (px - x) + (py - y) * (py - y) + (pz - z) * (pz - z));
        }
    return std::max(0.0f, 1.0f - std::sqrt(best) / cell);
  });
  return t;
}

SolidTexture solid_checker(int size, int checks) {
  SolidTexture t = blank(size);
  fill(t, [&](float x, float y, float z) {
    const int s = int(x * checks) + int(y * checks) + int(z * checks);
    return float(s & 1);
  });
  return t;
}

Result<SolidTexture> read_solid_texture(const std::string& pattern) {
  auto reader = FrameReader::open(pattern);
  if (!reader) return reader.error();
  const FrameInfo& info = reader->info();
  const int n = info.width;
  if (info.width != info.height || !power_of_two(n) || n < 4 || n > 512)
    return make_error(ErrorCode::Invalid, "solid texture slices must be square with a power-of-two side "
                                          "from 4 to 512, not " + std::to_string(info.width) + "x" +
                                          std::to_string(info.height), pattern);
  SolidTexture t = blank(n);
  Image slice;
  int z = 0;
  for (;;) {
    auto got = reader->read(&slice);
    if (!got) return got.error();
    if (!*got) break;
    if (z >= n)
      return make_error(ErrorCode::Invalid, "a solid texture of " + std::to_string(n) + "x" + std::to_string(n) +
                                                " slices needs " + std::to_string(n) + " of them, not more", pattern);
    for (std::size_t i = 0; i < std::size_t(n) * n; ++i) {
      const float* c = slice.rgb.data() + 3 * i;
      t.v[std::size_t(z) * n * n + i] = 0.2126f * c[0] + 0.7152f * c[1] + 0.0722f * c[2];
    }
    ++z;
  }
  if (z != n)
    return make_error(ErrorCode::Invalid, "a solid texture of " + std::to_string(n) + "x" + std::to_string(n) +
                                              " slices needs " + std::to_string(n) + " of them, not " +
                                              std::to_string(z), pattern);
  return t;
}

float dynamic_sample(const SolidTexture& t, const glm::vec3& q, float z, Mapping mapping) {
  return detail::dynamic(t, q, mapping == Mapping::Fixed ? detail::fixed_cycle() : zoom_cycle(z));
}

float Equalizer::operator()(float d) const {
  const int n = int(cdf.size());
  if (n < 2 || !(hi > lo)) return 0.5f;
  const float x = (d - lo) / (hi - lo) * float(n - 1);
  if (!(x > 0.0f)) return cdf.front();
  if (x >= float(n - 1)) return cdf.back();
  const int i = int(x);
  return cdf[i] + (x - float(i)) * (cdf[i + 1] - cdf[i]);
}

Equalizer equalizer(const SolidTexture& t, Mapping mapping, int samples, std::uint64_t seed) {
  std::mt19937_64 rng(splitmix(seed));
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> d(std::size_t(std::max(samples, 16)));
  for (float& x : d) {
    const glm::vec3 q(u(rng) * 8.0f, u(rng) * 8.0f, u(rng) * 8.0f);
    x = dynamic_sample(t, q, std::exp2(u(rng)), mapping);
  }
  std::sort(d.begin(), d.end());
  Equalizer e;
  e.lo = d.front();
  e.hi = d.back();
  const int n = 1024;
  e.cdf.resize(n);
  for (int b = 0; b < n; ++b) {
    const float v = e.lo + (e.hi - e.lo) * float(b) / float(n - 1);
    e.cdf[b] = float(std::lower_bound(d.begin(), d.end(), v) - d.begin()) / float(d.size());
  }
  return e;
}

}  // namespace dcurves::scene
