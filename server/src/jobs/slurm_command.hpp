#pragma once
// Runs one scheduler command (sbatch, squeue, sacct, scancel, scontrol) without a shell:
// posix_spawnp with an argv vector, so no argument is ever parsed as shell syntax and nothing a
// user sends can become an option or a second command. Standard input is /dev/null; standard
// output and error are collected; a command that outlives its timeout is killed.
#include <chrono>
#include <string>
#include <vector>

namespace mitralsph::server::jobs {

struct CommandResult {
  int exit_code = -1;  // -1 when it could not start, 128 + N when killed by signal N
  bool timed_out = false;
  std::string out, err;
  bool ok() const { return exit_code == 0 && !timed_out; }
  // "sbatch: exit 1: <stderr's first line>", for logs and problems.
  std::string describe(const std::string& program) const;
};

CommandResult runCommand(const std::vector<std::string>& argv,
                         std::chrono::milliseconds timeout = std::chrono::seconds(30));

}  // namespace mitralsph::server::jobs
