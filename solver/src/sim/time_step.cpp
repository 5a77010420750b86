#include "mitralsph/sim/time_step.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mitralsph {

Real maxParticleSpeed(const ParticleSet& ps) {
  // sqrt of the largest |u|^2: the same bits as the largest |u| (sqrt is monotone and
  // correctly rounded), one sqrt instead of one per particle, in any order on the threads.
  Real u2 = 0;
  const Vec2* v = ps.v.data();
#pragma omp parallel for reduction(max : u2) schedule(static) if (ps.n_real > kParallelThreshold)
  for (Index i = 0; i < ps.n_real; ++i) u2 = std::max(u2, v[i].squaredNorm());
  return std::sqrt(u2);
}

Real speedBound(const World& w) {
  Real u = maxParticleSpeed(w.ps);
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
