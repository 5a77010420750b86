// The viscous pair term between the fluid and a body of another density (pair_weights.hpp):
// a viscous fluid's traction on a wall does not depend on the wall's density, so the force
// between the fluid and a leaflet moving through it must not either. With the paper's
// (rho_a + rho_b)^2 mean (Eq. 14) a body 16x as dense as the fluid felt 0.22x the drag.
#include <gtest/gtest.h>

#include <cstdio>

#include "mitralsph/kernels/kernel.hpp"
#include "mitralsph/neighbors/neighbor_list.hpp"
#include "mitralsph/operators/body_force.hpp"
#include "mitralsph/operators/fluid_operators.hpp"
#include "mitralsph/particles/particle_set.hpp"

namespace mitralsph {
namespace {

constexpr Real kDx = 1e-3;  // fluid spacing; the body's is kDx / 4
constexpr Real kH = 1.3 * kDx;
constexpr Real kRho = 1000;
constexpr Real kMu = 4e-3;

struct Pair {
  ParticleSet ps;
  NeighborList nl;
};

// A body of density rho_s (4 x 40 particles, 1 mm x 10 mm) moving along itself at 1 cm/s
// between fluid columns at rest: the same positions and volumes whatever rho_s.
Pair build(Real rho_s) {
  Pair s;
  ParticleId id = 0;
  const Real ds = kDx / 4;
  for (int k = 0; k < 40; ++k)
    for (int c = 0; c < 4; ++c) {
      const Index i = s.ps.add(Kind::elastic, Vec2((c - 1.5) * ds, (k + 0.5) * ds), Vec2(0, 0.01),
                               rho_s * ds * ds, rho_s, id++);
      s.ps.body[i] = 0;
    }
  for (int k = 0; k < 10; ++k)
    for (Real x : {-2.5 * kDx, -1.5 * kDx, -0.75 * kDx, 0.75 * kDx, 1.5 * kDx, 2.5 * kDx})
      s.ps.add(Kind::fluid, Vec2(x, (k + 0.5) * kDx), Vec2::Zero(), kRho * kDx * kDx, kRho, id++);
  const AnyKernel kernel = CubicSpline(kH);
  CellList cells;
  buildNeighborList(s.ps.x, s.ps.n_real, s.ps.size(), kernel, cells, s.nl);
  return s;
}

struct Drag {
  Vec2 on_body = Vec2::Zero();   // sum over the body of m a (the fluid's viscous traction)
  Vec2 on_fluid = Vec2::Zero();  // sum over the fluid of m a (the body's on it)
  Vec2 reported = Vec2::Zero();  // fluidForceOnBodies, what /bodies/NAME/force writes
};

Drag drag(Real rho_s) {
  const Pair s = build(rho_s);
  const ViscousParams vp{kMu, 0.01 * kH * kH, 0.5 * kDx};
  std::vector<Vec2> a;
  computeViscousAcceleration(s.ps, s.nl, vp, a);
  Drag d;
  for (Index i = 0; i < s.ps.n_real; ++i)
    (s.ps.kind[i] == Kind::elastic ? d.on_body : d.on_fluid) += s.ps.m[i] * a[i];
  d.reported = fluidForceOnBodies(s.ps, s.nl, vp, 1)[0];
  std::printf(
      "[pair weights] body %g kg/m^3: drag on the body %.6g N/m, on the fluid %.6g, "
      "reported %.6g\n",
      rho_s, d.on_body.y(), d.on_fluid.y(), d.reported.y());
  return d;
}

TEST(PairWeights, AViscousFluidDragsABodyWhateverItsDensity) {
  const Drag same = drag(kRho), dense = drag(16 * kRho), light = drag(0.25 * kRho);
  ASSERT_LT(same.on_body.y(), 0);  // the fluid at rest holds the body back
  for (const Drag* d : {&dense, &light}) {
    EXPECT_NEAR(d->on_body.y(), same.on_body.y(), 1e-12 * -same.on_body.y());
    EXPECT_NEAR(d->on_fluid.y(), same.on_fluid.y(), 1e-12 * -same.on_body.y());
    EXPECT_NEAR(d->reported.y(), same.reported.y(), 1e-12 * -same.on_body.y());
  }
  // Action and reaction, and the reported force is the fluid's on the body.
  EXPECT_NEAR(same.on_fluid.y(), -same.on_body.y(), 1e-12 * -same.on_body.y());
  EXPECT_NEAR(dense.reported.y(), dense.on_body.y(), 1e-12 * -same.on_body.y());
}

}  // namespace
}  // namespace mitralsph
