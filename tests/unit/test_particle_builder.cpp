// Scene -> particles where an elastic body cuts the fluid's cells (particle_builder.cpp): each
// cut cell keeps its uncovered share of the mass at that part's centroid, and a share under
// half goes to the neighbour on its free side, so no small particle is pressed against the
// body and no mass is lost.
#include <gtest/gtest.h>

#include <cmath>

#include "mitralsph/scene/scene_json.hpp"
#include "mitralsph/sim/particle_builder.hpp"

namespace mitralsph {
namespace {

struct FluidTally {
  double mass = 0;
  int light = 0, heavy = 0, count = 0;
};

FluidTally tally(const BuiltScene& b) {
  FluidTally t;
  const Real m = b.disc.mass;
  for (Index i = 0; i < b.particles.n_real; ++i) {
    if (b.particles.kind[i] != Kind::fluid) continue;
    t.mass += b.particles.m[i];
    ++t.count;
    if (b.particles.m[i] < 0.5 * m - 1e-12 * m) ++t.light;
    if (b.particles.m[i] > m + 1e-12 * m) ++t.heavy;
  }
  return t;
}

// The default leaflet (0.5 mm x 19 mm at x = 0.05) on a 2/3 mm lattice: the cells it cuts
// keep a quarter of their area behind it (x in [0.0505, 0.050667]).
Scene leafletAt(double dx) {
  return loadScene(nlohmann::json{{"resolution", {{"dx", dx}}}});
}

TEST(ParticleBuilder, SmallCutCellSharesGoToTheNeighbourAndNoMassIsLost) {
  const BuiltScene b = buildParticles(leafletAt(2e-3 / 3));
  const Discretisation& D = b.disc;
  const FluidTally t = tally(b);
  // The channel's cells less the leaflet's area, in cells (the 8 x 8 sampling is exact here:
  // the leaflet's edges sit on eighths of a cell).
  const double cells = std::round(0.19 / D.dx) * std::round(0.02 / D.dy);
  const double leaflet_cells = 0.0005 * 0.019 / (D.dx * D.dy);
  std::printf("[builder] dx %.4g mm: %d fluid particles, %d merged (heavier), %d under half\n",
              D.dx * 1e3, t.count, t.heavy, t.light);
  EXPECT_NEAR(t.mass / D.mass, cells - leaflet_cells, 1e-9 * cells);
  EXPECT_EQ(t.light, 0) << "a fluid particle with less than half a cell's mass";
  // One merge per lattice row the leaflet cuts with a quarter share: rows y in [0, 18.67] mm
  // (28 rows; the top row is cut only below y = 19 mm and keeps 5/8).
  EXPECT_EQ(t.heavy, 28);
}

TEST(ParticleBuilder, HalfSharesStayWhereTheyAre) {
  // On the 1 mm lattice the leaflet leaves half of each cell it cuts: kept at its centroid.
  const BuiltScene b = buildParticles(leafletAt(1e-3));
  const FluidTally t = tally(b);
  EXPECT_EQ(t.heavy, 0);
  EXPECT_EQ(t.light, 0);
  const double cells = std::round(0.19 / b.disc.dx) * std::round(0.02 / b.disc.dy);
  EXPECT_NEAR(t.mass / b.disc.mass, cells - 0.0005 * 0.019 / (b.disc.dx * b.disc.dy), 1e-9 * cells);
}

}  // namespace
}  // namespace mitralsph
