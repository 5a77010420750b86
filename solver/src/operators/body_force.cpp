#include "mitralsph/operators/body_force.hpp"

#include "mitralsph/boundaries/morris_wall.hpp"
#include "mitralsph/operators/pair_weights.hpp"

namespace mitralsph {

std::vector<Vec2> fluidForceOnBodies(const ParticleSet& ps, const NeighborList& nl,
                                     const ViscousParams& vp, int bodies) {
  const Real mu = vp.mu, eta2 = vp.eta2, da_min = vp.da_min;
  std::vector<Vec2> force(bodies, Vec2::Zero());
  if (bodies == 0) return force;
  for (Index i = 0; i < ps.n_real; ++i) {
    if (ps.kind[i] != Kind::fluid) continue;
    const Real pi = ps.p[i] / (ps.rho[i] * ps.rho[i]);
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.j[k];
      const int b = ps.body[j];
      if (b < 0) continue;
      const Vec2 ap = -(ps.m[j] * (pi + ps.p[j] / (ps.rho[j] * ps.rho[j])) * nl.F[k]) * nl.rij[k];
      Vec2 du = ps.v[i] - ps.v[j];
      if (ps.kind[j] == Kind::wall) {
        const Real da = morrisFluidDistance(ps.x[i], ps.x[j], ps.wall_normal[j], ps.wall_depth[j]);
        du = morrisVelocityDifference(ps.v[i], ps.wall_velocity[j], da, ps.wall_depth[j], da_min);
      }
      const Real r2 = nl.rij[k].squaredNorm();
      const Vec2 av =
          (2 * mu * secondDerivativeWeight(ps.m[j], ps.rho[i], ps.rho[j], nl.F[k], r2, eta2)) * du;
      force[b] -= ps.m[i] * (ap + av);
    }
  }
  return force;
}

}  // namespace mitralsph
