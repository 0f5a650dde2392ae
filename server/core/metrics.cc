#include "server/core/metrics.h"

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace hyselam::core {
namespace {

// A label value as the text format wants it: backslash, quote and newline
// escaped.
std::string EscapeLabel(absl::string_view value) {
  std::string out;
  out.reserve(value.size());
  for (char c : value) {
    if (c == '\\')
      out += "\\\\";
    else if (c == '"')
      out += "\\\"";
    else if (c == '\n')
      out += "\\n";
    else
      out += c;
  }
  return out;
}

std::string Number(double value) { return absl::StrFormat("%.9g", value); }

void Header(std::string* out, absl::string_view name, absl::string_view type,
            absl::string_view help) {
  absl::StrAppend(out, "# HELP ", name, " ", help, "\n# TYPE ", name, " ", type,
                  "\n");
}

// One histogram's lines; `labels` is "" or `key="value"`.
void AppendHistogram(std::string* out, absl::string_view name,
                     absl::string_view labels, const Histogram& histogram) {
  const auto cumulative = histogram.cumulative();
  const std::string prefix = labels.empty() ? "" : absl::StrCat(labels, ",");
  for (size_t b = 0; b < kLatencyBuckets.size(); ++b) {
    absl::StrAppend(out, name, "_bucket{", prefix, "le=\"",
                    Number(kLatencyBuckets[b]), "\"} ", cumulative[b], "\n");
  }
  absl::StrAppend(out, name, "_bucket{", prefix, "le=\"+Inf\"} ",
                  histogram.count(), "\n");
  const std::string braces =
      labels.empty() ? "" : absl::StrCat("{", labels, "}");
  absl::StrAppend(out, name, "_sum", braces, " ", Number(histogram.sum()),
                  "\n");
  absl::StrAppend(out, name, "_count", braces, " ", histogram.count(), "\n");
}

constexpr const char* kStageNames[] = {"store_commit", "parse", "merge"};
constexpr const char* kStageHelp[] = {
    "Time to commit one map change to the store.",
    "Time to parse one message (TopoParser).",
    "Time to merge one description into a map (TopoMerg).",
};

}  // namespace

void Histogram::Observe(double seconds) {
  const auto it =
      std::lower_bound(kLatencyBuckets.begin(), kLatencyBuckets.end(), seconds);
  if (it != kLatencyBuckets.end()) ++buckets_[it - kLatencyBuckets.begin()];
  ++count_;
  sum_ += seconds;
}

std::array<uint64_t, kLatencyBuckets.size()> Histogram::cumulative() const {
  std::array<uint64_t, kLatencyBuckets.size()> out{};
  uint64_t running = 0;
  for (size_t b = 0; b < buckets_.size(); ++b) out[b] = running += buckets_[b];
  return out;
}

void Metrics::RecordRpc(absl::string_view method, absl::StatusCode code,
                        double seconds) {
  absl::MutexLock lock(&mutex_);
  ++rpc_calls_[{std::string(method), code}];
  auto it = rpc_latency_.find(method);
  if (it == rpc_latency_.end())
    it = rpc_latency_.emplace(std::string(method), Histogram()).first;
  it->second.Observe(seconds);
}

void Metrics::RecordHttp(absl::string_view route, int status, double seconds) {
  absl::MutexLock lock(&mutex_);
  ++http_requests_[{std::string(route), status}];
  auto it = http_latency_.find(route);
  if (it == http_latency_.end())
    it = http_latency_.emplace(std::string(route), Histogram()).first;
  it->second.Observe(seconds);
}

void Metrics::RecordStage(Stage stage, double seconds) {
  absl::MutexLock lock(&mutex_);
  stages_[static_cast<int>(stage)].Observe(seconds);
}

uint64_t Metrics::RpcCount(absl::string_view method,
                           absl::StatusCode code) const {
  absl::MutexLock lock(&mutex_);
  auto it = rpc_calls_.find({std::string(method), code});
  return it == rpc_calls_.end() ? 0 : it->second;
}

std::string Metrics::Render(const std::vector<Gauge>& gauges) const {
  decltype(rpc_calls_) rpc_calls;
  decltype(rpc_latency_) rpc_latency;
  decltype(http_requests_) http_requests;
  decltype(http_latency_) http_latency;
  decltype(stages_) stages;
  {
    absl::MutexLock lock(&mutex_);
    rpc_calls = rpc_calls_;
    rpc_latency = rpc_latency_;
    http_requests = http_requests_;
    http_latency = http_latency_;
    stages = stages_;
  }
  std::string out;
  Header(&out, "hyselam_rpc_requests_total", "counter",
         "gRPC calls handled, by method and status code.");
  for (const auto& [key, count] : rpc_calls) {
    absl::StrAppend(&out, "hyselam_rpc_requests_total{method=\"",
                    EscapeLabel(key.first), "\",code=\"",
                    absl::StatusCodeToString(key.second), "\"} ", count, "\n");
  }
  Header(&out, "hyselam_rpc_duration_seconds", "histogram",
         "gRPC call latency in seconds, by method (streams: until their first "
         "reply).");
  for (const auto& [method, histogram] : rpc_latency) {
    AppendHistogram(&out, "hyselam_rpc_duration_seconds",
                    absl::StrCat("method=\"", EscapeLabel(method), "\""),
                    histogram);
  }
  Header(&out, "hyselam_http_requests_total", "counter",
         "HTTP requests answered, by route and status.");
  for (const auto& [key, count] : http_requests) {
    absl::StrAppend(&out, "hyselam_http_requests_total{route=\"",
                    EscapeLabel(key.first), "\",status=\"", key.second, "\"} ",
                    count, "\n");
  }
  Header(&out, "hyselam_http_duration_seconds", "histogram",
         "HTTP request latency in seconds, by route (event streams: until they "
         "start).");
  for (const auto& [route, histogram] : http_latency) {
    AppendHistogram(&out, "hyselam_http_duration_seconds",
                    absl::StrCat("route=\"", EscapeLabel(route), "\""),
                    histogram);
  }
  for (size_t s = 0; s < stages.size(); ++s) {
    const std::string name =
        absl::StrCat("hyselam_", kStageNames[s], "_duration_seconds");
    Header(&out, name, "histogram", kStageHelp[s]);
    AppendHistogram(&out, name, "", stages[s]);
  }
  for (const Gauge& gauge : gauges) {
    Header(&out, gauge.name, "gauge", gauge.help);
    absl::StrAppend(&out, gauge.name, " ", Number(gauge.value), "\n");
  }
  return out;
}

}  // namespace hyselam::core
