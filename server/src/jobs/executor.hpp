#pragma once
// Where jobs run. The job service hands out work and takes reports through JobLifecycle; an
// Executor (local worker threads now, a cluster scheduler later) decides where the work runs.
// Neither the API nor the store knows which executor is in use.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "jobs/job.hpp"
#include "mitralsph/sim/simulation.hpp"

namespace mitralsph::server::jobs {

// One unit of work: a job that has just turned running.
struct JobTicket {
  std::string id;
  nlohmann::json scene;  // filled in
  JobLimits limits;
  double wall_s_used = 0;  // by earlier attempts
  std::filesystem::path folder, result, checkpoint;
  bool resume = false;  // a checkpoint and a result file from an earlier attempt exist
};

// A job the store shows queued or running, for an executor whose scheduler keeps the queue.
struct ActiveJob {
  JobTicket ticket;
  JobStatus status = JobStatus::queued;
  bool cancel_requested = false;
  long frames = 0;  // frame records so far
  // The study that created it ("" when none): a scheduler may run a study's jobs together.
  std::string study_id;
  // Queued as one of a batch (a study) that is still being created: an executor that submits
  // a study's jobs together waits for the rest.
  bool held = false;
  // The scheduler's id for its current run as last reported (reportSubmitted).
  std::string scheduler_job_id;
  std::optional<int> scheduler_task;
};

struct RunReport {
  enum class End { succeeded, failed, cancelled, interrupted };
  End end = End::failed;
  nlohmann::json error;  // a problem object when failed
  double wall_s = 0;     // run time of this attempt
};

// Implemented by the job service; called from executor threads.
class JobLifecycle {
 public:
  virtual ~JobLifecycle() = default;
  // Puts the jobs that the store shows running back in the queue (their runs died with an
  // earlier process); returns how many. An executor whose runs outlive the server (a cluster
  // scheduler) reconciles with its scheduler instead.
  virtual int requeueInterrupted() = 0;
  virtual std::optional<JobTicket> claimNext() = 0;
  virtual void reportProgress(const std::string& id, const Progress& p) = 0;
  virtual void reportFrame(const std::string& id, const FrameInfo& f) = 0;
  virtual void reportFinished(const std::string& id, const RunReport& r) = 0;

  // For an executor whose scheduler keeps its own queue (Slurm): a job stays queued in the
  // store while it waits there, so the executor lists the jobs instead of claiming one.
  virtual std::vector<ActiveJob> activeJobs() = 0;
  // The scheduler started the job's run: queued -> running.
  virtual void reportStarted(const std::string& id) = 0;
  // The run began afresh (no checkpoint to resume from): frames of earlier attempts go.
  virtual void reportFreshStart(const std::string& id) = 0;
  // The scheduler put a running job back in its queue (node failure, preemption, requeue):
  // running -> queued, without the job being handed out again.
  virtual void reportRequeued(const std::string& id, const std::string& reason) = 0;
  // The scheduler took the job under this id (task: its index in a job array); kept in the
  // store, so that a restarted server can ask the scheduler about it by id.
  virtual void reportSubmitted(const std::string& id, const std::string& scheduler_job_id,
                               std::optional<int> task) = 0;
};

class Executor {
 public:
  virtual ~Executor() = default;
  // Recovers the jobs an earlier server left running, then starts taking work.
  virtual void start(JobLifecycle& lifecycle) = 0;
  // A job was queued: look for work now.
  virtual void notifyQueued() = 0;
  // Stops a running job for good (it ends cancelled); false when it is not running here.
  virtual bool cancel(const std::string& id) = 0;
  // Stops every running job so that it can resume later (each checkpoints and ends
  // interrupted), and takes no more work. Returns when all have stopped.
  virtual void shutdown() = 0;
};

}  // namespace mitralsph::server::jobs
