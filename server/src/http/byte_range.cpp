#include "http/byte_range.hpp"

#include <charconv>

namespace mitralsph::server::http {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

bool parseNumber(std::string_view s, std::uint64_t& out) {
  if (s.empty()) return false;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && p == s.data() + s.size();
}

}  // namespace

RangeDecision decideRange(std::string_view range, std::string_view if_range, std::string_view etag,
                          std::uint64_t size) {
  RangeDecision whole;
  range = trim(range);
  if (range.empty()) return whole;
  if (!trim(if_range).empty() && trim(if_range) != etag) return whole;
  constexpr std::string_view kUnit = "bytes=";
  if (range.substr(0, kUnit.size()) != kUnit) return whole;
  std::string_view spec = trim(range.substr(kUnit.size()));
  if (spec.find(',') != std::string_view::npos) return whole;
  const auto dash = spec.find('-');
  if (dash == std::string_view::npos) return whole;
  const std::string_view a = trim(spec.substr(0, dash)), b = trim(spec.substr(dash + 1));
  std::uint64_t first = 0, last = 0;
  RangeDecision d;
  d.result = RangeResult::partial;
  if (a.empty()) {  // suffix: the last n bytes
    std::uint64_t n = 0;
    if (!parseNumber(b, n)) return whole;
    if (n == 0 || size == 0) return {RangeResult::unsatisfiable, {}};
    first = n >= size ? 0 : size - n;
    last = size - 1;
  } else {
    if (!parseNumber(a, first)) return whole;
    if (b.empty()) {
      last = size == 0 ? 0 : size - 1;
    } else {
      if (!parseNumber(b, last) || last < first) return whole;
      if (last >= size) last = size == 0 ? 0 : size - 1;
    }
    if (first >= size) return {RangeResult::unsatisfiable, {}};
  }
  d.range = {first, last};
  return d;
}

}  // namespace mitralsph::server::http
