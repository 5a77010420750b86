#pragma once
// Weakly compressible SPH beside the paper's projection: the scheme most SPH codes use, for the
// speed-against-accuracy comparison of issue 6. Linear equation of state with an artificial
// sound speed c0 >= 10 U_ref (density variations ~1%), continuity with delta-SPH density
// diffusion (delta = 0.1), the same Morris walls, periodic and symmetry images, open boundaries
// and particle shifting as ISPH, and a predictor-corrector step with two force evaluations
// (the midpoint rule of Monaghan 1989, as DualSPHysics's symplectic scheme).
//
// Elastic bodies in the fluid (the paper's leaflet): an incompressible solid's particles take
// their pressure from the same equation of state about their own rest density (K = rho_s c0^2,
// wcsph_operators.hpp) and join both force evaluations with the fluid's pressure, continuity
// and viscous terms; their deviatoric stress is sub-stepped over the step as in ISPH
// (SolidSubstepper), holding the half step's fluid actions. The thin body is a wall to the
// fluid pairs across it, and the fluid is kept out of it after the move, as in ISPH
// (leaflet_guard.hpp).
#include <memory>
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
  ~WcsphScheme();
  // Advances the world from t to t + dt (StepReport.pressure is left as converged: there is
  // no pressure equation).
  StepReport step(World& w, Real dt, bool want_forces);
  // The acoustic limit dt <= 0.25 h / (c0 + max |u|) (solver-notes).
  Real acousticTimeStep(const World& w) const;
  Real soundSpeed() const { return c0_; }
  // The elastic bodies' sub-stepper; null without elastic bodies in the fluid.
  const SolidSubstepper* solid() const { return solid_.get(); }
  std::size_t scratchBytes() const;

 private:
  void boundaryState(World& w);
  void solidPredictor(World& w, Real half);
  void addShieldReaction(World& w);
  Real c0_;
  Real u_ref_;  // the shifting's speed: U_ref, or c0 / 10 where nothing declares a speed
  WcsphParams wp_;
  std::vector<Vec2> acc_, v_old_, shift_;
  std::vector<Real> drho_, rho_old_, inv_rho_;
  std::vector<char> remove_;
  std::vector<OpenBoundary::Spawn> spawned_;
  // Elastic bodies in the fluid.
  std::unique_ptr<SolidSubstepper> solid_;
  std::vector<Real> body_density_, body_spacing_, rest_;
  std::vector<MidSurface> surfaces_;  // the thin bodies' mid-surfaces at t, this step
  FluidShield shield_;                // fluid pairs across a thin body, this step
  std::vector<signed char> side_after_;
  std::vector<Vec2> x_solid_;   // the elastic particles' positions at t
  std::vector<Vec2> disp_;      // their predictor's displacement (images too)
  std::vector<Vec2> reaction_;  // computeShieldReaction
};

}  // namespace mitralsph
