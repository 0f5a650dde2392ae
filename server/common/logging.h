// A minimal levelled logger writing one line per message to stderr.
#ifndef HYSELAM_SERVER_COMMON_LOGGING_H_
#define HYSELAM_SERVER_COMMON_LOGGING_H_

#include <sstream>
#include "absl/strings/string_view.h"

namespace hyselam {

enum class LogLevel { kDebug = 0, kInfo = 1, kWarning = 2, kError = 3 };

// Thread-safe. Messages below the level are dropped.
void SetLogLevel(LogLevel level);
LogLevel GetLogLevel();
// Parses "debug", "info", "warning", "error"; false for anything else.
bool ParseLogLevel(absl::string_view text, LogLevel* level);

class LogMessage {
 public:
  LogMessage(LogLevel level, const char* file, int line);
  ~LogMessage();
  std::ostream& stream() { return stream_; }

 private:
  LogLevel level_;
  std::ostringstream stream_;
};

}  // namespace hyselam

#define HYSELAM_LOG(level)                                            \
  if (::hyselam::LogLevel::level < ::hyselam::GetLogLevel()) {        \
  } else                                                              \
    ::hyselam::LogMessage(::hyselam::LogLevel::level, __FILE__, __LINE__) \
        .stream()

#define LOG_DEBUG HYSELAM_LOG(kDebug)
#define LOG_INFO HYSELAM_LOG(kInfo)
#define LOG_WARNING HYSELAM_LOG(kWarning)
#define LOG_ERROR HYSELAM_LOG(kError)

#endif  // HYSELAM_SERVER_COMMON_LOGGING_H_
