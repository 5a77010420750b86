// The time step's limits (sim/time_step.hpp), and the reference step over which the
// projection corrects a density error: the same limits at the default CFL number 0.2, so a
// shorter step (a smaller `time.cfl`) corrects a smaller share of the error per step.
#include <gtest/gtest.h>

#include "mitralsph/scene/scene_json.hpp"
#include "mitralsph/sim/particle_builder.hpp"
#include "mitralsph/sim/time_step.hpp"
#include "mitralsph/sim/world.hpp"

namespace mitralsph {
namespace {

// The paper's channel without its leaflet at 1 mm: the inlet's peak, 0.1 m/s, bounds the
// speed (the fluid starts at rest), and the CFL limit binds (viscous: 0.125 h^2 / nu = 56 ms).
World channel(double cfl) {
  const Scene scene =
      loadScene(nlohmann::json{{"resolution", {{"dx", 1e-3}}},
                               {"bodies", nlohmann::json::array()},
                               {"time", {{"cfl", cfl}, {"end", 0.01}, {"output_interval", 0.01}}}});
  return World(scene, buildParticles(scene));
}

TEST(TimeStep, TheReferenceStepIsTheLimitsAtTheDefaultCfl) {
  const World slow = channel(0.05), fast = channel(0.5);
  const Real h = slow.disc.h, u = 0.1;
  EXPECT_DOUBLE_EQ(speedBound(slow), u);
  const TimeStepLimits l = stableTimeStep(slow);
  EXPECT_EQ(l.binding, "cfl");
  EXPECT_NEAR(l.dt, 0.05 * h / u, 1e-15);
  // Whatever the scene's CFL number, the reference is 0.2 h / u_max.
  EXPECT_NEAR(referenceTimeStep(slow), kReferenceCfl * h / u, 1e-15);
  EXPECT_NEAR(referenceTimeStep(fast), kReferenceCfl * h / u, 1e-15);
  EXPECT_NEAR(stableTimeStep(fast).dt, 0.5 * h / u, 1e-15);
}

}  // namespace
}  // namespace mitralsph
