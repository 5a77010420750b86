#pragma once
// The authentication middleware: every route but the open ones needs a bearer token whose
// role reaches the route's Access; the token's tenant becomes the request's.
#include "auth/authenticator.hpp"
#include "http/router.hpp"

namespace mitralsph::server::api {

// With no authenticator (auth off, loopback only) every caller is the default tenant "".
http::Middleware authenticationMiddleware(auth::Authenticator* authenticator);

}  // namespace mitralsph::server::api
