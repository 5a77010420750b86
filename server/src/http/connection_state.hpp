#pragma once
// What every connection of one HTTP server shares: the router, the handler pool (so no
// handler ever runs on an I/O thread), limits, counters and the drain flag.
#include <atomic>
#include <boost/asio/ssl/context.hpp>
#include <boost/asio/thread_pool.hpp>
#include <chrono>
#include <cstddef>
#include <exception>
#include <functional>
#include <memory>
#include <string>

#include "http/address_counts.hpp"
#include "http/metrics.hpp"
#include "http/router.hpp"

namespace mitralsph::server::http {

struct HttpLimits {
  std::size_t max_body_bytes = 4u << 20;
  std::size_t max_header_bytes = 16u << 10;
  std::chrono::milliseconds read_timeout{30000};    // a whole request, headers and body
  std::chrono::milliseconds idle_timeout{60000};    // keep-alive wait for the next request
  std::chrono::milliseconds write_timeout{30000};   // each write
  std::chrono::milliseconds heartbeat{15000};       // event-stream comment when idle
  std::chrono::milliseconds header_timeout{10000};  // the request headers (and TLS handshake)
  std::size_t max_connections = 512;
  std::size_t max_connections_per_address = 128;
  int handler_threads = 4;
};

// A failure below the router (malformed HTTP, too large, overloaded); mapped to a problem
// body by the same error mapper as everything else.
struct ProtocolError {
  unsigned status;
  std::string title;
  std::string detail;
  int retry_after_s = 0;
};

struct ConnectionState {
  ConnectionState(const Router& r, HttpLimits l, RequestMetrics& m, ErrorMapper e)
      : router(r), limits(l), metrics(m), map_error(std::move(e)), pool(l.handler_threads) {}
  const Router& router;
  HttpLimits limits;
  RequestMetrics& metrics;
  ErrorMapper map_error;
  boost::asio::thread_pool pool;
  std::atomic<long> connections{0};
  std::atomic<long> active_requests{0};
  std::atomic<long> active_streams{0};
  std::atomic<bool> draining{false};
  AddressCounts addresses;
  std::shared_ptr<boost::asio::ssl::context> tls;  // set: every connection speaks HTTPS
};

}  // namespace mitralsph::server::http
