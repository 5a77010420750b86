#include "api/study_json.hpp"

#include <map>
#include <set>
#include <vector>

namespace mitralsph::server::api {

using nlohmann::json;

namespace {

constexpr const char* kStatuses[] = {"queued", "running",   "succeeded",
                                     "failed", "cancelled", "deleted"};
constexpr const char* kBodyColumns[] = {"max_tip_displacement", "max_opening_angle_deg",
                                        "peak_force"};

std::string statusOf(const jobs::StudyJobView& j) {
  return j.job ? std::string(jobs::toString(j.job->status)) : "deleted";
}

// RFC 4180: quote a cell holding a comma, a quote or a line break.
std::string csvCell(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string csvValue(const json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return csvCell(v.get<std::string>());
  return csvCell(v.dump());
}

}  // namespace

json studyJson(const jobs::StudyView& v) {
  const std::string self = "/v1/studies/" + v.study.id;
  std::map<std::string, long> counts;
  for (const char* s : kStatuses) counts[s] = 0;
  json jobs = json::array();
  bool active = false;
  for (const auto& j : v.jobs) {
    const std::string status = statusOf(j);
    ++counts[status];
    if (j.job && !jobs::isFinal(j.job->status)) active = true;
    jobs.push_back({{"id", j.job_id},
                    {"position", j.position},
                    {"status", status},
                    {"values", j.assignment},
                    {"progress", j.job ? json(j.job->progress.fraction) : json(nullptr)},
                    {"wall_s", j.job ? json(j.job->wall_s) : json(nullptr)},
                    {"error", j.job ? j.job->error : json(nullptr)},
                    {"summary", j.summary},
                    {"links", {{"job", "/v1/jobs/" + j.job_id}}}});
  }
  if (static_cast<int>(v.jobs.size()) < v.study.variants) active = true;
  return {
      {"id", v.study.id},
      {"created_at", v.study.created_at},
      {"status", active ? "active" : "finished"},
      {"parameters", v.study.parameters},
      {"variants", v.study.variants},
      {"counts", counts},
      {"request", v.study.request},
      {"jobs", jobs},
      {"links", {{"self", self}, {"table", self + "/table.csv"}, {"cancel", self + "/cancel"}}}};
}

std::string studyCsv(const jobs::StudyView& v) {
  // Bodies in the order the first summary lists them, then any others (studies that sweep
  // the body list itself).
  std::vector<std::string> bodies;
  std::set<std::string> seen;
  for (const auto& j : v.jobs)
    if (j.summary.is_object() && j.summary.contains("bodies"))
      for (const auto& [name, b] : j.summary["bodies"].items())
        if (seen.insert(name).second) bodies.push_back(name);

  std::string out = "id,status";
  for (const auto& p : v.study.parameters) out += "," + csvCell(p);
  out += ",wall_s";
  for (const auto& b : bodies)
    for (const char* c : kBodyColumns) out += "," + csvCell(b + "." + c);
  out += ",peak_pressure_drop\r\n";
  for (const auto& j : v.jobs) {
    out += csvCell(j.job_id) + "," + statusOf(j);
    for (const auto& p : v.study.parameters)
      out += "," + csvValue(j.assignment.contains(p) ? j.assignment[p] : json(nullptr));
    out +=
        "," + csvValue(j.job && jobs::isFinal(j.job->status) ? json(j.job->wall_s) : json(nullptr));
    const json& s = j.summary;
    for (const auto& b : bodies)
      for (const char* c : kBodyColumns) {
        json cell = nullptr;
        if (s.is_object() && s["bodies"].contains(b) && s["bodies"][b].contains(c))
          cell = s["bodies"][b][c];
        out += "," + csvValue(cell);
      }
    out += "," +
           csvValue(s.is_object() ? s.value("peak_pressure_drop", json(nullptr)) : json(nullptr));
    out += "\r\n";
  }
  return out;
}

}  // namespace mitralsph::server::api
