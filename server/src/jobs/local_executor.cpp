#include "jobs/local_executor.hpp"

#include <chrono>
#include <cstdio>

#include "jobs/run_problems.hpp"

namespace mitralsph::server::jobs {

LocalExecutor::LocalExecutor(int workers, LocalRunSettings settings)
    : workers_(workers < 1 ? 1 : workers), settings_(settings) {}

LocalExecutor::~LocalExecutor() {
  shutdown();
}

void LocalExecutor::start(JobLifecycle& lifecycle) {
  lifecycle_ = &lifecycle;
  // Local runs die with their process: whatever the store shows running was interrupted.
  if (const int n = lifecycle.requeueInterrupted(); n > 0)
    std::fprintf(stderr, "mitralsph-server: %d interrupted job(s) back in the queue\n", n);
  for (int i = 0; i < workers_; ++i)
    threads_.emplace_back([this](std::stop_token st) { workerLoop(st); });
}

void LocalExecutor::notifyQueued() {
  {
    std::lock_guard lock(mutex_);
    work_hint_ = true;
  }
  wake_.notify_all();
}

bool LocalExecutor::cancel(const std::string& id) {
  std::lock_guard lock(mutex_);
  auto it = running_.find(id);
  if (it == running_.end()) return false;
  it->second.cancelled_by_user = true;
  it->second.stop.request_stop();
  return true;
}

void LocalExecutor::shutdown() {
  {
    std::lock_guard lock(mutex_);
    if (stopping_ && threads_.empty()) return;
    stopping_ = true;
    for (auto& [id, r] : running_) r.stop.request_stop();
  }
  wake_.notify_all();
  for (auto& t : threads_) {
    t.request_stop();
    if (t.joinable()) t.join();
  }
  threads_.clear();
}

void LocalExecutor::workerLoop(std::stop_token thread_stop) {
  while (true) {
    std::optional<JobTicket> ticket;
    std::stop_token run_stop;
    {
      std::unique_lock lock(mutex_);
      // Poll now and then as well: a hint can be missed while every worker is busy.
      wake_.wait_for(lock, thread_stop, std::chrono::seconds(1),
                     [this] { return stopping_ || work_hint_; });
      if (stopping_ || thread_stop.stop_requested()) return;
      work_hint_ = false;
      try {
        // Claimed under the lock, so cancel() finds every job that the store shows running.
        ticket = lifecycle_->claimNext();
      } catch (const std::exception& e) {
        std::fprintf(stderr, "worker: cannot claim a job: %s\n", e.what());
      }
      if (!ticket) continue;
      work_hint_ = true;  // there may be more
      run_stop = running_[ticket->id].stop.get_token();
    }

    RunReport report = runSimulation(*ticket, settings_, run_stop, *lifecycle_);
    {
      std::lock_guard lock(mutex_);
      const Running r = running_[ticket->id];
      running_.erase(ticket->id);
      if (report.end == RunReport::End::cancelled && !r.cancelled_by_user)
        report.end = RunReport::End::interrupted;
    }
    try {
      lifecycle_->reportFinished(ticket->id, report);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "worker: cannot record the end of job %s: %s\n", ticket->id.c_str(),
                   e.what());
    }
    wake_.notify_all();
  }
}

}  // namespace mitralsph::server::jobs
