#include "server/core/options.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <thread>

#include "absl/strings/str_cat.h"
#include "google/protobuf/io/tokenizer.h"
#include "google/protobuf/text_format.h"
#include "server/gr2to/options.h"
#include "server/localization/options.h"

namespace hyselam::core {
namespace {

template <typename T>
void Default(T value, T (config::Limits::*get)() const,
             void (config::Limits::*set)(T), config::Limits* limits) {
  if ((limits->*get)() == 0) (limits->*set)(value);
}

// Collects the parser's errors so they can be returned as one status.
class ErrorCollector : public google::protobuf::io::ErrorCollector {
 public:
  void AddError(int line, int column, const std::string& message) override {
    if (error_.empty()) {
      error_ = absl::StrCat("line ", line + 1, ", column ", column + 1, ": ", message);
    }
  }
  void AddWarning(int, int, const std::string&) override {}
  const std::string& error() const { return error_; }

 private:
  std::string error_;
};

}  // namespace

config::ServerConfig WithDefaults(config::ServerConfig config) {
  if (config.listen().empty()) config.set_listen("127.0.0.1:50051");
  if (config.db().empty()) config.set_db("var/hyselam.db");
  if (config.log_level().empty()) config.set_log_level("info");
  if (config.shutdown_grace_seconds() <= 0) config.set_shutdown_grace_seconds(5);
  if (config.threads() <= 0) {
    config.set_threads(std::max(2u, std::thread::hardware_concurrency()));
  }
  config::Limits* limits = config.mutable_limits();
  using L = config::Limits;
  Default<int64_t>(256ll << 20, &L::max_upload_bytes, &L::set_max_upload_bytes, limits);
  Default<int64_t>(64 << 10, &L::max_text_bytes, &L::set_max_text_bytes, limits);
  Default<int64_t>(64 << 20, &L::max_message_bytes, &L::set_max_message_bytes, limits);
  Default<int32_t>(1000, &L::watch_history, &L::set_watch_history, limits);
  Default<int32_t>(1024, &L::watch_buffer, &L::set_watch_buffer, limits);
  Default<int32_t>(7, &L::visit_retention_days, &L::set_visit_retention_days, limits);
  Default<int64_t>(64 << 10, &L::max_http_request_bytes, &L::set_max_http_request_bytes, limits);
  Default<int32_t>(64, &L::max_http_streams, &L::set_max_http_streams, limits);
  *config.mutable_localization() = localization::WithDefaults(config.localization());
  return config;
}

absl::StatusOr<config::ServerConfig> ParseServerConfig(const std::string& text) {
  config::ServerConfig config;
  google::protobuf::TextFormat::Parser parser;
  ErrorCollector errors;
  parser.RecordErrorsTo(&errors);
  if (!parser.ParseFromString(text, &config)) {
    return absl::InvalidArgumentError(
        absl::StrCat("invalid configuration: ", errors.error()));
  }
  const config::MergeOptions& merge = config.merge();
  for (double gamma : {merge.gamma_v(), merge.gamma_a(), merge.gamma_e(), merge.gamma_d(),
                       merge.gamma_o()}) {
    if (!(gamma >= 0 && std::isfinite(gamma))) {
      return absl::InvalidArgumentError("merge: the gamma weights must be finite and >= 0");
    }
  }
  if (!(merge.area_tolerance() >= 0 && merge.area_tolerance() < 1)) {
    return absl::InvalidArgumentError("merge.area_tolerance must be in [0, 1)");
  }
  if (!(merge.min_name_likelihood() >= 0 && merge.min_name_likelihood() <= 1)) {
    return absl::InvalidArgumentError("merge.min_name_likelihood must be in [0, 1]");
  }
  // Checked here, at start, rather than at the first upload.
  absl::Status gr2to = gr2to::ValidateOptions(gr2to::WithDefaults(config.gr2to()));
  if (!gr2to.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("invalid configuration: ", gr2to.message()));
  }
  return config;
}

absl::StatusOr<config::ServerConfig> ReadServerConfig(const std::string& path) {
  std::ifstream in(path);
  if (!in) return absl::NotFoundError(absl::StrCat("cannot read ", path));
  std::stringstream text;
  text << in.rdbuf();
  absl::StatusOr<config::ServerConfig> config = ParseServerConfig(text.str());
  if (!config.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat(path, ": ", config.status().message()));
  }
  return config;
}

}  // namespace hyselam::core
