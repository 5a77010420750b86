#pragma once
// SPH operators of the total-Lagrangian elastic solid: every derivative is taken in the
// reference (t = 0) configuration X over neighbours fixed at t = 0, so there is no tensile
// instability and no stress rate to integrate (the stress is a function of the deformation
// gradient F). Only particles of bodies with material.formulation "total_lagrangian" take
// part; each operator writes one array indexed like the real particles (zero elsewhere).
//
// Second-order reference gradient. The kernel-gradient correction of the updated-Lagrangian
// solid (Bonet & Lok 1999) is exact for linear fields only; bending makes the axial
// displacement quadratic across the plate, and at a free surface the one-sided
// neighbourhood turns that second-order term into an error in the strain (0.929 of the
// bending strain in the surface layer at H/dx = 10: the plate too soft by ~7%). A quadratic
// weighted least-squares fit is exact for quadratic fields at every particle:
//   grad f_i = sum_j (f_j - f_i) G_ij,   G_ij = [A_i^-1 p(X_ij)]_(1,2) w_ij,
//   A_i = sum_j w_ij p(X_ij) p(X_ij)^T,  p(X) = (X, Y, X^2/2, XY, Y^2/2),  X_ij = X_j - X_i,
// w_ij = V_j W(|X_ij|), V_j = m_j / rho0_j (the reference volume).
#include <vector>

#include "mitralsph/kernels/kernel.hpp"
#include "mitralsph/materials/elastic_solid.hpp"
#include "mitralsph/particles/particle_set.hpp"
#include "mitralsph/particles/solid_state.hpp"
#include "mitralsph/scene/scene.hpp"

namespace mitralsph {

// The reference neighbourhood of the total-Lagrangian particles with its gradient weights,
// built once from SolidState::x0 and again only when the particles are reordered.
struct ReferenceGradient {
  std::vector<Index> offset;   // n_real + 1; rows of other particles are empty
  std::vector<Index> j;        // neighbour of each pair (same body, also total-Lagrangian)
  std::vector<Vec2> G;         // gradient weight G_ij of each pair
  std::vector<Index> reverse;  // pair (j, i) of each pair (i, j)
  std::vector<Real> V;         // reference volume m / rho0 per real particle
  // Clamp as a Dirichlet face (clamp_mirror.hpp): the free particle whose displacement a
  // clamped particle mirrors (-1: u = 0), and for each free particle a the pairs (k, g) whose
  // clamped neighbour g mirrors a, with the row k of each pair.
  std::vector<Index> partner;
  std::vector<Index> mirror_offset, mirror_pair, pair_row;
  std::vector<ParticleId> ids;  // ps.id when built: a reorder changes them

  bool builtFor(const ParticleSet& ps) const;
};

// `formulation_tl[b]` marks the scene bodies that use the total-Lagrangian formulation.
// A particle whose quadratic fit is singular (fewer than five independent neighbours, as in
// a body one or two particles thick) falls back to the linear fit, p(X) = (X, Y).
void buildReferenceGradient(const Scene& scene, const ParticleSet& ps, const SolidState& sol,
                            const std::vector<char>& formulation_tl, const AnyKernel& kernel,
                            ReferenceGradient& ref);

// Deformation gradient F_i = I + sum_j (u_j - u_i) (x) G_ij, u = x - X, a clamped neighbour
// contributing the mirror of its partner's displacement (-u_partner, 0 without a partner).
// I for particles that are not total-Lagrangian.
void computeDeformationGradient(const ParticleSet& ps, const SolidState& sol,
                                const ReferenceGradient& ref, std::vector<Mat2>& F);

// Conjugate force of the discrete strain energy sum_i V_i Psi(F_i) over the free particles
// (clamped particles carry none: the body ends at the clamp face), a_a = -(1/m_a) dE/dx_a:
//   m_a a_a = V_a P_a sum_j G_aj - sum_k V_k P_k G_ka + sum_{(k,g): g mirrors a} V_k P_k G_kg.
// Energy-conserving and momentum-conserving up to the clamp's reaction. `P` is the first
// Piola-Kirchhoff stress per real particle (zero on clamped particles).
void computeTotalLagrangianForce(const ParticleSet& ps, const ReferenceGradient& ref,
                                 const std::vector<Mat2>& P, std::vector<Vec2>& accel);

}  // namespace mitralsph
