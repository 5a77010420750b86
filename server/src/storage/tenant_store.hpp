#pragma once
// Tenants' tokens and usage: the SQL for bearer-token records (salted hashes only) and for
// what a quota counts. Its own connection to the job store's file, so the token commands of
// another process and the server see each other's changes at once (WAL).
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "storage/sqlite.hpp"

namespace mitralsph::server::storage {

struct TokenRecord {
  std::string id;
  std::string name;
  std::string role;
  std::string tenant;
  std::string salt;
  std::string hash;
  std::string created_at;
  std::optional<std::string> revoked_at;
};

class TenantStore {
 public:
  // Creates the file and its schema when they do not exist yet.
  explicit TenantStore(const std::filesystem::path& file);
  ~TenantStore();

  void addToken(const TokenRecord& token);
  std::optional<TokenRecord> findToken(const std::string& id);
  std::vector<TokenRecord> tokens();
  // Marks tokens revoked; returns how many were still active.
  int revokeById(const std::string& id);
  int revokeByName(const std::string& name);

  // Jobs of the tenant that are queued or running.
  long activeJobs(const std::string& tenant);
  double particleSteps(const std::string& tenant, const std::string& day);
  void addParticleSteps(const std::string& tenant, const std::string& day, double amount);

 private:
  Statement& stmt(const std::string& sql);

  std::mutex mutex_;
  std::unique_ptr<Database> db_;
  std::vector<std::pair<std::string, std::unique_ptr<Statement>>> statements_;
};

}  // namespace mitralsph::server::storage
