#pragma once
// One connection: reads a request (body limit, timeouts), hands it to the router on the
// handler pool, writes the answer (text, file slice or event stream), keeps alive.
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/ssl.hpp>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>

#include "http/connection_state.hpp"

namespace mitralsph::server::http {

// Stream is beast::tcp_stream (HTTP) or beast::ssl_stream<beast::tcp_stream> (HTTPS).
template <class Stream>
class Session : public std::enable_shared_from_this<Session<Stream>> {
 public:
  // `refusal`: answer with it at once and close (too many connections).
  template <class... StreamArgs>
  Session(std::shared_ptr<ConnectionState> state, std::string address,
          std::optional<ProtocolError> refusal, StreamArgs&&... stream_args);
  ~Session();
  void run();

 private:
  static constexpr bool kTls = !std::is_same_v<Stream, boost::beast::tcp_stream>;
  boost::beast::tcp_stream& lowest() { return boost::beast::get_lowest_layer(stream_); }
  void firstRequest();
  void readRequest();
  void onHeader(boost::beast::error_code ec);
  void onRead(boost::beast::error_code ec);
  void failRequest(const ProtocolError& error);
  void onResponse(Response response);
  void writeText(Response& response, bool keep_alive);
  void writeFile(Response& response, bool keep_alive);
  void onWritten(bool keep_alive, boost::beast::error_code ec);
  void finishRequest();
  void lingerClose();
  void drainInput(std::size_t drained);

  void startStream(Response& response);
  void pumpStream();
  void onChunk(std::string text, bool done);
  void waitStream();
  void writeChunk(std::string text, bool done);
  void endStream(bool graceful);

  Stream stream_;
  boost::beast::flat_buffer buffer_;
  std::shared_ptr<ConnectionState> state_;
  std::string address_;
  std::optional<ProtocolError> refusal_;
  std::optional<boost::beast::http::request_parser<boost::beast::http::string_body>> parser_;
  std::chrono::steady_clock::time_point body_deadline_;
  bool first_request_ = true;
  bool in_request_ = false;

  // The request being answered.
  unsigned version_ = 11;
  bool keep_alive_ = true;
  bool head_ = false;
  std::string method_;
  std::chrono::steady_clock::time_point started_;

  // Event stream state.
  std::shared_ptr<EventStream> events_;
  boost::asio::steady_timer timer_;
  bool wake_pending_ = false;
  bool streaming_ = false;
};

}  // namespace mitralsph::server::http
