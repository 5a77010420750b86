#pragma once
// The paper's two-step incompressible SPH projection (Amanifard et al. 2011, Section IV),
// after Cummins & Rudman 1999 and Hosseini et al. 2007.
#include <memory>
#include <vector>

#include "mitralsph/boundaries/leaflet_guard.hpp"
#include "mitralsph/linalg/pressure_solver.hpp"
#include "mitralsph/sim/world.hpp"

namespace mitralsph {

class SolidSubstepper;

struct StepReport {
  PressureStats pressure;
  std::vector<Vec2> body_forces;  // per scene body, when asked for
  // Elastic bodies in a fluid: solid sub-steps taken and fluid particles that crossed a
  // body's mid-surface (boundaries/leaflet_guard.hpp).
  int solid_substeps = 0;
  long crossings = 0;
  long put_back = 0;  // fluid particles put back out of a body (keepFluidOutOfBodies)
};

class IsphScheme {
 public:
  // With elastic bodies in the fluid, their solid joins the projection and is sub-stepped
  // (schemes/solid_substepper.hpp).
  explicit IsphScheme(const World& w);
  ~IsphScheme();
  // Advances the world from t to t + dt. With want_forces, also returns the fluid's force
  // on each body (N/m).
  StepReport step(World& w, Real dt, bool want_forces);
  const PressureSolver& pressureSolver() const { return pressure_; }
  // The elastic bodies' sub-stepper; null without elastic bodies in the fluid.
  const SolidSubstepper* solid() const { return solid_.get(); }
  std::size_t scratchBytes() const;
  // A diagnostic of the projection itself: applies it once more to the velocity the world
  // has, at its positions and without advancing time (the divergence source alone, inlets
  // held), and returns the largest change of a fluid or moving solid particle's velocity and
  // that particle (its index after the neighbourhood's rebuild). An exact projection leaves a
  // projected field as it is; repeated, an approximate one should shrink the change
  // (tests/bench/projection_check.cpp measures by how much). Without `correct_solid` the
  // elastic bodies keep their velocity (a moving wall to it).
  struct Reprojection {
    Real change = 0;
    Index particle = -1;
  };
  Reprojection reproject(World& w, Real dt, bool correct_solid = true);

 private:
  // Over how many reference steps a fluid particle's density offset fades once it has left
  // the bodies (fadeDensityOffsets).
  static constexpr Real kOffsetFadeSteps = 20;
  Real mu_, rho0_;
  Real relaxation_dt_ = 0;  // referenceTimeStep at the step's start: the density error's time
  PressureSolver pressure_;
  std::unique_ptr<SolidSubstepper> solid_;
  std::vector<Real> body_density_, body_spacing_, rest_;
  std::vector<signed char> side_after_;
  bool project(World& w, Real dt, const Vec2& g, bool again, StepReport& report);
  void neighbourhoodAndDensity(World& w);
  PressureInput pressureInput(World& w, Real dt, const Vec2& g, Real relaxation, bool accelerating);

  std::vector<MidSurface> surfaces_;  // the thin bodies' mid-surfaces at t, this step
  FluidShield shield_;                // fluid pairs across a thin body, this step
  // Coupling passes: u* before the first, the solid's state at t, its pressure acceleration.
  std::vector<Vec2> ustar_base_, x_start_, v_end_start_, dp_solid_;
  std::vector<Stress4> S_start_;
  // Per-step scratch, kept to avoid allocation.
  std::vector<Vec2> visc_, u_star_, u_old_, dp_, u_xsph_, accel_, shift_;
  std::vector<Real> drho_, dirichlet_, inv_rho_;
  std::vector<char> remove_;
  std::vector<OpenBoundary::Spawn> spawned_;
};

}  // namespace mitralsph
