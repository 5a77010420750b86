// An open side's buffer refill (OpenBoundary::exchange): each inflowing row refills one
// spacing behind its deepest particle, on the row's centre line while that keeps clear of the
// strip's other particles, beside it where a particle of the next row sits near the edge
// between them (converted fluid sits anywhere across its row). And what an open side does to
// the flow next to it, for the reversing pulse: the inlet's sponge layer
// (OpenBoundary::sponge), the outlet's row speeds (OpenBoundary::prepare) and the buffer's
// shifting along its side (alongOpenSides).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "mitralsph/boundaries/open_boundary.hpp"

namespace mitralsph {
namespace {

constexpr Real kDx = 1e-3;

// A 10 x 5 mm channel, inlet on the left at 0.1 m/s, a 3-layer buffer on a 1 mm lattice.
struct Inlet {
  Domain domain;
  OpenBoundary::Lattice lattice{kDx, kDx, 3, 1000 * kDx* kDx, 1000};
  Inlet() {
    domain.length = 0.01;
    domain.height = 0.005;
    domain.left.type = Side::Type::inlet;
    domain.left.velocity.mean = Vec2(0.1, 0);
    domain.right.type = Side::Type::outlet;
  }
};

// The nearest distance from a spawned particle to the strip's particles and the others
// spawned, in spacings.
Real clearance(const ParticleSet& ps, const std::vector<OpenBoundary::Spawn>& spawned,
               std::size_t k) {
  Real d = std::numeric_limits<Real>::infinity();
  for (Index i = 0; i < ps.n_real; ++i) d = std::min(d, (ps.x[i] - spawned[k].x).norm() / kDx);
  for (std::size_t q = 0; q < spawned.size(); ++q)
    if (q != k) d = std::min(d, (spawned[q].x - spawned[k].x).norm() / kDx);
  return d;
}

TEST(OpenBoundarySpawn, ARegularRowRefillsOnItsLattice) {
  Inlet s;
  OpenBoundary ob(s.domain, SideId::left, s.lattice);
  ParticleSet ps;
  ParticleId id = 0;
  ob.seed(ps, id);
  ob.prepare(ps, 0);
  // The whole strip moved in by 0.6 spacings: its first layer is now fluid-side (x >= 0).
  for (Index i = 0; i < ps.n_real; ++i) ps.x[i].x() += 0.6 * kDx;
  std::vector<char> remove(ps.n_real, 0);
  std::vector<OpenBoundary::Spawn> spawned;
  ob.exchange(ps, 1e-3, remove, spawned);
  ASSERT_EQ(spawned.size(), 5u) << "one new particle per row";
  for (const OpenBoundary::Spawn& sp : spawned) {
    // One spacing behind the row's deepest (at -2.5 + 0.6 spacings), on its centre line.
    EXPECT_NEAR(sp.x.x(), -2.9 * kDx, 1e-12);
    const Real centre = (std::floor(sp.x.y() / kDx) + 0.5) * kDx;
    EXPECT_NEAR(sp.x.y(), centre, 1e-12);
    EXPECT_NEAR(sp.v.x(), 0.1, 1e-12);
  }
}

TEST(OpenBoundarySpawn, ANewParticleKeepsClearOfTheNextRowsConvertedFluid) {
  Inlet s;
  OpenBoundary ob(s.domain, SideId::left, s.lattice);
  ParticleSet ps;
  // Row 2 (y in [2, 3) mm) holds one converted fluid particle near its top edge; row 3's
  // deepest sits at the same depth on its centre line. Row 3's centre-line place one spacing
  // behind is 0.58 spacings from row 2's particle behind its own place.
  ps.add(Kind::inlet_buffer, Vec2(-1.5 * kDx, 2.95e-3), Vec2::Zero(), 1e-3, 1000, 0);
  ps.add(Kind::inlet_buffer, Vec2(-1.0 * kDx, 3.5e-3), Vec2::Zero(), 1e-3, 1000, 1);
  ps.add(Kind::inlet_buffer, Vec2(-2.1 * kDx, 2.95e-3), Vec2::Zero(), 1e-3, 1000, 2);
  ob.prepare(ps, 0);
  const Vec2 centre_place(-2.0 * kDx, 3.5e-3);
  const Real centre_clearance = (centre_place - ps.x[2]).norm() / kDx;
  std::vector<char> remove(ps.n_real, 0);
  std::vector<OpenBoundary::Spawn> spawned;
  ob.exchange(ps, 1e-3, remove, spawned);
  bool found = false;
  for (std::size_t k = 0; k < spawned.size(); ++k) {
    if (std::floor(spawned[k].x.y() / kDx) != 3 || spawned[k].x.x() < -2.6 * kDx) continue;
    found = true;  // row 3's first new particle
    const Real c = clearance(ps, spawned, k);
    std::printf(
        "row 3's new particle at (%.3f, %.3f) mm: %.2f spacings from the nearest "
        "(on the centre line it would be %.2f)\n",
        spawned[k].x.x() * 1e3, spawned[k].x.y() * 1e3, c, centre_clearance);
    EXPECT_GE(c, 0.8);
  }
  EXPECT_TRUE(found);
  EXPECT_LT(centre_clearance, 0.8) << "the case should block the centre line";
  // Every new particle keeps clear of the others.
  for (std::size_t k = 0; k < spawned.size(); ++k) EXPECT_GE(clearance(ps, spawned, k), 0.6);
}

TEST(InletSponge, RelaxesTheFluidTowardsTheInletVelocityImplicitlyWithinItsWidth) {
  Inlet c;
  c.domain.left.sponge_width = 0.01;  // 10 mm at 50 1/s
  c.domain.left.sponge_rate = 50;
  const OpenBoundary inlet(c.domain, SideId::left, c.lattice);
  ParticleSet ps;
  // Fluid sliding along the inlet at 0.4 m/s and leaving through it at 0.05 m/s (a vortex
  // of the reversed jet), at the side, 2.5 mm, 5 mm and 10 mm (the layer's edge) inside it.
  const Real xs[] = {0.0, 0.0025, 0.005, 0.01};
  for (Real x : xs) ps.add(Kind::fluid, Vec2(x, 0.002), Vec2(-0.05, 0.4), 1e-3, 1000, 0);
  ps.add(Kind::inlet_buffer, Vec2(-0.5 * kDx, 0.002), Vec2(-0.05, 0.4), 1e-3, 1000, 0);
  std::vector<Vec2> u(ps.v.begin(), ps.v.end());
  const Real dt = 1e-3;
  inlet.sponge(ps, 0.0, dt, u);
  const Vec2 target(0.1, 0);
  for (std::size_t k = 0; k < 4; ++k) {
    const Real s = 1 - xs[k] / 0.01, sigma = 50 * s * s;
    const Vec2 expected = (Vec2(-0.05, 0.4) + dt * sigma * target) / (1 + dt * sigma);
    std::printf("[sponge] xi = %.1f mm: u = (%.5f, %.5f), expected (%.5f, %.5f)\n", 1e3 * xs[k],
                u[k].x(), u[k].y(), expected.x(), expected.y());
    EXPECT_NEAR((u[k] - expected).norm(), 0, 1e-15);
  }
  EXPECT_LT(u[0].y(), 0.4 / 1.04) << "at the side the rate is the full 50 1/s";
  EXPECT_EQ(u[3], Vec2(-0.05, 0.4)) << "the layer's inner edge is untouched";
  EXPECT_EQ(u[4], Vec2(-0.05, 0.4)) << "the buffer keeps its prescribed velocity";

  // Implicit: a step far longer than 1 / rate lands on the target, never beyond it.
  std::vector<Vec2> w(ps.v.begin(), ps.v.end());
  inlet.sponge(ps, 0.0, 10.0, w);
  EXPECT_NEAR((w[0] - target).norm(), 0, 0.45 / 500 * 1.01);
  EXPECT_GT(w[0].y(), 0);

  // No sponge on an outlet, nor without a width.
  const OpenBoundary outlet(c.domain, SideId::right, c.lattice);
  std::vector<Vec2> v(ps.v.begin(), ps.v.end());
  outlet.sponge(ps, 0.0, dt, v);
  c.domain.left.sponge_width = 0;
  const OpenBoundary plain(c.domain, SideId::left, c.lattice);
  plain.sponge(ps, 0.0, dt, v);
  for (Index i = 0; i < ps.n_real; ++i) EXPECT_EQ(v[i], ps.v[i]);
}

TEST(OutletRows, EachMovesWithTheNormalVelocityOfTheFluidNextToIt) {
  Inlet c;
  OpenBoundary outlet(c.domain, SideId::right, c.lattice);
  ParticleSet ps;
  ParticleId id = 0;
  outlet.seed(ps, id);
  // Fluid within the buffer's depth (3 mm) of the outlet with a sheared profile u = 0.02 y /
  // mm (0.01-0.09 m/s over the 5 rows), two particles a row, and fluid further in that must
  // not count.
  Real q = 0;
  for (int r = 0; r < 5; ++r) {
    const Real y = (r + 0.5) * kDx, u = 20 * y;
    ps.add(Kind::fluid, Vec2(0.01 - 0.5 * kDx, y - 0.2 * kDx), Vec2(u - 0.01, 0.3), 1e-3, 1000,
           id++);
    ps.add(Kind::fluid, Vec2(0.01 - 2.5 * kDx, y + 0.2 * kDx), Vec2(u + 0.01, 0.3), 1e-3, 1000,
           id++);
    ps.add(Kind::fluid, Vec2(0.01 - 6 * kDx, y), Vec2(1.0, 0), 1e-3, 1000, id++);
    q -= u * kDx;
  }
  outlet.prepare(ps, 0);
  for (Index i = 0; i < ps.n_real; ++i) {
    if (ps.kind[i] != Kind::outlet_buffer) continue;
    const Real y = (std::floor(ps.x[i].y() / kDx) + 0.5) * kDx;
    EXPECT_NEAR(ps.v[i].x(), 20 * y, 1e-15) << "at y = " << ps.x[i].y();
    EXPECT_EQ(ps.v[i].y(), 0);
  }
  EXPECT_NEAR(outlet.inflow(), q, 1e-15);
}

TEST(BufferShifting, KeepsOnlyTheDisplacementAlongTheSide) {
  Inlet c;
  std::vector<OpenBoundary> open;
  open.emplace_back(c.domain, SideId::left, c.lattice);
  open.emplace_back(c.domain, SideId::right, c.lattice);
  ParticleSet ps;
  ps.add(Kind::inlet_buffer, Vec2(-0.5 * kDx, 0.002), Vec2(0.1, 0), 1e-3, 1000, 0);
  ps.add(Kind::outlet_buffer, Vec2(0.01 + 0.5 * kDx, 0.003), Vec2(0.05, 0), 1e-3, 1000, 1);
  ps.add(Kind::fluid, Vec2(0.005, 0.002), Vec2(0.1, 0), 1e-3, 1000, 2);
  std::vector<Vec2> d(3, Vec2(3e-5, -4e-5));
  alongOpenSides(open, ps, d);
  EXPECT_EQ(d[0], Vec2(0, -4e-5)) << "the inlet's buffer: along the left side (y) only";
  EXPECT_EQ(d[1], Vec2(0, -4e-5)) << "the outlet's buffer: along the right side only";
  EXPECT_EQ(d[2], Vec2(3e-5, -4e-5)) << "the fluid keeps its whole shift";
}

}  // namespace
}  // namespace mitralsph
