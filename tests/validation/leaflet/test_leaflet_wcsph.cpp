// The paper's case at test resolution with the weakly compressible scheme (method.scheme
// "wcsph"): the leaflet's solid takes the fluid's pressure through a wall-like interface and its
// own bulk response K = rho c0^2 in its sub-steps (schemes/wcsph_scheme.hpp). Its answer must
// approach the incompressible one (ISPH, the same scene) as the artificial sound speed c0 grows,
// with no fluid particle crossing the leaflet and the fluid's density within 1% of its rest.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "mitralsph/io/result_series.hpp"
#include "validation/channel_run.hpp"

namespace mitralsph::validation {
namespace {

// Fluid 1 mm, leaflet 0.25 mm, to t = 0.06 s (the start of the opening), as test_leaflet.cpp.
nlohmann::json scene(double sound_speed) {
  nlohmann::json s = {{"resolution", {{"dx", 1e-3}}},
                      {"time", {{"end", 0.06}, {"output_interval", 0.01}}}};
  s["bodies"] = defaultSceneJson()["bodies"];
  s["bodies"][0]["dx"] = 2.5e-4;
  if (sound_speed > 0) s["method"] = {{"scheme", "wcsph"}, {"sound_speed", sound_speed}};
  return s;
}

struct Opening {
  double tip_dx = 0;         // the tip's downstream displacement at the end (m)
  double worst_density = 0;  // max |rho / rho0 - 1| of a fluid particle over the frames
  long crossings = 0, steps = 0, substeps = 0;
};

Opening open(double sound_speed, const char* name) {
  const Scene s = loadScene(scene(sound_speed));
  const FileRun run(s, name);
  EXPECT_EQ(run.summary.outcome, RunSummary::Outcome::finished)
      << name << ": "
      << (run.summary.diagnosis ? run.summary.diagnosis->toJson().dump(2) : "no diagnosis");
  Opening o;
  const auto tip = readResultSeries(run.out, "bodies/leaflet/tip");
  EXPECT_TRUE(tip && tip->rows() > 1);
  if (tip && tip->rows() > 1) o.tip_dx = tip->values[2 * (tip->rows() - 1)] - tip->values[0];
  const double rho0 = s.fluid->density;
  for (const FrameInfo& f : run.frames.frames) {
    const FrameArrays fa = readFrame(run.out, f.index, {"density", "kind"});
    for (std::size_t i = 0; i < fa.kind.size(); ++i)
      if (fa.kind[i] == static_cast<std::int32_t>(Kind::fluid))
        o.worst_density = std::max(o.worst_density, std::abs(fa.density[i] / rho0 - 1));
  }
  o.crossings = run.sim->leafletCrossings();
  o.steps = run.summary.steps;
  o.substeps = run.sim->solidSubsteps();
  std::printf(
      "[leaflet wcsph] %s: tip +%.3f mm at t = 0.06 s, fluid density within %.2f%%, %ld "
      "steps, %ld solid sub-steps, %ld crossings, %.1f s wall\n",
      name, 1e3 * o.tip_dx, 100 * o.worst_density, o.steps, o.substeps, o.crossings,
      run.summary.wall_s);
  return o;
}

TEST(LeafletWcsph, OpensTowardsTheIncompressibleAnswerAsTheSoundSpeedGrows) {
  const Opening isph = open(0, "leaflet_isph");
  const Opening c10 = open(10, "leaflet_wcsph_c10");
  const Opening c20 = open(20, "leaflet_wcsph_c20");
  for (const Opening* o : {&c10, &c20}) {
    EXPECT_EQ(o->crossings, 0);
    EXPECT_LT(o->worst_density, 0.01);  // measured 0.28% / 0.07% (2026-12-21)
    EXPECT_GT(o->tip_dx, 5e-4) << "the leaflet did not open";
    EXPECT_GT(o->substeps, o->steps) << "the solid should be sub-stepped";
  }
  // K = rho c0^2 and the fluid's compressibility vanish as c0 grows: the gap to ISPH's tip
  // shrinks (measured 1.58 mm at 10 m/s, 1.00 at 20, 0.48 at 40: about 1 / c0).
  const double gap10 = std::abs(c10.tip_dx - isph.tip_dx),
               gap20 = std::abs(c20.tip_dx - isph.tip_dx);
  std::printf("[leaflet wcsph] tip gap to ISPH (+%.3f mm): %.3f mm at c0 = 10 m/s, %.3f at 20\n",
              1e3 * isph.tip_dx, 1e3 * gap10, 1e3 * gap20);
  EXPECT_LT(gap20, 0.8 * gap10);
}

}  // namespace
}  // namespace mitralsph::validation
