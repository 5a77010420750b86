#include "jobs/job_service.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <random>

#include "jobs/errors.hpp"
#include "jobs/job_request.hpp"
#include "jobs/page_token.hpp"
#include "jobs/scene_size_guard.hpp"
#include "mitralsph/io/frame_export.hpp"
#include "mitralsph/scene/scene_json.hpp"

namespace mitralsph::server::jobs {

using nlohmann::json;

namespace {

std::string newJobId() {
  static thread_local std::mt19937_64 rng{std::random_device{}()};
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(rng()));
  return buf;
}

std::vector<FieldProblem> sceneProblems(const SceneError& e, const std::string& prefix) {
  std::vector<FieldProblem> out;
  for (const auto& p : e.problems()) out.push_back({prefix + p.pointer, "", p.rule, p.message});
  return out;
}

struct CheckedScene {
  Scene scene;
  SceneEstimate estimate;
};

// `for_run`: also refuse valid scenes the solver cannot run yet, so nothing is queued that
// would only fail (a check of a scene reports validity alone).
CheckedScene checkSceneOrThrow(const json& patch, const std::string& prefix, bool for_run,
                               double max_mb) {
  try {
    CheckedScene c{loadScene(patch), {}};
    if (for_run) checkRunnable(c.scene);
    refuseHugeLattice(c.scene, max_mb, prefix);
    c.estimate = estimateScene(c.scene);
    return c;
  } catch (const SceneError& e) {
    throw ServiceError(ErrorKind::invalid_scene,
                       "The scene has " + std::to_string(e.problems().size()) +
                           " problem(s); see errors. Nothing was queued.",
                       sceneProblems(e, prefix));
  }
}

JobProgress toJobProgress(const Progress& p) {
  JobProgress j;
  j.fraction = std::clamp(p.fraction, 0.0, 1.0);
  j.sim_time = p.sim_time;
  j.step = p.step;
  j.steps_per_s = p.steps_per_s;
  if (std::isfinite(p.eta_s) && p.eta_s >= 0) j.eta_s = p.eta_s;
  return j;
}

}  // namespace

JobService::JobService(storage::JobStore& store, storage::JobFiles files, EventHub& hub,
                       ServiceConfig config)
    : store_(store), files_(std::move(files)), hub_(hub), config_(config) {}

int JobService::requeueInterrupted() {
  const auto changes = store_.requeueInterrupted();
  for (const auto& c : changes) publish(c.event);
  return static_cast<int>(changes.size());
}

SubmitResult JobService::submit(const json& body, const std::optional<std::string>& key,
                                const std::string& tenant) {
  if (draining_)
    throw ServiceError(ErrorKind::unavailable,
                       "The server is shutting down and takes no new jobs; retry shortly.");
  std::optional<storage::IdempotencyKey> idem;
  if (key) idem = storage::IdempotencyKey{*key, bodyHash(body)};
  return enqueue(prepare(body), idem, tenant);
}

storage::NewJob JobService::prepare(const json& body) const {
  const JobRequest request = parseJobRequest(body);
  const CheckedScene checked =
      checkSceneOrThrow(request.scene, "/scene", true, config_.max_job_memory_mb);

  double cap_mb = config_.max_job_memory_mb;
  if (request.limits.memory_mb > 0) cap_mb = std::min(cap_mb, request.limits.memory_mb);
  const double need_mb = checked.estimate.memory_bytes / (1024.0 * 1024.0);
  if (need_mb > cap_mb) {
    char detail[256];
    std::snprintf(detail, sizeof detail,
                  "The scene needs about %.0f MiB (%ld particles), more than the %.0f MiB "
                  "allowed; use a coarser resolution.dx or a smaller domain.",
                  need_mb, checked.estimate.particles, cap_mb);
    throw ServiceError(ErrorKind::over_memory_cap, detail,
                       {{"/scene/resolution/dx", "", "memory_cap", detail}},
                       {{"memory_mb", need_mb}, {"max_memory_mb", cap_mb}});
  }

  storage::NewJob job;
  job.priority = request.priority;
  job.tags = request.tags;
  job.limits = request.limits;
  job.scene = checked.scene.source;
  job.end_time = checked.scene.time.end;
  job.particles = checked.estimate.particles;
  job.memory_bytes = checked.estimate.memory_bytes;
  job.particle_steps = static_cast<double>(checked.estimate.particles) *
                       static_cast<double>(checked.estimate.steps_estimate);
  return job;
}

SubmitResult JobService::enqueue(storage::NewJob job,
                                 const std::optional<storage::IdempotencyKey>& idem,
                                 const std::string& tenant, bool held) {
  if (draining_)
    throw ServiceError(ErrorKind::unavailable,
                       "The server is shutting down and takes no new jobs; retry shortly.");
  job.id = newJobId();
  job.tenant = tenant;
  // Held until the job is stored and charged, so two submissions cannot share one slot.
  std::unique_lock<std::mutex> admitted;
  if (quotas_) admitted = quotas_->admit(tenant, job.particle_steps);
  // Held before it is stored: an executor's poll between the insert and the hold would see
  // it alone.
  const auto unhold = [&] {
    std::lock_guard lock(held_mutex_);
    held_.erase(job.id);
  };
  if (held) {
    std::lock_guard lock(held_mutex_);
    held_.insert(job.id);
  }
  storage::InsertOutcome out;
  try {
    out = store_.insert(job, idem);
  } catch (...) {
    unhold();
    throw;
  }
  if (out.replayed || out.key_mismatch) unhold();
  if (quotas_ && !out.replayed && !out.key_mismatch) quotas_->charge(tenant, job.particle_steps);
  if (out.key_mismatch)
    throw ServiceError(ErrorKind::idempotency_mismatch,
                       "This Idempotency-Key was used with another body; use a new key for a "
                       "new job.",
                       {{"", "Idempotency-Key", "idempotency", "key reused with another body"}});
  if (!out.replayed) {
    if (auto events = store_.eventsAfter(out.job.id, 0, 10); !events.empty())
      publish(events.front());
    if (executor_) executor_->notifyQueued();
  }
  return {out.job, out.replayed};
}

void JobService::releaseHeld(const std::vector<std::string>& ids) {
  {
    std::lock_guard lock(held_mutex_);
    for (const auto& id : ids) held_.erase(id);
  }
  if (executor_) executor_->notifyQueued();
}

json JobService::checkScene(const json& scene) const {
  if (!scene.is_object())
    throw ServiceError(ErrorKind::invalid_scene, "The scene must be a JSON object.",
                       {{"", "", "type", "expected an object"}});
  const CheckedScene c = checkSceneOrThrow(scene, "", false, config_.max_job_memory_mb);
  const double mb = c.estimate.memory_bytes / (1024.0 * 1024.0);
  return {{"scene", c.scene.source},
          {"particles", c.estimate.particles},
          {"fluid_particles", c.estimate.fluid_particles},
          {"memory_bytes", c.estimate.memory_bytes},
          {"memory_mb", mb},
          {"max_job_memory_mb", config_.max_job_memory_mb},
          {"fits", mb <= config_.max_job_memory_mb},
          {"h", c.estimate.h},
          {"dt_estimate", c.estimate.dt_estimate},
          {"steps_estimate", c.estimate.steps_estimate}};
}

Job JobService::mustGet(const std::string& id, const std::string& tenant) {
  auto job = store_.get(id);
  // Another tenant's job is as absent as a missing one: ids leak nothing.
  if (!job || job->tenant != tenant)
    throw ServiceError(ErrorKind::not_found, "There is no job '" + id + "'.");
  return *job;
}

Job JobService::get(const std::string& id, const std::string& tenant) {
  return mustGet(id, tenant);
}

JobListPage JobService::list(const ListQuery& q) {
  JobFilter filter;
  filter.tenant = q.tenant;
  std::vector<FieldProblem> problems;
  if (q.status) {
    filter.status = parseJobStatus(*q.status);
    if (!filter.status)
      problems.push_back(
          {"", "status", "enum", "status must be queued, running, succeeded, failed or cancelled"});
  }
  if (q.tag) filter.tag = *q.tag;
  int page_size = config_.default_page_size;
  if (q.page_size) {
    int v = 0;
    auto [p, ec] =
        std::from_chars(q.page_size->data(), q.page_size->data() + q.page_size->size(), v);
    if (ec != std::errc() || p != q.page_size->data() + q.page_size->size() || v < 1 ||
        v > config_.max_page_size)
      problems.push_back(
          {"", "page_size", "range",
           "page_size must be an integer from 1 to " + std::to_string(config_.max_page_size)});
    else
      page_size = v;
  }
  std::optional<long> before;
  if (q.page_token && !q.page_token->empty()) {
    before = decodePageToken(*q.page_token);
    if (!before)
      problems.push_back(
          {"", "page_token", "format", "page_token is not one this server gave; start without it"});
  }
  if (!problems.empty())
    throw ServiceError(ErrorKind::bad_request, "Bad query parameters; see errors.", problems);
  auto page = store_.list(filter, page_size, before);
  JobListPage out;
  out.jobs = std::move(page.jobs);
  if (page.next_before_seq) out.next_page_token = encodePageToken(*page.next_before_seq);
  return out;
}

Job JobService::cancel(const std::string& id, const std::string& tenant) {
  Job job = mustGet(id, tenant);
  if (isFinal(job.status))
    throw ServiceError(ErrorKind::conflict,
                       "The job has already " + std::string(toString(job.status)) +
                           "; there is nothing to cancel.",
                       {}, {{"job_status", toString(job.status)}});
  if (job.status == JobStatus::queued) {
    if (auto c = store_.transition(id, JobStatus::cancelled, {std::nullopt, "cancelled", 0})) {
      publish(c->event);
      // A scheduler may hold it in its own queue (scancel); local workers hold no queued job.
      if (executor_) executor_->cancel(id);
      return c->job;
    }
    // A worker took it meanwhile: cancel it running.
  }
  store_.requestCancel(id);
  if (executor_) executor_->cancel(id);
  return mustGet(id, tenant);
}

void JobService::remove(const std::string& id, const std::string& tenant) {
  const Job job = mustGet(id, tenant);
  if (!isFinal(job.status))
    throw ServiceError(
        ErrorKind::conflict,
        "The job is " + std::string(toString(job.status)) + "; cancel it first, then delete it.",
        {}, {{"job_status", toString(job.status)}});
  store_.remove(id);
  files_.remove(id);
}

std::vector<FrameRecord> JobService::snapshots(const std::string& id, const std::string& tenant) {
  mustGet(id, tenant);
  return store_.frames(id);
}

FrameArrays JobService::frame(const std::string& id, const std::string& tenant, int index,
                              const std::vector<std::string>& fields) {
  mustGet(id, tenant);
  const auto frames = store_.frames(id);
  const bool known = std::any_of(frames.begin(), frames.end(),
                                 [&](const FrameRecord& f) { return f.index == index; });
  auto missing = [&] {
    return ServiceError(ErrorKind::not_found,
                        "Job '" + id + "' has no frame " + std::to_string(index) + "; it has " +
                            std::to_string(frames.size()) + " frame(s) so far" +
                            (frames.empty() ? "." : ", numbered from 0."));
  };
  if (!known) throw missing();
  // A run in another process leaves each frame in a file of its own while it writes the result
  // (which is not safely readable from here until it is closed); the result once it is.
  if (const auto file = frameFilePath(files_.frames(id), index); std::filesystem::exists(file)) {
    try {
      return readFrame(file, index, fields);
    } catch (const std::runtime_error&) {
      // Removed once the job stopped: the result file holds the frame now.
    }
  }
  try {
    return readFrame(files_.result(id), index, fields);
  } catch (const std::out_of_range&) {
    throw missing();
  }
}

std::filesystem::path JobService::resultFile(const std::string& id, const std::string& tenant,
                                             bool xdmf) {
  const Job job = mustGet(id, tenant);
  if (!isFinal(job.status))
    throw ServiceError(ErrorKind::conflict,
                       "The job is " + std::string(toString(job.status)) +
                           "; its result file is served once it has stopped. Frames written "
                           "so far are at /v1/jobs/" +
                           id + "/snapshots.",
                       {}, {{"job_status", toString(job.status)}});
  const auto path = xdmf ? files_.xdmf(id) : files_.result(id);
  if (!std::filesystem::exists(path))
    throw ServiceError(ErrorKind::not_found, "Job '" + id + "' has no " +
                                                 (xdmf ? "XDMF sidecar" : "result file") +
                                                 " (it stopped before writing one).");
  return path;
}

std::vector<JobEvent> JobService::eventsAfter(const std::string& id, long after_id, int limit) {
  return store_.eventsAfter(id, after_id, limit);
}

LiveStats JobService::stats() {
  LiveStats s;
  const auto counts = store_.counts();
  s.queued = counts.queued;
  s.running = counts.running;
  {
    std::lock_guard lock(live_mutex_);
    for (const auto& [id, l] : live_) s.particle_steps_per_s += l.steps_per_s * l.particles;
  }
  s.subscribers = static_cast<long>(hub_.subscriberCount());
  return s;
}

JobTicket JobService::ticketFor(const Job& job) const {
  JobTicket t;
  t.id = job.id;
  t.scene = job.scene;
  t.limits = job.limits;
  t.wall_s_used = job.wall_s;
  t.folder = files_.folder(job.id);
  t.result = files_.result(job.id);
  t.checkpoint = files_.checkpoint(job.id);
  t.resume = std::filesystem::exists(t.checkpoint) && std::filesystem::exists(t.result);
  return t;
}

std::optional<JobTicket> JobService::claimNext() {
  if (draining_) return std::nullopt;
  auto change = store_.claimNext();
  if (!change) return std::nullopt;
  publish(change->event);
  const Job& job = change->job;
  const JobTicket t = ticketFor(job);
  if (!t.resume) store_.clearFrames(job.id);
  {
    std::lock_guard lock(live_mutex_);
    live_[job.id] = Live{};
    live_[job.id].particles = job.particles;
  }
  return t;
}

void JobService::reportProgress(const std::string& id, const Progress& p) {
  const auto now = std::chrono::steady_clock::now();
  const JobProgress jp = toJobProgress(p);
  {
    std::lock_guard lock(live_mutex_);
    Live& l = live_[id];
    l.steps_per_s = p.steps_per_s;
    if (p.particles > 0) l.particles = p.particles;
    if (now - l.last_write < std::chrono::duration<double>(config_.progress_interval_s)) {
      l.pending = jp;
      return;
    }
    l.last_write = now;
    l.pending.reset();
  }
  if (auto e = store_.recordProgress(id, jp)) publish(*e);
}

void JobService::reportFrame(const std::string& id, const FrameInfo& f) {
  if (auto e = store_.recordFrame(id, {f.index, f.time, f.step})) publish(*e);
}

void JobService::reportFinished(const std::string& id, const RunReport& r) {
  std::optional<JobProgress> pending;
  {
    std::lock_guard lock(live_mutex_);
    if (auto it = live_.find(id); it != live_.end()) {
      pending = it->second.pending;
      live_.erase(it);
    }
  }
  if (pending && r.end != RunReport::End::interrupted)
    if (auto e = store_.recordProgress(id, *pending)) publish(*e);

  JobStatus to = JobStatus::failed;
  std::string reason;
  switch (r.end) {
    case RunReport::End::succeeded:
      to = JobStatus::succeeded;
      reason = "finished";
      break;
    case RunReport::End::failed:
      to = JobStatus::failed;
      reason = "failed";
      break;
    case RunReport::End::cancelled:
      to = JobStatus::cancelled;
      reason = "cancelled";
      break;
    case RunReport::End::interrupted:
      to = JobStatus::queued;
      reason = "interrupted";
      break;
  }
  if (r.end == RunReport::End::interrupted) {
    // A cancel that raced with the shutdown still wins.
    if (auto job = store_.get(id); job && job->cancel_requested) to = JobStatus::cancelled;
  }
  storage::StatusChange change;
  change.reason = reason;
  change.add_wall_s = r.wall_s;
  if (to == JobStatus::failed) change.error = r.error;
  if (auto c = store_.transition(id, to, change)) publish(c->event);
  if (isFinal(to)) {
    std::error_code ec;
    std::filesystem::remove(files_.checkpoint(id), ec);
  }
  if (to == JobStatus::queued && executor_) executor_->notifyQueued();
}

std::vector<ActiveJob> JobService::activeJobs() {
  // The store is read and the holds are looked up under one lock, so no study is released
  // between the two: a job read before its siblings were stored (or before it was tagged
  // with its study) and found released after would reach the executor alone (CI: a study's
  // first job went to Slurm as a single job, the rest as an array).
  std::vector<storage::ActiveRecord> rows;
  std::vector<bool> held;
  {
    std::lock_guard lock(held_mutex_);
    rows = store_.active();
    for (const auto& row : rows) held.push_back(held_.count(row.job.id) > 0);
  }
  std::vector<ActiveJob> out;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& [job, study_id] = rows[i];
    ActiveJob a;
    a.ticket = ticketFor(job);
    a.status = job.status;
    a.cancel_requested = job.cancel_requested;
    a.frames = job.frames;
    a.study_id = study_id;
    a.scheduler_job_id = job.scheduler_job_id;
    a.scheduler_task = job.scheduler_task;
    a.held = held[i];
    out.push_back(std::move(a));
  }
  return out;
}

void JobService::reportSubmitted(const std::string& id, const std::string& scheduler_job_id,
                                 std::optional<int> task) {
  store_.setSchedulerId(id, scheduler_job_id, task);
}

void JobService::reportStarted(const std::string& id) {
  auto c = store_.transition(id, JobStatus::running, {std::nullopt, "started", 0});
  if (!c) return;
  publish(c->event);
  std::lock_guard lock(live_mutex_);
  live_[id] = Live{};
  live_[id].particles = c->job.particles;
}

void JobService::reportFreshStart(const std::string& id) {
  store_.clearFrames(id);
}

void JobService::reportRequeued(const std::string& id, const std::string& reason) {
  {
    std::lock_guard lock(live_mutex_);
    live_.erase(id);
  }
  if (auto c = store_.transition(id, JobStatus::queued, {std::nullopt, reason, 0}))
    publish(c->event);
}

}  // namespace mitralsph::server::jobs
