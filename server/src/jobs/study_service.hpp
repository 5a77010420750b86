#pragma once
// Parameter studies: a grid (or list) of variants of one scene, run as ordinary jobs tagged
// with the study. The service validates every variant before it queues any, keeps the study's
// job list, and reports each job's status with its summary numbers once it has succeeded.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "jobs/job.hpp"
#include "jobs/job_service.hpp"
#include "storage/study_store.hpp"

namespace mitralsph::server::jobs {

struct StudyJobView {
  int position = 0;
  std::string job_id;
  nlohmann::json assignment;  // pointer -> value
  std::optional<Job> job;     // absent when the job was deleted on its own
  nlohmann::json summary;     // null until the job has succeeded
};

struct StudyView {
  storage::StudyRecord study;
  std::vector<StudyJobView> jobs;
};

struct StudyCreated {
  StudyView study;
  bool replayed = false;
};

class StudyService {
 public:
  StudyService(JobService& jobs, storage::StudyStore& store) : jobs_(jobs), store_(store) {}

  StudyCreated create(const nlohmann::json& body, const std::optional<std::string>& key,
                      const std::string& tenant);
  StudyView get(const std::string& id, const std::string& tenant);
  // Cancels every job of the study that has not stopped.
  StudyView cancel(const std::string& id, const std::string& tenant);
  // Deletes the study and its jobs; refused (conflict) while any of them has not stopped.
  void remove(const std::string& id, const std::string& tenant);

 private:
  storage::StudyRecord mustGet(const std::string& id, const std::string& tenant);
  StudyView view(const storage::StudyRecord& study);

  JobService& jobs_;
  storage::StudyStore& store_;
};

}  // namespace mitralsph::server::jobs
