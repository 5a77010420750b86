#include "mitralsph/linalg/pressure_solver.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <algorithm>
#include <cmath>
#include <limits>

#include "mitralsph/boundaries/leaflet_guard.hpp"
#include "mitralsph/core/grow.hpp"
#include "mitralsph/operators/fluid_operators.hpp"
#include "mitralsph/operators/pair_weights.hpp"

namespace mitralsph {

PressureSolver::PressureSolver() = default;

void PressureSolver::assemble(const ParticleSet& ps, const NeighborList& nl,
                              const PressureInput& in) {
  const Index n = ps.n_real;
  // Each row has at most one entry per neighbour plus its diagonal.
  outer_.assign(n + 1, 0);
  for (Index i = 0; i < n; ++i) outer_[i + 1] = outer_[i] + (nl.end(i) - nl.begin(i)) + 1;
  growTo(inner_, outer_[n]);
  growTo(values_, outer_[n]);
  b_.resize(n);
  std::vector<int> row_len(n);

  // Pin the lowest-id fluid particle when nothing else fixes the pressure level.
  bool has_dirichlet = false;
  Index pin = -1;
  for (Index i = 0; i < n; ++i) {
    if (!std::isnan((*in.dirichlet)[i])) has_dirichlet = true;
    if (ps.kind[i] == Kind::fluid && (pin < 0 || ps.id[i] < ps.id[pin])) pin = i;
  }
  pinned_ = !has_dirichlet && pin >= 0;
  const Real inv_dt2 = 1 / (in.rho0 * in.dt * in.dt);
  // The density error's mean over the fluid is left out of the source: particle disorder
  // biases the summation density slightly low everywhere, and correcting that bias every step
  // squeezes the whole column against a rigid inlet, which then rings (the channel's
  // mid-section velocity swung by 5-10% around the inflow). The fluid's volume is set by the
  // particles the boundaries let in and out; the projection keeps only the local errors. Where
  // nothing balances what the boundaries let in and out, the scheme keeps a share of the mean
  // (PressureInput::bias_kept, IsphScheme::pressureInput says when).
  // The density error of particle i: its reference (rest density plus the discretisation's
  // error at t = 0, PressureInput::density_offset) less its summation density.
  const auto error = [&](Index i, Real rest) {
    return rest + (in.density_offset ? (*in.density_offset)[i] : 0) - ps.rho[i];
  };
  double bias = 0;
  long n_fluid = 0;
  for (Index i = 0; i < n; ++i)
    if (ps.kind[i] == Kind::fluid) bias += error(i, in.rho0), ++n_fluid;
  bias = n_fluid > 0 ? (1 - in.bias_kept) * bias / n_fluid : 0;

#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
  for (Index i = 0; i < n; ++i) {
    int* col = &inner_[outer_[i]];
    double* val = &values_[outer_[i]];
    int len = 1;
    col[0] = i;
    val[0] = 0;
    double rhs = 0;
    const Real fixed = (*in.dirichlet)[i];
    if (pinned_ && i == pin) {
      // The pinned row's own equation is dropped; its source still counts for consistency.
      val[0] = 1;
      rhs = 0;
      pin_source_ = -(in.relaxation * (error(i, in.rho0) - bias) - in.dt * (*in.drho)[i]) * inv_dt2;
    } else if (!std::isnan(fixed)) {
      val[0] = 1;
      rhs = fixed;
    } else if (isContinuum(ps.kind[i]) && !(in.clamped && (*in.clamped)[i])) {
      // fluid, and the unclamped solid of elastic bodies
      for (Index k = nl.begin(i); k < nl.end(i); ++k) {
        if (in.shield && in.shield->isAcross(k)) continue;
        const Index j = nl.j[k];
        const Real r2 = nl.rij[k].squaredNorm();
        const double kij =
            -2 * secondDerivativeWeight(ps.m[j], ps.rho[i], ps.rho[j], nl.F[k], r2, in.eta2);
        val[0] += kij;
        col[len] = ps.owner[j];
        val[len++] = -kij;
      }
      // (rho0 - rho*) / (rho0 dt^2) with rho* = rho + dt Drho*/Dt (Eq. 19), the density
      // error's share weighted by the relaxation (1: the paper's density-invariant source).
      if (ps.kind[i] == Kind::fluid || !in.rest_density) {
        rhs = -(in.relaxation * (error(i, in.rho0) - bias) - in.dt * (*in.drho)[i]) * inv_dt2;
      } else {  // an elastic particle: its own rest density (and offset), no bias
        const Real r0 = (*in.rest_density)[i];
        rhs = -(in.relaxation * error(i, r0) - in.dt * (*in.drho)[i]) / (r0 * in.dt * in.dt);
      }
    } else {
      // Extrapolation row (walls, inlet buffer, and a body's clamped particles: they never
      // move, so no pressure gradient can correct their velocity; they are wall).
      const Vec2 ga = in.g - (*in.accel)[i];
      for (Index k = nl.begin(i); k < nl.end(i); ++k) {
        const Index j = nl.j[k];
        if (!(isFluidPhase(ps.kind[j]) || ps.kind[j] == Kind::elastic) || ps.owner[j] == i)
          continue;
        if (in.clamped && (*in.clamped)[ps.owner[j]]) continue;               // wall-like itself
        if (in.side && j < n && (*in.side)[i] * (*in.side)[j] < 0) continue;  // across a body
        // Weighted by mass relative to the wall particle's (the fluid's): 1 on the fluid's
        // lattice, so the average stays a volume average where an elastic body's finer
        // lattice (or a cut-cell fluid particle) is among the neighbours.
        const Real w = nl.W[k] * (ps.m[j] / ps.m[i]);
        val[0] += w;
        col[len] = ps.owner[j];
        val[len++] = -w;
        rhs += ps.rho[j] * ga.dot(nl.rij[k]) * w;
      }
      if (len == 1) val[0] = 1, rhs = 0;  // no fluid in reach: pressure unused
    }
    // Merge duplicate columns (a neighbour and its image, or an image of i itself).
    thread_local std::vector<std::pair<int, double>> e;  // per-thread scratch, no allocation
    e.resize(len);
    for (int q = 0; q < len; ++q) e[q] = {col[q], val[q]};
    std::sort(e.begin() + 1, e.end());
    int w = 1;
    for (int q = 1; q < len; ++q) {
      if (e[q].first == i) {
        e[0].second += e[q].second;
      } else if (w > 1 && e[w - 1].first == e[q].first) {
        e[w - 1].second += e[q].second;
      } else {
        e[w++] = e[q];
      }
    }
    std::sort(e.begin(), e.begin() + w);
    for (int q = 0; q < w; ++q) col[q] = e[q].first, val[q] = e[q].second;
    row_len[i] = w;
    b_[i] = rhs;
  }
  // A pinned system is singular (pure Neumann); its source must sum to zero over the fluid
  // or the imbalance lands as a point source on the pinned particle.
  // (For a symmetric operator the consistent source sums to zero over all fluid rows, the
  // pinned one's included; the mean is then zero and nothing changes.)
  // (remove_source_mean: the scheme asks for it where the fluid has open sides and no elastic
  // bodies; isph_scheme.cpp says why not with them.) With an
  // outlet (a Dirichlet row) the system is regular and a source with a non-zero mean
  // over the fluid is solvable: its response is a parabolic pressure and a uniform divergence
  // that drains through the outlet. The fluid is incompressible and the open sides' flow rates
  // sum to zero (prepareOpenBoundaries; with elastic bodies only up to the solid's small change
  // of area, which the outlet takes up), so such a mean is discretisation error, and it is
  // removed as the density error's mean is. On the paper's channel without the leaflet, this,
  // the wall-image continuity (computeDensityRate) and the outlet balance together took the
  // mid-channel flow-rate error from 2.2% to 0.7% of the peak inflow (issue 2).
  if (!pinned_ && in.remove_source_mean) {
    double mean = 0;
    long cnt = 0;
    for (Index i = 0; i < n; ++i)
      if (ps.kind[i] == Kind::fluid) mean += b_[i], ++cnt;
    if (cnt > 0) mean /= cnt;
    for (Index i = 0; i < n; ++i)
      if (ps.kind[i] == Kind::fluid) b_[i] -= mean;
  }
  if (pinned_) {
    double mean = pin_source_;
    long cnt = 1;
    for (Index i = 0; i < n; ++i)
      if (ps.kind[i] == Kind::fluid && i != pin) mean += b_[i], ++cnt;
    mean /= cnt;
    for (Index i = 0; i < n; ++i)
      if (ps.kind[i] == Kind::fluid && i != pin) b_[i] -= mean;
  }
  // Compact rows into CSR.
  int nnz = 0;
  for (Index i = 0; i < n; ++i) {
    const int start = outer_[i];
    for (int q = 0; q < row_len[i]; ++q) {
      inner_[nnz + q] = inner_[start + q];
      values_[nnz + q] = values_[start + q];
    }
    outer_[i] = nnz;
    nnz += row_len[i];
  }
  outer_[n] = nnz;
  n_ = n;
}

// A view of the assembled CSR arrays (no copy: BiCGSTAB binds it by reference and the ILU
// makes its own column-major copy only when it factorises).
Eigen::Map<const Eigen::SparseMatrix<double, Eigen::RowMajor>> PressureSolver::matrix() const {
  return {n_, n_, outer_[n_], outer_.data(), inner_.data(), values_.data()};
}

namespace {

// A preconditioner for Eigen's BiCGSTAB that applies one built elsewhere (an incomplete LU or
// a multigrid hierarchy), so that it can serve the matrices of several steps.
template <class P>
class Shared {
 public:
  Shared() = default;
  void use(const P* p) { p_ = p; }
  template <class M>
  Shared& analyzePattern(const M&) {
    return *this;
  }
  template <class M>
  Shared& factorize(const M&) {
    return *this;
  }
  template <class M>
  Shared& compute(const M&) {
    return *this;
  }
  template <class R>
  decltype(auto) solve(const R& b) const {
    return p_->solve(b);
  }
  Eigen::ComputationInfo info() const { return Eigen::Success; }

 private:
  const P* p_ = nullptr;
};

template <class P>
using Bicgstab = Eigen::BiCGSTAB<Eigen::SparseMatrix<double, Eigen::RowMajor>, Shared<P>>;

}  // namespace

PressureStats PressureSolver::solve(ParticleSet& ps, const NeighborList& nl,
                                    const PressureInput& in, bool same_layout) {
  assemble(ps, nl, in);
  const auto A = matrix();
  const Index n = ps.n_real;
  x_.resize(n);
  for (Index i = 0; i < n; ++i) x_[i] = ps.p[i];  // warm start
  Eigen::VectorXd xs;
  PressureStats st;
  const auto run = [&](auto& solver, auto* preconditioner) {
    solver.setTolerance(tolerance_);
    solver.setMaxIterations(max_iterations_);
    solver.preconditioner().use(preconditioner);
    solver.compute(A);
    xs = solver.solveWithGuess(b_, x_);
    st.iterations = static_cast<int>(solver.iterations());
    st.error = solver.error();
    st.converged = solver.info() == Eigen::Success && xs.allFinite();
  };
  // The preconditioner is rebuilt when the unknowns change (particles added, removed or
  // reordered) and otherwise reused from the last solve, the matrix changing little from step
  // to step (a stale one costs iterations, never accuracy), until its iterations double.
  // The incomplete LU's factorisation costs about two solves; the multigrid's hierarchy a
  // third of one, and reusing it keeps the finest level's matrix current (updateFine).
  const bool multigrid = preconditioner_ == Preconditioner::multigrid;
  const auto prepare = [&](bool rebuild) {
    if (multigrid) {
      rebuild ? amg_.build(A) : amg_.updateFine(A);
    } else if (rebuild) {
      ilu_.setDroptol(1e-4);
      ilu_.setFillfactor(4);
      ilu_.compute(A);
    }
    have_preconditioner_ = true;
  };
  const auto iterate = [&] {
    if (multigrid) {
      Bicgstab<AmgPreconditioner> solver;
      run(solver, &amg_);
    } else {
      Bicgstab<Eigen::IncompleteLUT<double>> solver;
      run(solver, &ilu_);
    }
  };
  const bool fresh = !have_preconditioner_ || !same_layout;
  prepare(fresh);
  iterate();
  bool rebuilt = fresh;
  if (!fresh && (!st.converged || st.iterations > 2 * std::max(fresh_iterations_, 5))) {
    prepare(true);
    iterate();
    rebuilt = true;
  }
  if (rebuilt) fresh_iterations_ = st.iterations;
  st.unknowns = n;
  st.nonzeros = A.nonZeros();
  if (!st.converged) return st;
  if (pinned_) {
    double mean = 0;
    long cnt = 0;
    for (Index i = 0; i < n; ++i)
      if (ps.kind[i] == Kind::fluid) mean += xs[i], ++cnt;
    if (cnt > 0) xs.array() -= mean / cnt;
  }
  for (Index i = 0; i < n; ++i) ps.p[i] = xs[i];
  ps.syncImages(ps.p);
  return st;
}

std::size_t PressureSolver::memoryBytes() const {
  return outer_.capacity() * sizeof(int) + inner_.capacity() * sizeof(int) +
         values_.capacity() * sizeof(double) + 3 * sizeof(double) * b_.size() +
         amg_.memoryBytes();  // (Eigen keeps the incomplete LU's factors private)
}

}  // namespace mitralsph
