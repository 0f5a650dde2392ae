// Handlers of RobotService: one function per RPC.
#ifndef HYSELAM_SERVER_HANDLERS_ROBOT_HANDLERS_H_
#define HYSELAM_SERVER_HANDLERS_ROBOT_HANDLERS_H_

#include "absl/status/statusor.h"
#include "hyselam/v1/robot_service.pb.h"
#include "server/core/server_context.h"

namespace hyselam::handlers {

using core::ServerContext;

absl::StatusOr<v1::RegisterRobotResponse> HandleRegisterRobot(
    ServerContext&, const v1::RegisterRobotRequest&);
absl::StatusOr<v1::GetRobotResponse> HandleGetRobot(ServerContext&, const v1::GetRobotRequest&);
absl::StatusOr<v1::ListRobotsResponse> HandleListRobots(ServerContext&,
                                                        const v1::ListRobotsRequest&);
// Also used for each message of StreamPoses.
absl::StatusOr<v1::ReportPoseResponse> HandleReportPose(ServerContext&,
                                                        const v1::ReportPoseRequest&);
absl::StatusOr<v1::ListVisitsResponse> HandleListVisits(ServerContext&,
                                                        const v1::ListVisitsRequest&);
absl::StatusOr<v1::WhereWasResponse> HandleWhereWas(ServerContext&, const v1::WhereWasRequest&);
absl::StatusOr<v1::RobotsInPlaceResponse> HandleRobotsInPlace(ServerContext&,
                                                              const v1::RobotsInPlaceRequest&);

}  // namespace hyselam::handlers

#endif  // HYSELAM_SERVER_HANDLERS_ROBOT_HANDLERS_H_
