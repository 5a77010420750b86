#include "storage/job_store.hpp"

#include "storage/clock.hpp"
#include "storage/migrations.hpp"

namespace mitralsph::server::storage {

using jobs::Job;
using jobs::JobEvent;
using jobs::JobStatus;
using nlohmann::json;

namespace {

// Resets a cached statement when the caller is done with it, so no read stays open.
struct Used {
  Statement& s;
  ~Used() { s.reset(); }
};

constexpr const char* kJobColumns =
    "seq, id, tenant, status, priority, tags, limits, scene, end_time, particles, memory_bytes, "
    "progress, sim_time, step, steps_per_s, eta_s, created_at, started_at, finished_at, error, "
    "cancel_requested, attempts, wall_s, version, "
    "(SELECT COUNT(*) FROM frames f WHERE f.job_id = jobs.id), scheduler_job_id, scheduler_task";

Job readJob(const Statement& s) {
  Job j;
  j.seq = s.int64(0);
  j.id = s.text(1);
  j.tenant = s.text(2);
  j.status = jobs::parseJobStatus(s.text(3)).value_or(JobStatus::failed);
  j.priority = static_cast<int>(s.int64(4));
  for (const auto& t : json::parse(s.text(5))) j.tags.push_back(t.get<std::string>());
  const json limits = json::parse(s.text(6));
  j.limits.wall_time_s = limits.value("wall_time_s", 0.0);
  j.limits.memory_mb = limits.value("memory_mb", 0.0);
  j.scene = json::parse(s.text(7));
  j.end_time = s.real(8);
  j.particles = static_cast<long>(s.int64(9));
  j.memory_bytes = s.real(10);
  j.progress.fraction = s.real(11);
  j.progress.sim_time = s.real(12);
  j.progress.step = static_cast<long>(s.int64(13));
  j.progress.steps_per_s = s.real(14);
  if (!s.isNull(15)) j.progress.eta_s = s.real(15);
  j.created_at = s.text(16);
  j.started_at = s.text(17);
  j.finished_at = s.text(18);
  j.error = s.isNull(19) ? json(nullptr) : json::parse(s.text(19));
  j.cancel_requested = s.int64(20) != 0;
  j.attempts = static_cast<int>(s.int64(21));
  j.wall_s = s.real(22);
  j.version = static_cast<long>(s.int64(23));
  j.frames = static_cast<long>(s.int64(24));
  if (!s.isNull(25)) j.scheduler_job_id = s.text(25);
  if (!s.isNull(26)) j.scheduler_task = static_cast<int>(s.int64(26));
  return j;
}

std::string dumpJson(const json& j) {
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

}  // namespace

JobStore::JobStore(const std::filesystem::path& file) : db_(std::make_unique<Database>(file)) {
  migrate(*db_);
}

JobStore::~JobStore() {
  statements_.clear();
  db_.reset();
}

Statement& JobStore::stmt(const std::string& sql) {
  auto it = statements_.find(sql);
  if (it == statements_.end())
    it = statements_.emplace(sql, std::make_unique<Statement>(db_->prepare(sql))).first;
  it->second->reset();
  return *it->second;
}

std::optional<Job> JobStore::getLocked(const std::string& id) {
  auto& s = stmt(std::string("SELECT ") + kJobColumns + " FROM jobs WHERE id = ?1");
  Used u{s};
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return readJob(s);
}

std::optional<Job> JobStore::get(const std::string& id) {
  std::lock_guard lock(mutex_);
  return getLocked(id);
}

JobEvent JobStore::appendEvent(const std::string& id, const std::string& type, const json& data) {
  auto& s = stmt("INSERT INTO events (job_id, type, data, at) VALUES (?1, ?2, ?3, ?4)");
  Used u{s};
  s.bind(1, id).bind(2, type).bind(3, dumpJson(data)).bind(4, utcNow());
  s.run();
  auto& last = stmt("SELECT last_insert_rowid()");
  Used u2{last};
  last.step();
  return JobEvent{static_cast<long>(last.int64(0)), id, type, data};
}

InsertOutcome JobStore::insert(const NewJob& job, const std::optional<IdempotencyKey>& key) {
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  InsertOutcome out;
  if (key) {
    auto& k = stmt("SELECT body_hash, job_id FROM idempotency_keys WHERE tenant = ?1 AND key = ?2");
    Used u{k};
    k.bind(1, job.tenant).bind(2, key->key);
    if (k.step()) {
      const std::string hash = k.text(0), job_id = k.text(1);
      k.reset();
      if (hash != key->body_hash) {
        out.key_mismatch = true;
        return out;
      }
      if (auto existing = getLocked(job_id)) {
        out.job = *existing;
        out.replayed = true;
        return out;
      }
      // The job was deleted since: the key is free again.
      auto& del = stmt("DELETE FROM idempotency_keys WHERE tenant = ?1 AND key = ?2");
      Used ud{del};
      del.bind(1, job.tenant).bind(2, key->key);
      del.run();
    }
  }
  const std::string now = utcNow();
  {
    auto& s = stmt(
        "INSERT INTO jobs (id, tenant, status, priority, tags, limits, scene, end_time, "
        "particles, memory_bytes, created_at) VALUES (?1, ?2, 'queued', ?3, ?4, ?5, ?6, ?7, ?8, "
        "?9, ?10)");
    Used u{s};
    s.bind(1, job.id)
        .bind(2, job.tenant)
        .bind(3, job.priority)
        .bind(4, dumpJson(json(job.tags)))
        .bind(5, dumpJson(job.limits.toJson()))
        .bind(6, dumpJson(job.scene))
        .bind(7, job.end_time)
        .bind(8, job.particles)
        .bind(9, job.memory_bytes)
        .bind(10, now);
    s.run();
  }
  {
    auto& h = stmt("INSERT INTO job_history (job_id, status, at, reason) VALUES (?1, ?2, ?3, ?4)");
    Used u{h};
    h.bind(1, job.id).bind(2, "queued").bind(3, now).bind(4, "submitted");
    h.run();
  }
  appendEvent(job.id, "status", {{"status", "queued"}, {"error", nullptr}});
  if (key) {
    auto& k = stmt(
        "INSERT INTO idempotency_keys (tenant, key, body_hash, job_id, created_at) "
        "VALUES (?1, ?2, ?3, ?4, ?5)");
    Used u{k};
    k.bind(1, job.tenant).bind(2, key->key).bind(3, key->body_hash).bind(4, job.id).bind(5, now);
    k.run();
  }
  out.job = *getLocked(job.id);
  tx.commit();
  return out;
}

JobPage JobStore::list(const jobs::JobFilter& filter, int page_size,
                       std::optional<long> before_seq) {
  std::lock_guard lock(mutex_);
  auto& s = stmt(std::string("SELECT ") + kJobColumns +
                 " FROM jobs WHERE tenant = ?1 AND (?2 IS NULL OR status = ?2) AND (?3 IS NULL "
                 "OR EXISTS (SELECT 1 FROM json_each(jobs.tags) WHERE value = ?3)) AND (?4 IS "
                 "NULL OR seq < ?4) ORDER BY seq DESC LIMIT ?5");
  Used u{s};
  s.bind(1, filter.tenant);
  if (filter.status)
    s.bind(2, std::string(jobs::toString(*filter.status)));
  else
    s.bindNull(2);
  s.bind(3, filter.tag);
  if (before_seq)
    s.bind(4, *before_seq);
  else
    s.bindNull(4);
  s.bind(5, page_size + 1);
  JobPage page;
  while (s.step()) page.jobs.push_back(readJob(s));
  if (static_cast<int>(page.jobs.size()) > page_size) {
    page.jobs.pop_back();
    page.next_before_seq = page.jobs.back().seq;
  }
  return page;
}

std::optional<Change> JobStore::transitionLocked(const std::string& id, JobStatus to,
                                                 const StatusChange& change) {
  auto job = getLocked(id);
  if (!job || !jobs::canTransition(job->status, to)) return std::nullopt;
  const std::string now = utcNow();
  const bool starting = to == JobStatus::running;
  const bool final = jobs::isFinal(to);
  {
    auto& s = stmt(
        "UPDATE jobs SET status = ?2, version = version + 1, "
        "started_at = CASE WHEN ?3 AND started_at IS NULL THEN ?4 ELSE started_at END, "
        "finished_at = CASE WHEN ?5 THEN ?4 ELSE finished_at END, "
        "attempts = attempts + ?3, wall_s = wall_s + ?6, "
        "error = CASE WHEN ?7 THEN ?8 ELSE error END, "
        "progress = CASE WHEN ?2 = 'succeeded' THEN 1.0 ELSE progress END, "
        "eta_s = CASE WHEN ?5 THEN NULL ELSE eta_s END, "
        "steps_per_s = CASE WHEN ?2 = 'running' THEN steps_per_s ELSE 0 END, "
        "cancel_requested = CASE WHEN ?2 = 'queued' THEN 0 ELSE cancel_requested END "
        "WHERE id = ?1");
    Used u{s};
    s.bind(1, id)
        .bind(2, std::string(jobs::toString(to)))
        .bind(3, starting ? 1 : 0)
        .bind(4, now)
        .bind(5, final ? 1 : 0)
        .bind(6, change.add_wall_s)
        .bind(7, change.error ? 1 : 0);
    if (change.error && !change.error->is_null())
      s.bind(8, dumpJson(*change.error));
    else
      s.bindNull(8);
    s.run();
  }
  {
    auto& h = stmt("INSERT INTO job_history (job_id, status, at, reason) VALUES (?1, ?2, ?3, ?4)");
    Used u{h};
    h.bind(1, id).bind(2, std::string(jobs::toString(to))).bind(3, now).bind(4, change.reason);
    h.run();
  }
  Change out;
  out.job = *getLocked(id);
  out.event = appendEvent(id, "status",
                          {{"status", std::string(jobs::toString(to))}, {"error", out.job.error}});
  return out;
}

std::optional<Change> JobStore::transition(const std::string& id, JobStatus to,
                                           const StatusChange& change) {
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  auto out = transitionLocked(id, to, change);
  if (out) tx.commit();
  return out;
}

std::optional<Change> JobStore::claimNext() {
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  auto& s =
      stmt("SELECT id FROM jobs WHERE status = 'queued' ORDER BY priority DESC, seq ASC LIMIT 1");
  std::string id;
  {
    Used u{s};
    if (!s.step()) return std::nullopt;
    id = s.text(0);
  }
  auto out = transitionLocked(id, JobStatus::running, {std::nullopt, "started", 0});
  if (out) tx.commit();
  return out;
}

std::optional<JobEvent> JobStore::recordProgress(const std::string& id,
                                                 const jobs::JobProgress& p) {
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  auto& s = stmt(
      "UPDATE jobs SET progress = ?2, sim_time = ?3, step = ?4, steps_per_s = ?5, eta_s = ?6, "
      "version = version + 1 WHERE id = ?1 AND status = 'running'");
  {
    Used u{s};
    s.bind(1, id).bind(2, p.fraction).bind(3, p.sim_time).bind(4, p.step).bind(5, p.steps_per_s);
    s.bind(6, p.eta_s);
    s.run();
  }
  if (db_->changes() == 0) return std::nullopt;
  json data = {{"progress", p.fraction},
               {"sim_time", p.sim_time},
               {"step", p.step},
               {"steps_per_s", p.steps_per_s},
               {"eta_s", p.eta_s ? json(*p.eta_s) : json(nullptr)}};
  auto event = appendEvent(id, "progress", data);
  tx.commit();
  return event;
}

std::optional<JobEvent> JobStore::recordFrame(const std::string& id, const jobs::FrameRecord& f) {
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  if (!getLocked(id)) return std::nullopt;
  {
    auto& s = stmt(
        "INSERT INTO frames (job_id, frame, time, step) VALUES (?1, ?2, ?3, ?4) "
        "ON CONFLICT (job_id, frame) DO UPDATE SET time = excluded.time, step = excluded.step");
    Used u{s};
    s.bind(1, id).bind(2, f.index).bind(3, f.time).bind(4, f.step);
    s.run();
  }
  {
    auto& s = stmt("UPDATE jobs SET version = version + 1 WHERE id = ?1");
    Used u{s};
    s.bind(1, id);
    s.run();
  }
  auto event =
      appendEvent(id, "snapshot", {{"frame", f.index}, {"time", f.time}, {"step", f.step}});
  tx.commit();
  return event;
}

bool JobStore::requestCancel(const std::string& id) {
  std::lock_guard lock(mutex_);
  auto& s = stmt(
      "UPDATE jobs SET cancel_requested = 1, version = version + 1 "
      "WHERE id = ?1 AND status = 'running'");
  Used u{s};
  s.bind(1, id);
  s.run();
  return db_->changes() > 0;
}

void JobStore::clearFrames(const std::string& id) {
  std::lock_guard lock(mutex_);
  auto& s = stmt("DELETE FROM frames WHERE job_id = ?1");
  Used u{s};
  s.bind(1, id);
  s.run();
}

std::vector<ActiveRecord> JobStore::active() {
  std::lock_guard lock(mutex_);
  std::vector<std::pair<std::string, std::string>> ids;
  {
    auto& s = stmt(
        "SELECT id, (SELECT study_id FROM study_jobs WHERE job_id = jobs.id) FROM jobs "
        "WHERE status IN ('queued', 'running') ORDER BY priority DESC, seq ASC");
    Used u{s};
    while (s.step()) ids.emplace_back(s.text(0), s.isNull(1) ? std::string() : s.text(1));
  }
  std::vector<ActiveRecord> out;
  for (const auto& [id, study] : ids)
    if (auto job = getLocked(id)) out.push_back({std::move(*job), study});
  return out;
}

void JobStore::setSchedulerId(const std::string& id, const std::string& scheduler_job_id,
                              std::optional<int> task) {
  std::lock_guard lock(mutex_);
  auto& s = stmt("UPDATE jobs SET scheduler_job_id = ?2, scheduler_task = ?3 WHERE id = ?1");
  Used u{s};
  s.bind(1, id).bind(2, scheduler_job_id).bind(3, task);
  s.run();
}

std::vector<Change> JobStore::requeueInterrupted() {
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  std::vector<std::string> ids;
  {
    auto& s = stmt("SELECT id FROM jobs WHERE status = 'running' ORDER BY seq");
    Used u{s};
    while (s.step()) ids.push_back(s.text(0));
  }
  std::vector<Change> out;
  for (const auto& id : ids) {
    // A job cancelled just before the crash stays cancelled.
    auto job = getLocked(id);
    const bool cancelled = job && job->cancel_requested;
    if (auto c = transitionLocked(id, cancelled ? JobStatus::cancelled : JobStatus::queued,
                                  {std::nullopt, "server restarted", 0}))
      out.push_back(std::move(*c));
  }
  tx.commit();
  return out;
}

bool JobStore::remove(const std::string& id) {
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  for (const char* sql :
       {"DELETE FROM events WHERE job_id = ?1", "DELETE FROM frames WHERE job_id = ?1",
        "DELETE FROM job_history WHERE job_id = ?1",
        "DELETE FROM idempotency_keys WHERE job_id = ?1"}) {
    auto& s = stmt(sql);
    Used u{s};
    s.bind(1, id);
    s.run();
  }
  auto& s = stmt("DELETE FROM jobs WHERE id = ?1");
  {
    Used u{s};
    s.bind(1, id);
    s.run();
  }
  const bool removed = db_->changes() > 0;
  tx.commit();
  return removed;
}

std::vector<JobEvent> JobStore::eventsAfter(const std::string& id, long after_id, int limit) {
  std::lock_guard lock(mutex_);
  auto& s =
      stmt("SELECT id, type, data FROM events WHERE job_id = ?1 AND id > ?2 ORDER BY id LIMIT ?3");
  Used u{s};
  s.bind(1, id).bind(2, after_id).bind(3, limit);
  std::vector<JobEvent> out;
  while (s.step())
    out.push_back({static_cast<long>(s.int64(0)), id, s.text(1), json::parse(s.text(2))});
  return out;
}

std::vector<jobs::FrameRecord> JobStore::frames(const std::string& id) {
  std::lock_guard lock(mutex_);
  auto& s = stmt("SELECT frame, time, step FROM frames WHERE job_id = ?1 ORDER BY frame");
  Used u{s};
  s.bind(1, id);
  std::vector<jobs::FrameRecord> out;
  while (s.step())
    out.push_back({static_cast<int>(s.int64(0)), s.real(1), static_cast<long>(s.int64(2))});
  return out;
}

QueueCounts JobStore::counts() {
  std::lock_guard lock(mutex_);
  auto& s = stmt(
      "SELECT COALESCE(SUM(status = 'queued'), 0), COALESCE(SUM(status = 'running'), 0) "
      "FROM jobs");
  Used u{s};
  s.step();
  return {static_cast<long>(s.int64(0)), static_cast<long>(s.int64(1))};
}

}  // namespace mitralsph::server::storage
