// SPDX-License-Identifier: GPL-3.0-or-later
// sRGB-encoded RGB ↔ CIE L*a*b* (D65 white, CIE 1976), the space in which
// colour samples are compared (thesis ch. 3 §3.2).
#pragma once

#include <dcurves/export.h>

#include <glm/vec3.hpp>

namespace dcurves::vectorize_detail {

DCURVES_TEST_API glm::dvec3 srgb_to_lab(const glm::dvec3& rgb);
DCURVES_TEST_API glm::dvec3 lab_to_srgb(const glm::dvec3& lab);

}  // namespace dcurves::vectorize_detail
