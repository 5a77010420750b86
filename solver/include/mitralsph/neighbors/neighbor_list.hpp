#pragma once
// One neighbour list per step, shared by every operator, with pair quantities cached once:
// r_ij = x_i - x_j, W_ij and F_ij = (dW/dr)/r, so grad_i W_ij = F_ij r_ij (Eq. 15). |r_ij| is
// not kept: every operator needs only |r_ij|^2 = r_ij . r_ij, and the pair arrays are most of
// a run's memory (36 bytes per pair instead of 44).
#include <vector>

#include "mitralsph/core/types.hpp"
#include "mitralsph/kernels/kernel.hpp"
#include "mitralsph/neighbors/cell_list.hpp"

namespace mitralsph {

struct NeighborList {
  std::vector<Index> offset;  // n_query + 1
  std::vector<Index> j;
  std::vector<Vec2> rij;
  std::vector<Real> W, F;
  std::vector<std::vector<Index>> found;  // build scratch: neighbours found, one per thread

  Index begin(Index i) const { return offset[i]; }
  Index end(Index i) const { return offset[i + 1]; }
  std::size_t pairs() const { return j.size(); }
};

// Lists, for each query point i in [0, n_query), every point j != i in [0, n_points) with
// |x_i - x_j| < support. Deterministic order (by cell, then index).
void buildNeighborList(const std::vector<Vec2>& x, Index n_query, Index n_points,
                       const AnyKernel& kernel, CellList& cells, NeighborList& out);

// Recomputes the cached pair quantities of the same pairs at new positions x (real and image
// entries moved within a step, e.g. to a predictor's half step). Pairs that moved apart beyond
// the support get W = F = 0; pairs that came within it are missed until the next build, which
// is the usual treatment of a neighbour list kept for a whole step (they enter at W ~ 0).
void refreshPairGeometry(const std::vector<Vec2>& x, Index n_query, const AnyKernel& kernel,
                         NeighborList& nl);

}  // namespace mitralsph
