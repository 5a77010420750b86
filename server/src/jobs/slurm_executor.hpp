#pragma once
// Sends each job to a Slurm cluster as one batch job that runs `mitralsph run` on a compute
// node, in the job's folder under a data folder that the head node and the nodes share. The
// server stays the only writer of its store: it learns what happens on the nodes by polling
// squeue (sacct once Slurm has forgotten a job) and by tailing each run's event log
// (events.ndjson); frames are read from per-frame files while the node writes the result.
//
// A job stays queued in the store while Slurm holds it PENDING and turns running when Slurm
// runs it. Jobs are submitted with --requeue and the solver command resumes from the job's
// checkpoint whenever one exists, so a node failure, a preemption or an administrator's
// `scontrol requeue` continues the run instead of restarting it. A restart of the server
// finds its Slurm jobs again by their names (mitralsph-<job id>), so nothing is submitted
// twice and jobs that ended while it was down get their end.
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "jobs/executor.hpp"
#include "jobs/slurm_run_log.hpp"
#include "jobs/slurm_state.hpp"

namespace mitralsph::server::jobs {

struct SlurmSettings {
  std::string partition;           // --partition (empty: the cluster's default)
  std::string account;             // --account
  std::vector<std::string> extra;  // more sbatch options, one argument each
  int max_running = 0;             // jobs of this server in Slurm at once (0: no cap)
  int cpus_per_task = 1;           // --cpus-per-task, also the solver's threads
  double checkpoint_interval_s = 60;
  double poll_s = 2;             // squeue and the event logs this often
  std::filesystem::path solver;  // the mitralsph binary, as the nodes see it
  std::filesystem::path script;  // the batch script: runs its arguments
  std::string squeue = "squeue", sbatch = "sbatch", sacct = "sacct", scancel = "scancel";
};

// The sbatch argv for one job (no shell ever parses it): options from the settings, then the
// script and the solver command. Job ids are hex and paths are the server's, so no scene
// field reaches it.
std::vector<std::string> sbatchCommand(const SlurmSettings& s, const JobTicket& t,
                                       const std::filesystem::path& scene,
                                       const std::filesystem::path& run_log,
                                       const std::filesystem::path& frames);

class SlurmExecutor : public Executor {
 public:
  explicit SlurmExecutor(SlurmSettings settings);
  ~SlurmExecutor() override;
  void start(JobLifecycle& lifecycle) override;
  void notifyQueued() override;
  bool cancel(const std::string& id) override;
  // Stops watching; the Slurm jobs run on, and the next start picks them up.
  void shutdown() override;

 private:
  struct Tracked {
    std::string slurm_id;
    std::optional<RunLogTail> log;
    std::optional<nlohmann::json> run_end;  // the current attempt's end record
    SlurmPhase phase = SlurmPhase::pending;
    std::optional<std::chrono::steady_clock::time_point> ended_since, missing_since;
    bool catching_up = false;  // adopted after a restart: the log was read before
    long known_frames = 0;
    bool cancel_sent = false;
    int starts = 0;              // start records read: a second one is a new attempt
    bool requeue_noted = false;  // the store already went running -> queued for it
  };

  void pollLoop(std::stop_token stop);
  void pollOnce();
  void readLog(ActiveJob& job, Tracked& t);
  void finish(const ActiveJob& job, Tracked& t, const SlurmJobState& s);
  bool submit(const ActiveJob& job);
  std::optional<SlurmJobState> askSacct(const std::string& job_id);

  SlurmSettings settings_;
  JobLifecycle* lifecycle_ = nullptr;
  std::mutex mutex_;  // tracked_, wake_
  std::condition_variable_any wake_;
  bool work_hint_ = false;
  bool first_poll_ = true;
  std::map<std::string, Tracked> tracked_;
  std::jthread thread_;
};

}  // namespace mitralsph::server::jobs
