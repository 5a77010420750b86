#include "storage/study_store.hpp"

#include "storage/clock.hpp"
#include "storage/migrations.hpp"

namespace mitralsph::server::storage {

using nlohmann::json;

namespace {

struct Used {
  Statement& s;
  ~Used() { s.reset(); }
};

std::string dumpJson(const json& j) {
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

StudyRecord readStudy(const Statement& s) {
  StudyRecord r;
  r.id = s.text(0);
  r.tenant = s.text(1);
  r.request = json::parse(s.text(2));
  for (const auto& p : json::parse(s.text(3))) r.parameters.push_back(p.get<std::string>());
  r.variants = static_cast<int>(s.int64(4));
  r.created_at = s.text(5);
  return r;
}

constexpr const char* kStudyColumns = "id, tenant, request, parameters, variants, created_at";

}  // namespace

StudyStore::StudyStore(const std::filesystem::path& file) : db_(std::make_unique<Database>(file)) {
  migrate(*db_);  // a no-op when the job store has migrated the file already
}

StudyStore::~StudyStore() {
  statements_.clear();
  db_.reset();
}

Statement& StudyStore::stmt(const std::string& sql) {
  auto it = statements_.find(sql);
  if (it == statements_.end())
    it = statements_.emplace(sql, std::make_unique<Statement>(db_->prepare(sql))).first;
  it->second->reset();
  return *it->second;
}

std::optional<StudyRecord> StudyStore::getLocked(const std::string& id) {
  auto& s = stmt(std::string("SELECT ") + kStudyColumns + " FROM studies WHERE id = ?1");
  Used u{s};
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return readStudy(s);
}

std::optional<StudyRecord> StudyStore::get(const std::string& id) {
  std::lock_guard lock(mutex_);
  return getLocked(id);
}

StudyInsertOutcome StudyStore::insert(StudyRecord study, const std::optional<IdempotencyKey>& key) {
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  StudyInsertOutcome out;
  if (key) {
    auto& k = stmt("SELECT body_hash, study_id FROM study_keys WHERE tenant = ?1 AND key = ?2");
    Used u{k};
    k.bind(1, study.tenant).bind(2, key->key);
    if (k.step()) {
      const std::string hash = k.text(0), study_id = k.text(1);
      k.reset();
      if (hash != key->body_hash) {
        out.key_mismatch = true;
        return out;
      }
      if (auto existing = getLocked(study_id)) {
        out.study = *existing;
        out.replayed = true;
        return out;
      }
      auto& del = stmt("DELETE FROM study_keys WHERE tenant = ?1 AND key = ?2");
      Used ud{del};
      del.bind(1, study.tenant).bind(2, key->key);
      del.run();
    }
  }
  study.created_at = utcNow();
  {
    auto& s = stmt(
        "INSERT INTO studies (id, tenant, request, parameters, variants, created_at) VALUES (?1, "
        "?2, ?3, ?4, ?5, ?6)");
    Used u{s};
    s.bind(1, study.id)
        .bind(2, study.tenant)
        .bind(3, dumpJson(study.request))
        .bind(4, dumpJson(json(study.parameters)))
        .bind(5, study.variants)
        .bind(6, study.created_at);
    s.run();
  }
  if (key) {
    auto& k = stmt(
        "INSERT INTO study_keys (tenant, key, body_hash, study_id, created_at) VALUES (?1, ?2, "
        "?3, ?4, ?5)");
    Used u{k};
    k.bind(1, study.tenant)
        .bind(2, key->key)
        .bind(3, key->body_hash)
        .bind(4, study.id)
        .bind(5, study.created_at);
    k.run();
  }
  tx.commit();
  out.study = std::move(study);
  return out;
}

void StudyStore::addJob(const std::string& study_id, const StudyJobRecord& job) {
  std::lock_guard lock(mutex_);
  auto& s = stmt(
      "INSERT INTO study_jobs (study_id, position, job_id, assignment) VALUES (?1, ?2, ?3, ?4)");
  Used u{s};
  s.bind(1, study_id).bind(2, job.position).bind(3, job.job_id).bind(4, dumpJson(job.assignment));
  s.run();
}

std::vector<StudyJobRecord> StudyStore::jobs(const std::string& study_id) {
  std::lock_guard lock(mutex_);
  auto& s = stmt(
      "SELECT position, job_id, assignment, summary FROM study_jobs WHERE study_id = ?1 ORDER BY "
      "position");
  Used u{s};
  s.bind(1, study_id);
  std::vector<StudyJobRecord> out;
  while (s.step()) {
    StudyJobRecord r;
    r.position = static_cast<int>(s.int64(0));
    r.job_id = s.text(1);
    r.assignment = json::parse(s.text(2));
    if (!s.isNull(3)) r.summary = json::parse(s.text(3));
    out.push_back(std::move(r));
  }
  return out;
}

void StudyStore::saveSummary(const std::string& study_id, int position, const json& summary) {
  std::lock_guard lock(mutex_);
  auto& s = stmt("UPDATE study_jobs SET summary = ?3 WHERE study_id = ?1 AND position = ?2");
  Used u{s};
  s.bind(1, study_id).bind(2, position).bind(3, dumpJson(summary));
  s.run();
}

bool StudyStore::remove(const std::string& id) {
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  for (const char* sql : {"DELETE FROM study_jobs WHERE study_id = ?1",
                          "DELETE FROM study_keys WHERE study_id = ?1"}) {
    auto& s = stmt(sql);
    Used u{s};
    s.bind(1, id);
    s.run();
  }
  auto& s = stmt("DELETE FROM studies WHERE id = ?1");
  {
    Used u{s};
    s.bind(1, id);
    s.run();
  }
  const bool removed = db_->changes() > 0;
  tx.commit();
  return removed;
}

}  // namespace mitralsph::server::storage
