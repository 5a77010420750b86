#pragma once
// The web viewer's routes: GET / (the page) and GET /web/NAME for each file of clients/web.
#include <vector>

#include "http/router.hpp"

namespace mitralsph::server::api {

// One route per compiled-in file, each bound to its file's bytes: no route takes a file name
// or path from the request (issue 8).
std::vector<http::Route> webRoutes();

}  // namespace mitralsph::server::api
