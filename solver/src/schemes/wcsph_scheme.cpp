#include "mitralsph/schemes/wcsph_scheme.hpp"

#include <algorithm>
#include <cmath>

#include "mitralsph/operators/body_force.hpp"
#include "mitralsph/operators/fluid_operators.hpp"
#include "mitralsph/operators/particle_shifting.hpp"
#include "mitralsph/sim/time_step.hpp"

namespace mitralsph {

namespace {

// Only fluid and buffer particles move; walls stay where they are.
bool moves(Kind k) {
  return isFluidPhase(k);
}

}  // namespace

Real wcsphReferenceSpeed(const World& w) {
  Real u = speedBound(w);
  const Real a = w.scene.body_force.maxMagnitude();
  if (a > 0 && w.scene.fluid) {
    const Real H = std::min(w.scene.domain.height, w.scene.domain.length);
    const Real nu = w.scene.fluid->viscosity / w.scene.fluid->density;
    u = std::max(u, std::min(a * H * H / (8 * nu), std::sqrt(a * H)));
  }
  return u;
}

Real wcsphSoundSpeed(const World& w) {
  if (w.scene.method.sound_speed > 0) return w.scene.method.sound_speed;
  const Real u = wcsphReferenceSpeed(w);
  // Nothing declared moves: any c0 keeps the fluid at rest; 1 m/s keeps the step finite.
  return u > 0 ? 10 * u : 1.0;
}

WcsphScheme::WcsphScheme(const World& w) : c0_(wcsphSoundSpeed(w)) {
  const Real u = wcsphReferenceSpeed(w);
  u_ref_ = u > 0 ? u : 0.1 * c0_;
  wp_.rho0 = w.disc.rho0;
  wp_.c2 = c0_ * c0_;
  wp_.mu = w.scene.fluid ? w.scene.fluid->viscosity : 0;
  wp_.eta2 = w.eta2();
  wp_.da_min = 0.5 * std::min(w.disc.dx, w.disc.dy);
  wp_.delta_hc0 = w.scene.method.density_diffusion * w.disc.h * c0_;
}

Real WcsphScheme::acousticTimeStep(const World& w) const {
  return 0.25 * w.disc.h / (c0_ + maxParticleSpeed(w.ps));
}

// Pressure of every particle at the current density: the equation of state for the fluid,
// extrapolation for walls and inlet buffers, the prescribed pressure for outlet buffers.
void WcsphScheme::boundaryState(World& w) {
  ParticleSet& ps = w.ps;
  fluidPressureFromDensity(ps, wp_);
  extrapolateBoundaryPressure(ps, w.nl, wp_);
  for (const OpenBoundary& ob : w.open) {
    if (ob.isInlet()) continue;
    for (Index i = 0; i < ps.n_real; ++i) {
      if (ps.kind[i] != ob.kind() || ob.frame().xi(ps.x[i]) >= 0) continue;
      ps.p[i] = ob.outletPressure();
      ps.rho[i] = wp_.rho0 + ps.p[i] / wp_.c2;
    }
  }
  ps.syncImages(ps.p);
  ps.syncImages(ps.rho);
}

StepReport WcsphScheme::step(World& w, Real dt, bool want_forces) {
  ParticleSet& ps = w.ps;
  StepReport report;
  report.pressure.converged = true;
  wp_.g = w.scene.body_force.at(w.t);
  const Real half = 0.5 * dt;

  // 0. Neighbourhood at x_n, built once for the step. Buffers carry their velocity at t.
  if (w.step == 0) prepareOpenBoundaries(w.open, ps, w.t, w.solid.empty());
  w.rebuildNeighbourhood();
  const Index n = ps.n_real;

  // 1. First force evaluation at (x_n, u_n, rho_n).
  boundaryState(w);
  computeInverseDensity(ps, inv_rho_);
  computeWcsphRates(ps, w.nl, wp_, inv_rho_, acc_, drho_);

  // 2. Predictor to the half step: x_{n+1/2} = x_n + dt/2 u_n (images move with their owners,
  //    whose velocity they carry), u_{n+1/2} = u_n + dt/2 a_n, rho_{n+1/2} = rho_n + dt/2 drho_n.
  // (The per-particle loops run on the threads too: left serial, the second thread waited
  // through them, 14% of a two-thread step in libgomp's spin.)
  const bool parallel = n > kParallelThreshold;
#pragma omp parallel for schedule(static) if (parallel)
  for (Index i = 0; i < ps.size(); ++i)
    if (moves(ps.kind[i])) ps.x[i] += half * ps.v[i];
  v_old_.assign(ps.v.begin(), ps.v.begin() + n);
  rho_old_.assign(ps.rho.begin(), ps.rho.begin() + n);
#pragma omp parallel for schedule(static) if (parallel)
  for (Index i = 0; i < n; ++i) {
    if (ps.kind[i] != Kind::fluid) continue;
    ps.v[i] += half * acc_[i];
    ps.rho[i] += half * drho_[i];
  }
  ps.syncImages(ps.v);
  refreshPairGeometry(ps.x, n, w.kernel, w.nl);
  const NeighborList& nl = w.nl;

  // 3. Second force evaluation at the half step.
  boundaryState(w);
  computeInverseDensity(ps, inv_rho_);
  computeWcsphRates(ps, nl, wp_, inv_rho_, acc_, drho_);
  if (want_forces) {
    const ViscousParams vp{wp_.mu, wp_.eta2, wp_.da_min};
    report.body_forces = fluidForceOnBodies(ps, nl, vp, static_cast<int>(w.scene.bodies.size()));
  }

  // 4. Corrector: u_{n+1} = u_n + dt a_{n+1/2}, rho_{n+1} = rho_n + dt drho_{n+1/2},
  //    x_{n+1} = x_{n+1/2} + dt/2 u_{n+1} (= x_n + dt (u_n + u_{n+1}) / 2). Buffers take their
  //    velocity at t + dt and move by the same rule.
#pragma omp parallel for schedule(static) if (parallel)
  for (Index i = 0; i < n; ++i) {
    if (ps.kind[i] != Kind::fluid) continue;
    ps.v[i] = v_old_[i] + dt * acc_[i];
    ps.rho[i] = rho_old_[i] + dt * drho_[i];
  }
  prepareOpenBoundaries(w.open, ps, w.t + dt, w.solid.empty());
  ShiftingParams sh;
  sh.A = w.scene.method.shifting;
  sh.h = w.disc.h;
  sh.dt = dt;
  sh.W_dx = std::visit([&](const auto& k) { return k.W(w.disc.dx); }, w.kernel);
  sh.max_shift = 0.2 * std::min(w.disc.dx, w.disc.dy);
  // delta+-SPH's shifting (Sun, Colagrossi, Marrone & Zhang 2017): the same diffusion for
  // every particle, D = CFL Ma (2h)^2 = 4 h U dt at Ma = U / c0, i.e. Lind's form with the
  // flow's reference speed in place of |u_a| (A = 4 is Sun's coefficient). With |u_a| the
  // stagnation points of a vortex, where the tensile instability clumps particles, were not
  // shifted at all: the Taylor-Green decay rate came out 48% high at 50^2, 0.06% with this.
  sh.speed = u_ref_;
  if (sh.A > 0) {
    computeInverseDensity(ps, inv_rho_);
    computeShiftingDisplacement(ps, nl, sh, inv_rho_, shift_);
  }
#pragma omp parallel for schedule(static) if (parallel)
  for (Index i = 0; i < n; ++i) {
    if (!moves(ps.kind[i])) continue;
    ps.x[i] += half * ps.v[i];
    if (sh.A > 0 && ps.kind[i] == Kind::fluid) ps.x[i] += shift_[i];
  }
  ps.dropImages();

  // 5. Boundaries after the move: periodic wrap, symmetry reflection, buffer exchange.
  w.images.wrapReal(ps);
  remove_.assign(ps.n_real, 0);
  for (OpenBoundary& ob : w.open) {
    spawned_.clear();
    ob.exchange(ps, dt, remove_, spawned_);
    for (const OpenBoundary::Spawn& sp : spawned_) {
      ps.add(ob.kind(), sp.x, sp.v, w.disc.mass, wp_.rho0, w.next_id++);
      remove_.push_back(0);
    }
  }
  if (std::find(remove_.begin(), remove_.end(), 1) != remove_.end()) ps.removeReal(remove_);
  w.t += dt;
  ++w.step;
  return report;
}

std::size_t WcsphScheme::scratchBytes() const {
  return (acc_.capacity() + v_old_.capacity() + shift_.capacity()) * sizeof(Vec2) +
         (drho_.capacity() + rho_old_.capacity() + inv_rho_.capacity()) * sizeof(Real);
}

}  // namespace mitralsph
