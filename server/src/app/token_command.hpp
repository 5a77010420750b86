#pragma once
// `mitralsph-server token create|list|revoke`: bearer-token management on the data folder's
// store. Safe while the server runs (the server reads tokens on every request).
#include <string>
#include <vector>

namespace mitralsph::server::app {

// `args` are the words after "token". Returns the process exit code.
int runTokenCommand(const std::vector<std::string>& args);

}  // namespace mitralsph::server::app
