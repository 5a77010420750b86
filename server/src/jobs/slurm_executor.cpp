#include "jobs/slurm_executor.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <system_error>

#include "jobs/run_problems.hpp"
#include "jobs/slurm_array.hpp"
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

RunReport failedReport(nlohmann::json problem) {
  RunReport r;
  r.end = RunReport::End::failed;
  r.error = std::move(problem);
  return r;
}

// Slurm refused the submission itself (account, partition, limits): it would refuse it again.
bool refusedBySlurm(const CommandResult& r) {
  return r.exit_code > 0 && r.err.find("Batch job submission failed") != std::string::npos;
}

// The Slurm job id in `sbatch --parsable` output ("123" or "123;cluster").
std::string parsableId(const std::string& out) {
  return out.substr(0, out.find_first_of(";\n"));
}

// Jobs of one study with the same sbatch options (the time left) go into one array.
std::string arrayGroupKey(const ActiveJob& j) {
  const auto& t = j.ticket;
  const double left = t.limits.wall_time_s > 0 ? t.limits.wall_time_s - t.wall_s_used : 0;
  return j.study_id + "|" + std::to_string(static_cast<long>(std::ceil(left / 60.0)));
}

}  // namespace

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

std::optional<SlurmJobState> SlurmExecutor::askSacctTask(const std::string& slurm_id,
                                                         const std::string& job_id) {
  // Accounting only: job completion records (sacct --completion) name a task by its raw job
  // id, which says nothing of its index. Without a record the run's own end record decides.
  const auto r = runCommand({settings_.sacct, "--noheader", "--parsable2", "--allocations",
                             "--starttime=2000-01-01", "--jobs=" + slurm_id,
                             "--format=JobID,JobName,State,ExitCode,Reason"});
  if (!r.ok()) return std::nullopt;
  return sacctLineOf(r.out, slurm_id, job_id);
}

void SlurmExecutor::learnArrays(const std::set<std::string>& tokens) {
  for (const auto& token : tokens) {
    if (arrays_.count(token)) continue;
    // Another server of the same Slurm user has its lists in its own data folder.
    const auto folders = readArrayList(arrayListPath(settings_, token));
    if (folders.empty()) continue;
    // The job's folder is jobs/<job id> (storage/job_files.hpp).
    std::vector<std::string> ids;
    for (const auto& f : folders) ids.push_back(f.filename().string());
    arrays_[token] = std::move(ids);
  }
}

void SlurmExecutor::forgetArrays(const std::set<std::string>& tokens_in_slurm) {
  std::set<std::string> referenced = tokens_in_slurm;
  {
    std::lock_guard lock(mutex_);
    for (const auto& [id, t] : tracked_)
      if (!t.array_token.empty()) referenced.insert(t.array_token);
  }
  for (auto it = arrays_.begin(); it != arrays_.end();) {
    if (referenced.count(it->first)) {
      ++it;
      continue;
    }
    std::error_code ec;
    fs::remove(arrayListPath(settings_, it->first), ec);
    array_limits_.erase(it->first);
    it = arrays_.erase(it);
  }
}

int SlurmExecutor::slotsInUse() const {
  int singles = 0;
  std::map<std::string, int> tasks_left;
  for (const auto& [id, t] : tracked_) {
    if (isTerminal(t.phase)) continue;
    if (t.array_token.empty())
      ++singles;
    else
      ++tasks_left[t.array_token];
  }
  int slots = singles;
  for (const auto& [token, n] : tasks_left) {
    const auto it = array_limits_.find(token);
    // An array adopted after a restart: its limit was at most the cap.
    const int limit = it != array_limits_.end() && it->second > 0 ? it->second
                      : settings_.max_running > 0                 ? settings_.max_running
                                                                  : n;
    slots += std::min(n, limit);
  }
  return slots;
}

int SlurmExecutor::submitArray(const std::vector<ActiveJob>& jobs, int limit) {
  std::vector<const ActiveJob*> members;
  for (const ActiveJob& job : jobs) {
    const JobTicket& t = job.ticket;
    const fs::path scene = t.folder / "scene.json";
    try {
      writeScene(scene, t.scene);
      writeRunArgs(t.folder,
                   solverCommand(settings_, t, scene, runLogPathOf(t), t.folder / "frames"));
      members.push_back(&job);
    } catch (const std::exception& e) {
      lifecycle_->reportFinished(t.id, failedReport(storageProblem(e.what())));
    }
  }
  if (members.empty()) return 0;
  const int n = static_cast<int>(members.size());
  if (limit >= n) limit = settings_.max_running > 0 ? n : 0;
  const std::string token = newArrayToken();
  const fs::path list = arrayListPath(settings_, token);
  try {
    std::vector<fs::path> folders;
    for (const ActiveJob* j : members) folders.push_back(j->ticket.folder);
    writeArrayList(list, folders);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "slurm: cannot write the array list %s yet: %s\n", list.c_str(), e.what());
    return 0;
  }
  const JobTicket& first = members.front()->ticket;
  const auto r =
      runCommand(sbatchArrayCommand(settings_, first.limits, first.wall_s_used, token, n, limit));
  if (!r.ok()) {
    std::error_code ec;
    fs::remove(list, ec);
    const std::string why = r.describe("sbatch");
    if (refusedBySlurm(r)) {
      for (const ActiveJob* j : members)
        lifecycle_->reportFinished(
            j->ticket.id, failedReport(problemObject("slurm-submit-refused",
                                                     "The cluster refused the job", 500, why)));
    } else {
      std::fprintf(stderr, "slurm: cannot submit the array of study %s yet: %s\n",
                   members.front()->study_id.c_str(), why.c_str());
    }
    return 0;
  }
  const std::string array_id = parsableId(r.out);
  std::vector<std::string> ids;
  for (int i = 0; i < n; ++i) {
    const ActiveJob& job = *members[static_cast<std::size_t>(i)];
    ids.push_back(job.ticket.id);
    Tracked tr;
    tr.slurm_id = array_id + "_" + std::to_string(i);
    tr.array_token = token;
    tr.log.emplace(runLogPathOf(job.ticket));
    tr.known_frames = job.frames;
    {
      std::lock_guard lock(mutex_);
      tracked_[job.ticket.id] = std::move(tr);
    }
    lifecycle_->reportSubmitted(job.ticket.id, array_id, i);
  }
  arrays_[token] = std::move(ids);
  array_limits_[token] = limit;
  std::fprintf(stderr, "slurm: study %s is Slurm job array %s (%d tasks, %s at once)\n",
               members.front()->study_id.c_str(), array_id.c_str(), n,
               limit > 0 ? std::to_string(limit).c_str() : "all");
  return limit > 0 ? limit : n;
}

bool SlurmExecutor::submit(const ActiveJob& job) {
  const JobTicket& t = job.ticket;
  const fs::path scene = t.folder / "scene.json";
  try {
    writeScene(scene, t.scene);
  } catch (const std::exception& e) {
    lifecycle_->reportFinished(t.id, failedReport(storageProblem(e.what())));
    return false;
  }
  const auto argv = sbatchCommand(settings_, t, scene, runLogPathOf(t), t.folder / "frames");
  const auto r = runCommand(argv);
  if (!r.ok()) {
    const std::string why = r.describe("sbatch");
    if (refusedBySlurm(r)) {
      lifecycle_->reportFinished(
          t.id, failedReport(problemObject("slurm-submit-refused", "The cluster refused the job",
                                           500, why)));
    } else {
      std::fprintf(stderr, "slurm: cannot submit job %s yet: %s\n", t.id.c_str(), why.c_str());
    }
    return false;
  }
  const std::string slurm_id = parsableId(r.out);
  Tracked tr;
  tr.slurm_id = slurm_id;
  tr.log.emplace(runLogPathOf(t));
  tr.known_frames = job.frames;
  {
    std::lock_guard lock(mutex_);
    tracked_[t.id] = std::move(tr);
  }
  lifecycle_->reportSubmitted(t.id, slurm_id, std::nullopt);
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
  // --array: one line per array task, pending ones included ("123_4", not "123_[4-7%2]").
  const auto q = runCommand(
      {settings_.squeue, "--noheader", "--me", "--array", "--states=all", "--format=%i|%j|%T|%r"});
  if (!q.ok()) {
    std::fprintf(stderr, "slurm: %s\n", q.describe("squeue").c_str());
    return;  // nothing is decided on what cannot be seen
  }
  const std::set<std::string> tokens = arrayTokensIn(q.out);
  learnArrays(tokens);
  std::map<std::string, SlurmJobState> states;
  for (auto& s : parseSqueue(q.out, arrays_)) states[s.job_id] = s;
  const bool adopting = first_poll_;
  first_poll_ = false;

  int in_slurm = 0;
  {
    std::lock_guard lock(mutex_);
    in_slurm = slotsInUse();
  }
  // Queued jobs of a study that Slurm does not hold yet, to go in as one array each.
  std::map<std::string, std::vector<ActiveJob>> study_groups;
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
      if (!st && job.status == JobStatus::running)
        st =
            job.scheduler_task
                ? askSacctTask(job.scheduler_job_id + "_" + std::to_string(*job.scheduler_task), id)
                : askSacct(id);
      if (st) {
        // Submitted by an earlier server (or just before it stopped): adopt it.
        Tracked t;
        t.slurm_id = st->slurm_id;
        t.array_token = st->array_token;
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
        if (job.held) continue;  // its study is still being created
        if (!job.study_id.empty()) {
          study_groups[arrayGroupKey(job)].push_back(std::move(job));
          continue;
        }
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
    if (st && job.status == JobStatus::queued && st->phase == SlurmPhase::running) {
      lifecycle_->reportStarted(id);
      job.status = JobStatus::running;
    }
    readLog(job, t);
    // A run that wrote its normal end record has ended (it closed its result first): once
    // squeue no longer lists it, or lists it COMPLETING (its processes being reaped, its slot
    // already given to the next task of its array), it finishes now rather than at Slurm's
    // pace, or the API shows it running beside the task that took its slot (3 running in a
    // study capped at 2, in CI). While squeue says RUNNING it still holds its slot, and the
    // server's count of jobs in Slurm (the cap) keeps it.
    if ((!st || st->state == "COMPLETING") && t.run_end &&
        t.run_end->value("outcome", "") == "finished" && !job.cancel_requested && !t.cancel_sent) {
      SlurmJobState s;
      s.slurm_id = t.slurm_id;
      s.job_id = id;
      s.state = "COMPLETED";
      s.phase = phaseOf(s.state);
      finish(job, t, s);
      tracked_.erase(id);
      continue;
    }
    if (!st) {
      // squeue lists a job until a while after its end; one missing at once is a glitch.
      if (!t.missing_since) t.missing_since = now;
      if (now - *t.missing_since < kSettle) continue;
      st = t.array_token.empty() ? askSacct(id) : askSacctTask(t.slurm_id, id);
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

  // One array per study (and time limit), taking the slots the cap leaves free; a study with
  // one job left to submit goes in as a single job.
  for (auto& [key, group] : study_groups) {
    const int cap = settings_.max_running;
    const int free = cap > 0 ? cap - in_slurm : kMaxArrayTasks;
    if (free <= 0) continue;
    if (group.size() == 1) {
      if (submit(group.front())) ++in_slurm;
      continue;
    }
    if (group.size() > static_cast<std::size_t>(kMaxArrayTasks)) group.resize(kMaxArrayTasks);
    in_slurm += submitArray(group, cap > 0 ? free : 0);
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
  forgetArrays(tokens);
}

}  // namespace mitralsph::server::jobs
