#include "jobs/slurm_executor.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <system_error>

#include "jobs/run_problems.hpp"
#include "jobs/slurm_command.hpp"

namespace mitralsph::server::jobs {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// A job that dies without its run's end record (killed, node lost) may be requeued a moment
// later: by Slurm after a node failure, by an administrator with `scontrol requeue`. Such an
// end is taken as final only once Slurm has kept it this long; a run that wrote its end
// record, and a cancel the user asked for, end at once.
constexpr auto kSettle = std::chrono::seconds(5);

Progress progressFrom(const nlohmann::json& r) {
  Progress p;
  p.sim_time = r.value("sim_time", 0.0);
  p.end_time = r.value("end_time", 0.0);
  p.fraction = r.value("fraction", 0.0);
  p.step = r.value("step", 0L);
  p.steps_per_s = r.value("steps_per_s", 0.0);
  p.eta_s = r.value("eta_s", 0.0);
  p.particles = r.value("particles", 0L);
  return p;
}

// Scene first to a temporary name: a node that starts early never reads half a file.
void writeScene(const fs::path& path, const nlohmann::json& scene) {
  fs::create_directories(path.parent_path());
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << scene.dump(2) << "\n";
    if (!out.flush()) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, path);
}

std::string runLogPathOf(const JobTicket& t) {
  return (t.folder / "events.ndjson").string();
}

}  // namespace

std::vector<std::string> sbatchCommand(const SlurmSettings& s, const JobTicket& t,
                                       const fs::path& scene, const fs::path& run_log,
                                       const fs::path& frames) {
  const int cpus = s.cpus_per_task < 1 ? 1 : s.cpus_per_task;
  std::vector<std::string> a = {s.sbatch,
                                "--parsable",
                                "--job-name=" + slurmJobName(t.id),
                                "--chdir=" + t.folder.string(),
                                "--output=" + (t.folder / "slurm-%j.out").string(),
                                "--open-mode=append",
                                "--requeue",
                                "--nodes=1",
                                "--ntasks=1",
                                "--cpus-per-task=" + std::to_string(cpus)};
  if (!s.partition.empty()) a.push_back("--partition=" + s.partition);
  if (!s.account.empty()) a.push_back("--account=" + s.account);
  if (t.limits.wall_time_s > 0) {
    const double left_s = std::max(1.0, t.limits.wall_time_s - t.wall_s_used);
    a.push_back("--time=" + std::to_string(static_cast<long>(std::ceil(left_s / 60.0))));
  }
  for (const auto& e : s.extra) a.push_back(e);
  for (const std::string& arg :
       {s.script.string(), s.solver.string(), std::string("run"), scene.string(), std::string("-o"),
        t.result.string(), std::string("--checkpoint"), t.checkpoint.string(),
        std::string("--checkpoint-interval-s"), std::to_string(s.checkpoint_interval_s),
        std::string("--resume-if-checkpoint"), std::string("--events"), run_log.string(),
        std::string("--frames"), frames.string(), std::string("--threads"), std::to_string(cpus)})
    a.push_back(arg);
  return a;
}

SlurmExecutor::SlurmExecutor(SlurmSettings settings) : settings_(std::move(settings)) {}

SlurmExecutor::~SlurmExecutor() {
  shutdown();
}

void SlurmExecutor::start(JobLifecycle& lifecycle) {
  lifecycle_ = &lifecycle;
  thread_ = std::jthread([this](std::stop_token st) { pollLoop(st); });
}

void SlurmExecutor::notifyQueued() {
  {
    std::lock_guard lock(mutex_);
    work_hint_ = true;
  }
  wake_.notify_all();
}

bool SlurmExecutor::cancel(const std::string& id) {
  std::string slurm_id;
  {
    std::lock_guard lock(mutex_);
    auto it = tracked_.find(id);
    if (it == tracked_.end() || it->second.cancel_sent) return it != tracked_.end();
    it->second.cancel_sent = true;
    slurm_id = it->second.slurm_id;
  }
  const auto r = runCommand({settings_.scancel, slurm_id});
  if (!r.ok())
    std::fprintf(stderr, "slurm: cannot cancel job %s (Slurm %s): %s\n", id.c_str(),
                 slurm_id.c_str(), r.describe("scancel").c_str());
  return true;
}

void SlurmExecutor::shutdown() {
  if (!thread_.joinable()) return;
  thread_.request_stop();
  wake_.notify_all();
  thread_.join();
}

void SlurmExecutor::pollLoop(std::stop_token stop) {
  const auto interval = std::chrono::duration<double>(settings_.poll_s);
  while (!stop.stop_requested()) {
    try {
      pollOnce();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "slurm: poll failed: %s\n", e.what());
    }
    std::unique_lock lock(mutex_);
    wake_.wait_for(lock, stop, interval, [this] { return work_hint_; });
    work_hint_ = false;
  }
}

std::optional<SlurmJobState> SlurmExecutor::askSacct(const std::string& job_id) {
  const std::string name = "--name=" + slurmJobName(job_id);
  // Accounting (slurmdbd) first; a cluster without it may still keep job completion records.
  for (const bool completion : {false, true}) {
    std::vector<std::string> argv = {settings_.sacct, "--noheader", "--parsable2"};
    if (completion)
      argv.insert(argv.end(), {"--completion", name, "--format=JobIDRaw,JobName,State,ExitCode"});
    else
      argv.insert(argv.end(), {"--allocations", "--starttime=2000-01-01", name,
                               "--format=JobIDRaw,JobName,State,ExitCode,Reason"});
    const auto r = runCommand(argv);
    if (!r.ok()) continue;
    for (auto& s : parseSacct(r.out))
      if (s.job_id == job_id) return s;
  }
  return std::nullopt;
}

bool SlurmExecutor::submit(const ActiveJob& job) {
  const JobTicket& t = job.ticket;
  const fs::path scene = t.folder / "scene.json";
  try {
    writeScene(scene, t.scene);
  } catch (const std::exception& e) {
    RunReport r;
    r.end = RunReport::End::failed;
    r.error = storageProblem(e.what());
    lifecycle_->reportFinished(t.id, r);
    return false;
  }
  const auto argv = sbatchCommand(settings_, t, scene, runLogPathOf(t), t.folder / "frames");
  const auto r = runCommand(argv);
  if (!r.ok()) {
    const std::string why = r.describe("sbatch");
    // Slurm refused this job (account, partition, limits): it would be refused again.
    if (r.exit_code > 0 && r.err.find("Batch job submission failed") != std::string::npos) {
      RunReport rep;
      rep.end = RunReport::End::failed;
      rep.error = problemObject("slurm-submit-refused", "The cluster refused the job", 500, why);
      lifecycle_->reportFinished(t.id, rep);
    } else {
      std::fprintf(stderr, "slurm: cannot submit job %s yet: %s\n", t.id.c_str(), why.c_str());
    }
    return false;
  }
  std::string slurm_id = r.out.substr(0, r.out.find_first_of(";\n"));
  Tracked tr;
  tr.slurm_id = slurm_id;
  tr.log.emplace(runLogPathOf(t));
  tr.known_frames = job.frames;
  std::lock_guard lock(mutex_);
  tracked_[t.id] = std::move(tr);
  return true;
}

void SlurmExecutor::readLog(ActiveJob& job, Tracked& t) {
  const std::string& id = job.ticket.id;
  std::optional<Progress> last_progress;
  for (const auto& rec : t.log->readNew()) {
    const std::string event = rec.value("event", std::string());
    if (event == "start") {
      t.run_end.reset();
      // Slurm ran the job again (requeue) faster than a poll saw it pending: the attempt
      // that ended still goes back to queued, so attempts and history stay true.
      if (!t.catching_up && t.starts > 0 && !t.requeue_noted && job.status == JobStatus::running) {
        lifecycle_->reportRequeued(id, "requeued by Slurm");
        lifecycle_->reportStarted(id);
      }
      t.requeue_noted = false;
      ++t.starts;
      if (!t.catching_up && !rec.value("resumed", false)) lifecycle_->reportFreshStart(id);
    } else if (event == "progress") {
      last_progress = progressFrom(rec);
      if (!t.catching_up) lifecycle_->reportProgress(id, *last_progress);
    } else if (event == "frame") {
      FrameInfo f;
      f.index = rec.value("index", 0);
      f.time = rec.value("time", 0.0);
      f.step = rec.value("step", 0L);
      // After a restart the store already has the frames an earlier server announced.
      if (!t.catching_up || f.index >= t.known_frames) lifecycle_->reportFrame(id, f);
    } else if (event == "end") {
      t.run_end = rec;
    }
  }
  if (t.catching_up && last_progress) lifecycle_->reportProgress(id, *last_progress);
  t.catching_up = false;
}

void SlurmExecutor::finish(const ActiveJob& job, Tracked& t, const SlurmJobState& s) {
  const std::string& id = job.ticket.id;
  const SlurmEnd end = decideEnd(s, t.run_end, job.ticket.limits.wall_time_s);
  RunReport r;
  r.end = end.kind == EndKind::succeeded   ? RunReport::End::succeeded
          : end.kind == EndKind::cancelled ? RunReport::End::cancelled
                                           : RunReport::End::failed;
  r.error = end.error;
  if (t.run_end) r.wall_s = t.run_end->value("wall_s", 0.0);
  if (job.status == JobStatus::queued && r.end != RunReport::End::cancelled)
    lifecycle_->reportStarted(id);
  lifecycle_->reportFinished(id, r);
  // The node has closed the result: frames are served from it now.
  std::error_code ec;
  fs::remove_all(job.ticket.folder / "frames", ec);
}

void SlurmExecutor::pollOnce() {
  const auto active = lifecycle_->activeJobs();
  const auto q =
      runCommand({settings_.squeue, "--noheader", "--me", "--states=all", "--format=%i|%j|%T|%r"});
  if (!q.ok()) {
    std::fprintf(stderr, "slurm: %s\n", q.describe("squeue").c_str());
    return;  // nothing is decided on what cannot be seen
  }
  std::map<std::string, SlurmJobState> states;
  for (auto& s : parseSqueue(q.out)) states[s.job_id] = s;
  const bool adopting = first_poll_;
  first_poll_ = false;

  int in_slurm = 0;
  {
    std::lock_guard lock(mutex_);
    for (const auto& [id, t] : tracked_)
      if (!isTerminal(t.phase)) ++in_slurm;
  }
  std::set<std::string> active_ids;
  const auto now = Clock::now();
  for (ActiveJob job : active) {
    const std::string id = job.ticket.id;
    active_ids.insert(id);
    std::optional<SlurmJobState> st;
    if (auto it = states.find(id); it != states.end()) st = it->second;

    std::unique_lock lock(mutex_);
    auto it = tracked_.find(id);
    if (it == tracked_.end()) {
      if (!st && job.status == JobStatus::running) st = askSacct(id);
      if (st) {
        // Submitted by an earlier server (or just before it stopped): adopt it.
        Tracked t;
        t.slurm_id = st->slurm_id;
        t.log.emplace(runLogPathOf(job.ticket));
        t.catching_up = true;
        t.known_frames = job.frames;
        t.phase = st->phase;
        it = tracked_.emplace(id, std::move(t)).first;
        if (!isTerminal(st->phase)) ++in_slurm;
        if (adopting)
          std::fprintf(stderr, "slurm: job %s is Slurm job %s (%s)\n", id.c_str(),
                       st->slurm_id.c_str(), st->state.c_str());
      } else if (job.status == JobStatus::queued) {
        if (settings_.max_running > 0 && in_slurm >= settings_.max_running) continue;
        lock.unlock();
        if (submit(job)) ++in_slurm;
        continue;
      } else {
        // Running here, unknown to Slurm: its run is lost; it goes back to be submitted again
        // and resumes from its checkpoint.
        lock.unlock();
        lifecycle_->reportRequeued(id, "lost by Slurm");
        continue;
      }
    }
    Tracked& t = it->second;
    if (!st) {
      // squeue lists a job until a while after its end; one missing at once is a glitch.
      if (!t.missing_since) t.missing_since = now;
      if (now - *t.missing_since < kSettle) continue;
      st = askSacct(id);
    } else {
      t.missing_since.reset();
    }
    if (!st) {
      // Slurm has forgotten the job and keeps no record: the run's own end decides, else
      // it is run again from its checkpoint.
      if (t.run_end) {
        SlurmJobState s;
        s.slurm_id = t.slurm_id;
        s.job_id = id;
        s.state = t.run_end->value("outcome", "") == "finished" ? "COMPLETED" : "FAILED";
        s.phase = phaseOf(s.state);
        finish(job, t, s);
      } else if (job.status == JobStatus::running) {
        lock.unlock();
        lifecycle_->reportRequeued(id, "lost by Slurm");
        lock.lock();
      }
      tracked_.erase(id);
      continue;
    }
    t.slurm_id = st->slurm_id;
    if (job.status == JobStatus::queued && st->phase == SlurmPhase::running) {
      lifecycle_->reportStarted(id);
      job.status = JobStatus::running;
    }
    readLog(job, t);
    if (st->phase == SlurmPhase::pending) {
      t.ended_since.reset();
      if (job.status == JobStatus::running) {
        t.run_end.reset();
        lifecycle_->reportRequeued(id, "requeued by Slurm");
        t.requeue_noted = true;
      }
    } else if (isTerminal(st->phase)) {
      if (!t.ended_since) t.ended_since = now;
      const bool explained = t.run_end || (st->phase == SlurmPhase::cancelled &&
                                           (job.cancel_requested || t.cancel_sent));
      if (explained || now - *t.ended_since >= kSettle) {
        finish(job, t, *st);
        tracked_.erase(id);
        continue;
      }
    } else {
      t.ended_since.reset();
    }
    t.phase = st->phase;
  }

  // Jobs that ended in the store meanwhile (cancelled while Slurm held them): make sure Slurm
  // lets them go, then forget them.
  std::vector<std::string> to_cancel;
  {
    std::lock_guard lock(mutex_);
    for (auto it = tracked_.begin(); it != tracked_.end();) {
      if (active_ids.count(it->first)) {
        ++it;
        continue;
      }
      auto st = states.find(it->first);
      if (st == states.end() || isTerminal(st->second.phase)) {
        it = tracked_.erase(it);
        continue;
      }
      if (!it->second.cancel_sent) {
        it->second.cancel_sent = true;
        to_cancel.push_back(it->second.slurm_id);
      }
      ++it;
    }
  }
  for (const auto& slurm_id : to_cancel) runCommand({settings_.scancel, slurm_id});
}

}  // namespace mitralsph::server::jobs
