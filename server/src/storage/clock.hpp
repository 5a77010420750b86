#pragma once
#include <string>

namespace mitralsph::server::storage {

// Now as RFC 3339 UTC with milliseconds, e.g. 2024-05-01T12:00:00.123Z.
std::string utcNow();

}  // namespace mitralsph::server::storage
