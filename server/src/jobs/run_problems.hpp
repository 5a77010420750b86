#pragma once
// The problem objects stored as a failed job's `error` (RFC 9457 shape), one per way a run
// can fail. Kept with the jobs because they outlive any request.
#include <nlohmann/json.hpp>
#include <string>

#include "mitralsph/scene/scene_json.hpp"
#include "mitralsph/sim/diagnosis.hpp"

namespace mitralsph::server::jobs {

inline constexpr const char* kProblemPrefix = "urn:mitralsph:problem:";

nlohmann::json problemObject(const std::string& slug, const std::string& title, unsigned status,
                             const std::string& detail);
nlohmann::json divergedProblem(const Diagnosis& d);
nlohmann::json wallTimeProblem(double limit_s, double used_s);
nlohmann::json runErrorProblem(const std::string& what);
nlohmann::json sceneRefusedProblem(const SceneError& e);
nlohmann::json storageProblem(const std::string& what);

}  // namespace mitralsph::server::jobs
