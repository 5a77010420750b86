#pragma once
// The HTTP front: an acceptor on the io_context, connection sessions, and the counters a
// graceful shutdown waits on.
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <memory>
#include <string>

#include "http/connection_state.hpp"

namespace mitralsph::server::http {

class HttpServer {
 public:
  // With `tls` every connection speaks HTTPS (Beast's ssl_stream) with that context.
  HttpServer(boost::asio::io_context& ioc, const Router& router, HttpLimits limits,
             RequestMetrics& metrics, ErrorMapper map_error,
             std::shared_ptr<boost::asio::ssl::context> tls = nullptr);
  ~HttpServer();
  // Binds and listens; returns the bound endpoint (port 0 picks a free port).
  boost::asio::ip::tcp::endpoint listen(const std::string& address, unsigned short port);
  void stopAccepting();
  // Connections close after their current response; new requests still get answers.
  void beginDrain() { state_->draining = true; }
  long activeRequests() const { return state_->active_requests; }
  long activeStreams() const { return state_->active_streams; }
  long connections() const { return state_->connections; }
  // Waits for the handler pool's queued work (call after the io_context has stopped).
  void joinHandlers() { state_->pool.join(); }

 private:
  void accept();

  boost::asio::io_context& ioc_;
  std::shared_ptr<ConnectionState> state_;
  boost::asio::ip::tcp::acceptor acceptor_;
};

}  // namespace mitralsph::server::http
