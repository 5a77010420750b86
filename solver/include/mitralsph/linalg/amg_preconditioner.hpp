#pragma once
// Smoothed-aggregation algebraic multigrid (Vanek, Mandel & Brezina 1996) as a preconditioner
// for the pressure equation's Krylov solver: one V-cycle per application.
//
// The pressure matrix is an M-matrix with zero row sums away from Dirichlet rows (the
// Laplacian of Eq. 13 and the walls' extrapolation rows), so the constant vector is the near
// null space that the tentative prolongation interpolates exactly. With A's rows scaled to a
// unit diagonal, A^ = D^-1 A:
//   strength   j strong for i when |a^_ij| >= theta sqrt(|a^_ii a^_jj|) (theta on the finest);
//   aggregates greedy on the strong graph (roots with a free neighbourhood, then attach);
//   P          (I - omega A^) P_tent, omega = 4 / (3 rho(A^)), rho by Gershgorin;
//   coarse     A_c = P^T A^ P, down to kCoarsest unknowns, then a dense LU;
//   smoother   one forward Gauss-Seidel sweep before the coarse correction, one backward
//              after (symmetric, so the cycle is a fixed linear operator for BiCGSTAB);
//              with several threads, Gauss-Seidel within each thread's block of rows and
//              Jacobi across blocks (hybrid, as hypre's default), so the cycle runs on all.
// The scaling matters: a wall's extrapolation row is ~300 times a fluid row, and without it
// an aggregate holding both is the wall's equation alone (the cycle diverged on the paper's
// channel). Incomplete LU (the solver before this) needs iterations that grow with the
// particle count and a factorisation that costs twice a solve; the multigrid's stay nearly
// flat (README, "Speed and accuracy").
#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <vector>

namespace mitralsph {

class AmgPreconditioner {
 public:
  using Matrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;
  using MatrixView = Eigen::Map<const Matrix>;

  AmgPreconditioner() = default;

  // Builds the hierarchy for A, which must outlive the use of solve(): the finest level
  // works on A itself. The levels keep their storage from one build to the next; the
  // build's own scratch is given back at its end.
  void build(const MatrixView& A);

  // Keeps the coarse levels and puts A (same unknowns, new values or neighbours) on the
  // finest: its smoother and residual use A; the coarse correction is that of the matrix the
  // hierarchy was built for. Builds afresh where there is no hierarchy for A's size.
  void updateFine(const MatrixView& A);

  // One V-cycle for A x = b from x = 0. The result lives in the preconditioner until the
  // next call (no allocation per application; one solver uses it at a time).
  const Eigen::VectorXd& solve(const Eigen::VectorXd& b) const;

  int levels() const { return static_cast<int>(used_) + 1; }
  // Nonzeros of all levels over the finest's (the cycle's cost in fine-level mat-vecs).
  double operatorComplexity() const;
  std::size_t memoryBytes() const;

  // theta of the strength test on the scaled matrix: a Laplacian row of the pressure
  // equation spreads its diagonal over ~20 neighbours, so 0.08 keeps the nearest ring.
  static constexpr double kStrength = 0.08;
  static constexpr int kCoarsest = 300;  // unknowns solved directly

  // Compressed rows: a view (the finest level is the caller's matrix) and storage (the
  // coarser levels, kept between builds).
  struct CsrRef {
    int rows = 0, cols = 0;
    const int* outer = nullptr;
    const int* inner = nullptr;
    const double* value = nullptr;
    int nonzeros() const { return outer ? outer[rows] : 0; }
  };
  struct Csr {
    int rows = 0, cols = 0;
    std::vector<int> outer, inner;
    std::vector<double> value;
    CsrRef ref() const { return {rows, cols, outer.data(), inner.data(), value.data()}; }
    std::size_t bytes() const;
  };

 private:
  struct Level {
    Csr storage;  // the operator of this level (the finest: the caller's)
    CsrRef A;     // the operator, rows scaled by row_scale (finest) or not
    const double* row_scale = nullptr;
    std::vector<double> diag;       // of the scaled operator
    Csr P;                          // prolongation from the next level (P^T restricts)
    mutable Eigen::VectorXd b, x;   // the cycle's right-hand side and iterate on this level
    mutable Eigen::VectorXd x_old;  // the iterate before a sweep (read across thread blocks)
  };
  void cycle(std::size_t l) const;

  mutable std::vector<Eigen::VectorXd> part_;  // per thread: its rows' share of a restriction
  std::vector<Level> levels_;  // fine to coarse; `used_` smoothed levels, then the dense one
  std::size_t used_ = 0;
  std::vector<double> row_scale_;  // 1 / a_ii of the finest level
  // The build's scratch: P^T of one level, the aggregates, sparse accumulators over the
  // fine and the coarse columns.
  Csr R_;
  std::vector<double> root_diag_, acc_, acc_c_;
  std::vector<int> agg_, first_, touched_, touched_c_;
  std::vector<char> flag_, flag_c_;
  Eigen::MatrixXd coarse_matrix_;
  Eigen::PartialPivLU<Eigen::MatrixXd> coarse_;
  double fine_nonzeros_ = 0, all_nonzeros_ = 0;
};

}  // namespace mitralsph
