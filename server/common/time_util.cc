#include "server/common/time_util.h"

#include <chrono>

namespace hyselam {

int64_t NowNanos() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

google::protobuf::Timestamp NanosToTimestamp(int64_t nanos) {
  google::protobuf::Timestamp t;
  int64_t seconds = nanos / 1000000000;
  int64_t rest = nanos % 1000000000;
  if (rest < 0) {
    rest += 1000000000;
    --seconds;
  }
  t.set_seconds(seconds);
  t.set_nanos(static_cast<int32_t>(rest));
  return t;
}

google::protobuf::Timestamp NowTimestamp() { return NanosToTimestamp(NowNanos()); }

int64_t TimestampToNanos(const google::protobuf::Timestamp& t) {
  return t.seconds() * 1000000000 + t.nanos();
}

}  // namespace hyselam
