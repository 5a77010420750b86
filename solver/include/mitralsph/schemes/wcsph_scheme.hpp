#pragma once
// Weakly compressible SPH beside the paper's projection: the scheme most SPH codes use, for the
// speed-against-accuracy comparison of issue 6. Linear equation of state with an artificial
// sound speed c0 >= 10 U_ref (density variations ~1%), continuity with delta-SPH density
// diffusion (delta = 0.1), the same Morris walls, periodic and symmetry images, open boundaries
// and particle shifting as ISPH, and a predictor-corrector step with two force evaluations
// (the midpoint rule of Monaghan 1989, as DualSPHysics's symplectic scheme).
// Elastic bodies in a fluid are not run by this scheme yet (checkRunnable refuses them).
#include <vector>

#include "mitralsph/operators/wcsph_operators.hpp"
#include "mitralsph/schemes/isph_scheme.hpp"
#include "mitralsph/sim/world.hpp"

namespace mitralsph {

// U_ref of a scene: the largest speed it declares (inlets, moving walls, the initial velocity,
// the particles' speeds) and, for a body force a, min(|a| H^2 / (8 nu), sqrt(|a| H)) (a viscous
// channel's centre-line speed, or the inertial scale when viscosity does not bound it).
Real wcsphReferenceSpeed(const World& w);
// c0 of a scene: method.sound_speed when given, else 10 U_ref.
Real wcsphSoundSpeed(const World& w);

class WcsphScheme {
 public:
  explicit WcsphScheme(const World& w);
  // Advances the world from t to t + dt (StepReport.pressure is left as converged: there is
  // no pressure equation).
  StepReport step(World& w, Real dt, bool want_forces);
  // The acoustic limit dt <= 0.25 h / (c0 + max |u|) (solver-notes).
  Real acousticTimeStep(const World& w) const;
  Real soundSpeed() const { return c0_; }
  std::size_t scratchBytes() const;

 private:
  void boundaryState(World& w);
  Real c0_;
  Real u_ref_;  // the shifting's speed: U_ref, or c0 / 10 where nothing declares a speed
  WcsphParams wp_;
  std::vector<Vec2> acc_, v_old_, shift_;
  std::vector<Real> drho_, rho_old_, inv_rho_;
  std::vector<char> remove_;
  std::vector<OpenBoundary::Spawn> spawned_;
};

}  // namespace mitralsph
