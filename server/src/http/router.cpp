#include "http/router.hpp"

namespace mitralsph::server::http {

namespace {

std::vector<std::string> splitPath(const std::string& path) {
  std::vector<std::string> out;
  std::size_t start = 1;
  while (start <= path.size()) {
    auto end = path.find('/', start);
    if (end == std::string::npos) end = path.size();
    out.push_back(path.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

}  // namespace

Router::Router(std::vector<Route> routes, ErrorMapper map_error)
    : routes_(std::move(routes)), map_error_(std::move(map_error)) {
  for (const auto& r : routes_) compiled_.push_back({splitPath(r.pattern)});
}

bool Router::match(const Compiled& c, const std::string& path,
                   std::map<std::string, std::string>& params) const {
  const auto segs = splitPath(path);
  if (segs.size() != c.segments.size()) return false;
  std::map<std::string, std::string> found;
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const auto& p = c.segments[i];
    if (p.size() > 2 && p.front() == '{' && p.back() == '}') {
      if (segs[i].empty()) return false;
      found[p.substr(1, p.size() - 2)] = segs[i];
    } else if (p != segs[i]) {
      return false;
    }
  }
  params = std::move(found);
  return true;
}

Response Router::handle(Request request) const {
  const std::string method = request.method == "HEAD" ? "GET" : request.method;
  const Route* chosen = nullptr;
  std::string allow;
  for (std::size_t i = 0; i < routes_.size(); ++i) {
    std::map<std::string, std::string> params;
    if (!match(compiled_[i], request.path, params)) continue;
    if (routes_[i].method == method) {
      chosen = &routes_[i];
      request.params = std::move(params);
      break;
    }
    if (!allow.empty()) allow += ", ";
    allow += routes_[i].method;
  }
  Response response;
  try {
    if (!chosen) {
      if (allow.empty()) throw RouteNotFound{};
      throw MethodNotAllowed{allow};
    }
    // Middleware runs outermost first; the handler is the innermost step.
    Next call = [chosen](Request& r) { return chosen->handler(r); };
    for (auto it = middleware_.rbegin(); it != middleware_.rend(); ++it) {
      call = [mw = *it, chosen, inner = std::move(call)](Request& r) {
        return mw(r, *chosen, inner);
      };
    }
    response = call(request);
  } catch (...) {
    response = map_error_(std::current_exception(), request);
  }
  response.route = chosen ? chosen->pattern : "unmatched";
  return response;
}

}  // namespace mitralsph::server::http
