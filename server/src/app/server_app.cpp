#include "app/server_app.hpp"

#include <algorithm>
#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <future>
#include <iostream>
#include <thread>

#include "api/authentication.hpp"
#include "api/problem_mapping.hpp"
#include "api/routes.hpp"
#include "app/executor_setup.hpp"
#include "app/security_setup.hpp"
#include "auth/authenticator.hpp"
#include "http/http_server.hpp"
#include "jobs/event_hub.hpp"
#include "jobs/job_service.hpp"
#include "jobs/local_executor.hpp"
#include "jobs/quotas.hpp"
#include "jobs/study_service.hpp"
#include "storage/job_store.hpp"
#include "storage/study_store.hpp"
#include "storage/tenant_store.hpp"

namespace mitralsph::server::app {

namespace {

std::chrono::milliseconds ms(double seconds) {
  return std::chrono::milliseconds(static_cast<long>(seconds * 1000));
}

// Fails early, with the reason, when the data folder cannot be used.
bool prepareDataFolder(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir / "jobs", ec);
  if (ec) {
    std::fprintf(stderr, "mitralsph-server: cannot create the data folder %s: %s\n", dir.c_str(),
                 ec.message().c_str());
    return false;
  }
  const auto probe = dir / ".write-test";
  {
    std::ofstream out(probe);
    out << "ok";
    if (!out) {
      std::fprintf(stderr, "mitralsph-server: the data folder %s is not writable\n", dir.c_str());
      return false;
    }
  }
  std::filesystem::remove(probe, ec);
  return true;
}

}  // namespace

int runServer(const Options& o) {
  if (std::string why; !authModeAllowed(o, why)) {
    std::fprintf(stderr, "mitralsph-server: %s\n", why.c_str());
    return 2;
  }
  std::shared_ptr<boost::asio::ssl::context> tls;
  try {
    tls = loadTls(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mitralsph-server: %s\n", e.what());
    return 1;
  }
  if (!prepareDataFolder(o.data)) return 1;
  std::unique_ptr<storage::TenantStore> tenants;
  std::unique_ptr<storage::JobStore> store;
  std::unique_ptr<storage::StudyStore> study_store;
  try {
    store = std::make_unique<storage::JobStore>(o.data / "mitralsph.sqlite3");
    tenants = std::make_unique<storage::TenantStore>(o.data / "mitralsph.sqlite3");
    study_store = std::make_unique<storage::StudyStore>(o.data / "mitralsph.sqlite3");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mitralsph-server: %s\n", e.what());
    return 1;
  }
  jobs::EventHub hub;
  jobs::ServiceConfig config;
  config.max_job_memory_mb = o.max_job_memory_mb;
  config.progress_interval_s = o.progress_interval_s;
  config.max_event_streams = o.max_event_streams;
  config.max_event_streams_per_tenant = o.max_event_streams_per_tenant;
  jobs::JobService service(*store, storage::JobFiles(o.data), hub, config);
  jobs::Quotas quotas(*tenants, {o.quota_active_jobs, o.quota_particle_steps_per_day});
  service.setQuotas(&quotas);

  std::string executor_error;
  const std::unique_ptr<jobs::Executor> executor_owner = makeExecutor(o, executor_error);
  if (!executor_owner) {
    std::fprintf(stderr, "mitralsph-server: %s\n", executor_error.c_str());
    return 1;
  }
  jobs::Executor& executor = *executor_owner;
  service.setExecutor(&executor);

  http::RequestMetrics metrics;
  jobs::StudyService studies(service, *study_store);
  api::ApiContext context{service, metrics, studies};
  http::Router router(api::buildRoutes(context), api::problemResponse);
  auth::Authenticator authenticator(*tenants);
  router.use(api::authenticationMiddleware(o.auth == "required" ? &authenticator : nullptr));

  http::HttpLimits limits;
  limits.max_body_bytes = o.max_body_bytes;
  limits.read_timeout = ms(o.read_timeout_s);
  limits.idle_timeout = ms(o.idle_timeout_s);
  limits.write_timeout = ms(o.write_timeout_s);
  limits.heartbeat = ms(o.heartbeat_s);
  limits.max_connections = static_cast<std::size_t>(o.max_connections);
  limits.header_timeout = ms(o.header_timeout_s);
  limits.max_connections_per_address = static_cast<std::size_t>(o.max_connections_per_address);
  limits.handler_threads = o.handler_threads;

  boost::asio::io_context ioc(o.io_threads);
  http::HttpServer server(ioc, router, limits, metrics, api::problemResponse, tls);
  boost::asio::ip::tcp::endpoint endpoint;
  try {
    endpoint = server.listen(o.listen, o.port);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mitralsph-server: cannot listen on %s:%u: %s\n", o.listen.c_str(),
                 static_cast<unsigned>(o.port), e.what());
    return 1;
  }

  std::promise<int> stop_signal;
  boost::asio::signal_set signals(ioc, SIGINT, SIGTERM);
  signals.async_wait([&](const boost::system::error_code& ec, int sig) {
    if (!ec) stop_signal.set_value(sig);
  });

  executor.start(service);
  // Keeps run() going while all the work in flight sits on the handler pool (an event stream
  // between two reads of the store, once the acceptor has closed).
  auto keep_running = boost::asio::make_work_guard(ioc);
  std::vector<std::jthread> io_threads;
  for (int i = 0; i < o.io_threads; ++i) io_threads.emplace_back([&ioc] { ioc.run(); });

  std::fprintf(stderr, "mitralsph-server: %s, auth %s\n", tls ? "HTTPS" : "HTTP", o.auth.c_str());
  std::cout << "listening on " << endpoint.address().to_string() << ":" << endpoint.port()
            << std::endl;

  const int sig = stop_signal.get_future().get();
  std::fprintf(stderr, "mitralsph-server: signal %d, shutting down\n", sig);
  server.stopAccepting();
  server.beginDrain();
  service.beginShutdown();
  hub.closeAll();
  executor.shutdown();  // running jobs checkpoint and go back to the queue
  const auto deadline = std::chrono::steady_clock::now() + ms(o.shutdown_grace_s);
  while ((server.activeRequests() > 0 || server.activeStreams() > 0) &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  keep_running.reset();
  ioc.stop();
  io_threads.clear();
  server.joinHandlers();
  std::fprintf(stderr, "mitralsph-server: stopped\n");
  return 0;
}

}  // namespace mitralsph::server::app
