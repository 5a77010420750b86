#include "mitralsph/operators/wcsph_operators.hpp"

#include <map>

#include "mitralsph/boundaries/leaflet_guard.hpp"
#include "mitralsph/boundaries/morris_wall.hpp"
#include "mitralsph/operators/fluid_operators.hpp"
#include "mitralsph/operators/pair_weights.hpp"

namespace mitralsph {

void fluidPressureFromDensity(ParticleSet& ps, const WcsphParams& wp) {
#pragma omp parallel for schedule(static) if (ps.n_real > kParallelThreshold)
  for (Index i = 0; i < ps.n_real; ++i)
    if (ps.kind[i] == Kind::fluid) ps.p[i] = wp.c2 * (ps.rho[i] - wp.rho0);
}

void solidPressureFromDensity(ParticleSet& ps, const WcsphParams& wp,
                              const std::vector<Real>& rest) {
  for (Index i = 0; i < ps.n_real; ++i)
    if (ps.kind[i] == Kind::elastic) ps.p[i] = wp.c2 * (ps.rho[i] - rest[i]);
}

void extrapolateBoundaryPressure(ParticleSet& ps, const NeighborList& nl, const WcsphParams& wp,
                                 const std::vector<signed char>* side,
                                 const std::vector<signed char>* fluid_side) {
#pragma omp parallel for schedule(static) if (ps.n_real > kParallelThreshold)
  for (Index i = 0; i < ps.n_real; ++i) {
    if (ps.kind[i] != Kind::wall && ps.kind[i] != Kind::inlet_buffer) continue;
    const signed char own = side ? (*side)[i] : 0;
    Real sp = 0, sw = 0;
    Vec2 srx = Vec2::Zero();
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.j[k];
      if (ps.kind[j] != Kind::fluid) continue;
      if (own != 0 && j < ps.n_real && (*fluid_side)[j] == -own) continue;  // the far side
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

namespace {

// An elastic particle's rates from the fluid: the pressure and viscous terms of its fluid
// neighbours (its own body's stress, pressure included, is the sub-steps' on its own kernel).
// Pairs across the body are the far side's: the body's other half stands between them.
void solidRates(const ParticleSet& ps, const NeighborList& nl, const WcsphParams& wp,
                const std::vector<Real>& inv_rho, const FluidShield* shield, Index i, Vec2& acc,
                Real& drho) {
  const Real visc = 2 * wp.mu, eta2 = wp.eta2;  // mu_a + mu_b
  const Vec2 ui = ps.v[i];
  const Real rhoi = ps.rho[i];
  Vec2 a = Vec2::Zero();
  for (Index k = nl.begin(i); k < nl.end(i); ++k) {
    const Index j = nl.j[k];
    if (!isFluidPhase(ps.kind[j]) || (shield && shield->isAcross(k))) continue;
    const Real F = nl.F[k];
    const Vec2 rij = nl.rij[k];
    const Real inv_rhoj = inv_rho[j];
    const Real r2 = rij.squaredNorm();
    // The fluid's pressure on both sides of the pair (the solid a wall to it, as for the
    // fluid's rows below): the solid's own pressure acts inside the body only.
    a -= (ps.m[j] * 2 * ps.p[j] * inv_rhoj * inv_rhoj * F) * rij;
    a += (visc * secondDerivativeWeight(ps.m[j], rhoi, ps.rho[j], F, r2, eta2)) * (ui - ps.v[j]);
  }
  acc = a + wp.g;
  drho = 0;
}

template <bool kBodies>
void rates(const ParticleSet& ps, const NeighborList& nl, const WcsphParams& wp,
           const std::vector<Real>& inv_rho, std::vector<Vec2>& acc, std::vector<Real>& drho,
           const FluidShield* shield) {
  acc.resize(ps.n_real);
  drho.resize(ps.n_real);
  const Real visc = 2 * wp.mu, eta2 = wp.eta2, da_min = wp.da_min, dhc = wp.delta_hc0;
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
      if (kind[i] == Kind::elastic) {
        solidRates(ps, nl, wp, inv_rho, shield, i, acc[i], drho[i]);
      } else {
        acc[i] = Vec2::Zero();
        drho[i] = 0;
      }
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
      const bool across = kBodies && shield->isAcross(k);
      Vec2 du, duc;
      if (kind[j] == Kind::wall) {
        const Real da = morrisFluidDistance(x[i], x[j], ps.wall_normal[j], ps.wall_depth[j]);
        du = morrisVelocityDifference(ui, ps.wall_velocity[j], da, ps.wall_depth[j], da_min);
        duc = ui - ps.wall_velocity[j];
      } else if (across) {
        du = duc = ui - shield->v[i];  // the body between i and j: no slip, no flow through
      } else {
        du = duc = ui - v[j];
        if (isFluidPhase(kind[j])) diff += (rhoi - rhoj) * F * Vj;
      }
      const Real r2 = rij.squaredNorm();
      // Across a thin body, and from the body's own particles, the pressure is i's: the
      // solid is a wall to the fluid (its own pressure, from its own kernel's continuity,
      // acts inside it). With the solid's pressure here the pair exchanged energy that
      // neither continuity accounted for: at c0 = 10 m/s the fluid's pressure next to the
      // leaflet ranged -23..371 Pa against 0..141 with this (ISPH: 1..135) at t = 0.06 s.
      const Real pj =
          across || (kBodies && kind[j] == Kind::elastic) ? pi : p[j] * inv_rhoj * inv_rhoj;
      a -= (m[j] * (pi + pj) * F) * rij;
      a += (visc * secondDerivativeWeight(m[j], rhoi, rhoj, F, r2, eta2)) * du;
      div += Vj * F * duc.dot(rij);
    }
    acc[i] = a + wp.g;
    drho[i] = rhoi * div + 2 * dhc * diff;
  }
}

}  // namespace

void computeShieldReaction(const ParticleSet& ps, const NeighborList& nl, const WcsphParams& wp,
                           const SolidState& solid, const std::vector<MidSurface>& surfaces,
                           const FluidShield& shield, std::vector<Vec2>& accel) {
  accel.assign(ps.n_real, Vec2::Zero());
  if (!shield.active()) return;
  const Real visc = 2 * wp.mu, eta2 = wp.eta2;
  // The force of the fluid's across pairs on the body, gathered at the surface points.
  std::vector<std::vector<Vec2>> force(surfaces.size());
  std::vector<std::vector<Real>> mass(surfaces.size());
  for (std::size_t si = 0; si < surfaces.size(); ++si) {
    force[si].assign(surfaces[si].points.size(), Vec2::Zero());
    mass[si].assign(surfaces[si].points.size(), 0);
  }
  for (Index i = 0; i < ps.n_real; ++i) {
    const int si = shield.surface[i];
    if (ps.kind[i] != Kind::fluid || si < 0) continue;
    const Real pi = ps.p[i] / (ps.rho[i] * ps.rho[i]);
    const Vec2 du = ps.v[i] - shield.v[i];
    Vec2 f = Vec2::Zero();
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.j[k];
      if (!shield.across[k] || ps.kind[j] == Kind::wall) continue;  // a wall takes its own
      const Real F = nl.F[k];
      const Vec2 rij = nl.rij[k];
      const Real r2 = rij.squaredNorm();
      f -= (ps.m[j] * 2 * pi * F) * rij;
      f += (visc * secondDerivativeWeight(ps.m[j], ps.rho[i], ps.rho[j], F, r2, eta2)) * du;
    }
    f *= ps.m[i];
    const int seg = shield.segment[i];
    const Real t = shield.at[i];
    force[si][seg] -= (1 - t) * f;
    force[si][seg + 1] -= t * f;
  }
  // Each surface point stands for its lattice column: the column's particles share its force.
  std::map<std::pair<int, int>, std::pair<int, int>> point;  // (body, column) -> (surface, k)
  for (std::size_t si = 0; si < surfaces.size(); ++si)
    for (std::size_t k = 0; k < surfaces[si].columns.size(); ++k)
      point[{surfaces[si].body, surfaces[si].columns[k]}] = {static_cast<int>(si),
                                                             static_cast<int>(k)};
  std::vector<std::pair<int, int>> at(ps.n_real, {-1, -1});
  for (Index i = 0; i < ps.n_real; ++i) {
    if (ps.kind[i] != Kind::elastic || solid.column[i] < 0) continue;
    const auto it = point.find({ps.body[i], solid.column[i]});
    if (it == point.end()) continue;
    at[i] = it->second;
    mass[it->second.first][it->second.second] += ps.m[i];
  }
  for (Index i = 0; i < ps.n_real; ++i) {
    const auto [si, k] = at[i];
    if (si >= 0 && mass[si][k] > 0) accel[i] = force[si][k] / mass[si][k];
  }
}

void computeWcsphRates(const ParticleSet& ps, const NeighborList& nl, const WcsphParams& wp,
                       const std::vector<Real>& inv_rho, std::vector<Vec2>& acc,
                       std::vector<Real>& drho, const FluidShield* shield) {
  if (shield)
    rates<true>(ps, nl, wp, inv_rho, acc, drho, shield);
  else
    rates<false>(ps, nl, wp, inv_rho, acc, drho, nullptr);
}

}  // namespace mitralsph
