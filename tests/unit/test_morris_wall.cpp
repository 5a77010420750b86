// No-slip walls by Morris, Fox & Zhu (1997), paper Eq. 28: the wall particle's extrapolated
// velocity continues the fluid's profile linearly across the wall surface, and the viscous
// operator (Eq. 14) with those wall particles sees no force in a linear shear flow.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "mitralsph/boundaries/morris_wall.hpp"
#include "mitralsph/kernels/kernel.hpp"
#include "mitralsph/neighbors/neighbor_list.hpp"
#include "mitralsph/operators/fluid_operators.hpp"
#include "mitralsph/particles/particle_set.hpp"

namespace mitralsph {
namespace {

constexpr Real kDx = 1e-4;
constexpr Real kShear = 3.0;  // s = du/dy, 1/s

// The wall is y = 0, fluid above, inward normal +y. A fluid particle a at height d_a sees a
// wall particle b at depth d_b (y_b = -d_b).
TEST(MorrisWall, FluidDistanceAlongTheWallNormal) {
  const Vec2 n(0, 1);
  EXPECT_DOUBLE_EQ(morrisFluidDistance(Vec2(0.3e-4, 1.5e-4), Vec2(-2e-4, -0.5e-4), n, 0.5e-4),
                   1.5e-4);
  // A tilted wall through the origin: the distance is measured along its normal only.
  const Vec2 nt = Vec2(1, 2).normalized(), t(-nt.y(), nt.x());
  const Vec2 xa = 2.5e-4 * nt + 7e-4 * t, xb = -1.5e-4 * nt - 3e-4 * t;
  EXPECT_NEAR(morrisFluidDistance(xa, xb, nt, 1.5e-4), 2.5e-4, 1e-16);
}

TEST(MorrisWall, ExtrapolatedVelocityContinuesALinearShearProfile) {
  // u = s y above a wall at rest: u_b must be s y_b = -s d_b for every pair with d_a >= da_min.
  const Real da_min = 0.5 * kDx;
  const Vec2 uw = Vec2::Zero();
  for (Real da : {0.5 * kDx, 1.5 * kDx, 2.5 * kDx, 0.7 * kDx})
    for (Real db : {0.5 * kDx, 1.5 * kDx, 2.5 * kDx}) {
      const Vec2 ua(kShear * da, 0);
      const Vec2 ub = morrisWallVelocity(ua, uw, da, db, da_min);
      EXPECT_NEAR(ub.x(), -kShear * db, 1e-12 * kShear * kDx) << "d_a " << da << " d_b " << db;
      EXPECT_NEAR(ub.y(), 0, 1e-15);
      // u_a - u_b = beta (u_a - u_w), beta = 1 + d_b / d_a (Eq. 28).
      const Vec2 du = morrisVelocityDifference(ua, uw, da, db, da_min);
      EXPECT_NEAR(du.x(), (1 + db / da) * ua.x(), 1e-12 * kShear * kDx);
      EXPECT_NEAR(du.x(), ua.x() - ub.x(), 1e-12 * kShear * kDx);
    }
}

TEST(MorrisWall, MovingWallExtrapolatesAboutTheWallVelocity) {
  // Couette-like profile u = U + s y above a wall moving at U: u_b = U + s y_b, and with the
  // wall particle mirroring the fluid one (d_b = d_a), u_b = 2U - u_a.
  const Real da_min = 0.5 * kDx;
  const Vec2 U(2e-3, 0);
  for (Real da : {0.5 * kDx, 1.5 * kDx, 2.5 * kDx})
    for (Real db : {0.5 * kDx, 1.5 * kDx, 2.5 * kDx}) {
      const Vec2 ua = U + Vec2(kShear * da, 0);
      const Vec2 ub = morrisWallVelocity(ua, U, da, db, da_min);
      EXPECT_NEAR(ub.x(), U.x() - kShear * db, 1e-12 * U.x()) << da << " " << db;
      if (da == db) EXPECT_NEAR(ub.x(), 2 * U.x() - ua.x(), 1e-12 * U.x());
    }
  // Velocity with both components (a wall moving along its tangent, fluid with a normal
  // component): each component is reflected about the wall's.
  const Vec2 ua(1e-3, -4e-4), uw(5e-4, 0);
  const Vec2 ub = morrisWallVelocity(ua, uw, kDx, kDx, 0.5 * kDx);
  EXPECT_NEAR(ub.x(), 2 * uw.x() - ua.x(), 1e-15);
  EXPECT_NEAR(ub.y(), 2 * uw.y() - ua.y(), 1e-15);
}

TEST(MorrisWall, LowerBoundOnFluidDistanceKeepsBetaFinite) {
  // A fluid particle closer to the wall than da_min: beta = 1 + d_b / da_min, not 1 + d_b/d_a.
  const Real da_min = 0.5 * kDx, db = 1.5 * kDx;
  const Vec2 uw(1e-3, 0);
  for (Real da : {0.2 * kDx, 1e-3 * kDx, 0.0, -0.1 * kDx}) {
    const Vec2 ua = uw + Vec2(kShear * 0.3 * kDx, 0);
    const Vec2 du = morrisVelocityDifference(ua, uw, da, db, da_min);
    EXPECT_TRUE(du.allFinite()) << "d_a " << da;
    EXPECT_NEAR(du.x(), (1 + db / da_min) * (ua.x() - uw.x()), 1e-15) << "d_a " << da;
    EXPECT_NEAR(morrisWallVelocity(ua, uw, da, db, da_min).x(),
                uw.x() - db / da_min * (ua.x() - uw.x()), 1e-15);
  }
  // Exactly at the bound the two formulas agree.
  const Vec2 ua = uw + Vec2(kShear * da_min, 0);
  EXPECT_NEAR(morrisWallVelocity(ua, uw, da_min, db, da_min).x(), uw.x() - kShear * db, 1e-15);
}

TEST(MorrisWall, ViscousOperatorSeesNoForceInLinearShear) {
  // A strip of fluid above three layers of wall particles at y = -(k + 1/2) dx, with u = U + s y
  // in the fluid and the wall moving at U. The Laplacian of a linear profile is zero, so Eq. 14
  // with Eq. 28's wall velocities must give no acceleration near the wall. The same operator
  // with the wall particles at rest (u_b = 0, the no-extrapolation mistake) gives a large one,
  // which sets the scale.
  const int nx = 30, ny = 12;
  const Real h = kHOverDx * kDx, rho0 = 1000, mu = 1e-3, U = 2e-3;
  const AnyKernel kernel = CubicSpline(h);
  ParticleSet ps;
  ParticleId id = 0;
  for (int j = -3; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const Vec2 x((i + 0.5) * kDx, (j + 0.5) * kDx);
      if (j < 0) {
        const Index b = ps.add(Kind::wall, x, Vec2::Zero(), rho0 * kDx * kDx, rho0, id++);
        ps.wall_normal[b] = Vec2(0, 1);
        ps.wall_depth[b] = -x.y();
        ps.wall_velocity[b] = Vec2(U, 0);
      } else {
        ps.add(Kind::fluid, x, Vec2(U + kShear * x.y(), 0), rho0 * kDx * kDx, rho0, id++);
      }
    }
  CellList cells;
  NeighborList nl;
  buildNeighborList(ps.x, ps.n_real, ps.size(), kernel, cells, nl);
  const ViscousParams vp{mu, 0.01 * h * h, 0.5 * kDx};
  std::vector<Vec2> acc;
  computeViscousAcceleration(ps, nl, vp, acc);

  // The scale: the acceleration of the first fluid row if the wall particles kept u_w.
  ParticleSet still = ps;
  for (Index b = 0; b < still.n_real; ++b)
    if (still.kind[b] == Kind::wall) still.wall_velocity[b] = Vec2::Zero();
  std::vector<Vec2> acc_still;
  computeViscousAcceleration(still, nl, vp, acc_still);

  Real worst = 0, scale = 0;
  for (Index a = 0; a < ps.n_real; ++a) {
    if (ps.kind[a] != Kind::fluid) {
      EXPECT_EQ(acc[a], Vec2::Zero());
      continue;
    }
    const Real x = ps.x[a].x(), y = ps.x[a].y();
    // Away from the strip's ends and its free top, within the wall's reach.
    if (x < 4 * kDx || x > (nx - 4) * kDx || y > 4 * kDx) continue;
    worst = std::max(worst, acc[a].norm());
    scale = std::max(scale, acc_still[a].norm());
  }
  std::printf(
      "linear shear over a Morris wall: max |a_visc| = %.3e m/s^2 near the wall "
      "(a wall at rest under a moving one would give %.3e)\n",
      worst, scale);
  ASSERT_GT(scale, 0);
  EXPECT_LT(worst, 1e-9 * scale);
}

}  // namespace
}  // namespace mitralsph
