#pragma once
#include "app/options.hpp"

namespace mitralsph::server::app {

// Opens the store, resumes interrupted jobs, serves until SIGTERM/SIGINT, then shuts down
// gracefully: stop accepting, end event streams, let running jobs checkpoint and go back to
// the queue, wait for answers in flight. Returns the process exit code.
int runServer(const Options& options);

}  // namespace mitralsph::server::app
