#include "seampath/http/metrics.hpp"

#include <fmt/format.h>

namespace seampath::http {

void Metrics::observe(std::string_view method, std::string_view route, unsigned status,
                      double seconds) {
  std::lock_guard lock(mutex_);
  ++requests_[{std::string(method), std::string(route), status}];
  Histogram& h = latency_[{std::string(method), std::string(route)}];
  for (std::size_t i = 0; i < kBucketsSeconds.size(); ++i) {
    if (seconds <= kBucketsSeconds[i]) ++h.buckets[i];
  }
  ++h.count;
  h.sum += seconds;
}

std::string Metrics::render() const {
  std::lock_guard lock(mutex_);
  std::string out;
  out += "# HELP seampath_http_requests_total HTTP requests by method, route and status.\n";
  out += "# TYPE seampath_http_requests_total counter\n";
  for (const auto& [key, count] : requests_) {
    const auto& [method, route, status] = key;
    out += fmt::format("seampath_http_requests_total{{method=\"{}\",route=\"{}\",status=\"{}\"}} {}\n",
                       method, route, status, count);
  }
  out += "# HELP seampath_http_request_duration_seconds Request latency by method and route.\n";
  out += "# TYPE seampath_http_request_duration_seconds histogram\n";
  for (const auto& [key, h] : latency_) {
    const auto& [method, route] = key;
    const std::string labels = fmt::format("method=\"{}\",route=\"{}\"", method, route);
    for (std::size_t i = 0; i < kBucketsSeconds.size(); ++i) {
      out += fmt::format("seampath_http_request_duration_seconds_bucket{{{},le=\"{}\"}} {}\n", labels,
                         kBucketsSeconds[i], h.buckets[i]);
    }
    out += fmt::format("seampath_http_request_duration_seconds_bucket{{{},le=\"+Inf\"}} {}\n", labels,
                       h.count);
    out += fmt::format("seampath_http_request_duration_seconds_sum{{{}}} {}\n", labels, h.sum);
    out += fmt::format("seampath_http_request_duration_seconds_count{{{}}} {}\n", labels, h.count);
  }
  return out;
}

}  // namespace seampath::http
