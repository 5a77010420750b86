// The density offsets of the pressure equation (operators/coupling_operators.hpp): the
// summation's error at t = 0, measured once per particle. A fluid particle that has left the
// bodies' kernels no longer has the error that its offset stands for, so the offset fades
// there and stays where the particle still sees a body.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "mitralsph/operators/coupling_operators.hpp"
#include "mitralsph/scene/scene_json.hpp"
#include "mitralsph/sim/particle_builder.hpp"
#include "mitralsph/sim/world.hpp"

namespace mitralsph {
namespace {

// The paper's scene at the leaflet test's resolution (fluid 1 mm, leaflet 0.25 mm).
nlohmann::json leafletSceneJson() {
  nlohmann::json j = defaultSceneJson();
  j["resolution"]["dx"] = 1e-3;
  j["bodies"][0]["dx"] = 2.5e-4;
  return j;
}

World leafletScene() {
  const Scene scene = loadScene(leafletSceneJson());
  World w(scene, buildParticles(scene));
  w.rebuildNeighbourhood();
  return w;
}

// The leaflet's rectangle (the scene's bodies[0].shape) and a point's distance from it.
struct Rect {
  Real x0, y0, x1, y1;
  Real distance(const Vec2& p) const {
    return std::hypot(std::max({x0 - p.x(), 0.0, p.x() - x1}),
                      std::max({y0 - p.y(), 0.0, p.y() - y1}));
  }
};

Rect leafletRect() {
  const nlohmann::json scene = leafletSceneJson();
  const nlohmann::json& shape = scene["bodies"][0]["shape"];
  return {shape["min"][0], shape["min"][1], shape["max"][0], shape["max"][1]};
}

TEST(DensityOffsets, FadeForFluidThatNoLongerSeesABodyAndStayBesideIt) {
  World w = leafletScene();
  const ParticleSet& ps = w.ps;
  const Real two_h = 2 * w.disc.h;
  const Rect leaflet = leafletRect();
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
    const Real d = leaflet.distance(ps.x[i]);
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
