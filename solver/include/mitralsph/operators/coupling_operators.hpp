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

}  // namespace mitralsph
