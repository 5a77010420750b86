// The thin body as a wall for the fluid pairs that reach through it (leaflet_guard.hpp): a
// vertical leaflet two particles thick between two fluid columns, thinner than the kernel's
// support, so fluid on one side has neighbours on the other.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "mitralsph/boundaries/leaflet_guard.hpp"
#include "mitralsph/kernels/kernel.hpp"
#include "mitralsph/neighbors/neighbor_list.hpp"
#include "mitralsph/operators/fluid_operators.hpp"
#include "mitralsph/operators/wcsph_operators.hpp"
#include "mitralsph/particles/particle_set.hpp"
#include "mitralsph/particles/solid_state.hpp"

namespace mitralsph {
namespace {

constexpr Real kDx = 1e-3;  // fluid spacing; the leaflet's is kDx / 4
constexpr Real kH = 1.3 * kDx;
constexpr Real kRho = 1000;

struct Scene {
  ParticleSet ps;
  SolidState solid;
  NeighborList nl;
  Index left = -1, right = -1;  // the fluid particles facing each other across the leaflet
};

// Leaflet along x = 0 from y = 0 to 10 dx (columns of 2 particles at x = -/+ dx/8), moving
// with velocity u_s; fluid columns at x = -/+ 0.75 dx, -/+ 1.75 dx, at rest.
Scene buildScene(const Vec2& u_s) {
  Scene s;
  ParticleId id = 0;
  const Real ds = kDx / 4;
  for (int k = 0; k < 40; ++k)
    for (Real x : {-ds / 2, ds / 2}) {
      const Index i =
          s.ps.add(Kind::elastic, Vec2(x, (k + 0.5) * ds), u_s, kRho * ds * ds, kRho, id++);
      s.ps.body[i] = 0;
    }
  for (int k = 0; k < 10; ++k)
    for (Real x : {-1.75 * kDx, -0.75 * kDx, 0.75 * kDx, 1.75 * kDx}) {
      const Index i = s.ps.add(Kind::fluid, Vec2(x, (k + 0.5) * kDx), Vec2::Zero(),
                               kRho * kDx * kDx, kRho, id++);
      if (k == 5 && x == -0.75 * kDx) s.left = i;
      if (k == 5 && x == 0.75 * kDx) s.right = i;
    }
  const Index n = s.ps.n_real;
  s.solid.S.assign(n, Stress4{});
  s.solid.x0.assign(s.ps.x.begin(), s.ps.x.begin() + n);
  s.solid.clamped.assign(n, 0);
  s.solid.v_end.assign(s.ps.v.begin(), s.ps.v.begin() + n);
  s.solid.column.assign(n, -1);
  for (Index i = 0; i < n; ++i)
    if (s.ps.kind[i] == Kind::elastic) s.solid.column[i] = static_cast<int>(s.ps.x[i].y() / ds);
  const AnyKernel kernel = CubicSpline(kH);
  CellList cells;
  buildNeighborList(s.ps.x, n, s.ps.size(), kernel, cells, s.nl);
  return s;
}

TEST(FluidShield, MarksExactlyThePairsThatReachThroughTheLeaflet) {
  Scene s = buildScene(Vec2::Zero());
  const auto surfaces = buildMidSurfaces(s.ps, s.solid);
  ASSERT_EQ(surfaces.size(), 1u);
  FluidShield shield;
  shieldAcrossSurfaces(s.ps, s.nl, surfaces, 2 * kH, shield);
  long across = 0, wrong = 0;
  for (Index i = 0; i < s.ps.n_real; ++i)
    for (Index k = s.nl.begin(i); k < s.nl.end(i); ++k) {
      const Index j = s.nl.j[k];
      // A fluid particle and a fluid or elastic one on the other side of the mid-surface.
      const bool with_fluid = s.ps.kind[i] == Kind::fluid || s.ps.kind[j] == Kind::fluid;
      const bool opposite = s.ps.x[i].x() * s.ps.x[j].x() < 0;
      // Pairs reaching around the tip (both above y = 10 dx) do not exist here: every fluid
      // particle projects onto the surface's interior or its ends at y = 0.125 / 9.875 dx.
      const bool inside = s.ps.x[i].y() > 0.2 * kDx && s.ps.x[i].y() < 9.8 * kDx &&
                          s.ps.x[j].y() > 0.2 * kDx && s.ps.x[j].y() < 9.8 * kDx;
      if (!inside) continue;
      if (shield.isAcross(k)) ++across;
      if (shield.isAcross(k) != (with_fluid && opposite)) ++wrong;
    }
  EXPECT_GT(across, 0);
  EXPECT_EQ(wrong, 0) << "pairs marked wrongly: a fluid pair or a fluid-solid pair across, or "
                         "a pair on one side, or a solid-solid pair";
  // The two particles facing each other 1.5 dx apart are a pair, marked both ways.
  bool found = false;
  for (Index k = s.nl.begin(s.left); k < s.nl.end(s.left); ++k)
    if (s.nl.j[k] == s.right) {
      found = true;
      EXPECT_TRUE(shield.isAcross(k));
    }
  EXPECT_TRUE(found);
}

TEST(FluidShield, TheFluidSeesTheBodyMovingThroughThePairsAcrossIt) {
  // The leaflet moves to +x into resting fluid: the fluid ahead (right) is compressed, the
  // fluid behind (left) expands. Without the shield the pair across carries no velocity
  // difference (both fluid particles at rest) and the continuity sees less of it.
  const Vec2 u_s(0.3, 0);
  Scene s = buildScene(u_s);
  const auto surfaces = buildMidSurfaces(s.ps, s.solid);
  FluidShield shield;
  shieldAcrossSurfaces(s.ps, s.nl, surfaces, 2 * kH, shield);
  setShieldVelocity(s.ps, s.solid, surfaces, s.ps.v, shield);
  EXPECT_NEAR(shield.v[s.right].x(), u_s.x(), 1e-12);
  EXPECT_NEAR(shield.v[s.left].y(), 0, 1e-12);
  std::vector<Real> plain, shielded;
  computeDensityRate(s.ps, s.nl, s.ps.v, plain);
  computeDensityRate(s.ps, s.nl, s.ps.v, shielded, &shield);
  std::printf("[shield] drho/dt ahead %.4g -> %.4g, behind %.4g -> %.4g kg/m^3/s\n", plain[s.right],
              shielded[s.right], plain[s.left], shielded[s.left]);
  EXPECT_GT(plain[s.right], 0);
  EXPECT_GT(shielded[s.right], 1.2 * plain[s.right]);
  EXPECT_LT(plain[s.left], 0);
  EXPECT_LT(shielded[s.left], 1.2 * plain[s.left]);
  // Pressure: a pair across takes i's own pressure, so a jump across the leaflet exerts no
  // force on the fluid beyond it (difference form).
  for (Index i = 0; i < s.ps.n_real; ++i) s.ps.p[i] = s.ps.x[i].x() < 0 ? 100.0 : 0.0;
  for (Index i = 0; i < s.ps.n_real; ++i)
    if (s.ps.kind[i] == Kind::elastic) s.ps.p[i] = s.ps.x[i].x() < 0 ? 100.0 : 0.0;
  std::vector<Vec2> a_plain, a_shielded;
  computePressureAcceleration(s.ps, s.nl, Method::PressureGradient::difference, a_plain);
  computePressureAcceleration(s.ps, s.nl, Method::PressureGradient::difference, a_shielded,
                              &shield);
  // Without the shield the right particle is pushed away by the pressure of the left fluid
  // and of the leaflet's left half through the leaflet; with it everything it sees is at its
  // own side's pressure, 0: no force.
  EXPECT_GT(a_plain[s.right].x(), 0);
  EXPECT_NEAR(a_shielded[s.right].x(), 0, 1e-12);
  EXPECT_NEAR(a_shielded[s.left].x(), 0, 1e-12);
}

TEST(FluidShield, APressureBumpBesideTheLeafletPushesItsNeighboursNotItself) {
  // The fluid beside the leaflet has a one-sided support (the pairs through the body are
  // shielded), so sum_b V_b grad W_ab != 0 there. With the particle's own pressure as the
  // difference form's reference, a bump of pressure at it would push it (towards its
  // neighbours: the mode that grew behind the leaflet at small steps); with the neighbours'
  // Shepard mean as the reference it pushes only the neighbours, away from it.
  Scene s = buildScene(Vec2::Zero());
  const auto surfaces = buildMidSurfaces(s.ps, s.solid);
  FluidShield shield;
  shieldAcrossSurfaces(s.ps, s.nl, surfaces, 2 * kH, shield);
  const Real bump = 1000;
  for (Index i = 0; i < s.ps.n_real; ++i) s.ps.p[i] = i == s.right ? bump : 0.0;
  std::vector<Vec2> a;
  computePressureAcceleration(s.ps, s.nl, Method::PressureGradient::difference, a, &shield);
  // What the particle's own pressure would have given it: P_a sum_b V_b grad W_ab / rho_a.
  Vec2 self = Vec2::Zero();
  Index beyond = -1;  // the fluid neighbour one column further from the leaflet, same row
  for (Index k = s.nl.begin(s.right); k < s.nl.end(s.right); ++k) {
    const Index j = s.nl.j[k];
    if (shield.isAcross(k)) continue;
    self += (bump * s.ps.m[j] / s.ps.rho[j] * s.nl.F[k] / s.ps.rho[s.right]) * s.nl.rij[k];
    if (s.ps.kind[j] == Kind::fluid && std::abs(s.ps.x[j].y() - s.ps.x[s.right].y()) < 1e-9)
      beyond = j;
  }
  ASSERT_GE(beyond, 0);
  std::printf(
      "[shield] pressure bump of %g Pa beside the leaflet: own-pressure reference "
      "%.4g m/s^2, Shepard-mean reference %.3g m/s^2 on it; its neighbour %.4g m/s^2\n",
      bump, self.norm(), a[s.right].norm(), a[beyond].x());
  EXPECT_GT(self.norm(), 10.0);  // one-sided: the own pressure's reference would push it
  EXPECT_LT(a[s.right].norm(), 1e-9 * self.norm());
  EXPECT_GT(a[beyond].x(), 0);  // pushed away from the bump
  // A uniform pressure still exerts no force on any continuum particle.
  for (Index i = 0; i < s.ps.n_real; ++i) s.ps.p[i] = 250;
  computePressureAcceleration(s.ps, s.nl, Method::PressureGradient::difference, a, &shield);
  Real largest = 0;
  for (Index i = 0; i < s.ps.n_real; ++i) largest = std::max(largest, a[i].norm());
  EXPECT_LT(largest, 1e-9);
}

TEST(FluidShield, WcsphForcesAcrossTheLeafletConserveMomentumWithTheBodysReaction) {
  // WCSPH's rates with the shield: a pressure jump across a moving leaflet (100 Pa left, 0
  // right, the solid at 50 Pa) and a viscous fluid. The pairs through the body push the fluid
  // from the body (pressure i's own, no slip on the body's velocity); computeShieldReaction
  // gives that force back to the body, so that all internal forces sum to zero.
  Scene s = buildScene(Vec2(0.3, 0.1));
  const auto surfaces = buildMidSurfaces(s.ps, s.solid);
  FluidShield shield;
  shieldAcrossSurfaces(s.ps, s.nl, surfaces, 2 * kH, shield);
  setShieldVelocity(s.ps, s.solid, surfaces, s.ps.v, shield);
  for (Index i = 0; i < s.ps.n_real; ++i)
    s.ps.p[i] = s.ps.kind[i] == Kind::elastic ? 50.0 : (s.ps.x[i].x() < 0 ? 100.0 : 0.0);
  WcsphParams wp;
  wp.rho0 = kRho;
  wp.c2 = 100;
  wp.mu = 1e-3;
  wp.eta2 = 0.01 * kH * kH;
  wp.da_min = 0.5 * kDx;
  std::vector<Real> inv_rho, drho;
  std::vector<Vec2> acc, reaction;
  computeInverseDensity(s.ps, inv_rho);
  computeWcsphRates(s.ps, s.nl, wp, inv_rho, acc, drho, &shield);
  computeShieldReaction(s.ps, s.nl, wp, s.solid, surfaces, shield, reaction);
  Vec2 without = Vec2::Zero(), with = Vec2::Zero(), on_body = Vec2::Zero();
  Real scale = 0;
  for (Index i = 0; i < s.ps.n_real; ++i) {
    const Vec2 f = s.ps.m[i] * acc[i];
    without += f;
    with += f + s.ps.m[i] * reaction[i];
    on_body += s.ps.m[i] * reaction[i];
    scale += f.norm();
  }
  std::printf(
      "[shield] net internal force: %.3g N/m without the reaction, %.3g with (sum of "
      "|forces| %.3g; reaction on the body %.3g, %.3g)\n",
      without.norm(), with.norm(), scale, on_body.x(), on_body.y());
  EXPECT_GT(without.norm(), 1e-3 * scale);  // the shield alone pushes the fluid for free
  EXPECT_LT(with.norm(), 1e-12 * scale);
  // The jump's share reaches the body: pushed from the high-pressure side (+x).
  EXPECT_GT(on_body.x(), 0);
  for (Index i = 0; i < s.ps.n_real; ++i)
    if (s.ps.kind[i] != Kind::elastic) EXPECT_EQ(reaction[i], Vec2::Zero());
}

TEST(FluidShield, TheMidSurfaceGoesOnIntoTheWallBelowTheRoot) {
  // Wall particles under the root and fluid below the first column take the side of the
  // surface's continuation (the pressure equation's extrapolation rows use it); the crossing
  // count's sides leave them undefined.
  Scene s = buildScene(Vec2::Zero());
  ParticleId id = 10000;
  const Index wl = s.ps.add(Kind::wall, Vec2(-0.5 * kDx, -0.5 * kDx), Vec2::Zero(),
                            kRho * kDx * kDx, kRho, id++);
  const Index wr =
      s.ps.add(Kind::wall, Vec2(0.5 * kDx, -0.5 * kDx), Vec2::Zero(), kRho * kDx * kDx, kRho, id++);
  const Index on =
      s.ps.add(Kind::wall, Vec2(0, -1.5 * kDx), Vec2::Zero(), kRho * kDx * kDx, kRho, id++);
  const Index n = s.ps.n_real;
  s.solid.S.resize(n), s.solid.x0.resize(n), s.solid.clamped.resize(n, 0);
  s.solid.v_end.resize(n), s.solid.column.resize(n, -1);
  const auto surfaces = buildMidSurfaces(s.ps, s.solid);
  std::vector<signed char> plain, rooted;
  sideOfSurfaces(s.ps, surfaces, 2 * kH, plain);
  sideOfSurfacesWithRoot(s.ps, surfaces, 2 * kH, rooted);
  EXPECT_EQ(plain[wl], 0);
  EXPECT_EQ(rooted[wl], 1);  // left of a surface running +y
  EXPECT_EQ(rooted[wr], -1);
  EXPECT_EQ(rooted[on], 0);  // on the continuation itself
  EXPECT_EQ(rooted[s.left], plain[s.left]);
  EXPECT_EQ(rooted[s.right], plain[s.right]);
  EXPECT_EQ(plain[s.left], 1);
  EXPECT_EQ(plain[s.right], -1);
}

TEST(NoPenetration, PutsTheFluidThatTheStepLeftInsideOrBehindTheBodyBackOnItsFace) {
  // The leaflet (2 particles of dx/4 across: half thickness dx/4) moves to +x at 0.01 m/s.
  // After a "step": the left particle went through the mid-surface, the right one sank into
  // the body's right half moving into it, a third one on the right sank in moving out of it;
  // a fourth stands clear of the body, and a fifth inside it had no side at the step's start
  // (beyond a tip, say). The first three go back on their own face with the velocity's normal
  // component the body's (the tangential kept, and kept entirely if moving away); the others
  // are left alone. Afterwards no side has flipped.
  const Vec2 u_s(0.01, 0);
  Scene s = buildScene(u_s);
  const Real half = kDx / 4;
  const std::vector<Real> spacing = {kDx / 4};
  std::vector<signed char> before;
  sideOfSurfaces(s.ps, buildMidSurfaces(s.ps, s.solid), 2 * kH, before);
  std::vector<Index> fluid;
  for (Index i = 0; i < s.ps.n_real; ++i)
    if (s.ps.kind[i] == Kind::fluid && std::abs(s.ps.x[i].x()) < kDx) fluid.push_back(i);
  ASSERT_GE(fluid.size(), 6u);
  const Index through = s.left, into = s.right, out = fluid[0], clear = fluid[1],
              sideless = fluid[2];
  ASSERT_TRUE(out != through && out != into && clear != through && clear != into &&
              sideless != through && sideless != into);
  const Real y = s.ps.x[into].y();
  s.ps.x[through] = Vec2(0.3 * half, y), s.ps.v[through] = Vec2(0.05, 0.02);
  s.ps.x[into] = Vec2(0.4 * half, y + 0.3 * kDx), s.ps.v[into] = Vec2(-0.02, 0.01);
  s.ps.x[out] = Vec2(-0.5 * half, s.ps.x[out].y()), s.ps.v[out] = Vec2(-0.03, 0.005);
  before[out] = 1;  // it started on the left (x < 0), as placed
  s.ps.x[clear] = Vec2(1.2 * half * (before[clear] > 0 ? -1 : 1), s.ps.x[clear].y());
  s.ps.v[clear] = Vec2(0.5, 0.5);
  const Vec2 x_clear = s.ps.x[clear];
  s.ps.x[sideless] = Vec2(0.1 * half, s.ps.x[sideless].y()), before[sideless] = 0;
  const Vec2 x_sideless = s.ps.x[sideless];

  const auto after = buildMidSurfaces(s.ps, s.solid, spacing);
  ASSERT_EQ(after.size(), 1u);
  for (Real t : after[0].half_thickness) ASSERT_DOUBLE_EQ(t, half);
  std::vector<signed char> moved;
  sideOfSurfaces(s.ps, after, 2 * kH, moved);
  EXPECT_EQ(countCrossings(before, moved), 1);  // the one that went through
  const long put_back = keepFluidOutOfBodies(s.ps, s.solid, after, before, s.ps.v);
  EXPECT_EQ(put_back, 3);
  // The mid-surface is x = 0; the left face x = -half, the right face x = +half.
  EXPECT_NEAR(s.ps.x[through].x(), -half, 1e-15);
  EXPECT_NEAR(s.ps.x[through].y(), y, 1e-15);
  EXPECT_NEAR(s.ps.v[through].x(), 0.01, 1e-15);  // the body's normal speed
  EXPECT_NEAR(s.ps.v[through].y(), 0.02, 1e-15);  // the tangential one kept
  EXPECT_NEAR(s.ps.x[into].x(), half, 1e-15);
  EXPECT_NEAR(s.ps.x[into].y(), y + 0.3 * kDx, 1e-15);
  EXPECT_NEAR(s.ps.v[into].x(), 0.01, 1e-15);
  EXPECT_NEAR(s.ps.v[into].y(), 0.01, 1e-15);
  EXPECT_NEAR(s.ps.x[out].x(), -half, 1e-15);
  EXPECT_NEAR(s.ps.v[out].x(), -0.03, 1e-15);  // moving away from the body: kept
  EXPECT_EQ(s.ps.x[clear], x_clear);
  EXPECT_EQ(s.ps.v[clear], Vec2(0.5, 0.5));
  EXPECT_EQ(s.ps.x[sideless], x_sideless);
  std::vector<signed char> now;
  sideOfSurfaces(s.ps, after, 2 * kH, now);
  EXPECT_EQ(countCrossings(before, now), 0);
  EXPECT_EQ(now[through], 1);
}

}  // namespace
}  // namespace mitralsph
