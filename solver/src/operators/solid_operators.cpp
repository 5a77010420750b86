#include "mitralsph/operators/solid_operators.hpp"

#include <algorithm>
#include <cmath>

namespace mitralsph {

void computeKernelCorrection(const ParticleSet& ps, const NeighborList& nl, std::vector<Mat2>& B) {
  const Index n = ps.n_real;
  B.assign(n, Mat2::Identity());
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
  for (Index i = 0; i < n; ++i) {
    if (ps.kind[i] != Kind::elastic) continue;
    Mat2 M = Mat2::Zero();
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.j[k];
      if (!sameSolid(ps, i, j)) continue;
      M += ps.m[j] / ps.rho[j] * (-nl.rij[k]) * (nl.F[k] * nl.rij[k]).transpose();
    }
    B[i] = kernelCorrectionOf(M);
  }
}

void computeSolidVelocityGradient(const ParticleSet& ps, const NeighborList& nl,
                                  const std::vector<Vec2>& v, const std::vector<Mat2>& B,
                                  std::vector<Mat2>& L) {
  const Index n = ps.n_real;
  L.assign(n, Mat2::Zero());
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
  for (Index i = 0; i < n; ++i) {
    if (ps.kind[i] != Kind::elastic) continue;
    Mat2 G = Mat2::Zero();
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.j[k];
      if (!sameSolid(ps, i, j)) continue;
      G += ps.m[j] / ps.rho[j] * (v[j] - v[i]) * (nl.F[k] * nl.rij[k]).transpose();
    }
    L[i] = G * B[i];
  }
}

void computeSolidDensityRate(const ParticleSet& ps, const NeighborList& nl,
                             const std::vector<Vec2>& v, std::vector<Real>& drho) {
  const Index n = ps.n_real;
  drho.assign(n, 0);
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
  for (Index i = 0; i < n; ++i) {
    if (ps.kind[i] != Kind::elastic) continue;
    Real s = 0;
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.j[k];
      if (!sameSolid(ps, i, j)) continue;
      s += ps.m[j] / ps.rho[j] * (v[i] - v[j]).dot(nl.F[k] * nl.rij[k]);
    }
    drho[i] = ps.rho[i] * s;
  }
}

void computeStressDivergence(const ParticleSet& ps, const NeighborList& nl,
                             const std::vector<Mat2>& sigma_B, const std::vector<Mat2>& R,
                             const ArtificialStressParams& as, std::vector<Vec2>& accel) {
  const Index n = ps.n_real;
  accel.assign(n, Vec2::Zero());
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
  for (Index i = 0; i < n; ++i) {
    if (ps.kind[i] != Kind::elastic) continue;
    Vec2 a = Vec2::Zero();
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.j[k];
      if (!sameSolid(ps, i, j)) continue;
      Mat2 pair = sigma_B[i] + sigma_B[j];
      if (as.inv_W_dx > 0) pair += artificialStressWeight(nl.W[k], as) * (R[i] + R[j]);
      const Vec2 grad = nl.F[k] * nl.rij[k];
      const Real visc =
          std::min<Real>((ps.v[i] - ps.v[j]).dot(nl.rij[k]), 0) *
          artificialViscosityCoefficient(as, nl.rij[k].squaredNorm(), ps.rho[i] + ps.rho[j]);
      a += ps.m[j] * (pair * grad + visc * grad);
    }
    accel[i] = a;
  }
}

void computeCorrectedStress(const ParticleSet& ps, const std::vector<Mat2>& sigma,
                            const std::vector<Mat2>& B, std::vector<Mat2>& sigma_B) {
  const Index n = ps.n_real;
  sigma_B.assign(n, Mat2::Zero());
  for (Index i = 0; i < n; ++i) {
    if (ps.kind[i] == Kind::elastic) sigma_B[i] = sigma[i] * B[i] / (ps.rho[i] * ps.rho[i]);
  }
}

}  // namespace mitralsph
