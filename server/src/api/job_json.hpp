#pragma once
// The job resource and other response bodies as JSON (api/openapi.yaml, components/schemas).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "jobs/job.hpp"
#include "mitralsph/io/result_writer.hpp"

namespace mitralsph::server::api {

nlohmann::json jobJson(const jobs::Job& job);
std::string jobEtag(const jobs::Job& job);
nlohmann::json snapshotListJson(const std::string& job_id,
                                const std::vector<jobs::FrameRecord>& frames);
// `fields` are the names asked for; `stride` keeps particles whose id is a multiple of it.
nlohmann::json frameJson(const FrameArrays& frame, const std::vector<std::string>& fields,
                         int stride);

}  // namespace mitralsph::server::api
