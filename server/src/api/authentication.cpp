#include "api/authentication.hpp"

#include <variant>

#include "jobs/errors.hpp"

namespace mitralsph::server::api {

using jobs::ErrorKind;
using jobs::ServiceError;

namespace {

auth::Role required(http::Access a) {
  switch (a) {
    case http::Access::submit:
      return auth::Role::submit;
    case http::Access::admin:
      return auth::Role::admin;
    default:
      return auth::Role::read;
  }
}

}  // namespace

http::Middleware authenticationMiddleware(auth::Authenticator* authenticator) {
  return [authenticator](http::Request& r, const http::Route& route, const http::Next& next) {
    if (!authenticator || route.access == http::Access::open) return next(r);
    auto outcome = authenticator->authenticate(r.header("authorization"));
    if (auto* refusal = std::get_if<auth::Refusal>(&outcome)) {
      const bool had_header = r.header("authorization").has_value();
      throw ServiceError(
          ErrorKind::unauthenticated, "This route needs a bearer token: " + refusal->reason + ".",
          {{"", "Authorization", "bearer-token", refusal->reason}},
          {{"www_authenticate", had_header ? "Bearer realm=\"mitralsph\", error=\"invalid_token\""
                                           : "Bearer realm=\"mitralsph\""}});
    }
    const auto& who = std::get<auth::Identity>(outcome);
    const auto need = required(route.access);
    if (static_cast<int>(who.role) < static_cast<int>(need))
      throw ServiceError(
          ErrorKind::forbidden,
          "This token has role '" + std::string(auth::toString(who.role)) + "'; " + route.method +
              " " + route.pattern + " needs '" + auth::toString(need) + "'.",
          {{"", "Authorization", "role", "needs role " + std::string(auth::toString(need))}},
          {{"role", auth::toString(who.role)}, {"required_role", auth::toString(need)}});
    r.tenant = who.tenant;
    return next(r);
  };
}

}  // namespace mitralsph::server::api
