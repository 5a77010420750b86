#include "storage/migrations.hpp"

#include <array>
#include <string_view>

namespace mitralsph::server::storage {

namespace {

// Append only: a released migration is never edited.
constexpr std::array<std::string_view, 4> kMigrations = {
    R"sql(
CREATE TABLE jobs (
  seq INTEGER PRIMARY KEY AUTOINCREMENT,
  id TEXT NOT NULL UNIQUE,
  tenant TEXT NOT NULL DEFAULT '',
  status TEXT NOT NULL,
  priority INTEGER NOT NULL DEFAULT 0,
  tags TEXT NOT NULL DEFAULT '[]',
  limits TEXT NOT NULL DEFAULT '{}',
  scene TEXT NOT NULL,
  end_time REAL NOT NULL DEFAULT 0,
  particles INTEGER NOT NULL DEFAULT 0,
  memory_bytes REAL NOT NULL DEFAULT 0,
  progress REAL NOT NULL DEFAULT 0,
  sim_time REAL NOT NULL DEFAULT 0,
  step INTEGER NOT NULL DEFAULT 0,
  steps_per_s REAL NOT NULL DEFAULT 0,
  eta_s REAL,
  created_at TEXT NOT NULL,
  started_at TEXT,
  finished_at TEXT,
  error TEXT,
  cancel_requested INTEGER NOT NULL DEFAULT 0,
  attempts INTEGER NOT NULL DEFAULT 0,
  wall_s REAL NOT NULL DEFAULT 0,
  version INTEGER NOT NULL DEFAULT 1
);
CREATE INDEX jobs_queue ON jobs(status, priority DESC, seq);
CREATE INDEX jobs_tenant ON jobs(tenant, seq);
CREATE TABLE job_history (
  job_id TEXT NOT NULL,
  status TEXT NOT NULL,
  at TEXT NOT NULL,
  reason TEXT NOT NULL DEFAULT ''
);
CREATE INDEX job_history_job ON job_history(job_id);
CREATE TABLE events (
  id INTEGER PRIMARY KEY AUTOINCREMENT,
  job_id TEXT NOT NULL,
  type TEXT NOT NULL,
  data TEXT NOT NULL,
  at TEXT NOT NULL
);
CREATE INDEX events_job ON events(job_id, id);
CREATE TABLE frames (
  job_id TEXT NOT NULL,
  frame INTEGER NOT NULL,
  time REAL NOT NULL,
  step INTEGER NOT NULL,
  PRIMARY KEY (job_id, frame)
);
CREATE TABLE idempotency_keys (
  tenant TEXT NOT NULL,
  key TEXT NOT NULL,
  body_hash TEXT NOT NULL,
  job_id TEXT NOT NULL,
  created_at TEXT NOT NULL,
  PRIMARY KEY (tenant, key)
);
)sql",
    // Bearer tokens (only a salted hash of each secret) and each tenant's daily usage.
    R"sql(
CREATE TABLE tokens (
  id TEXT PRIMARY KEY,
  name TEXT NOT NULL,
  role TEXT NOT NULL,
  tenant TEXT NOT NULL,
  salt TEXT NOT NULL,
  hash TEXT NOT NULL,
  created_at TEXT NOT NULL,
  revoked_at TEXT
);
CREATE INDEX tokens_name ON tokens(name);
CREATE TABLE tenant_usage (
  tenant TEXT NOT NULL,
  day TEXT NOT NULL,
  particle_steps REAL NOT NULL DEFAULT 0,
  PRIMARY KEY (tenant, day)
);
)sql",
    // Parameter studies: a study owns the jobs it created, one per variant (position in the
    // grid), with the values it swept and, once computed, the job's summary numbers.
    R"sql(
CREATE TABLE studies (
  seq INTEGER PRIMARY KEY AUTOINCREMENT,
  id TEXT NOT NULL UNIQUE,
  tenant TEXT NOT NULL DEFAULT '',
  request TEXT NOT NULL,
  parameters TEXT NOT NULL,
  variants INTEGER NOT NULL,
  created_at TEXT NOT NULL
);
CREATE TABLE study_jobs (
  study_id TEXT NOT NULL,
  position INTEGER NOT NULL,
  job_id TEXT NOT NULL,
  assignment TEXT NOT NULL,
  summary TEXT,
  PRIMARY KEY (study_id, position)
);
CREATE TABLE study_keys (
  tenant TEXT NOT NULL,
  key TEXT NOT NULL,
  body_hash TEXT NOT NULL,
  study_id TEXT NOT NULL,
  created_at TEXT NOT NULL,
  PRIMARY KEY (tenant, key)
);
)sql",
    // The id an external scheduler (Slurm) gave the job's current run: its job id and, for a
    // task of a job array, the task's index. A restarted server asks the scheduler about the
    // run by it once the scheduler's queue no longer lists it.
    R"sql(
ALTER TABLE jobs ADD COLUMN scheduler_job_id TEXT;
ALTER TABLE jobs ADD COLUMN scheduler_task INTEGER;
)sql",
};

}  // namespace

void migrate(Database& db) {
  auto version_stmt = db.prepare("PRAGMA user_version");
  version_stmt.step();
  const auto current = version_stmt.int64(0);
  version_stmt.reset();
  for (std::size_t v = static_cast<std::size_t>(current); v < kMigrations.size(); ++v) {
    Transaction tx(db);
    db.exec(kMigrations[v]);
    db.exec("PRAGMA user_version = " + std::to_string(v + 1));
    tx.commit();
  }
}

}  // namespace mitralsph::server::storage
