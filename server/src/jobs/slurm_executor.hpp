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
//
// The jobs of a study go to Slurm together, as one job array (slurm_array.hpp) whose tasks are
// tracked, cancelled and requeued one by one like single jobs. --slurm-max-running K caps the
// jobs Slurm may run at once: a single job counts while Slurm holds it, an array counts as its
// task limit (at most the slots free when it was submitted, so the sum never passes K).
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
#include "jobs/slurm_sbatch.hpp"
#include "jobs/slurm_state.hpp"

namespace mitralsph::server::jobs {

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
    std::string slurm_id;     // "123", or "123_4" for task 4 of array 123
    std::string array_token;  // its array's, for an array task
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
  // Submits the jobs (one study's, same limits) as one array; returns the slots it takes.
  int submitArray(const std::vector<ActiveJob>& jobs, int limit);
  std::optional<SlurmJobState> askSacct(const std::string& job_id);
  std::optional<SlurmJobState> askSacctTask(const std::string& slurm_id, const std::string& job_id);
  // Loads the list of each array token that squeue names and this server wrote.
  void learnArrays(const std::set<std::string>& tokens);
  // Removes the lists of arrays that neither Slurm nor a tracked job refers to any more.
  void forgetArrays(const std::set<std::string>& tokens_in_slurm);
  int slotsInUse() const;  // with mutex_ held

  SlurmSettings settings_;
  JobLifecycle* lifecycle_ = nullptr;
  std::mutex mutex_;  // tracked_, wake_
  std::condition_variable_any wake_;
  bool work_hint_ = false;
  bool first_poll_ = true;
  std::map<std::string, Tracked> tracked_;
  ArrayTasks arrays_;                        // token -> job id per task (poll thread only)
  std::map<std::string, int> array_limits_;  // token -> its task limit, where known
  std::jthread thread_;
};

}  // namespace mitralsph::server::jobs
