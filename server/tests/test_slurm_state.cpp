// The Slurm executor's pure parts: state mapping, squeue/sacct parsing, the end decision, the
// sbatch argv (no scene text in it), the shell-free command runner and the run-log tail.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "jobs/slurm_command.hpp"
#include "jobs/slurm_executor.hpp"
#include "jobs/slurm_run_log.hpp"
#include "jobs/slurm_state.hpp"

namespace mitralsph::server::jobs {
namespace {

TEST(SlurmState, MapsTheIssuesStates) {
  EXPECT_EQ(phaseOf("PENDING"), SlurmPhase::pending);
  EXPECT_EQ(phaseOf("REQUEUED"), SlurmPhase::pending);
  EXPECT_EQ(phaseOf("RUNNING"), SlurmPhase::running);
  EXPECT_EQ(phaseOf("COMPLETING"), SlurmPhase::running);
  EXPECT_EQ(phaseOf("COMPLETED"), SlurmPhase::completed);
  EXPECT_EQ(phaseOf("CANCELLED"), SlurmPhase::cancelled);
  for (const char* s : {"FAILED", "TIMEOUT", "OUT_OF_MEMORY", "NODE_FAIL", "PREEMPTED"})
    EXPECT_EQ(phaseOf(s), SlurmPhase::failed) << s;
  // Never end a job on a state name this version does not know.
  EXPECT_EQ(phaseOf("SOME_NEW_STATE"), SlurmPhase::pending);
}

TEST(SlurmState, ParsesSqueueKeepingOursAndTheLatestSlurmJob) {
  const auto v = parseSqueue(
      "41|mitralsph-00ff|COMPLETED|None\n"
      "57|mitralsph-00ff|RUNNING|None\n"
      "58|somebody-else|RUNNING|None\n"
      "59|mitralsph-abc|PENDING|Resources\n"
      "60|mitralsph-NOT-HEX|PENDING|None\n");
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0].job_id, "00ff");
  EXPECT_EQ(v[0].slurm_id, "57");
  EXPECT_EQ(v[0].phase, SlurmPhase::running);
  EXPECT_EQ(v[1].job_id, "abc");
  EXPECT_EQ(v[1].reason, "Resources");
}

TEST(SlurmState, ParsesSacctSkippingStepsAndNormalisingCancelledBy) {
  const auto v = parseSacct(
      "12|mitralsph-1a|CANCELLED by 0|0:15|None\n"
      "12.batch|batch|CANCELLED|0:15|\n"
      "13|mitralsph-2b|OUT_OF_MEMORY|0:125|OutOfMemory\n");
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0].state, "CANCELLED");
  EXPECT_EQ(v[0].phase, SlurmPhase::cancelled);
  EXPECT_EQ(v[1].phase, SlurmPhase::failed);
  EXPECT_EQ(v[1].exit_code, "0:125");
}

SlurmJobState ended(const std::string& state, const std::string& reason = "None") {
  SlurmJobState s;
  s.slurm_id = "7";
  s.job_id = "ab";
  s.state = state;
  s.reason = reason;
  s.exit_code = "1:0";
  s.phase = phaseOf(state);
  return s;
}

TEST(SlurmState, DecidesTheEnd) {
  const nlohmann::json finished = {{"event", "end"}, {"outcome", "finished"}};
  EXPECT_EQ(decideEnd(ended("COMPLETED"), finished, 0).kind, EndKind::succeeded);
  // Exit 0 without the run's own end record is no success.
  EXPECT_EQ(decideEnd(ended("COMPLETED"), std::nullopt, 0).kind, EndKind::failed);
  EXPECT_EQ(decideEnd(ended("CANCELLED"), std::nullopt, 0).kind, EndKind::cancelled);

  const auto oom = decideEnd(ended("OUT_OF_MEMORY", "OutOfMemory"), std::nullopt, 0);
  EXPECT_EQ(oom.kind, EndKind::failed);
  EXPECT_EQ(oom.error["type"], "urn:mitralsph:problem:slurm-out-of-memory");
  EXPECT_NE(oom.error["detail"].get<std::string>().find("OUT_OF_MEMORY (OutOfMemory)"),
            std::string::npos);
  EXPECT_EQ(oom.error["slurm"]["exit_code"], "1:0");

  const nlohmann::json diverged = {
      {"event", "end"},
      {"outcome", "diverged"},
      {"diagnosis", {{"reason", "nan"}, {"message", "NaN in velocity"}, {"step", 12}}}};
  const auto d = decideEnd(ended("FAILED"), diverged, 0);
  EXPECT_EQ(d.error["type"], "urn:mitralsph:problem:diverged");
  EXPECT_EQ(d.error["step"], 12);

  const auto t = decideEnd(ended("TIMEOUT"), std::nullopt, 120);
  EXPECT_EQ(t.error["type"], "urn:mitralsph:problem:wall-time-exceeded");
  EXPECT_EQ(t.error["slurm"]["state"], "TIMEOUT");
}

TEST(SlurmState, SbatchArgvCarriesNoSceneText) {
  SlurmSettings s;
  s.partition = "debug";
  s.account = "lab";
  s.extra = {"--qos=short"};
  s.cpus_per_task = 3;
  s.solver = "/opt/mitralsph/bin/mitralsph";
  s.script = "/opt/mitralsph/job.sh";
  JobTicket t;
  t.id = "0123abcd";
  t.folder = "/shared/data/jobs/0123abcd";
  t.result = t.folder / "0123abcd.h5";
  t.checkpoint = t.folder / "checkpoint.h5";
  t.scene = {{"name", "$(rm -rf /); --wrap=evil"}};
  t.limits.wall_time_s = 150;
  const auto argv =
      sbatchCommand(s, t, t.folder / "scene.json", t.folder / "events.ndjson", t.folder / "frames");
  auto has = [&](const std::string& a) {
    return std::find(argv.begin(), argv.end(), a) != argv.end();
  };
  EXPECT_EQ(argv.front(), "sbatch");
  EXPECT_TRUE(has("--job-name=mitralsph-0123abcd"));
  EXPECT_TRUE(has("--cpus-per-task=3"));
  EXPECT_TRUE(has("--partition=debug"));
  EXPECT_TRUE(has("--account=lab"));
  EXPECT_TRUE(has("--qos=short"));
  EXPECT_TRUE(has("--requeue"));
  EXPECT_TRUE(has("--time=3"));  // 150 s rounded up to whole minutes
  EXPECT_TRUE(has("--resume-if-checkpoint"));
  for (const auto& a : argv) EXPECT_EQ(a.find("rm -rf"), std::string::npos) << a;
  // The script comes after every sbatch option: what follows goes to the script.
  const auto script = std::find(argv.begin(), argv.end(), "/opt/mitralsph/job.sh");
  ASSERT_NE(script, argv.end());
  for (auto it = argv.begin() + 1; it != script; ++it) EXPECT_EQ(it->rfind("--", 0), 0u) << *it;
}

TEST(SlurmCommand, RunsWithoutAShell) {
  // A shell would expand $HOME and run the second command; execvp passes both verbatim.
  const auto r = runCommand({"echo", "$HOME;", "touch", "/tmp/never"});
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.out, "$HOME; touch /tmp/never\n");
  const auto missing = runCommand({"no-such-command-mitralsph"});
  EXPECT_FALSE(missing.ok());
  EXPECT_EQ(missing.exit_code, -1);
  const auto fails = runCommand({"sh", "-c", "echo oops >&2; exit 3"});
  EXPECT_EQ(fails.exit_code, 3);
  EXPECT_EQ(fails.describe("sh"), "sh: exit 3: oops");
  const auto slow = runCommand({"sleep", "5"}, std::chrono::milliseconds(200));
  EXPECT_TRUE(slow.timed_out);
}

TEST(SlurmRunLog, TakesOnlyWholeLines) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("mitralsph-runlog-" + std::to_string(::getpid()) + ".ndjson");
  std::filesystem::remove(path);
  RunLogTail tail(path);
  EXPECT_TRUE(tail.readNew().empty());  // not there yet
  {
    std::ofstream out(path, std::ios::app);
    out << R"({"event":"start"})"
        << "\n"
        << R"({"event":"frame","ind)";
  }
  auto first = tail.readNew();
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(first[0]["event"], "start");
  {
    std::ofstream out(path, std::ios::app);
    out << R"(ex":3})"
        << "\n";
  }
  auto second = tail.readNew();
  ASSERT_EQ(second.size(), 1u);
  EXPECT_EQ(second[0]["index"], 3);
  EXPECT_TRUE(tail.readNew().empty());
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace mitralsph::server::jobs
