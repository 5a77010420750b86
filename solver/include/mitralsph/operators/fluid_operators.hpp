#pragma once
// SPH operators of the fluid. Each writes one output array and loops over particle i only
// (no atomics, deterministic); pair quantities come from the step's neighbour list.
// Only fluid particles get values (and elastic ones where a comment says so: the solid of a
// fluid-structure scene); other kinds get zero (or rho0 for the density).
#include <vector>

#include "mitralsph/neighbors/neighbor_list.hpp"
#include "mitralsph/particles/particle_set.hpp"
#include "mitralsph/scene/scene.hpp"

namespace mitralsph {

struct FluidShield;  // boundaries/leaflet_guard.hpp: fluid pairs that reach through a body

// The operators below take an optional shield: a pair across a thin body sees the body
// (its velocity, i's own pressure) in place of the fluid particle beyond it.

// 1 / rho_b of every particle, images included: the pair loops multiply by it instead of
// dividing per pair (a division per particle instead of one per neighbour; the divider was
// the pair loops' bound).
void computeInverseDensity(const ParticleSet& ps, std::vector<Real>& inv_rho);

// Summation density rho_a = sum_b m_b W_ab (paper Eq. 9 with F = rho), self included.
void computeDensity(const ParticleSet& ps, const NeighborList& nl, Real W0, Real rho0,
                    std::vector<Real>& rho);

// Divergence of the viscous stress over rho, Morris et al. 1997 (paper Eq. 14, with Morris's
// rho_a rho_b for its (rho_a + rho_b)^2 / 4: pair_weights.hpp):
// T_a = sum_b m_b (mu_a + mu_b) (r_ab . grad W_ab) / (rho_a rho_b (r_ab^2 + eta^2))
//       (u_a - u_b), with wall neighbours seen through their extrapolated velocity (Eq. 28).
struct ViscousParams {
  Real mu = 0;      // dynamic viscosity
  Real eta2 = 0;    // (0.1 h)^2, keeps Eq. 14 finite for close pairs
  Real da_min = 0;  // lower bound of the fluid-wall distance in Eq. 28 (half a spacing)
};
void computeViscousAcceleration(const ParticleSet& ps, const NeighborList& nl,
                                const ViscousParams& vp, std::vector<Vec2>& acc,
                                const FluidShield* shield = nullptr);

// Continuity with the intermediate velocity (paper Eq. 19):
// (D rho*/Dt)_a = rho_a sum_b (m_b / rho_b) (u*_a - u*_b) . grad W_ab.
// An elastic particle's sum runs over its own body's particles only: its rate is the body's
// own compression; the flow through its faces is the fluid's rows' (fluid_operators.cpp).
void computeDensityRate(const ParticleSet& ps, const NeighborList& nl, const std::vector<Vec2>& u,
                        std::vector<Real>& drho, const FluidShield* shield = nullptr);

// Pressure acceleration -grad(P)/rho: the paper's symmetric form (Eqs. 11, 24),
// -sum_b m_b (P_a/rho_a^2 + P_b/rho_b^2) grad W_ab, or the difference form
// -sum_b (m_b/rho_b) (P_b - P_ref) grad W_ab / rho_a, P_ref = P_a away from bodies and the
// neighbours' Shepard mean pressure beside one (fluid_operators.cpp: referencePressure).
void computePressureAcceleration(const ParticleSet& ps, const NeighborList& nl,
                                 Method::PressureGradient form, std::vector<Vec2>& acc,
                                 const FluidShield* shield = nullptr);

// XSPH transport velocity (paper Eq. 26): u_a + eps sum_b 2 m_b/(rho_a + rho_b)(u_b - u_a) W_ab
// over fluid and buffer neighbours.
void computeXsphVelocity(const ParticleSet& ps, const NeighborList& nl, Real eps,
                         std::vector<Vec2>& out, const FluidShield* shield = nullptr);

inline bool isFluidPhase(Kind k) {
  return k == Kind::fluid || k == Kind::inlet_buffer || k == Kind::outlet_buffer;
}

// Particles whose pressure is an unknown of the projection and that the pressure gradient
// moves: the fluid and the incompressible solid of elastic bodies in a fluid (the paper's
// leaflet joins the fluid's projection). Continuity and the pressure gradient treat them
// alike; elastic particles get the viscous traction of their fluid neighbours only.
inline bool isContinuum(Kind k) {
  return k == Kind::fluid || k == Kind::elastic;
}

}  // namespace mitralsph
