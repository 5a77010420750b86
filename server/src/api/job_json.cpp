#include "api/job_json.hpp"

#include <algorithm>

namespace mitralsph::server::api {

using nlohmann::json;

namespace {

json orNull(const std::string& s) {
  return s.empty() ? json(nullptr) : json(s);
}

bool wants(const std::vector<std::string>& fields, const char* name) {
  return std::find(fields.begin(), fields.end(), name) != fields.end();
}

}  // namespace

std::string jobEtag(const jobs::Job& job) {
  return "\"" + job.id + "-" + std::to_string(job.version) + "\"";
}

json jobJson(const jobs::Job& j) {
  const std::string self = "/v1/jobs/" + j.id;
  return {{"id", j.id},
          {"status", std::string(jobs::toString(j.status))},
          {"progress", j.progress.fraction},
          {"sim_time", j.progress.sim_time},
          {"end_time", j.end_time},
          {"step", j.progress.step},
          {"steps_per_s", j.progress.steps_per_s},
          {"eta_s", j.progress.eta_s ? json(*j.progress.eta_s) : json(nullptr)},
          {"priority", j.priority},
          {"tags", j.tags},
          {"limits", j.limits.toJson()},
          {"particles", j.particles},
          {"memory_estimate_mb", j.memory_bytes / (1024.0 * 1024.0)},
          {"frames", j.frames},
          {"attempts", j.attempts},
          {"created_at", j.created_at},
          {"started_at", orNull(j.started_at)},
          {"finished_at", orNull(j.finished_at)},
          {"error", j.error},
          {"links",
           {{"self", self},
            {"events", self + "/events"},
            {"snapshots", self + "/snapshots"},
            {"result", self + "/result"},
            {"xdmf", self + "/result.xmf"},
            {"cancel", self + "/cancel"}}}};
}

json snapshotListJson(const std::string& job_id, const std::vector<jobs::FrameRecord>& frames) {
  json list = json::array();
  for (const auto& f : frames)
    list.push_back({{"index", f.index},
                    {"time", f.time},
                    {"step", f.step},
                    {"url", "/v1/jobs/" + job_id + "/snapshots/" + std::to_string(f.index)}});
  return {{"job", job_id}, {"frames", list}};
}

json frameJson(const FrameArrays& f, const std::vector<std::string>& fields, int stride) {
  const std::size_t n = f.id.size();
  std::vector<std::size_t> keep;
  keep.reserve(n);
  for (std::size_t i = 0; i < n; ++i)
    if (stride <= 1 || f.id[i] % stride == 0) keep.push_back(i);
  if (n == 0 && stride <= 1) {
    // No ids were read: every particle counts.
    const std::size_t m = std::max({f.position.size() / 2, f.velocity.size() / 2, f.pressure.size(),
                                    f.density.size(), f.kind.size()});
    for (std::size_t i = 0; i < m; ++i) keep.push_back(i);
  }
  json out = {{"frame", f.info.index},
              {"time", f.info.time},
              {"step", f.info.step},
              {"count", keep.size()},
              {"stride", std::max(stride, 1)}};
  json units = json::object();
  auto vec2 = [&](const std::vector<Real>& a, const char* name, const char* unit) {
    if (!wants(fields, name)) return;
    json arr = json::array();
    for (auto i : keep)
      if (2 * i + 1 < a.size()) arr.push_back({a[2 * i], a[2 * i + 1]});
    out[name] = std::move(arr);
    units[name] = unit;
  };
  auto scalar = [&](const auto& a, const char* name, const char* unit) {
    if (!wants(fields, name)) return;
    json arr = json::array();
    for (auto i : keep)
      if (i < a.size()) arr.push_back(a[i]);
    out[name] = std::move(arr);
    if (unit[0]) units[name] = unit;
  };
  vec2(f.position, "position", "m");
  vec2(f.velocity, "velocity", "m/s");
  scalar(f.pressure, "pressure", "Pa");
  scalar(f.density, "density", "kg/m^3");
  scalar(f.kind, "kind", "");
  scalar(f.id, "id", "");
  if (wants(fields, "stress")) {
    json arr = json::array();
    if (f.stress.size() >= 4 * n)
      for (auto i : keep)
        arr.push_back(
            {f.stress[4 * i], f.stress[4 * i + 1], f.stress[4 * i + 2], f.stress[4 * i + 3]});
    out["stress"] = std::move(arr);
    units["stress"] = "Pa";
  }
  out["units"] = units;
  return out;
}

}  // namespace mitralsph::server::api
