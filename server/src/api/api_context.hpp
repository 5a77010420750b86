#pragma once
// What the handlers need: the job service and the metrics. Handlers are thin: parse, call the
// service, serialise.
#include <nlohmann/json.hpp>

#include "http/metrics.hpp"
#include "http/request.hpp"
#include "http/response.hpp"
#include "jobs/job_service.hpp"
#include "jobs/study_service.hpp"

namespace mitralsph::server::api {

struct ApiContext {
  jobs::JobService& jobs;
  http::RequestMetrics& metrics;
  jobs::StudyService& studies;
};

// Parses a JSON request body; bad JSON or a non-JSON content type is a 4xx with a message
// that says where the parser stopped.
nlohmann::json parseJsonBody(const http::Request& request);

http::Response submitJob(ApiContext& c, const http::Request& r);
http::Response listJobs(ApiContext& c, const http::Request& r);
http::Response getJob(ApiContext& c, const http::Request& r);
http::Response getJobScene(ApiContext& c, const http::Request& r);
http::Response cancelJob(ApiContext& c, const http::Request& r);
http::Response deleteJob(ApiContext& c, const http::Request& r);
http::Response jobEvents(ApiContext& c, const http::Request& r);

http::Response listSnapshots(ApiContext& c, const http::Request& r);
http::Response getSnapshot(ApiContext& c, const http::Request& r);
http::Response getResult(ApiContext& c, const http::Request& r);
http::Response getResultXdmf(ApiContext& c, const http::Request& r);

http::Response createStudy(ApiContext& c, const http::Request& r);
http::Response getStudy(ApiContext& c, const http::Request& r);
http::Response getStudyTable(ApiContext& c, const http::Request& r);
http::Response cancelStudy(ApiContext& c, const http::Request& r);
http::Response deleteStudy(ApiContext& c, const http::Request& r);

http::Response sceneDefaults(ApiContext& c, const http::Request& r);
http::Response checkScene(ApiContext& c, const http::Request& r);

http::Response health(ApiContext& c, const http::Request& r);
http::Response metrics(ApiContext& c, const http::Request& r);

}  // namespace mitralsph::server::api
