#pragma once
// Explicit updated-Lagrangian SPH for elastic bodies (paper Eqs. 3-7, 16; Gray, Monaghan &
// Swift 2001), compressible: the pressure comes from an equation of state p = K (rho/rho0 - 1)
// with the density from continuity. Used on its own for solid-only scenes ("fluid": null); the
// fluid-structure coupling will sub-step it inside a fluid step.
//
// Integrator: symplectic Euler, stress first. From (x_n, u_n, rho_n, S_n):
//   S_{n+1}, rho_{n+1} from the velocity gradient of u_n at x_n;
//   u_{n+1} = u_n + dt (div sigma_{n+1} / rho + g);  x_{n+1} = x_n + dt u_{n+1}.
// Stress and density play the role of positions (they integrate the velocity), so this is a
// leapfrog: second-order accurate in the oscillation's phase and without secular damping of
// an elastic oscillation below the stability limit dt <= 0.25 h / c (solidTimeStep).
//
// Bodies with material.formulation "total_lagrangian" (total_lagrangian_operators.hpp) take
// their stress from the deformation gradient at x_n instead, in the same kick-drift step:
//   F_n from x_n - X, P_n = P(F_n), u_{n+1} = u_n + dt (div_X P_n / rho0 + g), x_{n+1} = ...
// (a symplectic Euler step of a Hamiltonian system: no secular drift of the energy).
#include <optional>
#include <vector>

#include "mitralsph/materials/elastic_solid.hpp"
#include "mitralsph/operators/solid_operators.hpp"
#include "mitralsph/operators/total_lagrangian_operators.hpp"
#include "mitralsph/schemes/isph_scheme.hpp"
#include "mitralsph/sim/diagnosis.hpp"
#include "mitralsph/sim/world.hpp"

namespace mitralsph {

class SolidScheme {
 public:
  // Reads the elastic bodies' materials. Throws SceneError for a material this scheme cannot
  // run on its own (poisson_ratio = 0.5 needs the fluid's pressure projection).
  explicit SolidScheme(const World& w);

  // Advances the elastic particles from t to t + dt; other particles are left as they are.
  // body_forces: zero (no fluid acts on the bodies in a solid-only scene).
  StepReport step(World& w, Real dt, bool want_forces);

  // Explicit limit 0.25 h / c, c = sqrt((K + 4G/3) / rho0) the fastest wave of any body.
  Real solidTimeStep(const World& w) const;

  // NaN, velocity above the fastest wave speed, density off by more than 50%: the solid's own
  // checks (checkStability covers fluid particles only).
  std::optional<Diagnosis> checkSolid(const World& w) const;

  static constexpr Real kTimeStepFactor = 0.25;
  // Monaghan artificial viscosity alpha (beta = 0) of the solid.
  static constexpr Real kArtificialViscosity = 0.1;

 private:
  // Total-Lagrangian phases of step(): F, P and the conjugate force of those bodies' particles
  // into tl_accel_; their density, pressure and deviatoric stress for output.
  void totalLagrangianForce(World& w);

  std::vector<ElasticModuli> moduli_;   // per scene body (zero for wall bodies)
  std::vector<Real> epsilon_;           // artificial stress per scene body
  std::vector<char> total_lagrangian_;  // per scene body: material.formulation
  bool any_updated_ = false, any_total_ = false;
  Real c_max_ = 0;
  ArtificialStressParams as_;
  // Per-step scratch.
  std::vector<Mat2> B_, L_, sigma_, sigma_B_, R_;
  std::vector<Real> drho_;
  std::vector<Vec2> accel_;
  ReferenceGradient ref_;
  std::vector<Mat2> F_, P_;
  std::vector<Vec2> tl_accel_;
};

}  // namespace mitralsph
