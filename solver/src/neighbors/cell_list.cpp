#include "mitralsph/neighbors/cell_list.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

namespace mitralsph {

void CellList::build(const std::vector<Vec2>& points, Index n, Real reach, int cells_per_reach) {
  span_ = std::max(1, cells_per_reach);
  const Real cell = reach / span_;
  // Every pass runs on the threads (left serial, the second thread of a WCSPH step waited
  // through it): the box as a reduction, each thread's histogram of its own range of points,
  // then each thread scatters its range behind the points of the threads before it, cell by
  // cell, which is the serial counting sort's order exactly.
  const bool parallel = n > kParallelThreshold;
  const int threads = parallel ? omp_get_max_threads() : 1;
  Real lx = 0, ly = 0, hx = 0, hy = 0;
  if (n > 0) lx = hx = points[0].x(), ly = hy = points[0].y();
#pragma omp parallel for reduction(min : lx, ly) reduction(max : hx, hy) if (parallel)
  for (Index i = 1; i < n; ++i) {
    lx = std::min(lx, points[i].x()), ly = std::min(ly, points[i].y());
    hx = std::max(hx, points[i].x()), hy = std::max(hy, points[i].y());
  }
  lo_ = Vec2(lx, ly);
  inv_ = 1 / cell;
  nx_ = std::max(1, static_cast<int>(std::floor((hx - lx) * inv_)) + 1);
  ny_ = std::max(1, static_cast<int>(std::floor((hy - ly) * inv_)) + 1);
  const int nc = nx_ * ny_;
  start_.assign(nc + 1, 0);
  cell_.resize(n);
  sorted_.resize(n);
  fill_.resize(static_cast<std::size_t>(threads) * nc);
#pragma omp parallel num_threads(threads) if (parallel)
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
    const Index a = static_cast<Index>(static_cast<long long>(n) * t / nt);
    const Index b = static_cast<Index>(static_cast<long long>(n) * (t + 1) / nt);
    Index* count = fill_.data() + static_cast<std::size_t>(t) * nc;
    std::fill(count, count + nc, 0);
    for (Index i = a; i < b; ++i) ++count[cell_[i] = cellOf(points[i])];
#pragma omp barrier
#pragma omp single
    {
      // Cell c's points: thread 0's, then thread 1's, ...; fill_ becomes each thread's
      // next slot in each cell.
      Index next = 0;
      for (int c = 0; c < nc; ++c) {
        start_[c] = next;
        for (int u = 0; u < nt; ++u) {
          Index& f = fill_[static_cast<std::size_t>(u) * nc + c];
          const Index k = f;
          f = next;
          next += k;
        }
      }
      start_[nc] = next;
    }  // implicit barrier
    for (Index i = a; i < b; ++i) sorted_[count[cell_[i]]++] = i;
  }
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
