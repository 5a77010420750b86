#pragma once
// Request counts and latencies for /metrics (Prometheus text format).
#include <array>
#include <map>
#include <mutex>
#include <string>
#include <tuple>

namespace mitralsph::server::http {

class RequestMetrics {
 public:
  void record(const std::string& method, const std::string& route, unsigned status, double seconds);
  // Appends the request families in Prometheus text format.
  void render(std::string& out) const;

 private:
  static constexpr std::array<double, 10> kBuckets = {0.001, 0.005, 0.01, 0.025, 0.05,
                                                      0.1,   0.25,  0.5,  1.0,   5.0};
  struct Latency {
    std::array<long, kBuckets.size()> buckets{};
    long count = 0;
    double sum = 0;
  };
  mutable std::mutex mutex_;
  std::map<std::tuple<std::string, std::string, unsigned>, long> counts_;
  std::map<std::string, Latency> latency_;
};

std::string escapeLabel(const std::string& s);

}  // namespace mitralsph::server::http
