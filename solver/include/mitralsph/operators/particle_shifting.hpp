#pragma once
// Particle shifting (Lind, Xu, Stansby & Rogers, J. Comput. Phys. 231, 2012): after the move,
// fluid particles are displaced down the gradient of the particle concentration,
//   dr_a = -D grad C_a,  D = A h |u_a| dt,
//   grad C_a = sum_b V_b (1 + R (W_ab / W(dx))^n) grad W_ab   (R = 0.2, n = 4),
// which keeps the distribution regular where the Lagrangian motion would stretch it into
// lines and voids (here: the boundary layer behind the paper's plug inlet). The fluid shifts,
// and with `buffers` the open sides' buffer particles too (the schemes keep their shift along
// the side: alongOpenSides); walls and solids never do.
#include <vector>

#include "mitralsph/neighbors/neighbor_list.hpp"
#include "mitralsph/particles/particle_set.hpp"

namespace mitralsph {

struct ShiftingParams {
  Real A = 2;  // Lind et al.'s coefficient; 0 turns shifting off
  Real h = 0;
  Real dt = 0;
  Real W_dx = 0;         // W at the particle spacing
  Real max_shift = 0;    // cap on |dr| (a fraction of the spacing) for robustness
  Real speed = 0;        // > 0: D = A h speed dt for every particle instead of A h |u_a| dt
  bool buffers = false;  // buffer particles shift too
};

void computeShiftingDisplacement(const ParticleSet& ps, const NeighborList& nl,
                                 const ShiftingParams& sp, const std::vector<Real>& inv_rho,
                                 std::vector<Vec2>& dr);  // inv_rho: computeInverseDensity

}  // namespace mitralsph
