#pragma once
// Operators of the weakly compressible scheme (schemes/wcsph_scheme.hpp). Pressure comes from
// a linear equation of state, p = c0^2 (rho - rho0) (Monaghan 1994 at low Mach number); the
// density evolves by continuity with delta-SPH diffusion. Loops over particle i only.
#include <vector>

#include "mitralsph/neighbors/neighbor_list.hpp"
#include "mitralsph/particles/particle_set.hpp"

namespace mitralsph {

struct WcsphParams {
  Real rho0 = 1000;
  Real c2 = 1;            // c0^2
  Real mu = 0;            // dynamic viscosity
  Real eta2 = 0;          // (0.1 h)^2 of Morris's viscous term
  Real da_min = 0;        // half a spacing, bounds Morris's wall extrapolation (morris_wall.hpp)
  Real delta_hc0 = 0;     // delta h c0 of the density diffusion
  Vec2 g = Vec2::Zero();  // body force
};

// Fluid pressure from the equation of state (other kinds are left alone).
void fluidPressureFromDensity(ParticleSet& ps, const WcsphParams& wp);

// Pressure and density of wall and inlet-buffer particles, extrapolated from their fluid
// neighbours (Adami, Hu & Adams, J. Comput. Phys. 231, 2012, Eq. 27, static boundary):
//   p_w = (sum_f p_f W_wf + g . sum_f rho_f (x_w - x_f) W_wf) / sum_f W_wf,
// rho_w = rho0 + p_w / c0^2. Such particles without fluid neighbours get p = 0, rho = rho0.
void extrapolateBoundaryPressure(ParticleSet& ps, const NeighborList& nl, const WcsphParams& wp);

// The two rates of the fluid at the neighbour list's geometry, in one pass over the pairs
// (they read the same pair data, and the step is bound by memory traffic):
//   acc_a  = -sum_b m_b (p_a/rho_a^2 + p_b/rho_b^2) grad W_ab          (Monaghan 1992)
//            + Morris et al. 1997 viscous term (as computeViscousAcceleration) + g,
//   drho_a = rho_a sum_b (m_b/rho_b) (u_a - u_b) . grad W_ab            (continuity)
//            + delta h c0 sum_b 2 (rho_a - rho_b) F_ab (m_b/rho_b)      (Molteni & Colagrossi
//              2009 diffusion, the delta-SPH term of Antuono et al. 2010 without the
//              renormalised-gradient correction; between fluid-phase particles only).
// Walls enter continuity with their surface velocity and the viscous term through Morris's
// extrapolated velocity. Non-fluid particles get zero.
// inv_rho: computeInverseDensity of the same state (fluid_operators.hpp).
void computeWcsphRates(const ParticleSet& ps, const NeighborList& nl, const WcsphParams& wp,
                       const std::vector<Real>& inv_rho, std::vector<Vec2>& acc,
                       std::vector<Real>& drho);

}  // namespace mitralsph
