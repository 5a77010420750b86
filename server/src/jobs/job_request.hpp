#pragma once
// The submit body {"scene", "priority", "tags", "limits"}: checked field by field, every
// problem listed with its JSON pointer. The scene itself is checked by the scene module.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "jobs/errors.hpp"
#include "jobs/job.hpp"

namespace mitralsph::server::jobs {

struct JobRequest {
  nlohmann::json scene;  // the merge patch, as submitted
  int priority = 0;
  std::vector<std::string> tags;
  JobLimits limits;
};

// Throws ServiceError(invalid_request) listing every problem.
JobRequest parseJobRequest(const nlohmann::json& body);

// A stable hash of a JSON body (keys are sorted), for Idempotency-Key comparisons.
std::string bodyHash(const nlohmann::json& body);

}  // namespace mitralsph::server::jobs
