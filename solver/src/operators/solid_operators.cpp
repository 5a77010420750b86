#include "mitralsph/operators/solid_operators.hpp"

#include <cmath>

namespace mitralsph {

void computeKernelCorrection(const ParticleSet& ps, const NeighborList& nl, std::vector<Mat2>& B) {
  const Index n = ps.n_real;
  B.assign(n, Mat2::Identity());
#pragma omp parallel for schedule(static) if (n > 2048)
  for (Index i = 0; i < n; ++i) {
    if (ps.kind[i] != Kind::elastic) continue;
    Mat2 M = Mat2::Zero();
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.j[k];
      if (!sameSolid(ps, i, j)) continue;
      M += ps.m[j] / ps.rho[j] * (-nl.rij[k]) * (nl.F[k] * nl.rij[k]).transpose();
    }
    // |det M| ~ 1 inside a body; below 1e-3 the inverse would amplify noise, not correct it.
    if (std::abs(M.determinant()) > 1e-3) B[i] = M.inverse();
  }
}

void computeSolidVelocityGradient(const ParticleSet& ps, const NeighborList& nl,
                                  const std::vector<Vec2>& v, const std::vector<Mat2>& B,
                                  std::vector<Mat2>& L) {
  const Index n = ps.n_real;
  L.assign(n, Mat2::Zero());
#pragma omp parallel for schedule(static) if (n > 2048)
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
#pragma omp parallel for schedule(static) if (n > 2048)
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
                             const std::vector<Mat2>& sigma, const std::vector<Mat2>& B,
                             const std::vector<Mat2>& R, const ArtificialStressParams& as,
                             std::vector<Vec2>& accel) {
  const Index n = ps.n_real;
  accel.assign(n, Vec2::Zero());
#pragma omp parallel for schedule(static) if (n > 2048)
  for (Index i = 0; i < n; ++i) {
    if (ps.kind[i] != Kind::elastic) continue;
    const Mat2 si = sigma[i] * B[i] / (ps.rho[i] * ps.rho[i]);
    Vec2 a = Vec2::Zero();
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.j[k];
      if (!sameSolid(ps, i, j)) continue;
      Mat2 pair = si + sigma[j] * B[j] / (ps.rho[j] * ps.rho[j]);
      if (as.inv_W_dx > 0) {
        const Real f = nl.W[k] * as.inv_W_dx;
        Real fn = 1;
        for (int e = 0; e < as.n; ++e) fn *= f;
        pair += fn * (R[i] + R[j]);
      }
      if (as.alpha > 0) {
        const Real vr = (ps.v[i] - ps.v[j]).dot(nl.rij[k]);
        if (vr < 0) {
          const Real mu = as.h * vr / (nl.rij[k].squaredNorm() + 0.01 * as.h * as.h);
          pair += (as.alpha * as.c * mu / (0.5 * (ps.rho[i] + ps.rho[j]))) * Mat2::Identity();
        }
      }
      a += ps.m[j] * pair * (nl.F[k] * nl.rij[k]);
    }
    accel[i] = a;
  }
}

}  // namespace mitralsph
