// The lattice bound refuses a scene with a tiny dx before any particle is built, and lets
// the examples through to their exact estimate.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>

#include "jobs/errors.hpp"
#include "jobs/scene_size_guard.hpp"
#include "mitralsph/scene/scene_json.hpp"
#include "mitralsph/sim/simulation.hpp"

namespace mitralsph::server::jobs {
namespace {

TEST(SceneSizeGuard, RefusesATinyDxAtOnce) {
  const Scene scene =
      loadScene({{"bodies", nlohmann::json::array()}, {"resolution", {{"dx", 1e-7}}}});
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_GT(latticeParticleBound(scene), 1e11);
  try {
    refuseHugeLattice(scene, 4096, "/scene");
    FAIL() << "dx = 1e-7 must be refused";
  } catch (const ServiceError& e) {
    EXPECT_EQ(e.kind(), ErrorKind::over_memory_cap);
    ASSERT_FALSE(e.problems().empty());
    EXPECT_EQ(e.problems()[0].pointer, "/scene/resolution/dx");
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 0.1);
}

TEST(SceneSizeGuard, BoundsTheExactCountOfTheExamples) {
  for (const char* name :
       {"default", "paper-geometry", "poiseuille", "channel-no-leaflet", "womersley"}) {
    std::ifstream in(std::string(MITRALSPH_SOURCE_DIR) + "/api/examples/" + name + ".json");
    ASSERT_TRUE(in) << name;
    const Scene scene = loadScene(nlohmann::json::parse(in));
    const double bound = latticeParticleBound(scene);
    const auto exact = estimateScene(scene).particles;
    EXPECT_GE(bound, static_cast<double>(exact)) << name;
    EXPECT_LT(bound, 2.0 * static_cast<double>(exact) + 2000) << name;  // not over-refusing
    EXPECT_NO_THROW(refuseHugeLattice(scene, 4096, "/scene")) << name;
  }
}

}  // namespace
}  // namespace mitralsph::server::jobs
