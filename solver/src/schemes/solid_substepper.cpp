#include "mitralsph/schemes/solid_substepper.hpp"

#include <algorithm>
#include <cmath>

#include "mitralsph/schemes/solid_scheme.hpp"
#include "mitralsph/sim/stability_checks.hpp"

namespace mitralsph {

namespace {

// The solid neighbour list is built once per fluid step with a skin: the relative motion of
// two particles of one body over a fluid step is a strain increment times their distance,
// far below 20% of the support; pair quantities are recomputed at every sub-step.
constexpr Real kSkin = 1.2;

}  // namespace

SolidSubstepper::SolidSubstepper(const World& w, Real bulk_sound_speed)
    : c2_(bulk_sound_speed * bulk_sound_speed), kernel_(CubicSpline(1)) {
  const Scene& scene = w.scene;
  G_.assign(scene.bodies.size(), 0);
  eps_.assign(scene.bodies.size(), 0);
  rho0_.assign(scene.bodies.size(), 0);
  Real dx_s = 0, eps_max = 0;
  for (std::size_t b = 0; b < scene.bodies.size(); ++b) {
    const Body& body = scene.bodies[b];
    if (body.kind != Body::Kind::elastic || !body.material) continue;
    G_[b] = body.material->shear_modulus;
    eps_[b] = body.material->artificial_stress;
    eps_max = std::max(eps_max, eps_[b]);
    dx_s = std::max(dx_s, bodySpacing(scene, body));
    rho0_[b] = body.material->density;
    // With the projection's pressure only the shear wave limits the explicit update; with
    // the solid's own bulk response the longitudinal wave, sqrt((K + 4G/3) / rho).
    const Real G = body.material->shear_modulus, rho = body.material->density;
    c_max_ = std::max(c_max_,
                      c2_ > 0 ? std::sqrt((rho * c2_ + 4.0 / 3.0 * G) / rho) : std::sqrt(G / rho));
  }
  h_s_ = kHOverDx * dx_s;
  kernel_ = makeKernel(scene.method.kernel, h_s_);
  dt_limit_ = c_max_ > 0 ? SolidScheme::kTimeStepFactor * h_s_ / c_max_ : 0;
  const Real W_dx = std::visit([&](const auto& k) { return k.W(dx_s); }, kernel_);
  as_.inv_W_dx = eps_max > 0 ? 1 / W_dx : 0;
  as_.alpha = SolidScheme::kArtificialViscosity;
  as_.c = c_max_;
  as_.h = h_s_;
}

void SolidSubstepper::solidPressure() {
  SolidPatch& P = patch_;
  if (c2_ <= 0) {
    P.p.clear();
    return;
  }
  P.rho0.resize(P.size());
  P.p.resize(P.size());
  for (Index a = 0; a < P.size(); ++a) {
    P.rho0[a] = rho0_[P.body[a]];
    P.p[a] = c2_ * (P.rho[a] - P.rho0[a]);
  }
}

const std::vector<Vec2>& SolidSubstepper::elasticAcceleration(World& w) {
  gatherSolidPatch(w.ps, w.solid, G_, eps_, patch_);
  solidPressure();
  // The artificial viscosity here sees the velocity the fluid saw over the last step (its
  // average over the sub-steps), the sub-steps their own.
  for (Index a = 0; a < patch_.size(); ++a) patch_.v[a] = w.ps.v[patch_.global[a]];
  buildPatchPairs(kSkin * 2 * h_s_, cells_, patch_);
  refreshPatchPairs(kernel_, as_, patch_);
  patchKernelCorrection(patch_, B_);
  stressDivergence();
  accel_full_.resize(w.ps.n_real);  // read only at elastic rows
  for (Index a = 0; a < patch_.size(); ++a) accel_full_[patch_.global[a]] = accel_[a];
  return accel_full_;
}

// accel_ = div(S) / rho with the correction B_ at the current positions and the artificial
// stress, from the current stress.
void SolidSubstepper::stressDivergence() {
  patchCorrectedStress(patch_, B_, sigma_B_);
  patchArtificialStress(patch_, R_);
  patchStressDivergence(patch_, sigma_B_, R_, as_, accel_);
}

void SolidSubstepper::advance(World& w, Real dt, int substeps, const std::vector<Vec2>& held) {
  // The pairs are elasticAcceleration's (built at x_n); the state is taken afresh, since a
  // coupling pass restarts the solid from t with the projection's new pressure, and so is the
  // pairs' geometry (a further pass would otherwise start from the last pass's last sub-step).
  gatherSolidPatch(w.ps, w.solid, G_, eps_, patch_);
  solidPressure();
  SolidPatch& P = patch_;
  const Index n = P.size();
  if (P.offset.size() != static_cast<std::size_t>(n) + 1)  // no list for these particles
    buildPatchPairs(kSkin * 2 * h_s_, cells_, P);
  const Real dts = dt / substeps;
  held_.resize(n);
  for (Index a = 0; a < n; ++a) held_[a] = held[P.global[a]];
  vsum_.assign(n, Vec2::Zero());
  for (int s = 0; s < substeps; ++s) {
    refreshPatchPairs(kernel_, as_, P);
    // Stress first (Jaumann, Eqs. 5-7) from the velocity gradient at the sub-step's start,
    // then the momentum with the new stress: the symplectic order of SolidScheme.
    patchKernelCorrection(P, B_);
    patchVelocityGradient(P, B_, L_);
    for (Index a = 0; a < n; ++a) P.S[a] = updateStress(P.S[a], L_[a], P.G[a], dts);
    if (c2_ > 0) {
      // The solid's own continuity, drho/dt = -rho tr(L), and its equation of state.
      for (Index a = 0; a < n; ++a) {
        P.rho[a] -= dts * P.rho[a] * L_[a].trace();
        P.V[a] = P.m[a] / P.rho[a];
        P.p[a] = c2_ * (P.rho[a] - P.rho0[a]);
      }
    }
    stressDivergence();
    for (Index a = 0; a < n; ++a) {
      if (P.clamped[a]) {
        P.v[a] = Vec2::Zero();
        continue;
      }
      P.v[a] += dts * (accel_[a] + held_[a]);
      P.x[a] += dts * P.v[a];
      vsum_[a] += P.v[a];
    }
  }
  ParticleSet& ps = w.ps;
  for (Index a = 0; a < n; ++a) {
    const Index i = P.global[a];
    ps.x[i] = P.x[a];
    w.solid.S[i] = P.S[a];
    w.solid.v_end[i] = P.v[a];
    if (c2_ > 0) ps.rho[i] = P.rho[a];
    ps.v[i] = vsum_[a] / substeps;
  }
}

std::optional<Diagnosis> SolidSubstepper::check(const World& w) const {
  const ParticleSet& ps = w.ps;
  Index worst = -1;
  Real worst_value = 0;
  bool nan = false;
  for (Index i = 0; i < ps.n_real && !nan; ++i) {
    if (ps.kind[i] != Kind::elastic) continue;
    const Real speed = ps.v[i].norm();
    if (!std::isfinite(speed) || !ps.x[i].allFinite() || !std::isfinite(w.solid.S[i].norm())) {
      worst = i, worst_value = speed, nan = true;
    } else if (speed > c_max_ && speed > worst_value) {
      worst = i, worst_value = speed;
    }
  }
  if (worst < 0) return std::nullopt;
  Diagnosis d;
  d.reason = nan ? "nan" : "velocity_blowup";
  d.limit = nan ? "finite position, velocity and stress of every solid particle"
                : "solid speed <= the solid's wave speed " + std::to_string(c_max_) + " m/s";
  d.message = (nan ? std::string("a solid particle's state became NaN")
                   : "solid velocity blew up (" + std::to_string(worst_value) + " m/s)") +
              " at step " + std::to_string(w.step) + ", t = " + std::to_string(w.t) + " s";
  d.step = w.step;
  d.time = w.t;
  d.particles.push_back(describeParticle(ps, worst, worst_value));
  return d;
}

}  // namespace mitralsph
