#include "mitralsph/neighbors/cell_list.hpp"

#include <algorithm>
#include <cmath>

namespace mitralsph {

void CellList::build(const std::vector<Vec2>& points, Index n, Real reach, int cells_per_reach) {
  span_ = std::max(1, cells_per_reach);
  const Real cell = reach / span_;
  Vec2 lo = Vec2::Constant(0), hi = Vec2::Constant(0);
  if (n > 0) lo = hi = points[0];
  for (Index i = 1; i < n; ++i) {
    lo = lo.cwiseMin(points[i]);
    hi = hi.cwiseMax(points[i]);
  }
  lo_ = lo;
  inv_ = 1 / cell;
  nx_ = std::max(1, static_cast<int>(std::floor((hi.x() - lo.x()) * inv_)) + 1);
  ny_ = std::max(1, static_cast<int>(std::floor((hi.y() - lo.y()) * inv_)) + 1);
  const int nc = nx_ * ny_;
  start_.assign(nc + 1, 0);
  cell_.resize(n);
  for (Index i = 0; i < n; ++i) {
    cell_[i] = cellOf(points[i]);
    ++start_[cell_[i] + 1];
  }
  for (int c = 0; c < nc; ++c) start_[c + 1] += start_[c];
  sorted_.resize(n);
  std::vector<Index> fill(start_.begin(), start_.end() - 1);
  for (Index i = 0; i < n; ++i) sorted_[fill[cell_[i]]++] = i;
}

std::vector<Index> cellOrder(const std::vector<Vec2>& points, Index n, Real cell) {
  CellList cl;
  cl.build(points, n, cell);
  std::vector<Index> order;
  order.reserve(n);
  std::vector<int> cells(n);
  std::vector<Index> count(cl.cellCount() + 1, 0);
  for (Index i = 0; i < n; ++i) ++count[(cells[i] = cl.cellOf(points[i])) + 1];
  for (int c = 0; c < cl.cellCount(); ++c) count[c + 1] += count[c];
  order.resize(n);
  for (Index i = 0; i < n; ++i) order[count[cells[i]]++] = i;
  return order;
}

}  // namespace mitralsph
