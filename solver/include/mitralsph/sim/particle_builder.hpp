#pragma once
// Scene -> particles: samples the fluid, the wall layers of wall sides, the buffers of open
// sides and the wall bodies on one lattice aligned with the channel.
#include <memory>
#include <vector>

#include "mitralsph/boundaries/open_boundary.hpp"
#include "mitralsph/kernels/kernel.hpp"
#include "mitralsph/particles/particle_set.hpp"
#include "mitralsph/scene/scene.hpp"

namespace mitralsph {

// Layers of wall particles: enough to fill the kernel's support (2h = 2.6 dx).
inline constexpr int kWallLayers = 3;
// Buffer depth in particles: the support plus one layer of slack for the exchange.
inline constexpr int kBufferLayers = 4;

struct Discretisation {
  Real dx = 0, dy = 0;   // lattice spacing along x and y (the scene's dx fitted to L, H)
  Real h = 0;            // smoothing length
  Real rho0 = 0;         // fluid rest density
  Real mass = 0;         // fluid particle mass: rho0 dx dy / S0
  Real lattice_sum = 1;  // S0 = sum of W over a full lattice times dx dy
};

// An elastic body's particle spacing: its own dx, else the scene's.
inline Real bodySpacing(const Scene& scene, const Body& body) {
  return body.dx.value_or(scene.resolution.dx);
}

struct BuiltScene {
  ParticleSet particles;
  Discretisation disc;
  std::vector<OpenBoundary> open;
  ParticleId next_id = 0;
};

Discretisation discretise(const Scene& scene);
BuiltScene buildParticles(const Scene& scene);

}  // namespace mitralsph
