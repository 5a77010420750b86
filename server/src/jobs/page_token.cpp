#include "jobs/page_token.hpp"

#include <charconv>
#include <string_view>

namespace mitralsph::server::jobs {

namespace {
constexpr std::string_view kAlphabet =
    "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_";
constexpr std::string_view kPrefix = "v1:";
}  // namespace

std::string encodePageToken(long before_seq) {
  const std::string raw = std::string(kPrefix) + std::to_string(before_seq);
  std::string out;
  unsigned bits = 0, acc = 0;
  for (unsigned char c : raw) {
    acc = (acc << 8) | c;
    bits += 8;
    while (bits >= 6) {
      bits -= 6;
      out.push_back(kAlphabet[(acc >> bits) & 63]);
    }
  }
  if (bits > 0) out.push_back(kAlphabet[(acc << (6 - bits)) & 63]);
  return out;
}

std::optional<long> decodePageToken(const std::string& token) {
  std::string raw;
  unsigned bits = 0, acc = 0;
  for (char c : token) {
    const auto pos = kAlphabet.find(c);
    if (pos == std::string_view::npos) return std::nullopt;
    acc = (acc << 6) | static_cast<unsigned>(pos);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      raw.push_back(static_cast<char>((acc >> bits) & 0xff));
    }
  }
  if (raw.substr(0, kPrefix.size()) != kPrefix) return std::nullopt;
  long seq = 0;
  const char* b = raw.data() + kPrefix.size();
  const char* e = raw.data() + raw.size();
  auto [p, ec] = std::from_chars(b, e, seq);
  if (ec != std::errc() || p != e || seq <= 0) return std::nullopt;
  return seq;
}

}  // namespace mitralsph::server::jobs
