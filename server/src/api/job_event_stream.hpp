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
  JobEventStream(jobs::JobService& service, std::string job_id, long last_event_id);
  ~JobEventStream() override;
  Chunk next() override;
  void setWake(std::function<void()> wake) override;
  void close() override;

 private:
  std::string format(const jobs::JobEvent& e);

  jobs::JobService& service_;
  std::string job_id_;
  long last_id_;
  bool replaying_ = true;
  bool first_ = true;
  bool done_ = false;
  std::shared_ptr<jobs::EventHub::Subscription> subscription_;
};

}  // namespace mitralsph::server::api
