#include "mitralsph/schemes/wcsph_scheme.hpp"

#include <algorithm>
#include <cmath>

#include "mitralsph/operators/body_force.hpp"
#include "mitralsph/operators/coupling_operators.hpp"
#include "mitralsph/operators/fluid_operators.hpp"
#include "mitralsph/operators/particle_shifting.hpp"
#include "mitralsph/schemes/solid_substepper.hpp"
#include "mitralsph/sim/particle_builder.hpp"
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
  if (!w.scene.fluid || w.solid.empty()) return;
  solid_ = std::make_unique<SolidSubstepper>(w, c0_);
  for (const Body& b : w.scene.bodies) {
    body_density_.push_back(b.material ? b.material->density : wp_.rho0);
    body_spacing_.push_back(bodySpacing(w.scene, b));
  }
}

WcsphScheme::~WcsphScheme() = default;

Real WcsphScheme::acousticTimeStep(const World& w) const {
  // With elastic bodies half that: their sub-steps hold the fluid's force over the fluid step,
  // and the light solid particles at the interface (m_s / m_f = (dx_s / dx)^2) oscillate
  // against the fluid's bulk faster than the fluid's own acoustic mode. At 0.25 the test
  // resolution's leaflet went unstable for c0 >= 20 m/s (a rate growing with c0); at 0.125
  // c0 = 40 m/s matched the run without sub-steps to three digits at t = 0.03 s.
  const Real factor = solid_ ? 0.125 : 0.25;
  return factor * w.disc.h / (c0_ + maxParticleSpeed(w.ps));
}

// Pressure of every particle at the current density: the equation of state for the fluid,
// extrapolation for walls and inlet buffers, the prescribed pressure for outlet buffers.
void WcsphScheme::boundaryState(World& w) {
  ParticleSet& ps = w.ps;
  fluidPressureFromDensity(ps, wp_);
  if (solid_) {
    solidPressureFromDensity(ps, wp_, rest_);
    extrapolateBoundaryPressure(ps, w.nl, wp_, &shield_.side, &shield_.fluid_side);
  } else {
    extrapolateBoundaryPressure(ps, w.nl, wp_);
  }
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
  //    Thin bodies: their mid-surfaces and the fluid pairs that reach through them.
  if (w.step == 0) prepareOpenBoundaries(w.open, ps, w.t, w.solid.empty());
  w.rebuildNeighbourhood();
  const Index n = ps.n_real;
  const FluidShield* shield = nullptr;
  if (solid_) {
    surfaces_ = buildMidSurfaces(ps, w.solid);
    shieldAcrossSurfaces(ps, w.nl, surfaces_, 2 * w.disc.h, shield_);
    setShieldVelocity(ps, w.solid, surfaces_, ps.v, shield_);
    restDensities(ps, body_density_, wp_.rho0, rest_);
    // Given even when no pair reaches through a body: the fluid's rows then still take the
    // solid as a wall (computeWcsphRates); the reaction has nothing to return.
    shield = &shield_;
  }

  // 1. First force evaluation at (x_n, u_n, rho_n).
  boundaryState(w);
  computeInverseDensity(ps, inv_rho_);
  computeWcsphRates(ps, w.nl, wp_, inv_rho_, acc_, drho_, shield);
  if (shield) addShieldReaction(w);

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
  if (solid_) solidPredictor(w, half);
  ps.syncImages(ps.v);
  refreshPairGeometry(ps.x, n, w.kernel, w.nl);
  const NeighborList& nl = w.nl;

  // 3. Second force evaluation at the half step.
  if (shield) setShieldVelocity(ps, w.solid, surfaces_, ps.v, shield_);
  boundaryState(w);
  computeInverseDensity(ps, inv_rho_);
  computeWcsphRates(ps, nl, wp_, inv_rho_, acc_, drho_, shield);
  if (shield) addShieldReaction(w);
  if (want_forces) {
    const ViscousParams vp{wp_.mu, wp_.eta2, wp_.da_min};
    report.body_forces = fluidForceOnBodies(ps, nl, vp, static_cast<int>(w.scene.bodies.size()));
    // An elastic body's is the force this step applies to it: its particles' fluid pressure
    // and viscous terms and the shield's reaction (the pairs' own sum above takes the solid's
    // pressure, which the fluid does not see, and misses the shield).
    if (solid_) {
      for (std::size_t b = 0; b < w.scene.bodies.size(); ++b)
        if (w.scene.bodies[b].kind == Body::Kind::elastic) report.body_forces[b].setZero();
      for (Index i = 0; i < n; ++i)
        if (ps.kind[i] == Kind::elastic)
          report.body_forces[ps.body[i]] += ps.m[i] * (acc_[i] - wp_.g);
    }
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
  // An inlet's sponge layer relaxes u_{n+1} towards the inflow (OpenBoundary::sponge).
  for (const OpenBoundary& ob : w.open) ob.sponge(ps, w.t + dt, dt, ps.v);
  if (solid_) {
    // The solid over the step from x_n: sub-steps of its deviatoric stress holding the half
    // step's pressure, viscous and body-force accelerations of the fluid (the midpoint
    // rule's); its own pressure and density evolve in them. ps.v becomes the solid's average
    // velocity over the step, the one the fluid sees next.
    for (Index i = 0, a = 0; i < n; ++i) {
      if (ps.kind[i] != Kind::elastic) continue;
      ps.x[i] = x_solid_[a++];
    }
    report.solid_substeps =
        std::max(1, static_cast<int>(std::ceil(dt / solid_->timeStep() - 1e-9)));
    solid_->advance(w, dt, report.solid_substeps, acc_);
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
  sh.buffers = true;  // the buffers shift too, along their side (alongOpenSides)
  if (sh.A > 0) {
    computeInverseDensity(ps, inv_rho_);
    computeShiftingDisplacement(ps, nl, sh, inv_rho_, shift_);
    alongOpenSides(w.open, ps, shift_);
  }
#pragma omp parallel for schedule(static) if (parallel)
  for (Index i = 0; i < n; ++i) {
    if (!moves(ps.kind[i])) continue;
    ps.x[i] += half * ps.v[i];
    if (sh.A > 0) ps.x[i] += shift_[i];
  }
  ps.dropImages();
  if (solid_) {
    // No fluid particle stays inside a thin body or behind it, then the count of those that
    // crossed anyway (leaflet_guard.hpp).
    const ThinBodyGuard g =
        guardThinBodies(ps, w.solid, body_spacing_, shield_.fluid_side, 2 * w.disc.h,
                        w.scene.method.no_penetration, side_after_);
    report.put_back = g.put_back;
    report.crossings = g.crossings;
  }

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
  w.solid.resize(ps.n_real);
  if (std::find(remove_.begin(), remove_.end(), 1) != remove_.end()) {
    ps.removeReal(remove_);
    w.solid.removeReal(remove_);
  }
  w.t += dt;
  ++w.step;
  return report;
}

// The body takes back what its shield gives the fluid (computeShieldReaction).
void WcsphScheme::addShieldReaction(World& w) {
  computeShieldReaction(w.ps, w.nl, wp_, w.solid, surfaces_, shield_, reaction_);
  for (Index i = 0; i < w.ps.n_real; ++i)
    if (w.ps.kind[i] == Kind::elastic) acc_[i] += reaction_[i];
}

// The elastic particles to the half step, for the second force evaluation: from the velocity
// they ended the last sub-step with, u_{n+1/2} = v_end + dt/2 (a_n + div(S_n) / rho), and
// x_{n+1/2} = x_n + dt/2 v_end (their images by the same displacement, mirrored); the clamp
// holds. x_n is kept for the sub-steps.
void WcsphScheme::solidPredictor(World& w, Real half) {
  ParticleSet& ps = w.ps;
  const std::vector<Vec2>& a_el = solid_->elasticAcceleration(w);
  x_solid_.clear();
  disp_.assign(ps.size(), Vec2::Zero());
  for (Index i = 0; i < ps.n_real; ++i) {
    if (ps.kind[i] != Kind::elastic) continue;
    x_solid_.push_back(ps.x[i]);
    if (w.solid.clamped[i]) {
      ps.v[i] = Vec2::Zero();
      continue;
    }
    const Vec2 v_end = w.solid.v_end[i];
    disp_[i] = half * v_end;
    ps.x[i] += disp_[i];
    ps.v[i] = v_end + half * (acc_[i] + a_el[i]);
  }
  ps.syncImages(disp_);
  for (Index i = ps.n_real; i < ps.size(); ++i)
    if (ps.kind[i] == Kind::elastic) ps.x[i] += disp_[i];
}

std::size_t WcsphScheme::scratchBytes() const {
  return (acc_.capacity() + v_old_.capacity() + shift_.capacity() + x_solid_.capacity() +
          disp_.capacity() + shield_.v.capacity()) *
             sizeof(Vec2) +
         (drho_.capacity() + rho_old_.capacity() + inv_rho_.capacity() + rest_.capacity()) *
             sizeof(Real) +
         shield_.across.capacity();
}

}  // namespace mitralsph
