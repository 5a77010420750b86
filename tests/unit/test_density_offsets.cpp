// The density offsets of the pressure equation (operators/coupling_operators.hpp): the
// summation's error at t = 0, measured once per particle. A fluid particle that has left the
// bodies' kernels no longer has the error that its offset stands for, so the offset fades
// there and stays where the particle still sees a body.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>

#include "mitralsph/operators/coupling_operators.hpp"
#include "mitralsph/scene/scene_json.hpp"
#include "mitralsph/sim/particle_builder.hpp"
#include "mitralsph/sim/world.hpp"

namespace mitralsph {
namespace {

// The paper's scene at the leaflet test's resolution (fluid 1 mm, leaflet 0.25 mm).
World leafletScene() {
  std::ifstream in(MITRALSPH_SOURCE_DIR "/api/examples/default.json");
  nlohmann::json j = nlohmann::json::parse(in);
  j["resolution"]["dx"] = 1e-3;
  j["bodies"][0]["dx"] = 2.5e-4;
  const Scene scene = loadScene(j);
  World w(scene, buildParticles(scene));
  w.rebuildNeighbourhood();
  return w;
}

// Distance from p to the leaflet's rectangle (x in [0.05, 0.0505], y in [0, 0.019]).
Real distanceToLeaflet(const Vec2& p) {
  const Real dx = std::max({0.05 - p.x(), 0.0, p.x() - 0.0505});
  const Real dy = std::max({0.0 - p.y(), 0.0, p.y() - 0.019});
  return std::hypot(dx, dy);
}

TEST(DensityOffsets, FadeForFluidThatNoLongerSeesABodyAndStayBesideIt) {
  World w = leafletScene();
  const ParticleSet& ps = w.ps;
  const Real two_h = 2 * w.disc.h;
  std::vector<Real> offset(ps.n_real, 0.02);
  fadeDensityOffsets(ps, w.nl, 0.5, offset);
  long beside = 0, away = 0, solid = 0;
  for (Index i = 0; i < ps.n_real; ++i) {
    if (ps.kind[i] == Kind::elastic) {
      EXPECT_DOUBLE_EQ(offset[i], 0.02) << "a solid particle keeps its offset";
      ++solid;
      continue;
    }
    if (ps.kind[i] != Kind::fluid) {
      EXPECT_DOUBLE_EQ(offset[i], 0.02) << "only fluid offsets fade";
      continue;
    }
    const Real d = distanceToLeaflet(ps.x[i]);
    if (d < 0.75 * two_h) {  // well inside the kernel of the leaflet's particles
      EXPECT_DOUBLE_EQ(offset[i], 0.02) << "beside the leaflet at d = " << d;
      ++beside;
    } else if (d > two_h) {  // outside every leaflet particle's kernel
      EXPECT_DOUBLE_EQ(offset[i], 0.01) << "away from the leaflet at d = " << d;
      ++away;
    }
  }
  std::printf(
      "[offsets] %ld fluid particles beside the leaflet keep theirs, %ld away halve "
      "theirs, %ld solid keep theirs\n",
      beside, away, solid);
  EXPECT_GT(beside, 50);
  EXPECT_GT(away, 1000);
  EXPECT_GT(solid, 100);
}

TEST(DensityOffsets, AZeroOffsetStaysZeroAndKeepOneChangesNothing) {
  World w = leafletScene();
  const ParticleSet& ps = w.ps;
  std::vector<Real> offset(ps.n_real, 0);
  for (Index i = 0; i < ps.n_real; i += 2) offset[i] = -0.025;
  std::vector<Real> kept = offset;
  fadeDensityOffsets(ps, w.nl, 1, kept);
  EXPECT_EQ(kept, offset);
  std::vector<Real> gone = offset;
  fadeDensityOffsets(ps, w.nl, 0, gone);
  for (Index i = 0; i < ps.n_real; ++i)
    if (offset[i] == 0) EXPECT_EQ(gone[i], 0);
}

}  // namespace
}  // namespace mitralsph
