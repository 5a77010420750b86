// Smoothing kernels (paper Eq. 10 and Wendland C2) on the lattice the solver uses, h = 1.3 dx:
// discrete normalisation, zero gradient sum, gradient consistency (the first moment of grad W
// is the identity), dW/dr against a finite difference of W, and the compact support 2h.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "mitralsph/kernels/kernel.hpp"

namespace mitralsph {
namespace {

constexpr Real kDx = 1e-3;
constexpr Real kH = kHOverDx * kDx;

// Moments of a kernel over a full square lattice of spacing dx centred on particle i at the
// origin (a lattice point) or at an offset point `xi` (particle i off the lattice).
struct LatticeMoments {
  Real sum_W = 0;                 // sum_j W_ij V_j
  Vec2 sum_gradW = Vec2::Zero();  // sum_j grad_i W_ij V_j
  Eigen::Matrix2d first_moment;   // -sum_j (x_i - x_j) (x) grad_i W_ij V_j
  int neighbours = 0;
};

template <class K>
LatticeMoments latticeMoments(const K& k, Real dx, const Vec2& xi = Vec2::Zero()) {
  LatticeMoments m;
  m.first_moment.setZero();
  const Real V = dx * dx;
  const int n = static_cast<int>(std::ceil(k.support() / dx)) + 2;
  for (int a = -n; a <= n; ++a)
    for (int b = -n; b <= n; ++b) {
      const Vec2 xj(a * dx, b * dx);
      const Vec2 rij = xi - xj;
      const Real r = rij.norm();
      if (r >= k.support()) continue;
      ++m.neighbours;
      m.sum_W += k.W(r) * V;
      if (r == 0) continue;
      const Vec2 grad = k.dWdr(r) / r * rij;  // grad_i W_ij (Eq. 15)
      m.sum_gradW += grad * V;
      m.first_moment -= rij * grad.transpose() * V;
    }
  return m;
}

// Each kernel with the tolerances its lattice sums meet at h = 1.3 dx. The lattice is a
// quadrature of the kernel's exact integrals (1 and the identity); the quadrature error is
// the kernel's, so each gets its own bound, tight enough that a wrong constant (sigma, the
// factor in dWdr) fails by orders of magnitude.
struct Case {
  std::string name;
  AnyKernel kernel;
  Real sum_tol;     // |sum W V - 1|
  Real moment_tol;  // max |first moment - I|
};

class KernelTest : public ::testing::TestWithParam<Method::Kernel> {
 protected:
  Case kase() const {
    if (GetParam() == Method::Kernel::cubic_spline)
      return {"cubic_spline", makeKernel(GetParam(), kH), 1e-3, 0.02};
    return {"wendland_c2", makeKernel(GetParam(), kH), 0.015, 0.035};
  }
};

TEST_P(KernelTest, ContinuousIntegralIsOne) {
  // int W dA = int_0^2h W(r) 2 pi r dr, by the midpoint rule on 20000 intervals.
  const Case c = kase();
  std::visit(
      [&](const auto& k) {
        const int n = 20000;
        const Real dr = k.support() / n;
        Real s = 0;
        for (int i = 0; i < n; ++i) {
          const Real r = (i + 0.5) * dr;
          s += k.W(r) * 2 * std::numbers::pi * r * dr;
        }
        std::printf("[%s] integral of W over the plane = %.9f\n", c.name.c_str(), s);
        EXPECT_NEAR(s, 1.0, 1e-7);
      },
      c.kernel);
}

TEST_P(KernelTest, LatticeSumOfWIsOne) {
  const Case c = kase();
  std::visit(
      [&](const auto& k) {
        const LatticeMoments m = latticeMoments(k, kDx);
        std::printf("[%s] lattice sum W dx^2 = %.6f (error %.2e, tolerance %.1e), %d neighbours\n",
                    c.name.c_str(), m.sum_W, m.sum_W - 1, c.sum_tol, m.neighbours);
        EXPECT_NEAR(m.sum_W, 1.0, c.sum_tol);
        EXPECT_EQ(m.neighbours, 21);  // |r| < 2.6 dx on a square lattice, self included
      },
      c.kernel);
}

TEST_P(KernelTest, LatticeSumOfGradWIsZero) {
  const Case c = kase();
  std::visit(
      [&](const auto& k) {
        // Scale: one neighbour's |grad W| V at the spacing, so the bound is relative.
        const Real scale = std::abs(k.dWdr(kDx)) * kDx * kDx;
        const LatticeMoments m = latticeMoments(k, kDx);
        std::printf("[%s] |lattice sum grad W dx^2| = %.2e (relative to one pair %.2e)\n",
                    c.name.c_str(), m.sum_gradW.norm(), m.sum_gradW.norm() / scale);
        EXPECT_LT(m.sum_gradW.norm(), 1e-12 * scale);
      },
      c.kernel);
}

TEST_P(KernelTest, GradientConsistencyIsIdentity) {
  const Case c = kase();
  std::visit(
      [&](const auto& k) {
        // At a lattice point and at a point off the lattice (a disordered neighbourhood).
        for (const Vec2& xi : {Vec2(0, 0), Vec2(0.3 * kDx, 0.1 * kDx)}) {
          const LatticeMoments m = latticeMoments(k, kDx, xi);
          const Real err = (m.first_moment - Eigen::Matrix2d::Identity()).cwiseAbs().maxCoeff();
          std::printf(
              "[%s] x_i = (%.1f, %.1f) dx: -sum (x_i - x_j) (x) grad W V = [[%.5f %.5f] [%.5f "
              "%.5f]] (max error %.2e, tolerance %.1e)\n",
              c.name.c_str(), xi.x() / kDx, xi.y() / kDx, m.first_moment(0, 0),
              m.first_moment(0, 1), m.first_moment(1, 0), m.first_moment(1, 1), err, c.moment_tol);
          EXPECT_LT(err, c.moment_tol);
        }
      },
      c.kernel);
}

TEST_P(KernelTest, DerivativeMatchesFiniteDifference) {
  const Case c = kase();
  std::visit(
      [&](const auto& k) {
        Real scale = 0;
        for (int i = 1; i < 400; ++i)
          scale = std::max(scale, std::abs(k.dWdr(i * k.support() / 400)));
        const Real eps = 1e-6 * k.h();
        Real worst = 0;
        for (int i = 1; i < 400; ++i) {
          const Real r = i * k.support() / 400;
          const Real fd = (k.W(r + eps) - k.W(r - eps)) / (2 * eps);
          worst = std::max(worst, std::abs(fd - k.dWdr(r)) / scale);
          ASSERT_LE(k.dWdr(r), 0) << "W must decrease with r, r/h = " << r / k.h();
        }
        std::printf("[%s] max |dWdr - finite difference| / max |dWdr| = %.2e\n", c.name.c_str(),
                    worst);
        EXPECT_LT(worst, 1e-6);
        EXPECT_NEAR(k.dWdr(0), 0, 1e-12 * scale);  // smooth at the origin
      },
      c.kernel);
}

TEST_P(KernelTest, SupportIsTwoHAndWVanishesBeyond) {
  const Case c = kase();
  std::visit(
      [&](const auto& k) {
        EXPECT_DOUBLE_EQ(k.support(), 2 * kH);
        EXPECT_DOUBLE_EQ(k.h(), kH);
        const Real W0 = k.W(0);
        EXPECT_GT(W0, 0);
        // Positive just inside, zero on and beyond the edge, continuous at it.
        EXPECT_GT(k.W(k.support() * (1 - 1e-3)), 0);
        EXPECT_LT(k.W(k.support() * (1 - 1e-3)), 1e-6 * W0);
        for (Real f : {1.0, 1.0 + 1e-12, 1.01, 1.5, 3.0, 100.0}) {
          EXPECT_EQ(k.W(f * k.support()), 0) << "r = " << f << " * 2h";
          EXPECT_EQ(k.dWdr(f * k.support()), 0) << "r = " << f << " * 2h";
        }
      },
      c.kernel);
}

// pairValues (the branch-free W and F = (dW/dr) / r of the neighbour loops) is W and dWdr / r,
// on both pieces of the cubic spline, at their joint q = 1, at the origin and beyond 2h.
TEST_P(KernelTest, PairValuesAreWAndDWdrOverR) {
  const Case c = kase();
  std::visit(
      [&](const auto& k) {
        const Real W0 = k.W(0), F_scale = std::abs(k.dWdr(k.h())) / k.h();
        Real worst_W = 0, worst_F = 0;
        for (int i = 0; i <= 500; ++i) {
          const Real r = i * 1.25 * k.support() / 500;  // q = 0 ... 2.5, q = 1 at i = 200
          Real W = -1, F = -1;
          k.pairValues(r, W, F);
          const Real F_ref = r > 0 ? k.dWdr(r) / r : 0;
          worst_W = std::max(worst_W, std::abs(W - k.W(r)) / W0);
          if (r > 0) worst_F = std::max(worst_F, std::abs(F - F_ref) / F_scale);
          if (r == 0) EXPECT_EQ(F, 0) << "a coincident pair has no gradient";
          if (r >= k.support()) {
            EXPECT_EQ(W, 0) << "r/h = " << r / k.h();
            EXPECT_EQ(F, 0) << "r/h = " << r / k.h();
          }
        }
        std::printf("[%s] max |pairValues - (W, dWdr/r)|: W %.1e W(0), F %.1e |F(h)|\n",
                    c.name.c_str(), worst_W, worst_F);
        EXPECT_LT(worst_W, 1e-13);
        EXPECT_LT(worst_F, 1e-12);
      },
      c.kernel);
}

INSTANTIATE_TEST_SUITE_P(Kernels, KernelTest,
                         ::testing::Values(Method::Kernel::cubic_spline,
                                           Method::Kernel::wendland_c2),
                         [](const auto& info) {
                           return info.param == Method::Kernel::cubic_spline ? "CubicSpline"
                                                                             : "WendlandC2";
                         });

TEST(Kernel, MakeKernelPicksTheNamedKernel) {
  EXPECT_TRUE(std::holds_alternative<CubicSpline>(makeKernel(Method::Kernel::cubic_spline, kH)));
  EXPECT_TRUE(std::holds_alternative<WendlandC2>(makeKernel(Method::Kernel::wendland_c2, kH)));
  // Eq. 10's constant: W(0) = 10 / (7 pi h^2).
  EXPECT_NEAR(CubicSpline(kH).W(0), 10.0 / (7 * std::numbers::pi * kH * kH), 1e-9);
  EXPECT_NEAR(WendlandC2(kH).W(0), 7.0 / (4 * std::numbers::pi * kH * kH), 1e-9);
}

}  // namespace
}  // namespace mitralsph
