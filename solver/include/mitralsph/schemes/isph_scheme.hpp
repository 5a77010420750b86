#pragma once
// The paper's two-step incompressible SPH projection (Amanifard et al. 2011, Section IV),
// after Cummins & Rudman 1999 and Hosseini et al. 2007.
#include <vector>

#include "mitralsph/linalg/pressure_solver.hpp"
#include "mitralsph/sim/world.hpp"

namespace mitralsph {

struct StepReport {
  PressureStats pressure;
  std::vector<Vec2> body_forces;  // per scene body, when asked for
};

class IsphScheme {
 public:
  explicit IsphScheme(const World& w);
  // Advances the world from t to t + dt. With want_forces, also returns the fluid's force
  // on each body (N/m).
  StepReport step(World& w, Real dt, bool want_forces);
  const PressureSolver& pressureSolver() const { return pressure_; }
  std::size_t scratchBytes() const;

 private:
  Real mu_, rho0_;
  PressureSolver pressure_;
  // Per-step scratch, kept to avoid allocation.
  std::vector<Vec2> visc_, u_star_, u_old_, dp_, u_xsph_, accel_, shift_;
  std::vector<Real> drho_, dirichlet_;
  std::vector<char> remove_;
  std::vector<OpenBoundary::Spawn> spawned_;
};

}  // namespace mitralsph
