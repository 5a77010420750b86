// The multigrid V-cycle on its own, on the 5-point Laplacian with Dirichlet boundaries, where
// a sound hierarchy converges at a rate per cycle well below 1 that grows only slowly with the
// grid (smoothed aggregation's V-cycle: about 0.4-0.5 here): as a stationary iteration
// x += V(b - A x) the residual must fall by a steady factor, with a hierarchy of several
// levels and a modest operator complexity. (Its use, BiCGSTAB iterations that stay flat on
// the pressure equation, is tested in test_pressure_solver.cpp.)
#include <gtest/gtest.h>
#include <omp.h>

#include <cstdio>
#include <vector>

#include "mitralsph/linalg/amg_preconditioner.hpp"

namespace mitralsph {
namespace {

using Matrix = AmgPreconditioner::Matrix;

Matrix laplacian5(int m) {
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) {
      const int r = i * m + j;
      t.emplace_back(r, r, 4);
      if (i > 0) t.emplace_back(r, r - m, -1);
      if (i < m - 1) t.emplace_back(r, r + m, -1);
      if (j > 0) t.emplace_back(r, r - 1, -1);
      if (j < m - 1) t.emplace_back(r, r + 1, -1);
    }
  Matrix A(m * m, m * m);
  A.setFromTriplets(t.begin(), t.end());
  A.makeCompressed();
  return A;
}

// Residual reduction per cycle over cycles 6-12 (past the first cycles' transient).
double cycleRate(const Matrix& A, AmgPreconditioner& amg) {
  const AmgPreconditioner::MatrixView view(A.rows(), A.cols(), A.nonZeros(), A.outerIndexPtr(),
                                           A.innerIndexPtr(), A.valuePtr());
  amg.build(view);
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(A.rows());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(A.rows());
  double r6 = 0, r12 = 0;
  for (int k = 0; k <= 12; ++k) {
    const Eigen::VectorXd r = b - A * x;
    if (k == 6) r6 = r.norm();
    if (k == 12) r12 = r.norm();
    x += amg.solve(r);
  }
  return std::pow(r12 / r6, 1.0 / 6);
}

TEST(AmgPreconditioner, VCycleConvergesAtABoundedRate) {
  for (int m : {64, 256}) {
    AmgPreconditioner amg;
    const double rate = cycleRate(laplacian5(m), amg);
    std::printf(
        "5-point Laplacian %d^2: %d levels, operator complexity %.2f, residual factor "
        "per V-cycle %.3f\n",
        m, amg.levels(), amg.operatorComplexity(), rate);
    EXPECT_GE(amg.levels(), m == 64 ? 2 : 3);
    EXPECT_LT(amg.operatorComplexity(), 2.0);
    EXPECT_LT(rate, 0.6);
  }
}

TEST(AmgPreconditioner, RebuildingForANewMatrixReusesItsStorage) {
  // The pressure solver rebuilds the hierarchy every step; a second build for a different
  // matrix (another size) must give that matrix's hierarchy, not remnants of the first.
  AmgPreconditioner amg;
  const double big = cycleRate(laplacian5(128), amg);
  const double small = cycleRate(laplacian5(40), amg);
  AmgPreconditioner fresh;
  const double small_fresh = cycleRate(laplacian5(40), fresh);
  std::printf("rate 128^2 %.3f, 40^2 after it %.3f, 40^2 fresh %.3f\n", big, small, small_fresh);
  EXPECT_NEAR(small, small_fresh, 1e-12);
  EXPECT_EQ(amg.levels(), fresh.levels());
}

TEST(AmgPreconditioner, HybridSmootherOnTwoThreadsKeepsTheRate) {
  // Above 2048 rows the cycle runs on the threads it is given, Gauss-Seidel within each
  // thread's block of rows and Jacobi across blocks: the rate may lose a little at the block
  // boundaries, not more, and the cycle stays one fixed operator (the same answer twice).
  const Matrix A = laplacian5(256);
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  AmgPreconditioner one;
  const double rate1 = cycleRate(A, one);
  omp_set_num_threads(2);
  AmgPreconditioner two;
  const double rate2 = cycleRate(A, two);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(A.rows(), -1, 1);
  const Eigen::VectorXd first = two.solve(b);
  const Eigen::VectorXd second = two.solve(b);
  omp_set_num_threads(saved);
  std::printf("256^2: residual factor per V-cycle, 1 thread %.4f, 2 threads %.4f\n", rate1,
              rate2);
  EXPECT_LT(rate2, 0.6);
  EXPECT_LT(rate2, rate1 + 0.05);
  EXPECT_EQ((first - second).norm(), 0);
}

}  // namespace
}  // namespace mitralsph
