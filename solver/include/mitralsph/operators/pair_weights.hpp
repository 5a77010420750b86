#pragma once
// Pair weights of the second-derivative operators (viscous term, pressure Laplacian), with
// the densities of a pair whose particles may belong to different materials (fluid and a
// body of another density).
//
// The paper writes both with the Cummins-Rudman mean (rho_a + rho_b)^2 / 4 where Morris et
// al. (1997) write rho_a rho_b (Eqs. 13, 14). At equal densities they are the same; across a
// density jump only the product is consistent with what the step applies:
// - viscous: the pair's force m_a T_ab = V_a V_b (mu_a + mu_b) F r^2 / (r^2 + eta^2) (u_a - u_b)
//   does not depend on the densities, as a viscous fluid's traction on a wall does not. With
//   the mean, a body 16x as dense as the fluid felt 0.22x the fluid's drag.
// - Laplacian: the projection corrects particle a by the difference-form gradient
//   dt sum_b V_b (P_b - P_ref) grad W_ab / rho_a, so the pressure equation's row must weigh
//   P_b by V_b / rho_a too. With the mean, a fluid row beside a body 16x as dense weighed the
//   body's pressures 0.22x of what the correction then applied (and the body's row the
//   fluid's 4.5x too little): the projection overshot there, and the paper's leaflet at 16x
//   its density blew up at t = 0.014 s at CFL 0.05 (Leaflet.ADenseLeafletOpensWithoutCrossings;
//   tests/bench/README.md, coupling_stability.py).
#include "mitralsph/core/types.hpp"

namespace mitralsph {

// m_b / (rho_a rho_b) r^2 F / (r^2 + eta^2), with r . grad W_ab = F r^2: times (mu_a + mu_b)
// (u_a - u_b) the viscous pair term (Eq. 14's), times 2 (P_a - P_b) the Laplacian's (Eq. 13's
// with 8 / (rho_a + rho_b)^2 = 2 / (rho_a rho_b) at equal densities).
inline Real secondDerivativeWeight(Real m_b, Real rho_a, Real rho_b, Real F, Real r2, Real eta2) {
  return m_b * F * r2 / (rho_a * rho_b * (r2 + eta2));
}

}  // namespace mitralsph
