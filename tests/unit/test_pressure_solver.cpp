// The pressure Poisson equation (paper Eq. 22 with the Laplacian of Eq. 13) against
// manufactured solutions: the discrete Laplacian of a chosen P is computed here, independently
// of the solver, and handed to PressureSolver as the source; the solver must give P back.
// And the Eq. 13 Laplacian itself against the exact Laplacian of a quadratic.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <numbers>
#include <tuple>
#include <vector>

#include "mitralsph/kernels/kernel.hpp"
#include "mitralsph/linalg/pressure_solver.hpp"
#include "mitralsph/neighbors/neighbor_list.hpp"
#include "mitralsph/particles/particle_set.hpp"

namespace mitralsph {
namespace {

constexpr Real kRho0 = 1000;
constexpr Real kDt = 1e-4;

// An n x n square lattice of fluid particles, spacing dx, in [0, n dx]^2, mass rho0 dx^2.
struct Box {
  ParticleSet ps;
  Real dx = 0, h = 0, eta2 = 0;
  AnyKernel kernel = CubicSpline(1);
  int n = 0;
};

Box makeBox(int n, Real dx, Method::Kernel k) {
  Box b;
  b.n = n;
  b.dx = dx;
  b.h = kHOverDx * dx;
  b.eta2 = 0.01 * b.h * b.h;  // (0.1 h)^2, as the solver uses
  b.kernel = makeKernel(k, b.h);
  ParticleId id = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      b.ps.add(Kind::fluid, Vec2((i + 0.5) * dx, (j + 0.5) * dx), Vec2::Zero(), kRho0 * dx * dx,
               kRho0, id++);
  return b;
}

// Eq. 13 (Cummins & Rudman 1999), by brute force over all pairs:
// L_a = sum_b 8 m_b / (rho_a + rho_b)^2 (P_a - P_b) (r_ab . grad_a W_ab) / (r_ab^2 + eta^2),
// which approximates div(grad(P) / rho).
std::vector<Real> eq13Laplacian(const Box& b, const std::vector<Real>& P) {
  const ParticleSet& ps = b.ps;
  std::vector<Real> L(ps.n_real, 0);
  std::visit(
      [&](const auto& k) {
        for (Index a = 0; a < ps.n_real; ++a)
          for (Index c = 0; c < ps.n_real; ++c) {
            const Vec2 rab = ps.x[a] - ps.x[c];
            const Real r = rab.norm();
            if (c == a || r >= k.support()) continue;
            const Real rdotgrad = k.dWdr(r) * r;  // r_ab . grad W_ab = r dW/dr
            const Real rs = ps.rho[a] + ps.rho[c];
            L[a] += 8 * ps.m[c] / (rs * rs) * (P[a] - P[c]) * rdotgrad / (r * r + b.eta2);
          }
      },
      b.kernel);
  return L;
}

// The source that makes the solver's fluid row read sum_b k_ab (P_a - P_b) = -L_a:
// with rho = rho0 the row's right-hand side is dt Drho/(rho0 dt^2), so Drho = -rho0 dt L_a.
std::vector<Real> sourceFor(const std::vector<Real>& L) {
  std::vector<Real> drho(L.size());
  for (std::size_t a = 0; a < L.size(); ++a) drho[a] = -kRho0 * kDt * L[a];
  return drho;
}

PressureInput inputFor(const Box& b, const std::vector<Real>& drho,
                       const std::vector<Real>& dirichlet) {
  PressureInput in;
  in.rho0 = kRho0;
  in.dt = kDt;
  in.eta2 = b.eta2;
  in.relaxation = 1;
  in.drho = &drho;
  in.dirichlet = &dirichlet;
  return in;
}

// A smooth pressure field of amplitude ~100 Pa over the box.
Real manufactured(const Vec2& x, Real side) {
  const Real X = x.x() / side, Y = x.y() / side;
  return 100 * std::sin(std::numbers::pi * X) * std::cos(1.5 * std::numbers::pi * Y) + 40 * X * X -
         25 * X * Y + 10;
}

// Each test runs with both kernels and both preconditioners of the pressure solver.
class PressureManufactured
    : public ::testing::TestWithParam<std::tuple<Method::Kernel, PressureSolver::Preconditioner>> {
 protected:
  Method::Kernel kernel() const { return std::get<0>(GetParam()); }
  PressureSolver::Preconditioner preconditioner() const { return std::get<1>(GetParam()); }
};

TEST_P(PressureManufactured, RecoversPressureWithDirichletBand) {
  const int n = 32;
  Box b = makeBox(n, 1e-3, kernel());
  const Real side = n * b.dx;
  std::vector<Real> P(b.ps.n_real);
  for (Index a = 0; a < b.ps.n_real; ++a) P[a] = manufactured(b.ps.x[a], side);
  const std::vector<Real> drho = sourceFor(eq13Laplacian(b, P));

  // Dirichlet on the outer three rows and columns (the kernel's reach), free inside.
  std::vector<Real> dirichlet(b.ps.n_real, std::numeric_limits<Real>::quiet_NaN());
  int fixed = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      if (std::min({i, j, n - 1 - i, n - 1 - j}) < 3) dirichlet[j * n + i] = P[j * n + i], ++fixed;

  CellList cells;
  NeighborList nl;
  buildNeighborList(b.ps.x, b.ps.n_real, b.ps.size(), b.kernel, cells, nl);
  PressureSolver solver;
  solver.setPreconditioner(preconditioner());
  const PressureStats st = solver.solve(b.ps, nl, inputFor(b, drho, dirichlet), false);

  Real err = 0, pmax = 0;
  for (Index a = 0; a < b.ps.n_real; ++a) {
    err = std::max(err, std::abs(b.ps.p[a] - P[a]));
    pmax = std::max(pmax, std::abs(P[a]));
  }
  std::printf(
      "%d unknowns (%d Dirichlet), %d BiCGSTAB iterations, residual %.2e: max |P - P_exact| = "
      "%.3e Pa (%.2e of max |P|)\n",
      static_cast<int>(st.unknowns), fixed, st.iterations, st.error, err, err / pmax);
  EXPECT_TRUE(st.converged);
  EXPECT_GT(st.iterations, 0);
  EXPECT_LE(st.error, 1e-8);
  EXPECT_EQ(st.unknowns, n * n);
  EXPECT_LT(err, 1e-6 * pmax);
}

TEST_P(PressureManufactured, RecoversPressureUpToItsMeanWithoutDirichletRows) {
  // A closed box with no fixed pressure: the system is singular (constants), the solver pins
  // one particle and shifts to zero mean, so it must return P - mean(P).
  const int n = 24;
  Box b = makeBox(n, 1e-3, kernel());
  const Real side = n * b.dx;
  std::vector<Real> P(b.ps.n_real);
  Real mean = 0;
  for (Index a = 0; a < b.ps.n_real; ++a) mean += P[a] = manufactured(b.ps.x[a], side);
  mean /= b.ps.n_real;
  const std::vector<Real> drho = sourceFor(eq13Laplacian(b, P));
  const std::vector<Real> dirichlet(b.ps.n_real, std::numeric_limits<Real>::quiet_NaN());

  CellList cells;
  NeighborList nl;
  buildNeighborList(b.ps.x, b.ps.n_real, b.ps.size(), b.kernel, cells, nl);
  PressureSolver solver;
  solver.setPreconditioner(preconditioner());
  const PressureStats st = solver.solve(b.ps, nl, inputFor(b, drho, dirichlet), false);

  Real err = 0, pmax = 0, got_mean = 0;
  for (Index a = 0; a < b.ps.n_real; ++a) {
    err = std::max(err, std::abs(b.ps.p[a] - (P[a] - mean)));
    pmax = std::max(pmax, std::abs(P[a] - mean));
    got_mean += b.ps.p[a];
  }
  got_mean /= b.ps.n_real;
  std::printf("pinned: %d iterations, max |P - (P_exact - mean)| = %.3e Pa (%.2e), mean %.1e\n",
              st.iterations, err, err / pmax, got_mean);
  EXPECT_TRUE(st.converged);
  EXPECT_LT(err, 1e-5 * pmax);
  EXPECT_NEAR(got_mean, 0, 1e-9 * pmax);
}

TEST_P(PressureManufactured, WarmStartAndReusedFactorisationGiveTheSameAnswer) {
  // Solve twice on the same layout with a different source: the second solve reuses the
  // incomplete LU and starts from the first answer; it must still be exact.
  const int n = 24;
  Box b = makeBox(n, 1e-3, kernel());
  const Real side = n * b.dx;
  CellList cells;
  NeighborList nl;
  buildNeighborList(b.ps.x, b.ps.n_real, b.ps.size(), b.kernel, cells, nl);
  PressureSolver solver;
  solver.setPreconditioner(preconditioner());
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<Real> P(b.ps.n_real);
    for (Index a = 0; a < b.ps.n_real; ++a)
      P[a] = (pass + 1) * manufactured(b.ps.x[a], side) + pass * 30 * b.ps.x[a].y() / side;
    const std::vector<Real> drho = sourceFor(eq13Laplacian(b, P));
    std::vector<Real> dirichlet(b.ps.n_real, std::numeric_limits<Real>::quiet_NaN());
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        if (std::min({i, j, n - 1 - i, n - 1 - j}) < 3) dirichlet[j * n + i] = P[j * n + i];
    const PressureStats st = solver.solve(b.ps, nl, inputFor(b, drho, dirichlet), pass > 0);
    Real err = 0, pmax = 0;
    for (Index a = 0; a < b.ps.n_real; ++a) {
      err = std::max(err, std::abs(b.ps.p[a] - P[a]));
      pmax = std::max(pmax, std::abs(P[a]));
    }
    std::printf("pass %d: %d iterations, max error %.2e of max |P|\n", pass, st.iterations,
                err / pmax);
    EXPECT_TRUE(st.converged);
    EXPECT_LT(err, 1e-6 * pmax);
  }
}

// The density error's mean over the fluid (its bias) enters the source with the share
// PressureInput::bias_kept: 0 drops it (a fluid-only channel, whose volume its balanced open
// sides keep), a share s keeps s of it (with elastic bodies, where that is what holds the
// fluid's volume). Manufactured: the density errors (through density_offset, with rho = rho0
// so that the matrix is the test's) are g + delta with g = rho0 dt^2 L(P), so that a row reads
// L(P) exactly when delta = (1 - s) mean(g) / s; the solver must give P back, and for s = 0
// with any uniform delta.
TEST(PressureDensityBias, KeepsTheShareOfTheMeanItIsGiven) {
  const int n = 24;
  Box b = makeBox(n, 1e-3, Method::Kernel::cubic_spline);
  const Real side = n * b.dx;
  std::vector<Real> P(b.ps.n_real);
  for (Index a = 0; a < b.ps.n_real; ++a) P[a] = manufactured(b.ps.x[a], side);
  const std::vector<Real> L = eq13Laplacian(b, P);
  // The band of fixed pressure is an outlet's buffer, not fluid: the mean is the interior's
  // (over all rows a symmetric operator's L sums to zero).
  std::vector<Real> dirichlet(b.ps.n_real, std::numeric_limits<Real>::quiet_NaN());
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      if (std::min({i, j, n - 1 - i, n - 1 - j}) < 3) {
        dirichlet[j * n + i] = P[j * n + i];
        b.ps.kind[j * n + i] = Kind::outlet_buffer;
      }
  std::vector<Real> g(L.size());
  Real g_mean = 0;
  int interior = 0;
  for (std::size_t a = 0; a < L.size(); ++a) {
    g[a] = kRho0 * kDt * kDt * L[a];
    if (b.ps.kind[a] == Kind::fluid) g_mean += g[a], ++interior;
  }
  g_mean /= interior;
  std::printf("mean density error the manufactured P needs: %.3e kg/m^3\n", g_mean);
  Real g_max = 0;
  for (Real v : g) g_max = std::max(g_max, std::abs(v));
  ASSERT_GT(std::abs(g_mean), 1e-2 * g_max) << "the test needs a source with a mean";
  const std::vector<Real> drho(b.ps.n_real, 0);
  CellList cells;
  NeighborList nl;
  buildNeighborList(b.ps.x, b.ps.n_real, b.ps.size(), b.kernel, cells, nl);
  PressureSolver solver;
  Real pmax = 0;
  for (Real v : P) pmax = std::max(pmax, std::abs(v));
  const auto solve = [&](Real share, Real delta) {
    std::vector<Real> offset(g);
    for (Real& o : offset) o += delta;
    PressureInput in = inputFor(b, drho, dirichlet);
    in.bias_kept = share;
    in.density_offset = &offset;
    EXPECT_TRUE(solver.solve(b.ps, nl, in, false).converged);
    return std::vector<Real>(b.ps.p.begin(), b.ps.p.begin() + b.ps.n_real);
  };
  const auto maxDiff = [](const std::vector<Real>& x, const std::vector<Real>& y) {
    Real d = 0;
    for (std::size_t a = 0; a < x.size(); ++a) d = std::max(d, std::abs(x[a] - y[a]));
    return d;
  };
  for (const Real share : {1.0, 0.25, 0.05}) {
    const Real delta = (1 - share) * g_mean / share;
    const Real err = maxDiff(solve(share, delta), P);
    std::printf(
        "bias kept %.2f (uniform error %+.3e kg/m^3): max |P - P_exact| = %.2e of max |P|\n", share,
        delta, err / pmax);
    EXPECT_LT(err, 1e-6 * pmax) << "share " << share;
  }
  // Dropped: a 1% density error everywhere changes nothing (kept whole it would be corrected).
  const Real dropped = maxDiff(solve(0, 0.01 * kRho0), solve(0, 0));
  const Real kept = maxDiff(solve(1, 0.01 * kRho0), solve(1, 0));
  std::printf("a uniform 1%% density error moves P by %.2e Pa dropped, %.2e Pa kept whole\n",
              dropped, kept);
  EXPECT_LT(dropped, 1e-6 * pmax);
  EXPECT_GT(kept, pmax);
}

INSTANTIATE_TEST_SUITE_P(
    KernelsAndPreconditioners, PressureManufactured,
    ::testing::Combine(::testing::Values(Method::Kernel::cubic_spline, Method::Kernel::wendland_c2),
                       ::testing::Values(PressureSolver::Preconditioner::multigrid,
                                         PressureSolver::Preconditioner::ilu)));

TEST(PressureMultigrid, IterationsStayNearlyFlatAsTheLatticeGrows) {
  // The reason for the multigrid: on the same problem at 4 and 16 times the unknowns its
  // BiCGSTAB iterations may grow by a few, where the incomplete LU's roughly double with each
  // quadrupling (printed beside them). Source: a smooth field; Dirichlet band P = 0.
  int mg_first = 0, mg_last = 0;
  for (int n : {24, 48, 96}) {
    Box b = makeBox(n, 1e-3, Method::Kernel::cubic_spline);
    const Real side = n * b.dx;
    std::vector<Real> L(b.ps.n_real);
    for (Index a = 0; a < b.ps.n_real; ++a) L[a] = manufactured(b.ps.x[a], side) / (side * side);
    const std::vector<Real> drho = sourceFor(L);
    std::vector<Real> dirichlet(b.ps.n_real, std::numeric_limits<Real>::quiet_NaN());
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        if (std::min({i, j, n - 1 - i, n - 1 - j}) < 3) dirichlet[j * n + i] = 0;
    CellList cells;
    NeighborList nl;
    buildNeighborList(b.ps.x, b.ps.n_real, b.ps.size(), b.kernel, cells, nl);
    int its[2] = {0, 0};
    for (auto pre :
         {PressureSolver::Preconditioner::multigrid, PressureSolver::Preconditioner::ilu}) {
      PressureSolver solver;
      solver.setPreconditioner(pre);
      std::fill(b.ps.p.begin(), b.ps.p.end(), 0);
      const PressureStats st = solver.solve(b.ps, nl, inputFor(b, drho, dirichlet), false);
      ASSERT_TRUE(st.converged);
      its[pre == PressureSolver::Preconditioner::ilu] = st.iterations;
    }
    std::printf("%d unknowns: multigrid %d iterations, incomplete LU %d\n", n * n, its[0], its[1]);
    if (n == 24) mg_first = its[0];
    mg_last = its[0];
  }
  EXPECT_LE(mg_last, mg_first + 4);
}

TEST(PressureLaplacian, Eq13OfQuadraticIsExactLaplacian) {
  // P = x^2 + y^2: div(grad(P) / rho) = 4 / rho0. On interior particles (full support) the
  // discrete operator's error is the kernel's lattice quadrature error plus the eta^2 term.
  // Bounds: cubic spline 1%, Wendland C2 5% (its second moment on a lattice at h = 1.3 dx is
  // 3.7% low).
  for (const auto& [kernel, name, tol] :
       {std::tuple{Method::Kernel::cubic_spline, "cubic_spline", 0.01},
        std::tuple{Method::Kernel::wendland_c2, "wendland_c2", 0.05}}) {
    const int n = 16;
    Box b = makeBox(n, 1e-3, kernel);
    std::vector<Real> P(b.ps.n_real);
    for (Index a = 0; a < b.ps.n_real; ++a) P[a] = b.ps.x[a].squaredNorm();
    const std::vector<Real> L = eq13Laplacian(b, P);
    const Real exact = 4 / kRho0;
    Real worst = 0;
    int interior = 0;
    for (int j = 3; j < n - 3; ++j)
      for (int i = 3; i < n - 3; ++i) {
        worst = std::max(worst, std::abs(L[j * n + i] - exact) / exact);
        ++interior;
      }
    std::printf(
        "[%s] Eq. 13 Laplacian of x^2 + y^2 on %d interior particles: max relative "
        "error %.3e (tolerance %.0e)\n",
        name, interior, worst, tol);
    EXPECT_LT(worst, tol) << name;

    // The same operator as the solver assembles it: its fluid rows applied to P give -L.
    CellList cells;
    NeighborList nl;
    buildNeighborList(b.ps.x, b.ps.n_real, b.ps.size(), b.kernel, cells, nl);
    const std::vector<Real> drho = sourceFor(L);
    std::vector<Real> dirichlet(b.ps.n_real, std::numeric_limits<Real>::quiet_NaN());
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        if (std::min({i, j, n - 1 - i, n - 1 - j}) < 3) dirichlet[j * n + i] = P[j * n + i];
    PressureSolver solver;
    const PressureStats st = solver.solve(b.ps, nl, inputFor(b, drho, dirichlet), false);
    Real err = 0;
    for (Index a = 0; a < b.ps.n_real; ++a) err = std::max(err, std::abs(b.ps.p[a] - P[a]));
    EXPECT_TRUE(st.converged) << name;
    EXPECT_LT(err, 1e-6 * 2 * std::pow(n * b.dx, 2)) << name;
  }
}

}  // namespace
}  // namespace mitralsph
