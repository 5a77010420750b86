#pragma once
// A parsed HTTP request as the router sees it: no sockets, no Beast types.
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace mitralsph::server::http {

// Header names are stored lower-case; lookups ignore case.
class Headers {
 public:
  void add(std::string_view name, std::string_view value);
  void set(std::string_view name, std::string_view value);
  std::optional<std::string> get(std::string_view name) const;
  const std::vector<std::pair<std::string, std::string>>& all() const { return items_; }

 private:
  std::vector<std::pair<std::string, std::string>> items_;
};

std::string toLower(std::string_view s);

struct Request {
  std::string method;                         // upper case, e.g. "GET"
  std::string target;                         // as received, with the query
  std::string path;                           // percent-decoded, without the query
  std::map<std::string, std::string> query;   // decoded; the last of repeated names wins
  std::map<std::string, std::string> params;  // path parameters, filled by the router
  Headers headers;
  std::string body;
  std::string remote_address;
  // Who is calling; filled by middleware (authentication comes later, issue 8).
  std::string tenant;

  std::optional<std::string> header(std::string_view name) const { return headers.get(name); }
  std::optional<std::string> queryParam(const std::string& name) const;
};

// Splits a request target into a decoded path and query map. Returns false for targets that
// are not origin-form, contain NUL, or have ".." segments.
bool parseTarget(std::string_view target, std::string& path,
                 std::map<std::string, std::string>& query);

}  // namespace mitralsph::server::http
