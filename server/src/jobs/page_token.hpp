#pragma once
// Opaque page tokens (AIP-158): base64url of "v1:SEQ", where SEQ is the submission number
// the next page starts below.
#include <optional>
#include <string>

namespace mitralsph::server::jobs {

std::string encodePageToken(long before_seq);
std::optional<long> decodePageToken(const std::string& token);

}  // namespace mitralsph::server::jobs
