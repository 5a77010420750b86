#pragma once
// Builds the executor that --executor names: local worker threads, or a Slurm cluster.
#include <memory>
#include <string>

#include "app/options.hpp"
#include "jobs/executor.hpp"

namespace mitralsph::server::app {

// nullptr with `error` set when the executor cannot work (Slurm's commands missing, no
// solver binary, the batch script unwritable).
std::unique_ptr<jobs::Executor> makeExecutor(const Options& o, std::string& error);

}  // namespace mitralsph::server::app
