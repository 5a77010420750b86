#include "http/metrics.hpp"

#include <cstdio>

namespace mitralsph::server::http {

std::string escapeLabel(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '\\' || c == '"') out.push_back('\\');
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out.push_back(c);
  }
  return out;
}

void RequestMetrics::record(const std::string& method, const std::string& route, unsigned status,
                            double seconds) {
  std::lock_guard lock(mutex_);
  ++counts_[{method, route, status}];
  auto& l = latency_[route];
  for (std::size_t i = 0; i < kBuckets.size(); ++i)
    if (seconds <= kBuckets[i]) ++l.buckets[i];
  ++l.count;
  l.sum += seconds;
}

void RequestMetrics::render(std::string& out) const {
  std::lock_guard lock(mutex_);
  char num[64];
  out += "# HELP mitralsph_http_requests_total HTTP requests answered.\n";
  out += "# TYPE mitralsph_http_requests_total counter\n";
  for (const auto& [key, n] : counts_) {
    const auto& [method, route, status] = key;
    out += "mitralsph_http_requests_total{method=\"" + escapeLabel(method) + "\",route=\"" +
           escapeLabel(route) + "\",status=\"" + std::to_string(status) + "\"} " +
           std::to_string(n) + "\n";
  }
  out += "# HELP mitralsph_http_request_duration_seconds Time from request read to response.\n";
  out += "# TYPE mitralsph_http_request_duration_seconds histogram\n";
  for (const auto& [route, l] : latency_) {
    const std::string r = escapeLabel(route);
    for (std::size_t i = 0; i < kBuckets.size(); ++i) {
      std::snprintf(num, sizeof num, "%g", kBuckets[i]);
      out += "mitralsph_http_request_duration_seconds_bucket{route=\"" + r + "\",le=\"" + num +
             "\"} " + std::to_string(l.buckets[i]) + "\n";
    }
    out += "mitralsph_http_request_duration_seconds_bucket{route=\"" + r + "\",le=\"+Inf\"} " +
           std::to_string(l.count) + "\n";
    std::snprintf(num, sizeof num, "%.6f", l.sum);
    out += "mitralsph_http_request_duration_seconds_sum{route=\"" + r + "\"} " + num + "\n";
    out += "mitralsph_http_request_duration_seconds_count{route=\"" + r + "\"} " +
           std::to_string(l.count) + "\n";
  }
}

}  // namespace mitralsph::server::http
