#include "http/session.hpp"

#include <algorithm>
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

template <class Stream>
template <class... StreamArgs>
Session<Stream>::Session(std::shared_ptr<ConnectionState> state, std::string address,
                         std::optional<ProtocolError> refusal, StreamArgs&&... stream_args)
    : stream_(std::forward<StreamArgs>(stream_args)...),
      state_(std::move(state)),
      address_(std::move(address)),
      refusal_(std::move(refusal)),
      timer_(stream_.get_executor()) {
  ++state_->connections;
}

template <class Stream>
Session<Stream>::~Session() {
  if (in_request_) --state_->active_requests;
  if (streaming_) --state_->active_streams;
  if (events_) events_->close();
  --state_->connections;
  state_->addresses.remove(address_);
}

template <class Stream>
void Session<Stream>::run() {
  net::dispatch(stream_.get_executor(), [self = this->shared_from_this()] {
    if constexpr (kTls) {
      // The handshake is part of the headers' time: a client that stalls in it is cut off.
      self->lowest().expires_after(self->state_->limits.header_timeout);
      self->stream_.async_handshake(boost::asio::ssl::stream_base::server,
                                    [self](beast::error_code ec) {
                                      if (!ec) self->firstRequest();
                                    });
    } else {
      self->firstRequest();
    }
  });
}

// A connection over a cap is answered at once, without waiting for its request: it must not
// hold a slot for as long as a slow client could take to send headers.
template <class Stream>
void Session<Stream>::firstRequest() {
  if (!refusal_) return readRequest();
  started_ = std::chrono::steady_clock::now();
  failRequest(*refusal_);
}

template <class Stream>
void Session<Stream>::readRequest() {
  parser_.emplace();
  parser_->body_limit(state_->limits.max_body_bytes);
  parser_->header_limit(static_cast<std::uint32_t>(state_->limits.max_header_bytes));
  // A slow or silent client loses its connection. A new connection has header_timeout for
  // its headers and read_timeout for the whole request; a kept-alive one idle_timeout for the
  // next headers and then read_timeout for the body. The headers are read first, so an
  // oversized Content-Length is refused (413) before a byte of the body is read.
  const auto now = std::chrono::steady_clock::now();
  if (first_request_) {
    body_deadline_ = now + state_->limits.read_timeout;
    lowest().expires_at(std::min(now + state_->limits.header_timeout, body_deadline_));
  } else {
    lowest().expires_after(state_->limits.idle_timeout);
  }
  bhttp::async_read_header(
      stream_, buffer_, *parser_,
      [self = this->shared_from_this()](beast::error_code ec, std::size_t) { self->onHeader(ec); });
}

template <class Stream>
void Session<Stream>::onHeader(beast::error_code ec) {
  if (ec || parser_->is_done()) return onRead(ec);
  if (!first_request_)
    body_deadline_ = std::chrono::steady_clock::now() + state_->limits.read_timeout;
  lowest().expires_at(body_deadline_);
  bhttp::async_read(
      stream_, buffer_, *parser_,
      [self = this->shared_from_this()](beast::error_code ec, std::size_t) { self->onRead(ec); });
}

template <class Stream>
void Session<Stream>::onRead(beast::error_code ec) {
  if (ec == bhttp::error::end_of_stream || ec == net::error::eof ||
      ec == net::error::connection_reset || ec == beast::error::timeout ||
      ec == net::error::operation_aborted || ec == net::ssl::error::stream_truncated) {
    beast::error_code ignored;
    lowest().socket().shutdown(net::ip::tcp::socket::shutdown_send, ignored);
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
  const auto remote = lowest().socket().remote_endpoint(addr_ec);
  if (!addr_ec) request.remote_address = remote.address().to_string();
  keep_alive_ = msg.keep_alive();
  head_ = request.method == "HEAD";
  if (!parseTarget(request.target, request.path, request.query))
    return failRequest({400, "Bad request target",
                        "The target must be an absolute path without '..' segments, "
                        "with valid percent-encoding."});

  in_request_ = true;
  ++state_->active_requests;
  // Handlers read the store and result files: never on an I/O thread.
  net::post(
      state_->pool, [self = this->shared_from_this(), request = std::move(request)]() mutable {
        Response response = self->state_->router.handle(std::move(request));
        net::post(self->stream_.get_executor(), [self, response = std::move(response)]() mutable {
          self->onResponse(std::move(response));
        });
      });
}

template <class Stream>
void Session<Stream>::failRequest(const ProtocolError& error) {
  Request request;
  request.method = method_;
  Response response = state_->map_error(std::make_exception_ptr(error), request);
  response.route = "protocol";
  response.close = true;
  in_request_ = true;
  ++state_->active_requests;
  onResponse(std::move(response));
}

template <class Stream>
void Session<Stream>::onResponse(Response response) {
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  state_->metrics.record(method_, response.route, response.status, seconds);
  const bool keep_alive = keep_alive_ && !response.close && !state_->draining;
  if (response.stream && !head_) return startStream(response);
  if (response.file) return writeFile(response, keep_alive);
  writeText(response, keep_alive);
}

template <class Stream>
void Session<Stream>::writeText(Response& response, bool keep_alive) {
  if (head_) {
    auto msg = std::make_shared<bhttp::response<bhttp::empty_body>>(
        static_cast<bhttp::status>(response.status), version_);
    copyHeaders(response, *msg);
    msg->content_length(response.file ? response.file->length : response.body.size());
    msg->keep_alive(keep_alive);
    lowest().expires_after(state_->limits.write_timeout);
    bhttp::async_write(stream_, *msg,
                       [self = this->shared_from_this(), msg, keep_alive](
                           beast::error_code ec, std::size_t) { self->onWritten(keep_alive, ec); });
    return;
  }
  auto msg = std::make_shared<bhttp::response<bhttp::string_body>>(
      static_cast<bhttp::status>(response.status), version_);
  copyHeaders(response, *msg);
  msg->body() = std::move(response.body);
  msg->keep_alive(keep_alive);
  msg->prepare_payload();
  lowest().expires_after(state_->limits.write_timeout);
  bhttp::async_write(stream_, *msg,
                     [self = this->shared_from_this(), msg, keep_alive](
                         beast::error_code ec, std::size_t) { self->onWritten(keep_alive, ec); });
}

template <class Stream>
void Session<Stream>::writeFile(Response& response, bool keep_alive) {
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
  lowest().expires_after(state_->limits.write_timeout);
  bhttp::async_write(stream_, *msg,
                     [self = this->shared_from_this(), msg, keep_alive](
                         beast::error_code ec, std::size_t) { self->onWritten(keep_alive, ec); });
}

template <class Stream>
void Session<Stream>::finishRequest() {
  if (in_request_) {
    in_request_ = false;
    --state_->active_requests;
  }
}

template <class Stream>
void Session<Stream>::onWritten(bool keep_alive, beast::error_code ec) {
  finishRequest();
  if (ec) {
    beast::error_code ignored;
    lowest().socket().shutdown(net::ip::tcp::socket::shutdown_both, ignored);
    return;
  }
  if (!keep_alive) return lingerClose();
  readRequest();
}

// Closing with unread request bytes makes the kernel reset the connection, and the client may
// lose the answer (a 413, say) it has not read yet: read and drop a little first.
template <class Stream>
void Session<Stream>::lingerClose() {
  if constexpr (kTls) {
    // close_notify, so the client sees a clean end rather than a truncation.
    lowest().expires_after(std::chrono::seconds(1));
    stream_.async_shutdown([self = this->shared_from_this()](beast::error_code) {
      beast::error_code ignored;
      self->lowest().socket().shutdown(net::ip::tcp::socket::shutdown_both, ignored);
    });
    return;
  }
  beast::error_code ignored;
  lowest().socket().shutdown(net::ip::tcp::socket::shutdown_send, ignored);
  lowest().expires_after(std::chrono::seconds(1));
  drainInput(0);
}

template <class Stream>
void Session<Stream>::drainInput(std::size_t drained) {
  constexpr std::size_t kMaxDrain = 1u << 20;
  if (drained > kMaxDrain) return;
  auto buf = std::make_shared<std::array<char, 16384>>();
  stream_.async_read_some(net::buffer(*buf), [self = this->shared_from_this(), buf, drained](
                                                 beast::error_code ec, std::size_t n) {
    if (!ec) self->drainInput(drained + n);
  });
}

// Event streams: the header once (chunked), then one chunk per batch of events, a heartbeat
// comment while idle, the last chunk when the stream ends. Per-write timeouts only.
template <class Stream>
void Session<Stream>::startStream(Response& response) {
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
  std::weak_ptr<Session> weak = this->weak_from_this();
  events_->setWake([weak] {
    if (auto self = weak.lock()) {
      net::post(self->stream_.get_executor(), [self] {
        self->wake_pending_ = true;
        self->timer_.cancel();
      });
    }
  });
  lowest().expires_after(state_->limits.write_timeout);
  bhttp::async_write_header(
      stream_, *serializer,
      [self = this->shared_from_this(), msg, serializer](beast::error_code ec, std::size_t) {
        if (ec) return self->endStream(false);
        self->pumpStream();
      });
}

template <class Stream>
void Session<Stream>::pumpStream() {
  wake_pending_ = false;
  net::post(state_->pool, [self = this->shared_from_this()] {
    auto chunk = self->events_->next();
    net::post(self->stream_.get_executor(), [self, chunk = std::move(chunk)]() mutable {
      self->onChunk(std::move(chunk.text), chunk.done);
    });
  });
}

template <class Stream>
void Session<Stream>::onChunk(std::string text, bool done) {
  if (!text.empty()) return writeChunk(std::move(text), done);
  if (done) return endStream(true);
  waitStream();
}

template <class Stream>
void Session<Stream>::waitStream() {
  if (wake_pending_) return pumpStream();
  lowest().expires_never();
  timer_.expires_after(state_->limits.heartbeat);
  timer_.async_wait([self = this->shared_from_this()](beast::error_code ec) {
    if (ec) return self->pumpStream();  // woken: something may be ready
    self->writeChunk(self->events_->heartbeat(), false);
  });
}

template <class Stream>
void Session<Stream>::writeChunk(std::string text, bool done) {
  auto data = std::make_shared<std::string>(std::move(text));
  lowest().expires_after(state_->limits.write_timeout);
  net::async_write(
      stream_, bhttp::make_chunk(net::buffer(*data)),
      [self = this->shared_from_this(), data, done](beast::error_code ec, std::size_t) {
        if (ec) return self->endStream(false);
        if (done) return self->endStream(true);
        self->pumpStream();
      });
}

template <class Stream>
void Session<Stream>::endStream(bool graceful) {
  if (events_) {
    events_->close();
    events_.reset();
  }
  if (streaming_) {
    streaming_ = false;
    --state_->active_streams;
  }
  auto shutdown = [self = this->shared_from_this()] {
    beast::error_code ignored;
    self->lowest().socket().shutdown(net::ip::tcp::socket::shutdown_both, ignored);
  };
  if (!graceful) return shutdown();
  lowest().expires_after(state_->limits.write_timeout);
  net::async_write(
      stream_, bhttp::make_chunk_last(),
      [self = this->shared_from_this(), shutdown](beast::error_code, std::size_t) { shutdown(); });
}

template class Session<beast::tcp_stream>;
template Session<beast::tcp_stream>::Session(std::shared_ptr<ConnectionState>, std::string,
                                             std::optional<ProtocolError>, net::ip::tcp::socket&&);
template class Session<beast::ssl_stream<beast::tcp_stream>>;
template Session<beast::ssl_stream<beast::tcp_stream>>::Session(std::shared_ptr<ConnectionState>,
                                                                std::string,
                                                                std::optional<ProtocolError>,
                                                                net::ip::tcp::socket&&,
                                                                boost::asio::ssl::context&);

}  // namespace mitralsph::server::http
