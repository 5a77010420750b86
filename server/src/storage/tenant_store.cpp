#include "storage/tenant_store.hpp"

#include "storage/clock.hpp"
#include "storage/migrations.hpp"

namespace mitralsph::server::storage {

namespace {

struct Used {
  Statement& s;
  ~Used() { s.reset(); }
};

constexpr const char* kTokenColumns = "id, name, role, tenant, salt, hash, created_at, revoked_at";

TokenRecord readToken(const Statement& s) {
  TokenRecord t;
  t.id = s.text(0);
  t.name = s.text(1);
  t.role = s.text(2);
  t.tenant = s.text(3);
  t.salt = s.text(4);
  t.hash = s.text(5);
  t.created_at = s.text(6);
  if (!s.isNull(7)) t.revoked_at = s.text(7);
  return t;
}

}  // namespace

TenantStore::TenantStore(const std::filesystem::path& file)
    : db_(std::make_unique<Database>(file)) {
  migrate(*db_);
}

TenantStore::~TenantStore() {
  statements_.clear();
  db_.reset();
}

Statement& TenantStore::stmt(const std::string& sql) {
  for (auto& [text, s] : statements_)
    if (text == sql) {
      s->reset();
      return *s;
    }
  statements_.emplace_back(sql, std::make_unique<Statement>(db_->prepare(sql)));
  return *statements_.back().second;
}

void TenantStore::addToken(const TokenRecord& t) {
  std::lock_guard lock(mutex_);
  auto& s = stmt(
      "INSERT INTO tokens (id, name, role, tenant, salt, hash, created_at) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)");
  Used u{s};
  s.bind(1, t.id).bind(2, t.name).bind(3, t.role).bind(4, t.tenant).bind(5, t.salt);
  s.bind(6, t.hash).bind(7, t.created_at.empty() ? utcNow() : t.created_at);
  s.run();
}

std::optional<TokenRecord> TenantStore::findToken(const std::string& id) {
  std::lock_guard lock(mutex_);
  auto& s = stmt(std::string("SELECT ") + kTokenColumns + " FROM tokens WHERE id = ?1");
  Used u{s};
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return readToken(s);
}

std::vector<TokenRecord> TenantStore::tokens() {
  std::lock_guard lock(mutex_);
  auto& s = stmt(std::string("SELECT ") + kTokenColumns + " FROM tokens ORDER BY created_at, id");
  Used u{s};
  std::vector<TokenRecord> out;
  while (s.step()) out.push_back(readToken(s));
  return out;
}

int TenantStore::revokeById(const std::string& id) {
  std::lock_guard lock(mutex_);
  auto& s = stmt("UPDATE tokens SET revoked_at = ?2 WHERE id = ?1 AND revoked_at IS NULL");
  Used u{s};
  s.bind(1, id).bind(2, utcNow());
  s.run();
  return static_cast<int>(db_->changes());
}

int TenantStore::revokeByName(const std::string& name) {
  std::lock_guard lock(mutex_);
  auto& s = stmt("UPDATE tokens SET revoked_at = ?2 WHERE name = ?1 AND revoked_at IS NULL");
  Used u{s};
  s.bind(1, name).bind(2, utcNow());
  s.run();
  return static_cast<int>(db_->changes());
}

long TenantStore::activeJobs(const std::string& tenant) {
  std::lock_guard lock(mutex_);
  auto& s = stmt("SELECT COUNT(*) FROM jobs WHERE tenant = ?1 AND status IN ('queued', 'running')");
  Used u{s};
  s.bind(1, tenant);
  s.step();
  return static_cast<long>(s.int64(0));
}

double TenantStore::particleSteps(const std::string& tenant, const std::string& day) {
  std::lock_guard lock(mutex_);
  auto& s = stmt("SELECT particle_steps FROM tenant_usage WHERE tenant = ?1 AND day = ?2");
  Used u{s};
  s.bind(1, tenant).bind(2, day);
  return s.step() ? s.real(0) : 0.0;
}

void TenantStore::addParticleSteps(const std::string& tenant, const std::string& day,
                                   double amount) {
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  auto& s = stmt(
      "INSERT INTO tenant_usage (tenant, day, particle_steps) VALUES (?1, ?2, ?3) "
      "ON CONFLICT (tenant, day) DO UPDATE SET particle_steps = particle_steps + ?3");
  Used u{s};
  s.bind(1, tenant).bind(2, day).bind(3, amount);
  s.run();
  tx.commit();
}

}  // namespace mitralsph::server::storage
