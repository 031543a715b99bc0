// SPDX-License-Identifier: GPL-3.0-or-later
// Pigment and paper textures and the pigment compositing of the video
// watercolor (include/dcurves/convert/watercolor.h; thesis Part III ch. 4 §1).
#include <dcurves/convert/watercolor.h>

#include "watercolor_parts.h"

#include <opencv2/core.hpp>

#include <cmath>
#include <string>

namespace dcurves {

namespace watercolor {

void standardize(GreyTexture& T) {
  double s = 0, s2 = 0;
  for (float v : T.v) s += v;
  const double mean = T.v.empty() ? 0 : s / double(T.v.size());
  for (float v : T.v) s2 += (v - mean) * (v - mean);
  const double rms = T.v.empty() ? 0 : std::sqrt(s2 / double(T.v.size()));
  const double k = rms > 1e-12 ? 1 / rms : 0;
  for (float& v : T.v) v = float((v - mean) * k);
}

GreyTexture autocorrelation(const GreyTexture& T) {
  cv::Mat t(T.height, T.width, CV_32F, const_cast<float*>(T.v.data())), spec, power, r;
  cv::dft(t, spec, cv::DFT_COMPLEX_OUTPUT);
  cv::mulSpectrums(spec, spec, power, 0, /*conjB=*/true);
  cv::idft(power, r, cv::DFT_REAL_OUTPUT);
  GreyTexture out{T.width, T.height, std::vector<float>(std::size_t(T.width) * T.height)};
  const float r0 = r.at<float>(0, 0);
  for (int y = 0; y < T.height; ++y)
    for (int x = 0; x < T.width; ++x)
      out.v[std::size_t(y) * T.width + x] = r0 > 0 ? r.at<float>(y, x) / r0 : (x == 0 && y == 0 ? 1.f : 0.f);
  return out;
}

std::vector<float> bilinear_inv_std(const GreyTexture& rho) {
  auto r = [&](int dx, int dy) {
    const int x = (dx + rho.width) % rho.width, y = (dy + rho.height) % rho.height;
    return double(rho.v[std::size_t(y) * rho.width + x]);
  };
  std::vector<float> table(17 * 17);
  for (int j = 0; j <= 16; ++j)
    for (int i = 0; i <= 16; ++i) {
      const double fx = i / 16.0, fy = j / 16.0;
      const int cx[4] = {0, 1, 0, 1}, cy[4] = {0, 0, 1, 1};
      const double w[4] = {(1 - fx) * (1 - fy), fx * (1 - fy), (1 - fx) * fy, fx * fy};
      double v = 0;
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) v += w[a] * w[b] * r(cx[a] - cx[b], cy[a] - cy[b]);
      table[std::size_t(j) * 17 + i] = float(1 / std::sqrt(std::max(v, 1e-6)));
    }
  return table;
}

GreyTexture mirrored_texture(const GreyTexture& T) {
  GreyTexture out{T.width, T.height, std::vector<float>(T.v.size())};
  for (int y = 0; y < T.height; ++y)
    for (int x = 0; x < T.width; ++x) {
      const int sx = (T.width - 1 - x + T.width / 2) % T.width;
      const int sy = (T.height - 1 - y + T.height / 2) % T.height;
      out.v[std::size_t(y) * T.width + x] = T.v[std::size_t(sy) * T.width + sx];
    }
  return out;
}

}  // namespace watercolor

namespace {

std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

double fade(double t) { return t * t * t * (t * (t * 6 - 15) + 10); }

// One octave: period P cells of `cell` texels, gradients hashed from (seed, i, j).
void add_octave(std::vector<float>& v, int size, double cell, int P, double amp, std::uint64_t seed) {
  std::vector<double> gx(std::size_t(P) * P), gy(gx.size());
  for (int j = 0; j < P; ++j)
    for (int i = 0; i < P; ++i) {
      const std::uint64_t h = splitmix(seed ^ splitmix(std::uint64_t(j) * std::uint64_t(P) + std::uint64_t(i)));
      const double a = double(h >> 11) * (6.283185307179586 / 9007199254740992.0);
      gx[std::size_t(j) * P + i] = std::cos(a);
      gy[std::size_t(j) * P + i] = std::sin(a);
    }
  for (int y = 0; y < size; ++y) {
    const double fy = (y + 0.5) / cell;
    const int j0 = int(std::floor(fy)) % P, j1 = (j0 + 1) % P;
    const double ty = fy - std::floor(fy), wy = fade(ty);
    for (int x = 0; x < size; ++x) {
      const double fx = (x + 0.5) / cell;
      const int i0 = int(std::floor(fx)) % P, i1 = (i0 + 1) % P;
      const double tx = fx - std::floor(fx), wx = fade(tx);
      auto dot = [&](int i, int j, double dx, double dy) {
        const std::size_t k = std::size_t(j) * P + i;
        return gx[k] * dx + gy[k] * dy;
      };
      const double n00 = dot(i0, j0, tx, ty), n10 = dot(i1, j0, tx - 1, ty);
      const double n01 = dot(i0, j1, tx, ty - 1), n11 = dot(i1, j1, tx - 1, ty - 1);
      const double a = n00 + wx * (n10 - n00), b = n01 + wx * (n11 - n01);
      v[std::size_t(y) * size + x] += float(amp * (a + wy * (b - a)));
    }
  }
}

GreyTexture mix(const GreyTexture& a, double wa, const GreyTexture& b, double wb) {
  GreyTexture out{a.width, a.height, std::vector<float>(a.v.size())};
  for (std::size_t k = 0; k < a.v.size(); ++k) out.v[k] = float(wa * a.v[k] + wb * b.v[k]);
  watercolor::standardize(out);
  return out;
}

}  // namespace

Result<GreyTexture> gradient_noise(int size, int cell, int octaves, double gain, std::uint64_t seed) {
  if (size < 2 || cell < 2 || size % cell != 0 || octaves < 1 || size > 16384 || !std::isfinite(gain))
    return make_error(ErrorCode::Argument, "gradient_noise: size " + std::to_string(size) + ", cell " +
                                               std::to_string(cell) + ", octaves " + std::to_string(octaves) +
                                               " (size a multiple of cell >= 2, octaves >= 1)");
  GreyTexture T{size, size, std::vector<float>(std::size_t(size) * size, 0.f)};
  double c = cell, amp = 1;
  for (int o = 0; o < octaves && c >= 1; ++o, c /= 2, amp *= gain) {
    const double cells = size / c;
    if (std::abs(cells - std::round(cells)) > 1e-9) break;  // the octave would not tile
    add_octave(T.v, size, c, int(std::round(cells)), amp, splitmix(seed + 0x51ED27u * std::uint64_t(o + 1)));
  }
  watercolor::standardize(T);
  return T;
}

GreyTexture pigment_texture(std::uint64_t seed) {
  const GreyTexture turbulence = *gradient_noise(512, 128, 4, 0.5, splitmix(seed * 4 + 1));
  const GreyTexture grain = *gradient_noise(512, 4, 2, 0.5, splitmix(seed * 4 + 2));
  return mix(turbulence, 0.8, grain, 0.6);
}

GreyTexture paper_texture(std::uint64_t seed) {
  const GreyTexture fine = *gradient_noise(512, 8, 3, 0.6, splitmix(seed * 4 + 3));
  const GreyTexture coarse = *gradient_noise(512, 32, 1, 0.5, splitmix(seed * 4 + 4));
  return mix(fine, 1.0, coarse, 0.4);
}

Result<GreyTexture> periodic_texture(const Image& image) {
  const int W = image.width, H = image.height;
  if (W < 2 || H < 2 || image.rgb.size() != std::size_t(W) * H * 3)
    return make_error(ErrorCode::Argument, "a texture needs at least 2x2 pixels");
  cv::Mat u(H, W, CV_32F);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const float* p = image.pixel(y, x);
      u.at<float>(y, x) = 0.2126f * p[0] + 0.7152f * p[1] + 0.0722f * p[2];
    }
  // Moisan's boundary image v: the jumps across opposite borders.
  cv::Mat v = cv::Mat::zeros(H, W, CV_32F);
  for (int x = 0; x < W; ++x) {
    const float d = u.at<float>(H - 1, x) - u.at<float>(0, x);
    v.at<float>(0, x) += d;
    v.at<float>(H - 1, x) -= d;
  }
  for (int y = 0; y < H; ++y) {
    const float d = u.at<float>(y, W - 1) - u.at<float>(y, 0);
    v.at<float>(y, 0) += d;
    v.at<float>(y, W - 1) -= d;
  }
  // ŝ(q, r) = v̂(q, r) / (2cos(2πq/W) + 2cos(2πr/H) − 4), ŝ(0, 0) = 0.
  cv::Mat spec;
  cv::dft(v, spec, cv::DFT_COMPLEX_OUTPUT);
  for (int r = 0; r < H; ++r)
    for (int q = 0; q < W; ++q) {
      cv::Vec2f& z = spec.at<cv::Vec2f>(r, q);
      const double den = 2 * std::cos(2 * M_PI * q / W) + 2 * std::cos(2 * M_PI * r / H) - 4;
      z = (q == 0 && r == 0) ? cv::Vec2f(0, 0) : cv::Vec2f(float(z[0] / den), float(z[1] / den));
    }
  cv::Mat s;
  cv::idft(spec, s, cv::DFT_REAL_OUTPUT | cv::DFT_SCALE);
  GreyTexture T{W, H, std::vector<float>(std::size_t(W) * H)};
  double lo = 1e30, hi = -1e30;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const float p = u.at<float>(y, x) - s.at<float>(y, x);
      T.v[std::size_t(y) * W + x] = p;
      lo = std::min(lo, double(p));
      hi = std::max(hi, double(p));
    }
  if (!(hi - lo > 1e-6)) return make_error(ErrorCode::Argument, "the texture is constant");
  watercolor::standardize(T);
  return T;
}

Status composite_pigment(Image& image, const std::vector<float>& density) {
  const std::size_t n = std::size_t(image.width) * image.height;
  if (density.size() != n || image.rgb.size() != 3 * n)
    return make_error(ErrorCode::Argument, "composite_pigment: " + std::to_string(density.size()) +
                                               " densities for " + std::to_string(n) + " pixels");
  for (std::size_t k = 0; k < n; ++k) {
    const float d = std::min(2.f, std::max(0.f, density[k])) - 1.f;
    float* c = image.rgb.data() + 3 * k;
    for (int ch = 0; ch < 3; ++ch) c[ch] = c[ch] * (1.f - (1.f - c[ch]) * d);
  }
  return Ok{};
}

}  // namespace dcurves
