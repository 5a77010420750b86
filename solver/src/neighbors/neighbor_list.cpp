#include "mitralsph/neighbors/neighbor_list.hpp"

#include <omp.h>

#include "mitralsph/core/grow.hpp"
#include "mitralsph/core/pair_loop.hpp"

namespace mitralsph {

namespace {

// W and F of the pairs [b, e) from their cached r_ij: a flat loop that the compiler vectorises
// (a sqrt and a division per pair; nested inside the loop over i it stays scalar), built for
// the widest vector unit the processor has, with the same bits (core/pair_loop.hpp).
template <class K>
MITRALSPH_PAIR_LOOP void pairValuesOf(const K& kernel, const NeighborList& nl, std::size_t b,
                                      std::size_t e, Real* W, Real* F) {
  const Real* d = nl.rij.empty() ? nullptr : nl.rij[0].data();  // x, y per pair, interleaved
#pragma omp simd
  for (std::size_t k = b; k < e; ++k) {
    const Real dx = d[2 * k], dy = d[2 * k + 1];
    kernel.pairValues(std::sqrt(dx * dx + dy * dy), W[k], F[k]);
  }
}

template <class K>
void build(const std::vector<Vec2>& x, Index n_query, Index n_points, const K& kernel,
           CellList& cells, NeighborList& out) {
  const Real support = kernel.support();
  const Real s2 = support * support;
  cells.build(x, n_points, support, 2);
  out.offset.assign(n_query + 1, 0);
  // One scan of the cells around each query: each thread keeps the j it found for its own
  // contiguous range of queries (kept between steps, so no allocation once warm), the
  // offsets follow from the counts, and each thread then writes its slice of the pair arrays.
  // (The scan is most of the build: ~57 candidates in 3x3 cells for ~20 neighbours at h = 1.3 dx;
  // scanning twice, once to count and once to fill, cost 38% of a WCSPH step.)
  const bool parallel = n_query > kParallelThreshold;
  const int threads = parallel ? omp_get_max_threads() : 1;
  if (static_cast<int>(out.found.size()) < threads) out.found.resize(threads);
#pragma omp parallel num_threads(threads) if (parallel)
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
    const Index a = static_cast<Index>(static_cast<long long>(n_query) * t / nt);
    const Index b = static_cast<Index>(static_cast<long long>(n_query) * (t + 1) / nt);
    // Each candidate is written and the count advanced by the test's outcome, without a
    // branch: about half the candidates of a row are within the support, at random, and the
    // branch's mispredictions were a third of the scan's time.
    std::vector<Index>& found = out.found[t];
    std::size_t used = 0;
    for (Index i = a; i < b; ++i) {
      const Real xi = x[i].x(), yi = x[i].y();
      const std::size_t before = used;
      cells.forEachRowNear(x[i], [&](const Index* idx, Index count) {
        if (found.size() < used + count) found.resize(used + count);  // grows geometrically
        Index* dst = found.data() + used;
        std::size_t hits = 0;
        for (Index k = 0; k < count; ++k) {
          const Index j = idx[k];
          const Real dx = xi - x[j].x(), dy = yi - x[j].y();
          dst[hits] = j;
          hits += static_cast<std::size_t>((dx * dx + dy * dy < s2) & (j != i));
        }
        used += hits;
      });
      out.offset[i + 1] = static_cast<Index>(used - before);
    }
#pragma omp barrier
#pragma omp single
    {
      for (Index i = 0; i < n_query; ++i) out.offset[i + 1] += out.offset[i];
      const std::size_t np = out.offset[n_query];
      growTo(out.j, np);
      growTo(out.rij, np);
      growTo(out.W, np);
      growTo(out.F, np);
    }  // implicit barrier: every thread sees the offsets and the sized arrays
    Index k = out.offset[a];
    std::size_t q = 0;
    for (Index i = a; i < b; ++i) {
      const Vec2 xi = x[i];
      for (const Index end = out.offset[i + 1]; k < end; ++k, ++q) {
        const Index j = found[q];
        out.j[k] = j;
        out.rij[k] = xi - x[j];
      }
    }
    pairValuesOf(kernel, out, out.offset[a], out.offset[b], out.W.data(), out.F.data());
  }
}

template <class K>
void refresh(const std::vector<Vec2>& x, Index n_query, const K& kernel, NeighborList& nl) {
  const bool parallel = n_query > kParallelThreshold;
#pragma omp parallel if (parallel)
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
    const Index a = static_cast<Index>(static_cast<long long>(n_query) * t / nt);
    const Index b = static_cast<Index>(static_cast<long long>(n_query) * (t + 1) / nt);
    for (Index i = a; i < b; ++i) {
      const Vec2 xi = x[i];
      for (Index k = nl.offset[i]; k < nl.offset[i + 1]; ++k) nl.rij[k] = xi - x[nl.j[k]];
    }
    pairValuesOf(kernel, nl, nl.offset[a], nl.offset[b], nl.W.data(), nl.F.data());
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
