// The density check after each step (sim/stability_checks.hpp): |rho / rho0 - 1| <= 0.1 in
// the fluid, 0.2 in the exchange layer within 2h of an open side, where a particle that came
// in from the buffer a fraction of a spacing from another starts dense and is pushed clear.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "mitralsph/scene/scene_json.hpp"
#include "mitralsph/sim/particle_builder.hpp"
#include "mitralsph/sim/stability_checks.hpp"
#include "mitralsph/sim/world.hpp"

namespace mitralsph {
namespace {

// The paper's channel without its leaflet at 1 mm: inlet on the left, outlet on the right.
World channel() {
  const Scene scene =
      loadScene(nlohmann::json{{"resolution", {{"dx", 1e-3}}},
                               {"bodies", nlohmann::json::array()},
                               {"time", {{"end", 0.01}, {"output_interval", 0.01}}}});
  return World(scene, buildParticles(scene));
}

// The fluid particle nearest to p.
Index nearestFluid(const World& w, const Vec2& p) {
  Index best = -1;
  for (Index i = 0; i < w.ps.n_real; ++i)
    if (w.ps.kind[i] == Kind::fluid &&
        (best < 0 || (w.ps.x[i] - p).norm() < (w.ps.x[best] - p).norm()))
      best = i;
  return best;
}

TEST(StabilityChecks, TheExchangeLayerIsTwoSmoothingLengthsInsideEachOpenSide) {
  const World w = channel();
  const StabilityLimits lim = stabilityLimits(w, 1e-3);
  const Real L = w.scene.domain.length, h = w.disc.h;
  EXPECT_DOUBLE_EQ(lim.exchange_layer, 2 * h);
  EXPECT_DOUBLE_EQ(lim.max_exchange_density_error, 2 * lim.max_density_error);
  EXPECT_TRUE(inExchangeLayer(w, Vec2(0.5 * h, 0.01), lim.exchange_layer));       // by the inlet
  EXPECT_TRUE(inExchangeLayer(w, Vec2(L - 1.9 * h, 0.01), lim.exchange_layer));   // the outlet
  EXPECT_FALSE(inExchangeLayer(w, Vec2(L - 2.1 * h, 0.01), lim.exchange_layer));  // inside
  EXPECT_FALSE(inExchangeLayer(w, Vec2(0.5 * L, 0.01), lim.exchange_layer));
  EXPECT_FALSE(inExchangeLayer(w, Vec2(L + 0.5 * h, 0.01), lim.exchange_layer));  // the buffer
}

TEST(StabilityChecks, AParticleByTheOutletMayBeDenserThanOneInsideUpToItsOwnLimit) {
  const Real L = 0.19;
  for (const Real excess : {0.15, 0.25}) {
    World w = channel();
    ASSERT_DOUBLE_EQ(w.scene.domain.length, L);
    const StabilityLimits lim = stabilityLimits(w, 1e-3);
    EXPECT_FALSE(checkStability(w, 1e-3, lim)) << "the channel at rest passes";
    const Index at_outlet = nearestFluid(w, Vec2(L - 0.5e-3, 0.01));
    ASSERT_TRUE(inExchangeLayer(w, w.ps.x[at_outlet], lim.exchange_layer));
    w.ps.rho[at_outlet] = (1 + excess) * w.disc.rho0;
    EXPECT_NEAR(exchangeLayerDensityError(w, lim.exchange_layer), excess, 1e-12);
    const auto d = checkStability(w, 1e-3, lim);
    std::printf("[stability] %.0f%% dense at x = %.4f m, by the outlet: %s\n", 100 * excess,
                w.ps.x[at_outlet].x(), d ? d->reason.c_str() : "passes");
    if (excess < lim.max_exchange_density_error) {
      EXPECT_FALSE(d);
    } else {
      ASSERT_TRUE(d);
      EXPECT_EQ(d->reason, "density_drift");
      ASSERT_FALSE(d->particles.empty());
      EXPECT_EQ(d->particles.front().id, w.ps.id[at_outlet]);
      EXPECT_NE(d->limit.find("of an open side"), std::string::npos) << d->limit;
    }
  }
  // The same 15% in the middle of the channel stops the run.
  World w = channel();
  const StabilityLimits lim = stabilityLimits(w, 1e-3);
  const Index inside = nearestFluid(w, Vec2(0.5 * L, 0.01));
  w.ps.rho[inside] = 1.15 * w.disc.rho0;
  EXPECT_DOUBLE_EQ(exchangeLayerDensityError(w, lim.exchange_layer), 0);
  const auto d = checkStability(w, 1e-3, lim);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->reason, "density_drift");
  EXPECT_EQ(d->particles.front().id, w.ps.id[inside]);
}

TEST(StabilityChecks, AChannelWithoutOpenSidesHasNoExchangeLayer) {
  // The Poiseuille example: periodic left and right.
  std::ifstream in(std::filesystem::path(MITRALSPH_SOURCE_DIR) / "api" / "examples" /
                   "poiseuille.json");
  ASSERT_TRUE(in);
  const Scene scene = loadScene(nlohmann::json::parse(in));
  World w(scene, buildParticles(scene));
  const StabilityLimits lim = stabilityLimits(w, 1e-3);
  EXPECT_EQ(lim.exchange_layer, 0);
  const Index i =
      nearestFluid(w, Vec2(scene.domain.length - 0.5 * w.disc.dx, 0.5 * scene.domain.height));
  w.ps.rho[i] = 1.15 * w.disc.rho0;
  const auto d = checkStability(w, 1e-3, lim);
  ASSERT_TRUE(d) << "15% dense by a periodic side stops the run";
  EXPECT_EQ(d->reason, "density_drift");
}

}  // namespace
}  // namespace mitralsph
