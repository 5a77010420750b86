#include "jobs/slurm_sbatch.hpp"

#include <algorithm>
#include <cmath>

#include "jobs/slurm_state.hpp"

namespace mitralsph::server::jobs {

namespace fs = std::filesystem;

namespace {

int cpusOf(const SlurmSettings& s) {
  return s.cpus_per_task < 1 ? 1 : s.cpus_per_task;
}

}  // namespace

std::vector<std::string> solverCommand(const SlurmSettings& s, const JobTicket& t,
                                       const fs::path& scene, const fs::path& run_log,
                                       const fs::path& frames) {
  return {s.solver.string(),
          "run",
          scene.string(),
          "-o",
          t.result.string(),
          "--checkpoint",
          t.checkpoint.string(),
          "--checkpoint-interval-s",
          std::to_string(s.checkpoint_interval_s),
          "--resume-if-checkpoint",
          "--events",
          run_log.string(),
          "--frames",
          frames.string(),
          "--threads",
          std::to_string(cpusOf(s))};
}

std::vector<std::string> sbatchOptions(const SlurmSettings& s, const JobLimits& limits,
                                       double wall_s_used, std::vector<std::string> own) {
  std::vector<std::string> a = {s.sbatch, "--parsable"};
  for (auto& o : own) a.push_back(std::move(o));
  for (std::string o : {"--open-mode=append", "--requeue", "--nodes=1", "--ntasks=1"})
    a.push_back(std::move(o));
  a.push_back("--cpus-per-task=" + std::to_string(cpusOf(s)));
  if (!s.partition.empty()) a.push_back("--partition=" + s.partition);
  if (!s.account.empty()) a.push_back("--account=" + s.account);
  if (limits.wall_time_s > 0) {
    const double left_s = std::max(1.0, limits.wall_time_s - wall_s_used);
    a.push_back("--time=" + std::to_string(static_cast<long>(std::ceil(left_s / 60.0))));
  }
  for (const auto& e : s.extra) a.push_back(e);
  return a;
}

std::vector<std::string> sbatchCommand(const SlurmSettings& s, const JobTicket& t,
                                       const fs::path& scene, const fs::path& run_log,
                                       const fs::path& frames) {
  auto a = sbatchOptions(s, t.limits, t.wall_s_used,
                         {"--job-name=" + slurmJobName(t.id), "--chdir=" + t.folder.string(),
                          "--output=" + (t.folder / "slurm-%j.out").string()});
  a.push_back(s.script.string());
  for (auto& arg : solverCommand(s, t, scene, run_log, frames)) a.push_back(std::move(arg));
  return a;
}

}  // namespace mitralsph::server::jobs
