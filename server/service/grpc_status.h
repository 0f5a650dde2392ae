// The one place where absl::Status becomes grpc::Status.
#ifndef HYSELAM_SERVER_SERVICE_GRPC_STATUS_H_
#define HYSELAM_SERVER_SERVICE_GRPC_STATUS_H_

#include <grpcpp/support/status.h>

#include "absl/status/status.h"

namespace hyselam::service {

grpc::Status ToGrpcStatus(const absl::Status& status);

}  // namespace hyselam::service

#endif  // HYSELAM_SERVER_SERVICE_GRPC_STATUS_H_
