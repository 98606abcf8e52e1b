#include "service/http/metrics.h"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace jp::service {
namespace {

constexpr const char* kMethodNames[Metrics::kMethods] = {"GET",   "POST", "DELETE",  "PUT",
                                                         "PATCH", "HEAD", "OPTIONS", "other"};

int MethodIndex(std::string_view method) {
  for (int i = 0; i + 1 < Metrics::kMethods; ++i) {
    if (method == kMethodNames[i]) return i;
  }
  return Metrics::kMethods - 1;
}

// Prometheus floats: the shortest text that reads back as the same double.
std::string Number(double v) {
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, end) : "NaN";
}

void Header(std::string* out, const char* name, const char* type, const char* help) {
  *out += "# HELP ";
  *out += name;
  *out += ' ';
  *out += help;
  *out += "\n# TYPE ";
  *out += name;
  *out += ' ';
  *out += type;
  *out += '\n';
}

}  // namespace

void Metrics::RecordRequest(RouteId route, std::string_view method, int status, double seconds) {
  int r = static_cast<int>(route);
  if (r < 0 || r >= kRouteCount) r = 0;
  if (status < kMinStatus || status > kMaxStatus) status = 500;
  std::size_t index = (static_cast<std::size_t>(r) * kMethods + MethodIndex(method)) * kStatuses +
                      (status - kMinStatus);
  requests_[index].fetch_add(1, std::memory_order_relaxed);

  Histogram& h = durations_[r];
  for (std::size_t b = 0; b < kBuckets.size(); ++b) {
    if (seconds <= kBuckets[b]) {
      h.buckets[b].fetch_add(1, std::memory_order_relaxed);
      break;
    }
  }
  h.count.fetch_add(1, std::memory_order_relaxed);
  double us = std::max(0.0, seconds) * 1e6;
  h.sum_us.fetch_add(static_cast<std::uint64_t>(std::llround(us)), std::memory_order_relaxed);
}

std::string Metrics::Render(const MetricsGauges& gauges) const {
  std::string out;
  out.reserve(4096);

  Header(&out, "jampacker_http_requests_total", "counter",
         "HTTP requests by route template, method and status.");
  for (int r = 0; r < kRouteCount; ++r) {
    for (int m = 0; m < kMethods; ++m) {
      for (int s = 0; s < kStatuses; ++s) {
        std::uint64_t n =
            requests_[(static_cast<std::size_t>(r) * kMethods + m) * kStatuses + s].load(
                std::memory_order_relaxed);
        if (n == 0) continue;
        out += "jampacker_http_requests_total{route=\"";
        out += RouteTemplate(static_cast<RouteId>(r));
        out += "\",method=\"";
        out += kMethodNames[m];
        out += "\",status=\"";
        out += std::to_string(s + kMinStatus);
        out += "\"} ";
        out += std::to_string(n);
        out += '\n';
      }
    }
  }

  Header(&out, "jampacker_http_request_duration_seconds", "histogram",
         "HTTP request latency by route template.");
  for (int r = 0; r < kRouteCount; ++r) {
    const Histogram& h = durations_[r];
    std::uint64_t count = h.count.load(std::memory_order_relaxed);
    if (count == 0) continue;
    std::string label = std::string("route=\"") + RouteTemplate(static_cast<RouteId>(r)) + "\"";
    std::uint64_t cumulative = 0;
    for (std::size_t b = 0; b < kBuckets.size(); ++b) {
      cumulative += h.buckets[b].load(std::memory_order_relaxed);
      out += "jampacker_http_request_duration_seconds_bucket{" + label + ",le=\"" +
             Number(kBuckets[b]) + "\"} " + std::to_string(cumulative) + '\n';
    }
    // Concurrent recording may have bumped count after the buckets were read: keep +Inf >= all.
    count = std::max(count, cumulative);
    out += "jampacker_http_request_duration_seconds_bucket{" + label + ",le=\"+Inf\"} " +
           std::to_string(count) + '\n';
    out += "jampacker_http_request_duration_seconds_sum{" + label + "} " +
           Number(static_cast<double>(h.sum_us.load(std::memory_order_relaxed)) / 1e6) + '\n';
    out += "jampacker_http_request_duration_seconds_count{" + label + "} " + std::to_string(count) +
           '\n';
  }

  if (gauges.jobs) {
    const JobCounts& c = *gauges.jobs;
    Header(&out, "jampacker_jobs", "gauge", "Jobs in the store by state.");
    const std::pair<const char*, std::int64_t> states[] = {{"queued", c.queued},
                                                           {"running", c.running},
                                                           {"succeeded", c.succeeded},
                                                           {"failed", c.failed},
                                                           {"canceled", c.canceled}};
    for (const auto& [state, n] : states) {
      out += std::string("jampacker_jobs{state=\"") + state + "\"} " + std::to_string(n) + '\n';
    }
    Header(&out, "jampacker_queue_depth", "gauge", "Jobs waiting for a worker.");
    out += "jampacker_queue_depth " + std::to_string(c.queued) + '\n';
  }
  Header(&out, "jampacker_workers_busy", "gauge", "Workers running a job.");
  out += "jampacker_workers_busy " + std::to_string(gauges.workers_busy) + '\n';
  Header(&out, "jampacker_workers_total", "gauge", "Worker threads alive.");
  out += "jampacker_workers_total " + std::to_string(gauges.workers_total) + '\n';
  return out;
}

}  // namespace jp::service
