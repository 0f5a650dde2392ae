// Time conversions between the clock and google.protobuf.Timestamp.
#ifndef HYSELAM_SERVER_COMMON_TIME_UTIL_H_
#define HYSELAM_SERVER_COMMON_TIME_UTIL_H_

#include <cstdint>

#include "google/protobuf/timestamp.pb.h"

namespace hyselam {

int64_t NowNanos();
google::protobuf::Timestamp NowTimestamp();
google::protobuf::Timestamp NanosToTimestamp(int64_t nanos);
int64_t TimestampToNanos(const google::protobuf::Timestamp& t);
inline bool IsSet(const google::protobuf::Timestamp& t) {
  return t.seconds() != 0 || t.nanos() != 0;
}

}  // namespace hyselam

#endif  // HYSELAM_SERVER_COMMON_TIME_UTIL_H_
