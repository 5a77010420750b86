#include "app/executor_setup.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <thread>

#include "jobs/local_executor.hpp"
#include "jobs/slurm_array.hpp"
#include "jobs/slurm_command.hpp"
#include "jobs/slurm_executor.hpp"

namespace mitralsph::server::app {

namespace {

namespace fs = std::filesystem;

// The batch script when the administrator names none: it only runs the solver command the
// server passes, so a site's setup (modules, scratch) goes into its own copy of
// deploy/slurm/mitralsph-job.sh instead.
constexpr const char* kDefaultScript =
    "#!/bin/sh\n"
    "# Written by mitralsph-server: runs the solver command it passes, in the job's folder.\n"
    "# Copy deploy/slurm/mitralsph-job.sh for site setup and pass it as --slurm-script.\n"
    "exec \"$@\"\n";

fs::path defaultSolver() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return "mitralsph";
  for (const fs::path& p : {self.parent_path() / "mitralsph",
                            self.parent_path().parent_path() / "solver" / "mitralsph"})
    if (fs::exists(p)) return p;
  return "mitralsph";
}

std::vector<std::string> splitSpaces(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

}  // namespace

std::unique_ptr<jobs::Executor> makeExecutor(const Options& o, std::string& error) {
  if (o.executor != "slurm") {
    int threads = o.threads_per_job;
    if (threads <= 0)
      threads = std::max(1, static_cast<int>(std::thread::hardware_concurrency()) / o.workers);
    return std::make_unique<jobs::LocalExecutor>(
        o.workers, jobs::LocalRunSettings{threads, o.checkpoint_interval_s});
  }
  jobs::SlurmSettings s;
  s.partition = o.slurm_partition;
  s.account = o.slurm_account;
  s.extra = splitSpaces(o.slurm_extra);
  s.max_running = o.slurm_max_running;
  s.cpus_per_task = o.threads_per_job > 0 ? o.threads_per_job : 1;
  s.checkpoint_interval_s = o.checkpoint_interval_s;
  s.poll_s = o.slurm_poll_s;
  // Nodes run these paths from their own working directory: make them absolute.
  s.solver = fs::absolute(o.solver_bin.empty() ? defaultSolver() : o.solver_bin);
  if (!fs::exists(s.solver)) {
    error = "no solver binary at " + s.solver.string() + " (--solver-bin)";
    return nullptr;
  }
  if (!o.slurm_script.empty()) {
    s.script = fs::absolute(o.slurm_script);
    if (!fs::exists(s.script)) {
      error = "no batch script at " + s.script.string() + " (--slurm-script)";
      return nullptr;
    }
  } else {
    s.script = fs::absolute(o.data / "slurm-job.sh");
    std::ofstream out(s.script, std::ios::trunc);
    out << kDefaultScript;
    if (!out.flush()) {
      error = "cannot write the batch script " + s.script.string();
      return nullptr;
    }
    out.close();
    ::chmod(s.script.c_str(), 0755);
  }
  // A study's job array: each task runs this with the array's list (jobs/slurm_array.hpp).
  s.arrays_dir = fs::absolute(o.data / "slurm-arrays");
  s.array_task_script = fs::absolute(o.data / "slurm-array-task.sh");
  {
    std::error_code ec;
    fs::create_directories(s.arrays_dir, ec);
    std::ofstream out(s.array_task_script, std::ios::trunc);
    out << jobs::kArrayTaskScript;
    if (ec || !out.flush()) {
      error = "cannot write the array task script " + s.array_task_script.string() + " or " +
              s.arrays_dir.string();
      return nullptr;
    }
    out.close();
    ::chmod(s.array_task_script.c_str(), 0755);
  }
  for (const std::string& cmd : {s.sbatch, s.squeue, s.scancel}) {
    const auto r = jobs::runCommand({cmd, "--version"}, std::chrono::seconds(10));
    if (!r.ok()) {
      error = "Slurm's " + cmd + " does not run here (" + r.describe(cmd) +
              "); is slurm-client installed and on PATH?";
      return nullptr;
    }
  }
  return std::make_unique<jobs::SlurmExecutor>(std::move(s));
}

}  // namespace mitralsph::server::app
