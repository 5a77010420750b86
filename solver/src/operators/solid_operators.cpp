#include "mitralsph/operators/solid_operators.hpp"

#include <cmath>

namespace mitralsph {

namespace {

// The rows an operator computes: every real particle, or the given elastic ones (the outputs
// then sized for all real particles but written only there).
struct Rows {
  const std::vector<Index>* list;
  Index n;
  Index count() const { return list ? static_cast<Index>(list->size()) : n; }
  Index operator[](Index r) const { return list ? (*list)[r] : r; }
};

template <class T>
void prepare(std::vector<T>& out, Index n, const T& value, const std::vector<Index>* rows) {
  if (rows)
    out.resize(n);
  else
    out.assign(n, value);
}

}  // namespace

void computeKernelCorrection(const ParticleSet& ps, const NeighborList& nl, std::vector<Mat2>& B,
                             const std::vector<Index>* rows) {
  const Rows R{rows, ps.n_real};
  prepare(B, ps.n_real, Mat2(Mat2::Identity()), rows);
#pragma omp parallel for schedule(static) if (R.count() > 2048)
  for (Index r = 0; r < R.count(); ++r) {
    const Index i = R[r];
    if (ps.kind[i] != Kind::elastic) continue;
    Mat2 M = Mat2::Zero();
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.j[k];
      if (!sameSolid(ps, i, j)) continue;
      M += ps.m[j] / ps.rho[j] * (-nl.rij[k]) * (nl.F[k] * nl.rij[k]).transpose();
    }
    // |det M| ~ 1 inside a body; below 1e-3 the inverse would amplify noise, not correct it.
    B[i] = std::abs(M.determinant()) > 1e-3 ? Mat2(M.inverse()) : Mat2(Mat2::Identity());
  }
}

void computeSolidVelocityGradient(const ParticleSet& ps, const NeighborList& nl,
                                  const std::vector<Vec2>& v, const std::vector<Mat2>& B,
                                  std::vector<Mat2>& L, const std::vector<Index>* rows) {
  const Rows R{rows, ps.n_real};
  prepare(L, ps.n_real, Mat2(Mat2::Zero()), rows);
#pragma omp parallel for schedule(static) if (R.count() > 2048)
  for (Index r = 0; r < R.count(); ++r) {
    const Index i = R[r];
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
                             const std::vector<Mat2>& sigma_B, const std::vector<Mat2>& R,
                             const ArtificialStressParams& as, std::vector<Vec2>& accel,
                             const std::vector<Index>* rows) {
  const Rows Rw{rows, ps.n_real};
  prepare(accel, ps.n_real, Vec2(Vec2::Zero()), rows);
#pragma omp parallel for schedule(static) if (Rw.count() > 2048)
  for (Index r = 0; r < Rw.count(); ++r) {
    const Index i = Rw[r];
    if (ps.kind[i] != Kind::elastic) continue;
    Vec2 a = Vec2::Zero();
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.j[k];
      if (!sameSolid(ps, i, j)) continue;
      Mat2 pair = sigma_B[i] + sigma_B[j];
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

void computeCorrectedStress(const ParticleSet& ps, const std::vector<Mat2>& sigma,
                            const std::vector<Mat2>& B, std::vector<Mat2>& sigma_B,
                            const std::vector<Index>* rows) {
  const Rows Rw{rows, ps.n_real};
  prepare(sigma_B, ps.n_real, Mat2(Mat2::Zero()), rows);
  for (Index r = 0; r < Rw.count(); ++r) {
    const Index i = Rw[r];
    if (ps.kind[i] == Kind::elastic) sigma_B[i] = sigma[i] * B[i] / (ps.rho[i] * ps.rho[i]);
  }
}

}  // namespace mitralsph
