// A study's Slurm job array without a cluster: array tasks in squeue/sacct mapped to jobs
// through the array's list, the array's sbatch argv, and the task script run for real with sh
// on a list and a run.args holding shell syntax that must reach the command verbatim.
#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "jobs/slurm_array.hpp"
#include "jobs/slurm_command.hpp"
#include "jobs/slurm_state.hpp"

namespace mitralsph::server::jobs {
namespace {

namespace fs = std::filesystem;

TEST(SlurmArray, SqueueTasksAreTheJobsTheirListNames) {
  const ArrayTasks arrays = {{"00aa", {"1111", "2222", "3333"}}};
  const std::string text =
      "7_0|mitralsph-array-00aa|RUNNING|None\n"
      "7_1|mitralsph-array-00aa|RUNNING|None\n"
      "7_2|mitralsph-array-00aa|PENDING|JobArrayTaskLimit\n"
      "7_3|mitralsph-array-00aa|PENDING|JobArrayTaskLimit\n"  // past the list: not ours
      "8_0|mitralsph-array-00bb|RUNNING|None\n"               // another server's array
      "9|mitralsph-4444|RUNNING|None\n";
  const auto v = parseSqueue(text, arrays);
  ASSERT_EQ(v.size(), 4u);
  EXPECT_EQ(v[0].job_id, "1111");
  EXPECT_EQ(v[0].slurm_id, "7_0");
  EXPECT_EQ(v[0].array_token, "00aa");
  EXPECT_EQ(v[2].job_id, "3333");
  EXPECT_EQ(v[2].phase, SlurmPhase::pending);
  EXPECT_EQ(v[2].reason, "JobArrayTaskLimit");
  EXPECT_EQ(v[3].job_id, "4444");
  EXPECT_EQ(v[3].array_token, "");
  EXPECT_EQ(arrayTokensIn(text), (std::set<std::string>{"00aa", "00bb"}));
  // Without its list an array's tasks are nobody's.
  EXPECT_EQ(parseSqueue(text).size(), 1u);
}

TEST(SlurmArray, AResubmissionAsASingleJobBeatsTheArrayTask) {
  const ArrayTasks arrays = {{"00aa", {"1111", "2222"}}};
  const auto v = parseSqueue(
      "7_1|mitralsph-array-00aa|FAILED|None\n"
      "12|mitralsph-2222|RUNNING|None\n",
      arrays);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].slurm_id, "12");
  EXPECT_EQ(v[0].phase, SlurmPhase::running);
}

TEST(SlurmArray, SacctLineOfATaskIsFoundByItsId) {
  const std::string text =
      "7_0|mitralsph-array-00aa|COMPLETED|0:0|None\n"
      "7_1|mitralsph-array-00aa|FAILED|1:0|NonZeroExitCode\n"
      "7_1.batch|batch|FAILED|1:0|\n";
  const auto s = sacctLineOf(text, "7_1", "2222");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->job_id, "2222");
  EXPECT_EQ(s->phase, SlurmPhase::failed);
  EXPECT_EQ(s->exit_code, "1:0");
  EXPECT_FALSE(sacctLineOf(text, "7_2", "3333"));
  EXPECT_FALSE(sacctLineOf("7_2|somebody|COMPLETED|0:0|None\n", "7_2", "3333"));
}

TEST(SlurmArray, SbatchArgvIsOneArrayWithItsTaskLimit) {
  SlurmSettings s;
  s.partition = "debug";
  s.extra = {"--qos=short"};
  s.script = "/opt/mitralsph/job.sh";
  s.array_task_script = "/data/slurm-array-task.sh";
  s.arrays_dir = "/data/slurm-arrays";
  JobLimits limits;
  limits.wall_time_s = 150;
  const auto argv = sbatchArrayCommand(s, limits, 0, "00aa", 4, 2);
  auto has = [&](const std::string& a) {
    return std::find(argv.begin(), argv.end(), a) != argv.end();
  };
  EXPECT_EQ(argv.front(), "sbatch");
  EXPECT_TRUE(has("--array=0-3%2"));
  EXPECT_TRUE(has("--job-name=mitralsph-array-00aa"));
  EXPECT_TRUE(has("--requeue"));
  EXPECT_TRUE(has("--time=3"));
  EXPECT_TRUE(has("--partition=debug"));
  // The batch script, then what it execs: the task script and the array's list.
  ASSERT_GE(argv.size(), 3u);
  EXPECT_EQ(argv[argv.size() - 3], "/opt/mitralsph/job.sh");
  EXPECT_EQ(argv[argv.size() - 2], "/data/slurm-array-task.sh");
  EXPECT_EQ(argv.back(), "/data/slurm-arrays/00aa.list");
  for (auto it = argv.begin() + 1; it != argv.end() - 3; ++it)
    EXPECT_EQ(it->rfind("--", 0), 0u) << *it;
  EXPECT_TRUE(std::find(argv.begin(), argv.end(), "--array=0-3") == argv.end());
  const auto unlimited = sbatchArrayCommand(s, limits, 0, "00aa", 4, 0);
  EXPECT_TRUE(std::find(unlimited.begin(), unlimited.end(), "--array=0-3") != unlimited.end());
}

TEST(SlurmArray, TheTaskScriptRunsItsJobsCommandVerbatim) {
  const fs::path dir =
      fs::temp_directory_path() / ("mitralsph-array-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const fs::path script = dir / "task.sh", list = dir / "arrays" / "00aa.list";
  fs::create_directories(dir / "jobs" / "1111");
  fs::create_directories(dir / "jobs" / "2222");
  {
    std::ofstream out(script);
    out << kArrayTaskScript;
  }
  writeArrayList(list, {dir / "jobs" / "1111", dir / "jobs" / "2222"});
  EXPECT_EQ(readArrayList(list).size(), 2u);
  // Shell syntax in an argument stays one argument, unexpanded.
  writeRunArgs(dir / "jobs" / "2222", {"printf", "[%s]\\n", "$(touch pwned)", "a b", "*"});
  EXPECT_THROW(writeRunArgs(dir / "jobs" / "1111", {"echo", "two\nlines"}), std::runtime_error);

  ::setenv("SLURM_ARRAY_JOB_ID", "7", 1);
  ::setenv("SLURM_ARRAY_TASK_ID", "1", 1);
  const auto r = runCommand({"sh", script.string(), list.string()});
  EXPECT_TRUE(r.ok()) << r.describe("task script") << r.err;
  std::ifstream out(dir / "jobs" / "2222" / "slurm-7_1.out");
  std::stringstream got;
  got << out.rdbuf();
  EXPECT_EQ(got.str(), "[$(touch pwned)]\n[a b]\n[*]\n");
  EXPECT_FALSE(fs::exists(dir / "jobs" / "2222" / "pwned"));

  ::setenv("SLURM_ARRAY_TASK_ID", "5", 1);  // not in the list
  EXPECT_FALSE(runCommand({"sh", script.string(), list.string()}).ok());
  ::unsetenv("SLURM_ARRAY_JOB_ID");
  ::unsetenv("SLURM_ARRAY_TASK_ID");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace mitralsph::server::jobs
