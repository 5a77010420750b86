#pragma once
// What a handler answers: a status, headers, and one of a text body, a byte range of a file,
// or an event stream that the session keeps writing.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "http/event_stream.hpp"
#include "http/request.hpp"

namespace mitralsph::server::http {

struct FileSlice {
  std::filesystem::path path;
  std::uint64_t offset = 0;
  std::uint64_t length = 0;
};

struct Response {
  unsigned status = 200;
  Headers headers;
  std::string body;
  std::optional<FileSlice> file;        // body from a file instead of `body`
  std::shared_ptr<EventStream> stream;  // a text/event-stream kept open by the session
  std::string route;                    // the route pattern that answered (metrics label)
  bool close = false;                   // close the connection after this response

  static Response json(unsigned status, const nlohmann::json& body);
  static Response text(unsigned status, std::string body, std::string_view content_type);
  static Response empty(unsigned status);
};

}  // namespace mitralsph::server::http
