#include "api/routes.hpp"

#include "api/web_handlers.hpp"

namespace mitralsph::server::api {

std::vector<http::Route> buildRoutes(ApiContext& c) {
  using http::Access;
  auto bind = [&c](http::Response (*f)(ApiContext&, const http::Request&)) {
    return [&c, f](const http::Request& r) { return f(c, r); };
  };
  std::vector<http::Route> routes = {
      {"POST", "/v1/jobs", Access::submit, bind(submitJob)},
      {"GET", "/v1/jobs", Access::read, bind(listJobs)},
      {"GET", "/v1/jobs/{id}", Access::read, bind(getJob)},
      {"GET", "/v1/jobs/{id}/scene", Access::read, bind(getJobScene)},
      {"DELETE", "/v1/jobs/{id}", Access::submit, bind(deleteJob)},
      {"POST", "/v1/jobs/{id}/cancel", Access::submit, bind(cancelJob)},
      {"GET", "/v1/jobs/{id}/events", Access::read, bind(jobEvents)},
      {"GET", "/v1/jobs/{id}/snapshots", Access::read, bind(listSnapshots)},
      {"GET", "/v1/jobs/{id}/snapshots/{frame}", Access::read, bind(getSnapshot)},
      {"GET", "/v1/jobs/{id}/result", Access::read, bind(getResult)},
      {"GET", "/v1/jobs/{id}/result.xmf", Access::read, bind(getResultXdmf)},
      {"POST", "/v1/studies", Access::submit, bind(createStudy)},
      {"GET", "/v1/studies/{id}", Access::read, bind(getStudy)},
      {"GET", "/v1/studies/{id}/table.csv", Access::read, bind(getStudyTable)},
      {"POST", "/v1/studies/{id}/cancel", Access::submit, bind(cancelStudy)},
      {"DELETE", "/v1/studies/{id}", Access::submit, bind(deleteStudy)},
      {"GET", "/v1/scene/defaults", Access::read, bind(sceneDefaults)},
      {"POST", "/v1/scene/check", Access::read, bind(checkScene)},
      {"GET", "/healthz", Access::open, bind(health)},
      {"GET", "/metrics", Access::admin, bind(metrics)},
  };
  // The web viewer: the page at / and its files, a fixed compiled-in set (clients/web).
  for (auto& route : webRoutes()) routes.push_back(std::move(route));
  return routes;
}

}  // namespace mitralsph::server::api
