#include "mitralsph/neighbors/neighbor_list.hpp"

namespace mitralsph {

namespace {

template <class K>
void build(const std::vector<Vec2>& x, Index n_query, Index n_points, const K& kernel,
           CellList& cells, NeighborList& out) {
  const Real support = kernel.support();
  const Real s2 = support * support;
  cells.build(x, n_points, support);
  out.offset.assign(n_query + 1, 0);
  // Pass 1: count, so pass 2 writes each particle's slice without synchronisation.
#pragma omp parallel for schedule(static) if (n_query > kParallelThreshold)
  for (Index i = 0; i < n_query; ++i) {
    Index c = 0;
    const Vec2 xi = x[i];
    cells.forEachNear(xi, [&](Index j) {
      if (j != i && (xi - x[j]).squaredNorm() < s2) ++c;
    });
    out.offset[i + 1] = c;
  }
  for (Index i = 0; i < n_query; ++i) out.offset[i + 1] += out.offset[i];
  const std::size_t np = out.offset[n_query];
  out.j.resize(np);
  out.rij.resize(np);
  out.r.resize(np);
  out.W.resize(np);
  out.F.resize(np);
#pragma omp parallel for schedule(static) if (n_query > kParallelThreshold)
  for (Index i = 0; i < n_query; ++i) {
    Index k = out.offset[i];
    const Vec2 xi = x[i];
    cells.forEachNear(xi, [&](Index j) {
      if (j == i) return;
      const Vec2 d = xi - x[j];
      const Real r2 = d.squaredNorm();
      if (r2 >= s2) return;
      const Real r = std::sqrt(r2);
      out.j[k] = j;
      out.rij[k] = d;
      out.r[k] = r;
      out.W[k] = kernel.W(r);
      out.F[k] = r > 0 ? kernel.dWdr(r) / r : 0;
      ++k;
    });
  }
}

template <class K>
void refresh(const std::vector<Vec2>& x, Index n_query, const K& kernel, NeighborList& nl) {
#pragma omp parallel for schedule(static) if (n_query > kParallelThreshold)
  for (Index i = 0; i < n_query; ++i) {
    const Vec2 xi = x[i];
    for (Index k = nl.offset[i]; k < nl.offset[i + 1]; ++k) {
      const Vec2 d = xi - x[nl.j[k]];
      const Real r = d.norm();
      nl.rij[k] = d;
      nl.r[k] = r;
      nl.W[k] = kernel.W(r);
      nl.F[k] = r > 0 ? kernel.dWdr(r) / r : 0;
    }
  }
}

}  // namespace

void refreshPairGeometry(const std::vector<Vec2>& x, Index n_query, const AnyKernel& kernel,
                         NeighborList& nl) {
  std::visit([&](const auto& k) { refresh(x, n_query, k, nl); }, kernel);
}

void buildNeighborList(const std::vector<Vec2>& x, Index n_query, Index n_points,
                       const AnyKernel& kernel, CellList& cells, NeighborList& out) {
  std::visit([&](const auto& k) { build(x, n_query, n_points, k, cells, out); }, kernel);
}

}  // namespace mitralsph
