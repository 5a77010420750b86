#include "jobs/job.hpp"

namespace mitralsph::server::jobs {

std::string_view toString(JobStatus s) {
  switch (s) {
    case JobStatus::queued:
      return "queued";
    case JobStatus::running:
      return "running";
    case JobStatus::succeeded:
      return "succeeded";
    case JobStatus::failed:
      return "failed";
    case JobStatus::cancelled:
      return "cancelled";
  }
  return "failed";
}

std::optional<JobStatus> parseJobStatus(std::string_view s) {
  for (auto v : {JobStatus::queued, JobStatus::running, JobStatus::succeeded, JobStatus::failed,
                 JobStatus::cancelled})
    if (toString(v) == s) return v;
  return std::nullopt;
}

bool isFinal(JobStatus s) {
  return s == JobStatus::succeeded || s == JobStatus::failed || s == JobStatus::cancelled;
}

bool canTransition(JobStatus from, JobStatus to) {
  using S = JobStatus;
  switch (from) {
    case S::queued:
      return to == S::running || to == S::cancelled || to == S::failed;
    case S::running:
      return to == S::succeeded || to == S::failed || to == S::cancelled || to == S::queued;
    case S::succeeded:
    case S::failed:
    case S::cancelled:
      return false;
  }
  return false;
}

nlohmann::json JobLimits::toJson() const {
  nlohmann::json j = nlohmann::json::object();
  if (wall_time_s > 0) j["wall_time_s"] = wall_time_s;
  if (memory_mb > 0) j["memory_mb"] = memory_mb;
  return j;
}

}  // namespace mitralsph::server::jobs
