// The stress update of the elastic solid (paper Eqs. 5-7), independent of SPH
// (validation.md, "Jaumann objectivity").
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "mitralsph/materials/elastic_solid.hpp"

namespace mitralsph {
namespace {

constexpr Real kG = 7.156e5;

// Principal values of the in-plane block, larger first.
std::pair<Real, Real> principal(const Stress4& S) {
  const Real c = 0.5 * (S.xx + S.yy), r = std::hypot(0.5 * (S.xx - S.yy), S.xy);
  return {c + r, c - r};
}

Mat2 rigidRotation(Real Omega) {  // u = Omega e_z x x: du/dy = -Omega, dv/dx = Omega
  return (Mat2() << 0, -Omega, Omega, 0).finished();
}

// A pre-stressed patch in rigid rotation: no deformation, so S only turns with the body.
TEST(ElasticSolid, RigidRotationKeepsPrincipalStressesOverAFullTurn) {
  const Stress4 S0{3e4, 1e4, -1e4, -2e4};  // trace zero
  const auto [s1, s2] = principal(S0);
  const Real Omega = 2 * std::numbers::pi;  // one turn per second
  for (int steps : {16, 100, 1000}) {
    const Real dt = 1.0 / steps;
    Stress4 S = S0;
    for (int k = 0; k < steps; ++k) S = updateStress(S, rigidRotation(Omega), kG, dt);
    const auto [p1, p2] = principal(S);
    EXPECT_NEAR(p1, s1, 1e-9 * std::abs(s1)) << steps << " steps";
    EXPECT_NEAR(p2, s2, 1e-9 * std::abs(s1)) << steps << " steps";
    EXPECT_NEAR(S.norm(), S0.norm(), 1e-9 * S0.norm()) << steps << " steps";
    EXPECT_DOUBLE_EQ(S.zz, S0.zz);
    EXPECT_NEAR(S.trace(), 0, 1e-9 * S0.norm());
  }
}

// The stress turns with the body, the right way: S(t) = R(t) S0 R(t)^T. A wrong sign of the
// spin term turns it backwards, which |S| alone would not show (solver-notes, Jaumann pitfalls).
TEST(ElasticSolid, RigidRotationTurnsTheStressWithTheBody) {
  const Stress4 S0{3e4, 0, -1e4, -2e4};
  const Real Omega = 2 * std::numbers::pi, t = 0.125;  // a quarter of a half turn: 45 degrees
  const int steps = 2000;
  Stress4 S = S0;
  for (int k = 0; k < steps; ++k) S = updateStress(S, rigidRotation(Omega), kG, t / steps);
  const Real a = Omega * t;
  Mat2 R;
  R << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  const Mat2 expect = R * S0.inPlane() * R.transpose();
  EXPECT_NEAR(S.xx, expect(0, 0), 1e-6 * S0.norm());
  EXPECT_NEAR(S.xy, expect(0, 1), 1e-6 * S0.norm());
  EXPECT_NEAR(S.yy, expect(1, 1), 1e-6 * S0.norm());
  EXPECT_GT(S.xy, 1e4);  // +45 degrees turns tension along x into positive shear

  // The rate form agrees: dS/dt = w S - S w at t = 0.
  const Stress4 r = jaumannRate(S0, rigidRotation(Omega), kG);
  EXPECT_NEAR(r.xy, Omega * (S0.xx - S0.yy), 1e-9 * Omega * S0.norm());
  EXPECT_NEAR(r.xx, 0, 1e-9);
  EXPECT_NEAR(r.zz, 0, 1e-9);
}

// Pure shear (no spin): dS_xy/dt = 2G eps_dot_xy, the normal components stay zero.
TEST(ElasticSolid, PureShearGivesTwoGTimesTheStrainRate) {
  const Real eps_dot = 3.0;  // 1/s
  const Mat2 L = (Mat2() << 0, eps_dot, eps_dot, 0).finished();
  const Real dt = 1e-6;
  Stress4 S;
  for (int k = 0; k < 100; ++k) S = updateStress(S, L, kG, dt);
  EXPECT_NEAR(S.xy, 2 * kG * eps_dot * 100 * dt, 1e-12 * kG);
  EXPECT_DOUBLE_EQ(S.xx, 0);
  EXPECT_DOUBLE_EQ(S.yy, 0);
  EXPECT_DOUBLE_EQ(S.zz, 0);
  const Stress4 r = jaumannRate(Stress4{}, L, kG);
  EXPECT_DOUBLE_EQ(r.xy, 2 * kG * eps_dot);
}

// Plane strain: stretching along x (eps_dot_zz = 0) gives S_zz = -2G eps_dot/3 and keeps
// S_xx + S_yy + S_zz = 0; dropping S_zz would break the trace rule.
TEST(ElasticSolid, PlaneStrainEvolvesSzzAndKeepsTheTraceZero) {
  const Real a = 2.0;
  const Mat2 L = (Mat2() << a, 0.3, -0.1, 0).finished();  // stretch plus some shear and spin
  Stress4 S{1e3, -2e3, 4e3, -5e3};
  const Stress4 r = jaumannRate(Stress4{}, (Mat2() << a, 0, 0, 0).finished(), kG);
  EXPECT_DOUBLE_EQ(r.xx, 4 * kG * a / 3);
  EXPECT_DOUBLE_EQ(r.yy, -2 * kG * a / 3);
  EXPECT_DOUBLE_EQ(r.zz, -2 * kG * a / 3);
  for (int k = 0; k < 1000; ++k) S = updateStress(S, L, kG, 1e-5);
  EXPECT_NEAR(S.trace(), 0, 1e-9 * S.norm());
  EXPECT_LT(S.zz, -5e3);
}

TEST(ElasticSolid, ModuliFromShearModulusAndPoissonRatio) {
  // Gray et al. 2001 plate: E = 2e6, nu = 0.3975 -> K = E / (3 (1 - 2 nu)), c0 = 57.03 m/s.
  Material m;
  m.density = 1000;
  m.poisson_ratio = 0.3975;
  m.shear_modulus = 2e6 / (2 * (1 + m.poisson_ratio));
  const ElasticModuli e = elasticModuli(m);
  EXPECT_NEAR(e.K, 2e6 / (3 * (1 - 2 * 0.3975)), 1e-6);
  EXPECT_NEAR(std::sqrt(e.K / e.rho0), 57.03, 0.01);
  EXPECT_NEAR(solidPressure(e, 1010), 0.01 * e.K, 1e-6);
  m.poisson_ratio = 0.5;
  EXPECT_TRUE(std::isinf(elasticModuli(m).K));
}

}  // namespace
}  // namespace mitralsph
