// What an operator scrapes: calls per method and outcome, latency
// histograms, and the time spent committing, parsing and merging, written
// in the Prometheus text exposition format (version 0.0.4) on the HTTP
// port's /metrics.
//
// Recording is a short lock and a few additions, so that counting every
// call costs the query path nothing measurable; rendering copies the
// numbers under the lock and formats them outside it.
//
// Thread-safety: all methods are thread-safe.
#ifndef HYSELAM_SERVER_CORE_METRICS_H_
#define HYSELAM_SERVER_CORE_METRICS_H_

#include <array>
#include <chrono>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "absl/synchronization/mutex.h"

namespace hyselam::core {

// Upper bounds of the latency buckets, in seconds (the last is +Inf).
inline constexpr std::array<double, 14> kLatencyBuckets = {
    0.0001, 0.00025, 0.0005, 0.001, 0.0025, 0.005, 0.01,
    0.025,  0.05,    0.1,    0.25,  0.5,    1,     5};

class Histogram {
 public:
  void Observe(double seconds);
  // Cumulative counts per bucket, as Prometheus wants them.
  std::array<uint64_t, kLatencyBuckets.size()> cumulative() const;
  uint64_t count() const { return count_; }
  double sum() const { return sum_; }

 private:
  std::array<uint64_t, kLatencyBuckets.size()> buckets_{};  // not cumulative
  uint64_t count_ = 0;
  double sum_ = 0;
};

// The work inside a call that is timed on its own.
enum class Stage { kStoreCommit, kParse, kMerge };

// A value read at scrape time ("how many maps").
struct Gauge {
  std::string name;  // "hyselam_maps"
  std::string help;
  double value = 0;
};

class Metrics {
 public:
  // One finished gRPC call. `method` is the RPC's name ("GetMap").
  void RecordRpc(absl::string_view method, absl::StatusCode code,
                 double seconds);
  // One finished HTTP request; `route` is the route's pattern
  // ("/api/v1/maps/{map}"), never the raw path, so that the label set
  // stays small whatever clients ask.
  void RecordHttp(absl::string_view route, int status, double seconds);
  void RecordStage(Stage stage, double seconds);
  // The time from `start` to now, as `stage`.
  void RecordStageSince(Stage stage, std::chrono::steady_clock::time_point start) {
    RecordStage(stage, std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
                           .count());
  }

  // For tests: the calls of `method` that ended with `code`.
  uint64_t RpcCount(absl::string_view method, absl::StatusCode code) const;

  // Everything in the text format, the gauges after the counters.
  std::string Render(const std::vector<Gauge>& gauges) const;

 private:
  mutable absl::Mutex mutex_;
  std::map<std::pair<std::string, absl::StatusCode>, uint64_t> rpc_calls_
      ABSL_GUARDED_BY(mutex_);
  std::map<std::string, Histogram, std::less<>> rpc_latency_
      ABSL_GUARDED_BY(mutex_);
  std::map<std::pair<std::string, int>, uint64_t> http_requests_
      ABSL_GUARDED_BY(mutex_);
  std::map<std::string, Histogram, std::less<>> http_latency_
      ABSL_GUARDED_BY(mutex_);
  std::array<Histogram, 3> stages_ ABSL_GUARDED_BY(mutex_);
};

}  // namespace hyselam::core

#endif  // HYSELAM_SERVER_CORE_METRICS_H_
