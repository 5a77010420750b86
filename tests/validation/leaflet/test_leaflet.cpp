// The paper's case (Table I) at test resolution, for the first part of the opening phase: the
// leaflet (elastic, incompressible, in the fluid's projection, sub-stepped) must open
// downstream while the inlet flow is positive, no fluid particle may cross it, the clamp must
// hold, and the volume of fluid and solid must stay within 0.5% of the channel's.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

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
  namespace fs = std::filesystem;
  const double end = 0.06, interval = 0.01;
  const Scene scene = loadScene(leafletScene(end, interval));
  const fs::path out =
      fs::temp_directory_path() / ("mitralsph_leaflet_" + std::to_string(::getpid()) + ".h5");
  RunOptions opt;
  opt.output = out;
  opt.threads = testThreads();
  Simulation sim(scene, opt);
  FrameCollector obs;
  const RunSummary sum = sim.run({}, std::stop_token{}, obs);
  std::printf(
      "[leaflet] %ld steps, %ld solid sub-steps, %ld particles, %.1f s wall, "
      "%ld crossings, %ld fluid particles put back out of the leaflet\n",
      sum.steps, sim.solidSubsteps(), sum.particles, sum.wall_s, sim.leafletCrossings(),
      sim.leafletPutBack());
  ASSERT_EQ(sum.outcome, RunSummary::Outcome::finished)
      << (sum.diagnosis ? sum.diagnosis->toJson().dump(2) : std::string("no diagnosis"));
  // No fluid particle ends a step across the leaflet. The projection alone let 12 through in
  // these 0.06 s at this resolution (2 solid particles across; measured 2026-12-21 with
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

  std::error_code ec;
  fs::remove(out, ec);
  fs::remove(xdmfPathFor(out), ec);
}

}  // namespace
}  // namespace mitralsph::validation
