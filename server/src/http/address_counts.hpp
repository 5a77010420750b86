#pragma once
// Open connections per client address, so that one address cannot take every connection.
#include <map>
#include <mutex>
#include <string>

namespace mitralsph::server::http {

class AddressCounts {
 public:
  // Counts one more connection from `address`; returns the count including it.
  long add(const std::string& address) {
    std::lock_guard lock(mutex_);
    return ++counts_[address];
  }
  void remove(const std::string& address) {
    std::lock_guard lock(mutex_);
    auto it = counts_.find(address);
    if (it != counts_.end() && --it->second <= 0) counts_.erase(it);
  }

 private:
  std::mutex mutex_;
  std::map<std::string, long> counts_;
};

}  // namespace mitralsph::server::http
