#pragma once
// The time step, chosen every step from the CFL, viscous and body-force limits
// (solver-notes: dt <= C h / U_max, 0.125 h^2 / nu, 0.25 sqrt(h / |a|)).
#include <string>

#include "mitralsph/sim/world.hpp"

namespace mitralsph {

struct TimeStepLimits {
  Real cfl = 0, viscous = 0, force = 0;
  Real dt = 0;
  std::string binding;  // which limit set dt
};

// The largest speed the fluid can reach that we know in advance: inlets at their peak,
// moving walls, and the particles' current speeds.
Real speedBound(const World& w);
// The largest |u| of the real particles (a parallel reduction).
Real maxParticleSpeed(const ParticleSet& ps);
TimeStepLimits stableTimeStep(const World& w);

// The step the same limits allow at the reference CFL number 0.2 (the default). The
// projection corrects a density error over this time, whatever step it takes (IsphScheme).
inline constexpr Real kReferenceCfl = 0.2;
Real referenceTimeStep(const World& w);

}  // namespace mitralsph
