#include "tests/testing/crash_cycles.h"

#include <grpcpp/grpcpp.h>
#include <signal.h>
#include <sqlite3.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <random>
#include <set>
#include <thread>

#include "absl/strings/str_cat.h"
#include "hyselam/v1/map_service.grpc.pb.h"
#include "hyselam/v1/object_service.grpc.pb.h"
#include "hyselam/v1/place_service.grpc.pb.h"
#include "hyselam/v1/robot_service.grpc.pb.h"
#include "tests/testing/polygons.h"
#include "tests/testing/process.h"

namespace hyselam::testing {
namespace {

constexpr char kMap[] = "crash";

// What the server acknowledged so far, across every run on the database.
struct Acknowledged {
  std::mutex mutex;
  std::set<std::string> places;   // names
  std::set<std::string> objects;  // names
  int64_t poses = 0;              // acknowledged reports
  int64_t last_sequence = 0;      // the highest sequence acknowledged
  int64_t version = 0;            // the highest map version acknowledged
};

void Deadline(grpc::ClientContext* context, int millis) {
  context->set_deadline(std::chrono::system_clock::now() +
                        std::chrono::milliseconds(millis));
}

void Problem(CrashReport* report, std::string text) {
  if (report->problems.size() < 10) report->problems.push_back(std::move(text));
}

std::string IntegrityCheck(const std::string& path) {
  sqlite3* db = nullptr;
  std::string result = "cannot open";
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) ==
      SQLITE_OK) {
    sqlite3_stmt* statement = nullptr;
    if (sqlite3_prepare_v2(db, "PRAGMA integrity_check", -1, &statement,
                           nullptr) == SQLITE_OK) {
      result.clear();
      while (sqlite3_step(statement) == SQLITE_ROW) {
        absl::StrAppend(&result, reinterpret_cast<const char*>(
                                     sqlite3_column_text(statement, 0)));
      }
    }
    sqlite3_finalize(statement);
  }
  sqlite3_close(db);
  return result;
}

// After a restart: everything acknowledged is there and whole.
void Check(const std::shared_ptr<grpc::Channel>& channel,
           const std::string& db_path, Acknowledged& acked,
           CrashReport* report) {
  std::lock_guard<std::mutex> lock(acked.mutex);
  const std::string integrity = IntegrityCheck(db_path);
  if (integrity != "ok") {
    ++report->integrity_errors;
    Problem(report, "integrity_check: " + integrity);
  }
  auto maps = v1::MapService::NewStub(channel);
  v1::GetMapResponse map;
  {
    grpc::ClientContext context;
    Deadline(&context, 5000);
    v1::GetMapRequest request;
    request.set_map(kMap);
    request.set_include_contents(true);
    const grpc::Status status = maps->GetMap(&context, request, &map);
    if (!status.ok()) {
      report->lost +=
          static_cast<int64_t>(acked.places.size() + acked.objects.size());
      Problem(report, "GetMap: " + status.error_message());
      return;
    }
  }
  const v1::MapSnapshot& contents = map.contents();
  std::set<std::string> places, objects;
  for (const v1::Place& place : contents.places()) {
    if (place.words().empty() || place.polygon().points_size() < 3) {
      ++report->half_written;
      Problem(report, "a place without its name or outline: " + place.id());
      continue;
    }
    places.insert(place.words(0).text());
  }
  for (const v1::ObjectInstance& object : contents.objects())
    objects.insert(object.name());
  if (map.map().place_count() != contents.places_size() ||
      map.map().object_count() != contents.objects_size()) {
    ++report->half_written;
    Problem(report, "the map's counts disagree with its contents");
  }
  for (const std::string& name : acked.places) {
    if (!places.count(name)) {
      ++report->lost;
      Problem(report, "lost place " + name);
    }
  }
  for (const std::string& name : acked.objects) {
    if (!objects.count(name)) {
      ++report->lost;
      Problem(report, "lost object " + name);
    }
  }
  if (map.map().version() < acked.version) {
    ++report->lost;
    Problem(report, absl::StrCat("map at version ", map.map().version(),
                                 ", acknowledged ", acked.version));
  }
  if (acked.poses > 0) {
    auto robots = v1::RobotService::NewStub(channel);
    grpc::ClientContext context;
    Deadline(&context, 5000);
    v1::GetRobotRequest request;
    request.set_robot("r1");
    v1::GetRobotResponse robot;
    int64_t sequence = 0;
    if (robots->GetRobot(&context, request, &robot).ok()) {
      for (const v1::RobotPose& pose : robot.state().poses()) {
        sequence = std::max(sequence, pose.sequence());
      }
    }
    if (sequence < acked.last_sequence) {
      report->lost += acked.last_sequence - sequence;
      Problem(report, absl::StrCat("pose sequence ", sequence,
                                   ", acknowledged ", acked.last_sequence));
    }
  }
  // Watch resumes right after the version before the last one.
  const int64_t version = map.map().version();
  if (version >= 2) {
    grpc::ClientContext context;
    Deadline(&context, 5000);
    v1::WatchRequest request;
    request.set_map(kMap);
    request.set_from_version(version - 1);
    auto stream = maps->Watch(&context, request);
    v1::WatchResponse first;
    if (!stream->Read(&first) || !first.has_delta() ||
        first.delta().version() != version) {
      ++report->watch_errors;
      Problem(report, absl::StrCat("Watch from ", version - 1,
                                   " did not start with delta ", version));
    }
    context.TryCancel();
    stream->Finish();
  }
}

}  // namespace

CrashReport RunCrashCycles(const std::string& work_dir, int kills,
                           uint32_t seed) {
  const std::string db = work_dir + "/crash.db";
  std::mt19937 random(seed);
  std::uniform_int_distribution<int> pause_ms(150, 150);
  CrashReport report;
  Acknowledged acked;
  std::string hall;
  std::atomic<int> next_place{0}, next_object{0}, next_pose{0};
  for (int cycle = 0; cycle <= kills; ++cycle) {
    Daemon daemon(db, work_dir, {"--log-level", "error"});
    auto channel = grpc::CreateChannel(daemon.address(),
                                       grpc::InsecureChannelCredentials());
    // Connected before the clock starts: the kill falls among writes, not
    // during the handshake.
    channel->WaitForConnected(std::chrono::system_clock::now() +
                              std::chrono::seconds(10));
    if (cycle == 0) {
      auto maps = v1::MapService::NewStub(channel);
      grpc::ClientContext context;
      v1::CreateMapRequest create;
      create.set_name(kMap);
      v1::CreateMapResponse created;
      maps->CreateMap(&context, create, &created);
      auto place_stub = v1::PlaceService::NewStub(channel);
      grpc::ClientContext add_context;
      v1::AddPlaceRequest add;
      add.set_map(kMap);
      add.set_name("hall");
      *add.mutable_polygon() = Square(-10, -10, 5);
      v1::AddPlaceResponse added;
      place_stub->AddPlace(&add_context, add, &added);
      hall = added.place().id();
      std::lock_guard<std::mutex> lock(acked.mutex);
      acked.places.insert("hall");
      acked.version = std::max(acked.version, added.place().version());
    } else {
      Check(channel, db, acked, &report);
    }
    if (cycle == kills) break;  // the last restart only checks

    std::atomic<bool> stop{false};
    std::vector<std::thread> writers;
    writers.emplace_back([&] {
      auto stub = v1::PlaceService::NewStub(channel);
      while (!stop) {
        const int n = next_place++;
        grpc::ClientContext context;
        Deadline(&context, 2000);
        v1::AddPlaceRequest request;
        request.set_map(kMap);
        request.set_name(absl::StrCat("p", n));
        *request.mutable_polygon() = Square(4.0 * (n % 60), 4.0 * (n / 60), 3);
        v1::AddPlaceResponse response;
        if (stub->AddPlace(&context, request, &response).ok()) {
          std::lock_guard<std::mutex> lock(acked.mutex);
          acked.places.insert(request.name());
          acked.version = std::max(acked.version, response.place().version());
        }
      }
    });
    writers.emplace_back([&] {
      auto stub = v1::ObjectService::NewStub(channel);
      while (!stop) {
        const int n = next_object++;
        grpc::ClientContext context;
        Deadline(&context, 2000);
        v1::AddObjectRequest request;
        request.set_map(kMap);
        request.mutable_object()->set_name(absl::StrCat("box ", n));
        v1::Relation* at = request.mutable_object()->add_relations();
        at->set_word(v1::RELATION_AT);
        at->set_place_id(hall);
        v1::AddObjectResponse response;
        if (stub->AddObject(&context, request, &response).ok()) {
          std::lock_guard<std::mutex> lock(acked.mutex);
          acked.objects.insert(request.object().name());
          acked.version = std::max(acked.version, response.object().version());
        }
      }
    });
    writers.emplace_back([&] {
      auto stub = v1::RobotService::NewStub(channel);
      while (!stop) {
        const int n = next_pose++;
        grpc::ClientContext context;
        Deadline(&context, 2000);
        v1::ReportPoseRequest request;
        request.set_map(kMap);
        request.set_robot("r1");
        request.set_register_if_missing(true);
        request.mutable_pose()->set_x(-9.5 + 0.1 * (n % 40));
        request.mutable_pose()->set_y(-7.5);
        v1::ReportPoseResponse response;
        if (stub->ReportPose(&context, request, &response).ok()) {
          std::lock_guard<std::mutex> lock(acked.mutex);
          ++acked.poses;
          acked.last_sequence =
              std::max(acked.last_sequence, response.pose().sequence());
        }
      }
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(pause_ms(random)));
    daemon.Signal(SIGKILL);
    stop = true;
    for (std::thread& t : writers) t.join();
    // Killed by us, or dead already (an abort, a crash): the latter counts.
    const int exit_code = daemon.Stop();
    if (exit_code != 128 + SIGKILL) {
      ++report.crashes;
      const std::string log = daemon.Log();
      Problem(&report,
              absl::StrCat(
                  "hyselamd died on its own (exit ", exit_code,
                  "): ", log.substr(log.size() > 400 ? log.size() - 400 : 0)));
    }
    ++report.kills;
  }
  std::lock_guard<std::mutex> lock(acked.mutex);
  report.acknowledged =
      static_cast<int64_t>(acked.places.size() + acked.objects.size()) +
      acked.poses;
  return report;
}

}  // namespace hyselam::testing
