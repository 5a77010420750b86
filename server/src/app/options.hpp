#pragma once
// Command-line options of mitralsph-server; every one has a default, so no option is needed.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace mitralsph::server::app {

struct Options {
  std::string listen = "127.0.0.1";
  unsigned short port = 8080;
  std::filesystem::path data = "data";
  std::string executor = "local";
  int workers = 2;
  int threads_per_job = 0;  // 0: the machine's cores shared out among the workers
  double max_job_memory_mb = 4096;
  double checkpoint_interval_s = 60;
  int io_threads = 2;
  int handler_threads = 4;
  std::size_t max_body_bytes = 4u << 20;
  double read_timeout_s = 30;
  double idle_timeout_s = 60;
  double write_timeout_s = 30;
  double heartbeat_s = 15;
  double progress_interval_s = 0.5;
  double shutdown_grace_s = 10;
  int max_connections = 512;
  long max_event_streams = 256;
  // Security (issue 8): tokens, TLS, hostile clients, quotas.
  std::string auth = "off";                 // "required" or "off" (off only on a loopback address)
  std::filesystem::path tls_cert, tls_key;  // both set: HTTPS
  double header_timeout_s = 10;
  int max_connections_per_address = 128;
  long max_event_streams_per_tenant = 32;
  long quota_active_jobs = 200;             // 0: none
  double quota_particle_steps_per_day = 0;  // 0: none
  // --executor slurm (deploy/README.md)
  std::string slurm_partition, slurm_account, slurm_extra;
  int slurm_max_running = 0;  // 0: no cap; also a study array's task limit (%K)
  double slurm_poll_s = 2;
  std::filesystem::path slurm_script;  // empty: one written into the data folder
  std::filesystem::path solver_bin;    // empty: `mitralsph` beside this server
};

// Parses argv; returns nullopt and fills `message` for --help (ok = true) or an error.
std::optional<Options> parseOptions(const std::vector<std::string>& args, std::string& message,
                                    bool& ok);

}  // namespace mitralsph::server::app
