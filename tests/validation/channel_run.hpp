#pragma once
// Runs a channel scene through the solver's public door (loadScene, Simulation::run with an
// observer) and reads its frames back from the result file, as a user of the output would.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <stop_token>
#include <string>
#include <vector>

#include "mitralsph/io/result_writer.hpp"
#include "mitralsph/particles/particle_kind.hpp"
#include "mitralsph/scene/scene_json.hpp"
#include "mitralsph/sim/simulation.hpp"

namespace mitralsph::validation {

// The fluid particles of one output frame.
struct FluidFrame {
  double time = 0;
  std::vector<double> x, y, u, v;
};

struct ChannelRun {
  RunSummary summary;
  std::vector<FluidFrame> frames;  // by frame index
  double wall_s = 0;
};

class FrameCollector : public RunObserver {
 public:
  void onFrame(const FrameInfo& f) override { frames.push_back(f); }
  std::vector<FrameInfo> frames;
};

// A periodic channel [0, 10 dx] x [0, height] between no-slip walls, dx = height / across.
inline nlohmann::json periodicChannel(double height, int across, double density, double viscosity,
                                      const nlohmann::json& body_force, double end,
                                      double output_interval) {
  const double dx = height / across;
  return {
      {"fluid", {{"density", density}, {"viscosity", viscosity}}},
      {"body_force", body_force},
      {"domain",
       {{"length", 10 * dx},
        {"height", height},
        {"left", {{"type", "periodic"}}},
        {"right", {{"type", "periodic"}}},
        {"bottom", {{"type", "wall"}, {"velocity", 0.0}}},
        {"top", {{"type", "wall"}, {"velocity", 0.0}}}}},
      {"bodies", nlohmann::json::array()},
      {"resolution", {{"dx", dx}}},
      {"time", {{"end", end}, {"output_interval", output_interval}}},
  };
}

// OpenMP threads for the validation runs: 1 unless MITRALSPH_TEST_THREADS says otherwise. These
// channels have ~500 particles, so a loop's work is microseconds and the threads' barriers
// dominate: on a 2-core machine shared with other work (ctest -j2, a build), 2 threads made the
// 40-across Poiseuille run 10x slower than 1 (5.7 s against 0.57 s).
inline int testThreads() {
  const char* s = std::getenv("MITRALSPH_TEST_THREADS");
  return s && std::atoi(s) > 0 ? std::atoi(s) : 1;
}

// A scene run through Simulation to a result file in the temp folder (named for `name` and
// this process), with the frames it announced; the file and its XDMF sidecar go with it.
struct FileRun {
  std::filesystem::path out;
  std::unique_ptr<Simulation> sim;
  RunSummary summary;
  FrameCollector frames;

  FileRun(const Scene& scene, const std::string& name)
      : out(std::filesystem::temp_directory_path() /
            ("mitralsph_" + name + "_" + std::to_string(::getpid()) + ".h5")) {
    RunOptions opt;
    opt.output = out;
    opt.threads = testThreads();
    sim = std::make_unique<Simulation>(scene, opt);
    summary = sim->run({}, std::stop_token{}, frames);
  }
  ~FileRun() {
    sim.reset();  // closes the file
    std::error_code ec;
    std::filesystem::remove(out, ec);
    std::filesystem::remove(xdmfPathFor(out), ec);
  }
  FileRun(const FileRun&) = delete;
  FileRun& operator=(const FileRun&) = delete;
};

inline ChannelRun runChannel(const nlohmann::json& scene_json, const std::string& name) {
  ChannelRun run;
  {
    const FileRun file(loadScene(scene_json), "validation_" + name);
    run.summary = file.summary;
    run.wall_s = file.summary.wall_s;
    for (const FrameInfo& f : file.frames.frames) {
      const FrameArrays fa = readFrame(file.out, f.index, {"position", "velocity", "kind"});
      EXPECT_NEAR(fa.info.time, f.time, 1e-12) << "frame " << f.index;
      FluidFrame ff;
      ff.time = fa.info.time;
      for (std::size_t i = 0; i < fa.kind.size(); ++i) {
        if (fa.kind[i] != static_cast<std::int32_t>(Kind::fluid)) continue;
        ff.x.push_back(fa.position[2 * i]);
        ff.y.push_back(fa.position[2 * i + 1]);
        ff.u.push_back(fa.velocity[2 * i]);
        ff.v.push_back(fa.velocity[2 * i + 1]);
      }
      if (run.frames.size() <= static_cast<std::size_t>(f.index)) run.frames.resize(f.index + 1);
      run.frames[f.index] = std::move(ff);
    }
  }
  std::printf("[%s] %ld steps, %ld particles, %.2f s wall on %d thread(s), %.3g particle-steps/s\n",
              name.c_str(), run.summary.steps, run.summary.particles, run.wall_s, testThreads(),
              run.summary.particle_steps_per_s);
  return run;
}

// The frame at time t (frames are written at multiples of the output interval).
inline const FluidFrame& frameAt(const ChannelRun& run, double t) {
  for (const FluidFrame& f : run.frames)
    if (std::abs(f.time - t) < 1e-9) return f;
  ADD_FAILURE() << "no frame at t = " << t;
  static const FluidFrame empty;
  return empty;
}

}  // namespace mitralsph::validation
