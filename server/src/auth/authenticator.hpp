#pragma once
// Who is calling: an Authorization header checked against the stored tokens. Looked up on
// every request (no cache), so a revocation by `token revoke` takes effect at once.
#include <optional>
#include <string>
#include <variant>

#include "auth/token.hpp"
#include "storage/tenant_store.hpp"

namespace mitralsph::server::auth {

struct Identity {
  std::string tenant;
  Role role = Role::read;
  std::string token_id;
};

struct Refusal {
  std::string reason;  // for the problem body: what was wrong with the credentials
};

class Authenticator {
 public:
  explicit Authenticator(storage::TenantStore& store) : store_(store) {}
  std::variant<Identity, Refusal> authenticate(const std::optional<std::string>& authorization);

 private:
  storage::TenantStore& store_;
};

}  // namespace mitralsph::server::auth
