#pragma once
// The job: a long-running operation with a status, progress and, once stopped, an error or a
// result. Its state machine lives in one function, canTransition().
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mitralsph::server::jobs {

enum class JobStatus { queued, running, succeeded, failed, cancelled };

std::string_view toString(JobStatus s);
std::optional<JobStatus> parseJobStatus(std::string_view s);
bool isFinal(JobStatus s);

// The one place that allows or refuses a status change:
//   queued -> running | cancelled | failed
//   running -> succeeded | failed | cancelled | queued (interrupted: shutdown or crash)
// Final states never change.
bool canTransition(JobStatus from, JobStatus to);

struct JobLimits {
  double wall_time_s = 0;  // 0: none
  double memory_mb = 0;    // 0: the server's cap only
  nlohmann::json toJson() const;
};

struct JobProgress {
  double fraction = 0;
  double sim_time = 0;
  long step = 0;
  double steps_per_s = 0;
  std::optional<double> eta_s;
};

struct Job {
  long seq = 0;  // submission order (internal; pages are cut on it)
  std::string id;
  std::string tenant;
  JobStatus status = JobStatus::queued;
  JobProgress progress;
  int priority = 0;
  std::vector<std::string> tags;
  JobLimits limits;
  nlohmann::json scene;  // filled in (defaults merged)
  double end_time = 0;
  long particles = 0;
  double memory_bytes = 0;
  std::string created_at, started_at, finished_at;  // RFC 3339, "" when not yet
  nlohmann::json error;                             // a problem object, or null
  bool cancel_requested = false;
  int attempts = 0;
  double wall_s = 0;  // run time used by earlier attempts
  long frames = 0;
  long version = 0;  // bumps on every change (the ETag)
  // Where an external scheduler runs it (not part of the API): the scheduler's job id ("" when
  // none) and the task index within a job array (nullopt when not an array task).
  std::string scheduler_job_id;
  std::optional<int> scheduler_task;
};

struct JobEvent {
  long id = 0;
  std::string job_id;
  std::string type;  // progress | snapshot | status
  nlohmann::json data;
};

struct FrameRecord {
  int index = 0;
  double time = 0;
  long step = 0;
};

struct JobFilter {
  std::optional<JobStatus> status;
  std::optional<std::string> tag;
  std::string tenant;
};

}  // namespace mitralsph::server::jobs
