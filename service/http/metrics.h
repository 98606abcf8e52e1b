// Prometheus metrics of the HTTP front door, kept in atomics so recording never takes a lock.
// Job and worker gauges are read from the store and the pool at scrape time.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "service/http/router.h"
#include "service/store/job_store.h"

namespace jp::service {

struct MetricsGauges {
  std::optional<JobCounts> jobs;  // nullopt: the store could not be read; job gauges omitted
  int workers_busy = 0;
  int workers_total = 0;
};

class Metrics {
 public:
  static constexpr int kMethods = 8;  // GET POST DELETE PUT PATCH HEAD OPTIONS other
  static constexpr int kMinStatus = 100, kMaxStatus = 599;
  static constexpr std::array<double, 14> kBuckets = {0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1,
                                                      0.25,  0.5,    1,     2.5,  5,     10,   60};

  void RecordRequest(RouteId route, std::string_view method, int status, double seconds);
  // Text exposition format 0.0.4.
  std::string Render(const MetricsGauges& gauges) const;

 private:
  static constexpr int kStatuses = kMaxStatus - kMinStatus + 1;
  struct Histogram {
    std::array<std::atomic<std::uint64_t>, kBuckets.size()> buckets{};  // non-cumulative
    std::atomic<std::uint64_t> count{0};
    std::atomic<std::uint64_t> sum_us{0};
  };

  std::array<std::atomic<std::uint64_t>, kRouteCount * kMethods * kStatuses> requests_{};
  std::array<Histogram, kRouteCount> durations_{};
};

}  // namespace jp::service
