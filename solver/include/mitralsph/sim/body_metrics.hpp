#pragma once
// What a run reports of each elastic body at an output frame (HDF5 /bodies/NAME: tip,
// max_von_mises, energy; api/hdf5-layout.md).
#include "mitralsph/core/types.hpp"
#include "mitralsph/sim/world.hpp"

namespace mitralsph {

struct BodyMetrics {
  bool solid = false;  // the body has elastic particles; the rest is meaningful only then
  // Position of the tip particle: the body's particle farthest from its clamp at t = 0 (largest
  // signed distance of its reference position to the clamp shape); without a clamp, the one
  // farthest from the body's reference centroid. Ties go to the smallest particle id, so the
  // tip is the same particle in every frame.
  Vec2 tip = Vec2::Zero();
  Real max_von_mises = 0;  // Pa: max over the body of sqrt(3/2 S:S), S the deviatoric stress
  Real kinetic = 0;        // J/m: sum of m u^2 / 2 (2D: per unit depth)
  // J/m: linear elastic strain energy sum of V (S:S / (4G) + p^2 / (2K)), V = m / rho; the
  // pressure part is 0 for an incompressible solid (K infinite).
  Real elastic = 0;
};

BodyMetrics measureBody(const World& w, int body);

}  // namespace mitralsph
