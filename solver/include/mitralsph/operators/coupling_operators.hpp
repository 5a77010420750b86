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

// The offsets of fluid particles that no longer see an elastic particle are multiplied by
// `keep` (in [0, 1]): the summation's error beside a body stays beside the body, and a fluid
// particle that started there carried it along. Measured (2026-12-24, the leaflet test's
// scene in a channel 0.29 m long, CFL 0.2): a particle that started beside the leaflet with a
// 2.2% deficit was held 2% light by its offset for 1.7 s, then, by the symmetry line 12 cm
// downstream, its neighbours moved away and the run stopped at t = 1.714 s with it 10% light;
// with the offsets fading it runs its three periods.
void fadeDensityOffsets(const ParticleSet& ps, const NeighborList& nl, Real keep,
                        std::vector<Real>& offset);

}  // namespace mitralsph
