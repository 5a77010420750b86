// The paper's case (Table I) at test resolution, for the first part of the opening phase: the
// leaflet (elastic, incompressible, in the fluid's projection, sub-stepped) must open
// downstream while the inlet flow is positive, no fluid particle may cross it, the clamp must
// hold, the volume of fluid and solid must stay within 0.5% of the channel's, the flow rate
// downstream of it must stay near the inflow's, and it must move with the flow from the start.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "mitralsph/io/result_series.hpp"
#include "mitralsph/sim/particle_builder.hpp"
#include "validation/channel_run.hpp"

namespace mitralsph::validation {
namespace {

// Fluid 1 mm (20 across the half channel), leaflet 0.25 mm (2 particles across its 0.5 mm:
// the test resolution; the default scene has 4).
constexpr double kSolidDx = 2.5e-4;

nlohmann::json leafletScene(double end, double output_interval) {
  nlohmann::json s = {{"resolution", {{"dx", 1e-3}}},
                      {"time", {{"end", end}, {"output_interval", output_interval}}}};
  s["bodies"] = defaultSceneJson()["bodies"];
  s["bodies"][0]["dx"] = kSolidDx;
  return s;
}

struct BodyFrame {
  double time = 0;
  std::map<std::int64_t, std::array<double, 2>> solid;  // id -> position
  double volume = 0;  // sum of m / rho over fluid and solid inside the channel (m^2)
};

TEST(Leaflet, OpensDownstreamWhileTheClampHoldsAndTheVolumeIsKept) {
  const double end = 0.12, interval = 0.01;
  const Scene scene = loadScene(leafletScene(end, interval));
  const FileRun run(scene, "leaflet");
  const Simulation& sim = *run.sim;
  const RunSummary& sum = run.summary;
  const FrameCollector& obs = run.frames;
  const std::filesystem::path& out = run.out;
  std::printf(
      "[leaflet] %ld steps, %ld solid sub-steps, %ld particles, %.1f s wall, "
      "%ld crossings, %ld fluid particles put back out of the leaflet\n",
      sum.steps, sim.solidSubsteps(), sum.particles, sum.wall_s, sim.leafletCrossings(),
      sim.leafletPutBack());
  ASSERT_EQ(sum.outcome, RunSummary::Outcome::finished)
      << (sum.diagnosis ? sum.diagnosis->toJson().dump(2) : std::string("no diagnosis"));
  // No fluid particle ends a step across the leaflet. The projection alone let 12 through in
  // the first 0.06 s at this resolution (2 solid particles across; measured 2026-12-21 with
  // method.no_penetration false); the contact guard (leaflet_guard.hpp) puts back those the
  // step left inside the leaflet or behind it, and the count of the side flips after it is
  // independent of it (sideOfSurfaces on the moved particles).
  EXPECT_EQ(sim.leafletCrossings(), 0);
  // The result file keeps both counts with every frame (api/hdf5-layout.md).
  const std::vector<FrameSummary> listed = listFrames(out);
  ASSERT_FALSE(listed.empty());
  EXPECT_EQ(listed.front().leaflet_crossings, 0);
  EXPECT_EQ(listed.front().leaflet_put_back, 0);
  EXPECT_EQ(listed.back().leaflet_crossings, sim.leafletCrossings());
  EXPECT_EQ(listed.back().leaflet_put_back, sim.leafletPutBack());
  EXPECT_GT(listed.back().leaflet_put_back, 0) << "the guard never acted: is it on?";
  EXPECT_GT(sim.solidSubsteps(), 10 * sum.steps) << "the solid should be sub-stepped";

  const double L = scene.domain.length, H = scene.domain.height;
  const Body& leaflet = scene.bodies[0];
  const double fluid_mass = discretise(scene).mass;
  const double solid_mass = leaflet.material->density * kSolidDx * kSolidDx;
  std::vector<BodyFrame> frames;
  for (const FrameInfo& f : obs.frames) {
    const FrameArrays fa = readFrame(out, f.index, {"position", "kind", "id", "density"});
    BodyFrame bf;
    bf.time = fa.info.time;
    for (std::size_t i = 0; i < fa.kind.size(); ++i) {
      const double x = fa.position[2 * i], y = fa.position[2 * i + 1];
      const auto k = static_cast<Kind>(fa.kind[i]);
      if (k == Kind::elastic) bf.solid[fa.id[i]] = {x, y};
      // Each particle's volume counts with the share of its cell [x - dx/2, x + dx/2] that
      // lies in the channel, so particles entering and leaving do not make it jump.
      const double d = k == Kind::elastic ? kSolidDx : 1e-3;
      const double share =
          std::clamp((std::min(x + d / 2, L) - std::max(x - d / 2, 0.0)) / d, 0.0, 1.0);
      if (k == Kind::fluid || k == Kind::elastic)
        bf.volume += share * (k == Kind::elastic ? solid_mass : fluid_mass) / fa.density[i];
    }
    frames.push_back(std::move(bf));
  }
  ASSERT_GE(frames.size(), 3u);

  // Volume of fluid and solid in the channel against its area L H.
  double worst_volume = 0;
  for (const BodyFrame& bf : frames) {
    const double err = std::abs(bf.volume / (L * H) - 1);
    worst_volume = std::max(worst_volume, err);
    std::printf("[leaflet] t = %.3f s  volume error %.3f%%\n", bf.time, 100 * err);
  }
  EXPECT_LT(worst_volume, 0.005);

  // The clamp holds: every particle inside the clamp at t = 0 is where it started.
  const auto& first = frames.front().solid;
  double clamp_drift = 0;
  for (const BodyFrame& bf : frames)
    for (const auto& [id, p0] : first)
      if (leaflet.clamp->contains(Vec2(p0[0], p0[1])))
        clamp_drift = std::max(clamp_drift,
                               std::hypot(bf.solid.at(id)[0] - p0[0], bf.solid.at(id)[1] - p0[1]));
  std::printf("[leaflet] clamp drift %.3g m\n", clamp_drift);
  EXPECT_LT(clamp_drift, 1e-12);

  // The tip: the particle farthest from the clamp at t = 0 (the top of the leaflet).
  std::int64_t tip = first.begin()->first;
  for (const auto& [id, p0] : first)
    if (p0[1] > first.at(tip)[1]) tip = id;
  double prev = first.at(tip)[0];
  for (const BodyFrame& bf : frames) {
    const auto& p = bf.solid.at(tip);
    std::printf("[leaflet] t = %.3f s  tip (%.5f, %.5f) m  inlet %.4f m/s\n", bf.time, p[0], p[1],
                scene.domain.left.velocity.scalarAt(bf.time));
    EXPECT_GE(p[0], prev - 1e-5) << "the tip moved upstream at t = " << bf.time;
    prev = p[0];
  }
  EXPECT_GT(prev - first.at(tip)[0], 1e-3) << "the leaflet did not open";

  // The flow rate through the section 4.5 cm downstream of the leaflet (the default scene's
  // mid_channel probe) should be the inflow's: the fluid and the leaflet are incompressible,
  // so what enters leaves. Against the peak inflow rate (0.1 m/s over the half channel). The
  // aim is the channel without the leaflet's 1% (OpenChannel: 0.94%); this solver is not
  // there, and the bound guards what it holds: 2.07% at t = 0.03 s (2.45% before the inlet's
  // sponge and the buffers' shifting, 2026-12-24), 0.4-1.6% after it
  // (measured 2026-12-21, with the density error's mean kept in the source: isph_scheme.cpp).
  // Before that the fluid's volume drifted and the error grew in time: 7.1% at t = 0.10-0.12 s
  // (5.6% with a particle's own pressure as the difference form's
  // reference beside the leaflet, which let small steps grow a mode behind it; 5.55% before
  // the elastic rows' own continuity). With the own-pressure reference: a strip average of the
  // particles' velocity at the section agreed with the probe to 0.3% of the peak (the
  // velocity field carries it); without shifting it was 3.4% at most, without XSPH 5.7%,
  // without both 4.8%. While the pressure equation's source mean was removed over
  // the fluid's rows alone it was 10.8% at t = 0.1 s (and 69% over the default period).
  const auto tq = readResultSeries(out, "probes/mid_channel/time");
  const auto q = readResultSeries(out, "probes/mid_channel/flow_rate");
  ASSERT_TRUE(tq && q);
  ASSERT_EQ(q->rows(), tq->rows());
  const double peak = 0.1 * H;
  double worst_rate = 0;
  for (std::size_t k = 0; k < q->rows(); ++k) {
    const double t = tq->values[k];
    const double inflow = scene.domain.left.velocity.scalarAt(t) * H;
    const double err = (q->values[k] - inflow) / peak;
    std::printf(
        "[leaflet] t = %.3f s  mid-channel flow rate %.4e m^2/s, inflow %.4e: %+.2f%% "
        "of the peak\n",
        t, q->values[k], inflow, 100 * err);
    worst_rate = std::max(worst_rate, std::abs(err));
  }
  EXPECT_LT(worst_rate, 0.035);
}

// The leaflet moves with the flow it is in from the first step. It nearly closes the channel
// (19 of 20 mm), so its mean velocity times its length is about the inflow rate (less what
// passes over the tip, more where the fluid next to it lags it: leaflet_guard.hpp). The
// summation density where
// its lattice meets the fluid's is off by up to 2.5% at t = 0, an error of the discretisation;
// while the density-invariant source corrected it as if it were a compression, the leaflet
// ran at 7x the flow at t = 1 ms and 2.5x at 5 ms (measured 2026-12-21); corrected from the
// density at t = 0 (SolidState::density_offset) it runs at 1.1-1.3x.
TEST(Leaflet, MovesWithTheFlowFromTheStart) {
  const Scene scene = loadScene(leafletScene(0.005, 0.001));
  const FileRun run(scene, "leaflet_start");
  ASSERT_EQ(run.summary.outcome, RunSummary::Outcome::finished);
  const FrameCollector& obs = run.frames;
  const std::filesystem::path& out = run.out;
  const double H = scene.domain.height;
  const Body& leaflet = scene.bodies[0];
  Vec2 lo, hi;
  leaflet.shape.bounds(lo, hi);
  const double length = hi.y() - lo.y();
  ASSERT_GE(obs.frames.size(), 5u);
  double worst = 0;
  for (const FrameInfo& f : obs.frames) {
    if (f.time <= 0) continue;
    const FrameArrays fa = readFrame(out, f.index, {"velocity", "kind"});
    double u = 0;
    long n = 0;
    for (std::size_t i = 0; i < fa.kind.size(); ++i)
      if (static_cast<Kind>(fa.kind[i]) == Kind::elastic) u += fa.velocity[2 * i], ++n;
    ASSERT_GT(n, 0);
    const double ratio = u / n * length / (scene.domain.left.velocity.scalarAt(f.time) * H);
    std::printf("[leaflet start] t = %.3f s  leaflet flow %.3g of the inflow\n", f.time, ratio);
    worst = std::max(worst, ratio);
  }
  EXPECT_LT(worst, 1.5);
  EXPECT_GT(worst, 0.5) << "the leaflet does not move with the flow at all";
}

// A leaflet 16x as dense as the fluid (a parameter study's far end; the same geometry and
// stiffness) at CFL 0.05 to 0.06 s: it opens, more slowly than Table I's, with no fluid
// particle crossing it. While the pressure equation weighed a fluid-body pair by the mean of
// the two densities, (rho_a + rho_b)^2 / 4 (the paper's Eq. 13), and not as the projection's
// gradient then corrects it, V_b / rho_a (pair_weights.hpp), this run blew up at t = 0.014 s
// (step 30), and the 8x one at t = 0.058 s (measured 2026-12-24). At CFL 0.2 both still stop
// (t = 0.033 / 0.057 s: the fluid beside the leaflet's downstream face compressed by 10%;
// tests/bench/README.md, coupling_stability.py).
TEST(Leaflet, ADenseLeafletOpensWithoutCrossings) {
  nlohmann::json s = leafletScene(0.06, 0.01);
  s["bodies"][0]["material"]["density"] = 16 * s["bodies"][0]["material"]["density"].get<double>();
  s["time"]["cfl"] = 0.05;
  const Scene scene = loadScene(s);
  const FileRun run(scene, "leaflet_dense");
  const RunSummary& sum = run.summary;
  ASSERT_EQ(sum.outcome, RunSummary::Outcome::finished)
      << (sum.diagnosis ? sum.diagnosis->toJson().dump(2) : std::string("no diagnosis"));
  EXPECT_EQ(run.sim->leafletCrossings(), 0);
  // The tip's x at each output (/bodies/leaflet/tip: the particle farthest from the clamp).
  const auto tip = readResultSeries(run.out, "bodies/leaflet/tip");
  ASSERT_TRUE(tip && tip->rows() >= 2);
  const double x0 = tip->values[0], x = tip->values[2 * (tip->rows() - 1)];
  for (std::size_t r = 0; r < tip->rows(); ++r)
    std::printf("[dense leaflet] output %zu: tip %.4f mm downstream of where it started\n", r,
                1e3 * (tip->values[2 * r] - x0));
  EXPECT_GT(x - x0, 5e-4) << "the dense leaflet did not open";
}

}  // namespace
}  // namespace mitralsph::validation
