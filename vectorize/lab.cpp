// SPDX-License-Identifier: GPL-3.0-or-later
#include "lab.h"

#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include <cmath>

namespace dcurves::vectorize_detail {

namespace {

// IEC 61966-2-1 sRGB transfer functions.
double eotf(double v) {
  const double a = std::fabs(v);
  const double l = a <= 0.04045 ? a / 12.92 : std::pow((a + 0.055) / 1.055, 2.4);
  return std::copysign(l, v);
}
double oetf(double v) {
  const double a = std::fabs(v);
  const double e = a <= 0.0031308 ? a * 12.92 : 1.055 * std::pow(a, 1 / 2.4) - 0.055;
  return std::copysign(e, v);
}

// D65 reference white (CIE 1931 2°), Y = 1.
constexpr double kXn = 0.95047, kYn = 1.0, kZn = 1.08883;
constexpr double kEps = 216.0 / 24389.0, kKappa = 24389.0 / 27.0;

double f(double t) { return t > kEps ? std::cbrt(t) : (kKappa * t + 16) / 116; }
double finv(double t) {
  const double t3 = t * t * t;
  return t3 > kEps ? t3 : (116 * t - 16) / kKappa;
}

// Linear sRGB → XYZ (IEC 61966-2-1, D65), glm column-major; XYZ → linear
// sRGB is its exact inverse, so that the round trip is exact.
const glm::dmat3 kToXyz = glm::transpose(glm::dmat3(0.4124564, 0.3575761, 0.1804375,  //
                                                    0.2126729, 0.7151522, 0.0721750,  //
                                                    0.0193339, 0.1191920, 0.9503041));
const glm::dmat3 kToRgb = glm::inverse(kToXyz);

}  // namespace

glm::dvec3 srgb_to_lab(const glm::dvec3& c) {
  const glm::dvec3 xyz = kToXyz * glm::dvec3(eotf(c.r), eotf(c.g), eotf(c.b));
  const double fx = f(xyz.x / kXn), fy = f(xyz.y / kYn), fz = f(xyz.z / kZn);
  return {116 * fy - 16, 500 * (fx - fy), 200 * (fy - fz)};
}

glm::dvec3 lab_to_srgb(const glm::dvec3& lab) {
  const double fy = (lab.x + 16) / 116, fx = fy + lab.y / 500, fz = fy - lab.z / 200;
  const glm::dvec3 rgb = kToRgb * glm::dvec3(kXn * finv(fx), kYn * finv(fy), kZn * finv(fz));
  return {oetf(rgb.r), oetf(rgb.g), oetf(rgb.b)};
}

}  // namespace dcurves::vectorize_detail
