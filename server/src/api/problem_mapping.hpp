#pragma once
// The one place where errors become HTTP: typed domain errors, the scene module's SceneError,
// router and protocol failures, storage errors. Every body is application/problem+json.
#include <exception>

#include "http/request.hpp"
#include "http/response.hpp"

namespace mitralsph::server::api {

http::Response problemResponse(std::exception_ptr error, const http::Request& request);

}  // namespace mitralsph::server::api
