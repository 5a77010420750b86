#pragma once
// The pure router: Request -> Response. The route table is data; handlers are plain functions;
// middleware (authentication later) wraps every matched route; every exception a handler
// throws becomes a response through one error mapper.
#include <exception>
#include <functional>
#include <string>
#include <vector>

#include "http/request.hpp"
#include "http/response.hpp"

namespace mitralsph::server::http {

// Who may call a route; enforced by middleware once tokens exist (issue 8).
enum class Access { open, read, submit, admin };

using Handler = std::function<Response(const Request&)>;

struct Route {
  std::string method;   // "GET", "POST", "DELETE"
  std::string pattern;  // "/v1/jobs/{id}/snapshots/{frame}"
  Access access = Access::read;
  Handler handler;
};

using Next = std::function<Response(Request&)>;
using Middleware = std::function<Response(Request&, const Route&, const Next&)>;
using ErrorMapper = std::function<Response(std::exception_ptr, const Request&)>;

class Router {
 public:
  Router(std::vector<Route> routes, ErrorMapper map_error);
  void use(Middleware m) { middleware_.push_back(std::move(m)); }
  // Never throws. HEAD is answered by the GET route (the session drops the body).
  Response handle(Request request) const;
  const std::vector<Route>& routes() const { return routes_; }

 private:
  struct Compiled {
    std::vector<std::string> segments;  // "{name}" captures one segment
  };
  bool match(const Compiled& c, const std::string& path,
             std::map<std::string, std::string>& params) const;

  std::vector<Route> routes_;
  std::vector<Compiled> compiled_;
  std::vector<Middleware> middleware_;
  ErrorMapper map_error_;
};

// Thrown by the router itself; the error mapper turns these into 404 / 405.
struct RouteNotFound {};
struct MethodNotAllowed {
  std::string allow;
};

}  // namespace mitralsph::server::http
