#include "jobs/event_hub.hpp"

namespace mitralsph::server::jobs {

std::vector<JobEvent> EventHub::Subscription::drain(bool& lagged) {
  std::lock_guard lock(mutex_);
  std::vector<JobEvent> out(queue_.begin(), queue_.end());
  queue_.clear();
  lagged = lagged_;
  lagged_ = false;
  return out;
}

void EventHub::Subscription::setWake(std::function<void()> wake) {
  std::function<void()> now;
  {
    std::lock_guard lock(mutex_);
    wake_ = std::move(wake);
    if (!queue_.empty() || closed_) now = wake_;
  }
  if (now) now();
}

bool EventHub::Subscription::closed() const {
  std::lock_guard lock(mutex_);
  return closed_;
}

void EventHub::Subscription::push(const JobEvent& e) {
  std::function<void()> wake;
  {
    std::lock_guard lock(mutex_);
    if (e.type == "progress" && !queue_.empty() && queue_.back().type == "progress") {
      queue_.back() = e;  // only the latest progress matters
    } else if (queue_.size() >= capacity_) {
      queue_.clear();
      lagged_ = true;
    } else {
      queue_.push_back(e);
    }
    wake = wake_;
  }
  if (wake) wake();
}

void EventHub::Subscription::close() {
  std::function<void()> wake;
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
    wake = wake_;
  }
  if (wake) wake();
}

std::shared_ptr<EventHub::Subscription> EventHub::subscribe(const std::string& job_id) {
  auto s = std::make_shared<Subscription>(capacity_);
  std::lock_guard lock(mutex_);
  if (closed_)
    s->closed_ = true;
  else
    subscribers_.emplace(job_id, s);
  return s;
}

void EventHub::unsubscribe(const std::string& job_id, const std::shared_ptr<Subscription>& s) {
  std::lock_guard lock(mutex_);
  auto [lo, hi] = subscribers_.equal_range(job_id);
  for (auto it = lo; it != hi; ++it) {
    if (it->second == s) {
      subscribers_.erase(it);
      return;
    }
  }
}

void EventHub::publish(const JobEvent& event) {
  std::vector<std::shared_ptr<Subscription>> targets;
  {
    std::lock_guard lock(mutex_);
    auto [lo, hi] = subscribers_.equal_range(event.job_id);
    for (auto it = lo; it != hi; ++it) targets.push_back(it->second);
  }
  for (auto& t : targets) t->push(event);
}

void EventHub::closeAll() {
  std::multimap<std::string, std::shared_ptr<Subscription>> all;
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
    all.swap(subscribers_);
  }
  for (auto& [id, s] : all) s->close();
}

std::size_t EventHub::subscriberCount() const {
  std::lock_guard lock(mutex_);
  return subscribers_.size();
}

}  // namespace mitralsph::server::jobs
