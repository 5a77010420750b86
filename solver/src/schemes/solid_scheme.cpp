#include "mitralsph/schemes/solid_scheme.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "mitralsph/materials/saint_venant_kirchhoff.hpp"
#include "mitralsph/scene/scene_json.hpp"
#include "mitralsph/sim/stability_checks.hpp"

namespace mitralsph {

SolidScheme::SolidScheme(const World& w) {
  const Scene& scene = w.scene;
  moduli_.resize(scene.bodies.size());
  epsilon_.assign(scene.bodies.size(), 0);
  total_lagrangian_.assign(scene.bodies.size(), 0);
  std::vector<SceneProblem> problems;
  Real eps_max = 0;
  for (std::size_t b = 0; b < scene.bodies.size(); ++b) {
    const Body& body = scene.bodies[b];
    if (body.kind != Body::Kind::elastic || !body.material) continue;
    if (body.material->poisson_ratio >= 0.5) {
      problems.push_back(
          {"/bodies/" + std::to_string(b) + "/material/poisson_ratio", "not_supported",
           "an incompressible solid (poisson_ratio 0.5) takes its pressure from the fluid's "
           "projection, so it needs a fluid; in a solid-only scene give a compressible "
           "material (poisson_ratio < 0.5, e.g. 0.49)"});
      continue;
    }
    moduli_[b] = elasticModuli(*body.material);
    total_lagrangian_[b] = body.material->formulation == Material::Formulation::total_lagrangian;
    (total_lagrangian_[b] ? any_total_ : any_updated_) = true;
    epsilon_[b] = total_lagrangian_[b] ? 0 : body.material->artificial_stress;
    eps_max = std::max(eps_max, epsilon_[b]);
    c_max_ = std::max(c_max_, moduli_[b].waveSpeed());
  }
  if (!problems.empty()) throw SceneError(std::move(problems));
  // f_ab = W(r_ab) / W(dx) with the lattice spacing (Monaghan 2000: the initial spacing).
  const Real dx = std::max(w.disc.dx, w.disc.dy);
  const Real W_dx = std::visit([&](const auto& k) { return k.W(dx); }, w.kernel);
  as_.inv_W_dx = eps_max > 0 ? 1 / W_dx : 0;
  as_.alpha = kArtificialViscosity;
  as_.c = c_max_;
  as_.h = w.disc.h;
}

Real SolidScheme::solidTimeStep(const World& w) const {
  return c_max_ > 0 ? kTimeStepFactor * w.disc.h / c_max_ : w.scene.time.output_interval;
}

StepReport SolidScheme::step(World& w, Real dt, bool want_forces) {
  ParticleSet& ps = w.ps;
  SolidState& sol = w.solid;
  const Vec2 g = w.scene.body_force.at(w.t);

  // 0. Neighbourhood at x_n (reorders particles and their solid state together). The
  //    total-Lagrangian bodies keep their reference neighbours and need none.
  if (any_updated_) w.rebuildNeighbourhood();
  const NeighborList& nl = w.nl;
  const Index n = ps.n_real;

  // Updated-Lagrangian bodies (the paper's), phases 1-3.
  // 1. Kernel correction B at x_n, velocity gradient of u_n (Bonet & Lok) and continuity.
  if (any_updated_) {
    computeKernelCorrection(ps, nl, B_);
    computeSolidVelocityGradient(ps, nl, ps.v, B_, L_);
    computeSolidDensityRate(ps, nl, ps.v, drho_);
  }

  // 2. Deviatoric stress by the Jaumann rate (Eqs. 5-7), density, pressure from the equation
  //    of state, total stress sigma = -p I + S (Eq. 4) and artificial stress (Monaghan 2000).
  sigma_.assign(n, Mat2::Zero());
  R_.assign(n, Mat2::Zero());
  for (Index i = 0; i < n && any_updated_; ++i) {
    if (ps.kind[i] != Kind::elastic || total_lagrangian_[ps.body[i]]) continue;
    const int b = ps.body[i];
    const ElasticModuli& e = moduli_[b];
    sol.S[i] = updateStress(sol.S[i], L_[i], e.G, dt);
    ps.rho[i] += dt * drho_[i];
    ps.p[i] = solidPressure(e, ps.rho[i]);
    sigma_[i] = sol.S[i].inPlane() - ps.p[i] * Mat2::Identity();
    R_[i] = artificialStress(sigma_[i], ps.rho[i], epsilon_[b]);
  }

  // 3. Momentum (Eqs. 3, 16, with the correction B): du/dt = div(sigma) / rho + g.
  if (any_updated_) {
    computeCorrectedStress(ps, sigma_, B_, sigma_B_);
    computeStressDivergence(ps, nl, sigma_B_, R_, as_, accel_);
  }

  // Total-Lagrangian bodies, phases 1-3 on the reference configuration.
  if (any_total_) totalLagrangianForce(w);

  // 4. Kick, then drift with the new velocity; the clamp holds its particles at rest. The
  //    damping term -c u of quasi-static runs (method.damping) is taken implicitly,
  //    u_{n+1} = (u_n + dt a) / (1 + c dt), so it is stable for any rate.
  ps.dropImages();
  const Real damp = 1 / (1 + w.scene.method.damping * dt);
  for (Index i = 0; i < n; ++i) {
    if (ps.kind[i] != Kind::elastic) continue;
    if (sol.clamped[i]) {
      ps.v[i] = Vec2::Zero();
      continue;
    }
    const Vec2& a = total_lagrangian_[ps.body[i]] ? tl_accel_[i] : accel_[i];
    ps.v[i] = damp * (ps.v[i] + dt * (a + g));
    ps.x[i] += dt * ps.v[i];
  }
  w.t += dt;
  ++w.step;

  StepReport rep;
  rep.pressure.converged = true;  // no pressure equation
  if (want_forces) rep.body_forces.assign(w.scene.bodies.size(), Vec2::Zero());
  return rep;
}

void SolidScheme::totalLagrangianForce(World& w) {
  ParticleSet& ps = w.ps;
  SolidState& sol = w.solid;
  const Index n = ps.n_real;
  // 1. Second-order gradient weights G_ij at the reference positions X = x0 (once; again
  //    after the world reorders its particles).
  if (!ref_.builtFor(ps))
    buildReferenceGradient(w.scene, ps, sol, total_lagrangian_, w.kernel, ref_);

  // 2. Deformation gradient F = I + grad_X u, u_n = x_n - X (mirrored across the clamp face),
  //    and the St Venant-Kirchhoff stress P = F S(E); clamped particles carry none. The Cauchy
  //    parts give the output's density rho0 / det F, pressure and deviatoric stress.
  computeDeformationGradient(ps, sol, ref_, F_);
  P_.assign(n, Mat2::Zero());
  for (Index i = 0; i < n; ++i) {
    if (ps.kind[i] != Kind::elastic || !total_lagrangian_[ps.body[i]]) continue;
    const ElasticModuli& e = moduli_[ps.body[i]];
    if (!sol.clamped[i]) P_[i] = firstPiolaKirchhoff(F_[i], e);
    const CauchyParts c = cauchyParts(F_[i], e);
    ps.rho[i] = e.rho0 / F_[i].determinant();
    ps.p[i] = c.p;
    sol.S[i] = c.S;
  }

  // 3. Momentum: the conjugate force of the discrete strain energy, du/dt = div_X P / rho0.
  computeTotalLagrangianForce(ps, ref_, P_, tl_accel_);
}

std::optional<Diagnosis> SolidScheme::checkSolid(const World& w) const {
  const ParticleSet& ps = w.ps;
  Index worst = -1;
  Real worst_value = 0;
  std::string reason;
  for (Index i = 0; i < ps.n_real; ++i) {
    if (ps.kind[i] != Kind::elastic) continue;
    const Stress4& S = w.solid.S[i];
    const Real speed = ps.v[i].norm();
    const bool bad = !std::isfinite(speed) || !ps.x[i].allFinite() || !std::isfinite(S.norm());
    if (bad) {
      worst = i, reason = "nan", worst_value = speed;
      break;
    }
    const Real rel = std::abs(ps.rho[i] / moduli_[ps.body[i]].rho0 - 1);
    if (speed > c_max_ && speed > worst_value)
      worst = i, reason = "velocity_blowup", worst_value = speed;
    if (reason.empty() && rel > 0.5) worst = i, reason = "density_drift", worst_value = rel;
  }
  if (worst < 0) return std::nullopt;
  Diagnosis d;
  d.reason = reason;
  std::ostringstream lim, msg;
  if (reason == "nan") {
    lim << "finite position, velocity and stress of every solid particle";
    msg << "a solid particle's state became NaN";
  } else if (reason == "velocity_blowup") {
    lim << "solid speed <= the fastest wave speed " << c_max_ << " m/s";
    msg << "solid velocity blew up (" << worst_value << " m/s)";
  } else {
    lim << "|rho / rho0 - 1| <= 0.5 for solid particles";
    msg << "solid density drifted by " << 100 * worst_value << "%";
  }
  msg << " at step " << w.step << ", t = " << w.t << " s";
  d.limit = lim.str();
  d.message = msg.str();
  d.step = w.step;
  d.time = w.t;
  d.particles.push_back(describeParticle(ps, worst, worst_value));
  return d;
}

}  // namespace mitralsph
