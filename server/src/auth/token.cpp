#include "auth/token.hpp"

#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/rand.h>

#include <array>
#include <stdexcept>

namespace mitralsph::server::auth {

namespace {

constexpr std::string_view kPrefix = "msph_";
constexpr std::size_t kIdBytes = 8;
constexpr std::size_t kSecretBytes = 32;

std::string randomHex(std::size_t bytes) {
  std::string raw(bytes, '\0');
  if (RAND_bytes(reinterpret_cast<unsigned char*>(raw.data()), static_cast<int>(bytes)) != 1)
    throw std::runtime_error("OpenSSL RAND_bytes failed: no randomness for a token");
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(2 * bytes);
  for (unsigned char c : raw) {
    out.push_back(kHex[c >> 4]);
    out.push_back(kHex[c & 15]);
  }
  return out;
}

bool isHex(std::string_view s, std::size_t length) {
  if (s.size() != length) return false;
  for (char c : s)
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  return true;
}

}  // namespace

std::optional<Role> parseRole(std::string_view s) {
  if (s == "read") return Role::read;
  if (s == "submit") return Role::submit;
  if (s == "admin") return Role::admin;
  return std::nullopt;
}

const char* toString(Role r) {
  switch (r) {
    case Role::read:
      return "read";
    case Role::submit:
      return "submit";
    case Role::admin:
      return "admin";
  }
  return "read";
}

NewToken generateToken() {
  NewToken t;
  t.id = randomHex(kIdBytes);
  t.secret = randomHex(kSecretBytes);
  t.text = std::string(kPrefix) + t.id + "_" + t.secret;
  return t;
}

std::optional<TokenParts> splitToken(std::string_view text) {
  if (text.substr(0, kPrefix.size()) != kPrefix) return std::nullopt;
  text.remove_prefix(kPrefix.size());
  const auto sep = text.find('_');
  if (sep == std::string_view::npos) return std::nullopt;
  const auto id = text.substr(0, sep), secret = text.substr(sep + 1);
  if (!isHex(id, 2 * kIdBytes) || !isHex(secret, 2 * kSecretBytes)) return std::nullopt;
  return TokenParts{std::string(id), std::string(secret)};
}

std::string newSalt() {
  return randomHex(16);
}

// One SHA-256 rather than a slow password KDF: the secret is 256 random bits, so guessing it
// is hopeless at any hash rate, and a slow KDF would cost every request milliseconds.
std::string hashSecret(std::string_view salt, std::string_view secret) {
  std::array<unsigned char, EVP_MAX_MD_SIZE> md{};
  unsigned int len = 0;
  EVP_MD_CTX* ctx = EVP_MD_CTX_new();
  const bool ok = ctx && EVP_DigestInit_ex(ctx, EVP_sha256(), nullptr) == 1 &&
                  EVP_DigestUpdate(ctx, salt.data(), salt.size()) == 1 &&
                  EVP_DigestUpdate(ctx, secret.data(), secret.size()) == 1 &&
                  EVP_DigestFinal_ex(ctx, md.data(), &len) == 1;
  EVP_MD_CTX_free(ctx);
  if (!ok) throw std::runtime_error("OpenSSL SHA-256 failed");
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  for (unsigned int i = 0; i < len; ++i) {
    out.push_back(kHex[md[i] >> 4]);
    out.push_back(kHex[md[i] & 15]);
  }
  return out;
}

bool sameHash(std::string_view a, std::string_view b) {
  return a.size() == b.size() && CRYPTO_memcmp(a.data(), b.data(), a.size()) == 0;
}

}  // namespace mitralsph::server::auth
