#include "mitralsph/operators/fluid_operators.hpp"

#include "mitralsph/boundaries/leaflet_guard.hpp"
#include "mitralsph/boundaries/morris_wall.hpp"
#include "mitralsph/operators/pair_weights.hpp"

namespace mitralsph {

void computeInverseDensity(const ParticleSet& ps, std::vector<Real>& inv_rho) {
  inv_rho.resize(ps.size());
  const Real* rho = ps.rho.data();
  Real* out = inv_rho.data();
#pragma omp parallel for simd schedule(static) if (ps.n_real > kParallelThreshold)
  for (Index i = 0; i < ps.size(); ++i) out[i] = 1 / rho[i];
}

void computeDensity(const ParticleSet& ps, const NeighborList& nl, Real W0, Real rho0,
                    std::vector<Real>& rho) {
  rho.resize(ps.size());
#pragma omp parallel for schedule(static) if (ps.n_real > kParallelThreshold)
  for (Index i = 0; i < ps.n_real; ++i) {
    if (ps.kind[i] != Kind::fluid) {
      rho[i] = rho0;
      continue;
    }
    Real s = ps.m[i] * W0;
    for (Index k = nl.begin(i); k < nl.end(i); ++k) s += ps.m[nl.j[k]] * nl.W[k];
    rho[i] = s;
  }
  ps.syncImages(rho);
}

void computeViscousAcceleration(const ParticleSet& ps, const NeighborList& nl,
                                const ViscousParams& vp, std::vector<Vec2>& acc,
                                const FluidShield* shield) {
  const Real mu = vp.mu, eta2 = vp.eta2, da_min = vp.da_min;
  acc.resize(ps.size());
#pragma omp parallel for schedule(static) if (ps.n_real > kParallelThreshold)
  for (Index i = 0; i < ps.n_real; ++i) {
    Vec2 a = Vec2::Zero();
    if (ps.kind[i] == Kind::elastic) {
      // The fluid's viscous traction on a solid particle: the same pair term, over the fluid
      // neighbours only (inside the body the deviatoric stress acts instead).
      const Vec2 ui = ps.v[i];
      const Real rhoi = ps.rho[i];
      for (Index k = nl.begin(i); k < nl.end(i); ++k) {
        const Index j = nl.j[k];
        if (!isFluidPhase(ps.kind[j]) || (shield && shield->isAcross(k))) continue;
        const Real r2 = nl.rij[k].squaredNorm();
        a += (2 * mu * secondDerivativeWeight(ps.m[j], rhoi, ps.rho[j], nl.F[k], r2, eta2)) *
             (ui - ps.v[j]);
      }
    } else if (ps.kind[i] == Kind::fluid) {
      const Vec2 ui = ps.v[i];
      const Real rhoi = ps.rho[i];
      for (Index k = nl.begin(i); k < nl.end(i); ++k) {
        const Index j = nl.j[k];
        Vec2 du;
        if (ps.kind[j] == Kind::wall) {
          const Real da =
              morrisFluidDistance(ps.x[i], ps.x[j], ps.wall_normal[j], ps.wall_depth[j]);
          du = morrisVelocityDifference(ui, ps.wall_velocity[j], da, ps.wall_depth[j], da_min);
        } else if (shield && shield->isAcross(k)) {
          du = ui - shield->v[i];  // the body between i and j, no slip
        } else {
          du = ui - ps.v[j];
        }
        const Real r2 = nl.rij[k].squaredNorm();
        a += (2 * mu * secondDerivativeWeight(ps.m[j], rhoi, ps.rho[j], nl.F[k], r2, eta2)) * du;
      }
    }
    acc[i] = a;
  }
}

void computeDensityRate(const ParticleSet& ps, const NeighborList& nl, const std::vector<Vec2>& u,
                        std::vector<Real>& drho, const FluidShield* shield) {
  drho.resize(ps.size());
#pragma omp parallel for schedule(static) if (ps.n_real > kParallelThreshold)
  for (Index i = 0; i < ps.n_real; ++i) {
    Real s = 0;
    if (isContinuum(ps.kind[i])) {
      const bool solid = ps.kind[i] == Kind::elastic;
      for (Index k = nl.begin(i); k < nl.end(i); ++k) {
        const Index j = nl.j[k];
        // An elastic row counts its own body's pairs alone. With the fluid's pairs too, the
        // interface's relative motion was a source in the rows of both sides, and through a
        // body whose lattice is finer than the fluid's kernel the projection then amplified
        // a mode (a squeeze across the leaflet's thickness, the fluid behind it following):
        // applied again to its own output on the paper's scene at the leaflet test's
        // resolution its change grew 1.099x per repeat, now it shrinks 0.96x
        // (Projection.RepeatedItShrinksWhatItChangesInTheFluid).
        if (solid && (ps.kind[j] != Kind::elastic || ps.body[j] != ps.body[i])) continue;
        // Across a thin body j stands for the body: no flow through it.
        Vec2 uj = shield && shield->isAcross(k) ? shield->v[i] : u[j];
        if (ps.kind[j] == Kind::wall && ps.kind[i] == Kind::fluid &&
            ps.wall_normal[j].squaredNorm() > 0.25) {
          // A wall particle counts as the fluid's mirror image for the normal component,
          // u_j = u_i - 2 ((u_i - u_w) . n) n, as a symmetry side's image does: the
          // projection then sees the flow into the wall and no tangential jump (the no-slip
          // is the viscous term's, Morris). With u_j = u_w the fluid's first rows could breathe
          // towards the wall, a mode the projection left alone; it showed as a flow rate that
          // grew linearly along the channel (issue 2: 2-3% of the peak inflow mid-channel).
          const Vec2& nw = ps.wall_normal[j];
          uj = u[i] - 2 * (u[i] - ps.wall_velocity[j]).dot(nw) * nw;
        }
        s += ps.m[j] / ps.rho[j] * nl.F[k] * (u[i] - uj).dot(nl.rij[k]);
      }
      s *= ps.rho[i];
    }
    drho[i] = s;
  }
}

namespace {

// The difference form's reference pressure for row i. With P_ref = P_i the form is exact for
// a constant pressure, but where i's support is one-sided (the shield drops the pairs through
// a thin body; a body's own lattice is thin) sum_b V_b grad W_ib != 0, and i's own pressure
// acts on it, P_i sum_b V_b grad W_ib / rho_i: a half-cell fluid particle behind the leaflet
// compressed against its neighbour was pulled towards it by its own high pressure. That mode
// grew ~0.5% per fluid step (`solid_substeps` off stopped at t = 7.2 ms; CFL 0.02 over T/4
// at t = 0.114 s). Beside a body the reference is the Shepard mean of i's neighbours'
// pressures (still exact for a constant pressure; a bump at i pushes only its neighbours).
// Not in a row that also sees a wall: at the leaflet's root (5 across) the corner's fluid was
// thrown out of it with the mean (density -10% at t = 0.036 s), with or without the wall's
// pressures in the mean. The cost, at the leaflet test's resolution: its mid-channel flow
// rate runs up to 7.1% of the peak inflow (5.6% with P_i), all of it the fluid rows' share.
Real referencePressure(const ParticleSet& ps, const NeighborList& nl, Index i,
                       const FluidShield* shield) {
  bool beside_body = ps.kind[i] == Kind::elastic;
  Real sum_pw = 0, sum_w = 0;
  for (Index k = nl.begin(i); k < nl.end(i); ++k) {
    const Index j = nl.j[k];
    if (ps.kind[j] == Kind::wall) return ps.p[i];
    if (ps.kind[j] == Kind::elastic) beside_body = true;
    if (shield && shield->isAcross(k)) {
      beside_body = true;
      continue;
    }
    const Real vw = ps.m[j] / ps.rho[j] * nl.W[k];
    sum_pw += vw * ps.p[j];
    sum_w += vw;
  }
  return beside_body && sum_w > 0 ? sum_pw / sum_w : ps.p[i];
}

}  // namespace

void computePressureAcceleration(const ParticleSet& ps, const NeighborList& nl,
                                 Method::PressureGradient form, std::vector<Vec2>& acc,
                                 const FluidShield* shield) {
  const bool difference = form == Method::PressureGradient::difference;
  acc.resize(ps.size());
#pragma omp parallel for schedule(static) if (ps.n_real > kParallelThreshold)
  for (Index i = 0; i < ps.n_real; ++i) {
    Vec2 a = Vec2::Zero();
    if (isContinuum(ps.kind[i]) && difference) {
      const Real p_ref = referencePressure(ps, nl, i, shield);
      for (Index k = nl.begin(i); k < nl.end(i); ++k) {
        const Index j = nl.j[k];
        if (shield && shield->isAcross(k)) continue;  // P_j taken as P_ref: no term
        a -= (ps.m[j] / ps.rho[j] * (ps.p[j] - p_ref) * nl.F[k] / ps.rho[i]) * nl.rij[k];
      }
    } else if (isContinuum(ps.kind[i])) {
      const Real pi = ps.p[i] / (ps.rho[i] * ps.rho[i]);
      for (Index k = nl.begin(i); k < nl.end(i); ++k) {
        const Index j = nl.j[k];
        // Across a thin body P_j and rho_j are taken as i's (the body is a wall there).
        const Real pj = shield && shield->isAcross(k) ? pi : ps.p[j] / (ps.rho[j] * ps.rho[j]);
        a -= (ps.m[j] * (pi + pj) * nl.F[k]) * nl.rij[k];
      }
    }
    acc[i] = a;
  }
}

void computeXsphVelocity(const ParticleSet& ps, const NeighborList& nl, Real eps,
                         std::vector<Vec2>& out, const FluidShield* shield) {
  out.resize(ps.size());
#pragma omp parallel for schedule(static) if (ps.n_real > kParallelThreshold)
  for (Index i = 0; i < ps.n_real; ++i) {
    Vec2 u = ps.v[i];
    if (ps.kind[i] == Kind::fluid && eps > 0) {
      Vec2 s = Vec2::Zero();
      for (Index k = nl.begin(i); k < nl.end(i); ++k) {
        const Index j = nl.j[k];
        if (!isFluidPhase(ps.kind[j]) || (shield && shield->isAcross(k))) continue;
        s += (2 * ps.m[j] / (ps.rho[i] + ps.rho[j]) * nl.W[k]) * (ps.v[j] - ps.v[i]);
      }
      u += eps * s;
    }
    out[i] = u;
  }
}

}  // namespace mitralsph
