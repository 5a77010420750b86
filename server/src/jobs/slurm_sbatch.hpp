#pragma once
// What the server hands to sbatch: the executor's settings, the solver command of one job, and
// the sbatch argv of a single job. No shell ever parses these: they are argv vectors of
// options from the server's settings, paths of the server's data folder and hex job ids, so no
// scene field reaches them.
#include <filesystem>
#include <string>
#include <vector>

#include "jobs/executor.hpp"

namespace mitralsph::server::jobs {

struct SlurmSettings {
  std::string partition;           // --partition (empty: the cluster's default)
  std::string account;             // --account
  std::vector<std::string> extra;  // more sbatch options, one argument each
  // This server's jobs that Slurm may run at once (0: no cap); a study's job array gets it as
  // its task limit (--array=0-N%K).
  int max_running = 0;
  int cpus_per_task = 1;  // --cpus-per-task, also the solver's threads
  double checkpoint_interval_s = 60;
  double poll_s = 2;             // squeue and the event logs this often
  std::filesystem::path solver;  // the mitralsph binary, as the nodes see it
  std::filesystem::path script;  // the batch script: runs its arguments
  // Job arrays: the script a task runs (slurm_array.hpp) and the folder of the list files.
  std::filesystem::path array_task_script;
  std::filesystem::path arrays_dir;
  std::string squeue = "squeue", sbatch = "sbatch", sacct = "sacct", scancel = "scancel";
};

// `mitralsph run ...` for the job: absolute paths in its folder, resuming from its checkpoint
// when one exists.
std::vector<std::string> solverCommand(const SlurmSettings& s, const JobTicket& t,
                                       const std::filesystem::path& scene,
                                       const std::filesystem::path& run_log,
                                       const std::filesystem::path& frames);

// `sbatch --parsable`, then `own` (name, folder, output), then the options every job and array
// share: requeue, resources, the time limit left and, last, the site's options.
std::vector<std::string> sbatchOptions(const SlurmSettings& s, const JobLimits& limits,
                                       double wall_s_used, std::vector<std::string> own);

// The sbatch argv for one job: the shared options, its name and folder, then the script and
// the solver command.
std::vector<std::string> sbatchCommand(const SlurmSettings& s, const JobTicket& t,
                                       const std::filesystem::path& scene,
                                       const std::filesystem::path& run_log,
                                       const std::filesystem::path& frames);

}  // namespace mitralsph::server::jobs
