#include "app/options.hpp"

#include <charconv>
#include <functional>
#include <map>

namespace mitralsph::server::app {

namespace {

constexpr const char* kUsage = R"(usage: mitralsph-server [options]

  --listen ADDRESS            address to listen on (default 127.0.0.1)
  --port N                    port (default 8080; 0 picks a free one and prints it)
  --data DIR                  job store (SQLite) and job files (default ./data)
  --executor local|slurm      where jobs run (default local worker threads)
  --workers N                 jobs run at once (default 2)
  --threads-per-job N         solver threads of each job (default: cores / workers; with
                              slurm: --cpus-per-task, default 1)
  --max-job-memory-mb MB      refuse scenes estimated above this (default 4096)
  --checkpoint-interval-s S   wall-clock seconds between restart points (default 60)
  --io-threads N              HTTP I/O threads (default 2)
  --handler-threads N         request handler threads (default 4)
  --max-body-bytes N          request body limit (default 4194304)
  --read-timeout-s S          time to send a whole request (default 30)
  --idle-timeout-s S          keep-alive wait for the next request (default 60)
  --write-timeout-s S         time for each write to the client (default 30)
  --heartbeat-s S             event-stream heartbeat when idle (default 15)
  --progress-interval-s S     stored progress events per job at most this often (default 0.5)
  --shutdown-grace-s S        wait for answers in flight on SIGTERM (default 10)
  --max-connections N         open connections at most (default 512)
  --max-event-streams N       open event streams at most (default 256; then 429)
  --auth required|off         bearer tokens (default off, allowed on loopback only)
  --tls-cert FILE             serve HTTPS with this PEM certificate chain ...
  --tls-key FILE              ... and this PEM private key
  --header-timeout-s S        time to send the request headers (default 10)
  --max-connections-per-address N   open connections from one address (default 128)
  --max-event-streams-per-tenant N  open event streams of one tenant (default 32)
  --quota-active-jobs N       queued plus running jobs of one tenant (default 200; 0 none)
  --quota-particle-steps-per-day N  estimated particle-steps one tenant may submit a UTC
                              day (default 0: none)

 with --executor slurm (deploy/README.md; --data must be on storage the nodes share):
  --slurm-partition NAME      sbatch --partition (default: the cluster's default)
  --slurm-account NAME        sbatch --account
  --slurm-extra "OPTS"        more sbatch options, split on spaces (no shell quoting)
  --slurm-max-running N       this server's jobs Slurm may run at once (default 0: no cap);
                              a study's jobs go in as one job array with --array=0-M%N
  --slurm-poll-s S            squeue and run logs this often (default 2)
  --slurm-script FILE         batch script that runs its arguments (default: one written
                              into the data folder; see deploy/slurm/mitralsph-job.sh)
  --solver-bin FILE           the mitralsph binary as the nodes see it (default: beside
                              the server binary)
)";

template <class T>
bool number(const std::string& s, T& out) {
  if constexpr (std::is_floating_point_v<T>) {
    try {
      std::size_t pos = 0;
      out = static_cast<T>(std::stod(s, &pos));
      return pos == s.size();
    } catch (...) {
      return false;
    }
  } else {
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    return ec == std::errc() && p == s.data() + s.size();
  }
}

}  // namespace

std::optional<Options> parseOptions(const std::vector<std::string>& args, std::string& message,
                                    bool& ok) {
  Options o;
  ok = false;
  using Setter = std::function<bool(const std::string&)>;
  auto positive = [](auto& field) {
    return [&field](const std::string& v) { return number(v, field) && field > 0; };
  };
  auto nonNegative = [](auto& field) {
    return [&field](const std::string& v) { return number(v, field) && field >= 0; };
  };
  const std::map<std::string, Setter> setters = {
      {"--listen",
       [&](const std::string& v) {
         o.listen = v;
         return !v.empty();
       }},
      {"--port", [&](const std::string& v) { return number(v, o.port); }},
      {"--data",
       [&](const std::string& v) {
         o.data = v;
         return !v.empty();
       }},
      {"--executor",
       [&](const std::string& v) {
         o.executor = v;
         return v == "local" || v == "slurm";
       }},
      {"--workers", positive(o.workers)},
      {"--threads-per-job", nonNegative(o.threads_per_job)},
      {"--max-job-memory-mb", positive(o.max_job_memory_mb)},
      {"--checkpoint-interval-s", positive(o.checkpoint_interval_s)},
      {"--io-threads", positive(o.io_threads)},
      {"--handler-threads", positive(o.handler_threads)},
      {"--max-body-bytes", positive(o.max_body_bytes)},
      {"--read-timeout-s", positive(o.read_timeout_s)},
      {"--idle-timeout-s", positive(o.idle_timeout_s)},
      {"--write-timeout-s", positive(o.write_timeout_s)},
      {"--heartbeat-s", positive(o.heartbeat_s)},
      {"--progress-interval-s", nonNegative(o.progress_interval_s)},
      {"--shutdown-grace-s", nonNegative(o.shutdown_grace_s)},
      {"--max-connections", positive(o.max_connections)},
      {"--max-event-streams", positive(o.max_event_streams)},
      {"--auth",
       [&](const std::string& v) {
         o.auth = v;
         return v == "required" || v == "off";
       }},
      {"--tls-cert",
       [&](const std::string& v) {
         o.tls_cert = v;
         return !v.empty();
       }},
      {"--tls-key",
       [&](const std::string& v) {
         o.tls_key = v;
         return !v.empty();
       }},
      {"--header-timeout-s", positive(o.header_timeout_s)},
      {"--max-connections-per-address", positive(o.max_connections_per_address)},
      {"--max-event-streams-per-tenant", positive(o.max_event_streams_per_tenant)},
      {"--quota-active-jobs", nonNegative(o.quota_active_jobs)},
      {"--quota-particle-steps-per-day", nonNegative(o.quota_particle_steps_per_day)},
      {"--slurm-partition",
       [&](const std::string& v) {
         o.slurm_partition = v;
         return !v.empty();
       }},
      {"--slurm-account",
       [&](const std::string& v) {
         o.slurm_account = v;
         return !v.empty();
       }},
      {"--slurm-extra",
       [&](const std::string& v) {
         o.slurm_extra = v;
         return true;
       }},
      {"--slurm-max-running", nonNegative(o.slurm_max_running)},
      {"--slurm-poll-s", positive(o.slurm_poll_s)},
      {"--slurm-script",
       [&](const std::string& v) {
         o.slurm_script = v;
         return !v.empty();
       }},
      {"--solver-bin",
       [&](const std::string& v) {
         o.solver_bin = v;
         return !v.empty();
       }},
  };
  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string key = args[i], value;
    if (key == "-h" || key == "--help") {
      message = kUsage;
      ok = true;
      return std::nullopt;
    }
    if (const auto eq = key.find('='); eq != std::string::npos) {
      value = key.substr(eq + 1);
      key = key.substr(0, eq);
    } else if (i + 1 < args.size()) {
      value = args[++i];
    } else {
      message = "option " + key + " needs a value\n" + kUsage;
      return std::nullopt;
    }
    auto it = setters.find(key);
    if (it == setters.end()) {
      message = "unknown option " + key + "\n" + kUsage;
      return std::nullopt;
    }
    if (!it->second(value)) {
      message = "bad value '" + value + "' for " + key +
                (key == "--executor" ? " (local or slurm)" : "") + "\n";
      return std::nullopt;
    }
  }
  if (o.tls_cert.empty() != o.tls_key.empty()) {
    message = "--tls-cert and --tls-key go together\n";
    return std::nullopt;
  }
  return o;
}

}  // namespace mitralsph::server::app
