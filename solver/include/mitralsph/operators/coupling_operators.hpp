#pragma once
// Operators of the fluid-structure coupling (elastic bodies inside a fluid).
#include <vector>

#include "mitralsph/neighbors/neighbor_list.hpp"
#include "mitralsph/particles/particle_set.hpp"

namespace mitralsph {

// Rest density of every real and image particle: the body's material density for elastic
// particles, rho0 (the fluid's) for all others.
void restDensities(const ParticleSet& ps, const std::vector<Real>& body_density, Real rho0,
                   std::vector<Real>& rest);

// Summation density in volume form, rho_a = rho0_a sum_b (m_b / rho0_b) W_ab, self included,
// for fluid and elastic particles (others: their rest density). It equals Eq. 9 where all
// rest densities are equal, and stays right across an interface between a fluid and a solid
// of another density, where sum_b m_b W_ab would smear the two densities together.
void computeContinuumDensity(const ParticleSet& ps, const NeighborList& nl, Real W0,
                             const std::vector<Real>& rest, std::vector<Real>& rho);

// The summation density's error at t = 0 per real particle (SolidState::density_offset):
// rho - rest for elastic and fluid particles, its mean over the fluid included (the pressure
// equation keeps that mean with open sides, IsphScheme::pressureInput: less it, the lattice's
// own bias at t = 0 was corrected as a compression and the leaflet ran at 2.2x the flow at
// t = 1 ms, 2026-12-21). Others: 0.
void initialDensityOffsets(const ParticleSet& ps, const std::vector<Real>& rest,
                           std::vector<Real>& offset);

}  // namespace mitralsph
