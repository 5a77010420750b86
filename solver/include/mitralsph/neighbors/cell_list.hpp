#pragma once
// Counting-sort cell list (cells of the kernel's support) over all particles, real and image.
#include <vector>

#include "mitralsph/core/types.hpp"

namespace mitralsph {

class CellList {
 public:
  // Bins points[0, n) into square cells of side reach / cells_per_reach, so that every point within
  // `reach` of p lies in the (2 cells_per_reach + 1)^2 cells around p's cell. Finer cells (2 per
  // reach) scan 6.25 reach^2 of area instead of 9: about 40 candidates instead of 57 for the 20
  // neighbours of h = 1.3 dx.
  void build(const std::vector<Vec2>& points, Index n, Real reach, int cells_per_reach = 1);
  // Calls f(idx, count) for each row of cells around p that covers `reach`: the row's cells
  // are contiguous in the sorted order, so each row is one run of point indices (a superset).
  template <class F>
  void forEachRowNear(const Vec2& p, F&& f) const {
    const int cx = cellX(p.x()), cy = cellY(p.y());
    const int x0 = std::max(cx - span_, 0), x1 = std::min(cx + span_, nx_ - 1);
    for (int y = std::max(cy - span_, 0); y <= std::min(cy + span_, ny_ - 1); ++y) {
      const Index b = start_[y * nx_ + x0], e = start_[y * nx_ + x1 + 1];
      if (e > b) f(sorted_.data() + b, e - b);
    }
  }
  // Calls f(j) for every point in the cells around p that cover `reach` (a superset).
  template <class F>
  void forEachNear(const Vec2& p, F&& f) const {
    forEachRowNear(p, [&](const Index* idx, Index count) {
      for (Index k = 0; k < count; ++k) f(idx[k]);
    });
  }
  // Row-major cell index of a point, for ordering particles by cell.
  int cellOf(const Vec2& p) const { return cellY(p.y()) * nx_ + cellX(p.x()); }
  int cellCount() const { return nx_ * ny_; }

 private:
  int cellX(Real x) const { return clampi(static_cast<int>((x - lo_.x()) * inv_), nx_); }
  int cellY(Real y) const { return clampi(static_cast<int>((y - lo_.y()) * inv_), ny_); }
  static int clampi(int c, int n) { return c < 0 ? 0 : (c >= n ? n - 1 : c); }

  Vec2 lo_ = Vec2::Zero();
  Real inv_ = 1;
  int nx_ = 1, ny_ = 1;
  int span_ = 1;               // cells per reach
  std::vector<Index> start_;   // nx*ny + 1 offsets into sorted_
  std::vector<Index> sorted_;  // point indices, grouped by cell
  std::vector<int> cell_;      // scratch: cell of each point
  std::vector<Index> fill_;    // scratch: each thread's count, then next slot, per cell
};

// Permutation that orders points[0, n) by cell (stable), for memory locality.
std::vector<Index> cellOrder(const std::vector<Vec2>& points, Index n, Real cell);

}  // namespace mitralsph
