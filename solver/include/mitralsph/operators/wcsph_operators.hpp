#pragma once
// Operators of the weakly compressible scheme (schemes/wcsph_scheme.hpp). Pressure comes from
// a linear equation of state, p = c0^2 (rho - rho0) (Monaghan 1994 at low Mach number); the
// density evolves by continuity with delta-SPH diffusion. Loops over particle i only.
#include <vector>

#include "mitralsph/neighbors/neighbor_list.hpp"
#include "mitralsph/particles/particle_set.hpp"

namespace mitralsph {

struct FluidShield;
struct MidSurface;
struct SolidState;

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

// Pressure of the elastic particles from the same equation of state about their body's rest
// density, p = c0^2 (rho - rho0_s): an incompressible solid (poisson_ratio 0.5) takes its
// bulk response from the fluid's artificial sound speed, K = rho0_s c0^2, as the fluid does
// (its density variations stay at the fluid's ~1%; the shear wave, not this, limits the
// solid's step). `rest`: restDensities (coupling_operators.hpp).
void solidPressureFromDensity(ParticleSet& ps, const WcsphParams& wp,
                              const std::vector<Real>& rest);

// Pressure and density of wall and inlet-buffer particles, extrapolated from their fluid
// neighbours (Adami, Hu & Adams, J. Comput. Phys. 231, 2012, Eq. 27, static boundary):
//   p_w = (sum_f p_f W_wf + g . sum_f rho_f (x_w - x_f) W_wf) / sum_f W_wf,
// rho_w = rho0 + p_w / c0^2. Such particles without fluid neighbours get p = 0, rho = rho0.
// `side` (optional, per real particle: sideOfSurfacesWithRoot of a thin body, leaflet_guard.hpp)
// and `fluid_side` (sideOfSurfaces): a wall particle on one side of a leaflet's root takes its
// pressure from the fluid on its own side only (the pressure jump across the leaflet must not
// leak through the wall under it).
void extrapolateBoundaryPressure(ParticleSet& ps, const NeighborList& nl, const WcsphParams& wp,
                                 const std::vector<signed char>* side = nullptr,
                                 const std::vector<signed char>* fluid_side = nullptr);

// The two rates of the fluid at the neighbour list's geometry, in one pass over the pairs
// (they read the same pair data, and the step is bound by memory traffic):
//   acc_a  = -sum_b m_b (p_a/rho_a^2 + p_b/rho_b^2) grad W_ab          (Monaghan 1992)
//            + Morris et al. 1997 viscous term (as computeViscousAcceleration) + g,
//   drho_a = rho_a sum_b (m_b/rho_b) (u_a - u_b) . grad W_ab            (continuity)
//            + delta h c0 sum_b 2 (rho_a - rho_b) F_ab (m_b/rho_b)      (Molteni & Colagrossi
//              2009 diffusion, the delta-SPH term of Antuono et al. 2010 without the
//              renormalised-gradient correction; between fluid-phase particles only).
// Walls enter continuity with their surface velocity and the viscous term through Morris's
// extrapolated velocity. Elastic particles get the same pressure and continuity sums over all
// their neighbours and the fluid's viscous traction (fluid neighbours only, as ISPH's
// computeViscousAcceleration): their rates without the deviatoric stress, which the solid's
// sub-steps add (SolidSubstepper). Other particles get zero.
// `shield` (given whenever elastic bodies are in the fluid, active or not; leaflet_guard.hpp):
// a fluid particle sees an elastic neighbour with its own pressure (the solid is a wall to it),
// and a pair that reaches through a thin body sees the body there instead, its velocity the
// body's at the surface (continuity, viscosity), its pressure i's own, no density diffusion.
// inv_rho: computeInverseDensity of the same state (fluid_operators.hpp).
void computeWcsphRates(const ParticleSet& ps, const NeighborList& nl, const WcsphParams& wp,
                       const std::vector<Real>& inv_rho, std::vector<Vec2>& acc,
                       std::vector<Real>& drho, const FluidShield* shield = nullptr);

// The reaction of a thin body's shield on the body (momentum conservation): the force the
// fluid's pairs across the body take from it in computeWcsphRates (pressure i's own, viscosity
// with the body's velocity; walls take their own) is a force of the body on the fluid, so the
// body takes it back, shared by the two lattice columns of the surface point nearest each
// fluid particle (by the position along the segment) and within a column by mass. Per real
// particle: the acceleration it adds to an elastic particle (zero elsewhere). Without it the
// shield was a wall that moved with the body but pushed the fluid for free: the energy it
// gave the fluid grew an acoustic mode at the leaflet at a rate ~ c0 / h (WCSPH at the test
// resolution stopped 5 ms after the first pressure wave reached the leaflet, at any c0 and
// with the solid's sub-steps on or off).
void computeShieldReaction(const ParticleSet& ps, const NeighborList& nl, const WcsphParams& wp,
                           const SolidState& solid, const std::vector<MidSurface>& surfaces,
                           const FluidShield& shield, std::vector<Vec2>& accel);

}  // namespace mitralsph
