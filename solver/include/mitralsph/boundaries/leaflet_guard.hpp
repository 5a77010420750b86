#pragma once
// Keeping the fluid on its own side of a thin elastic body (a leaflet a few particles thick,
// thinner than the fluid's kernel support 2h).
//
// Each elastic body has a mid-surface: the polyline through the mean positions of its lattice
// columns across the long axis (SolidState::column), rebuilt every step from the moving
// particles. A crossing is a fluid particle whose side of the mid-surface flips during a step
// while it is within the kernel's reach of the surface's interior (not around the tip); the
// scheme counts them, and the tests require zero. What keeps the fluid out is first the
// projection (the solid's particles are unknowns of the same pressure equation, so the fluid
// cannot compress into them), then, for what the projection does not resolve at the kernel's
// width, the no-penetration guard after the move (keepFluidOutOfBodies). (Blocking the fluid pairs
// whose segment crosses the mid-surface, F = 0 with W kept, was tried and made it worse: the
// density next to the paper's leaflet drifted by 10% within 0.04 s instead of staying stable to
// 0.12 s, because the projection no longer sees the mass across that the summation density counts.)
#include <vector>

#include "mitralsph/neighbors/neighbor_list.hpp"
#include "mitralsph/particles/particle_set.hpp"
#include "mitralsph/particles/solid_state.hpp"

namespace mitralsph {

struct MidSurface {
  int body = -1;
  std::vector<Vec2> points;                   // ordered along the long axis, root to tip
  std::vector<int> columns;                   // SolidState::column of each point
  Vec2 lo = Vec2::Zero(), hi = Vec2::Zero();  // bounding box of the points
  // Half the body's thickness at each point: its column's particles times the body's
  // spacing, over 2 (empty when buildMidSurfaces was given no spacings).
  std::vector<Real> half_thickness;
};

// Mid-surfaces of every elastic body with at least two columns. `body_spacing` (per scene
// body: its lattice spacing) adds each point's half thickness.
std::vector<MidSurface> buildMidSurfaces(const ParticleSet& ps, const SolidState& solid,
                                         const std::vector<Real>& body_spacing = {});

// Side of each real fluid particle within `reach` of a mid-surface's interior: +1 or -1 (the
// sign of the cross product of the surface's direction with the offset), 0 elsewhere.
void sideOfSurfaces(const ParticleSet& ps, const std::vector<MidSurface>& surfaces, Real reach,
                    std::vector<signed char>& side);

// Side of every real particle near a thin body, whatever its kind, for the pressure
// equation's extrapolation rows: like sideOfSurfaces, and beyond the root the surface goes on
// along its first segment's direction into the clamp and the wall below it (the root stands
// on a wall: the wall's and the clamp's particles on each side of it take their pressure from
// the fluid on their own side only). 0 for particles on the surface itself (within 1e-3 of
// the reach) and beyond the tip.
void sideOfSurfacesWithRoot(const ParticleSet& ps, const std::vector<MidSurface>& surfaces,
                            Real reach, std::vector<signed char>& side);

// The thin body as a wall for the fluid pairs that reach through it. A fluid pair (i, j)
// whose particles lie on opposite sides of a mid-surface is `across`: j's position still
// fills i's kernel support (the summation density and the shifting count it, as they count
// a wall's dummy particles), but its fields are a wall's as seen from i's side: its velocity
// is the body's at the surface point nearest i (continuity and viscosity: no penetration,
// no slip), its pressure is i's own (the pressure equation and the pressure gradient see no
// jump through the body: dp/dn = 0 on each side, as at a wall). Without this the projection
// connects the two sides through the body, and the pressure jump that should bend the
// leaflet leaks through it while fluid is pushed across. The same holds between a fluid
// particle and the body's own particles of its far half, or the wall particles under the
// far side of its root (sideOfSurfacesWithRoot): their pressure is the far side's, and in the
// pressure gradient it pushed the fluid behind the leaflet's lower part away faster than the
// clamped leaflet could follow (the fluid's density there fell by 10% within 0.035 s at
// 0.667 mm; 3.3% with these pairs shielded). So these pairs are `across` too; an elastic
// particle's own shield velocity is its velocity (the body moves with itself).
struct FluidShield {
  std::vector<unsigned char> across;    // per neighbour-list pair
  std::vector<int> surface, segment;    // per real particle: nearest surface, segment (-1: none)
  std::vector<Real> at;                 // position along that segment, 0..1
  std::vector<Vec2> v;                  // per real particle: the body's velocity there
  std::vector<signed char> fluid_side;  // per real particle: sideOfSurfaces
  std::vector<signed char> side;        // per real particle: sideOfSurfacesWithRoot
  bool active() const { return !across.empty(); }
  bool isAcross(Index k) const { return !across.empty() && across[k]; }
};

// Marks the pairs of `nl` that reach through a mid-surface: both real, on opposite sides, a
// fluid particle within `reach` of its interior and a fluid, elastic or wall particle.
void shieldAcrossSurfaces(const ParticleSet& ps, const NeighborList& nl,
                          const std::vector<MidSurface>& surfaces, Real reach, FluidShield& shield);

// The body's velocity at each shielded particle's nearest surface point, interpolated between
// the column means of `u` (a per-particle velocity: the solid's predicted or current one).
void setShieldVelocity(const ParticleSet& ps, const SolidState& solid,
                       const std::vector<MidSurface>& surfaces, const std::vector<Vec2>& u,
                       FluidShield& shield);

// No penetration (the kinematic condition at the body's surface, applied after the move).
// The projection keeps the fluid out of a body only as well as the fluid's kernel resolves
// it, and a leaflet thinner than that support lets the fluid particles next to it fall
// behind its motion: where it swings downstream it overtakes them, they sink into its
// volume and at last its mid-surface passes them (measured at the test resolution: every
// crossing was a downstream particle already within 0.07 mm of the mid-surface of a
// 0.5 mm leaflet that moved at twice its speed). So each fluid particle that `side_before`
// (its side at the step's start) places near a surface's interior and that ended the step
// closer to the surface than its half thickness, or across it, is put back on the body's
// face on its own side (along the nearest segment's normal), and its velocity's component
// into the body is replaced by the body's there (an inelastic contact: no rebound, no
// slip added). Surfaces must carry half_thickness; `u_body` is the per-particle velocity
// the body's column means are taken from. Returns how many particles were put back.
long keepFluidOutOfBodies(ParticleSet& ps, const SolidState& solid,
                          const std::vector<MidSurface>& surfaces,
                          const std::vector<signed char>& side_before,
                          const std::vector<Vec2>& u_body);

// Fluid particles whose side flipped between two samples of the same particles.
long countCrossings(const std::vector<signed char>& before, const std::vector<signed char>& after);

// A scheme's step after its move: the mid-surfaces at the new positions (with each body's
// spacing), the no-penetration guard (when `no_penetration`, from the sides at the step's
// start `side_before` and the body's velocity ps.v), then the crossings counted within `reach`
// of the surfaces. `side_after`: scratch.
struct ThinBodyGuard {
  long put_back = 0;
  long crossings = 0;
};
ThinBodyGuard guardThinBodies(ParticleSet& ps, const SolidState& solid,
                              const std::vector<Real>& body_spacing,
                              const std::vector<signed char>& side_before, Real reach,
                              bool no_penetration, std::vector<signed char>& side_after);

}  // namespace mitralsph
