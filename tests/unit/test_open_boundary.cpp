// An open side's buffer refill (OpenBoundary::exchange): each inflowing row refills one
// spacing behind its deepest particle, on the row's centre line while that keeps clear of the
// strip's other particles, beside it where a particle of the next row sits near the edge
// between them (converted fluid sits anywhere across its row).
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

}  // namespace
}  // namespace mitralsph
