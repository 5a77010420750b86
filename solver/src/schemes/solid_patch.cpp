#include "mitralsph/schemes/solid_patch.hpp"

#include <algorithm>
#include <cmath>

#include "mitralsph/core/pair_loop.hpp"

namespace mitralsph {

void gatherSolidPatch(const ParticleSet& ps, const SolidState& solid,
                      const std::vector<Real>& G_of_body, const std::vector<Real>& eps_of_body,
                      SolidPatch& patch) {
  patch.global.clear();
  for (Index i = 0; i < ps.n_real; ++i)
    if (ps.kind[i] == Kind::elastic) patch.global.push_back(i);
  const Index n = patch.size();
  patch.m.resize(n), patch.V.resize(n), patch.rho.resize(n);
  patch.body.resize(n), patch.G.resize(n), patch.eps.resize(n), patch.clamped.resize(n);
  patch.x.resize(n), patch.v.resize(n), patch.S.resize(n);
  for (Index a = 0; a < n; ++a) {
    const Index i = patch.global[a];
    patch.m[a] = ps.m[i];
    patch.rho[a] = ps.rho[i];
    patch.V[a] = ps.m[i] / ps.rho[i];
    patch.body[a] = ps.body[i];
    patch.G[a] = G_of_body[ps.body[i]];
    patch.eps[a] = eps_of_body[ps.body[i]];
    patch.clamped[a] = solid.clamped[i];
    patch.x[a] = ps.x[i];
    patch.v[a] = solid.v_end[i];
    patch.S[a] = solid.S[i];
  }
}

void buildPatchPairs(Real cut, CellList& cells, SolidPatch& patch) {
  const Index n = patch.size();
  const Real cut2 = cut * cut;
  cells.build(patch.x, n, cut);
  patch.offset.assign(n + 1, 0);
  patch.j.clear();
  // Two bodies interact only through the fluid, never through stress: same-body pairs only.
  for (Index a = 0; a < n; ++a) {
    const Vec2 xa = patch.x[a];
    cells.forEachNear(xa, [&](Index b) {
      if (b != a && patch.body[b] == patch.body[a] && (xa - patch.x[b]).squaredNorm() < cut2)
        patch.j.push_back(b);
    });
    patch.offset[a + 1] = static_cast<Index>(patch.j.size());
  }
  const std::size_t np = patch.j.size();
  patch.rij.resize(np), patch.gradW.resize(np), patch.fn.resize(np), patch.visc.resize(np);
}

namespace {

// grad W, f^n and the viscosity's coefficient of the pairs [0, np) from their r_ij (x, y
// interleaved in d) and rho_a + rho_b (in visc, overwritten). One flat loop over the pairs,
// which the compiler vectorises: a sqrt and two divisions per pair, one at a time, were the
// divider's throughput and 40% of the sub-steps. (Scalar components, not Eigen's Vec2
// expressions, which GCC does not vectorise here.) Built for the widest vector unit the
// processor has, with the same bits (core/pair_loop.hpp).
template <class K>
MITRALSPH_PAIR_LOOP void patchPairValues(const K& k, const ArtificialStressParams& as,
                                         std::size_t np, const Real* d, Real* rho_sum, Real* grad,
                                         Real* fn, Real* visc) {
#pragma omp simd
  for (std::size_t q = 0; q < np; ++q) {
    const Real dx = d[2 * q], dy = d[2 * q + 1];
    const Real r2 = dx * dx + dy * dy, r = std::sqrt(r2);
    Real W, F;
    k.pairValues(r, W, F);
    grad[2 * q] = F * dx;
    grad[2 * q + 1] = F * dy;
    fn[q] = artificialStressWeight(W, as);
    visc[q] = artificialViscosityCoefficient(as, r2, rho_sum[q]);
  }
}

}  // namespace

void refreshPatchPairs(const AnyKernel& kernel, const ArtificialStressParams& as,
                       SolidPatch& patch) {
  const Index n = patch.size();
  const std::size_t np = patch.j.size();
  if (np == 0) return;
  // Raw pointers: the stores through the patch's vectors would otherwise make the compiler
  // reload every vector's data pointer for each pair.
  const Index* off = patch.offset.data();
  const Index* nb = patch.j.data();
  const Vec2* x = patch.x.data();
  const Real* rho = patch.rho.data();
  Vec2* rij = patch.rij.data();
  Real* rho_sum = patch.visc.data();  // holds rho_a + rho_b until the second loop
  for (Index a = 0; a < n; ++a)
    for (Index q = off[a]; q < off[a + 1]; ++q) {
      rij[q] = x[a] - x[nb[q]];
      rho_sum[q] = rho[a] + rho[nb[q]];
    }
  std::visit(
      [&](const auto& k) {
        patchPairValues(k, as, np, rij[0].data(), rho_sum, patch.gradW[0].data(), patch.fn.data(),
                        patch.visc.data());
      },
      kernel);
}

void patchKernelCorrection(const SolidPatch& patch, std::vector<Mat2>& B) {
  const Index n = patch.size();
  B.resize(n);
  for (Index a = 0; a < n; ++a) {
    Mat2 M = Mat2::Zero();
    for (Index q = patch.begin(a); q < patch.end(a); ++q)
      M += patch.V[patch.j[q]] * (-patch.rij[q]) * patch.gradW[q].transpose();
    B[a] = kernelCorrectionOf(M);
  }
}

void patchVelocityGradient(const SolidPatch& patch, const std::vector<Mat2>& B,
                           std::vector<Mat2>& L) {
  const Index n = patch.size();
  L.resize(n);
  for (Index a = 0; a < n; ++a) {
    Mat2 G = Mat2::Zero();
    for (Index q = patch.begin(a); q < patch.end(a); ++q) {
      const Index b = patch.j[q];
      G += patch.V[b] * (patch.v[b] - patch.v[a]) * patch.gradW[q].transpose();
    }
    L[a] = G * B[a];
  }
}

void patchCorrectedStress(const SolidPatch& patch, const std::vector<Mat2>& B,
                          std::vector<Mat2>& sigma_B) {
  const Index n = patch.size();
  sigma_B.resize(n);
  const bool pressure = !patch.p.empty();
  for (Index a = 0; a < n; ++a) {
    Mat2 sigma = patch.S[a].inPlane();
    if (pressure) sigma -= patch.p[a] * Mat2::Identity();
    sigma_B[a] = sigma * B[a] / (patch.rho[a] * patch.rho[a]);
  }
}

void patchArtificialStress(const SolidPatch& patch, std::vector<Mat2>& R) {
  const Index n = patch.size();
  R.resize(n);
  // Tensile instability comes from the symmetric form sum_b m_b (s_a/rho_a^2 + s_b/rho_b^2)
  // grad W under tension, and here only the deviatoric stress enters that form: the
  // projection's pressure acts on the solid through the fluid's pressure gradient (the
  // difference form, blind to a uniform level). So the artificial stress is the deviatoric
  // stress's alone. Built from the total stress it depended on the pressure's gauge (the tip
  // moved 0.6 um in 0.06 s with the outlet at +1 bar) and fed the projection's pressure noise
  // back into the solid: with solid_substeps off the run stopped at step 128, 262 without.
  for (Index a = 0; a < n; ++a)
    R[a] = artificialStress(patch.S[a].inPlane(), patch.rho[a], patch.eps[a]);
}

void patchStressDivergence(const SolidPatch& patch, const std::vector<Mat2>& sigma_B,
                           const std::vector<Mat2>& R, const ArtificialStressParams& as,
                           std::vector<Vec2>& accel) {
  const Index n = patch.size();
  accel.resize(n);
  const bool stress = as.inv_W_dx > 0;
  for (Index a = 0; a < n; ++a) {
    Vec2 acc = Vec2::Zero();
    for (Index q = patch.begin(a); q < patch.end(a); ++q) {
      const Index b = patch.j[q];
      Mat2 pair = sigma_B[a] + sigma_B[b];
      if (stress) pair += patch.fn[q] * (R[a] + R[b]);
      // -Pi_ab I applied to grad W as a scalar (adding it to pair's diagonal in place made
      // the compiler store two scalars and reload them as a pair: a stalled store forward).
      const Real visc =
          std::min<Real>((patch.v[a] - patch.v[b]).dot(patch.rij[q]), 0) * patch.visc[q];
      acc += patch.m[b] * (pair * patch.gradW[q] + visc * patch.gradW[q]);
    }
    accel[a] = acc;
  }
}

}  // namespace mitralsph
