#pragma once
// The study store: the SQL of parameter studies (tables from migrations.cpp). Its own
// connection to the job store's SQLite file (WAL lets the two read side by side; busy_timeout
// serialises their writes), behind its own mutex.
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "storage/job_store.hpp"
#include "storage/sqlite.hpp"

namespace mitralsph::server::storage {

struct StudyRecord {
  std::string id;
  std::string tenant;
  nlohmann::json request;               // the body it was created from
  std::vector<std::string> parameters;  // the swept JSON pointers, in column order
  int variants = 0;                     // jobs it creates
  std::string created_at;
};

struct StudyJobRecord {
  int position = 0;  // the variant's index in the grid or the variants list
  std::string job_id;
  nlohmann::json assignment;              // pointer -> value for this variant
  std::optional<nlohmann::json> summary;  // once computed (jobs that succeeded)
};

struct StudyInsertOutcome {
  StudyRecord study;
  bool replayed = false;      // the key was known with the same body: the earlier study
  bool key_mismatch = false;  // the key was known with another body: nothing inserted
};

class StudyStore {
 public:
  explicit StudyStore(const std::filesystem::path& file);
  ~StudyStore();

  // Inserts the study (its id and created_at filled in here) unless the key replays one.
  StudyInsertOutcome insert(StudyRecord study, const std::optional<IdempotencyKey>& key);
  void addJob(const std::string& study_id, const StudyJobRecord& job);
  std::optional<StudyRecord> get(const std::string& id);
  std::vector<StudyJobRecord> jobs(const std::string& study_id);
  void saveSummary(const std::string& study_id, int position, const nlohmann::json& summary);
  // Removes the study, its job list and its idempotency keys (not the jobs themselves).
  bool remove(const std::string& id);

 private:
  Statement& stmt(const std::string& sql);
  std::optional<StudyRecord> getLocked(const std::string& id);

  std::mutex mutex_;
  std::unique_ptr<Database> db_;
  std::map<std::string, std::unique_ptr<Statement>> statements_;
};

}  // namespace mitralsph::server::storage
