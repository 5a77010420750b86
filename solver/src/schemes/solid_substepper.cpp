#include "mitralsph/schemes/solid_substepper.hpp"

#include <omp.h>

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

SolidSubstepper::SolidSubstepper(const World& w) : kernel_(CubicSpline(1)) {
  const Scene& scene = w.scene;
  G_.assign(scene.bodies.size(), 0);
  eps_.assign(scene.bodies.size(), 0);
  Real dx_s = 0, eps_max = 0;
  for (std::size_t b = 0; b < scene.bodies.size(); ++b) {
    const Body& body = scene.bodies[b];
    if (body.kind != Body::Kind::elastic || !body.material) continue;
    G_[b] = body.material->shear_modulus;
    eps_[b] = body.material->artificial_stress;
    eps_max = std::max(eps_max, eps_[b]);
    dx_s = std::max(dx_s, bodySpacing(scene, body));
    // The pressure is the projection's: only the shear wave limits the explicit update.
    c_max_ = std::max(c_max_, std::sqrt(body.material->shear_modulus / body.material->density));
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

void SolidSubstepper::buildPairs(const World& w) {
  const ParticleSet& ps = w.ps;
  const Index n = ps.n_real;
  solid_.clear();
  xs_.clear();
  for (Index i = 0; i < n; ++i)
    if (ps.kind[i] == Kind::elastic) solid_.push_back(i), xs_.push_back(ps.x[i]);
  const Real cut = kSkin * 2 * h_s_, cut2 = cut * cut;
  cells_.build(xs_, static_cast<Index>(xs_.size()), cut);
  nl_.offset.assign(n + 1, 0);
  nl_.j.clear();
  // Rows of non-elastic particles stay empty; elastic rows list same-body elastic particles.
  std::size_t s = 0;
  for (Index i = 0; i < n; ++i) {
    if (s < solid_.size() && solid_[s] == i) {
      const Vec2 xi = ps.x[i];
      cells_.forEachNear(xi, [&](Index q) {
        const Index j = solid_[q];
        if (j != i && ps.body[j] == ps.body[i] && (xi - ps.x[j]).squaredNorm() < cut2)
          nl_.j.push_back(j);
      });
      ++s;
    }
    nl_.offset[i + 1] = static_cast<Index>(nl_.j.size());
  }
  const std::size_t np = nl_.j.size();
  nl_.rij.resize(np), nl_.W.resize(np), nl_.F.resize(np);
}

void SolidSubstepper::refreshPairs(const World& w) {
  const ParticleSet& ps = w.ps;
  std::visit(
      [&](const auto& k) {
        for (Index i : solid_)
          for (Index p = nl_.begin(i); p < nl_.end(i); ++p) {
            const Vec2 d = ps.x[i] - ps.x[nl_.j[p]];
            const Real r = d.norm();
            nl_.rij[p] = d;
            nl_.W[p] = k.W(r);
            nl_.F[p] = r > 0 ? k.dWdr(r) / r : 0;
          }
      },
      kernel_);
}

// accel_ = div(S) / rho with the correction B_ (computed by the caller at the current
// positions) and the artificial stress, from the current stress.
void SolidSubstepper::stressDivergence(World& w) {
  const ParticleSet& ps = w.ps;
  sigma_.resize(ps.n_real);  // read only at elastic rows, all written here
  R_.resize(ps.n_real);
  for (Index i : solid_) {
    sigma_[i] = w.solid.S[i].inPlane();
    // Tensile instability depends on the total stress, the projection's pressure included.
    R_[i] = artificialStress(sigma_[i] - ps.p[i] * Mat2::Identity(), ps.rho[i], eps_[ps.body[i]]);
  }
  computeCorrectedStress(ps, sigma_, B_, sigma_B_, &solid_);
  computeStressDivergence(ps, nl_, sigma_B_, R_, as_, accel_, &solid_);
}

const std::vector<Vec2>& SolidSubstepper::elasticAcceleration(World& w) {
  buildPairs(w);
  refreshPairs(w);
  computeKernelCorrection(w.ps, nl_, B_, &solid_);
  stressDivergence(w);
  return accel_;
}

void SolidSubstepper::advance(World& w, Real dt, int substeps, const std::vector<Vec2>& held) {
  // One thread for the sub-steps: a few hundred solid particles per sub-step are too little
  // work to share out, and thousands of parallel regions per fluid step cost more than they
  // save: on this 2-core machine under load, the leaflet test's scene at 2 threads had not
  // finished its first fluid step after 90 s, against 1.1 s a step on one thread.
  struct OneThread {
    int saved = omp_get_max_threads();
    OneThread() { omp_set_num_threads(1); }
    ~OneThread() { omp_set_num_threads(saved); }
  } one_thread;
  ParticleSet& ps = w.ps;
  SolidState& sol = w.solid;
  const Real dts = dt / substeps;
  vsum_.assign(ps.n_real, Vec2::Zero());
  for (Index i : solid_) ps.v[i] = sol.v_end[i];
  for (int s = 0; s < substeps; ++s) {
    if (s > 0) refreshPairs(w);
    // Stress first (Jaumann, Eqs. 5-7) from the velocity gradient at the sub-step's start,
    // then the momentum with the new stress: the symplectic order of SolidScheme.
    computeKernelCorrection(ps, nl_, B_, &solid_);
    computeSolidVelocityGradient(ps, nl_, ps.v, B_, L_, &solid_);
    for (Index i : solid_) sol.S[i] = updateStress(sol.S[i], L_[i], G_[ps.body[i]], dts);
    stressDivergence(w);
    for (Index i : solid_) {
      if (sol.clamped[i]) {
        ps.v[i] = Vec2::Zero();
        continue;
      }
      ps.v[i] += dts * (accel_[i] + held[i]);
      ps.x[i] += dts * ps.v[i];
      vsum_[i] += ps.v[i];
    }
  }
  for (Index i : solid_) {
    sol.v_end[i] = ps.v[i];
    ps.v[i] = vsum_[i] / substeps;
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
                : "solid speed <= the shear wave speed " + std::to_string(c_max_) + " m/s";
  d.message = (nan ? std::string("a solid particle's state became NaN")
                   : "solid velocity blew up (" + std::to_string(worst_value) + " m/s)") +
              " at step " + std::to_string(w.step) + ", t = " + std::to_string(w.t) + " s";
  d.step = w.step;
  d.time = w.t;
  d.particles.push_back(describeParticle(ps, worst, worst_value));
  return d;
}

}  // namespace mitralsph
