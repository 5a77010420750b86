#include "http/http_server.hpp"

#include <boost/asio/post.hpp>
#include <boost/asio/strand.hpp>

#include "http/session.hpp"

namespace mitralsph::server::http {

namespace net = boost::asio;
using tcp = net::ip::tcp;

HttpServer::HttpServer(net::io_context& ioc, const Router& router, HttpLimits limits,
                       RequestMetrics& metrics, ErrorMapper map_error)
    : ioc_(ioc),
      state_(std::make_shared<ConnectionState>(router, limits, metrics, std::move(map_error))),
      acceptor_(net::make_strand(ioc)) {}

HttpServer::~HttpServer() = default;

tcp::endpoint HttpServer::listen(const std::string& address, unsigned short port) {
  const tcp::endpoint endpoint(net::ip::make_address(address), port);
  acceptor_.open(endpoint.protocol());
  acceptor_.set_option(net::socket_base::reuse_address(true));
  acceptor_.bind(endpoint);
  acceptor_.listen(net::socket_base::max_listen_connections);
  accept();
  return acceptor_.local_endpoint();
}

void HttpServer::accept() {
  acceptor_.async_accept(
      net::make_strand(ioc_), [this](boost::system::error_code ec, tcp::socket socket) {
        if (ec == net::error::operation_aborted || !acceptor_.is_open()) return;
        if (!ec) {
          socket.set_option(tcp::no_delay(true), ec);
          const bool overloaded =
              state_->connections >= static_cast<long>(state_->limits.max_connections);
          std::make_shared<Session>(std::move(socket), state_, overloaded)->run();
        }
        accept();
      });
}

void HttpServer::stopAccepting() {
  net::post(acceptor_.get_executor(), [this] {
    boost::system::error_code ignored;
    acceptor_.close(ignored);
  });
}

}  // namespace mitralsph::server::http
