// Fuzzes the request path below the socket: raw bytes through Beast's request parser (with
// the server's header and body limits), target parsing, the router with the real routes,
// the authentication middleware, the real job service and a real SQLite store. Every
// answer must be a valid HTTP status, and every JSON body must parse.
#include <unistd.h>

#include <boost/beast/http.hpp>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

#include "api/authentication.hpp"
#include "api/problem_mapping.hpp"
#include "api/routes.hpp"
#include "auth/authenticator.hpp"
#include "auth/token.hpp"
#include "jobs/event_hub.hpp"
#include "jobs/job_service.hpp"
#include "jobs/quotas.hpp"
#include "jobs/study_service.hpp"
#include "storage/job_store.hpp"
#include "storage/study_store.hpp"
#include "storage/tenant_store.hpp"

namespace {

using namespace mitralsph::server;
namespace bhttp = boost::beast::http;

// Fixed tokens, so the seed corpus can carry working credentials:
// msph_00000000000000aa_<64 x '1'> (read) and msph_00000000000000bb_<64 x '2'> (submit).
void addFixedToken(storage::TenantStore& s, const char* id, char fill, const char* role) {
  storage::TokenRecord r;
  r.id = id;
  r.name = std::string("fuzz-") + role;
  r.role = role;
  r.tenant = "fuzz";
  r.salt = "00";
  r.hash = auth::hashSecret(r.salt, std::string(64, fill));
  s.addToken(r);
}

struct World {
  std::filesystem::path dir;
  std::unique_ptr<storage::JobStore> store;
  std::unique_ptr<storage::TenantStore> tenants;
  std::unique_ptr<storage::StudyStore> study_store;
  jobs::EventHub hub;
  std::unique_ptr<jobs::JobService> service;
  std::unique_ptr<jobs::StudyService> studies;
  std::unique_ptr<jobs::Quotas> quotas;
  std::unique_ptr<auth::Authenticator> authenticator;
  http::RequestMetrics metrics;
  std::unique_ptr<api::ApiContext> context;
  std::unique_ptr<http::Router> router;

  World() {
    dir = std::filesystem::temp_directory_path() /
          ("mitralsph-fuzz-router-" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir / "jobs");
    const auto db = dir / "mitralsph.sqlite3";
    store = std::make_unique<storage::JobStore>(db);
    tenants = std::make_unique<storage::TenantStore>(db);
    study_store = std::make_unique<storage::StudyStore>(db);
    addFixedToken(*tenants, "00000000000000aa", '1', "read");
    addFixedToken(*tenants, "00000000000000bb", '2', "submit");
    jobs::ServiceConfig config;
    config.max_job_memory_mb = 64;
    service = std::make_unique<jobs::JobService>(*store, storage::JobFiles(dir), hub, config);
    quotas = std::make_unique<jobs::Quotas>(*tenants, jobs::QuotaLimits{50, 0});
    service->setQuotas(quotas.get());
    studies = std::make_unique<jobs::StudyService>(*service, *study_store);
    context = std::make_unique<api::ApiContext>(api::ApiContext{*service, metrics, *studies});
    router = std::make_unique<http::Router>(api::buildRoutes(*context), api::problemResponse);
    authenticator = std::make_unique<auth::Authenticator>(*tenants);
    router->use(api::authenticationMiddleware(authenticator.get()));
  }
};

World& world() {
  static World w;
  return w;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  world();
  std::atexit([] {
    std::error_code ec;
    std::filesystem::remove_all(world().dir, ec);
  });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  bhttp::request_parser<bhttp::string_body> parser;
  parser.eager(true);
  parser.body_limit(256 * 1024);
  parser.header_limit(16 * 1024);
  boost::beast::error_code ec;
  parser.put(boost::asio::buffer(data, size), ec);
  if (ec || !parser.is_done()) return 0;
  auto& msg = parser.get();
  http::Request request;
  request.method = std::string(msg.method_string());
  request.target = std::string(msg.target());
  for (const auto& field : msg) request.headers.add(field.name_string(), field.value());
  request.body = msg.body();
  request.remote_address = "127.0.0.1";
  if (!http::parseTarget(request.target, request.path, request.query)) return 0;
  http::Response response = world().router->handle(std::move(request));
  if (response.stream) response.stream->close();
  if (response.status < 100 || response.status > 599) std::abort();
  const auto type = response.headers.get("content-type").value_or("");
  if (!response.body.empty() && type.find("json") != std::string::npos &&
      !nlohmann::json::accept(response.body))
    std::abort();
  return 0;
}
