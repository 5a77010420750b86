#include "api/api_context.hpp"
#include "api/study_json.hpp"
#include "jobs/errors.hpp"

namespace mitralsph::server::api {

using http::Request;
using http::Response;
using jobs::ErrorKind;
using jobs::ServiceError;

Response createStudy(ApiContext& c, const Request& r) {
  const nlohmann::json body = parseJsonBody(r);
  std::optional<std::string> key = r.header("idempotency-key");
  if (key && (key->empty() || key->size() > 255))
    throw ServiceError(ErrorKind::bad_request, "Idempotency-Key must have 1 to 255 characters.",
                       {{"", "Idempotency-Key", "maxLength", "1 to 255 characters"}});
  const auto created = c.studies.create(body, key, r.tenant);
  Response res = Response::json(201, studyJson(created.study));
  res.headers.set("Location", "/v1/studies/" + created.study.study.id);
  if (created.replayed) res.headers.set("Idempotent-Replayed", "true");
  return res;
}

Response getStudy(ApiContext& c, const Request& r) {
  Response res = Response::json(200, studyJson(c.studies.get(r.params.at("id"), r.tenant)));
  res.headers.set("Cache-Control", "no-cache");
  return res;
}

Response getStudyTable(ApiContext& c, const Request& r) {
  const std::string id = r.params.at("id");
  Response res =
      Response::text(200, studyCsv(c.studies.get(id, r.tenant)), "text/csv; charset=utf-8");
  res.headers.set("Content-Disposition", "attachment; filename=\"study-" + id + ".csv\"");
  res.headers.set("Cache-Control", "no-cache");
  return res;
}

Response cancelStudy(ApiContext& c, const Request& r) {
  return Response::json(200, studyJson(c.studies.cancel(r.params.at("id"), r.tenant)));
}

Response deleteStudy(ApiContext& c, const Request& r) {
  c.studies.remove(r.params.at("id"), r.tenant);
  return Response::empty(204);
}

}  // namespace mitralsph::server::api
