#pragma once
// The web viewer's files (clients/web), compiled into the server by
// server/cmake/embed_web_assets.cmake.
#include <string_view>
#include <vector>

namespace mitralsph::server::api {

struct WebAsset {
  std::string_view name;  // the file's name in clients/web, e.g. "app.js"
  std::string_view content;
};

const std::vector<WebAsset>& webAssets();

}  // namespace mitralsph::server::api
