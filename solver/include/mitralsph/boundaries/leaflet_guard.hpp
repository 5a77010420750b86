#pragma once
// Keeping the fluid on its own side of a thin elastic body (a leaflet a few particles thick,
// thinner than the fluid's kernel support 2h).
//
// Each elastic body has a mid-surface: the polyline through the mean positions of its lattice
// columns across the long axis (SolidState::column), rebuilt every step from the moving
// particles. A crossing is a fluid particle whose side of the mid-surface flips during a step
// while it is within the kernel's reach of the surface's interior (not around the tip); the
// scheme counts them, and the tests require zero. What keeps the fluid out is the projection:
// the solid's particles are unknowns of the same pressure equation, so the fluid cannot
// compress into them. (Blocking the fluid pairs whose segment crosses the mid-surface, F = 0
// with W kept, was tried and made it worse: the density next to the paper's leaflet drifted
// by 10% within 0.04 s instead of staying stable to 0.12 s, because the projection no longer
// sees the mass across that the summation density counts.)
#include <vector>

#include "mitralsph/particles/particle_set.hpp"
#include "mitralsph/particles/solid_state.hpp"

namespace mitralsph {

struct MidSurface {
  int body = -1;
  std::vector<Vec2> points;                   // ordered along the long axis, root to tip
  Vec2 lo = Vec2::Zero(), hi = Vec2::Zero();  // bounding box of the points
};

// Mid-surfaces of every elastic body with at least two columns.
std::vector<MidSurface> buildMidSurfaces(const ParticleSet& ps, const SolidState& solid);

// Side of each real fluid particle within `reach` of a mid-surface's interior: +1 or -1 (the
// sign of the cross product of the surface's direction with the offset), 0 elsewhere.
void sideOfSurfaces(const ParticleSet& ps, const std::vector<MidSurface>& surfaces, Real reach,
                    std::vector<signed char>& side);

// Fluid particles whose side flipped between two samples of the same particles.
long countCrossings(const std::vector<signed char>& before, const std::vector<signed char>& after);

}  // namespace mitralsph
