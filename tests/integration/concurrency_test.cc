// Many clients at once against a real server on 127.0.0.1:0: robots
// streaming poses, writers naming places and telling facts, readers
// querying, a watcher following the changes. Nothing may be lost, versions
// must rise one by one, and every pose keeps its robot's sequence.

#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <atomic>
#include <random>
#include <set>
#include <thread>

#include "hyselam/v1/conversation_service.grpc.pb.h"
#include "hyselam/v1/map_service.grpc.pb.h"
#include "hyselam/v1/place_service.grpc.pb.h"
#include "hyselam/v1/robot_service.grpc.pb.h"
#include "server/core/options.h"
#include "server/service/server.h"
#include "tests/testing/polygons.h"
#include "tests/testing/temp_dir.h"

namespace hyselam::testing {
namespace {

constexpr int kRooms = 24;  // 6 x 4 rooms of 4 m
constexpr int kRobots = 8;
constexpr int kPosesPerRobot = 150;
constexpr int kWriters = 2;
constexpr int kNamesPerWriter = 40;
constexpr int kFacts = 10;

TEST(ConcurrencyTest, ManyWritersRobotsReadersAndAWatcherLoseNothing) {
  TempDir dir;
  config::ServerConfig config;
  config.set_listen("127.0.0.1:0");
  config.set_db(dir.File("h.db"));
  config.set_log_level("error");
  auto server = service::HyselamServer::Start(core::WithDefaults(config));
  ASSERT_TRUE(server.ok()) << server.status();
  auto channel = grpc::CreateChannel("127.0.0.1:" + std::to_string((*server)->port()),
                                     grpc::InsecureChannelCredentials());
  auto maps = v1::MapService::NewStub(channel);
  auto places = v1::PlaceService::NewStub(channel);
  auto robots = v1::RobotService::NewStub(channel);
  auto conversation = v1::ConversationService::NewStub(channel);

  {
    grpc::ClientContext context;
    v1::CreateMapRequest request;
    request.set_name("busy");
    v1::CreateMapResponse response;
    ASSERT_TRUE(maps->CreateMap(&context, request, &response).ok());
  }
  std::vector<std::string> place_ids;
  for (int k = 0; k < kRooms; ++k) {
    grpc::ClientContext context;
    v1::AddPlaceRequest request;
    request.set_map("busy");
    request.set_name("room " + std::to_string(k));
    *request.mutable_polygon() = Square(4.0 * (k % 6), 4.0 * (k / 6), 4.0);
    v1::AddPlaceResponse response;
    ASSERT_TRUE(places->AddPlace(&context, request, &response).ok());
    place_ids.push_back(response.place().id());
  }
  int64_t start_version = 0;
  {
    grpc::ClientContext context;
    v1::GetMapRequest request;
    request.set_map("busy");
    v1::GetMapResponse response;
    ASSERT_TRUE(maps->GetMap(&context, request, &response).ok());
    start_version = response.map().version();
  }

  // The watcher first, so it sees every change from the start version on.
  std::vector<int64_t> watched;
  std::atomic<bool> watching{false};
  grpc::ClientContext watch_context;
  std::thread watcher([&] {
    v1::WatchRequest request;
    request.set_map("busy");
    request.set_from_version(start_version);
    auto reader = maps->Watch(&watch_context, request);
    watching = true;
    v1::WatchResponse event;
    while (reader->Read(&event)) {
      if (event.has_delta()) watched.push_back(event.delta().version());
    }
    reader->Finish();
  });
  while (!watching) std::this_thread::yield();

  std::atomic<int> failures{0};
  std::vector<std::thread> threads;
  for (int r = 0; r < kRobots; ++r) {
    threads.emplace_back([&, r] {
      std::mt19937 random(r);
      std::uniform_real_distribution<double> x(0.1, 23.9), y(0.1, 15.9);
      for (int i = 0; i < kPosesPerRobot; ++i) {
        grpc::ClientContext context;
        v1::ReportPoseRequest request;
        request.set_map("busy");
        request.set_robot("robot" + std::to_string(r));
        request.set_register_if_missing(true);
        request.mutable_pose()->set_x(x(random));
        request.mutable_pose()->set_y(y(random));
        v1::ReportPoseResponse response;
        if (!robots->ReportPose(&context, request, &response).ok() ||
            response.pose().sequence() != i + 1) {
          ++failures;
        }
      }
    });
  }
  for (int w = 0; w < kWriters; ++w) {
    threads.emplace_back([&, w] {
      for (int k = 0; k < kNamesPerWriter; ++k) {
        grpc::ClientContext context;
        v1::AddNameRequest request;
        request.set_map("busy");
        request.set_place(place_ids[(k + w * 7) % kRooms]);
        request.set_text("alias " + std::to_string(w) + "-" + std::to_string(k));
        request.set_role(v1::WORD_ROLE_ALIAS);
        v1::AddNameResponse response;
        if (!places->AddName(&context, request, &response).ok()) ++failures;
      }
    });
  }
  threads.emplace_back([&] {
    for (int k = 0; k < kFacts; ++k) {
      grpc::ClientContext context;
      v1::ConverseRequest request;
      request.set_map("busy");
      request.set_text("There is a mug " + std::to_string(k) + " in room " +
                       std::to_string(k % kRooms) + ". Which places have no name?");
      v1::ConverseResponse response;
      if (!conversation->Converse(&context, request, &response).ok()) ++failures;
    }
  });
  std::atomic<int> queries{0};
  for (int q = 0; q < 2; ++q) {
    threads.emplace_back([&, q] {
      std::mt19937 random(100 + q);
      std::uniform_real_distribution<double> x(0.1, 23.9), y(0.1, 15.9);
      for (int i = 0; i < 200; ++i) {
        grpc::ClientContext context;
        v1::PlaceAtRequest request;
        request.set_map("busy");
        request.set_x(x(random));
        request.set_y(y(random));
        v1::PlaceAtResponse response;
        if (!places->PlaceAt(&context, request, &response).ok()) ++failures;
        ++queries;
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  EXPECT_EQ(failures.load(), 0);
  EXPECT_EQ(queries.load(), 400);

  // Every write is there, each in its own version.
  grpc::ClientContext context;
  v1::GetMapRequest request;
  request.set_map("busy");
  request.set_include_contents(true);
  v1::GetMapResponse response;
  ASSERT_TRUE(maps->GetMap(&context, request, &response).ok());
  std::set<std::string> aliases;
  for (const v1::Place& place : response.contents().places()) {
    for (const v1::Word& word : place.words()) aliases.insert(word.text());
  }
  for (int w = 0; w < kWriters; ++w) {
    for (int k = 0; k < kNamesPerWriter; ++k) {
      EXPECT_TRUE(aliases.count("alias " + std::to_string(w) + "-" + std::to_string(k)))
          << "lost alias " << w << "-" << k;
    }
  }
  EXPECT_EQ(response.contents().objects_size(), kFacts);
  const int64_t end_version = response.map().version();
  EXPECT_EQ(end_version, start_version + kWriters * kNamesPerWriter + kFacts)
      << "one version per write; poses never bump it";
  for (int r = 0; r < kRobots; ++r) {
    grpc::ClientContext robot_context;
    v1::GetRobotRequest robot_request;
    robot_request.set_robot("robot" + std::to_string(r));
    v1::GetRobotResponse robot_response;
    ASSERT_TRUE(robots->GetRobot(&robot_context, robot_request, &robot_response).ok());
    ASSERT_EQ(robot_response.state().poses_size(), 1);
    EXPECT_EQ(robot_response.state().poses(0).sequence(), kPosesPerRobot);
  }

  // The watcher saw every version once, in order.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (static_cast<int64_t>(watched.size()) < end_version - start_version &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  watch_context.TryCancel();
  watcher.join();
  ASSERT_EQ(static_cast<int64_t>(watched.size()), end_version - start_version);
  for (size_t i = 0; i < watched.size(); ++i) EXPECT_EQ(watched[i], start_version + 1 + i);
}

}  // namespace
}  // namespace hyselam::testing
