#include "mitralsph/linalg/amg_preconditioner.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "mitralsph/core/types.hpp"

namespace mitralsph {

namespace {

using CsrRef = AmgPreconditioner::CsrRef;
using Csr = AmgPreconditioner::Csr;

double scaleOf(const double* s, int i) {
  return s ? s[i] : 1.0;
}

void diagonal(const CsrRef& A, const double* s, std::vector<double>& d) {
  d.assign(A.rows, 0);
  for (int i = 0; i < A.rows; ++i)
    for (int q = A.outer[i]; q < A.outer[i + 1]; ++q)
      if (A.inner[q] == i) d[i] += scaleOf(s, i) * A.value[q];
}

// A sparse accumulator: a dense array over the columns and the list of columns touched.
struct Accumulator {
  std::vector<double>& acc;
  std::vector<char>& flag;
  std::vector<int>& touched;
  void add(int c, double v) {
    if (!flag[c]) flag[c] = 1, touched.push_back(c);
    acc[c] += v;
  }
  // Appends the touched entries to C's current row and clears them. Entries that cancel to
  // zero stay: (A P_tent)(i, agg[i]) is A's row sum, zero inside the fluid, and P's diagonal
  // one is added to it. Columns stay in the order they were met: nothing here needs them
  // sorted.
  void emit(Csr& C) {
    for (int c : touched) {
      C.inner.push_back(c), C.value.push_back(acc[c]);
      acc[c] = 0, flag[c] = 0;
    }
    touched.clear();
  }
};

void transpose(const CsrRef& P, Csr& R) {
  R.rows = P.cols, R.cols = P.rows;
  R.outer.assign(P.cols + 1, 0);
  for (int q = 0; q < P.nonzeros(); ++q) ++R.outer[P.inner[q] + 1];
  for (int c = 0; c < P.cols; ++c) R.outer[c + 1] += R.outer[c];
  R.inner.resize(P.nonzeros()), R.value.resize(P.nonzeros());
  // Each row of R filled from its start, counting back up: R.outer ends shifted by a row.
  for (int i = 0; i < P.rows; ++i)
    for (int q = P.outer[i]; q < P.outer[i + 1]; ++q) {
      const int p = R.outer[P.inner[q]]++;
      R.inner[p] = i;
      R.value[p] = P.value[q];
    }
  for (int c = P.cols; c > 0; --c) R.outer[c] = R.outer[c - 1];
  R.outer[0] = 0;
}

// Aggregates of the strong graph (Vanek et al. 1996, Sec. 3); -1 for rows with no strong
// neighbour (Dirichlet rows): they have no coarse representative, the smoother solves them.
// Strength is tested where it is needed rather than stored (it would be a tenth of the
// hierarchy's memory).
int aggregate(const CsrRef& A, const double* s, const std::vector<double>& d,
              std::vector<double>& root_d, std::vector<int>& first, std::vector<int>& agg) {
  const int n = A.rows;
  root_d.resize(n);
  for (int i = 0; i < n; ++i) root_d[i] = std::sqrt(std::abs(d[i]));
  // Calls f(j) for each strong neighbour j of i; stops early where f returns false.
  const auto forStrong = [&](int i, auto&& f) {
    const double bound = AmgPreconditioner::kStrength * root_d[i] / std::abs(scaleOf(s, i));
    for (int q = A.outer[i]; q < A.outer[i + 1]; ++q) {
      const int j = A.inner[q];
      if (j != i && std::abs(A.value[q]) >= bound * root_d[j] && !f(j)) return;
    }
  };
  agg.assign(n, -1);
  int na = 0;
  // 1. Roots whose whole strong neighbourhood is free take it as their aggregate.
  for (int i = 0; i < n; ++i) {
    if (agg[i] >= 0) continue;
    bool free = true, any = false;
    forStrong(i, [&](int j) { return any = true, free = agg[j] < 0; });
    if (!free || !any) continue;
    agg[i] = na;
    forStrong(i, [&](int j) { return agg[j] = na, true; });
    ++na;
  }
  // 2. The rest join a neighbouring aggregate of pass 1 ...
  first = agg;
  for (int i = 0; i < n; ++i)
    if (agg[i] < 0) forStrong(i, [&](int j) { return first[j] < 0 || (agg[i] = first[j], false); });
  // 3. ... or, with none, form one with their still free strong neighbours.
  for (int i = 0; i < n; ++i) {
    if (agg[i] >= 0) continue;
    bool any = false;
    forStrong(i, [&](int j) {
      if (agg[j] < 0) agg[j] = na, any = true;
      return true;
    });
    if (any) agg[i] = na++;
  }
  return na;
}

}  // namespace

std::size_t AmgPreconditioner::Csr::bytes() const {
  return outer.capacity() * sizeof(int) + inner.capacity() * sizeof(int) +
         value.capacity() * sizeof(double);
}

void AmgPreconditioner::build(const MatrixView& A) {
  const int n = static_cast<int>(A.rows());
  // Rows scaled to a unit diagonal (see the header).
  CsrRef fine{n, n, A.outerIndexPtr(), A.innerIndexPtr(), A.valuePtr()};
  diagonal(fine, nullptr, row_scale_);
  for (double& s : row_scale_) s = s != 0 ? 1 / s : 1;
  used_ = 0;
  fine_nonzeros_ = fine.nonzeros();
  all_nonzeros_ = 0;
  // References into levels_ stay valid while it holds at most 32 levels (a coarsening
  // ratio of 2 takes 2^32 unknowns to get there).
  if (levels_.capacity() < 32) levels_.reserve(32);
  CsrRef Ak = fine;
  const double* scale = row_scale_.data();
  for (;;) {
    if (levels_.size() <= used_) levels_.emplace_back();
    Level& L = levels_[used_];
    L.A = Ak;
    L.row_scale = scale;
    diagonal(Ak, scale, L.diag);
    L.b.resize(Ak.rows), L.x.resize(Ak.rows), L.x_old.resize(Ak.rows);
    all_nonzeros_ += Ak.nonzeros();
    if (Ak.rows <= kCoarsest) break;
    const int na = aggregate(Ak, scale, L.diag, root_diag_, first_, agg_);
    if (na == 0 || na > 0.8 * Ak.rows) break;  // no coarsening left: solved densely here
    // P = (I - omega D^-1 A^) P_tent, P_tent(i, agg[i]) = 1; omega from Gershgorin's bound.
    double rho = 0;
    for (int i = 0; i < Ak.rows; ++i) {
      double sum = 0;
      for (int q = Ak.outer[i]; q < Ak.outer[i + 1]; ++q) sum += std::abs(Ak.value[q]);
      rho = std::max(rho, scaleOf(scale, i) * sum / std::abs(L.diag[i]));
    }
    const double omega = 4.0 / (3.0 * rho);
    // (A^ P_tent)(i, a) is row i of A^ summed over the columns in aggregate a.
    Accumulator fine_acc{acc_, flag_, touched_}, coarse_acc{acc_c_, flag_c_, touched_c_};
    acc_.assign(Ak.rows, 0), flag_.assign(Ak.rows, 0);
    acc_c_.assign(na, 0), flag_c_.assign(na, 0);
    Csr& P = L.P;
    P.rows = Ak.rows, P.cols = na;
    P.outer.assign(Ak.rows + 1, 0);
    P.inner.clear(), P.value.clear();
    for (int i = 0; i < Ak.rows; ++i) {
      if (agg_[i] >= 0) coarse_acc.add(agg_[i], 1);
      const double f = -omega * scaleOf(scale, i) / L.diag[i];
      for (int q = Ak.outer[i]; q < Ak.outer[i + 1]; ++q)
        if (agg_[Ak.inner[q]] >= 0) coarse_acc.add(agg_[Ak.inner[q]], f * Ak.value[q]);
      coarse_acc.emit(P);
      P.outer[i + 1] = static_cast<int>(P.inner.size());
    }
    // A_c = P^T A^ P, the Galerkin operator of the next level (unscaled from here on), a
    // row at a time: row a of P^T A^ (over the fine columns), then times P.
    transpose(P.ref(), R_);
    if (levels_.size() <= used_ + 1) levels_.emplace_back();
    Csr& Ac = levels_[used_ + 1].storage;
    Ac.rows = Ac.cols = na;
    Ac.outer.assign(na + 1, 0);
    Ac.inner.clear(), Ac.value.clear();
    for (int a = 0; a < na; ++a) {
      for (int t = R_.outer[a]; t < R_.outer[a + 1]; ++t) {
        const int i = R_.inner[t];
        const double r = R_.value[t] * scaleOf(scale, i);
        for (int q = Ak.outer[i]; q < Ak.outer[i + 1]; ++q)
          fine_acc.add(Ak.inner[q], r * Ak.value[q]);
      }
      for (int j : touched_) {
        const double w = acc_[j];
        for (int q = P.outer[j]; q < P.outer[j + 1]; ++q)
          coarse_acc.add(P.inner[q], w * P.value[q]);
        acc_[j] = 0, flag_[j] = 0;
      }
      touched_.clear();
      coarse_acc.emit(Ac);
      Ac.outer[a + 1] = static_cast<int>(Ac.inner.size());
    }
    Ak = Ac.ref();
    scale = nullptr;
    ++used_;
  }
  // The build's scratch is given back: between builds (every step with open boundaries,
  // every 20th in a periodic box) it would be a quarter of the hierarchy's memory, and
  // allocating it again costs under 2% of a build.
  R_ = Csr{};
  for (auto* v : {&root_diag_, &acc_, &acc_c_}) std::vector<double>().swap(*v);
  for (auto* v : {&agg_, &first_, &touched_, &touched_c_}) std::vector<int>().swap(*v);
  for (auto* v : {&flag_, &flag_c_}) std::vector<char>().swap(*v);
  // The last level is solved directly.
  const Level& C = levels_[used_];
  coarse_matrix_.setZero(C.A.rows, C.A.rows);
  for (int i = 0; i < C.A.rows; ++i)
    for (int q = C.A.outer[i]; q < C.A.outer[i + 1]; ++q)
      coarse_matrix_(i, C.A.inner[q]) += scaleOf(C.row_scale, i) * C.A.value[q];
  coarse_.compute(coarse_matrix_);
}

void AmgPreconditioner::updateFine(const MatrixView& A) {
  if (levels_.empty() || A.rows() != levels_[0].A.rows) {
    build(A);  // no hierarchy to keep (or it does not fit)
    return;
  }
  Level& F = levels_[0];
  if (used_ == 0) {
    // A small system is one dense LU (of the matrix it was built for, with that matrix's
    // row scaling): an exact inverse of a nearby matrix, kept until the iterations double.
    // Refactorising it every step made the 260-unknown channel four times slower.
    F.A = CsrRef{static_cast<int>(A.rows()), static_cast<int>(A.cols()), A.outerIndexPtr(),
                 A.innerIndexPtr(), A.valuePtr()};
    return;
  }
  F.A = CsrRef{static_cast<int>(A.rows()), static_cast<int>(A.cols()), A.outerIndexPtr(),
               A.innerIndexPtr(), A.valuePtr()};
  diagonal(F.A, nullptr, row_scale_);
  for (double& s : row_scale_) s = s != 0 ? 1 / s : 1;
  F.row_scale = row_scale_.data();
  diagonal(F.A, F.row_scale, F.diag);
  all_nonzeros_ += F.A.nonzeros() - fine_nonzeros_;
  fine_nonzeros_ = F.A.nonzeros();
}

namespace {

// Rows [lo, hi) of thread t of nt (contiguous blocks).
struct Block {
  int lo, hi;
  Block(int rows, int t, int nt)
      : lo(static_cast<int>(static_cast<long long>(rows) * t / nt)),
        hi(static_cast<int>(static_cast<long long>(rows) * (t + 1) / nt)) {}
};

// One Gauss-Seidel sweep over the block's rows on the scaled operator,
// x_i += (b_i - (A^ x)_i) / a^_ii, forward or backward. Across blocks it is Jacobi: a column
// of another block reads `x_old`, the iterate before the sweep ("hybrid" Gauss-Seidel, as
// hypre's default smoother), so that threads never read what another one writes. One block
// (one thread) is plain Gauss-Seidel, as before.
template <bool kForward>
void sweep(const CsrRef& A, const double* s, const double* diag, const double* b, double* x,
           const double* x_old, Block blk, bool single) {
  const auto row = [&](int i) {
    double r = 0;
    if (single) {
      for (int q = A.outer[i]; q < A.outer[i + 1]; ++q) r += A.value[q] * x[A.inner[q]];
    } else {
      for (int q = A.outer[i]; q < A.outer[i + 1]; ++q) {
        const int c = A.inner[q];
        r += A.value[q] * (c >= blk.lo && c < blk.hi ? x[c] : x_old[c]);
      }
    }
    x[i] += (b[i] - scaleOf(s, i) * r) / diag[i];
  };
  if (kForward)
    for (int i = blk.lo; i < blk.hi; ++i) row(i);
  else
    for (int i = blk.hi - 1; i >= blk.lo; --i) row(i);
}

}  // namespace

// V-cycle on level l for its b, into its x. Levels above kParallelThreshold rows run on the
// threads OpenMP is given: hybrid Gauss-Seidel (above), the restriction summed per thread and
// then added, the prolongation by rows. Deterministic for a given number of threads.
void AmgPreconditioner::cycle(std::size_t l) const {
  const Level& L = levels_[l];
  if (l == used_) {
    L.x = coarse_.solve(L.b);
    return;
  }
  const CsrRef& A = L.A;
  const double* s = L.row_scale;
  const Level& C = levels_[l + 1];
  const int threads = A.rows > kParallelThreshold ? omp_get_max_threads() : 1;
  if (static_cast<int>(part_.size()) < threads) part_.resize(threads);
  L.x.setZero();
  // The pre-smoother starts from x = 0 in every block (one thread never reads x_old).
  if (threads > 1) L.x_old.setZero(L.x.size());
#pragma omp parallel num_threads(threads) if (threads > 1)
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
    const Block blk(A.rows, t, nt);
    const bool single = nt == 1;
    sweep<true>(A, s, L.diag.data(), L.b.data(), L.x.data(), L.x_old.data(), blk, single);
#pragma omp barrier
    // Restrict the residual: b_c = R (b - A^ x), each thread's rows into its own sum.
    Eigen::VectorXd& bc = single ? C.b : part_[t];
    bc.setZero(C.b.size());
    for (int i = blk.lo; i < blk.hi; ++i) {
      double r = 0;
      for (int q = A.outer[i]; q < A.outer[i + 1]; ++q) r += A.value[q] * L.x[A.inner[q]];
      const double ri = L.b[i] - scaleOf(s, i) * r;
      for (int q = L.P.outer[i]; q < L.P.outer[i + 1]; ++q) bc[L.P.inner[q]] += L.P.value[q] * ri;
    }
    if (!single) {
#pragma omp barrier
      const Block cb(static_cast<int>(C.b.size()), t, nt);
      for (int i = cb.lo; i < cb.hi; ++i) {
        double sum = 0;
        for (int k = 0; k < nt; ++k) sum += part_[k][i];
        C.b[i] = sum;
      }
    }
  }
  cycle(l + 1);
#pragma omp parallel num_threads(threads) if (threads > 1)
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
    const Block blk(A.rows, t, nt);
    for (int i = blk.lo; i < blk.hi; ++i) {  // x += P x_c
      for (int q = L.P.outer[i]; q < L.P.outer[i + 1]; ++q)
        L.x[i] += L.P.value[q] * C.x[L.P.inner[q]];
      if (nt > 1) L.x_old[i] = L.x[i];
    }
#pragma omp barrier
    sweep<false>(A, s, L.diag.data(), L.b.data(), L.x.data(), L.x_old.data(), blk, nt == 1);
  }
}

const Eigen::VectorXd& AmgPreconditioner::solve(const Eigen::VectorXd& b) const {
  const Level& F = levels_[0];
  for (int i = 0; i < F.A.rows; ++i) F.b[i] = row_scale_[i] * b[i];
  cycle(0);
  return F.x;
}

double AmgPreconditioner::operatorComplexity() const {
  return fine_nonzeros_ > 0 ? all_nonzeros_ / fine_nonzeros_ : 0;
}

std::size_t AmgPreconditioner::memoryBytes() const {
  std::size_t bytes = 0;
  for (const Level& L : levels_)
    bytes += L.storage.bytes() + L.P.bytes() + L.diag.capacity() * sizeof(double) +
             static_cast<std::size_t>(L.b.size() + L.x.size() + L.x_old.size()) * sizeof(double);
  for (const Eigen::VectorXd& v : part_)
    bytes += static_cast<std::size_t>(v.size()) * sizeof(double);
  const auto ints = [](const std::vector<int>& v) { return v.capacity() * sizeof(int); };
  return bytes + R_.bytes() +
         (row_scale_.capacity() + root_diag_.capacity() + acc_.capacity() + acc_c_.capacity()) *
             sizeof(double) +
         ints(agg_) + ints(first_) + ints(touched_) + ints(touched_c_) + flag_.capacity() +
         flag_c_.capacity() + 2 * static_cast<std::size_t>(coarse_matrix_.size()) * sizeof(double);
}

}  // namespace mitralsph
