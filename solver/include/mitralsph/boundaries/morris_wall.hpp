#pragma once
// No-slip walls by Morris, Fox & Zhu (1997), paper Eq. 28: for a fluid particle a at distance
// d_a from the wall surface and a wall particle b at depth d_b, the wall particle takes the
// velocity extrapolated across the surface, u_b = u_w - (d_b / d_a)(u_a - u_w), so that
// u_a - u_b = beta (u_a - u_w) with beta = 1 + d_b / d_a.
//
// Morris et al. cap beta at 1.5 to keep it finite as d_a -> 0. On a lattice whose first fluid
// row sits half a spacing from the surface, that cap already binds for the first wall layer
// (beta = 2) and weakens the wall's shear: the measured Poiseuille error doubled. We bound
// d_a from below by half a particle spacing instead, which leaves the exact linear
// extrapolation wherever the fluid keeps its spacing from the wall and still bounds beta.
#include <algorithm>

#include "mitralsph/core/types.hpp"

namespace mitralsph {

// The fluid particle's distance from the wall surface, measured along the wall particle's
// inward normal: d_a = (x_a - x_b) . n_b - d_b.
inline Real morrisFluidDistance(const Vec2& xa, const Vec2& xb, const Vec2& nb, Real db) {
  return (xa - xb).dot(nb) - db;
}

// The velocity difference u_a - u_b that the viscous term sees across the wall.
// `da_min` is the lower bound on d_a (half the particle spacing).
inline Vec2 morrisVelocityDifference(const Vec2& ua, const Vec2& uw, Real da, Real db,
                                     Real da_min) {
  return (1 + db / std::max(da, da_min)) * (ua - uw);
}

// The extrapolated wall-particle velocity itself (for tests and output).
inline Vec2 morrisWallVelocity(const Vec2& ua, const Vec2& uw, Real da, Real db, Real da_min) {
  return ua - morrisVelocityDifference(ua, uw, da, db, da_min);
}

}  // namespace mitralsph
