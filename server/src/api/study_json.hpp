#pragma once
// The study resource as JSON and as CSV (api/openapi.yaml, Study and table.csv).
#include <nlohmann/json.hpp>
#include <string>

#include "jobs/study_service.hpp"

namespace mitralsph::server::api {

nlohmann::json studyJson(const jobs::StudyView& study);
// One row per job: id, status, the swept values, wall_s, then per body its summary numbers
// and the peak pressure drop; empty cells where a number is not (yet) known.
std::string studyCsv(const jobs::StudyView& study);

}  // namespace mitralsph::server::api
