#include "jobs/simulation_run.hpp"

#include <chrono>
#include <cstdio>
#include <system_error>

#include "jobs/run_problems.hpp"
#include "mitralsph/scene/scene_json.hpp"

namespace mitralsph::server::jobs {

namespace {

class LifecycleObserver : public RunObserver {
 public:
  LifecycleObserver(JobLifecycle& l, const std::string& id) : lifecycle_(l), id_(id) {}
  void onProgress(const Progress& p) override { lifecycle_.reportProgress(id_, p); }
  void onFrame(const FrameInfo& f) override { lifecycle_.reportFrame(id_, f); }

 private:
  JobLifecycle& lifecycle_;
  const std::string& id_;
};

// The solver's I/O reports errno text; these mean the data folder, not the scene, is at fault.
bool isStorageFailure(const std::string& what) {
  for (const char* s : {"No space left on device", "Disk quota exceeded", "Read-only file system",
                        "Permission denied"})
    if (what.find(s) != std::string::npos) return true;
  return false;
}

RunReport failed(nlohmann::json problem, double wall_s) {
  RunReport r;
  r.end = RunReport::End::failed;
  r.error = std::move(problem);
  r.wall_s = wall_s;
  return r;
}

}  // namespace

RunReport runSimulation(const JobTicket& t, const LocalRunSettings& settings, std::stop_token stop,
                        JobLifecycle& lifecycle) {
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  std::error_code ec;
  std::filesystem::create_directories(t.folder, ec);
  if (ec)
    return failed(
        storageProblem("cannot create the job folder " + t.folder.string() + ": " + ec.message()),
        0);
  try {
    // The stored scene is already filled in; merging it on the defaults again (loadScene)
    // would bring back what it lacks on purpose, such as the fluid of a solid-only scene.
    if (auto problems = validateScene(t.scene); !problems.empty()) throw SceneError(problems);
    const Scene scene = sceneFromJson(t.scene);
    RunOptions options;
    options.output = t.result;
    options.threads = settings.threads_per_job;
    options.checkpoint = t.checkpoint;
    options.checkpoint_interval_s = settings.checkpoint_interval_s;

    std::unique_ptr<Simulation> sim;
    if (t.resume) {
      try {
        sim = Simulation::resume(scene, options);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "job %s: cannot resume (%s); starting over\n", t.id.c_str(), e.what());
      }
    }
    if (!sim) {
      std::filesystem::remove(t.checkpoint, ec);
      sim = std::make_unique<Simulation>(scene, options);
    }

    RunLimits limits;
    if (t.limits.wall_time_s > 0) {
      limits.wall_time_s = t.limits.wall_time_s - t.wall_s_used;
      if (limits.wall_time_s <= 0)
        return failed(wallTimeProblem(t.limits.wall_time_s, t.wall_s_used), 0);
    }
    LifecycleObserver observer(lifecycle, t.id);
    const RunSummary summary = sim->run(limits, stop, observer);
    sim.reset();  // closes the result file before anyone downloads it

    RunReport report;
    report.wall_s = elapsed();
    switch (summary.outcome) {
      case RunSummary::Outcome::finished:
        report.end = RunReport::End::succeeded;
        break;
      case RunSummary::Outcome::cancelled:
        report.end = RunReport::End::cancelled;
        break;
      case RunSummary::Outcome::diverged:
        report.end = RunReport::End::failed;
        report.error = summary.diagnosis ? divergedProblem(*summary.diagnosis)
                                         : runErrorProblem("the run became unstable");
        break;
      case RunSummary::Outcome::wall_time_exceeded:
        report.end = RunReport::End::failed;
        report.error = wallTimeProblem(t.limits.wall_time_s, t.wall_s_used + report.wall_s);
        break;
    }
    return report;
  } catch (const SceneError& e) {
    return failed(sceneRefusedProblem(e), elapsed());
  } catch (const std::exception& e) {
    const std::string what = e.what();
    if (isStorageFailure(what)) return failed(storageProblem(what), elapsed());
    return failed(runErrorProblem(what), elapsed());
  } catch (...) {
    return failed(runErrorProblem("unknown error"), elapsed());
  }
}

}  // namespace mitralsph::server::jobs
