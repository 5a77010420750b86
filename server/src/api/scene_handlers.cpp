#include "api/api_context.hpp"
#include "mitralsph/scene/scene_json.hpp"

namespace mitralsph::server::api {

http::Response sceneDefaults(ApiContext&, const http::Request&) {
  return http::Response::json(200, defaultSceneJson());
}

http::Response checkScene(ApiContext& c, const http::Request& r) {
  return http::Response::json(200, c.jobs.checkScene(parseJsonBody(r)));
}

}  // namespace mitralsph::server::api
