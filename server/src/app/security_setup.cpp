#include "app/security_setup.hpp"

#include <boost/asio/ip/address.hpp>
#include <stdexcept>

namespace mitralsph::server::app {

bool authModeAllowed(const Options& o, std::string& error) {
  if (o.auth == "required") return true;
  boost::system::error_code ec;
  const auto address = boost::asio::ip::make_address(o.listen, ec);
  if (!ec && address.is_loopback()) return true;
  error = "--auth off is only allowed on a loopback address (127.0.0.1, ::1), not on '" + o.listen +
          "': anyone who reaches the port could read, cancel and delete every job. Create "
          "tokens (mitralsph-server token create ...) and pass --auth required.";
  return false;
}

std::shared_ptr<boost::asio::ssl::context> loadTls(const Options& o) {
  if (o.tls_cert.empty()) return nullptr;
  namespace ssl = boost::asio::ssl;
  auto ctx = std::make_shared<ssl::context>(ssl::context::tls_server);
  // TLS 1.2 or newer only; no compression (CRIME).
  ctx->set_options(ssl::context::default_workarounds | ssl::context::no_sslv2 |
                   ssl::context::no_sslv3 | ssl::context::no_tlsv1 | ssl::context::no_tlsv1_1 |
                   ssl::context::no_compression | ssl::context::single_dh_use);
  boost::system::error_code ec;
  ctx->use_certificate_chain_file(o.tls_cert.string(), ec);
  if (ec)
    throw std::runtime_error("cannot load the TLS certificate " + o.tls_cert.string() + ": " +
                             ec.message());
  ctx->use_private_key_file(o.tls_key.string(), ssl::context::pem, ec);
  if (ec)
    throw std::runtime_error("cannot load the TLS key " + o.tls_key.string() + ": " + ec.message());
  return ctx;
}

}  // namespace mitralsph::server::app
