#pragma once
// RFC 9110 Range for one byte range (bytes=a-b, bytes=a-, bytes=-n) and If-Range.
#include <cstdint>
#include <optional>
#include <string_view>

namespace mitralsph::server::http {

struct ByteRange {
  std::uint64_t first = 0;
  std::uint64_t last = 0;  // inclusive
  std::uint64_t length() const { return last - first + 1; }
};

enum class RangeResult { whole, partial, unsatisfiable };

struct RangeDecision {
  RangeResult result = RangeResult::whole;
  ByteRange range;
};

// `range` is the Range header (empty when absent), `if_range` the If-Range header, `etag` the
// file's current entity tag. Multiple ranges and unknown units get the whole file (the RFC
// lets a server ignore Range); a stale If-Range does too.
RangeDecision decideRange(std::string_view range, std::string_view if_range, std::string_view etag,
                          std::uint64_t size);

}  // namespace mitralsph::server::http
