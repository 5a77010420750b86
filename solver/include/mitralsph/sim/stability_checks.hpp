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
};

StabilityLimits stabilityLimits(const World& w, Real dt0);
// One particle's state for a diagnosis; `value` is the quantity that broke the limit.
OffendingParticle describeParticle(const ParticleSet& ps, Index i, Real value);
std::optional<Diagnosis> checkStability(const World& w, Real dt, const StabilityLimits& lim);

}  // namespace mitralsph
