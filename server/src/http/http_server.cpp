#include "http/http_server.hpp"

#include <boost/asio/post.hpp>
#include <boost/asio/strand.hpp>

#include "http/session.hpp"

namespace mitralsph::server::http {

namespace net = boost::asio;
namespace beast = boost::beast;
using tcp = net::ip::tcp;

HttpServer::HttpServer(net::io_context& ioc, const Router& router, HttpLimits limits,
                       RequestMetrics& metrics, ErrorMapper map_error,
                       std::shared_ptr<net::ssl::context> tls)
    : ioc_(ioc),
      state_(std::make_shared<ConnectionState>(router, limits, metrics, std::move(map_error))),
      acceptor_(net::make_strand(ioc)) {
  state_->tls = std::move(tls);
}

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
          boost::system::error_code addr_ec;
          const auto remote = socket.remote_endpoint(addr_ec);
          const std::string address = addr_ec ? std::string() : remote.address().to_string();
          std::optional<ProtocolError> refusal;
          if (state_->addresses.add(address) >
              static_cast<long>(state_->limits.max_connections_per_address))
            refusal = ProtocolError{429, "Too many connections from one address",
                                    "This address holds the server's maximum of " +
                                        std::to_string(state_->limits.max_connections_per_address) +
                                        " connections; close some, or retry shortly.",
                                    1};
          else if (state_->connections >= static_cast<long>(state_->limits.max_connections))
            refusal = ProtocolError{
                503, "Too many connections",
                "The server holds its maximum number of connections; retry shortly.", 1};
          if (state_->tls)
            std::make_shared<Session<beast::ssl_stream<beast::tcp_stream>>>(
                state_, address, std::move(refusal), std::move(socket), *state_->tls)
                ->run();
          else
            std::make_shared<Session<beast::tcp_stream>>(state_, address, std::move(refusal),
                                                         std::move(socket))
                ->run();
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
