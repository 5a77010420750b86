#include "api/job_event_stream.hpp"

namespace mitralsph::server::api {

namespace {
constexpr int kReplayBatch = 200;
}

JobEventStream::JobEventStream(jobs::JobService& service, std::string job_id, long last_event_id,
                               Format format)
    : service_(service),
      job_id_(std::move(job_id)),
      last_id_(last_event_id),
      format_(format),
      // Subscribe before the first replay so that nothing falls between the two.
      subscription_(service_.hub().subscribe(job_id_)) {}

JobEventStream::~JobEventStream() {
  close();
}

void JobEventStream::setWake(std::function<void()> wake) {
  if (subscription_) subscription_->setWake(std::move(wake));
}

void JobEventStream::close() {
  if (subscription_) {
    service_.hub().unsubscribe(job_id_, subscription_);
    subscription_->setWake(nullptr);
    subscription_.reset();
  }
  slot_.reset();
}

std::string JobEventStream::format(const jobs::JobEvent& e) {
  last_id_ = e.id;
  if (e.type == "status") {
    const auto s = jobs::parseJobStatus(e.data.value("status", ""));
    if (s && jobs::isFinal(*s)) done_ = true;
  }
  if (format_ == Format::ndjson)
    return nlohmann::json({{"id", e.id}, {"event", e.type}, {"data", e.data}}).dump() + "\n";
  return "id: " + std::to_string(e.id) + "\nevent: " + e.type + "\ndata: " + e.data.dump() + "\n\n";
}

std::string JobEventStream::heartbeat() const {
  return format_ == Format::ndjson ? "{\"event\":\"heartbeat\"}\n" : ": heartbeat\n\n";
}

http::EventStream::Chunk JobEventStream::next() {
  Chunk chunk;
  if (done_ || !subscription_) return {"", true};
  if (first_) {
    if (format_ == Format::sse) chunk.text = "retry: 2000\n\n";
    first_ = false;
  }
  bool lagged = false;
  auto queued = subscription_->drain(lagged);
  if (lagged) replaying_ = true;
  if (replaying_) {
    auto stored = service_.eventsAfter(job_id_, last_id_, kReplayBatch);
    if (static_cast<int>(stored.size()) < kReplayBatch) replaying_ = false;
    for (const auto& e : stored) {
      chunk.text += format(e);
      if (done_) break;
    }
  }
  if (!done_) {
    for (const auto& e : queued) {
      if (e.id <= last_id_) continue;  // already sent by the replay
      chunk.text += format(e);
      if (done_) break;
    }
  }
  if (replaying_ && !done_) return chunk;  // more to replay: the session calls again at once
  if (!done_ && chunk.text.empty() && (subscription_->closed() || !service_.exists(job_id_)))
    done_ = true;  // the server is stopping, or the job was deleted
  chunk.done = done_;
  return chunk;
}

}  // namespace mitralsph::server::api
