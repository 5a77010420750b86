// The paper's case at test resolution (fluid 1 mm, leaflet 0.25 mm) over the leaflet test's
// window (0.12 s) with a shorter fluid step: the coupled run must still finish, with no
// crossing, and the tip's trajectory must hold still as the step shrinks (the solid is
// sub-stepped inside each fluid step, so a shorter fluid step also means fewer sub-steps per
// fluid step). Until the difference-form gradient took the neighbours' Shepard mean pressure
// as its reference beside the leaflet (fluid_operators.cpp), CFL 0.02 blew up at t = 0.113 s
// and was 20% off CFL 0.05's trajectory at 0.11 s (measured 2026-12-21 with the solver of
// 0480f6f).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "mitralsph/io/result_series.hpp"
#include "validation/channel_run.hpp"

namespace mitralsph::validation {
namespace {

struct Track {
  std::vector<double> tip;  // (x, y) per output, row-major
  long steps = 0, substeps = 0, crossings = 0;
  bool finished = false;
};

Track runAt(double cfl, const char* name) {
  nlohmann::json s = {{"resolution", {{"dx", 1e-3}}},
                      {"time", {{"end", 0.12}, {"output_interval", 0.01}, {"cfl", cfl}}}};
  s["bodies"] = defaultSceneJson()["bodies"];
  s["bodies"][0]["dx"] = 2.5e-4;
  const FileRun run(loadScene(s), name);
  Track t;
  t.finished = run.summary.outcome == RunSummary::Outcome::finished;
  EXPECT_TRUE(t.finished) << name << ": "
                          << (run.summary.diagnosis ? run.summary.diagnosis->toJson().dump(2)
                                                    : "no diagnosis");
  if (const auto tip = readResultSeries(run.out, "bodies/leaflet/tip")) t.tip = tip->values;
  t.steps = run.summary.steps;
  t.substeps = run.sim->solidSubsteps();
  t.crossings = run.sim->leafletCrossings();
  std::printf(
      "[leaflet step] CFL %g: %ld fluid steps, %ld solid sub-steps, %ld crossings, "
      "%.1f s wall\n",
      cfl, t.steps, t.substeps, t.crossings, run.summary.wall_s);
  return t;
}

// The largest distance between two tip trajectories over the outputs, relative to the
// reference's largest displacement.
double trajectoryGap(const Track& a, const Track& ref) {
  double gap = 0, reach = 0;
  for (std::size_t k = 0; 2 * k + 1 < ref.tip.size() && 2 * k + 1 < a.tip.size(); ++k) {
    gap = std::max(
        gap, std::hypot(a.tip[2 * k] - ref.tip[2 * k], a.tip[2 * k + 1] - ref.tip[2 * k + 1]));
    reach =
        std::max(reach, std::hypot(ref.tip[2 * k] - ref.tip[0], ref.tip[2 * k + 1] - ref.tip[1]));
  }
  return reach > 0 ? gap / reach : 1;
}

TEST(LeafletTimeStep, ShorterFluidStepsRunAndTheTipHoldsStill) {
  const Track coarse = runAt(0.2, "leaflet_cfl02");  // the default CFL
  const Track mid = runAt(0.05, "leaflet_cfl005");
  const Track fine = runAt(0.02, "leaflet_cfl002");
  ASSERT_TRUE(coarse.finished && mid.finished && fine.finished);
  ASSERT_EQ(fine.tip.size(), coarse.tip.size());  // 13 outputs each
  for (const Track* t : {&coarse, &mid, &fine}) EXPECT_EQ(t->crossings, 0);
  EXPECT_GT(fine.steps, 5 * coarse.steps);
  const double gap_coarse = trajectoryGap(coarse, fine), gap_mid = trajectoryGap(mid, fine);
  std::printf(
      "[leaflet step] tip trajectory off CFL 0.02's by %.2f%% at CFL 0.2, %.2f%% at CFL "
      "0.05 (of its largest displacement; the tip moved %.2f mm by t = 0.12 s)\n",
      100 * gap_coarse, 100 * gap_mid,
      1e3 * std::hypot(fine.tip[fine.tip.size() - 2] - fine.tip[0], fine.tip.back() - fine.tip[1]));
  // Measured 1.48% and 0.68% (2026-12-21). The bound is the time step's share of the error
  // kept below the resolution's: the convergence ladder puts this resolution's trajectory
  // 7.0% (RMS) off the 5-across run's; 3% is well inside it and far below the 20% of before.
  EXPECT_LT(gap_coarse, 0.03);
  EXPECT_LT(gap_mid, 0.03);
}

}  // namespace
}  // namespace mitralsph::validation
