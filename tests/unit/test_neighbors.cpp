// Cell-list neighbour search against brute force on random points, and the cell ordering.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "mitralsph/kernels/kernel.hpp"
#include "mitralsph/neighbors/cell_list.hpp"
#include "mitralsph/neighbors/neighbor_list.hpp"

namespace mitralsph {
namespace {

// Random points in [0, 3e-3] x [0, 2e-3] with a few exact duplicates (r = 0 pairs) and points
// on the box's edges, where cell indices are clamped.
std::vector<Vec2> randomPoints(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<Real> ux(0, 3e-3), uy(0, 2e-3);
  std::vector<Vec2> x;
  for (int i = 0; i < n; ++i) x.emplace_back(ux(rng), uy(rng));
  x[10] = x[11];
  if (n > 1900) x[1200] = x[1900];  // (found by AddressSanitizer: n = 500 wrote past the end)
  x[20] = Vec2(0, 0);
  x[21] = Vec2(3e-3, 2e-3);
  x[22] = Vec2(3e-3, 0.5e-3);
  return x;
}

struct Pair {
  Index j;
  Vec2 rij;
  Real r;
};

// Every j != i in [0, n_points) with |x_i - x_j| < support, by checking all pairs.
std::vector<std::vector<Pair>> bruteForce(const std::vector<Vec2>& x, Index n_query, Index n_points,
                                          Real support) {
  std::vector<std::vector<Pair>> out(n_query);
  for (Index i = 0; i < n_query; ++i)
    for (Index j = 0; j < n_points; ++j) {
      if (j == i) continue;
      const Vec2 d = x[i] - x[j];
      if (d.squaredNorm() < support * support) out[i].push_back({j, d, d.norm()});
    }
  return out;
}

class NeighborSearch : public ::testing::TestWithParam<Method::Kernel> {};

TEST_P(NeighborSearch, MatchesBruteForce) {
  const int n_points = 2000;
  const Index n_query = 1500;  // the first 1500 ask; all 2000 can be found
  const std::vector<Vec2> x = randomPoints(n_points, 12345);
  const Real h = 1e-4;
  const AnyKernel kernel = makeKernel(GetParam(), h);
  const Real support = 2 * h;

  CellList cells;
  NeighborList nl;
  buildNeighborList(x, n_query, n_points, kernel, cells, nl);
  const auto ref = bruteForce(x, n_query, n_points, support);

  ASSERT_EQ(nl.offset.size(), static_cast<std::size_t>(n_query + 1));
#if defined(__x86_64__)
  std::printf("pair values on this processor: %s\n", __builtin_cpu_supports("avx512f") ? "AVX-512"
                                                     : __builtin_cpu_supports("avx2")  ? "AVX2"
                                                                                       : "SSE2");
#endif
  std::size_t ref_pairs = 0;
  for (const auto& r : ref) ref_pairs += r.size();
  std::printf("%zu pairs for %d query points (%.1f per point)\n", ref_pairs, n_query,
              static_cast<double>(ref_pairs) / n_query);
  ASSERT_EQ(nl.pairs(), ref_pairs);
  ASSERT_GT(ref_pairs, 10u * n_query);  // the test sees real neighbourhoods
  std::visit(
      [&](const auto& k) {
        for (Index i = 0; i < n_query; ++i) {
          std::set<Index> got, want;
          for (const Pair& p : ref[i]) want.insert(p.j);
          for (Index q = nl.begin(i); q < nl.end(i); ++q) {
            const Index j = nl.j[q];
            EXPECT_TRUE(got.insert(j).second) << "duplicate neighbour " << j << " of " << i;
            const Vec2 d = x[i] - x[j];
            EXPECT_EQ(nl.rij[q], d) << i << "-" << j;
            // The list caches the branch-free pairValues form of W (the same polynomial
            // regrouped: rounding apart, KernelTest.PairValuesAreWAndDWdrOverR).
            EXPECT_NEAR(nl.W[q], k.W(d.norm()), 1e-14 * k.W(0)) << i << "-" << j;
            // The list's pair loop may run a build for a wider vector unit: every build
            // gives the scalar expression's bits.
            Real Ws, Fs;
            k.pairValues(std::sqrt(d.x() * d.x() + d.y() * d.y()), Ws, Fs);
            EXPECT_EQ(nl.W[q], Ws) << i << "-" << j;
            EXPECT_EQ(nl.F[q], Fs) << i << "-" << j;
            if (d.norm() > 0)
              EXPECT_NEAR(nl.F[q], k.dWdr(d.norm()) / d.norm(), 1e-12 * std::abs(nl.F[q]))
                  << i << "-" << j;
            else
              EXPECT_EQ(nl.F[q], 0) << "coincident pair " << i << "-" << j;
          }
          ASSERT_EQ(got, want) << "neighbours of particle " << i;
        }
      },
      kernel);
  // The duplicate pair is listed with r = 0.
  bool found = false;
  for (Index q = nl.begin(10); q < nl.end(10); ++q)
    found |= nl.j[q] == 11 && nl.rij[q].squaredNorm() == 0;
  EXPECT_TRUE(found);
}

INSTANTIATE_TEST_SUITE_P(Kernels, NeighborSearch,
                         ::testing::Values(Method::Kernel::cubic_spline,
                                           Method::Kernel::wendland_c2));

TEST(NeighborSearch, IsDeterministicAndReusesTheCellList) {
  const std::vector<Vec2> x = randomPoints(2000, 7);
  const AnyKernel kernel = CubicSpline(1e-4);
  CellList cells;
  NeighborList a, b;
  buildNeighborList(x, 2000, 2000, kernel, cells, a);
  // A second, different build through the same CellList, then the first again.
  NeighborList other;
  buildNeighborList(randomPoints(500, 8), 500, 500, kernel, cells, other);
  buildNeighborList(x, 2000, 2000, kernel, cells, b);
  EXPECT_EQ(a.offset, b.offset);
  EXPECT_EQ(a.j, b.j);
  EXPECT_EQ(a.rij, b.rij);
}

// Above kParallelThreshold the cell list's counting sort and the list's scan run on the
// threads: one and two threads give the list of brute force, in the same order, to the bit.
TEST(NeighborSearch, OneAndTwoThreadsGiveTheSameList) {
  const int n = 6000;
  const std::vector<Vec2> x = randomPoints(n, 31);
  const AnyKernel kernel = CubicSpline(5e-5);
  const int saved = omp_get_max_threads();
  NeighborList one, two;
  CellList cells;
  omp_set_num_threads(1);
  buildNeighborList(x, n, n, kernel, cells, one);
  omp_set_num_threads(2);
  buildNeighborList(x, n, n, kernel, cells, two);
  omp_set_num_threads(saved);
  const auto ref = bruteForce(x, n, n, 1e-4);
  std::size_t ref_pairs = 0;
  for (Index i = 0; i < n; ++i) {
    ref_pairs += ref[i].size();
    std::set<Index> want, got;
    for (const Pair& p : ref[i]) want.insert(p.j);
    for (Index q = two.begin(i); q < two.end(i); ++q) got.insert(two.j[q]);
    ASSERT_EQ(got, want) << "neighbours of " << i;
  }
  std::printf("%zu pairs for %d points on two threads\n", ref_pairs, n);
  ASSERT_GT(ref_pairs, 10u * n);
  EXPECT_EQ(one.offset, two.offset);
  EXPECT_EQ(one.j, two.j);
  EXPECT_EQ(one.rij, two.rij);
  EXPECT_EQ(one.W, two.W);
  EXPECT_EQ(one.F, two.F);
}

TEST(NeighborSearch, IsolatedAndSinglePoints) {
  const AnyKernel kernel = CubicSpline(1e-4);
  CellList cells;
  NeighborList nl;
  std::vector<Vec2> x = {Vec2(0, 0)};
  buildNeighborList(x, 1, 1, kernel, cells, nl);
  EXPECT_EQ(nl.pairs(), 0u);
  // Two points just inside and just outside the support 2h.
  x = {Vec2(0, 0), Vec2(2e-4 * (1 - 1e-9), 0), Vec2(0, 2e-4 * (1 + 1e-9))};
  buildNeighborList(x, 3, 3, kernel, cells, nl);
  EXPECT_EQ(nl.end(0) - nl.begin(0), 1);
  EXPECT_EQ(nl.j[nl.begin(0)], 1);
  EXPECT_EQ(nl.end(2) - nl.begin(2), 0);
}

TEST(CellOrder, IsAStablePermutationByCell) {
  const std::vector<Vec2> x = randomPoints(2000, 99);
  const Real cell = 2e-4;
  const Index n = 1800;  // only the first n are ordered
  const std::vector<Index> order = cellOrder(x, n, cell);
  ASSERT_EQ(order.size(), static_cast<std::size_t>(n));
  std::vector<Index> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (Index i = 0; i < n; ++i) ASSERT_EQ(sorted[i], i) << "not a permutation of [0, n)";

  CellList cl;
  cl.build(x, n, cell);
  for (Index k = 1; k < n; ++k) {
    const int c0 = cl.cellOf(x[order[k - 1]]), c1 = cl.cellOf(x[order[k]]);
    ASSERT_LE(c0, c1) << "cells out of order at " << k;
    if (c0 == c1) ASSERT_LT(order[k - 1], order[k]) << "unstable within a cell at " << k;
  }
}

}  // namespace
}  // namespace mitralsph
