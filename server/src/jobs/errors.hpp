#pragma once
// Typed domain errors of the job service. The API maps each kind to an HTTP status and a
// problem type in one place (api/problem_mapping.cpp); nothing here knows HTTP.
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace mitralsph::server::jobs {

enum class ErrorKind {
  bad_request,            // a malformed request: bad JSON, a bad query parameter
  invalid_request,        // a well-formed body with fields that break the job request's rules
  invalid_scene,          // the scene breaks the schema or physics
  over_memory_cap,        // the scene's memory estimate exceeds the cap
  idempotency_mismatch,   // an Idempotency-Key reused with another body
  not_found,              // no such job, frame or file
  conflict,               // the job's status does not allow this now
  range_not_satisfiable,  // a Range outside the result file (extra: size)
  unavailable,            // shutting down
  too_many_requests,      // a capacity limit is reached; retry later
  quota_exceeded,         // a tenant quota is used up (extra: quota, retry_after_s)
  unauthenticated,        // no valid bearer token
  forbidden,              // the token's role does not allow this
};

struct FieldProblem {
  std::string pointer;    // RFC 6901 into the request body ("" for none)
  std::string parameter;  // or the query parameter / header at fault
  std::string rule;
  std::string message;
};

class ServiceError : public std::runtime_error {
 public:
  ServiceError(ErrorKind kind, std::string detail, std::vector<FieldProblem> problems = {},
               nlohmann::json extra = nlohmann::json::object())
      : std::runtime_error(detail),
        kind_(kind),
        problems_(std::move(problems)),
        extra_(std::move(extra)) {}
  ErrorKind kind() const { return kind_; }
  const std::vector<FieldProblem>& problems() const { return problems_; }
  const nlohmann::json& extra() const { return extra_; }

 private:
  ErrorKind kind_;
  std::vector<FieldProblem> problems_;
  nlohmann::json extra_;
};

}  // namespace mitralsph::server::jobs
