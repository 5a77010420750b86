#pragma once
// Bearer tokens: "msph_<id>_<secret>". The id finds the stored record; only a salted hash of
// the secret is stored, so a copy of the store does not hand out working tokens.
#include <optional>
#include <string>
#include <string_view>

namespace mitralsph::server::auth {

// Ordered: each role may do what the roles before it may.
enum class Role { read, submit, admin };

std::optional<Role> parseRole(std::string_view s);
const char* toString(Role r);

struct NewToken {
  std::string id;      // public: shown by `token list`, used by `token revoke --id`
  std::string secret;  // never stored
  std::string text;    // what the client sends after "Bearer "
};

struct TokenParts {
  std::string id;
  std::string secret;
};

NewToken generateToken();
// Splits a presented token; nullopt when it is not of our shape.
std::optional<TokenParts> splitToken(std::string_view text);

std::string newSalt();
// Hex SHA-256 of salt and secret.
std::string hashSecret(std::string_view salt, std::string_view secret);
// Compares in time independent of where the strings differ.
bool sameHash(std::string_view a, std::string_view b);

}  // namespace mitralsph::server::auth
