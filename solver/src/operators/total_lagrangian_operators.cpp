#include "mitralsph/operators/total_lagrangian_operators.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "mitralsph/boundaries/clamp_mirror.hpp"
#include "mitralsph/neighbors/cell_list.hpp"
#include "mitralsph/neighbors/neighbor_list.hpp"
#include "mitralsph/sim/particle_builder.hpp"

namespace mitralsph {

namespace {

using Vec5 = Eigen::Matrix<Real, 5, 1>;
using Mat5 = Eigen::Matrix<Real, 5, 5>;

// Quadratic basis in units of h, so that A is O(1) whatever the spacing.
Vec5 basis(const Vec2& s) {
  return (Vec5() << s.x(), s.y(), 0.5 * s.x() * s.x(), s.x() * s.y(), 0.5 * s.y() * s.y())
      .finished();
}

// Ratio of extreme eigenvalues below which a moment matrix is taken as singular.
constexpr Real kMinConditioning = 1e-8;

template <int N>
bool wellConditioned(const Eigen::Matrix<Real, N, N>& A) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<Real, N, N>> es(A, Eigen::EigenvaluesOnly);
  const auto& ev = es.eigenvalues();
  return ev(N - 1) > 0 && ev(0) > kMinConditioning * ev(N - 1);
}

// Gradient weights G of the pairs [b, e) of row i from the quadratic fit, else the linear.
void fitRow(const std::vector<Vec2>& X, const std::vector<Index>& nbr, Index i, Index b, Index e,
            Real h, const std::vector<Real>& w, std::vector<Vec2>& G) {
  Mat5 A = Mat5::Zero();
  for (Index k = b; k < e; ++k) {
    const Vec5 q = basis((X[nbr[k]] - X[i]) / h);
    A += w[k] * q * q.transpose();
  }
  if (wellConditioned<5>(A)) {
    const Eigen::Matrix<Real, 2, 5> C = A.inverse().topRows<2>();
    for (Index k = b; k < e; ++k) G[k] = w[k] / h * (C * basis((X[nbr[k]] - X[i]) / h));
    return;
  }
  Mat2 A2 = Mat2::Zero();
  for (Index k = b; k < e; ++k) {
    const Vec2 s = (X[nbr[k]] - X[i]) / h;
    A2 += w[k] * s * s.transpose();
  }
  const Mat2 A2inv = wellConditioned<2>(A2) ? Mat2(A2.inverse()) : Mat2::Zero();
  for (Index k = b; k < e; ++k) G[k] = w[k] / h * (A2inv * ((X[nbr[k]] - X[i]) / h));
}

}  // namespace

bool ReferenceGradient::builtFor(const ParticleSet& ps) const {
  return static_cast<Index>(ids.size()) == ps.n_real &&
         std::equal(ids.begin(), ids.end(), ps.id.begin());
}

void buildReferenceGradient(const Scene& scene, const ParticleSet& ps, const SolidState& sol,
                            const std::vector<char>& formulation_tl, const AnyKernel& kernel,
                            ReferenceGradient& ref) {
  const Index n = ps.n_real;
  const std::vector<Vec2>& X = sol.x0;
  auto isTl = [&](Index i) { return ps.kind[i] == Kind::elastic && formulation_tl[ps.body[i]]; };
  // Neighbours at the reference positions among the total-Lagrangian particles, own body.
  std::vector<Index> tl;
  std::vector<Vec2> Xtl;
  for (Index i = 0; i < n; ++i)
    if (isTl(i)) tl.push_back(i), Xtl.push_back(X[i]);
  const Index ntl = static_cast<Index>(tl.size());
  CellList cells;
  NeighborList nl;
  buildNeighborList(Xtl, ntl, ntl, kernel, cells, nl);
  std::vector<Index> row_of(n, -1);
  for (Index c = 0; c < ntl; ++c) row_of[tl[c]] = c;
  ref = ReferenceGradient{};
  ref.ids.assign(ps.id.begin(), ps.id.begin() + n);
  ref.offset.assign(n + 1, 0);
  ref.V.assign(n, 0);
  auto volume = [&](Index i) { return ps.m[i] / scene.bodies[ps.body[i]].material->density; };
  std::vector<Real> w;
  for (Index i = 0; i < n; ++i) {
    ref.offset[i] = static_cast<Index>(ref.j.size());
    if (row_of[i] < 0) continue;
    ref.V[i] = volume(i);
    for (Index k = nl.begin(row_of[i]); k < nl.end(row_of[i]); ++k) {
      const Index j = tl[nl.j[k]];
      if (ps.body[j] != ps.body[i]) continue;
      ref.j.push_back(j);
      w.push_back(volume(j) * nl.W[k]);
    }
  }
  ref.offset[n] = static_cast<Index>(ref.j.size());
  const Index pairs = ref.offset[n];
  ref.G.assign(pairs, Vec2::Zero());
  ref.pair_row.assign(pairs, 0);
  const Real h = std::visit([](const auto& k) { return k.h(); }, kernel);
#pragma omp parallel for schedule(static) if (n > 2048)
  for (Index i = 0; i < n; ++i) fitRow(X, ref.j, i, ref.offset[i], ref.offset[i + 1], h, w, ref.G);
  // Reverse pairs: the lists are symmetric (one support), so row j holds i.
  ref.reverse.assign(pairs, -1);
  for (Index i = 0; i < n; ++i)
    for (Index k = ref.offset[i]; k < ref.offset[i + 1]; ++k) {
      ref.pair_row[k] = i;
      const Index j = ref.j[k];
      for (Index l = ref.offset[j]; l < ref.offset[j + 1]; ++l)
        if (ref.j[l] == i) ref.reverse[k] = l;
    }
  // Clamp partners: only clamped particles with a free neighbour matter (the strain energy
  // lives on free particles); the partner is the free particle at the mirror point.
  ref.partner.assign(n, -1);
  for (Index g = 0; g < n; ++g) {
    if (!isTl(g) || !sol.clamped[g]) continue;
    const Body& body = scene.bodies[ps.body[g]];
    bool near_free = false;
    for (Index k = ref.offset[g]; k < ref.offset[g + 1]; ++k) near_free |= !sol.clamped[ref.j[k]];
    if (!near_free || !body.clamp) continue;
    const auto xm = clampMirrorPoint(*body.clamp, body.shape, X[g]);
    if (!xm) continue;
    // The body's lattice is symmetric about a clamp face that lies on a lattice line between
    // particles, so the image is a particle; elsewhere take the nearest within dx/2.
    Real best = 0.5 * bodySpacing(scene, body);
    for (Index a = 0; a < n; ++a) {
      if (!isTl(a) || sol.clamped[a] || ps.body[a] != ps.body[g]) continue;
      const Real d = (X[a] - *xm).norm();
      if (d < best) best = d, ref.partner[g] = a;
    }
  }
  // Mirror pairs grouped by the partner they act on.
  ref.mirror_offset.assign(n + 1, 0);
  for (Index k = 0; k < pairs; ++k)
    if (const Index a = ref.partner[ref.j[k]]; a >= 0 && !sol.clamped[ref.pair_row[k]])
      ++ref.mirror_offset[a + 1];
  for (Index i = 0; i < n; ++i) ref.mirror_offset[i + 1] += ref.mirror_offset[i];
  ref.mirror_pair.assign(ref.mirror_offset[n], 0);
  std::vector<Index> fill(ref.mirror_offset.begin(), ref.mirror_offset.end() - 1);
  for (Index k = 0; k < pairs; ++k)
    if (const Index a = ref.partner[ref.j[k]]; a >= 0 && !sol.clamped[ref.pair_row[k]])
      ref.mirror_pair[fill[a]++] = k;
}

void computeDeformationGradient(const ParticleSet& ps, const SolidState& sol,
                                const ReferenceGradient& ref, std::vector<Mat2>& F) {
  const Index n = ps.n_real;
  F.assign(n, Mat2::Identity());
  auto displacement = [&](Index j) -> Vec2 {
    if (!sol.clamped[j]) return ps.x[j] - sol.x0[j];
    const Index a = ref.partner[j];
    return a >= 0 ? Vec2(sol.x0[a] - ps.x[a]) : Vec2::Zero();
  };
#pragma omp parallel for schedule(static) if (n > 2048)
  for (Index i = 0; i < n; ++i) {
    if (ref.offset[i] == ref.offset[i + 1]) continue;
    const Vec2 ui = displacement(i);
    Mat2 Fi = Mat2::Identity();
    for (Index k = ref.offset[i]; k < ref.offset[i + 1]; ++k)
      Fi += (displacement(ref.j[k]) - ui) * ref.G[k].transpose();
    F[i] = Fi;
  }
}

void computeTotalLagrangianForce(const ParticleSet& ps, const ReferenceGradient& ref,
                                 const std::vector<Mat2>& P, std::vector<Vec2>& accel) {
  const Index n = ps.n_real;
  accel.assign(n, Vec2::Zero());
#pragma omp parallel for schedule(static) if (n > 2048)
  for (Index a = 0; a < n; ++a) {
    if (ref.offset[a] == ref.offset[a + 1]) continue;
    Vec2 f = Vec2::Zero();
    for (Index k = ref.offset[a]; k < ref.offset[a + 1]; ++k) {
      const Index j = ref.j[k];
      f += ref.V[a] * P[a] * ref.G[k] - ref.V[j] * P[j] * ref.G[ref.reverse[k]];
    }
    for (Index m = ref.mirror_offset[a]; m < ref.mirror_offset[a + 1]; ++m) {
      const Index k = ref.mirror_pair[m];
      f += ref.V[ref.pair_row[k]] * P[ref.pair_row[k]] * ref.G[k];
    }
    accel[a] = f / ps.m[a];
  }
}

}  // namespace mitralsph
