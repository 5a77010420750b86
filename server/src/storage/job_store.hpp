#pragma once
// The job store: the only code that knows SQL. One SQLite file in WAL mode, one connection
// behind one mutex (one writer), prepared statements, BEGIN IMMEDIATE for every change.
// Each change and the event that announces it are written in the same transaction.
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "jobs/job.hpp"
#include "storage/sqlite.hpp"

namespace mitralsph::server::storage {

struct NewJob {
  std::string id;
  std::string tenant;
  int priority = 0;
  std::vector<std::string> tags;
  jobs::JobLimits limits;
  nlohmann::json scene;
  double end_time = 0;
  long particles = 0;
  double memory_bytes = 0;
  double particle_steps = 0;  // the scene's estimate, charged to the tenant's quota
};

struct IdempotencyKey {
  std::string key;
  std::string body_hash;
};

struct InsertOutcome {
  jobs::Job job;
  bool replayed = false;      // the key was known with the same body: the earlier job
  bool key_mismatch = false;  // the key was known with another body: nothing inserted
};

struct StatusChange {
  std::optional<nlohmann::json> error;  // set the job's error (null clears it)
  std::string reason;                   // for the history
  double add_wall_s = 0;                // run time of the attempt that ended
};

struct Change {
  jobs::Job job;
  jobs::JobEvent event;
};

struct JobPage {
  std::vector<jobs::Job> jobs;
  std::optional<long> next_before_seq;  // set when there are more
};

// A job the store shows queued or running, with the study that created it ("" when none).
struct ActiveRecord {
  jobs::Job job;
  std::string study_id;
};

struct QueueCounts {
  long queued = 0;
  long running = 0;
};

class JobStore {
 public:
  explicit JobStore(const std::filesystem::path& file);
  ~JobStore();

  InsertOutcome insert(const NewJob& job, const std::optional<IdempotencyKey>& key);
  std::optional<jobs::Job> get(const std::string& id);
  JobPage list(const jobs::JobFilter& filter, int page_size, std::optional<long> before_seq);

  // queued -> running for the job of highest priority, then earliest submission.
  std::optional<Change> claimNext();
  // Applies a status change when canTransition() allows it; nullopt when the job is gone or
  // the change is refused.
  std::optional<Change> transition(const std::string& id, jobs::JobStatus to,
                                   const StatusChange& change);
  std::optional<jobs::JobEvent> recordProgress(const std::string& id, const jobs::JobProgress& p);
  std::optional<jobs::JobEvent> recordFrame(const std::string& id, const jobs::FrameRecord& f);
  bool requestCancel(const std::string& id);
  void clearFrames(const std::string& id);
  // Every job queued or running, highest priority first, then earliest submission (for an
  // executor whose scheduler keeps the queue).
  std::vector<ActiveRecord> active();
  // Records the scheduler's id for the job's current run (task: its index in a job array).
  // Not a status change: no event, no new version.
  void setSchedulerId(const std::string& id, const std::string& scheduler_job_id,
                      std::optional<int> task);
  // At start: every job left running by a crash goes back to the queue.
  std::vector<Change> requeueInterrupted();
  bool remove(const std::string& id);

  std::vector<jobs::JobEvent> eventsAfter(const std::string& id, long after_id, int limit);
  std::vector<jobs::FrameRecord> frames(const std::string& id);
  QueueCounts counts();

 private:
  Statement& stmt(const std::string& sql);
  std::optional<jobs::Job> getLocked(const std::string& id);
  jobs::JobEvent appendEvent(const std::string& id, const std::string& type,
                             const nlohmann::json& data);
  std::optional<Change> transitionLocked(const std::string& id, jobs::JobStatus to,
                                         const StatusChange& change);

  std::mutex mutex_;
  std::unique_ptr<Database> db_;
  std::map<std::string, std::unique_ptr<Statement>> statements_;
};

}  // namespace mitralsph::server::storage
