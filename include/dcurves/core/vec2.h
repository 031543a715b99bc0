// SPDX-License-Identifier: GPL-3.0-or-later
// The 2D point/vector type of every module: double precision, canvas pixels
// unless a function says otherwise (GLM; header-only).
#pragma once

#include <glm/vec2.hpp>

namespace dcurves {

using Vec2 = glm::dvec2;

}  // namespace dcurves
