#include "api/problem_mapping.hpp"

#include <cstdio>

#include "http/connection_state.hpp"
#include "http/router.hpp"
#include "jobs/errors.hpp"
#include "jobs/run_problems.hpp"
#include "mitralsph/scene/scene_json.hpp"
#include "storage/sqlite.hpp"

namespace mitralsph::server::api {

using jobs::ErrorKind;
using nlohmann::json;

namespace {

struct Mapping {
  unsigned status;
  const char* slug;
  const char* title;
};

Mapping mappingFor(ErrorKind k) {
  switch (k) {
    case ErrorKind::bad_request:
      return {400, "bad-request", "Bad request"};
    case ErrorKind::invalid_request:
      return {422, "invalid-request", "Invalid job request"};
    case ErrorKind::invalid_scene:
      return {422, "invalid-scene", "Invalid scene"};
    case ErrorKind::over_memory_cap:
      return {422, "memory-limit", "The scene needs more memory than allowed"};
    case ErrorKind::idempotency_mismatch:
      return {422, "idempotency-key-reused", "Idempotency-Key reused with another body"};
    case ErrorKind::not_found:
      return {404, "not-found", "Not found"};
    case ErrorKind::conflict:
      return {409, "conflict", "Not possible in the job's status"};
    case ErrorKind::range_not_satisfiable:
      return {416, "range-not-satisfiable", "Range not satisfiable"};
    case ErrorKind::too_many_requests:
      return {429, "too-many-requests", "Too many requests"};
    case ErrorKind::unavailable:
      return {503, "unavailable", "Service unavailable"};
    case ErrorKind::quota_exceeded:
      return {429, "quota-exceeded", "Quota exceeded"};
    case ErrorKind::unauthenticated:
      return {401, "unauthenticated", "Authentication required"};
    case ErrorKind::forbidden:
      return {403, "forbidden", "Not allowed for this token's role"};
  }
  return {500, "internal", "Internal error"};
}

http::Response problem(unsigned status, const std::string& slug, const std::string& title,
                       const std::string& detail, const http::Request& request,
                       json extra = json::object()) {
  json body = jobs::problemObject(slug, title, status, detail);
  if (!request.path.empty()) body["instance"] = request.path;
  for (auto& [k, v] : extra.items()) body[k] = v;
  http::Response r = http::Response::json(status, body);
  r.headers.set("Content-Type", "application/problem+json");
  return r;
}

json errorsJson(const std::vector<jobs::FieldProblem>& problems) {
  json out = json::array();
  for (const auto& p : problems) {
    json e = {{"message", p.message}};
    if (!p.parameter.empty())
      e["parameter"] = p.parameter;
    else
      e["pointer"] = p.pointer;
    if (!p.rule.empty()) e["rule"] = p.rule;
    out.push_back(e);
  }
  return out;
}

}  // namespace

http::Response problemResponse(std::exception_ptr error, const http::Request& request) {
  try {
    std::rethrow_exception(error);
  } catch (const jobs::ServiceError& e) {
    const Mapping m = mappingFor(e.kind());
    json extra = e.extra();
    if (!e.problems().empty()) extra["errors"] = errorsJson(e.problems());
    auto r = problem(m.status, m.slug, m.title, e.what(), request, extra);
    if (e.kind() == ErrorKind::unavailable) r.headers.set("Retry-After", "5");
    if (e.kind() == ErrorKind::too_many_requests) r.headers.set("Retry-After", "2");
    if (e.kind() == ErrorKind::quota_exceeded)
      r.headers.set("Retry-After", std::to_string(e.extra().value("retry_after_s", 60L)));
    if (e.kind() == ErrorKind::unauthenticated)
      r.headers.set("WWW-Authenticate", e.extra().value("www_authenticate", "Bearer"));
    if (e.kind() == ErrorKind::range_not_satisfiable && e.extra().contains("size"))
      r.headers.set("Content-Range",
                    "bytes */" + std::to_string(e.extra()["size"].get<std::uint64_t>()));
    return r;
  } catch (const SceneError& e) {
    std::vector<jobs::FieldProblem> problems;
    for (const auto& p : e.problems()) problems.push_back({p.pointer, "", p.rule, p.message});
    return problem(422, "invalid-scene", "Invalid scene",
                   "The scene has " + std::to_string(problems.size()) + " problem(s); see errors.",
                   request, {{"errors", errorsJson(problems)}});
  } catch (const http::RouteNotFound&) {
    return problem(404, "not-found", "Not found",
                   "No route " + request.path + "; the API lives under /v1 (see api/openapi.yaml).",
                   request);
  } catch (const http::MethodNotAllowed& e) {
    auto r = problem(
        405, "method-not-allowed", "Method not allowed",
        request.method + " is not allowed on " + request.path + "; use " + e.allow + ".", request);
    r.headers.set("Allow", e.allow);
    return r;
  } catch (const http::ProtocolError& e) {
    auto r = problem(e.status, "http-" + std::to_string(e.status), e.title, e.detail, request);
    if (e.retry_after_s > 0) r.headers.set("Retry-After", std::to_string(e.retry_after_s));
    return r;
  } catch (const storage::StorageError& e) {
    std::fprintf(stderr, "storage error on %s %s: %s\n", request.method.c_str(),
                 request.path.c_str(), e.what());
    auto r = problem(503, "storage-unavailable", "The job store failed",
                     std::string(e.what()) + "; retry shortly.", request);
    r.headers.set("Retry-After", "1");
    return r;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "internal error on %s %s: %s\n", request.method.c_str(),
                 request.path.c_str(), e.what());
    return problem(500, "internal", "Internal error", e.what(), request);
  } catch (...) {
    return problem(500, "internal", "Internal error", "unknown error", request);
  }
}

}  // namespace mitralsph::server::api
