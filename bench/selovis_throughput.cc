// Classification throughput through the RPC: a real hyselamd (its own
// process, 127.0.0.1:0, temporary SQLite database) and client threads in
// this process, all on the same machine, with 640x480 JPEGs.
//
//   selovis_throughput [--clients N] [--seconds T] [--kernel rbf|linear]
//                      [--server-log]
//
// Setup: the synthetic floor of selovis_accuracy as a map (one place per
// room and the corridor, connected through the doors), every third frame of
// the training walk stored as a signature (AddSignature with its pose),
// then Train. The test frames (another walk under the test light) are
// encoded as JPEG (quality 90) before the clock starts.
//
// Phases, each N client threads (one channel each) for T seconds:
//   1. baseline: Classify on a map without a classifier: the same JPEG bytes
//      travel and the server refuses them before decoding (the RPC floor);
//   2. Classify with a robot per client (decode, descriptor, SVM, filter).

#include <grpcpp/grpcpp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "hyselam/v1/localization_service.grpc.pb.h"
#include "hyselam/v1/map_service.grpc.pb.h"
#include "hyselam/v1/place_service.grpc.pb.h"
#include "hyselam/v1/robot_service.grpc.pb.h"
#include "tests/testing/process.h"
#include "tests/testing/synthetic_views.h"
#include "tests/testing/temp_dir.h"

namespace {

using namespace hyselam;
using Clock = std::chrono::steady_clock;

struct Image {
  std::string jpeg;
  std::string place_id;  // the truth
};

struct Phase {
  // Throughput and latencies count the calls that ended as expected only.
  double per_second = 0, p50_ms = 0, p99_ms = 0;
  int64_t calls = 0, failed = 0, right = 0;
  std::string first_error;
};

bool Check(const grpc::Status& status, const char* what) {
  if (status.ok()) return true;
  std::fprintf(stderr, "%s failed: %s\n", what, status.error_message().c_str());
  return false;
}

// `clients` threads, each on its own channel, classifying the images in
// turn on `map` for `seconds`. `expect_ok` false: the refusals are the
// point.
Phase Run(const std::string& address, const std::string& map, const std::vector<Image>& images,
          int clients, double seconds, bool with_robot, bool expect_ok) {
  std::vector<std::vector<double>> latencies(clients);
  std::vector<int64_t> failed(clients, 0), right(clients, 0);
  std::vector<std::string> first_error(clients);
  std::atomic<bool> go{false};
  std::vector<std::thread> threads;
  const auto begin = Clock::now();
  const auto end = begin + std::chrono::milliseconds(static_cast<int64_t>(seconds * 1000));
  for (int c = 0; c < clients; ++c) {
    threads.emplace_back([&, c] {
      grpc::ChannelArguments arguments;
      arguments.SetInt("grpc.use_local_subchannel_pool", 1);
      arguments.SetMaxSendMessageSize(64 << 20);
      auto channel =
          grpc::CreateCustomChannel(address, grpc::InsecureChannelCredentials(), arguments);
      auto stub = v1::LocalizationService::NewStub(channel);
      v1::ClassifyRequest request;
      request.set_map(map);
      if (with_robot) request.set_robot("bench-r" + std::to_string(c));
      while (!go) std::this_thread::yield();
      for (size_t k = static_cast<size_t>(c) * 37; Clock::now() < end; ++k) {
        const Image& image = images[k % images.size()];
        request.set_image(image.jpeg);
        grpc::ClientContext context;
        context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
        v1::ClassifyResponse response;
        const auto t0 = Clock::now();
        const grpc::Status status = stub->Classify(&context, request, &response);
        if (status.ok() != expect_ok) {
          if (failed[c]++ == 0) first_error[c] = status.error_message();
          continue;
        }
        latencies[c].push_back(
            std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        if (status.ok() && response.ranked_size() > 0 &&
            response.ranked(0).place_id() == image.place_id) {
          ++right[c];
        }
      }
    });
  }
  go = true;
  for (auto& t : threads) t.join();
  const double elapsed = std::chrono::duration<double>(Clock::now() - begin).count();
  Phase phase;
  std::vector<double> all;
  for (int c = 0; c < clients; ++c) {
    all.insert(all.end(), latencies[c].begin(), latencies[c].end());
    phase.failed += failed[c];
    phase.right += right[c];
    if (phase.first_error.empty()) phase.first_error = first_error[c];
  }
  std::sort(all.begin(), all.end());
  phase.calls = static_cast<int64_t>(all.size());
  phase.per_second = phase.calls / elapsed;
  if (!all.empty()) {
    phase.p50_ms = all[all.size() / 2];
    phase.p99_ms = all[std::min(all.size() - 1, all.size() * 99 / 100)];
  }
  return phase;
}

std::string Jpeg(const cv::Mat& image) {
  std::vector<uint8_t> bytes;
  cv::imencode(".jpg", image, bytes, {cv::IMWRITE_JPEG_QUALITY, 90});
  return std::string(bytes.begin(), bytes.end());
}

}  // namespace

int main(int argc, char** argv) {
  int clients = 4;
  double seconds = 10;
  std::string kernel = "rbf";
  bool server_log = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--clients" && i + 1 < argc) clients = std::max(1, std::atoi(argv[++i]));
    else if (arg == "--seconds" && i + 1 < argc) seconds = std::atof(argv[++i]);
    else if (arg == "--kernel" && i + 1 < argc) kernel = argv[++i];
    else if (arg == "--server-log") server_log = true;
    else {
      std::fprintf(stderr,
                   "usage: selovis_throughput [--clients N] [--seconds T] "
                   "[--kernel rbf|linear] [--server-log]\n");
      return 2;
    }
  }
  seconds = std::min(std::max(1.0, seconds), 120.0);

  testing::TempDir dir;
  testing::Daemon daemon(dir.File("bench.db"), dir.path(), {"--log-level", "warning"});
  if (!daemon.running()) {
    std::fprintf(stderr, "hyselamd did not start\n");
    return 1;
  }
  const std::string address = daemon.address();
  auto channel = grpc::CreateChannel(address, grpc::InsecureChannelCredentials());
  auto maps = v1::MapService::NewStub(channel);
  auto places = v1::PlaceService::NewStub(channel);
  auto localization = v1::LocalizationService::NewStub(channel);

  testing::FloorSpec spec;
  spec.seed = 3;
  spec.rooms_above = 3;
  spec.rooms_below = 3;
  const testing::SyntheticFloor floor = testing::MakeOfficeFloor(spec);
  testing::SceneOptions training_people, test_people;
  test_people.people_seed = 2;
  const testing::SyntheticScene training_scene(floor, training_people);
  const testing::SyntheticScene test_scene(floor, test_people);

  // The map: places and doors, and an empty map for the baseline.
  for (const char* name : {"office", "empty"}) {
    grpc::ClientContext context;
    v1::CreateMapRequest request;
    request.set_name(name);
    v1::CreateMapResponse response;
    if (!Check(maps->CreateMap(&context, request, &response), "CreateMap")) return 1;
  }
  std::vector<std::string> place_ids;
  for (int place = 0; place < training_scene.place_count(); ++place) {
    grpc::ClientContext context;
    v1::AddPlaceRequest request;
    request.set_map("office");
    request.set_name(training_scene.PlaceName(place));
    for (const Vec2& p : training_scene.PlacePolygon(place)) {
      v1::Point2* point = request.mutable_polygon()->add_points();
      point->set_x(p.x);
      point->set_y(p.y);
    }
    v1::AddPlaceResponse response;
    if (!Check(places->AddPlace(&context, request, &response), "AddPlace")) return 1;
    place_ids.push_back(response.place().id());
  }
  for (const auto& door : training_scene.doors()) {
    grpc::ClientContext context;
    v1::ConnectRequest request;
    request.set_map("office");
    request.set_place_a(place_ids[door.place_a]);
    request.set_place_b(place_ids[door.place_b]);
    request.mutable_door()->set_x(door.center.x);
    request.mutable_door()->set_y(door.center.y);
    v1::ConnectResponse response;
    if (!Check(places->Connect(&context, request, &response), "Connect")) return 1;
  }

  // Signatures from the training walk, then training.
  testing::WalkOptions training_walk, test_walk;
  training_walk.seed = 1;
  test_walk.seed = 2;
  const auto training = PlanWalk(training_scene, training_walk);
  const testing::CameraModel camera;
  const auto setup_start = Clock::now();
  int stored = 0;
  for (size_t i = 0; i < training.size(); i += 3) {
    const auto& frame = training[i];
    grpc::ClientContext context;
    v1::AddSignatureRequest request;
    request.set_map("office");
    request.set_image(Jpeg(training_scene.Render(frame.pose, frame.time,
                                                 testing::TrainingLight(), camera, i)));
    request.mutable_pose()->set_x(frame.pose.position.x);
    request.mutable_pose()->set_y(frame.pose.position.y);
    request.mutable_pose()->set_yaw(frame.pose.yaw);
    v1::AddSignatureResponse response;
    if (localization->AddSignature(&context, request, &response).ok()) ++stored;
  }
  v1::ClassifierInfo info;
  {
    grpc::ClientContext context;
    v1::TrainRequest request;
    request.set_map("office");
    request.set_kernel(kernel);
    auto reader = localization->Train(&context, request);
    v1::TrainResponse message;
    while (reader->Read(&message)) {
      if (message.has_result()) info = message.result();
    }
    if (!Check(reader->Finish(), "Train")) return 1;
  }
  std::vector<Image> images;
  const auto test = PlanWalk(test_scene, test_walk);
  for (size_t i = 0; i < test.size(); i += std::max<size_t>(1, test.size() / 200)) {
    const auto& frame = test[i];
    images.push_back({Jpeg(test_scene.Render(frame.pose, frame.time, testing::TestLight(),
                                             camera, 1000000 + i)),
                      place_ids[frame.place]});
  }
  size_t jpeg_bytes = 0;
  for (const Image& image : images) jpeg_bytes += image.jpeg.size();
  std::printf("hyselamd %s: %d signatures stored, %s classifier of %d places trained in %.1f s "
              "(%d support vectors); setup %.0f s\n",
              address.c_str(), stored, info.kernel().c_str(), info.classes(),
              info.training_seconds(), info.support_vectors(),
              std::chrono::duration<double>(Clock::now() - setup_start).count());
  std::printf("%zu test JPEGs of %dx%d under the test light, %.0f kB on average; %d client "
              "threads, %.0f s per phase, %u cores\n\n",
              images.size(), camera.width, camera.height, jpeg_bytes / 1024.0 / images.size(),
              clients, seconds, std::thread::hardware_concurrency());

  auto robots = v1::RobotService::NewStub(channel);
  for (int c = 0; c < clients; ++c) {
    grpc::ClientContext context;
    v1::RegisterRobotRequest request;
    request.set_name("bench-r" + std::to_string(c));
    v1::RegisterRobotResponse response;
    if (!Check(robots->RegisterRobot(&context, request, &response), "RegisterRobot")) return 1;
  }
  const Phase baseline = Run(address, "empty", images, clients, seconds, false, false);
  const Phase classify = Run(address, "office", images, clients, seconds, true, true);
  std::printf("%-44s %9s %8s %8s %7s\n", "phase", "images/s", "p50 ms", "p99 ms", "unexpected");
  std::printf("%-44s %9.1f %8.2f %8.2f %7lld\n", "baseline: refused before decoding",
              baseline.per_second, baseline.p50_ms, baseline.p99_ms,
              static_cast<long long>(baseline.failed));
  std::printf("%-44s %9.1f %8.2f %8.2f %7lld\n", "Classify with a robot (decode+LBPbyHSV+SVM+filter)",
              classify.per_second, classify.p50_ms, classify.p99_ms,
              static_cast<long long>(classify.failed));
  for (const Phase* phase : {&baseline, &classify}) {
    if (phase->failed > 0) {
      std::printf("unexpected answers: %lld, the first: %s\n",
                  static_cast<long long>(phase->failed), phase->first_error.c_str());
    }
  }
  const bool met = classify.per_second >= 150 && classify.failed == 0;
  std::printf("\nratio to the baseline %.3f; goal >= 150 images/s: %s; top-1 right through the "
              "RPC: %.3f of %lld calls\n",
              classify.per_second / baseline.per_second,
              met ? "met" : "NOT met",
              classify.calls > 0 ? static_cast<double>(classify.right) / classify.calls : 0.0,
              static_cast<long long>(classify.calls));
  if (server_log) std::fprintf(stderr, "%s", daemon.Log().c_str());
  return daemon.Stop() == 0 && classify.failed == 0 ? 0 : 1;
}
