#include "auth/authenticator.hpp"

#include <cctype>

namespace mitralsph::server::auth {

namespace {

bool startsWithBearer(const std::string& h) {
  static constexpr std::string_view kScheme = "bearer ";
  if (h.size() < kScheme.size()) return false;
  for (std::size_t i = 0; i < kScheme.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(h[i])) != kScheme[i]) return false;
  return true;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

}  // namespace

std::variant<Identity, Refusal> Authenticator::authenticate(
    const std::optional<std::string>& authorization) {
  if (!authorization || authorization->empty())
    return Refusal{"no Authorization header; send 'Authorization: Bearer <token>'"};
  if (!startsWithBearer(*authorization))
    return Refusal{"the Authorization header must use the Bearer scheme"};
  const auto parts = splitToken(trim(std::string_view(*authorization).substr(7)));
  if (!parts) return Refusal{"the bearer token is not one this server issues"};
  const auto record = store_.findToken(parts->id);
  // Unknown id and wrong secret read the same, so neither tells which ids exist.
  if (!record || !sameHash(hashSecret(record->salt, parts->secret), record->hash))
    return Refusal{"the bearer token is not valid"};
  if (record->revoked_at) return Refusal{"the bearer token has been revoked"};
  const auto role = parseRole(record->role);
  if (!role) return Refusal{"the bearer token has an unknown role"};
  return Identity{record->tenant, *role, record->id};
}

}  // namespace mitralsph::server::auth
