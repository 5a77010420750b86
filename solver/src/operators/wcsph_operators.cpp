#include "mitralsph/operators/wcsph_operators.hpp"

#include "mitralsph/boundaries/morris_wall.hpp"
#include "mitralsph/operators/fluid_operators.hpp"

namespace mitralsph {

void fluidPressureFromDensity(ParticleSet& ps, const WcsphParams& wp) {
#pragma omp parallel for schedule(static) if (ps.n_real > kParallelThreshold)
  for (Index i = 0; i < ps.n_real; ++i)
    if (ps.kind[i] == Kind::fluid) ps.p[i] = wp.c2 * (ps.rho[i] - wp.rho0);
}

void extrapolateBoundaryPressure(ParticleSet& ps, const NeighborList& nl, const WcsphParams& wp) {
#pragma omp parallel for schedule(static) if (ps.n_real > kParallelThreshold)
  for (Index i = 0; i < ps.n_real; ++i) {
    if (ps.kind[i] != Kind::wall && ps.kind[i] != Kind::inlet_buffer) continue;
    Real sp = 0, sw = 0;
    Vec2 srx = Vec2::Zero();
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.j[k];
      if (ps.kind[j] != Kind::fluid) continue;
      const Real W = nl.W[k];
      sp += ps.p[j] * W;
      sw += W;
      srx += (ps.rho[j] * W) * nl.rij[k];  // rij = x_w - x_f
    }
    const Real p = sw > 0 ? (sp + wp.g.dot(srx)) / sw : 0;
    ps.p[i] = p;
    ps.rho[i] = wp.rho0 + p / wp.c2;
  }
}

void computeWcsphRates(const ParticleSet& ps, const NeighborList& nl, const WcsphParams& wp,
                       const std::vector<Real>& inv_rho, std::vector<Vec2>& acc,
                       std::vector<Real>& drho) {
  acc.resize(ps.n_real);
  drho.resize(ps.n_real);
  const Real visc = 8 * wp.mu, eta2 = wp.eta2, da_min = wp.da_min, dhc = wp.delta_hc0;
  const Kind* kind = ps.kind.data();
  const Vec2* x = ps.x.data();
  const Vec2* v = ps.v.data();
  const Real* rho = ps.rho.data();
  const Real* p = ps.p.data();
  const Real* m = ps.m.data();
  const Real* irho = inv_rho.data();
#pragma omp parallel for schedule(static) if (ps.n_real > kParallelThreshold)
  for (Index i = 0; i < ps.n_real; ++i) {
    if (kind[i] != Kind::fluid) {
      acc[i] = Vec2::Zero();
      drho[i] = 0;
      continue;
    }
    const Vec2 ui = v[i];
    const Real rhoi = rho[i];
    const Real pi = p[i] / (rhoi * rhoi);
    Vec2 a = Vec2::Zero();
    Real div = 0, diff = 0;
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.j[k];
      const Real F = nl.F[k];
      const Vec2 rij = nl.rij[k];
      const Real inv_rhoj = irho[j], rhoj = rho[j], Vj = m[j] * inv_rhoj;
      Vec2 du, duc;
      if (kind[j] == Kind::wall) {
        const Real da = morrisFluidDistance(x[i], x[j], ps.wall_normal[j], ps.wall_depth[j]);
        du = morrisVelocityDifference(ui, ps.wall_velocity[j], da, ps.wall_depth[j], da_min);
        duc = ui - ps.wall_velocity[j];
      } else {
        du = duc = ui - v[j];
        if (isFluidPhase(kind[j])) diff += (rhoi - rhoj) * F * Vj;
      }
      const Real r2 = rij.squaredNorm(), rs = rhoi + rhoj;
      a -= (m[j] * (pi + p[j] * inv_rhoj * inv_rhoj) * F) * rij;
      a += (m[j] * visc * F * r2 / (rs * rs * (r2 + eta2))) * du;
      div += Vj * F * duc.dot(rij);
    }
    acc[i] = a + wp.g;
    drho[i] = rhoi * div + 2 * dhc * diff;
  }
}

}  // namespace mitralsph
