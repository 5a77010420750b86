#include "jobs/slurm_state.hpp"

#include <algorithm>
#include <map>
#include <sstream>

#include "jobs/run_problems.hpp"

namespace mitralsph::server::jobs {

namespace {

std::vector<std::string> splitBar(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, '|')) out.push_back(cell);
  if (!line.empty() && line.back() == '|') out.emplace_back();
  return out;
}

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::string normaliseState(const std::string& s) {
  const std::string t = trim(s);
  return t.substr(0, t.find(' '));
}

// "123_4" and "123" order by the number before '_', then the task.
std::pair<long, long> slurmIdKey(const std::string& id) {
  const auto us = id.find('_');
  long job = 0, task = -1;
  try {
    job = std::stol(id.substr(0, us));
    if (us != std::string::npos) task = std::stol(id.substr(us + 1));
  } catch (...) {
  }
  return {job, task};
}

std::vector<SlurmJobState> latestPerJob(std::vector<SlurmJobState> all) {
  std::map<std::string, SlurmJobState> best;
  for (auto& s : all) {
    auto it = best.find(s.job_id);
    if (it == best.end() || slurmIdKey(it->second.slurm_id) <= slurmIdKey(s.slurm_id))
      best[s.job_id] = std::move(s);
  }
  std::vector<SlurmJobState> out;
  for (auto& [id, s] : best) out.push_back(std::move(s));
  return out;
}

template <class Row>
std::vector<SlurmJobState> parseLines(const std::string& text, Row row) {
  std::vector<SlurmJobState> all;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const auto cells = splitBar(line);
    if (auto s = row(cells)) all.push_back(std::move(*s));
  }
  return latestPerJob(std::move(all));
}

std::optional<std::string> hexAfter(std::string_view name, std::string_view prefix) {
  if (name.substr(0, prefix.size()) != prefix) return std::nullopt;
  const std::string_view id = name.substr(prefix.size());
  if (id.empty() || id.size() > 64) return std::nullopt;
  for (char c : id)
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return std::nullopt;
  return std::string(id);
}

// The task index of "123_4"; nullopt for "123" and for a pending range ("123_[5-7%2]").
std::optional<int> arrayTaskOf(const std::string& slurm_id) {
  const auto us = slurm_id.find('_');
  if (us == std::string::npos || us + 1 >= slurm_id.size()) return std::nullopt;
  const std::string task = slurm_id.substr(us + 1);
  if (task.size() > 9 || task.find_first_not_of("0123456789") != std::string::npos)
    return std::nullopt;
  return std::stoi(task);
}

}  // namespace

std::string slurmJobName(const std::string& job_id) {
  return std::string(kSlurmNamePrefix) + job_id;
}

std::optional<std::string> jobIdFromSlurmName(std::string_view name) {
  return hexAfter(name, kSlurmNamePrefix);
}

std::string slurmArrayName(const std::string& token) {
  return std::string(kSlurmArrayPrefix) + token;
}

std::optional<std::string> arrayTokenFromSlurmName(std::string_view name) {
  return hexAfter(name, kSlurmArrayPrefix);
}

SlurmPhase phaseOf(std::string_view state) {
  static const std::map<std::string_view, SlurmPhase> kPhases = {
      {"PENDING", SlurmPhase::pending},       {"REQUEUED", SlurmPhase::pending},
      {"REQUEUE_HOLD", SlurmPhase::pending},  {"REQUEUE_FED", SlurmPhase::pending},
      {"CONFIGURING", SlurmPhase::pending},  // nodes still booting for it
      {"RESV_DEL_HOLD", SlurmPhase::pending}, {"RUNNING", SlurmPhase::running},
      {"COMPLETING", SlurmPhase::running},  // its processes are being reaped
      {"SUSPENDED", SlurmPhase::running},     {"STOPPED", SlurmPhase::running},
      {"SIGNALING", SlurmPhase::running},     {"STAGE_OUT", SlurmPhase::running},
      {"RESIZING", SlurmPhase::running},      {"COMPLETED", SlurmPhase::completed},
      {"CANCELLED", SlurmPhase::cancelled},   {"FAILED", SlurmPhase::failed},
      {"TIMEOUT", SlurmPhase::failed},        {"OUT_OF_MEMORY", SlurmPhase::failed},
      {"NODE_FAIL", SlurmPhase::failed},      {"BOOT_FAIL", SlurmPhase::failed},
      {"DEADLINE", SlurmPhase::failed},       {"PREEMPTED", SlurmPhase::failed},
      {"SPECIAL_EXIT", SlurmPhase::failed},   {"REVOKED", SlurmPhase::failed},
  };
  const auto it = kPhases.find(state);
  return it == kPhases.end() ? SlurmPhase::pending : it->second;
}

bool isTerminal(SlurmPhase p) {
  return p == SlurmPhase::completed || p == SlurmPhase::cancelled || p == SlurmPhase::failed;
}

std::vector<SlurmJobState> parseSqueue(const std::string& text, const ArrayTasks& arrays) {
  return parseLines(text, [&](const std::vector<std::string>& c) -> std::optional<SlurmJobState> {
    if (c.size() < 3) return std::nullopt;
    SlurmJobState s;
    s.slurm_id = trim(c[0]);
    const std::string name = trim(c[1]);
    if (auto id = jobIdFromSlurmName(name)) {
      s.job_id = *id;
    } else if (auto token = arrayTokenFromSlurmName(name)) {
      const auto list = arrays.find(*token);
      const auto task = arrayTaskOf(s.slurm_id);
      if (list == arrays.end() || !task || *task >= static_cast<int>(list->second.size()))
        return std::nullopt;
      s.job_id = list->second[static_cast<std::size_t>(*task)];
      if (s.job_id.empty()) return std::nullopt;
      s.array_token = *token;
    } else {
      return std::nullopt;
    }
    s.state = normaliseState(c[2]);
    s.reason = c.size() > 3 ? trim(c[3]) : "";
    s.phase = phaseOf(s.state);
    return s;
  });
}

std::set<std::string> arrayTokensIn(const std::string& text) {
  std::set<std::string> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const auto cells = splitBar(line);
    if (cells.size() < 2) continue;
    if (auto token = arrayTokenFromSlurmName(trim(cells[1]))) out.insert(*token);
  }
  return out;
}

std::optional<SlurmJobState> sacctLineOf(const std::string& text, const std::string& slurm_id,
                                         const std::string& job_id) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const auto c = splitBar(line);
    if (c.size() < 4 || trim(c[0]) != slurm_id) continue;
    const std::string name = trim(c[1]);
    if (!jobIdFromSlurmName(name) && !arrayTokenFromSlurmName(name)) continue;
    SlurmJobState s;
    s.slurm_id = slurm_id;
    s.job_id = job_id;
    s.state = normaliseState(c[2]);
    s.exit_code = trim(c[3]);
    s.reason = c.size() > 4 ? trim(c[4]) : "";
    s.phase = phaseOf(s.state);
    return s;
  }
  return std::nullopt;
}

std::vector<SlurmJobState> parseSacct(const std::string& text) {
  return parseLines(text, [](const std::vector<std::string>& c) -> std::optional<SlurmJobState> {
    if (c.size() < 4) return std::nullopt;
    auto id = jobIdFromSlurmName(trim(c[1]));
    // Steps (123.batch) repeat the job's name; the allocation's line is the job's.
    if (!id || trim(c[0]).find('.') != std::string::npos) return std::nullopt;
    SlurmJobState s;
    s.slurm_id = trim(c[0]);
    s.job_id = *id;
    s.state = normaliseState(c[2]);
    s.exit_code = trim(c[3]);
    s.reason = c.size() > 4 ? trim(c[4]) : "";
    s.phase = phaseOf(s.state);
    return s;
  });
}

nlohmann::json slurmProblem(const SlurmJobState& s) {
  std::string detail = "Slurm job " + s.slurm_id + " ended " + s.state;
  if (!s.reason.empty() && s.reason != "None") detail += " (" + s.reason + ")";
  if (!s.exit_code.empty()) detail += ", exit code " + s.exit_code;
  detail += "; its output is slurm-" + s.slurm_id + ".out in the job's folder.";
  auto p = problemObject(
      "slurm-" +
          [&] {
            std::string slug = s.state;
            std::transform(slug.begin(), slug.end(), slug.begin(),
                           [](unsigned char ch) { return ch == '_' ? '-' : std::tolower(ch); });
            return slug;
          }(),
      "The cluster ended the job", 500, detail);
  p["slurm"] = {
      {"job_id", s.slurm_id}, {"state", s.state}, {"reason", s.reason}, {"exit_code", s.exit_code}};
  return p;
}

SlurmEnd decideEnd(const SlurmJobState& s, const std::optional<nlohmann::json>& run_end,
                   double wall_time_limit_s) {
  const std::string outcome =
      run_end ? run_end->value("outcome", std::string("error")) : std::string();
  if (s.phase == SlurmPhase::cancelled) return {EndKind::cancelled, nullptr};
  if (s.phase == SlurmPhase::completed && outcome == "finished")
    return {EndKind::succeeded, nullptr};
  // The run's own record says why it stopped more precisely than an exit code.
  if (outcome == "diverged" && run_end->contains("diagnosis")) {
    const auto& d = (*run_end)["diagnosis"];
    auto p = problemObject("diverged", "The simulation became unstable", 422,
                           d.value("message", d.value("reason", std::string("unstable"))));
    p["diagnosis"] = d;
    p["step"] = d.value("step", 0L);
    p["time"] = d.value("time", 0.0);
    return {EndKind::failed, p};
  }
  if (outcome == "error")
    return {EndKind::failed, runErrorProblem(run_end->value("message", std::string("unknown")))};
  if (s.state == "TIMEOUT" && wall_time_limit_s > 0) {
    auto p = wallTimeProblem(wall_time_limit_s, run_end ? run_end->value("wall_s", 0.0) : 0.0);
    p["slurm"] = slurmProblem(s)["slurm"];
    return {EndKind::failed, p};
  }
  return {EndKind::failed, slurmProblem(s)};
}

}  // namespace mitralsph::server::jobs
