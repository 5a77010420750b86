// The mitralsph command line: run a scene, check a scene, print the defaults.
#include <omp.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stop_token>
#include <string>

#include "mitralsph/io/frame_export.hpp"
#include "mitralsph/io/run_log.hpp"
#include "mitralsph/scene/scene_json.hpp"
#include "mitralsph/sim/simulation.hpp"

using namespace mitralsph;

namespace {

constexpr const char* kUsage =
    "usage:\n"
    "  mitralsph run SCENE.json -o OUT.h5 [--threads N] [--checkpoint FILE] [--resume]\n"
    "                [--resume-if-checkpoint] [--checkpoint-interval-s S]\n"
    "                [--events LOG.ndjson] [--frames DIR]\n"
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

// For a run whose watcher is another process (a server on a cluster's head node): records
// progress, frames and checkpoints in the run log, and each frame as a file of its own,
// because the result file is not safely readable elsewhere while it is written.
class RecordingObserver : public RunObserver {
 public:
  RecordingObserver(RunLog& log, std::filesystem::path result, std::filesystem::path frames)
      : log_(log), result_(std::move(result)), frames_(std::move(frames)) {}
  void onProgress(const Progress& p) override {
    log_.append({{"event", "progress"},
                 {"sim_time", p.sim_time},
                 {"end_time", p.end_time},
                 {"fraction", p.fraction},
                 {"step", p.step},
                 {"steps_per_s", p.steps_per_s},
                 {"eta_s", p.eta_s},
                 {"particles", p.particles}});
  }
  void onFrame(const FrameInfo& f) override {
    // The frame file first: a reader that sees the record finds the file.
    if (!frames_.empty()) exportFrame(result_, f.index, frameFilePath(frames_, f.index));
    log_.append({{"event", "frame"}, {"index", f.index}, {"time", f.time}, {"step", f.step}});
  }
  void onCheckpoint(const std::filesystem::path&) override {
    log_.append({{"event", "checkpoint"}});
  }

 private:
  RunLog& log_;
  std::filesystem::path result_, frames_;
};

const char* outcomeName(RunSummary::Outcome o) {
  switch (o) {
    case RunSummary::Outcome::finished:
      return "finished";
    case RunSummary::Outcome::cancelled:
      return "cancelled";
    case RunSummary::Outcome::diverged:
      return "diverged";
    case RunSummary::Outcome::wall_time_exceeded:
      return "wall_time_exceeded";
  }
  return "error";
}

std::string hostName() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "";
  return buf;
}

int run(int argc, char** argv) {
  std::string scene_path, out = "out.h5", checkpoint, events, frames;
  int threads = 0;
  double checkpoint_interval_s = 60;
  bool resume = false, resume_if_checkpoint = false;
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
    else if (a == "--checkpoint-interval-s")
      checkpoint_interval_s = std::stod(next());
    else if (a == "--resume")
      resume = true;
    else if (a == "--resume-if-checkpoint")
      resume_if_checkpoint = true;
    else if (a == "--events")
      events = next();
    else if (a == "--frames")
      frames = next();
    else if (scene_path.empty())
      scene_path = a;
    else
      throw std::runtime_error("unexpected argument " + a);
  }
  if (scene_path.empty()) throw std::runtime_error("no scene file given");
  if (checkpoint_interval_s <= 0) throw std::runtime_error("--checkpoint-interval-s must be > 0");
  std::unique_ptr<RunLog> log;
  if (!events.empty()) log = std::make_unique<RunLog>(events);
  // A run that cannot start still ends its log, so a watcher learns why without the job's
  // standard error.
  try {
    const Scene scene = loadScene(readJson(scene_path));
    if (const auto dir = std::filesystem::path(out).parent_path(); !dir.empty())
      std::filesystem::create_directories(dir);
    if (!frames.empty()) std::filesystem::create_directories(frames);
    RunOptions opt;
    opt.output = out;
    opt.threads = threads;
    opt.checkpoint = checkpoint;
    opt.checkpoint_interval_s = checkpoint_interval_s;
    // A requeued batch job runs the same command again: it continues where the last
    // checkpoint left off, or starts over when there is none (or it cannot be read).
    if (resume_if_checkpoint)
      resume = !checkpoint.empty() && std::filesystem::exists(checkpoint) &&
               std::filesystem::exists(out);
    std::unique_ptr<Simulation> sim;
    if (resume) {
      try {
        sim = Simulation::resume(scene, opt);
      } catch (const std::exception& e) {
        if (!resume_if_checkpoint) throw;
        std::fprintf(stderr, "mitralsph: cannot resume (%s); starting over\n", e.what());
        resume = false;
      }
    }
    if (!sim) sim = std::make_unique<Simulation>(scene, opt);
    if (log)
      log->append({{"event", "start"},
                   {"resumed", resume},
                   {"step", sim->step()},
                   {"time", sim->time()},
                   {"particles", sim->particleCount()},
                   {"host", hostName()}});
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    ConsoleObserver console;
    std::unique_ptr<RecordingObserver> recorder;
    if (log) recorder = std::make_unique<RecordingObserver>(*log, out, frames);
    RunObserver& obs = recorder ? static_cast<RunObserver&>(*recorder) : console;
    const RunSummary s = sim->run({}, g_stop.get_token(), obs);
    const long substeps = sim->solidSubsteps(), crossings = sim->leafletCrossings(),
               put_back = sim->leafletPutBack();
    const double exchange_peak = sim->exchangeDensityPeak();
    sim.reset();  // closes the result file before the end is announced
    if (log) {
      nlohmann::json end = {{"event", "end"},
                            {"outcome", outcomeName(s.outcome)},
                            {"steps", s.steps},
                            {"sim_time", s.sim_time},
                            {"wall_s", s.wall_s}};
      if (s.diagnosis) end["diagnosis"] = s.diagnosis->toJson();
      log->append(end);
    }
    if (!recorder) std::fprintf(stderr, "\n");
    std::printf("%ld particles, %ld steps, t = %.6g s, %.2f s wall, %.3g particle-steps/s\n",
                s.particles, s.steps, s.sim_time, s.wall_s, s.particle_steps_per_s);
    if (substeps > 0)
      std::printf(
          "elastic bodies: %ld solid sub-steps, %ld fluid particles crossed a body, %ld put "
          "back out of one\n",
          substeps, crossings, put_back);
    if (exchange_peak > 0)
      std::printf("open sides: fluid density within 2h of them at most %.1f%% off rho0\n",
                  100 * exchange_peak);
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
  } catch (const std::exception& e) {
    if (log) log->append({{"event", "end"}, {"outcome", "error"}, {"message", e.what()}});
    throw;
  }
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
