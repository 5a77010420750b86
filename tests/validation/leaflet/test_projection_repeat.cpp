// The projection applied again to the field it produced (IsphScheme::reproject, positions
// held): an exact projection would change nothing, the SPH one (its Laplacian is not the
// divergence of its gradient) changes a little, and that change must shrink from one repeat
// to the next, or the mode it grows in is amplified once per fluid step of a run. Checked on
// the paper's channel without the leaflet, with the leaflet's velocity held (a moving wall
// to the projection) and with the leaflet corrected too, as a run does. The last grew 1.09x
// per repeat while an elastic row's continuity counted the fluid's pairs as well
// (computeDensityRate; tests/bench/projection_check.cpp).
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "mitralsph/scene/scene_json.hpp"
#include "mitralsph/schemes/isph_scheme.hpp"
#include "mitralsph/sim/particle_builder.hpp"
#include "mitralsph/sim/time_step.hpp"
#include "mitralsph/sim/world.hpp"
#include "validation/channel_run.hpp"

namespace mitralsph::validation {
namespace {

// The change's growth per repeat over repeats 10..20, after 20 fluid steps at the test
// resolution (fluid 1 mm, leaflet 0.25 mm).
double growthPerRepeat(bool leaflet, bool hold_solid) {
  omp_set_num_threads(testThreads());  // (what Simulation does with RunOptions::threads)
  nlohmann::json s = {{"resolution", {{"dx", 1e-3}}}};
  s["bodies"] = nlohmann::json::array();
  if (leaflet) {
    s["bodies"] = defaultSceneJson()["bodies"];
    s["bodies"][0]["dx"] = 2.5e-4;
  }
  const Scene scene = loadScene(s);
  World w(scene, buildParticles(scene));
  IsphScheme isph(w);
  for (int k = 0; k < 20; ++k) {
    const StepReport r = isph.step(w, stableTimeStep(w).dt, false);
    EXPECT_TRUE(r.pressure.converged);
  }
  const Real dt = stableTimeStep(w).dt;
  std::vector<double> change;
  for (int r = 0; r <= 20; ++r) change.push_back(isph.reproject(w, dt, !hold_solid).change);
  const double g = std::pow(change[20] / change[10], 0.1);
  std::printf("[projection] %s: change %.3g after one repeat, %.3g after 20: %.4f per repeat\n",
              !leaflet     ? "channel without the leaflet"
              : hold_solid ? "leaflet held"
                           : "leaflet corrected too",
              change[1], change[20], g);
  return g;
}

TEST(Projection, RepeatedItShrinksWhatItChangesInTheFluid) {
  EXPECT_LT(growthPerRepeat(false, false), 1.0);
  EXPECT_LT(growthPerRepeat(true, true), 1.0);
  EXPECT_LT(growthPerRepeat(true, false), 1.0);
}

}  // namespace
}  // namespace mitralsph::validation
