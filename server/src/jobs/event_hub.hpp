#pragma once
// Fans job events out to stream subscribers through bounded queues. publish() never blocks on
// a subscriber: progress events coalesce, and a full queue marks the subscriber lagged (it
// then re-reads the persisted events from the store).
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "jobs/job.hpp"

namespace mitralsph::server::jobs {

class EventHub {
 public:
  class Subscription {
   public:
    explicit Subscription(std::size_t capacity) : capacity_(capacity) {}
    // Takes what is queued; `lagged` tells that events were dropped since the last drain.
    std::vector<JobEvent> drain(bool& lagged);
    void setWake(std::function<void()> wake);
    bool closed() const;

   private:
    friend class EventHub;
    void push(const JobEvent& e);
    void close();
    mutable std::mutex mutex_;
    std::deque<JobEvent> queue_;
    std::size_t capacity_;
    bool lagged_ = false;
    bool closed_ = false;
    std::function<void()> wake_;
  };

  explicit EventHub(std::size_t queue_capacity = 64) : capacity_(queue_capacity) {}
  std::shared_ptr<Subscription> subscribe(const std::string& job_id);
  void unsubscribe(const std::string& job_id, const std::shared_ptr<Subscription>& s);
  void publish(const JobEvent& event);
  // Ends every stream (server stopping); later subscriptions start closed.
  void closeAll();
  std::size_t subscriberCount() const;

 private:
  mutable std::mutex mutex_;
  std::multimap<std::string, std::shared_ptr<Subscription>> subscribers_;
  std::size_t capacity_;
  bool closed_ = false;
};

}  // namespace mitralsph::server::jobs
