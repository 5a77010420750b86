#pragma once
// The clamp of a total-Lagrangian body as a Dirichlet boundary on the clamp's face. A clamped
// particle takes the odd mirror image of the free body's displacement, u_g = -u(x_m), with x_m
// its reflection across the clamp face, so that the displacement interpolated across the face
// vanishes on the face itself (the antisymmetric ghost of a no-slip wall). Holding the clamped
// particles at u = 0 instead puts the zero at the last clamped lattice line, half a spacing
// inside the clamp: the plate is longer by dx/2 (period +1%, sag +2% at H/dx = 10).
#include <optional>

#include "mitralsph/core/types.hpp"
#include "mitralsph/scene/scene.hpp"

namespace mitralsph {

// Reflection of x (inside `clamp`) across the nearest face of the clamp whose image is free
// material of `body` (inside body, outside clamp); nullopt when no face has one (deep inside
// the clamp, or at a face that borders no material). Faces: a rectangle's four sides, a
// polygon's edges (reflected where the foot of x lies on the edge), a circle's circumference.
std::optional<Vec2> clampMirrorPoint(const Shape& clamp, const Shape& body, const Vec2& x);

}  // namespace mitralsph
