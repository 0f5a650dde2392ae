#include "bench/load_common.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <thread>
#include <utility>
#include <vector>

#include "hyselam/v1/map_service.grpc.pb.h"
#include "hyselam/v1/place_service.grpc.pb.h"
#include "hyselam/v1/robot_service.grpc.pb.h"

namespace hyselam::bench {

using Clock = std::chrono::steady_clock;

std::shared_ptr<grpc::ChannelCredentials> g_credentials =
    grpc::InsecureChannelCredentials();
std::string g_token;

void Authorize(grpc::ClientContext* context) {
  if (!g_token.empty())
    context->AddMetadata("authorization", "Bearer " + g_token);
}

bool Check(const grpc::Status& status, const char* what) {
  if (status.ok()) return true;
  std::fprintf(stderr, "%s failed: %s\n", what, status.error_message().c_str());
  return false;
}

bool BuildMap(const std::string& server_address, const std::string& map_name,
              int places) {
  auto channel = grpc::CreateChannel(server_address, g_credentials);
  auto maps = hyselam::v1::MapService::NewStub(channel);
  auto place_stub = hyselam::v1::PlaceService::NewStub(channel);
  {
    grpc::ClientContext context;
    Authorize(&context);
    hyselam::v1::CreateMapRequest request;
    request.set_name(map_name);
    hyselam::v1::CreateMapResponse response;
    if (!Check(maps->CreateMap(&context, request, &response), "CreateMap"))
      return false;
  }
  const int side = static_cast<int>(std::ceil(std::sqrt(places)));
  for (int k = 0; k < places; ++k) {
    const double x = 4.0 * (k % side), y = 4.0 * (k / side);
    grpc::ClientContext context;
    Authorize(&context);
    hyselam::v1::AddPlaceRequest request;
    request.set_map(map_name);
    request.set_name("room " + std::to_string(k));
    for (auto [px, py] : std::vector<std::pair<double, double>>{
             {x, y}, {x + 4, y}, {x + 4, y + 4}, {x, y + 4}}) {
      auto* p = request.mutable_polygon()->add_points();
      p->set_x(px);
      p->set_y(py);
    }
    hyselam::v1::AddPlaceResponse response;
    if (!Check(place_stub->AddPlace(&context, request, &response), "AddPlace"))
      return false;
  }
  return true;
}

void DriveRobot(const std::string& address, const std::string& map_name,
                int robot, double rate, double extent,
                const std::atomic<bool>& stop, std::atomic<int64_t>* sent,
                std::atomic<int64_t>* failed) {
  auto channel = grpc::CreateChannel(address, g_credentials);
  auto stub = hyselam::v1::RobotService::NewStub(channel);
  std::mt19937 random(500 + robot);
  std::uniform_real_distribution<double> coordinate(0, extent);
  const auto period =
      std::chrono::microseconds(static_cast<int64_t>(1e6 / rate));
  auto next = Clock::now();
  while (!stop) {
    grpc::ClientContext context;
    Authorize(&context);
    hyselam::v1::ReportPoseRequest request;
    request.set_map(map_name);
    request.set_robot("robot" + std::to_string(robot));
    request.set_register_if_missing(true);
    request.mutable_pose()->set_x(coordinate(random));
    request.mutable_pose()->set_y(coordinate(random));
    const auto now = std::chrono::system_clock::now().time_since_epoch();
    request.mutable_stamp()->set_seconds(
        std::chrono::duration_cast<std::chrono::seconds>(now).count());
    request.mutable_stamp()->set_nanos(static_cast<int32_t>(
        std::chrono::duration_cast<std::chrono::nanoseconds>(now).count() %
        1000000000));
    hyselam::v1::ReportPoseResponse response;
    if (stub->ReportPose(&context, request, &response).ok())
      ++*sent;
    else
      ++*failed;
    next += period;
    std::this_thread::sleep_until(next);
  }
}

}  // namespace hyselam::bench
