#pragma once
// SPH operators of the elastic solid. Each loops over the real particles i, writes one output
// array, and sees only the neighbours j that are real elastic particles of i's own body: two
// bodies (or a body and the fluid) interact only through the coupling, never through stress.
// Entries of particles that are not elastic are set to zero (B: the identity). The solid's
// sub-steps inside a fluid step use the same equations over a gathered patch of the elastic
// particles (schemes/solid_patch.hpp).
#include <cmath>
#include <vector>

#include "mitralsph/materials/elastic_solid.hpp"
#include "mitralsph/neighbors/neighbor_list.hpp"
#include "mitralsph/particles/particle_set.hpp"

namespace mitralsph {

inline bool sameSolid(const ParticleSet& ps, Index i, Index j) {
  return j < ps.n_real && ps.kind[j] == Kind::elastic && ps.body[j] == ps.body[i];
}

// Kernel-gradient correction (Bonet & Lok 1999): B_a = (sum_b V_b (x_b - x_a) (x)
// grad_a W_ab)^-1, V_b = m_b / rho_b, over the body's own particles; the identity where that
// sum is singular (fewer than two non-collinear neighbours). B_a = I inside a full lattice.
void computeKernelCorrection(const ParticleSet& ps, const NeighborList& nl, std::vector<Mat2>& B);

// Corrected velocity gradient, L_ij = du_i/dx_j: L_a = (sum_b V_b (u_b - u_a) (x)
// grad_a W_ab) B_a. Exact for a linear velocity field whatever the neighbourhood, so the free
// surfaces of a thin plate (where the plain SPH gradient sees half a kernel and under-reads
// the bending strain rate) get the right stress rate.
void computeSolidVelocityGradient(const ParticleSet& ps, const NeighborList& nl,
                                  const std::vector<Vec2>& v, const std::vector<Mat2>& B,
                                  std::vector<Mat2>& L);

// Continuity, drho_a/dt = rho_a sum_b V_b (u_a - u_b) . grad_a W_ab (as Eq. 19), own body only.
void computeSolidDensityRate(const ParticleSet& ps, const NeighborList& nl,
                             const std::vector<Vec2>& v, std::vector<Real>& drho);

// Artificial stress pair weight f_ab^n with f_ab = W(r_ab) / W(dx) (Monaghan 2000).
struct ArtificialStressParams {
  Real inv_W_dx = 0;           // 1 / W(dx) of the body's spacing
  static constexpr int n = 4;  // Monaghan's exponent (a constant: the pair loops unroll it)
  // Monaghan (1992) artificial viscosity, Pi_ab = -alpha c h mu_ab / rho_ab for approaching
  // pairs, mu_ab = u_ab . r_ab / (r_ab^2 + 0.01 h^2): damps the particle-scale noise of an
  // explicit solid (Gray et al. 2001 use it too). alpha = 0 turns it off.
  Real alpha = 0, c = 0, h = 0;
};

// The pair terms the operators share with the solid's sub-steps (schemes/solid_patch.hpp).
// B from the moment M = sum_b V_b (x_b - x_a) (x) grad_a W_ab: |det M| ~ 1 inside a body;
// below 1e-3 the inverse would amplify noise, not correct it.
inline Mat2 kernelCorrectionOf(const Mat2& M) {
  return std::abs(M.determinant()) > 1e-3 ? Mat2(M.inverse()) : Mat2(Mat2::Identity());
}
// f_ab^n, f_ab = W_ab / W(dx) (0 when the artificial stress is off: inv_W_dx = 0).
inline Real artificialStressWeight(Real W, const ArtificialStressParams& as) {
  const Real f = W * as.inv_W_dx;
  Real fn = 1;
  for (int e = 0; e < ArtificialStressParams::n; ++e) fn *= f;
  return fn;
}
// The artificial viscosity's pair term is -Pi_ab = min(u_ab . r_ab, 0) times this coefficient
// (u_ab = u_a - u_b, r_ab = x_a - x_b; 0 when alpha = 0): alpha c h / ((r_ab^2 + 0.01 h^2)
// rho_ab), rho_ab = (rho_a + rho_b) / 2, given as rho_a + rho_b. The pair's stress term gains
// -Pi_ab I. (No branch on alpha = 0, which gives 0, so that the pair loops vectorise; h > 0.)
inline Real artificialViscosityCoefficient(const ArtificialStressParams& as, Real r2,
                                           Real rho_sum) {
  return as.alpha * as.c * as.h / ((r2 + 0.01 * as.h * as.h) * 0.5 * rho_sum);
}

// Eqs. 3, 4, 16 with artificial stress (Monaghan 2000; Gray et al. 2001):
// a_a = sum_b m_b (sigma_a B_a / rho_a^2 + sigma_b B_b / rho_b^2 + (R_a + R_b) f_ab^n) .
// grad_a W_ab, with the correction B of each side (B = I: Eq. 16 as printed). The pair term
// stays antisymmetric, so momentum is conserved; the correction makes the divergence of a
// linear stress field exact at free surfaces too.
// sigma = -p I + S (in plane), minus the artificial viscosity m_b Pi_ab grad_a W_ab.
// `sigma_B` (sigma_a B_a / rho_a^2, computeCorrectedStress) and `R` are per real particle:
// the particle's factor is formed once, not once per pair.
void computeStressDivergence(const ParticleSet& ps, const NeighborList& nl,
                             const std::vector<Mat2>& sigma_B, const std::vector<Mat2>& R,
                             const ArtificialStressParams& as, std::vector<Vec2>& accel);

// sigma_B_a = sigma_a B_a / rho_a^2, the particle's factor in computeStressDivergence.
void computeCorrectedStress(const ParticleSet& ps, const std::vector<Mat2>& sigma,
                            const std::vector<Mat2>& B, std::vector<Mat2>& sigma_B);

}  // namespace mitralsph
