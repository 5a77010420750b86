#include "api/api_context.hpp"
#include "http/connection_state.hpp"
#include "jobs/errors.hpp"

namespace mitralsph::server::api {

nlohmann::json parseJsonBody(const http::Request& request) {
  // curl -d sends form encoding by default; take its bytes as JSON too, refuse real forms.
  const std::string type = http::toLower(request.header("content-type").value_or(""));
  const bool acceptable = type.empty() || type.starts_with("application/json") ||
                          type.find("+json") != std::string::npos ||
                          type.starts_with("text/plain") ||
                          type.starts_with("application/x-www-form-urlencoded");
  if (!acceptable)
    throw http::ProtocolError{415, "Unsupported media type",
                              "Send the body as application/json, not " + type + "."};
  if (request.body.empty())
    throw jobs::ServiceError(jobs::ErrorKind::bad_request,
                             "The request body is empty; send a JSON object.");
  try {
    return nlohmann::json::parse(request.body);
  } catch (const nlohmann::json::parse_error& e) {
    throw jobs::ServiceError(jobs::ErrorKind::bad_request,
                             "The body is not valid JSON: parse error at byte " +
                                 std::to_string(e.byte) + ". " + e.what(),
                             {{"", "", "json", e.what()}}, {{"byte", e.byte}});
  }
}

}  // namespace mitralsph::server::api
