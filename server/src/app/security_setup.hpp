#pragma once
// The security side of start-up: whether the auth mode may be used on the listen address,
// and the TLS context from --tls-cert/--tls-key.
#include <boost/asio/ssl/context.hpp>
#include <memory>
#include <string>

#include "app/options.hpp"

namespace mitralsph::server::app {

// Auth off is allowed only on a loopback address; false with `error` set otherwise.
bool authModeAllowed(const Options& o, std::string& error);
// nullptr without --tls-cert; throws with a readable message when the files do not load.
std::shared_ptr<boost::asio::ssl::context> loadTls(const Options& o);

}  // namespace mitralsph::server::app
