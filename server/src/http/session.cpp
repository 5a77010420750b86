#include "http/session.hpp"

#include <array>
#include <boost/asio/dispatch.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/write.hpp>

#include "http/file_slice_body.hpp"

namespace mitralsph::server::http {

namespace net = boost::asio;
namespace beast = boost::beast;
namespace bhttp = boost::beast::http;

namespace {

template <class Body>
void copyHeaders(const Response& from, bhttp::response<Body>& to) {
  for (const auto& [name, value] : from.headers.all()) to.insert(name, value);
}

}  // namespace

Session::Session(net::ip::tcp::socket&& socket, std::shared_ptr<ConnectionState> state,
                 bool overloaded)
    : stream_(std::move(socket)),
      state_(std::move(state)),
      overloaded_(overloaded),
      timer_(stream_.get_executor()) {
  ++state_->connections;
}

Session::~Session() {
  if (in_request_) --state_->active_requests;
  if (streaming_) --state_->active_streams;
  if (events_) events_->close();
  --state_->connections;
}

void Session::run() {
  net::dispatch(stream_.get_executor(), [self = shared_from_this()] { self->readRequest(); });
}

void Session::readRequest() {
  parser_.emplace();
  parser_->body_limit(state_->limits.max_body_bytes);
  parser_->header_limit(static_cast<std::uint32_t>(state_->limits.max_header_bytes));
  // A slow or silent client loses its connection: the deadline covers the whole request.
  stream_.expires_after(first_request_ ? state_->limits.read_timeout : state_->limits.idle_timeout);
  bhttp::async_read(
      stream_, buffer_, *parser_,
      [self = shared_from_this()](beast::error_code ec, std::size_t) { self->onRead(ec); });
}

void Session::onRead(beast::error_code ec) {
  if (ec == bhttp::error::end_of_stream || ec == net::error::eof ||
      ec == net::error::connection_reset || ec == beast::error::timeout ||
      ec == net::error::operation_aborted) {
    beast::error_code ignored;
    stream_.socket().shutdown(net::ip::tcp::socket::shutdown_send, ignored);
    return;
  }
  version_ = parser_->get().version();
  keep_alive_ = false;
  head_ = false;
  method_ = std::string(parser_->get().method_string());
  started_ = std::chrono::steady_clock::now();
  if (ec == bhttp::error::body_limit) {
    return failRequest({413, "Request body too large",
                        "The body is larger than the server's limit of " +
                            std::to_string(state_->limits.max_body_bytes) + " bytes."});
  }
  if (ec == bhttp::error::header_limit) {
    return failRequest({431, "Request headers too large",
                        "The request's headers are larger than the server's limit of " +
                            std::to_string(state_->limits.max_header_bytes) + " bytes."});
  }
  if (ec) return failRequest({400, "Malformed HTTP request", ec.message()});
  first_request_ = false;

  auto& msg = parser_->get();
  Request request;
  request.method = method_;
  request.target = std::string(msg.target());
  for (const auto& field : msg) request.headers.add(field.name_string(), field.value());
  request.body = std::move(msg.body());
  beast::error_code addr_ec;
  const auto remote = stream_.socket().remote_endpoint(addr_ec);
  if (!addr_ec) request.remote_address = remote.address().to_string();
  keep_alive_ = msg.keep_alive();
  head_ = request.method == "HEAD";
  if (!parseTarget(request.target, request.path, request.query))
    return failRequest({400, "Bad request target",
                        "The target must be an absolute path without '..' segments, "
                        "with valid percent-encoding."});
  if (overloaded_)
    return failRequest({503, "Too many connections",
                        "The server holds its maximum number of connections; retry shortly.", 1});

  in_request_ = true;
  ++state_->active_requests;
  // Handlers read the store and result files: never on an I/O thread.
  net::post(state_->pool, [self = shared_from_this(), request = std::move(request)]() mutable {
    Response response = self->state_->router.handle(std::move(request));
    net::post(self->stream_.get_executor(), [self, response = std::move(response)]() mutable {
      self->onResponse(std::move(response));
    });
  });
}

void Session::failRequest(const ProtocolError& error) {
  Request request;
  request.method = method_;
  Response response = state_->map_error(std::make_exception_ptr(error), request);
  response.route = "protocol";
  response.close = true;
  in_request_ = true;
  ++state_->active_requests;
  onResponse(std::move(response));
}

void Session::onResponse(Response response) {
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  state_->metrics.record(method_, response.route, response.status, seconds);
  const bool keep_alive = keep_alive_ && !response.close && !state_->draining;
  if (response.stream && !head_) return startStream(response);
  if (response.file) return writeFile(response, keep_alive);
  writeText(response, keep_alive);
}

void Session::writeText(Response& response, bool keep_alive) {
  if (head_) {
    auto msg = std::make_shared<bhttp::response<bhttp::empty_body>>(
        static_cast<bhttp::status>(response.status), version_);
    copyHeaders(response, *msg);
    msg->content_length(response.file ? response.file->length : response.body.size());
    msg->keep_alive(keep_alive);
    stream_.expires_after(state_->limits.write_timeout);
    bhttp::async_write(stream_, *msg,
                       [self = shared_from_this(), msg, keep_alive](
                           beast::error_code ec, std::size_t) { self->onWritten(keep_alive, ec); });
    return;
  }
  auto msg = std::make_shared<bhttp::response<bhttp::string_body>>(
      static_cast<bhttp::status>(response.status), version_);
  copyHeaders(response, *msg);
  msg->body() = std::move(response.body);
  msg->keep_alive(keep_alive);
  msg->prepare_payload();
  stream_.expires_after(state_->limits.write_timeout);
  bhttp::async_write(stream_, *msg,
                     [self = shared_from_this(), msg, keep_alive](
                         beast::error_code ec, std::size_t) { self->onWritten(keep_alive, ec); });
}

void Session::writeFile(Response& response, bool keep_alive) {
  if (head_) return writeText(response, keep_alive);
  auto msg = std::make_shared<bhttp::response<FileSliceBody>>(
      static_cast<bhttp::status>(response.status), version_);
  beast::error_code ec;
  msg->body().file.open(response.file->path.c_str(), beast::file_mode::read, ec);
  if (ec) {
    Request request;
    Response failure = state_->map_error(
        std::make_exception_ptr(ProtocolError{500, "Result file unreadable", ec.message()}),
        request);
    failure.route = response.route;
    return writeText(failure, false);
  }
  msg->body().offset = response.file->offset;
  msg->body().length = response.file->length;
  copyHeaders(response, *msg);
  msg->keep_alive(keep_alive);
  msg->prepare_payload();
  stream_.expires_after(state_->limits.write_timeout);
  bhttp::async_write(stream_, *msg,
                     [self = shared_from_this(), msg, keep_alive](
                         beast::error_code ec, std::size_t) { self->onWritten(keep_alive, ec); });
}

void Session::finishRequest() {
  if (in_request_) {
    in_request_ = false;
    --state_->active_requests;
  }
}

void Session::onWritten(bool keep_alive, beast::error_code ec) {
  finishRequest();
  if (ec) {
    beast::error_code ignored;
    stream_.socket().shutdown(net::ip::tcp::socket::shutdown_both, ignored);
    return;
  }
  if (!keep_alive) return lingerClose();
  readRequest();
}

// Closing with unread request bytes makes the kernel reset the connection, and the client may
// lose the answer (a 413, say) it has not read yet: read and drop a little first.
void Session::lingerClose() {
  beast::error_code ignored;
  stream_.socket().shutdown(net::ip::tcp::socket::shutdown_send, ignored);
  stream_.expires_after(std::chrono::seconds(1));
  drainInput(0);
}

void Session::drainInput(std::size_t drained) {
  constexpr std::size_t kMaxDrain = 1u << 20;
  if (drained > kMaxDrain) return;
  auto buf = std::make_shared<std::array<char, 16384>>();
  stream_.async_read_some(net::buffer(*buf), [self = shared_from_this(), buf, drained](
                                                 beast::error_code ec, std::size_t n) {
    if (!ec) self->drainInput(drained + n);
  });
}

// Event streams: the header once (chunked), then one chunk per batch of events, a heartbeat
// comment while idle, the last chunk when the stream ends. Per-write timeouts only.
void Session::startStream(Response& response) {
  events_ = response.stream;
  streaming_ = true;
  ++state_->active_streams;
  finishRequest();
  auto msg = std::make_shared<bhttp::response<bhttp::empty_body>>(
      static_cast<bhttp::status>(response.status), version_);
  copyHeaders(response, *msg);
  if (msg->find(bhttp::field::content_type) == msg->end())
    msg->set(bhttp::field::content_type, "text/event-stream");
  msg->set(bhttp::field::cache_control, "no-cache");
  msg->keep_alive(false);
  msg->chunked(true);
  auto serializer = std::make_shared<bhttp::response_serializer<bhttp::empty_body>>(*msg);
  std::weak_ptr<Session> weak = weak_from_this();
  events_->setWake([weak] {
    if (auto self = weak.lock()) {
      net::post(self->stream_.get_executor(), [self] {
        self->wake_pending_ = true;
        self->timer_.cancel();
      });
    }
  });
  stream_.expires_after(state_->limits.write_timeout);
  bhttp::async_write_header(
      stream_, *serializer,
      [self = shared_from_this(), msg, serializer](beast::error_code ec, std::size_t) {
        if (ec) return self->endStream(false);
        self->pumpStream();
      });
}

void Session::pumpStream() {
  wake_pending_ = false;
  net::post(state_->pool, [self = shared_from_this()] {
    auto chunk = self->events_->next();
    net::post(self->stream_.get_executor(), [self, chunk = std::move(chunk)]() mutable {
      self->onChunk(std::move(chunk.text), chunk.done);
    });
  });
}

void Session::onChunk(std::string text, bool done) {
  if (!text.empty()) return writeChunk(std::move(text), done);
  if (done) return endStream(true);
  waitStream();
}

void Session::waitStream() {
  if (wake_pending_) return pumpStream();
  stream_.expires_never();
  timer_.expires_after(state_->limits.heartbeat);
  timer_.async_wait([self = shared_from_this()](beast::error_code ec) {
    if (ec) return self->pumpStream();  // woken: something may be ready
    self->writeChunk(self->events_->heartbeat(), false);
  });
}

void Session::writeChunk(std::string text, bool done) {
  auto data = std::make_shared<std::string>(std::move(text));
  stream_.expires_after(state_->limits.write_timeout);
  net::async_write(stream_, bhttp::make_chunk(net::buffer(*data)),
                   [self = shared_from_this(), data, done](beast::error_code ec, std::size_t) {
                     if (ec) return self->endStream(false);
                     if (done) return self->endStream(true);
                     self->pumpStream();
                   });
}

void Session::endStream(bool graceful) {
  if (events_) {
    events_->close();
    events_.reset();
  }
  if (streaming_) {
    streaming_ = false;
    --state_->active_streams;
  }
  auto shutdown = [self = shared_from_this()] {
    beast::error_code ignored;
    self->stream_.socket().shutdown(net::ip::tcp::socket::shutdown_both, ignored);
  };
  if (!graceful) return shutdown();
  stream_.expires_after(state_->limits.write_timeout);
  net::async_write(
      stream_, bhttp::make_chunk_last(),
      [self = shared_from_this(), shutdown](beast::error_code, std::size_t) { shutdown(); });
}

}  // namespace mitralsph::server::http
