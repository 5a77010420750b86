// The mitralsph command line: run a scene, check a scene, print the defaults.
#include <omp.h>

#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stop_token>
#include <string>

#include "mitralsph/scene/scene_json.hpp"
#include "mitralsph/sim/simulation.hpp"

using namespace mitralsph;

namespace {

constexpr const char* kUsage =
    "usage:\n"
    "  mitralsph run SCENE.json -o OUT.h5 [--threads N] [--checkpoint FILE] [--resume]\n"
    "  mitralsph check SCENE.json\n"
    "  mitralsph defaults\n";

std::stop_source g_stop;
extern "C" void onSignal(int) {
  g_stop.request_stop();
}

nlohmann::json readJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error(path + " is not valid JSON: " + e.what());
  }
}

void printProblems(const SceneError& e) {
  std::cerr << "invalid scene:\n";
  for (const auto& p : e.problems())
    std::cerr << "  " << (p.pointer.empty() ? "/" : p.pointer) << ": " << p.message << " ["
              << p.rule << "]\n";
}

class ConsoleObserver : public RunObserver {
 public:
  void onProgress(const Progress& p) override {
    std::fprintf(stderr, "\rt = %.5g / %.5g s  step %ld  %.1f steps/s  ETA %.0f s   ", p.sim_time,
                 p.end_time, p.step, p.steps_per_s, p.eta_s);
    std::fflush(stderr);
  }
};

int run(int argc, char** argv) {
  std::string scene_path, out = "out.h5", checkpoint;
  int threads = 0;
  bool resume = false;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw std::runtime_error(a + " needs a value");
      return argv[++i];
    };
    if (a == "-o" || a == "--output")
      out = next();
    else if (a == "--threads")
      threads = std::stoi(next());
    else if (a == "--checkpoint")
      checkpoint = next();
    else if (a == "--resume")
      resume = true;
    else if (scene_path.empty())
      scene_path = a;
    else
      throw std::runtime_error("unexpected argument " + a);
  }
  if (scene_path.empty()) throw std::runtime_error("no scene file given");
  const Scene scene = loadScene(readJson(scene_path));
  if (const auto dir = std::filesystem::path(out).parent_path(); !dir.empty())
    std::filesystem::create_directories(dir);
  RunOptions opt;
  opt.output = out;
  opt.threads = threads;
  opt.checkpoint = checkpoint;
  std::unique_ptr<Simulation> sim =
      resume ? Simulation::resume(scene, opt) : std::make_unique<Simulation>(scene, opt);
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  ConsoleObserver obs;
  const RunSummary s = sim->run({}, g_stop.get_token(), obs);
  std::fprintf(stderr, "\n");
  std::printf("%ld particles, %ld steps, t = %.6g s, %.2f s wall, %.3g particle-steps/s\n",
              s.particles, s.steps, s.sim_time, s.wall_s, s.particle_steps_per_s);
  switch (s.outcome) {
    case RunSummary::Outcome::finished:
      return 0;
    case RunSummary::Outcome::cancelled:
      std::fprintf(stderr, "stopped by signal%s\n",
                   checkpoint.empty() ? "" : "; checkpoint written, continue with --resume");
      return 130;
    case RunSummary::Outcome::wall_time_exceeded:
      return 3;
    case RunSummary::Outcome::diverged:
      std::fprintf(stderr, "unstable run: %s\n", s.diagnosis->toJson().dump(2).c_str());
      return 4;
  }
  return 1;
}

int check(int argc, char** argv) {
  if (argc < 3) throw std::runtime_error("no scene file given");
  const Scene scene = loadScene(readJson(argv[2]));
  const SceneEstimate e = estimateScene(scene);
  nlohmann::json out;
  out["scene"] = scene.source;
  out["estimate"] = {{"particles", e.particles},         {"fluid_particles", e.fluid_particles},
                     {"memory_bytes", e.memory_bytes},   {"smoothing_length", e.h},
                     {"first_time_step", e.dt_estimate}, {"steps_estimate", e.steps_estimate}};
  out["runnable"] = true;
  try {
    checkRunnable(scene);
  } catch (const SceneError& e) {
    out["runnable"] = false;
    for (const auto& p : e.problems()) out["not_runnable"].push_back(p.toJson());
  }
  std::cout << out.dump(2) << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  const std::string cmd = argv[1];
  try {
    if (cmd == "run") return run(argc, argv);
    if (cmd == "check") return check(argc, argv);
    if (cmd == "defaults") {
      std::cout << defaultSceneJson().dump(2) << "\n";
      return 0;
    }
    if (cmd == "--help" || cmd == "-h" || cmd == "help") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    std::fputs(kUsage, stderr);
    return 2;
  } catch (const SceneError& e) {
    printProblems(e);
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mitralsph: %s\n", e.what());
    return 1;
  }
}
