#pragma once
#include <vector>

#include "api/api_context.hpp"
#include "http/router.hpp"

namespace mitralsph::server::api {

// The route table of api/openapi.yaml.
std::vector<http::Route> buildRoutes(ApiContext& context);

}  // namespace mitralsph::server::api
