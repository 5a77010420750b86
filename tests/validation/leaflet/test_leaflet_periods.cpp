// The paper's case at test resolution for three periods of the pulse. Before the open sides were
// reworked for the reversing flow (the inlet's sponge layer and the buffers' shifting along
// their side: open_boundary.hpp) the second period stopped at t = 1.642 s, at the outlet,
// where the fluid converted into the buffer had slid past the rows beside it and came back in
// pairs; with that mended, at 1.64-1.69 s at the inlet, where a vortex of the reversed jet
// slid along it (2026-12-22/24). The third period then stopped at 2.494 s as a particle came
// in through the outlet 17% dense, pushed clear within 15 steps once the density check gave
// the exchange layer its own limit (stability_checks.hpp). The periods must run, with no fluid
// particle crossing the leaflet, the leaflet's swing repeating from period to period and the
// flow rate through the channel following the prescribed inflow as the fluid is
// incompressible.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "mitralsph/io/result_series.hpp"
#include "mitralsph/io/result_writer.hpp"
#include "validation/channel_run.hpp"

namespace mitralsph::validation {
namespace {

TEST(LeafletPeriods, ThreePeriodsRunAndRepeatTheLeafletsSwing) {
  const double T = 1.0, interval = 0.05;
  nlohmann::json s = {{"resolution", {{"dx", 1e-3}}},
                      {"time", {{"end", 3 * T}, {"output_interval", interval}}}};
  s["bodies"] = defaultSceneJson()["bodies"];
  s["bodies"][0]["dx"] = 2.5e-4;  // 2 solid particles across (the test resolution)
  const Scene scene = loadScene(s);
  const FileRun run(scene, "leaflet_periods");
  const RunSummary& sum = run.summary;
  std::printf(
      "[leaflet periods] %ld steps, %ld particles, %.1f s wall, %ld crossings; the exchange "
      "layer's density at most %.1f%% off rho0\n",
      sum.steps, sum.particles, sum.wall_s, run.sim->leafletCrossings(),
      100 * run.sim->exchangeDensityPeak());
  ASSERT_EQ(sum.outcome, RunSummary::Outcome::finished)
      << (sum.diagnosis ? sum.diagnosis->toJson().dump(2) : std::string("no diagnosis"));
  EXPECT_EQ(run.sim->leafletCrossings(), 0);
  // Each frame carries the exchange layer's peak density error so far (result_writer.hpp).
  const auto frames = listFrames(run.out);
  ASSERT_FALSE(frames.empty());
  EXPECT_EQ(frames.front().exchange_density_peak, 0);
  EXPECT_DOUBLE_EQ(frames.back().exchange_density_peak, run.sim->exchangeDensityPeak());

  const auto t = readResultSeries(run.out, "bodies/leaflet/time");
  const auto tip = readResultSeries(run.out, "bodies/leaflet/tip");
  const auto q = readResultSeries(run.out, "probes/mid_channel/flow_rate");
  ASSERT_TRUE(t && tip && q);
  ASSERT_EQ(tip->rows(), t->rows());
  ASSERT_EQ(q->rows(), t->rows());
  // Per period: the tip's farthest excursions downstream and upstream of where it started,
  // and the mid-channel flow rate's largest and rms difference from the prescribed inflow,
  // in % of the peak inflow.
  const double H = scene.domain.height, peak = 0.1 * H, x0 = tip->values[0];
  const std::size_t per = static_cast<std::size_t>(std::lround(T / interval));
  constexpr int kPeriods = 3;
  double down[kPeriods] = {}, up[kPeriods] = {}, worst[kPeriods] = {}, rms[kPeriods] = {};
  for (int k = 0; k < kPeriods; ++k) {
    int n = 0;
    for (std::size_t r = k * per + 1; r <= (k + 1) * per && r < t->rows(); ++r) {
      down[k] = std::max(down[k], tip->values[2 * r] - x0);
      up[k] = std::max(up[k], x0 - tip->values[2 * r]);
      const double inflow = scene.domain.left.velocity.scalarAt(t->values[r]) * H;
      const double e = std::abs(q->values[r] - inflow) / peak;
      worst[k] = std::max(worst[k], e);
      rms[k] += e * e, ++n;
    }
    rms[k] = std::sqrt(rms[k] / n);
    std::printf(
        "[leaflet periods] period %d: tip %+.2f / %+.2f mm; mid-channel flow rate off the "
        "inflow at most %.2f%%, rms %.2f%% of the peak\n",
        k + 1, 1e3 * down[k], -1e3 * up[k], 100 * worst[k], 100 * rms[k]);
  }
  // The second period starts from the first's end state (not from rest), yet it swings the
  // leaflet as far: at CFL 0.18-0.22 the first period's tip reaches +12.72-12.85 / -12.51-12.68
  // mm, the second's within 1.2% of it, the third's within 0.4-3.4% / 0.4-1.7% of the second's
  // (2026-12-24). 5% allows a period's other starting state, not a drift.
  for (int k = 1; k < kPeriods; ++k) {
    EXPECT_NEAR(down[k], down[k - 1], 0.05 * down[k - 1]) << "period " << k + 1;
    EXPECT_NEAR(up[k], up[k - 1], 0.05 * up[k - 1]) << "period " << k + 1;
  }
  EXPECT_GT(down[0], 0.01) << "the leaflet did not open";
  EXPECT_GT(up[0], 0.01) << "the leaflet did not fold back in the reversed flow";
  // Incompressible fluid and solid: what enters leaves. At CFL 0.18-0.22 the first period's
  // flow rate is within 2.7-4.9% of the peak (rms 1.5-1.8%; the solver before, at CFL 0.2:
  // 5.1%, rms 1.8%), the second's within 3.7-5.8% (rms 1.7-2.7%), the third's within
  // 2.8-4.6% (rms 1.4-2.3%) (measured 2026-12-24); the aim is the 1% of the channel without
  // the leaflet. The bound guards what it holds.
  EXPECT_LT(rms[1], 0.035);
  EXPECT_LT(rms[2], 0.035);
}

}  // namespace
}  // namespace mitralsph::validation
