// fluid.initial_velocity and method.scheme "wcsph": validation with pointer and rule, the
// Taylor-Green field itself, and checkRunnable's rule for WCSPH with an elastic body (an explicit
// sound speed).
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>

#include "mitralsph/scene/scene_json.hpp"
#include "mitralsph/sim/simulation.hpp"

namespace mitralsph {
namespace {

using nlohmann::json;

const char* kPeriodicBox = R"({
  "bodies": [],
  "domain": {"length": 1.0, "height": 1.0, "left": {"type": "periodic"},
             "right": {"type": "periodic"}, "bottom": {"type": "periodic"},
             "top": {"type": "periodic"}},
  "resolution": {"dx": 0.05},
  "fluid": {"initial_velocity": {"type": "taylor_green", "amplitude": 2.0}}})";

bool hasProblem(const std::vector<SceneProblem>& ps, const std::string& pointer,
                const std::string& rule) {
  for (const auto& p : ps)
    if (p.pointer == pointer && p.rule == rule) return true;
  return false;
}

TEST(SceneInitialVelocity, TaylorGreenOnAPeriodicSquareIsValidAndExact) {
  const Scene s = loadScene(json::parse(kPeriodicBox));
  ASSERT_TRUE(s.fluid);
  const InitialVelocity& iv = s.fluid->initial_velocity;
  EXPECT_EQ(iv.type, InitialVelocity::Type::taylor_green);
  EXPECT_DOUBLE_EQ(iv.maxSpeed(), 2.0);
  // u = -U cos(2 pi x) sin(2 pi y), v = U sin(2 pi x) cos(2 pi y) at (1/8, 1/4) and (1/4, 0).
  const Vec2 a = iv.at({0.125, 0.25}, s.domain), b = iv.at({0.25, 0.0}, s.domain);
  EXPECT_NEAR(a.x(), -2.0 * std::cos(std::numbers::pi / 4), 1e-12);
  EXPECT_NEAR(a.y(), 0.0, 1e-12);
  EXPECT_NEAR(b.x(), 0.0, 1e-12);
  EXPECT_NEAR(b.y(), 2.0, 1e-12);
}

TEST(SceneInitialVelocity, TaylorGreenNeedsAllSidesPeriodicAndASquare) {
  json j = json::parse(kPeriodicBox);
  j["domain"]["top"] = {{"type", "wall"}};
  j["domain"]["bottom"] = {{"type", "wall"}};
  j["domain"]["height"] = 0.5;
  const auto ps = validateScene(fillScene(j));
  EXPECT_TRUE(hasProblem(ps, "/fluid/initial_velocity/type", "needs_periodic_box"));
  EXPECT_TRUE(hasProblem(ps, "/fluid/initial_velocity/type", "needs_square_box"));
}

TEST(SceneInitialVelocity, UniformNeedsAValueAndUnknownTypesAreRefused) {
  json j = json::parse(kPeriodicBox);
  j["fluid"]["initial_velocity"] = {{"type", "uniform"}};
  EXPECT_TRUE(hasProblem(validateScene(fillScene(j)), "/fluid/initial_velocity/value", "required"));
  j["fluid"]["initial_velocity"] = {{"type", "uniform"}, {"value", {0.5, -0.25}}};
  const Scene s = loadScene(j);
  EXPECT_EQ(s.fluid->initial_velocity.at({0.3, 0.7}, s.domain), Vec2(0.5, -0.25));
  j["fluid"]["initial_velocity"] = {{"type", "vortex"}};
  EXPECT_TRUE(hasProblem(validateScene(fillScene(j)), "/fluid/initial_velocity/type", "enum"));
}

TEST(SceneWcsph, SchemeAndItsParametersAreReadAndChecked) {
  json j = json::parse(kPeriodicBox);
  j["method"] = {{"scheme", "wcsph"}, {"sound_speed", 25.0}, {"density_diffusion", 0.05}};
  const Scene s = loadScene(j);
  EXPECT_EQ(s.method.scheme, Method::Scheme::wcsph);
  EXPECT_DOUBLE_EQ(s.method.sound_speed, 25.0);
  EXPECT_DOUBLE_EQ(s.method.density_diffusion, 0.05);
  j["method"] = {{"scheme", "wcsph"}, {"sound_speed", -1.0}, {"density_diffusion", 2.0}};
  const auto ps = validateScene(fillScene(j));
  EXPECT_TRUE(hasProblem(ps, "/method/sound_speed", "minimum"));
  EXPECT_TRUE(hasProblem(ps, "/method/density_diffusion", "maximum"));
}

TEST(SceneWcsph, ElasticBodyInFluidNeedsAnExplicitSoundSpeed) {
  // The default scene (the paper's leaflet in the channel) with the WCSPH scheme: its default
  // c0 (10 x the inlet's 0.1 m/s) is refused with a pointer to the field; with one it runs.
  const Scene s = loadScene(json::parse(R"({"method": {"scheme": "wcsph"}})"));
  try {
    checkRunnable(s);
    FAIL() << "checkRunnable accepted WCSPH with an elastic body and no sound speed";
  } catch (const SceneError& e) {
    EXPECT_TRUE(hasProblem(e.problems(), "/method/sound_speed", "required"));
    EXPECT_EQ(e.problems().size(), 1u);
  }
  EXPECT_NO_THROW(checkRunnable(
      loadScene(json::parse(R"({"method": {"scheme": "wcsph", "sound_speed": 20}})"))));
}

}  // namespace
}  // namespace mitralsph
