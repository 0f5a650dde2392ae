// The whole chain on the example floors: gridmap -> Gr2To -> description ->
// TopoMerg -> names on rooms, through the real server and CLI.
//
//   merge_floors [--data DIR]
//
// For every floor_N of DIR (default ../shared/data/descriptions/floors), on
// a fresh hyselamd with its own SQLite file:
//   hyselam map create fN; hyselam map upload fN floor_N.yaml
//   hyselam robot pose fN r1 X Y YAW          (the floor's robot pose)
//   hyselam tell fN --robot r1 "the floor's text"
//   hyselam --json place at fN CX CY          (each room's centre)
//   hyselam ask fN --robot r1 "where is the OBJECT"
// and scores the rooms that carry their name and every alias, and the
// objects whose answer names their room. The ground truth only scores; it
// never reaches the server. The baseline, in the same run, tells the same
// texts with no robot (no pose, so no anchor and no left or right): what
// the description alone is worth without the robot's place.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "bench/flags.h"
#include "google/protobuf/struct.pb.h"
#include "google/protobuf/util/json_util.h"
#include "hyselam/v1/conversation_service.pb.h"
#include "hyselam/v1/place_service.pb.h"
#include "server/common/text.h"
#include "server/map/words.h"
#include "tests/testing/process.h"
#include "tests/testing/temp_dir.h"

namespace {

namespace fs = std::filesystem;
using google::protobuf::Struct;
using google::protobuf::Value;
using hyselam::testing::Cli;
using hyselam::testing::Daemon;
using hyselam::testing::RunResult;

struct Room {
  std::string name;
  std::vector<std::string> aliases;
  double x = 0, y = 0;
};

struct Floor {
  std::string id;  // floor_N
  std::string yaml;
  std::string text;
  double x = 0, y = 0, yaw = 0;
  std::vector<Room> rooms;
  std::string object, object_place;
};

bool ReadFloor(const fs::path& json_path, Floor* floor) {
  std::ifstream in(json_path);
  std::stringstream text;
  text << in.rdbuf();
  Struct root;
  if (!google::protobuf::util::JsonStringToMessage(text.str(), &root).ok()) return false;
  const auto& f = root.fields();
  floor->id = json_path.stem().string();
  floor->yaml = (json_path.parent_path() / (floor->id + ".yaml")).string();
  floor->text = f.at("text").string_value();
  const auto& robot = f.at("robot").struct_value().fields();
  floor->x = robot.at("x").number_value();
  floor->y = robot.at("y").number_value();
  floor->yaw = robot.at("yaw").number_value();
  for (const Value& value : f.at("rooms").list_value().values()) {
    const auto& r = value.struct_value().fields();
    Room room;
    room.name = r.at("name").string_value();
    for (const Value& alias : r.at("aliases").list_value().values()) {
      room.aliases.push_back(alias.string_value());
    }
    room.x = r.at("center").list_value().values(0).number_value();
    room.y = r.at("center").list_value().values(1).number_value();
    floor->rooms.push_back(room);
  }
  if (f.count("object")) {
    const auto& o = f.at("object").struct_value().fields();
    floor->object = o.at("name").string_value();
    floor->object_place = o.at("place").string_value();
  }
  return true;
}

struct Score {
  int rooms = 0, rooms_right = 0, objects = 0, objects_right = 0;
  std::vector<double> tell_seconds;
  std::vector<std::string> misses;
};

// One pass over every floor on a fresh server.
Score RunFloors(const std::vector<Floor>& floors, bool with_robot) {
  hyselam::testing::TempDir dir;
  Daemon daemon(dir.File("bench.db"), dir.path());
  Score score;
  for (const Floor& floor : floors) {
    const std::string map = floor.id;
    Cli(daemon, {"map", "create", map});
    RunResult upload = Cli(daemon, {"map", "upload", map, floor.yaml});
    if (upload.exit_code != 0) {
      std::fprintf(stderr, "%s: upload failed: %s\n", map.c_str(), upload.err.c_str());
      continue;
    }
    std::vector<std::string> tell = {"tell", map};
    if (with_robot) {
      Cli(daemon, {"robot", "pose", map, "r1", std::to_string(floor.x), std::to_string(floor.y),
                   std::to_string(floor.yaw)});
      tell.insert(tell.end(), {"--robot", "r1"});
    }
    tell.push_back(floor.text);
    const auto start = std::chrono::steady_clock::now();
    RunResult told = Cli(daemon, tell);
    score.tell_seconds.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    if (told.exit_code != 0) {
      std::fprintf(stderr, "%s: tell failed: %s\n", map.c_str(), told.err.c_str());
    }
    for (const Room& room : floor.rooms) {
      ++score.rooms;
      RunResult at = Cli(daemon, {"--json", "place", "at", map, std::to_string(room.x),
                                  std::to_string(room.y)});
      hyselam::v1::PlaceAtResponse response;
      bool right = at.exit_code == 0 &&
                   google::protobuf::util::JsonStringToMessage(at.out, &response).ok() &&
                   hyselam::map::HasWord(response.place(), room.name);
      for (const std::string& alias : room.aliases) {
        right = right && hyselam::map::HasWord(response.place(), alias);
      }
      score.rooms_right += right ? 1 : 0;
      if (!right) score.misses.push_back(map + ": " + room.name);
    }
    if (!floor.object.empty()) {
      ++score.objects;
      std::vector<std::string> ask = {"ask", map};
      if (with_robot) ask.insert(ask.end(), {"--robot", "r1"});
      ask.push_back("where is the " + floor.object + "?");
      RunResult where = Cli(daemon, ask);
      const std::string answer = hyselam::ToLower(where.out);
      const bool right = answer.find(hyselam::ToLower(hyselam::StripArticle(
                             floor.object_place))) != std::string::npos;
      score.objects_right += right ? 1 : 0;
      if (!right) score.misses.push_back(map + ": where is the " + floor.object);
    }
  }
  return score;
}

double Median(std::vector<double> values) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  std::string data = "../shared/data/descriptions/floors";
  if (!hyselam::bench::CheckFlags(argc, argv, {"--data"},
                                   "merge_floors [--data DIR]")) {
    return 2;
  }
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--data") data = argv[i + 1];
  }
  std::vector<Floor> floors;
  std::vector<fs::path> paths;
  for (const auto& entry : fs::directory_iterator(data)) {
    if (entry.path().extension() == ".json") paths.push_back(entry.path());
  }
  std::sort(paths.begin(), paths.end());
  for (const fs::path& path : paths) {
    Floor floor;
    if (!ReadFloor(path, &floor)) {
      std::fprintf(stderr, "cannot read %s\n", path.c_str());
      return 1;
    }
    floors.push_back(floor);
  }
  if (floors.empty()) {
    std::fprintf(stderr, "no floor_*.json under %s\n", data.c_str());
    return 1;
  }

  const Score anchored = RunFloors(floors, /*with_robot=*/true);
  const Score baseline = RunFloors(floors, /*with_robot=*/false);
  auto ratio = [](int a, int b) { return b == 0 ? 0.0 : static_cast<double>(a) / b; };
  std::printf("floors: %zu\n", floors.size());
  std::printf("%-28s %8s %8s %14s\n", "", "rooms", "objects", "tell median");
  std::printf("%-28s %3d/%-4d %3d/%-4d %11.1f ms\n", "robot pose + description",
              anchored.rooms_right, anchored.rooms, anchored.objects_right, anchored.objects,
              Median(anchored.tell_seconds) * 1000);
  std::printf("%-28s %3d/%-4d %3d/%-4d %11.1f ms\n", "baseline: no robot", baseline.rooms_right,
              baseline.rooms, baseline.objects_right, baseline.objects,
              Median(baseline.tell_seconds) * 1000);
  const double named = ratio(anchored.rooms_right, anchored.rooms);
  const double named_baseline = ratio(baseline.rooms_right, baseline.rooms);
  if (named_baseline > 0) {
    std::printf("rooms named right: %.3f (baseline %.3f, ratio %.2f)\n", named, named_baseline,
                named / named_baseline);
  } else {
    std::printf("rooms named right: %.3f (baseline %.3f: without a pose the server refuses to "
                "guess left and right)\n",
                named, named_baseline);
  }
  std::printf("objects found in the right room: %.3f\n",
              ratio(anchored.objects_right, anchored.objects));
  for (const std::string& miss : anchored.misses) std::printf("  missed: %s\n", miss.c_str());
  return anchored.rooms_right == anchored.rooms ? 0 : 1;
}
