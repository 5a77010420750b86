#pragma once
// Runs jobs on worker threads of this process, at most `workers` at a time. Workers are never
// I/O threads; each run has its own stop_source; a worker catches everything at its loop top.
#include <condition_variable>
#include <map>
#include <mutex>
#include <stop_token>
#include <string>
#include <thread>
#include <vector>

#include "jobs/executor.hpp"
#include "jobs/simulation_run.hpp"

namespace mitralsph::server::jobs {

class LocalExecutor : public Executor {
 public:
  LocalExecutor(int workers, LocalRunSettings settings);
  ~LocalExecutor() override;
  void start(JobLifecycle& lifecycle) override;
  void notifyQueued() override;
  bool cancel(const std::string& id) override;
  void shutdown() override;

 private:
  struct Running {
    std::stop_source stop;
    bool cancelled_by_user = false;
  };
  void workerLoop(std::stop_token stop);

  int workers_;
  LocalRunSettings settings_;
  JobLifecycle* lifecycle_ = nullptr;
  std::mutex mutex_;
  std::condition_variable_any wake_;
  std::map<std::string, Running> running_;
  std::vector<std::jthread> threads_;
  bool stopping_ = false;
  bool work_hint_ = true;
};

}  // namespace mitralsph::server::jobs
