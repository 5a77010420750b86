#include "api/web_handlers.hpp"

#include <cstdint>
#include <string>

#include "api/web_assets.hpp"

namespace mitralsph::server::api {

namespace {

// The page loads only its own scripts and styles and talks only to this server; with no inline
// script allowed, markup that slipped into the page could not run (the page also never builds
// markup from API strings: clients/web/dom.js).
constexpr const char* kContentSecurityPolicy =
    "default-src 'self'; script-src 'self'; style-src 'self'; img-src 'self' data:; "
    "connect-src 'self'; object-src 'none'; base-uri 'none'; form-action 'self'; "
    "frame-ancestors 'none'";

std::string_view contentType(std::string_view name) {
  auto ends = [&](std::string_view ext) {
    return name.size() >= ext.size() && name.substr(name.size() - ext.size()) == ext;
  };
  if (ends(".html")) return "text/html; charset=utf-8";
  if (ends(".js")) return "text/javascript; charset=utf-8";
  if (ends(".css")) return "text/css; charset=utf-8";
  if (ends(".svg")) return "image/svg+xml";
  if (ends(".png")) return "image/png";
  return "application/octet-stream";
}

// FNV-1a: the content is fixed at build time, so its hash is a strong enough validator.
std::string etagOf(std::string_view content) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : content) h = (h ^ c) * 1099511628211ull;
  char buf[24];
  std::snprintf(buf, sizeof buf, "\"%016llx\"", static_cast<unsigned long long>(h));
  return buf;
}

http::Handler serve(const WebAsset& asset) {
  return [&asset, etag = etagOf(asset.content)](const http::Request& r) {
    http::Response res;
    if (auto inm = r.header("if-none-match"); inm && *inm == etag) {
      res = http::Response::empty(304);
    } else {
      res = http::Response::text(200, std::string(asset.content), contentType(asset.name));
    }
    res.headers.set("ETag", etag);
    // Revalidate every time: a new server build must not be hidden behind a cached script.
    res.headers.set("Cache-Control", "no-cache");
    res.headers.set("X-Content-Type-Options", "nosniff");
    res.headers.set("Referrer-Policy", "no-referrer");
    res.headers.set("Content-Security-Policy", kContentSecurityPolicy);
    return res;
  };
}

}  // namespace

std::vector<http::Route> webRoutes() {
  std::vector<http::Route> routes;
  for (const auto& asset : webAssets()) {
    // The page is open like /healthz: it holds no data, and every API call it makes is
    // checked on its own.
    if (asset.name == "index.html")
      routes.push_back({"GET", "/", http::Access::open, serve(asset)});
    routes.push_back({"GET", "/web/" + std::string(asset.name), http::Access::open, serve(asset)});
  }
  return routes;
}

}  // namespace mitralsph::server::api
