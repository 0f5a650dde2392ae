#include "server/handlers/robot_handlers.h"

#include "absl/strings/str_cat.h"
#include "server/common/status_macros.h"
#include "server/common/time_util.h"

namespace hyselam::handlers {

absl::StatusOr<v1::RegisterRobotResponse> HandleRegisterRobot(
    ServerContext& context, const v1::RegisterRobotRequest& request) {
  if (!v1::AgentKind_IsValid(request.kind())) {
    return absl::InvalidArgumentError("unknown agent kind");
  }
  ASSIGN_OR_RETURN(v1::Robot robot, context.robots->Register(request.name(), request.kind()));
  v1::RegisterRobotResponse response;
  *response.mutable_robot() = std::move(robot);
  return response;
}

absl::StatusOr<v1::GetRobotResponse> HandleGetRobot(ServerContext& context,
                                                    const v1::GetRobotRequest& request) {
  ASSIGN_OR_RETURN(v1::RobotState state, context.robots->State(request.robot()));
  v1::GetRobotResponse response;
  *response.mutable_state() = std::move(state);
  return response;
}

absl::StatusOr<v1::ListRobotsResponse> HandleListRobots(ServerContext& context,
                                                        const v1::ListRobotsRequest& request) {
  std::string map_id;
  if (!request.map().empty()) {
    ASSIGN_OR_RETURN(core::SnapshotPtr snapshot, context.maps->Get(request.map()));
    map_id = snapshot->id();
  }
  v1::ListRobotsResponse response;
  for (v1::RobotState& state : context.robots->List(map_id)) {
    *response.add_robots() = std::move(state);
  }
  return response;
}

absl::StatusOr<v1::ReportPoseResponse> HandleReportPose(ServerContext& context,
                                                        const v1::ReportPoseRequest& request) {
  if (request.robot().empty()) return absl::InvalidArgumentError("no robot given");
  core::PoseReport report;
  report.robot = request.robot();
  report.map = request.map();
  report.pose = request.pose();
  report.covariance = request.covariance();
  report.stamp = request.stamp();
  report.register_if_missing = request.register_if_missing();
  ASSIGN_OR_RETURN(core::PoseOutcome outcome, context.robots->ReportPose(report));
  v1::ReportPoseResponse response;
  *response.mutable_pose() = std::move(outcome.pose);
  if (outcome.place.has_value()) *response.mutable_place() = std::move(*outcome.place);
  response.set_entered(outcome.entered);
  response.set_left_place_id(outcome.left_place_id);
  return response;
}

absl::StatusOr<v1::ListVisitsResponse> HandleListVisits(ServerContext& context,
                                                        const v1::ListVisitsRequest& request) {
  ASSIGN_OR_RETURN(v1::Robot robot, context.robots->Resolve(request.robot()));
  ASSIGN_OR_RETURN(core::SnapshotPtr snapshot, context.maps->Get(request.map()));
  if (request.limit() < 0) return absl::InvalidArgumentError("limit must be >= 0");
  ASSIGN_OR_RETURN(std::vector<v1::Visit> visits,
                   context.robots->ListVisits(robot.id(), snapshot->id(),
                                              TimestampToNanos(request.since()),
                                              request.limit()));
  v1::ListVisitsResponse response;
  for (v1::Visit& visit : visits) *response.add_visits() = std::move(visit);
  return response;
}

absl::StatusOr<v1::WhereWasResponse> HandleWhereWas(ServerContext& context,
                                                    const v1::WhereWasRequest& request) {
  ASSIGN_OR_RETURN(v1::Robot robot, context.robots->Resolve(request.robot()));
  ASSIGN_OR_RETURN(core::SnapshotPtr snapshot, context.maps->Get(request.map()));
  const int64_t at = TimestampToNanos(request.time());
  ASSIGN_OR_RETURN(std::vector<v1::Visit> visits,
                   context.robots->ListVisits(robot.id(), snapshot->id(), at, 0));
  v1::WhereWasResponse response;
  for (const v1::Visit& visit : visits) {
    const bool open = !IsSet(visit.left());
    if (TimestampToNanos(visit.entered()) <= at &&
        (open || TimestampToNanos(visit.left()) > at)) {
      response.set_found(true);
      *response.mutable_visit() = visit;
      if (const v1::Place* place = snapshot->FindPlace(visit.place_id())) {
        *response.mutable_place() = *place;
      }
      break;
    }
  }
  return response;
}

absl::StatusOr<v1::RobotsInPlaceResponse> HandleRobotsInPlace(
    ServerContext& context, const v1::RobotsInPlaceRequest& request) {
  ASSIGN_OR_RETURN(core::SnapshotPtr snapshot, context.maps->Get(request.map()));
  ASSIGN_OR_RETURN(const v1::Place* place, snapshot->ResolvePlace(request.place()));
  v1::RobotsInPlaceResponse response;
  for (const v1::RobotState& state : context.robots->List(snapshot->id())) {
    for (const v1::RobotPose& pose : state.poses()) {
      if (pose.place_id() == place->id()) *response.add_robots() = pose;
    }
  }
  return response;
}

}  // namespace hyselam::handlers
