#include "jobs/slurm_array.hpp"

#include <cstdio>
#include <fstream>
#include <random>
#include <stdexcept>

#include "jobs/slurm_state.hpp"

namespace mitralsph::server::jobs {

namespace fs = std::filesystem;

// POSIX sh. The output goes beside the job's files, where a single job's slurm-<id>.out is.
// The read loop keeps each argument whole (IFS= and -r: no splitting, no backslash escapes);
// `exec` lets Slurm's signals reach the solver, which checkpoints on SIGTERM.
const char* const kArrayTaskScript =
    "#!/bin/sh\n"
    "# Written by mitralsph-server: one task of a study's Slurm job array. Line N+1 of the\n"
    "# list file ($1) is the folder of the job that task N runs; its run.args holds the job's\n"
    "# solver command, one argument per line.\n"
    "set -eu\n"
    "folder=$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" \"$1\")\n"
    "if [ -z \"$folder\" ]; then\n"
    "  echo \"mitralsph: task $SLURM_ARRAY_TASK_ID is not in $1\" >&2\n"
    "  exit 1\n"
    "fi\n"
    "cd \"$folder\"\n"
    "exec >>\"slurm-${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}.out\" 2>&1\n"
    "set --\n"
    "while IFS= read -r arg || [ -n \"$arg\" ]; do\n"
    "  set -- \"$@\" \"$arg\"\n"
    "done <run.args\n"
    "exec \"$@\"\n";

namespace {

void writeLines(const fs::path& path, const std::vector<std::string>& lines) {
  for (const auto& l : lines)
    if (l.find('\n') != std::string::npos)
      throw std::runtime_error("a newline in '" + l + "' cannot go into " + path.string());
  fs::create_directories(path.parent_path());
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    for (const auto& l : lines) out << l << '\n';
    if (!out.flush()) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, path);
}

}  // namespace

std::string newArrayToken() {
  static thread_local std::mt19937_64 rng{std::random_device{}()};
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(rng()));
  return buf;
}

fs::path arrayListPath(const SlurmSettings& s, const std::string& token) {
  return s.arrays_dir / (token + ".list");
}

void writeRunArgs(const fs::path& folder, const std::vector<std::string>& argv) {
  writeLines(folder / kRunArgsFile, argv);
}

void writeArrayList(const fs::path& path, const std::vector<fs::path>& folders) {
  std::vector<std::string> lines;
  for (const auto& f : folders) lines.push_back(f.string());
  writeLines(path, lines);
}

std::vector<fs::path> readArrayList(const fs::path& path) {
  std::vector<fs::path> out;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) out.emplace_back(line);
  return out;
}

std::vector<std::string> sbatchArrayCommand(const SlurmSettings& s, const JobLimits& limits,
                                            double wall_s_used, const std::string& token, int tasks,
                                            int limit) {
  std::string array = "--array=0-";
  array += std::to_string(tasks - 1);
  if (limit > 0) {
    array += '%';
    array += std::to_string(limit);
  }
  auto a = sbatchOptions(
      s, limits, wall_s_used,
      {"--job-name=" + slurmArrayName(token), "--chdir=" + s.arrays_dir.string(),
       // Only what the batch script prints before the task script takes over comes here.
       "--output=" + (s.arrays_dir / (token + "_%a.out")).string(), array});
  a.push_back(s.script.string());
  a.push_back(s.array_task_script.string());
  a.push_back(arrayListPath(s, token).string());
  return a;
}

}  // namespace mitralsph::server::jobs
