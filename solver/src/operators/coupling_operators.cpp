#include "mitralsph/operators/coupling_operators.hpp"

namespace mitralsph {

void restDensities(const ParticleSet& ps, const std::vector<Real>& body_density, Real rho0,
                   std::vector<Real>& rest) {
  rest.resize(ps.size());
  for (Index i = 0; i < ps.size(); ++i)
    rest[i] = ps.kind[i] == Kind::elastic ? body_density[ps.body[i]] : rho0;
}

void computeContinuumDensity(const ParticleSet& ps, const NeighborList& nl, Real W0,
                             const std::vector<Real>& rest, std::vector<Real>& rho) {
  rho.resize(ps.size());
#pragma omp parallel for schedule(static) if (ps.n_real > kParallelThreshold)
  for (Index i = 0; i < ps.n_real; ++i) {
    if (ps.kind[i] != Kind::fluid && ps.kind[i] != Kind::elastic) {
      rho[i] = rest[i];
      continue;
    }
    Real s = ps.m[i] / rest[i] * W0;
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.j[k];
      s += ps.m[j] / rest[j] * nl.W[k];
    }
    rho[i] = rest[i] * s;
  }
  ps.syncImages(rho);
}

void initialDensityOffsets(const ParticleSet& ps, const std::vector<Real>& rest,
                           std::vector<Real>& offset) {
  offset.assign(ps.n_real, 0);
  for (Index i = 0; i < ps.n_real; ++i)
    if (ps.kind[i] == Kind::elastic || ps.kind[i] == Kind::fluid) offset[i] = ps.rho[i] - rest[i];
}

void fadeDensityOffsets(const ParticleSet& ps, const NeighborList& nl, Real keep,
                        std::vector<Real>& offset) {
  for (Index i = 0; i < ps.n_real; ++i) {
    if (ps.kind[i] != Kind::fluid || offset[i] == 0) continue;
    bool beside = false;
    for (Index k = nl.begin(i); k < nl.end(i) && !beside; ++k)
      beside = ps.kind[nl.j[k]] == Kind::elastic;
    if (!beside) offset[i] *= keep;
  }
}

}  // namespace mitralsph
