#pragma once
// The elastic bodies' side of a fluid step (multi-rate fluid-structure coupling).
//
// An incompressible solid (poisson_ratio 0.5, the paper's leaflet) takes its pressure from the
// fluid's projection: its particles are unknowns of the same pressure equation (monolithic in
// pressure, which is what keeps the added-mass ratio rho_f L / (rho_s t) ~ 38 of the paper's
// leaflet stable). Only the deviatoric stress is explicit, limited by the shear wave:
// dt_s = 0.25 h_s / sqrt(G / rho), tens to hundreds of times below the fluid's step. So each
// fluid step of length dt is followed by k = ceil(dt / dt_s) solid sub-steps that hold the
// step's fluid actions (pressure gradient, viscous traction, body force) and update the stress
// by the Jaumann rate (Eqs. 5-7) and the momentum by its divergence (Eq. 3, with the Bonet-Lok
// correction and artificial stress as in SolidScheme), on the solid's own, finer lattice
// (h_s = 1.3 dx_s) and its own neighbour list. The fluid then sees the solid's velocity
// averaged over the sub-steps (its displacement over the step divided by dt).
#include <optional>
#include <vector>

#include "mitralsph/materials/elastic_solid.hpp"
#include "mitralsph/neighbors/cell_list.hpp"
#include "mitralsph/schemes/solid_patch.hpp"
#include "mitralsph/sim/diagnosis.hpp"
#include "mitralsph/sim/world.hpp"

namespace mitralsph {

class SolidSubstepper {
 public:
  // Reads the elastic bodies' materials; the solid's smoothing length is 1.3 times the
  // largest elastic body spacing. `bulk_sound_speed` c > 0 (WCSPH): the solid has its own
  // bulk response, K = rho0 c^2 (an incompressible solid takes the fluid's artificial sound
  // speed, as the fluid does), its density evolved in the sub-steps, drho/dt = -rho tr(L),
  // on its own kernel; the sub-steps then resolve the longitudinal wave
  // sqrt((K + 4G/3) / rho). 0 (ISPH): the pressure is the projection's, held over the step.
  explicit SolidSubstepper(const World& w, Real bulk_sound_speed = 0);

  // Explicit limit of the deviatoric stress update, 0.25 h_s / max sqrt(G / rho).
  Real timeStep() const { return dt_limit_; }
  Real smoothingLength() const { return h_s_; }

  // Elastic acceleration div(S) / rho at the current positions and stress (for the
  // projection's predicted solid velocity). Rebuilds the solid neighbour list.
  const std::vector<Vec2>& elasticAcceleration(World& w);

  // Advances the elastic particles over dt in `substeps` equal sub-steps holding
  // `held` (per real particle: the fluid's pressure and viscous accelerations plus the body
  // force). Afterwards ps.v of an elastic particle is its average velocity over dt and
  // solid.v_end its velocity at the end. Clamped particles keep u = 0. The pairs are those
  // elasticAcceleration listed this step (listed afresh if there are none for these
  // particles).
  void advance(World& w, Real dt, int substeps, const std::vector<Vec2>& held);

  // NaN in the solid, or a solid particle faster than the solid's wave speed: the run stops
  // with a diagnosis (checkStability covers the fluid).
  std::optional<Diagnosis> check(const World& w) const;

 private:
  void stressDivergence();  // accel_ from the patch's stress, B_ and pairs

  Real c2_ = 0;                       // bulk sound speed squared (0: the projection's pressure)
  void solidPressure();               // patch_.p from patch_.rho (with c2_ > 0)
  std::vector<Real> G_, eps_, rho0_;  // per scene body
  Real h_s_ = 0, c_max_ = 0, dt_limit_ = 0;
  AnyKernel kernel_;
  ArtificialStressParams as_;
  CellList cells_;
  SolidPatch patch_;  // the elastic particles and their same-body pairs (plus a skin)
  // Per patch particle.
  std::vector<Mat2> B_, L_, sigma_B_, R_;
  std::vector<Vec2> accel_, held_, vsum_;
  std::vector<Vec2> accel_full_;  // per real particle: elasticAcceleration's answer
};

}  // namespace mitralsph
