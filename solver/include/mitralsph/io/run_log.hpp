#pragma once
// A run's event log: append-only NDJSON, one record per line, each line one write() and then
// fsync. Another process (a server on the head node) tails it while the run goes on: a line is
// complete once it ends in '\n', and records are never rewritten, so a reader keeps its offset
// and never sees a torn record. The log outlives attempts (a requeued run appends to it).
//
// Records, by "event":
//   start       {resumed, step, time, particles, host}
//   progress    {sim_time, end_time, fraction, step, steps_per_s, eta_s, particles}
//   frame       {index, time, step}      after the frame is committed (and its frame file made)
//   checkpoint  {step, time}
//   end         {outcome: finished|cancelled|diverged|wall_time_exceeded|error, steps, sim_time,
//                wall_s, diagnosis (when diverged), message (when error)}
#include <filesystem>
#include <nlohmann/json.hpp>

namespace mitralsph {

class RunLog {
 public:
  explicit RunLog(const std::filesystem::path& path);
  ~RunLog();
  RunLog(const RunLog&) = delete;
  RunLog& operator=(const RunLog&) = delete;
  // Appends `record` (an object; "event" names its kind) as one line; throws on I/O errors.
  void append(const nlohmann::json& record);

 private:
  std::filesystem::path path_;
  int fd_ = -1;
};

}  // namespace mitralsph
