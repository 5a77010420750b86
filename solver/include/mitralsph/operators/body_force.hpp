#pragma once
// The fluid's force on each body: minus the sum, over fluid particles, of the pressure
// (Eq. 24) and viscous (Eq. 14) pair forces that the body's particles exert on them.
#include <vector>

#include "mitralsph/neighbors/neighbor_list.hpp"
#include "mitralsph/operators/fluid_operators.hpp"
#include "mitralsph/particles/particle_set.hpp"

namespace mitralsph {

std::vector<Vec2> fluidForceOnBodies(const ParticleSet& ps, const NeighborList& nl,
                                     const ViscousParams& vp, int bodies);

}  // namespace mitralsph
