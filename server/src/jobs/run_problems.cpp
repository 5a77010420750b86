#include "jobs/run_problems.hpp"

#include <cstdio>

namespace mitralsph::server::jobs {

nlohmann::json problemObject(const std::string& slug, const std::string& title, unsigned status,
                             const std::string& detail) {
  return {{"type", std::string(kProblemPrefix) + slug},
          {"title", title},
          {"status", status},
          {"detail", detail}};
}

nlohmann::json divergedProblem(const Diagnosis& d) {
  auto p = problemObject("diverged", "The simulation became unstable", 422,
                         d.message.empty() ? d.reason : d.message);
  p["diagnosis"] = d.toJson();
  p["step"] = d.step;
  p["time"] = d.time;
  return p;
}

nlohmann::json wallTimeProblem(double limit_s, double used_s) {
  char buf[160];
  std::snprintf(buf, sizeof buf,
                "The job ran %.1f s, past its wall-time limit of %.1f s (limits.wall_time_s).",
                used_s, limit_s);
  auto p = problemObject("wall-time-exceeded", "Wall-time limit exceeded", 422, buf);
  p["limit_s"] = limit_s;
  return p;
}

nlohmann::json runErrorProblem(const std::string& what) {
  return problemObject("run-error", "The simulation stopped with an error", 500, what);
}

nlohmann::json sceneRefusedProblem(const SceneError& e) {
  auto p = problemObject("scene-not-runnable", "The solver cannot run this scene", 422,
                         "The scene passed validation but the solver refused it; see errors.");
  nlohmann::json errors = nlohmann::json::array();
  for (const auto& sp : e.problems())
    errors.push_back(
        {{"pointer", "/scene" + sp.pointer}, {"rule", sp.rule}, {"message", sp.message}});
  p["errors"] = errors;
  return p;
}

nlohmann::json storageProblem(const std::string& what) {
  return problemObject("storage-error", "The job's files could not be written", 507,
                       what + " (is the data folder writable, is the disk full?)");
}

}  // namespace mitralsph::server::jobs
