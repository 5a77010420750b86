#include "mitralsph/operators/particle_shifting.hpp"

namespace mitralsph {

void computeShiftingDisplacement(const ParticleSet& ps, const NeighborList& nl,
                                 const ShiftingParams& sp, const std::vector<Real>& inv_rho,
                                 std::vector<Vec2>& dr) {
  dr.resize(ps.n_real);
  constexpr Real R = 0.2;
  const Real inv_W_dx = 1 / sp.W_dx;
#pragma omp parallel for schedule(static) if (ps.n_real > kParallelThreshold)
  for (Index i = 0; i < ps.n_real; ++i) {
    Vec2 d = Vec2::Zero();
    const bool shifts =
        ps.kind[i] == Kind::fluid ||
        (sp.buffers && (ps.kind[i] == Kind::inlet_buffer || ps.kind[i] == Kind::outlet_buffer));
    if (shifts && sp.A > 0) {
      Vec2 gradC = Vec2::Zero();
      for (Index k = nl.begin(i); k < nl.end(i); ++k) {
        const Index j = nl.j[k];
        // The anti-clustering term (R f^4, f = W / W(dx)) belongs to pairs on the fluid's own
        // lattice: an elastic body's finer lattice sits closer than dx by construction, and
        // the term would push the fluid off the body (the leaflet's neighbours rarefied by
        // 10% within 0.04 s).
        const Real f = ps.kind[j] == Kind::elastic ? 0 : nl.W[k] * inv_W_dx;
        const Real f2 = f * f;
        gradC += (ps.m[j] * inv_rho[j] * (1 + R * f2 * f2) * nl.F[k]) * nl.rij[k];
      }
      const Real speed = sp.speed > 0 ? sp.speed : ps.v[i].norm();
      d = -(sp.A * sp.h * speed * sp.dt) * gradC;
      const Real len = d.norm();
      if (len > sp.max_shift) d *= sp.max_shift / len;
    }
    dr[i] = d;
  }
}

}  // namespace mitralsph
