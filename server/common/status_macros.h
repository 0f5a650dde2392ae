// Small helpers for absl::Status / absl::StatusOr used across the project.
#ifndef HYSELAM_SERVER_COMMON_STATUS_MACROS_H_
#define HYSELAM_SERVER_COMMON_STATUS_MACROS_H_

#include "absl/status/status.h"
#include "absl/status/statusor.h"

#define HYSELAM_CONCAT_INNER_(a, b) a##b
#define HYSELAM_CONCAT_(a, b) HYSELAM_CONCAT_INNER_(a, b)

// Returns from the current function when `expr` is not OK.
#define RETURN_IF_ERROR(expr)                          \
  do {                                                 \
    const ::absl::Status hyselam_status_ = (expr);     \
    if (!hyselam_status_.ok()) return hyselam_status_; \
  } while (0)

// `ASSIGN_OR_RETURN(auto x, F());` assigns the value of a StatusOr or returns
// its error.
#define ASSIGN_OR_RETURN(lhs, expr) \
  ASSIGN_OR_RETURN_IMPL_(HYSELAM_CONCAT_(hyselam_statusor_, __LINE__), lhs, expr)
#define ASSIGN_OR_RETURN_IMPL_(statusor, lhs, expr) \
  auto statusor = (expr);                           \
  if (!statusor.ok()) return statusor.status();     \
  lhs = std::move(statusor).value()

#endif  // HYSELAM_SERVER_COMMON_STATUS_MACROS_H_
