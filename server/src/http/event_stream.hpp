#pragma once
// A server-sent event stream as the session sees it: it pulls text to write and is woken when
// more may be ready. What the events are is the stream's business, not the session's.
#include <functional>
#include <string>

namespace mitralsph::server::http {

class EventStream {
 public:
  struct Chunk {
    std::string text;   // ready-to-send SSE text ("" when nothing is ready now)
    bool done = false;  // the stream has ended after `text`
  };
  virtual ~EventStream() = default;
  // Called on a handler thread, never an I/O thread (it may read the store).
  virtual Chunk next() = 0;
  // `wake` may be called from any thread whenever next() may have something new.
  virtual void setWake(std::function<void()> wake) = 0;
  // The client went away or the server is stopping.
  virtual void close() = 0;
  // What to write while nothing happens, so that proxies and clients see a live connection.
  virtual std::string heartbeat() const { return ": heartbeat\n\n"; }
};

}  // namespace mitralsph::server::http
