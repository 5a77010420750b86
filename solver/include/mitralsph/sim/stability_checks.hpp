#pragma once
// Checks after every step; a run that goes unstable stops with a diagnosis, never garbage.
#include <optional>

#include "mitralsph/sim/diagnosis.hpp"
#include "mitralsph/sim/world.hpp"

namespace mitralsph {

struct StabilityLimits {
  Real max_speed = 0;          // velocity blow-up above this (m/s)
  Real max_density_error = 0;  // |rho / rho0 - 1| of a fluid particle
  Real min_dt = 0;             // time-step collapse below this (s)
  Real escape_margin = 0;      // how far outside the channel a fluid particle may be (m)
  // The exchange layer by an open side: fluid within exchange_layer (m) of an inlet or outlet
  // (2h, so its kernel reaches into the buffer) is held to max_exchange_density_error instead.
  // There a particle has just come in from the buffer or is about to leave into it, and its
  // summation density counts the buffer's particles, which the pressure does not move: a
  // particle that came in a fraction of a spacing from one starts up to 17% dense and is
  // pushed clear within 15 steps (test resolution, third period, 2026-12-24), while the same
  // limit as inside the channel stopped the paper's scene in its second period.
  Real exchange_layer = 0;
  Real max_exchange_density_error = 0;
};

StabilityLimits stabilityLimits(const World& w, Real dt0);
// One particle's state for a diagnosis; `value` is the quantity that broke the limit.
OffendingParticle describeParticle(const ParticleSet& ps, Index i, Real value);
std::optional<Diagnosis> checkStability(const World& w, Real dt, const StabilityLimits& lim);
// Whether x lies within `layer` of one of the world's open sides, inside the channel.
bool inExchangeLayer(const World& w, const Vec2& x, Real layer);
// The largest |rho / rho0 - 1| of the fluid in the exchange layers (0 without open sides).
Real exchangeLayerDensityError(const World& w, Real layer);

}  // namespace mitralsph
