#pragma once
// Solid-only per-particle state, beside ParticleSet (STYLE.md): the deviatoric stress of the
// elastic particles, their reference (t = 0) positions and whether the body's clamp holds
// them. Indexed like the real particles of ParticleSet (size n_real; zero stress, reference
// position and unclamped for particles that are not elastic) and permuted with them.
#include <vector>

#include "mitralsph/core/types.hpp"
#include "mitralsph/materials/elastic_solid.hpp"

namespace mitralsph {

struct SolidState {
  std::vector<Stress4> S;     // deviatoric stress (Pa)
  std::vector<Vec2> x0;       // reference position (m)
  std::vector<char> clamped;  // inside the body's clamp at t = 0: u = 0, never moves
  // Lattice column along the body's long axis (-1 for non-elastic particles): the mean
  // position of a column's particles is a point of the body's mid-surface (leaflet guard).
  std::vector<int> column;
  // Multi-rate stepping (elastic bodies in a fluid): ParticleSet::v of an elastic particle is
  // its velocity averaged over the last fluid step's solid sub-steps (its displacement over
  // the step / dt: what the fluid sees of the solid), v_end the velocity at the end of the
  // last sub-step, where the next sub-steps start. The two are equal without sub-stepping.
  std::vector<Vec2> v_end;
  // Where a body's lattice meets the fluid's, the summation density of the particles on both
  // sides of the interface is off their rest density by up to 2.5% at t = 0 (a coarse kernel
  // over two lattices and the cut cells between them): a property of the discretisation, not
  // a compression. Per real particle (fluid too), that error at t = 0 (kg/m^3; the fluid's
  // less its mean over the fluid, which the pressure equation removes anyway), so that the
  // density-invariant source corrects only what changed since; zero for particles that
  // entered later (a full lattice) and for a run resumed from a checkpoint without it.
  std::vector<Real> density_offset;

  bool empty() const { return S.empty(); }
  // Reorders like ParticleSet::permute (entry k takes the old entry order[k]); no-op if empty.
  void permute(const std::vector<Index>& order);
  // Like ParticleSet::removeReal; no-op if empty.
  void removeReal(const std::vector<char>& remove);
  // Grows to n entries with the state of a non-elastic particle (after ParticleSet::add).
  void resize(Index n);
};

}  // namespace mitralsph
