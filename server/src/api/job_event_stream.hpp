#pragma once
// A job's Server-Sent Events: persisted events after Last-Event-ID first, then live ones from
// the hub; ends after the status event of a final status.
#include <memory>
#include <string>

#include "http/event_stream.hpp"
#include "jobs/job_service.hpp"

namespace mitralsph::server::api {

class JobEventStream : public http::EventStream {
 public:
  // SSE for browsers and EventSource; NDJSON (one JSON object a line) for curl and services.
  enum class Format { sse, ndjson };
  JobEventStream(jobs::JobService& service, std::string job_id, long last_event_id,
                 Format format = Format::sse);
  ~JobEventStream() override;
  Chunk next() override;
  void setWake(std::function<void()> wake) override;
  void close() override;
  std::string heartbeat() const override;
  // Keeps `slot` (the tenant's event-stream slot) until the stream closes.
  void holdWhileOpen(std::shared_ptr<void> slot) { slot_ = std::move(slot); }

 private:
  std::string format(const jobs::JobEvent& e);

  jobs::JobService& service_;
  std::string job_id_;
  long last_id_;
  Format format_;
  bool replaying_ = true;
  bool first_ = true;
  bool done_ = false;
  std::shared_ptr<jobs::EventHub::Subscription> subscription_;
  std::shared_ptr<void> slot_;
};

}  // namespace mitralsph::server::api
