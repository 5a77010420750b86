#include "mitralsph/sim/time_step.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mitralsph {

Real speedBound(const World& w) {
  Real u = 0;
  for (Index i = 0; i < w.ps.n_real; ++i) u = std::max(u, w.ps.v[i].norm());
  if (w.scene.fluid) u = std::max(u, w.scene.fluid->initial_velocity.maxSpeed());
  const Domain& d = w.scene.domain;
  for (const Side* s : {&d.left, &d.right, &d.bottom, &d.top}) {
    if (s->type == Side::Type::inlet) u = std::max(u, s->velocity.maxMagnitude());
    if (s->type == Side::Type::wall) u = std::max(u, std::abs(s->wall_velocity));
  }
  return u;
}

namespace {

TimeStepLimits limitsAt(const World& w, Real cfl) {
  constexpr Real inf = std::numeric_limits<Real>::infinity();
  TimeStepLimits L;
  const Real h = w.disc.h;
  const Real u = speedBound(w);
  L.cfl = u > 0 ? cfl * h / u : inf;
  const Real nu = w.scene.fluid ? w.scene.fluid->viscosity / w.scene.fluid->density : 0;
  L.viscous = nu > 0 ? 0.125 * h * h / nu : inf;
  const Real a = w.scene.body_force.maxMagnitude();
  L.force = a > 0 ? 0.25 * std::sqrt(h / a) : inf;
  L.dt = L.cfl, L.binding = "cfl";
  if (L.viscous < L.dt) L.dt = L.viscous, L.binding = "viscous";
  if (L.force < L.dt) L.dt = L.force, L.binding = "body_force";
  if (!std::isfinite(L.dt)) L.dt = w.scene.time.output_interval, L.binding = "output_interval";
  return L;
}

}  // namespace

TimeStepLimits stableTimeStep(const World& w) {
  return limitsAt(w, w.scene.time.cfl);
}

Real referenceTimeStep(const World& w) {
  return limitsAt(w, kReferenceCfl).dt;
}

}  // namespace mitralsph
