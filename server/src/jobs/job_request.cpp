#include "jobs/job_request.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>

namespace mitralsph::server::jobs {

using nlohmann::json;

namespace {

constexpr int kMaxPriority = 1000;
constexpr std::size_t kMaxTags = 32, kMaxTagLength = 64;

void positiveNumber(const json& limits, const char* key, double& out,
                    std::vector<FieldProblem>& problems) {
  if (!limits.contains(key)) return;
  const json& v = limits[key];
  const std::string ptr = std::string("/limits/") + key;
  if (!v.is_number()) {
    problems.push_back({ptr, "", "type", std::string(key) + " must be a number"});
  } else if (!(v.get<double>() > 0) || !std::isfinite(v.get<double>())) {
    problems.push_back({ptr, "", "exclusiveMinimum",
                        std::string(key) + " must be greater than 0, got " + v.dump()});
  } else {
    out = v.get<double>();
  }
}

}  // namespace

JobRequest parseJobRequest(const json& body) {
  std::vector<FieldProblem> problems;
  JobRequest r;
  if (!body.is_object())
    throw ServiceError(
        ErrorKind::invalid_request, "The body must be a JSON object {\"scene\": {...}, ...}.",
        {{"", "", "type", "expected an object, got " + std::string(body.type_name())}});
  for (const auto& [key, value] : body.items()) {
    if (key != "scene" && key != "priority" && key != "tags" && key != "limits")
      problems.push_back(
          {"/" + key, "", "additionalProperties",
           "unknown field '" + key + "'; a job has scene, priority, tags and limits"});
  }
  if (!body.contains("scene")) {
    problems.push_back(
        {"/scene", "", "required", "scene is required; {} submits the default scene"});
  } else if (!body["scene"].is_object()) {
    problems.push_back({"/scene", "", "type",
                        "scene must be an object (a merge patch on the "
                        "default scene)"});
  } else {
    r.scene = body["scene"];
  }
  if (body.contains("priority")) {
    const json& p = body["priority"];
    if (!p.is_number_integer()) {
      problems.push_back({"/priority", "", "type", "priority must be an integer"});
    } else if (p.get<std::int64_t>() < -kMaxPriority || p.get<std::int64_t>() > kMaxPriority) {
      problems.push_back(
          {"/priority", "", "maximum", "priority must lie in [-1000, 1000], got " + p.dump()});
    } else {
      r.priority = p.get<int>();
    }
  }
  if (body.contains("tags")) {
    const json& t = body["tags"];
    if (!t.is_array()) {
      problems.push_back({"/tags", "", "type", "tags must be an array of strings"});
    } else if (t.size() > kMaxTags) {
      problems.push_back({"/tags", "", "maxItems", "at most 32 tags"});
    } else {
      for (std::size_t i = 0; i < t.size(); ++i) {
        const std::string ptr = "/tags/" + std::to_string(i);
        if (!t[i].is_string())
          problems.push_back({ptr, "", "type", "a tag must be a string"});
        else if (t[i].get<std::string>().empty() || t[i].get<std::string>().size() > kMaxTagLength)
          problems.push_back({ptr, "", "maxLength", "a tag has 1 to 64 characters"});
        else
          r.tags.push_back(t[i].get<std::string>());
      }
    }
  }
  if (body.contains("limits")) {
    const json& l = body["limits"];
    if (!l.is_object()) {
      problems.push_back({"/limits", "", "type", "limits must be an object"});
    } else {
      for (const auto& [key, value] : l.items())
        if (key != "wall_time_s" && key != "memory_mb")
          problems.push_back({"/limits/" + key, "", "additionalProperties",
                              "unknown limit '" + key + "'; limits are wall_time_s and memory_mb"});
      positiveNumber(l, "wall_time_s", r.limits.wall_time_s, problems);
      positiveNumber(l, "memory_mb", r.limits.memory_mb, problems);
    }
  }
  if (!problems.empty())
    throw ServiceError(
        ErrorKind::invalid_request,
        "The job request has " + std::to_string(problems.size()) + " problem(s); see errors.",
        problems);
  return r;
}

std::string bodyHash(const json& body) {
  // FNV-1a 64 over the canonical dump: nlohmann's objects keep their keys sorted.
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : body.dump()) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace mitralsph::server::jobs
