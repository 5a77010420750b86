#pragma once
// A study's jobs as one Slurm job array (issue 7): one sbatch for the study, at most K tasks
// running at once (--array=0-(N-1)%K), each task cancelled, requeued and watched on its own.
//
// An array has one argv for all its tasks, so the task finds its job by its index: before
// sbatch the server writes a list file (line N: the folder of the job that task N runs) and,
// in each job's folder, the job's solver command (run.args, one argument per line). The batch
// script execs kArrayTaskScript with the list file, which changes into the task's folder and
// execs that command. Both files hold only what the server wrote (paths of its data folder,
// its options, hex ids): no scene field reaches them. The array's Slurm name carries a token
// that names its list file, so a restarted server maps tasks to jobs again from squeue alone.
#include <filesystem>
#include <string>
#include <vector>

#include "jobs/slurm_sbatch.hpp"

namespace mitralsph::server::jobs {

// Slurm's default MaxArraySize is 1001 (indices 0..1000); larger studies take several arrays.
inline constexpr int kMaxArrayTasks = 1000;

// The script each task runs, written by the server into its data folder.
extern const char* const kArrayTaskScript;
inline constexpr const char* kRunArgsFile = "run.args";

std::string newArrayToken();
std::filesystem::path arrayListPath(const SlurmSettings& s, const std::string& token);

// Written to a temporary name and renamed: a task that starts early never reads half a file.
// Both throw when a value holds a newline (it would split one line in two).
void writeRunArgs(const std::filesystem::path& folder, const std::vector<std::string>& argv);
void writeArrayList(const std::filesystem::path& path,
                    const std::vector<std::filesystem::path>& folders);
// The folders by task index; empty when the file is missing.
std::vector<std::filesystem::path> readArrayList(const std::filesystem::path& path);

// The sbatch argv of an array of `tasks` tasks, at most `limit` of them running at once (0:
// no limit of its own), all with the same limits.
std::vector<std::string> sbatchArrayCommand(const SlurmSettings& s, const JobLimits& limits,
                                            double wall_s_used, const std::string& token, int tasks,
                                            int limit);

}  // namespace mitralsph::server::jobs
