#include <cstdio>

#include "api/api_context.hpp"

namespace mitralsph::server::api {

http::Response health(ApiContext& c, const http::Request&) {
  const auto s = c.jobs.stats();
  const bool draining = c.jobs.draining();
  auto res = http::Response::json(
      draining ? 503 : 200,
      {{"status", draining ? "draining" : "ok"}, {"queued", s.queued}, {"running", s.running}});
  if (draining) res.headers.set("Retry-After", "5");
  return res;
}

http::Response metrics(ApiContext& c, const http::Request&) {
  const auto s = c.jobs.stats();
  std::string out;
  char buf[64];
  auto gauge = [&](const char* name, const char* help, double v) {
    std::snprintf(buf, sizeof buf, "%.6g", v);
    out += std::string("# HELP ") + name + " " + help + "\n# TYPE " + name + " gauge\n" + name +
           " " + buf + "\n";
  };
  gauge("mitralsph_jobs_queued", "Jobs waiting in the queue.", static_cast<double>(s.queued));
  gauge("mitralsph_jobs_running", "Jobs running now.", static_cast<double>(s.running));
  gauge("mitralsph_particle_steps_per_second", "Particle-steps per second over running jobs.",
        s.particle_steps_per_s);
  gauge("mitralsph_event_subscribers", "Open job event streams.",
        static_cast<double>(s.subscribers));
  c.metrics.render(out);
  return http::Response::text(200, std::move(out), "text/plain; version=0.0.4; charset=utf-8");
}

}  // namespace mitralsph::server::api
