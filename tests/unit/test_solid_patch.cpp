// The solid's sub-step operators on a gathered patch (schemes/solid_patch.hpp) against the
// general solid operators over the whole ParticleSet (operators/solid_operators.hpp), which
// the solid-only scheme uses: the same equations, so the same kernel correction, velocity
// gradient and stress divergence to rounding, on two elastic bodies side by side (closer than
// the kernel's support: no pair may join them) with fluid particles among them (never in a
// pair), a non-uniform velocity, stress and pressure, artificial stress and viscosity on.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "mitralsph/kernels/kernel.hpp"
#include "mitralsph/neighbors/neighbor_list.hpp"
#include "mitralsph/operators/solid_operators.hpp"
#include "mitralsph/schemes/solid_patch.hpp"

namespace mitralsph {
namespace {

constexpr Real kDs = 2.5e-4;  // solid spacing
constexpr Real kRho = 1100;

struct Bodies {
  ParticleSet ps;
  SolidState solid;
};

// Two plates of 16 x 4 particles, the second 1.5 spacings above the first; a fluid particle
// between each pair of columns of the gap; a smooth velocity with a rotation and a shear, and
// a stress and pressure that vary along the plates.
Bodies buildBodies() {
  Bodies b;
  ParticleId id = 0;
  for (int body = 0; body < 2; ++body)
    for (int i = 0; i < 16; ++i)
      for (int j = 0; j < 4; ++j) {
        // A slightly disordered lattice, so that the correction B is not the identity.
        const Vec2 x((i + 0.5 + 0.07 * std::sin(3.1 * i + j)) * kDs,
                     (j + 0.5 + 0.05 * std::cos(1.7 * i - j) + body * 5.5) * kDs);
        const Vec2 v(0.2 * x.y() / kDs * 1e-2 - 0.03 * std::sin(x.x() / kDs),
                     -0.1 * x.x() / kDs * 1e-2 + 0.02 * std::cos(x.y() / kDs));
        const Index a =
            b.ps.add(Kind::elastic, x, v, kRho * kDs * kDs, kRho * (1 + 1e-3 * j), id++);
        b.ps.body[a] = body;
        b.ps.p[a] = 50 * std::sin(0.4 * i) + 10 * j;
      }
  for (int i = 0; i < 16; ++i)
    b.ps.add(Kind::fluid, Vec2((i + 0.5) * kDs, 4.75 * kDs), Vec2(0.1, 0), 1000 * kDs * kDs, 1000,
             id++);
  const Index n = b.ps.n_real;
  b.solid.S.assign(n, Stress4{});
  b.solid.clamped.assign(n, 0);
  b.solid.v_end.assign(b.ps.v.begin(), b.ps.v.begin() + n);
  for (Index a = 0; a < n; ++a) {
    if (b.ps.kind[a] != Kind::elastic) continue;
    const Real s = b.ps.x[a].x() / kDs;
    b.solid.S[a] = Stress4{400 * std::sin(0.3 * s), -150 + 20 * s, -300 * std::cos(0.2 * s), 0};
    b.solid.S[a].zz = -(b.solid.S[a].xx + b.solid.S[a].yy);
  }
  return b;
}

template <class T>
Real maxNorm(const std::vector<T>& v) {
  Real m = 0;
  for (const T& e : v) m = std::max<Real>(m, e.norm());
  return m;
}

TEST(SolidPatch, OperatorsMatchTheGeneralSolidOperators) {
  const Bodies b = buildBodies();
  const ParticleSet& ps = b.ps;
  const Index n = ps.n_real;
  const CubicSpline kernel(kHOverDx * kDs);
  ArtificialStressParams as;
  as.inv_W_dx = 1 / kernel.W(kDs);
  as.alpha = 1, as.c = 30, as.h = kernel.h();
  const std::vector<Real> G = {2e5, 3e5}, eps = {0.3, 0.3};

  // General operators over the whole set, with the list of the kernel's support.
  NeighborList nl;
  CellList cells;
  buildNeighborList(ps.x, n, n, kernel, cells, nl);
  std::vector<Mat2> B, L, sigma(n), sigma_B, R(n);
  std::vector<Vec2> accel;
  computeKernelCorrection(ps, nl, B);
  computeSolidVelocityGradient(ps, nl, ps.v, B, L);
  for (Index i = 0; i < n; ++i) {
    sigma[i] = b.solid.S[i].inPlane();
    // (from the deviatoric stress alone: the pressure reaches the solid through the fluid's
    // difference-form gradient, not the symmetric form that is prone to tensile instability)
    R[i] = ps.kind[i] == Kind::elastic ? artificialStress(sigma[i], ps.rho[i], eps[ps.body[i]])
                                       : Mat2(Mat2::Zero());
  }
  computeCorrectedStress(ps, sigma, B, sigma_B);
  computeStressDivergence(ps, nl, sigma_B, R, as, accel);

  // The patch, with a list cut at 1.2 supports (the sub-steps' skin).
  SolidPatch patch;
  CellList patch_cells;
  gatherSolidPatch(ps, b.solid, G, eps, patch);
  buildPatchPairs(1.2 * kernel.support(), patch_cells, patch);
  refreshPatchPairs(AnyKernel(kernel), as, patch);
  std::vector<Mat2> pB, pL, pSB, pR;
  std::vector<Vec2> pa;
  patchKernelCorrection(patch, pB);
  patchVelocityGradient(patch, pB, pL);
  patchCorrectedStress(patch, pB, pSB);
  patchArtificialStress(patch, pR);
  patchStressDivergence(patch, pSB, pR, as, pa);

  ASSERT_EQ(patch.size(), 128);
  // The pair loop may run a build for a wider vector unit: every build gives the scalar
  // expressions' bits.
  long differ = 0;
  for (Index a = 0; a < patch.size(); ++a)
    for (Index q = patch.begin(a); q < patch.end(a); ++q) {
      const Vec2 d = patch.x[a] - patch.x[patch.j[q]];
      const Real r2 = d.x() * d.x() + d.y() * d.y();
      Real W, F;
      kernel.pairValues(std::sqrt(r2), W, F);
      const Real rho_sum = patch.rho[a] + patch.rho[patch.j[q]];
      differ += patch.gradW[q] != Vec2(F * d.x(), F * d.y()) ||
                patch.fn[q] != artificialStressWeight(W, as) ||
                patch.visc[q] != artificialViscosityCoefficient(as, r2, rho_sum);
    }
  EXPECT_EQ(differ, 0) << "pairs whose cached values are not the scalar expressions' bits";
  long cross_body = 0;
  for (Index a = 0; a < patch.size(); ++a)
    for (Index q = patch.begin(a); q < patch.end(a); ++q)
      cross_body += ps.body[patch.global[a]] != ps.body[patch.global[patch.j[q]]];
  EXPECT_EQ(cross_body, 0) << "pairs joining the two bodies";

  Real dB = 0, dL = 0, da = 0, B_off = 0;
  for (Index a = 0; a < patch.size(); ++a) {
    const Index i = patch.global[a];
    dB = std::max(dB, (pB[a] - B[i]).norm());
    dL = std::max(dL, (pL[a] - L[i]).norm());
    da = std::max(da, (pa[a] - accel[i]).norm());
    B_off = std::max(B_off, (B[i] - Mat2::Identity()).norm());
  }
  const Real B_scale = maxNorm(B), L_scale = maxNorm(L), a_scale = maxNorm(accel);
  std::printf(
      "patch against general operators: |dB| %.1e of %.2f, |dL| %.1e of %.3g 1/s, "
      "|da| %.1e of %.3g m/s^2 (B - I up to %.2f)\n",
      dB, B_scale, dL, L_scale, da, a_scale, B_off);
  EXPECT_GT(B_off, 0.05);  // the test sees a real correction, a real gradient and force
  EXPECT_GT(L_scale, 1);
  EXPECT_GT(a_scale, 1);
  EXPECT_LT(dB, 1e-12 * B_scale);
  EXPECT_LT(dL, 1e-12 * L_scale);
  EXPECT_LT(da, 1e-12 * a_scale);

  // The pressure's gauge does not reach the solid's own forces: a uniform 1 bar more on every
  // particle leaves the patch's acceleration bit for bit.
  Bodies shifted = buildBodies();
  for (Real& p : shifted.ps.p) p += 1e5;
  SolidPatch patch2;
  CellList cells2;
  gatherSolidPatch(shifted.ps, shifted.solid, G, eps, patch2);
  buildPatchPairs(1.2 * kernel.support(), cells2, patch2);
  refreshPatchPairs(AnyKernel(kernel), as, patch2);
  std::vector<Mat2> qB, qSB, qR;
  std::vector<Vec2> qa;
  patchKernelCorrection(patch2, qB);
  patchCorrectedStress(patch2, qB, qSB);
  patchArtificialStress(patch2, qR);
  patchStressDivergence(patch2, qSB, qR, as, qa);
  ASSERT_EQ(qa.size(), pa.size());
  long moved = 0;
  for (std::size_t a = 0; a < qa.size(); ++a) moved += qa[a] != pa[a];
  EXPECT_EQ(moved, 0) << "solid particles whose acceleration changed with the pressure's gauge";
}

}  // namespace
}  // namespace mitralsph
