// Defaults of the server's options, and reading them from a text-format
// configuration file.
#ifndef HYSELAM_SERVER_CORE_OPTIONS_H_
#define HYSELAM_SERVER_CORE_OPTIONS_H_

#include <string>

#include "absl/status/statusor.h"
#include "hyselam/config/options.pb.h"

namespace hyselam::core {

// `config` with every unset (zero) field replaced by its documented default.
config::ServerConfig WithDefaults(config::ServerConfig config);

// Parses a ServerConfig in protobuf text format. INVALID_ARGUMENT naming the
// line and field for a syntax error or an unknown field.
absl::StatusOr<config::ServerConfig> ParseServerConfig(const std::string& text);

// Reads and parses the file; NOT_FOUND when it cannot be read.
absl::StatusOr<config::ServerConfig> ReadServerConfig(const std::string& path);

}  // namespace hyselam::core

#endif  // HYSELAM_SERVER_CORE_OPTIONS_H_
