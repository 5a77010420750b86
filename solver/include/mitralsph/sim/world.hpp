#pragma once
// Everything that evolves in a run, plus the derived per-step structures (images, cells,
// neighbour list) that are rebuilt from it in a fixed order at the start of every step.
#include <cstdint>
#include <vector>

#include "mitralsph/boundaries/image_boundaries.hpp"
#include "mitralsph/boundaries/open_boundary.hpp"
#include "mitralsph/kernels/kernel.hpp"
#include "mitralsph/neighbors/cell_list.hpp"
#include "mitralsph/neighbors/neighbor_list.hpp"
#include "mitralsph/particles/particle_set.hpp"
#include "mitralsph/particles/solid_state.hpp"
#include "mitralsph/scene/scene.hpp"
#include "mitralsph/sim/particle_builder.hpp"

namespace mitralsph {

// Memory per real particle of a run, for estimates before running: peak resident memory on the
// paper's channel at dx = 0.5 mm (13,259 particles) was 77 MB above the process's baseline,
// 5.9 KB per particle, most of it the incomplete-LU factors of the pressure matrix (fill
// factor 4). Issue 6 aims at 2 KB.
inline constexpr double kBytesPerParticleEstimate = 6000;

struct World {
  World(const Scene& scene, BuiltScene built);

  Scene scene;
  Discretisation disc;
  AnyKernel kernel;
  ImageBoundaries images;
  std::vector<OpenBoundary> open;

  // Evolving state (checkpointed).
  ParticleSet ps;
  SolidState solid;  // elastic particles' stress and reference state; empty without any
  ParticleId next_id = 0;
  Real t = 0;
  long step = 0;
  // Elastic bodies in a fluid: fluid particles that crossed a body's mid-surface, those put
  // back out of a body (method.no_penetration), and solid sub-steps taken, since t = 0.
  long leaflet_crossings = 0, leaflet_put_back = 0, solid_substeps = 0;
  // Open sides: the largest |rho / rho0 - 1| of the fluid in their exchange layers after a
  // step, since t = 0 (sim/stability_checks.hpp).
  Real exchange_density_peak = 0;

  // Derived, rebuilt each step.
  CellList cells;
  NeighborList nl;
  bool layout_unchanged = false;  // same real particles in the same order as last step
  std::uint64_t layout_signature_ = ~std::uint64_t{0};

  // Sizes `solid` for the elastic particles of ps (reference state = now, zero stress, clamp
  // from each body's clamp shape); leaves it empty when there are none.
  void initSolidState();

  Real eta2() const { return 0.01 * disc.h * disc.h; }  // Eq. 13: eta = 0.1 h
  Real W0() const {
    return std::visit([](const auto& k) { return k.W(0); }, kernel);
  }
  // Rebuilds images, the cell list and the neighbour list of the real particles. Particles
  // are reordered by cell every kReorderInterval steps (they move less than a spacing per
  // step, so locality decays slowly).
  void rebuildNeighbourhood();
  static constexpr long kReorderInterval = 20;
};

}  // namespace mitralsph
