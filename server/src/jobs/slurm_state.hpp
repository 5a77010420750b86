#pragma once
// What Slurm says about a job, and what it means for ours: parsing of squeue/sacct lines and
// the state mapping of issue 7 (PENDING -> queued, RUNNING -> running, COMPLETED ->
// succeeded, FAILED / TIMEOUT / OUT_OF_MEMORY -> failed with Slurm's reason, CANCELLED ->
// cancelled). Pure functions, so the mapping is tested without a cluster.
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace mitralsph::server::jobs {

// The Slurm job name of a job: how the server finds its jobs in squeue and sacct again after a
// restart, even one that came between sbatch and the store noting the Slurm id.
inline constexpr std::string_view kSlurmNamePrefix = "mitralsph-";
std::string slurmJobName(const std::string& job_id);
// The job id in a Slurm job name, or nullopt for jobs that are not ours.
std::optional<std::string> jobIdFromSlurmName(std::string_view name);

// A study's jobs run as one Slurm job array, whose tasks all carry the array's name
// (mitralsph-array-<token>); the token names the list file that says which job task N runs.
inline constexpr std::string_view kSlurmArrayPrefix = "mitralsph-array-";
std::string slurmArrayName(const std::string& token);
std::optional<std::string> arrayTokenFromSlurmName(std::string_view name);
// The job id that each task index runs, per array token.
using ArrayTasks = std::map<std::string, std::vector<std::string>>;

enum class SlurmPhase { pending, running, completed, cancelled, failed };

struct SlurmJobState {
  std::string slurm_id;   // "123", or "123_4" for an array task
  std::string job_id;     // ours, from the name (or the array's list for an array task)
  std::string state;      // Slurm's, normalised: "CANCELLED by 0" -> "CANCELLED"
  std::string reason;     // squeue's %r or sacct's Reason ("None" when none)
  std::string exit_code;  // "0:0" (code:signal) where known
  SlurmPhase phase = SlurmPhase::pending;
  std::string array_token;  // the job array's token for an array task, "" otherwise
};

// Maps Slurm's job state names (squeue %T, sacct State) onto phases; unknown names count as
// pending, so an unfamiliar transient state never ends a job.
SlurmPhase phaseOf(std::string_view state);
bool isTerminal(SlurmPhase p);

// Lines of `squeue --noheader --array --format=%i|%j|%T|%r`, or of `sacct --noheader
// --parsable2 --format=JobIDRaw,JobName,State,ExitCode[,Reason]`: ours only, one per job id,
// the job's latest Slurm job winning (a resubmission has a higher Slurm id). An array task
// ("123_4" named mitralsph-array-<token>) is the job that `arrays` lists at that index; tasks
// of arrays it does not list are left out.
std::vector<SlurmJobState> parseSqueue(const std::string& text, const ArrayTasks& arrays = {});
std::vector<SlurmJobState> parseSacct(const std::string& text);
// The array tokens named in such lines (second column), to look their lists up.
std::set<std::string> arrayTokensIn(const std::string& text);
// The line for Slurm job `slurm_id` ("123" or "123_4", as `sacct -j` was asked) in `sacct
// --noheader --parsable2 --format=JobID,JobName,State,ExitCode[,Reason]` output, as job_id's.
std::optional<SlurmJobState> sacctLineOf(const std::string& text, const std::string& slurm_id,
                                         const std::string& job_id);

// The job's end when Slurm's state is terminal. `run_end` is the end record of the run's log
// for this attempt (nullopt when the process died without writing one).
enum class EndKind { succeeded, failed, cancelled };
struct SlurmEnd {
  EndKind kind = EndKind::failed;
  nlohmann::json error;  // a problem object when failed
};
SlurmEnd decideEnd(const SlurmJobState& s, const std::optional<nlohmann::json>& run_end,
                   double wall_time_limit_s);

// The problem for a job that Slurm ended (its state, reason and exit code in the detail).
nlohmann::json slurmProblem(const SlurmJobState& s);

}  // namespace mitralsph::server::jobs
