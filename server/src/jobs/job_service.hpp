#pragma once
// The job service: what the API asks for (submit, get, list, cancel, delete, frames, events)
// and what executors report. It validates before anything is queued, keeps the store and the
// event hub in step, and throttles progress writes.
#include <atomic>
#include <chrono>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "jobs/event_hub.hpp"
#include "jobs/executor.hpp"
#include "jobs/quotas.hpp"
#include "jobs/tenant_slots.hpp"
#include "mitralsph/io/result_writer.hpp"
#include "storage/job_files.hpp"
#include "storage/job_store.hpp"

namespace mitralsph::server::jobs {

struct ServiceConfig {
  double max_job_memory_mb = 4096;
  double progress_interval_s = 0.5;  // at most one stored progress event per job this often
  int default_page_size = 20;
  int max_page_size = 100;
  long max_event_streams = 256;  // open event streams at most (429 past it)
  long max_event_streams_per_tenant = 32;
};

struct SubmitResult {
  Job job;
  bool replayed = false;
};

struct JobListPage {
  std::vector<Job> jobs;
  std::string next_page_token;  // "" on the last page
};

struct ListQuery {
  std::optional<std::string> status, tag, page_size, page_token;
  std::string tenant;
};

struct LiveStats {
  long queued = 0, running = 0;
  double particle_steps_per_s = 0;
  long subscribers = 0;
};

class JobService : public JobLifecycle {
 public:
  JobService(storage::JobStore& store, storage::JobFiles files, EventHub& hub,
             ServiceConfig config);
  void setExecutor(Executor* executor) { executor_ = executor; }
  void setQuotas(Quotas* quotas) { quotas_ = quotas; }

  SubmitResult submit(const nlohmann::json& body, const std::optional<std::string>& idempotency_key,
                      const std::string& tenant);
  // Validates and sizes a job request, queuing nothing (a study checks every variant before it
  // queues any); enqueue() then queues what prepare() returned.
  storage::NewJob prepare(const nlohmann::json& body) const;
  // `held`: the job is one of a batch (a study) still being queued; it is shown to executors
  // as held (ActiveJob::held) until releaseHeld(), so a scheduler can submit the batch whole.
  SubmitResult enqueue(storage::NewJob job, const std::optional<storage::IdempotencyKey>& key,
                       const std::string& tenant, bool held = false);
  void releaseHeld(const std::vector<std::string>& ids);
  nlohmann::json checkScene(const nlohmann::json& scene) const;
  Job get(const std::string& id, const std::string& tenant);
  JobListPage list(const ListQuery& q);
  Job cancel(const std::string& id, const std::string& tenant);
  void remove(const std::string& id, const std::string& tenant);

  std::vector<FrameRecord> snapshots(const std::string& id, const std::string& tenant);
  FrameArrays frame(const std::string& id, const std::string& tenant, int index,
                    const std::vector<std::string>& fields);
  // The result file (or its sidecar) of a job that has stopped.
  std::filesystem::path resultFile(const std::string& id, const std::string& tenant, bool xdmf);

  std::vector<JobEvent> eventsAfter(const std::string& id, long after_id, int limit);
  EventHub& hub() { return hub_; }
  TenantSlots& streamSlots() { return stream_slots_; }
  bool exists(const std::string& id) { return store_.get(id).has_value(); }

  void beginShutdown() { draining_ = true; }
  bool draining() const { return draining_; }
  LiveStats stats();
  const ServiceConfig& config() const { return config_; }

  // JobLifecycle (executor threads)
  int requeueInterrupted() override;
  std::optional<JobTicket> claimNext() override;
  void reportProgress(const std::string& id, const Progress& p) override;
  void reportFrame(const std::string& id, const FrameInfo& f) override;
  void reportFinished(const std::string& id, const RunReport& r) override;
  std::vector<ActiveJob> activeJobs() override;
  void reportStarted(const std::string& id) override;
  void reportFreshStart(const std::string& id) override;
  void reportRequeued(const std::string& id, const std::string& reason) override;
  void reportSubmitted(const std::string& id, const std::string& scheduler_job_id,
                       std::optional<int> task) override;

 private:
  Job mustGet(const std::string& id, const std::string& tenant);
  JobTicket ticketFor(const Job& job) const;
  void publish(const JobEvent& e) { hub_.publish(e); }

  struct Live {
    std::chrono::steady_clock::time_point last_write{};
    double steps_per_s = 0;
    long particles = 0;
    std::optional<JobProgress> pending;  // throttled, not yet stored
  };

  storage::JobStore& store_;
  storage::JobFiles files_;
  EventHub& hub_;
  ServiceConfig config_;
  Executor* executor_ = nullptr;
  Quotas* quotas_ = nullptr;
  TenantSlots stream_slots_;
  std::atomic<bool> draining_{false};
  std::mutex live_mutex_;
  std::map<std::string, Live> live_;
  std::mutex held_mutex_;
  std::set<std::string> held_;
};

}  // namespace mitralsph::server::jobs
