#pragma once
// The elastic particles of a fluid step, gathered into contiguous arrays for the solid's
// sub-steps (SolidSubstepper), with their own pair list in local indices.
//
// Why not the general operators of solid_operators.hpp over the ParticleSet: a sub-step
// touches only the leaflet's ~850 particles of 17,000, hundreds of times per fluid step, and
// there each pair paid a division m_j / rho_j, a same-body test on scattered arrays and the
// kernel gradient F r_ij formed three times (the solid's operators were 74% of the default
// scene's first 0.03 s in perf). Here the list holds only same-body pairs, the volumes are
// formed once per fluid step, and grad W, the artificial-stress weight f^n and the artificial
// viscosity's coefficient once per sub-step (the viscosity then without a division or a
// branch per pair). The equations are the same ones (the pair terms are shared with
// solid_operators.hpp).
#include <vector>

#include "mitralsph/kernels/kernel.hpp"
#include "mitralsph/materials/elastic_solid.hpp"
#include "mitralsph/neighbors/cell_list.hpp"
#include "mitralsph/operators/solid_operators.hpp"
#include "mitralsph/particles/particle_set.hpp"
#include "mitralsph/particles/solid_state.hpp"

namespace mitralsph {

struct SolidPatch {
  std::vector<Index> global;  // ParticleSet index of each local particle (ascending)
  // Fixed over a fluid step's sub-steps.
  std::vector<Real> m, V, rho;  // V = m / rho
  std::vector<int> body;        // scene body
  std::vector<Real> G, eps;     // the body's shear modulus and artificial stress
  std::vector<char> clamped;
  // Evolved by the sub-steps.
  std::vector<Vec2> x, v;
  std::vector<Stress4> S;
  // A solid with its own bulk response (WCSPH: SolidSubstepper's bulk sound speed): the
  // pressure of each particle, p = c^2 (rho - rho0), with rho evolved by the sub-steps from
  // the velocity gradient. Empty when the pressure comes from the fluid's projection (ISPH).
  std::vector<Real> rho0, p;
  // Same-body pairs within the list's cut, local indices; geometry of the current positions.
  std::vector<Index> offset, j;
  std::vector<Vec2> rij, gradW;  // x_i - x_j and grad_i W_ij
  std::vector<Real> fn;          // artificial-stress weight (W_ij / W(dx))^n
  std::vector<Real> visc;        // artificial viscosity's coefficient of min(u_ij . r_ij, 0)

  Index size() const { return static_cast<Index>(global.size()); }
  Index begin(Index i) const { return offset[i]; }
  Index end(Index i) const { return offset[i + 1]; }
};

// Takes the elastic particles' state: positions, the velocity they ended the last sub-step
// with (solid.v_end), stress, mass, density and the projection's pressure.
void gatherSolidPatch(const ParticleSet& ps, const SolidState& solid,
                      const std::vector<Real>& G_of_body, const std::vector<Real>& eps_of_body,
                      SolidPatch& patch);

// Lists the same-body pairs closer than `cut` (a superset of the support: a skin for the
// sub-steps' motion). Deterministic order: by cell, then index.
void buildPatchPairs(Real cut, CellList& cells, SolidPatch& patch);

// r_ij, grad_i W_ij, f_ij^n and the viscosity's coefficient of the listed pairs at the patch's
// current positions.
void refreshPatchPairs(const AnyKernel& kernel, const ArtificialStressParams& as,
                       SolidPatch& patch);

// The operators of solid_operators.hpp over the patch (same equations, same order of sums);
// patchCorrectedStress takes the total stress S - p I where the patch carries a pressure.
void patchKernelCorrection(const SolidPatch& patch, std::vector<Mat2>& B);
void patchVelocityGradient(const SolidPatch& patch, const std::vector<Mat2>& B,
                           std::vector<Mat2>& L);
void patchCorrectedStress(const SolidPatch& patch, const std::vector<Mat2>& B,
                          std::vector<Mat2>& sigma_B);
void patchArtificialStress(const SolidPatch& patch, std::vector<Mat2>& R);
void patchStressDivergence(const SolidPatch& patch, const std::vector<Mat2>& sigma_B,
                           const std::vector<Mat2>& R, const ArtificialStressParams& as,
                           std::vector<Vec2>& accel);

}  // namespace mitralsph
