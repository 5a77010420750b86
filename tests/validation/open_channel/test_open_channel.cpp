// The paper's channel without the leaflet ("bodies": []) for a full period of the reversing
// sine inlet u = 0.1 sin(2 pi t / T): the buffers must neither lose nor pile up particles
// (fluid count within 1%), the run must stay stable through the reversal, and the flow rate
// through a mid-channel section must match the inlet's within 1% of the peak inflow at every
// output (issue 2; printed at every output).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>

#include "validation/channel_run.hpp"

namespace mitralsph::validation {
namespace {

TEST(OpenChannel, ReversingSineInletKeepsParticleCountAndRunsAFullPeriod) {
  const double dx = 1e-3;  // 20 particles across the 2 cm half channel (test resolution)
  const nlohmann::json scene_json = {
      {"bodies", nlohmann::json::array()},
      {"domain", {{"length", 0.15}}},  // the paper's channel (the default's is 0.19 m)
      {"resolution", {{"dx", dx}}},
      {"time", {{"end", 1.0}, {"output_interval", 0.02}}},
  };
  const Scene scene = loadScene(scene_json);
  const FileRun run(scene, "open_channel");
  const RunSummary& sum = run.summary;
  const FrameCollector& obs = run.frames;
  const std::filesystem::path& out = run.out;
  std::printf("[open channel] %ld steps, %ld particles, %.1f s wall, %.3g particle-steps/s\n",
              sum.steps, sum.particles, sum.wall_s, sum.particle_steps_per_s);
  ASSERT_EQ(sum.outcome, RunSummary::Outcome::finished)
      << (sum.diagnosis ? sum.diagnosis->toJson().dump(2) : std::string("no diagnosis"));

  const double L = scene.domain.length, H = scene.domain.height;
  const double A = 0.1, T = 1.0, rho0 = scene.fluid->density;
  const double peak = A * H;  // peak inlet flow rate per unit depth (m^2/s)
  const double slab = 0.01;   // section average over a 1 cm slab around x = L/2
  long n0 = -1;
  double worst_count = 0, worst_flux = 0;
  for (const FrameInfo& f : obs.frames) {
    const FrameArrays fa = readFrame(out, f.index, {"position", "velocity", "density", "kind"});
    // Flow rate = height times the volume-weighted mean of u over the slab's particles
    // (V = m / rho); dividing by the particles' volume rather than the slab's keeps the count of
    // particles that happen to sit in the slab out of the measurement.
    long n = 0;
    double uv = 0, vol = 0;
    for (std::size_t i = 0; i < fa.kind.size(); ++i) {
      if (fa.kind[i] != static_cast<std::int32_t>(Kind::fluid)) continue;
      ++n;
      if (std::abs(fa.position[2 * i] - L / 2) >= slab / 2) continue;
      const double V = rho0 * dx * dx / fa.density[i];
      uv += fa.velocity[2 * i] * V;
      vol += V;
    }
    const double q = H * uv / vol;
    if (n0 < 0) n0 = n;
    const double q_in = A * std::sin(2 * std::numbers::pi * fa.info.time / T) * H;
    const double count_err = std::abs(double(n - n0)) / n0;
    const double flux_err = std::abs(q - q_in) / peak;
    worst_count = std::max(worst_count, count_err);
    worst_flux = std::max(worst_flux, flux_err);
    std::printf(
        "  t = %.2f s  fluid %ld (%+.2f%%)  Q_mid = %+.4e  Q_in = %+.4e m^2/s  "
        "|dQ|/Q_peak = %.3f\n",
        fa.info.time, n, 100.0 * (n - n0) / n0, q, q_in, flux_err);
    EXPECT_LT(count_err, 0.01) << "fluid count drifted at t = " << fa.info.time;
    EXPECT_LT(flux_err, 0.01) << "mid-channel flow rate off the inlet's at t = " << fa.info.time;
  }
  std::printf(
      "[open channel] max fluid-count change %.3f%%, max flux mismatch %.2f%% of peak "
      "(bound 1%%)\n",
      100 * worst_count, 100 * worst_flux);
}

}  // namespace
}  // namespace mitralsph::validation
