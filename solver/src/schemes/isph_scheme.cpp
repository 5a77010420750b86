#include "mitralsph/schemes/isph_scheme.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "mitralsph/boundaries/leaflet_guard.hpp"
#include "mitralsph/operators/body_force.hpp"
#include "mitralsph/operators/coupling_operators.hpp"
#include "mitralsph/operators/fluid_operators.hpp"
#include "mitralsph/operators/particle_shifting.hpp"
#include "mitralsph/schemes/solid_substepper.hpp"
#include "mitralsph/sim/particle_builder.hpp"
#include "mitralsph/sim/time_step.hpp"

namespace mitralsph {

IsphScheme::IsphScheme(const World& w)
    : mu_(w.scene.fluid ? w.scene.fluid->viscosity : 0), rho0_(w.disc.rho0) {
  pressure_.setPreconditioner(w.scene.method.pressure_solver == Method::PressureSolver::ilu
                                  ? PressureSolver::Preconditioner::ilu
                                  : PressureSolver::Preconditioner::multigrid);
  if (!w.scene.fluid || w.solid.empty()) return;
  solid_ = std::make_unique<SolidSubstepper>(w);
  for (const Body& b : w.scene.bodies) {
    body_density_.push_back(b.material ? b.material->density : rho0_);
    body_spacing_.push_back(bodySpacing(w.scene, b));
  }
}

IsphScheme::~IsphScheme() = default;

StepReport IsphScheme::step(World& w, Real dt, bool want_forces) {
  ParticleSet& ps = w.ps;
  StepReport report;
  const Vec2 g = w.scene.body_force.at(w.t);

  // 0. Neighbourhood at x_t, summation density (Eq. 9). Buffer velocities are those at t,
  //    set at the end of the previous step.
  if (w.step == 0) prepareOpenBoundaries(w.open, ps, w.t, w.solid.empty());
  neighbourhoodAndDensity(w);
  relaxation_dt_ = referenceTimeStep(w);
  const NeighborList& nl = w.nl;
  const Index n = ps.n_real;
  if (solid_) {
    setShieldVelocity(ps, w.solid, surfaces_, ps.v, shield_);
    // The summation's error at t = 0 is measured once; a fluid particle's share of it fades
    // once the particle has left the bodies, over kOffsetFadeSteps reference steps (a 2.5%
    // offset then changes the source by ~0.1% per step, no kick).
    if (w.step == 0)
      initialDensityOffsets(ps, rest_, w.solid.density_offset);
    else
      fadeDensityOffsets(ps, nl, std::exp(-dt / (kOffsetFadeSteps * relaxation_dt_)),
                         w.solid.density_offset);
  }

  // 1. Predictor (Eqs. 14, 17): u* = u_t + dt (T_f + g) for the fluid; boundaries keep
  //    their prescribed velocity.
  const ViscousParams vp{mu_, w.eta2(), 0.5 * std::min(w.disc.dx, w.disc.dy)};
  const FluidShield* shield = shield_.active() ? &shield_ : nullptr;
  computeViscousAcceleration(ps, nl, vp, visc_, shield);
  u_old_.assign(ps.v.begin(), ps.v.begin() + n);
  u_star_.resize(ps.size());
  for (Index i = 0; i < n; ++i)
    u_star_[i] = ps.kind[i] == Kind::fluid ? ps.v[i] + dt * (visc_[i] + g) : ps.v[i];
  // An inlet's sponge layer relaxes u* towards the inflow (OpenBoundary::sponge); the
  // projection then keeps it divergence-free.
  for (const OpenBoundary& ob : w.open) ob.sponge(ps, w.t + dt, dt, u_star_);
  if (solid_) {
    // The solid's predicted velocity adds its elastic acceleration at x_n (from the velocity
    // it ended the last sub-step with); the clamp holds.
    const std::vector<Vec2>& a_el = solid_->elasticAcceleration(w);
    for (Index i = 0; i < n; ++i)
      if (ps.kind[i] == Kind::elastic)
        u_star_[i] = w.solid.clamped[i] ? Vec2(Vec2::Zero())
                                        : Vec2(w.solid.v_end[i] + dt * (visc_[i] + g + a_el[i]));
  }
  // Steps 2-4 are one pass. The projection models the solid as moving under the pressure
  // gradient alone; its elastic response comes in the sub-steps after it. With elastic
  // bodies each further pass restarts the solid from t and gives the projection the velocity
  // the sub-steps produced (u*_s = v_s - dt a_p), so that fluid and solid agree on where the
  // solid goes (a fixed-point iteration on the elastic part; the pressure stays monolithic).
  const int passes = solid_ ? w.scene.method.coupling_passes : 1;
  if (passes > 1) {
    ustar_base_ = u_star_;
    x_start_.assign(ps.x.begin(), ps.x.begin() + n);
    v_end_start_ = w.solid.v_end;
    S_start_ = w.solid.S;
  }
  for (int pass = 0; pass < passes; ++pass) {
    if (pass > 0) {
      u_star_ = ustar_base_;
      for (Index i = 0; i < n; ++i) {
        if (ps.kind[i] != Kind::elastic) continue;
        u_star_[i] = w.solid.clamped[i] ? Vec2(Vec2::Zero()) : Vec2(ps.v[i] - dt * dp_solid_[i]);
        ps.x[i] = x_start_[i];
      }
      w.solid.v_end = v_end_start_;
      w.solid.S = S_start_;
    }
    if (!project(w, dt, g, pass > 0, report)) return report;
  }
  if (want_forces)
    report.body_forces = fluidForceOnBodies(ps, nl, vp, static_cast<int>(w.scene.bodies.size()));

  // 5. XSPH (Eq. 26) and the central-difference position update (Eq. 27). Buffers take
  //    their velocity at t + dt (prescribed, or extrapolated from the corrected fluid) and
  //    move by the same rule, so the interface neither opens nor compresses.
  computeXsphVelocity(ps, nl, w.scene.method.xsph_epsilon, u_xsph_, shield);
  prepareOpenBoundaries(w.open, ps, w.t + dt, w.solid.empty());
  ShiftingParams sh;
  sh.A = w.scene.method.shifting;
  sh.h = w.disc.h;
  sh.dt = dt;
  sh.W_dx = std::visit([&](const auto& k) { return k.W(w.disc.dx); }, w.kernel);
  sh.max_shift = 0.2 * std::min(w.disc.dx, w.disc.dy);
  sh.buffers = true;  // the buffers shift too, along their side (alongOpenSides)
  computeInverseDensity(ps, inv_rho_);
  computeShiftingDisplacement(ps, nl, sh, inv_rho_, shift_);
  alongOpenSides(w.open, ps, shift_);
  for (Index i = 0; i < n; ++i) {
    if (ps.kind[i] == Kind::fluid)
      ps.x[i] += 0.5 * dt * (u_xsph_[i] + u_old_[i]) + shift_[i];
    else if (ps.kind[i] == Kind::inlet_buffer || ps.kind[i] == Kind::outlet_buffer)
      ps.x[i] += 0.5 * dt * (ps.v[i] + u_old_[i]) + shift_[i];
  }
  ps.dropImages();
  if (solid_) {
    // No fluid particle stays inside a thin body or behind it (leaflet_guard.hpp), then the
    // count of those that crossed anyway (zero unless the guard missed one).
    const ThinBodyGuard g =
        guardThinBodies(ps, w.solid, body_spacing_, shield_.fluid_side, 2 * w.disc.h,
                        w.scene.method.no_penetration, side_after_);
    report.put_back = g.put_back;
    report.crossings = g.crossings;
  }

  // 6. Boundaries after the move: periodic wrap, symmetry reflection, buffer exchange.
  w.images.wrapReal(ps);
  remove_.assign(ps.n_real, 0);
  for (OpenBoundary& ob : w.open) {
    spawned_.clear();
    ob.exchange(ps, dt, remove_, spawned_);
    for (const OpenBoundary::Spawn& sp : spawned_) {
      ps.add(ob.kind(), sp.x, sp.v, w.disc.mass, rho0_, w.next_id++);
      remove_.push_back(0);
    }
  }
  w.solid.resize(ps.n_real);
  if (std::find(remove_.begin(), remove_.end(), 1) != remove_.end()) {
    ps.removeReal(remove_);
    w.solid.removeReal(remove_);
  }
  w.t += dt;
  ++w.step;
  return report;
}

// Steps 2-4 of the projection (Eqs. 19, 22, 24, 25) from u* (u_star_), then the solid's
// sub-steps over the step. `again`: a further coupling pass over the same particles.
bool IsphScheme::project(World& w, Real dt, const Vec2& g, bool again, StepReport& report) {
  ParticleSet& ps = w.ps;
  const NeighborList& nl = w.nl;
  const Index n = ps.n_real;
  const FluidShield* shield = shield_.active() ? &shield_ : nullptr;
  ps.syncImages(u_star_);

  // 2. Intermediate density from continuity (Eq. 19).
  // (Every pass starts from the solid's positions at t: the step's mid-surfaces hold.)
  if (shield) setShieldVelocity(ps, w.solid, surfaces_, u_star_, shield_);
  computeDensityRate(ps, nl, u_star_, drho_, shield);

  // 3. Pressure Poisson equation (Eqs. 13, 22), boundary rows from the boundaries.
  // The density error's share per step: the paper corrects all of it in every step (1). Its
  // correcting velocity, dt grad(p) / rho with p ~ (rho0 - rho) / dt^2, grows like 1/dt at a
  // fixed error, so a step shorter than the CFL limit's made the coupled leaflet less stable
  // (CFL 0.05 at the test resolution: blow-up at t = 0.085 s). Weighted by dt / dt_ref, the
  // error is corrected over the reference step's time whatever the step (a relaxation in
  // time); at the default CFL it is the paper's 1 but on the steps shortened to land on an
  // output.
  const PressureInput in = pressureInput(
      w, dt, g, w.scene.method.density_relaxation * std::min<Real>(1, dt / relaxation_dt_), true);
  report.pressure = pressure_.solve(ps, nl, in, w.layout_unchanged || again);
  if (!report.pressure.converged) return false;

  // 4. Projection (Eqs. 24, 25): u_{t+dt} = u* - dt grad(P) / rho.
  ps.v = u_star_;  // the pressure gradient acts on u*
  computePressureAcceleration(ps, nl, w.scene.method.pressure_gradient, dp_, shield);
  for (Index i = 0; i < n; ++i)
    if (ps.kind[i] == Kind::fluid) ps.v[i] += dt * dp_[i];
  if (solid_) {
    // The solid over the step: sub-steps of its deviatoric stress, holding the fluid's
    // pressure and viscous accelerations and the body force.
    dp_solid_.assign(dp_.begin(), dp_.begin() + n);
    for (Index i = 0; i < n; ++i) dp_[i] += visc_[i] + g;
    // (advance() starts the solid from its velocity at the end of the last sub-step, not u*.)
    report.solid_substeps =
        std::max(1, static_cast<int>(std::ceil(dt / solid_->timeStep() - 1e-9)));
    solid_->advance(w, dt, report.solid_substeps, dp_);
  }
  ps.syncImages(ps.v);
  return true;
}

// Step 0: the neighbourhood at the current positions, the thin bodies' mid-surfaces and the
// pairs they shield, and the summation density (Eq. 9; in volume form with elastic bodies).
void IsphScheme::neighbourhoodAndDensity(World& w) {
  ParticleSet& ps = w.ps;
  w.rebuildNeighbourhood();
  if (solid_) {
    // The fluid pairs that reach through a thin body: they see the body instead
    // (leaflet_guard.hpp); the shield also keeps which side of it the fluid near it is on
    // (to count crossings).
    surfaces_ = buildMidSurfaces(ps, w.solid);
    shieldAcrossSurfaces(ps, w.nl, surfaces_, 2 * w.disc.h, shield_);
    restDensities(ps, body_density_, rho0_, rest_);
    computeContinuumDensity(ps, w.nl, w.W0(), rest_, ps.rho);
  } else {
    computeDensity(ps, w.nl, w.W0(), rho0_, ps.rho);
  }
}

// The pressure equation's input for this step's particles, from drho_: the outlets' pressure
// rows and (`accelerating`) the inlets' acceleration, which their buffer rows extrapolate.
PressureInput IsphScheme::pressureInput(World& w, Real dt, const Vec2& g, Real relaxation,
                                        bool accelerating) {
  const ParticleSet& ps = w.ps;
  const Index n = ps.n_real;
  dirichlet_.assign(n, std::numeric_limits<Real>::quiet_NaN());
  accel_.assign(n, Vec2::Zero());
  for (const OpenBoundary& ob : w.open)
    for (Index i = 0; i < n; ++i) {
      if (ps.kind[i] != ob.kind() || ob.frame().xi(ps.x[i]) >= 0) continue;
      if (!ob.isInlet())
        dirichlet_[i] = ob.outletPressure();
      else if (accelerating)
        accel_[i] = ob.acceleration(ps.x[i], w.t);
    }
  PressureInput in;
  in.rho0 = rho0_;
  in.dt = dt;
  in.eta2 = w.eta2();
  in.g = g;
  in.relaxation = relaxation;
  in.drho = &drho_;
  in.dirichlet = &dirichlet_;
  in.accel = &accel_;
  // With elastic bodies the source's mean stays. Taken over the fluid's rows it left the
  // solid's share of the divergence out and spread a uniform divergence over the channel
  // instead: over the default scene's period the mid-channel flow rate ran up to 69% of the
  // peak inflow off the inflow (rms 22%), now 8.7% (rms 3.9%). Weighted by volume over fluid
  // and solid rows it was right at the test resolution but 93% off in the default scene, whose
  // period then stopped at t = 0.30 s (measured 2026-12-21).
  in.remove_source_mean = !w.open.empty() && !solid_;
  // Nor are the open sides balanced (prepareOpenBoundaries), so with the density error's mean
  // dropped nothing held the fluid's volume: over the default scene's period it drifted
  // (the mean density -1%, then +1.7% in the second period) and the mid-channel flow rate
  // ran 8.7% of the peak inflow off the inflow. The mean is kept whole, as in the paper's
  // source: the mean density stays within 0.01% and the flow rate within 1.8% (rms 0.8%); a
  // fifth of it kept, 0.04% and 2.8%; at the test resolution to 0.12 s a twentieth 3.5%, whole
  // 2.45% (measured 2026-12-21).
  if (solid_ && !w.open.empty()) in.bias_kept = 1;
  if (solid_) in.rest_density = &rest_, in.density_offset = &w.solid.density_offset;
  in.shield = shield_.active() ? &shield_ : nullptr;
  if (solid_) in.clamped = &w.solid.clamped, in.side = &shield_.side;
  return in;
}

IsphScheme::Reprojection IsphScheme::reproject(World& w, Real dt, bool correct_solid) {
  ParticleSet& ps = w.ps;
  neighbourhoodAndDensity(w);
  const Index n = ps.n_real;
  const FluidShield* shield = shield_.active() ? &shield_ : nullptr;
  u_star_.assign(ps.v.begin(), ps.v.end());
  ps.syncImages(u_star_);
  if (shield) setShieldVelocity(ps, w.solid, surfaces_, u_star_, shield_);
  computeDensityRate(ps, w.nl, u_star_, drho_, shield);
  // The velocity's divergence alone (no density error, no body force, inlets held): what the
  // projection removes from a field that has none left should be nothing.
  const PressureInput in = pressureInput(w, dt, Vec2::Zero(), 0, false);
  if (!pressure_.solve(ps, w.nl, in, w.layout_unchanged).converged)
    throw std::runtime_error("reproject: the pressure equation did not converge");
  ps.v = u_star_;
  computePressureAcceleration(ps, w.nl, w.scene.method.pressure_gradient, dp_, shield);
  Reprojection r;
  for (Index i = 0; i < n; ++i) {
    const bool solid = correct_solid && ps.kind[i] == Kind::elastic && !w.solid.clamped[i];
    if (ps.kind[i] != Kind::fluid && !solid) continue;
    ps.v[i] += dt * dp_[i];
    if (solid) w.solid.v_end[i] = ps.v[i];
    if (const Real d = (ps.v[i] - u_star_[i]).norm(); d > r.change) r.change = d, r.particle = i;
  }
  ps.syncImages(ps.v);
  return r;
}

std::size_t IsphScheme::scratchBytes() const {
  const auto v2 = [](const std::vector<Vec2>& v) { return v.capacity() * sizeof(Vec2); };
  return v2(visc_) + v2(u_star_) + v2(u_old_) + v2(dp_) + v2(u_xsph_) + v2(accel_) +
         v2(ustar_base_) + v2(x_start_) + v2(v_end_start_) + v2(dp_solid_) +
         S_start_.capacity() * sizeof(Stress4) + shield_.across.capacity() + v2(shield_.v) +
         (drho_.capacity() + dirichlet_.capacity() + inv_rho_.capacity()) * sizeof(Real) +
         pressure_.memoryBytes();
}

}  // namespace mitralsph
