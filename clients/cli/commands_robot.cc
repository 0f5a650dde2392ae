// robot pose | show | register, robots, health

#include <iostream>

#include "absl/strings/str_format.h"
#include "google/protobuf/util/time_util.h"
#include "clients/cli/cli.h"
#include "clients/cli/format.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "hyselam/v1/robot_service.grpc.pb.h"

namespace hyselam::cli {
namespace {

int RobotPose(Cli& cli, const Args& args) {
  v1::ReportPoseRequest request;
  request.set_map(args.positional[0]);
  request.set_robot(args.positional[1]);
  double x, y, yaw;
  if (!ParseDouble(args.positional[2], "X", &x) || !ParseDouble(args.positional[3], "Y", &y) ||
      !ParseDouble(args.positional[4], "YAW", &yaw)) {
    return kUsage;
  }
  request.mutable_pose()->set_x(x);
  request.mutable_pose()->set_y(y);
  request.mutable_pose()->set_yaw(yaw);
  request.set_register_if_missing(true);
  auto stub = v1::RobotService::NewStub(cli.channel());
  v1::ReportPoseResponse response;
  grpc::Status status = stub->ReportPose(cli.Context().get(), request, &response);
  if (!status.ok()) return cli.Fail(status);
  if (cli.json()) {
    cli.PrintJson(response);
  } else {
    std::cout << args.positional[1] << " is "
              << (response.has_place() ? "in " + PlaceLabel(response.place()) + " (" +
                                             response.place().id() + ")"
                                       : std::string("in no place"))
              << absl::StrFormat(" (pose %d)\n", response.pose().sequence());
  }
  return kOk;
}

int RobotShow(Cli& cli, const Args& args) {
  v1::GetRobotRequest request;
  request.set_robot(args.positional[0]);
  auto stub = v1::RobotService::NewStub(cli.channel());
  v1::GetRobotResponse response;
  grpc::Status status = stub->GetRobot(cli.Context().get(), request, &response);
  if (!status.ok()) return cli.Fail(status);
  if (cli.json()) {
    cli.PrintJson(response);
    return kOk;
  }
  const v1::Robot& robot = response.state().robot();
  std::cout << robot.id() << "  " << robot.name() << "\n";
  if (response.state().poses().empty()) std::cout << "  no pose reported yet\n";
  for (const v1::RobotPose& pose : response.state().poses()) {
    std::cout << "  " << PoseLine(pose) << "\n";
  }
  return kOk;
}

int RobotRegister(Cli& cli, const Args& args) {
  v1::RegisterRobotRequest request;
  request.set_name(args.positional[0]);
  request.set_kind(args.Flag("user") ? v1::AGENT_KIND_USER : v1::AGENT_KIND_ROBOT);
  auto stub = v1::RobotService::NewStub(cli.channel());
  v1::RegisterRobotResponse response;
  grpc::Status status = stub->RegisterRobot(cli.Context().get(), request, &response);
  if (!status.ok()) return cli.Fail(status);
  if (cli.json()) cli.PrintJson(response);
  else std::cout << response.robot().id() << "  " << response.robot().name() << "\n";
  return kOk;
}

int Robots(Cli& cli, const Args& args) {
  v1::ListRobotsRequest request;
  if (!args.positional.empty()) request.set_map(args.positional[0]);
  auto stub = v1::RobotService::NewStub(cli.channel());
  v1::ListRobotsResponse response;
  grpc::Status status = stub->ListRobots(cli.Context().get(), request, &response);
  if (!status.ok()) return cli.Fail(status);
  if (cli.json()) {
    cli.PrintJson(response);
    return kOk;
  }
  if (response.robots().empty()) std::cout << "no robots\n";
  for (const v1::RobotState& state : response.robots()) {
    std::cout << state.robot().id() << "  " << state.robot().name() << "\n";
    for (const v1::RobotPose& pose : state.poses()) std::cout << "  " << PoseLine(pose) << "\n";
  }
  return kOk;
}

std::string TimeText(const google::protobuf::Timestamp& stamp) {
  return google::protobuf::util::TimeUtil::ToString(stamp);
}

// RFC 3339 ("2026-12-13T10:00:00Z"), or a time before now: "-90s", "-10m",
// "-2h", "-1d".
bool ParseTime(const std::string& text, google::protobuf::Timestamp* stamp) {
  if (text.size() > 2 && text[0] == '-') {
    const char unit = text.back();
    double amount = 0;
    if (!ParseDouble(text.substr(1, text.size() - 2), "TIME", &amount)) return false;
    const double seconds = amount * (unit == 's' ? 1 : unit == 'm' ? 60 : unit == 'h' ? 3600
                                                 : unit == 'd' ? 86400 : -1);
    if (seconds < 0) {
      std::cerr << "TIME: use RFC 3339 or -Ns, -Nm, -Nh, -Nd\n";
      return false;
    }
    *stamp = google::protobuf::util::TimeUtil::GetCurrentTime() -
             google::protobuf::util::TimeUtil::NanosecondsToDuration(
                 static_cast<int64_t>(seconds * 1e9));
    return true;
  }
  if (!google::protobuf::util::TimeUtil::FromString(text, stamp)) {
    std::cerr << "TIME: '" << text << "' is not an RFC 3339 time (2026-12-13T10:00:00Z)\n";
    return false;
  }
  return true;
}

int RobotVisits(Cli& cli, const Args& args) {
  v1::ListVisitsRequest request;
  request.set_map(args.positional[0]);
  request.set_robot(args.positional[1]);
  if (auto since = args.Option("since")) {
    if (!ParseTime(*since, request.mutable_since())) return kUsage;
  }
  double limit = 20;
  if (auto text = args.Option("limit")) {
    if (!ParseDouble(*text, "--limit", &limit) || limit < 0) return kUsage;
  }
  request.set_limit(static_cast<int>(limit));
  auto stub = v1::RobotService::NewStub(cli.channel());
  v1::ListVisitsResponse response;
  grpc::Status status = stub->ListVisits(cli.Context().get(), request, &response);
  if (!status.ok()) return cli.Fail(status);
  if (cli.json()) {
    cli.PrintJson(response);
    return kOk;
  }
  if (response.visits().empty()) std::cout << "no visits\n";
  for (const v1::Visit& visit : response.visits()) {
    std::cout << visit.place_id() << "  " << TimeText(visit.entered()) << " -> "
              << (visit.has_left() ? TimeText(visit.left()) : std::string("now")) << "\n";
  }
  return kOk;
}

int RobotWhereWas(Cli& cli, const Args& args) {
  v1::WhereWasRequest request;
  request.set_map(args.positional[0]);
  request.set_robot(args.positional[1]);
  if (!ParseTime(args.positional[2], request.mutable_time())) return kUsage;
  auto stub = v1::RobotService::NewStub(cli.channel());
  v1::WhereWasResponse response;
  grpc::Status status = stub->WhereWas(cli.Context().get(), request, &response);
  if (!status.ok()) return cli.Fail(status);
  if (cli.json()) {
    cli.PrintJson(response);
  } else if (!response.found()) {
    std::cout << args.positional[1] << " was in no known place at " << TimeText(request.time())
              << "\n";
  } else {
    std::cout << args.positional[1] << " was in " << PlaceLabel(response.place()) << " ("
              << response.place().id() << ") from " << TimeText(response.visit().entered())
              << "\n";
  }
  return kOk;
}

int PlaceRobots(Cli& cli, const Args& args) {
  v1::RobotsInPlaceRequest request;
  request.set_map(args.positional[0]);
  request.set_place(args.positional[1]);
  auto stub = v1::RobotService::NewStub(cli.channel());
  v1::RobotsInPlaceResponse response;
  grpc::Status status = stub->RobotsInPlace(cli.Context().get(), request, &response);
  if (!status.ok()) return cli.Fail(status);
  if (cli.json()) {
    cli.PrintJson(response);
    return kOk;
  }
  if (response.robots().empty()) std::cout << "no robot is there\n";
  for (const v1::RobotPose& pose : response.robots()) std::cout << PoseLine(pose) << "\n";
  return kOk;
}

int Health(Cli& cli, const Args&) {
  auto stub = grpc::health::v1::Health::NewStub(cli.channel());
  grpc::health::v1::HealthCheckResponse response;
  grpc::Status status =
      stub->Check(cli.Context(5).get(), grpc::health::v1::HealthCheckRequest(), &response);
  if (!status.ok()) return cli.Fail(status);
  if (cli.json()) cli.PrintJson(response);
  else std::cout << grpc::health::v1::HealthCheckResponse::ServingStatus_Name(response.status())
                 << "\n";
  return response.status() == grpc::health::v1::HealthCheckResponse::SERVING ? kOk : kFailed;
}

const RegisterCommand kCommands[] = {
    RegisterCommand({"robot pose", "MAP ROBOT X Y YAW",
                     "report a robot's pose (registers the robot if new)", 5, 5, {}, {},
                     RobotPose}),
    RegisterCommand({"robot show", "ROBOT", "a robot and its last poses", 1, 1, {}, {},
                     RobotShow}),
    RegisterCommand({"robot register", "NAME [--user]", "register a robot (or a user)", 1, 1,
                     {}, {"user"}, RobotRegister}),
    RegisterCommand({"robots", "[MAP]", "the robots (on a map)", 0, 1, {}, {}, Robots}),
    RegisterCommand({"robot visits", "MAP ROBOT [--since TIME] [--limit N]",
                     "the places a robot visited, newest first", 2, 2, {"since", "limit"}, {},
                     RobotVisits}),
    RegisterCommand({"robot where-was", "MAP ROBOT TIME",
                     "where a robot was at a time (RFC 3339, or -10m, -2h...)", 3, 3, {}, {},
                     RobotWhereWas}),
    RegisterCommand({"place robots", "MAP PLACE", "the robots in a place now", 2, 2, {}, {},
                     PlaceRobots}),
    RegisterCommand({"health", "", "ask the server whether it is serving", 0, 0, {}, {},
                     Health}),
};

}  // namespace
}  // namespace hyselam::cli
