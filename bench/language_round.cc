// Rounds of texts from people who never saw the parser: the floors they are
// written for, and the first read of their texts through the real server
// and CLI (issue: understanding people).
//
//   language_round floors --out DIR [--floors N] [--seed S]
//   language_round run DIR [--verbose] [--dialogue]
//
// `floors` draws N synthetic office floors (1 to 5 rooms a side, 3 to 8 in
// all, furniture and speckle at random; the robot at one end of the
// corridor looking along it, either way) into DIR/floors/ as ROS maps, and
// writes DIR/floors.json (the truth: every room's side, order from the
// robot, size and centre) and DIR/facts.md, the only thing a tester sees:
// per floor, the rooms per side in order with their sizes.
//
// Testers write DIR/texts.json: a JSON list, one object per text:
//   {"id": "t01", "floor": "f1", "writer": "a hurried colleague",
//    "names": {"L1": "...", "L2": "...", "R1": "..."},
//    "alias": {"room": "L2", "alias": "..."},
//    "size": "R1",
//    "object": {"name": "...", "support": "...", "room": "L1"},
//    "text": "..."}
// `run` tells each text on a fresh map (map create, map upload, robot pose,
// tell --robot), then asks `place at` every room's centre and "where is the
// OBJECT?", and prints the totals: rooms named right (the name, and the
// alias where there is one), rooms named wrong (the place carries a name
// that is not the room's), aliases, objects found with their room. It
// writes DIR/questions.json (per text, the questions the server asked) and
// DIR/replies.json (per text, the whole reply), which are what a tester
// sees to write the answers.
// With --dialogue it also reads DIR/answers.json ({"t01": ["answer 1",
// "answer 2"], ...}: what the writer says back, one message per question)
// and tells those answers after the text, then scores again. --verbose
// prints every text's misses (only once the first read is recorded).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "google/protobuf/struct.pb.h"
#include "google/protobuf/util/json_util.h"
#include "hyselam/v1/conversation_service.pb.h"
#include "hyselam/v1/place_service.pb.h"
#include "server/common/text.h"
#include "server/map/words.h"
#include "tests/testing/process.h"
#include "tests/testing/synthetic_floor.h"
#include "tests/testing/temp_dir.h"

namespace {

namespace fs = std::filesystem;
using google::protobuf::Struct;
using google::protobuf::Value;
using namespace hyselam;
using namespace hyselam::testing;

constexpr double kPi = 3.14159265358979323846;

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

bool ReadJson(const fs::path& path, Value* value) {
  const std::string text = ReadFile(path);
  if (text.empty()) return false;
  // JsonStringToMessage wants an object at the top: wrap lists.
  Struct wrapper;
  if (!google::protobuf::util::JsonStringToMessage("{\"v\": " + text + "}", &wrapper).ok()) {
    return false;
  }
  *value = wrapper.fields().at("v");
  return true;
}

std::string Str(const Struct& s, const std::string& key) {
  auto it = s.fields().find(key);
  return it == s.fields().end() ? "" : it->second.string_value();
}

// ---------------------------------------------------------------------------
// floors

struct RoomTruth {
  std::string slot;  // "L1", "R2"...
  std::string side;
  int order = 0;
  double width = 0, depth = 0;
  Vec2 center;
};

int MakeFloors(const std::string& out, int count, uint32_t seed) {
  fs::create_directories(fs::path(out) / "floors");
  std::mt19937 random(seed);
  auto uniform = [&](double a, double b) {
    return std::uniform_real_distribution<double>(a, b)(random);
  };
  Struct root;
  auto* floors = (*root.mutable_fields())["floors"].mutable_list_value();
  std::string facts =
      "# The floors\n\nEach floor is a corridor with rooms on both sides. A robot stands at "
      "one end of the corridor, looking along it. \"Left\" and \"right\" are the robot's; "
      "rooms are listed in the order the robot meets them (1 is the nearest). Sizes are "
      "width along the corridor x depth, in metres.\n\n";
  for (int f = 1; f <= count; ++f) {
    FloorSpec spec;
    spec.seed = seed * 100 + static_cast<uint32_t>(f);
    do {
      spec.rooms_above = 1 + static_cast<int>(random() % 5);
      spec.rooms_below = 1 + static_cast<int>(random() % 5);
    } while (spec.rooms_above + spec.rooms_below < 3 || spec.rooms_above + spec.rooms_below > 8);
    spec.corridor_width = uniform(1.6, 2.8);
    spec.origin = {uniform(-10, 2), uniform(-10, 2)};
    spec.door_widths.clear();
    const double widths[] = {0.8, 0.9, 1.0, 1.2};
    for (int i = 0; i < 8; ++i) spec.door_widths.push_back(widths[random() % 4]);
    spec.furniture = random() % 2 == 0;
    spec.speckle = random() % 3 == 0;
    const SyntheticFloor floor = MakeOfficeFloor(spec);
    const std::string id = absl::StrCat("f", f);
    std::ofstream(fs::path(out) / "floors" / (id + ".pgm"), std::ios::binary) << floor.Pgm();
    std::ofstream(fs::path(out) / "floors" / (id + ".yaml")) << floor.Yaml(id + ".pgm");

    const bool reversed = random() % 2 == 1;
    const double robot_x = reversed ? floor.corridor.x1 - 0.4 : floor.corridor.x0 + 0.4;
    const double robot_y = floor.corridor.Center().y;
    std::vector<int> left, right;
    for (size_t i = 0; i < floor.rooms.size(); ++i) {
      (floor.room_above[i] != reversed ? left : right).push_back(static_cast<int>(i));
    }
    auto along = [&](int a, int b) {
      return reversed ? floor.rooms[a].x0 > floor.rooms[b].x0
                      : floor.rooms[a].x0 < floor.rooms[b].x0;
    };
    std::sort(left.begin(), left.end(), along);
    std::sort(right.begin(), right.end(), along);

    Value& entry = *floors->add_values();
    auto& fields = *entry.mutable_struct_value()->mutable_fields();
    fields["id"].set_string_value(id);
    auto& robot = *fields["robot"].mutable_struct_value()->mutable_fields();
    robot["x"].set_number_value(robot_x);
    robot["y"].set_number_value(robot_y);
    robot["yaw"].set_number_value(reversed ? kPi : 0);
    auto* rooms = fields["rooms"].mutable_list_value();
    absl::StrAppend(&facts, "## Floor ", id, "\n\n");
    for (const auto& [side, indexes] :
         std::vector<std::pair<std::string, std::vector<int>>>{{"left", left}, {"right", right}}) {
      absl::StrAppend(&facts, side == "left" ? "Left side" : "Right side", ", ", indexes.size(),
                      indexes.size() == 1 ? " room" : " rooms", ":\n");
      for (size_t k = 0; k < indexes.size(); ++k) {
        const Rect& rect = floor.rooms[indexes[k]];
        const std::string slot = absl::StrCat(side == "left" ? "L" : "R", k + 1);
        auto& room = *rooms->add_values()->mutable_struct_value()->mutable_fields();
        room["slot"].set_string_value(slot);
        room["side"].set_string_value(side);
        room["order"].set_number_value(static_cast<double>(k + 1));
        auto* size = room["size_m"].mutable_list_value();
        size->add_values()->set_number_value(rect.x1 - rect.x0);
        size->add_values()->set_number_value(rect.y1 - rect.y0);
        auto* center = room["center"].mutable_list_value();
        center->add_values()->set_number_value(rect.Center().x);
        center->add_values()->set_number_value(rect.Center().y);
        absl::StrAppend(&facts, "- ", slot, ": about ", std::lround(rect.x1 - rect.x0), " x ",
                        std::lround(rect.y1 - rect.y0), " m\n");
      }
      absl::StrAppend(&facts, "\n");
    }
  }
  std::string json;
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = true;
  (void)google::protobuf::util::MessageToJsonString(root, &json, options);
  std::ofstream(fs::path(out) / "floors.json") << json;
  std::ofstream(fs::path(out) / "facts.md") << facts;
  std::printf("wrote %d floors to %s\n", count, out.c_str());
  return 0;
}

// ---------------------------------------------------------------------------
// run

struct Text {
  std::string id, floor, writer, text;
  std::map<std::string, std::string> names;  // slot -> name
  std::string alias_slot, alias;
  std::string object, object_slot;
};

struct FloorTruth {
  std::string id;
  double x = 0, y = 0, yaw = 0;
  std::vector<RoomTruth> rooms;
};

struct Score {
  int texts = 0, rooms = 0, right = 0, wrong = 0, aliases = 0, aliases_right = 0;
  int objects = 0, objects_right = 0, questions = 0;
  std::vector<std::string> misses;

  void Add(const Score& other) {
    texts += other.texts;
    rooms += other.rooms;
    right += other.right;
    wrong += other.wrong;
    aliases += other.aliases;
    aliases_right += other.aliases_right;
    objects += other.objects;
    objects_right += other.objects_right;
    questions += other.questions;
    misses.insert(misses.end(), other.misses.begin(), other.misses.end());
  }
};

std::string Num(double value) { return absl::StrCat(value); }

// Scores the map of one text after everything was told.
Score ScoreText(const Daemon& daemon, const std::string& map, const Text& text,
                const FloorTruth& floor) {
  Score score;
  score.texts = 1;
  std::vector<std::string> all_names;
  for (const auto& [slot, name] : text.names) all_names.push_back(name);
  if (!text.alias.empty()) all_names.push_back(text.alias);
  for (const RoomTruth& room : floor.rooms) {
    auto it = text.names.find(room.slot);
    if (it == text.names.end()) continue;
    ++score.rooms;
    RunResult at =
        Cli(daemon, {"--json", "place", "at", map, Num(room.center.x), Num(room.center.y)});
    v1::PlaceAtResponse response;
    const bool read = at.exit_code == 0 &&
                      google::protobuf::util::JsonStringToMessage(at.out, &response).ok();
    const bool has_name = read && map::HasWord(response.place(), it->second);
    bool has_alias = true;
    if (text.alias_slot == room.slot) {
      ++score.aliases;
      has_alias = read && map::HasWord(response.place(), text.alias);
      score.aliases_right += has_alias ? 1 : 0;
    }
    const bool right = has_name && has_alias;
    score.right += right ? 1 : 0;
    // Wrong: the room carries a word that is neither its name nor its alias.
    std::vector<std::string> others;
    if (read) {
      for (const v1::Word& word : response.place().words()) {
        const bool own = SameName(word.text(), it->second) ||
                         (text.alias_slot == room.slot && SameName(word.text(), text.alias));
        if (!own) others.push_back(word.text());
      }
    }
    if (!others.empty()) ++score.wrong;
    if (!right || !others.empty()) {
      std::vector<std::string> words;
      if (read) {
        for (const v1::Word& word : response.place().words()) words.push_back(word.text());
      }
      score.misses.push_back(absl::StrCat(
          text.id, " ", room.slot, " '", it->second, "'",
          text.alias_slot == room.slot ? absl::StrCat(" / '", text.alias, "'") : "", " -> ",
          words.empty() ? "(no words)" : absl::StrCat("'", absl::StrJoin(words, "', '"), "'"),
          others.empty() ? "" : "  WRONG"));
    }
  }
  if (!text.object.empty()) {
    ++score.objects;
    const std::string room = text.names.count(text.object_slot) ? text.names.at(text.object_slot)
                                                                  : "";
    RunResult where = Cli(daemon, {"ask", map, "--robot", "r1", "where is the " + text.object + "?"});
    const std::string answer = ToLower(where.out);
    const bool right = !room.empty() && answer.find(ToLower(StripArticle(room))) != std::string::npos;
    score.objects_right += right ? 1 : 0;
    if (!right) {
      score.misses.push_back(absl::StrCat(text.id, " object '", text.object, "' in '", room,
                                          "' -> ", CollapseSpaces(where.out)));
    }
  }
  return score;
}

void Print(const char* what, const Score& s) {
  auto pct = [](int a, int b) { return b == 0 ? 0.0 : 100.0 * a / b; };
  std::printf("%-12s %3d texts | rooms right %3d / %3d (%5.1f%%) | wrong %3d (%4.1f%%) | "
              "aliases %2d / %2d (%5.1f%%) | objects %2d / %2d (%5.1f%%) | questions %d\n",
              what, s.texts, s.right, s.rooms, pct(s.right, s.rooms), s.wrong,
              pct(s.wrong, s.rooms), s.aliases_right, s.aliases, pct(s.aliases_right, s.aliases),
              s.objects_right, s.objects, pct(s.objects_right, s.objects), s.questions);
}

int RunRound(const std::string& dir, bool verbose, bool dialogue, bool replies) {
  Value floors_json, texts_json, answers_json;
  if (!ReadJson(fs::path(dir) / "floors.json", &floors_json) ||
      !ReadJson(fs::path(dir) / "texts.json", &texts_json)) {
    std::fprintf(stderr, "cannot read %s/floors.json or texts.json\n", dir.c_str());
    return 2;
  }
  if (dialogue && !ReadJson(fs::path(dir) / "answers.json", &answers_json)) {
    std::fprintf(stderr, "cannot read %s/answers.json\n", dir.c_str());
    return 2;
  }
  std::map<std::string, FloorTruth> floors;
  for (const Value& value : floors_json.struct_value().fields().at("floors").list_value().values()) {
    const Struct& f = value.struct_value();
    FloorTruth floor;
    floor.id = Str(f, "id");
    const Struct& robot = f.fields().at("robot").struct_value();
    floor.x = robot.fields().at("x").number_value();
    floor.y = robot.fields().at("y").number_value();
    floor.yaw = robot.fields().at("yaw").number_value();
    for (const Value& r : f.fields().at("rooms").list_value().values()) {
      const Struct& rs = r.struct_value();
      RoomTruth room;
      room.slot = Str(rs, "slot");
      room.side = Str(rs, "side");
      room.center.x = rs.fields().at("center").list_value().values(0).number_value();
      room.center.y = rs.fields().at("center").list_value().values(1).number_value();
      floor.rooms.push_back(room);
    }
    floors[floor.id] = floor;
  }
  std::vector<Text> texts;
  for (const Value& value : texts_json.list_value().values()) {
    const Struct& t = value.struct_value();
    Text text;
    text.id = Str(t, "id");
    text.floor = Str(t, "floor");
    text.writer = Str(t, "writer");
    text.text = Str(t, "text");
    if (t.fields().count("names")) {
      for (const auto& [slot, name] : t.fields().at("names").struct_value().fields()) {
        text.names[slot] = name.string_value();
      }
    }
    if (t.fields().count("alias")) {
      text.alias_slot = Str(t.fields().at("alias").struct_value(), "room");
      text.alias = Str(t.fields().at("alias").struct_value(), "alias");
    }
    if (t.fields().count("object")) {
      text.object = Str(t.fields().at("object").struct_value(), "name");
      text.object_slot = Str(t.fields().at("object").struct_value(), "room");
    }
    if (!floors.count(text.floor)) {
      std::fprintf(stderr, "text %s: no floor %s\n", text.id.c_str(), text.floor.c_str());
      return 2;
    }
    texts.push_back(text);
  }

  TempDir work;
  Daemon daemon(work.File("round.db"), work.path(), {"--log-level", "warning"});
  if (!daemon.running()) {
    std::fprintf(stderr, "hyselamd did not start\n");
    return 1;
  }
  Score first, after;
  Struct questions_out, replies_out;
  std::vector<double> tell_ms;
  int n = 0;
  for (const Text& text : texts) {
    const FloorTruth& floor = floors.at(text.floor);
    const std::string map = absl::StrCat("m", ++n, "_", text.id);
    const std::string yaml = (fs::path(dir) / "floors" / (floor.id + ".yaml")).string();
    RunResult step = Cli(daemon, {"map", "create", map});
    if (step.exit_code == 0) step = Cli(daemon, {"map", "upload", map, yaml});
    if (step.exit_code == 0) {
      step = Cli(daemon, {"robot", "pose", map, "r1", Num(floor.x), Num(floor.y), Num(floor.yaw)});
    }
    if (step.exit_code != 0) {
      std::fprintf(stderr, "%s: set-up failed: %s\n", text.id.c_str(), step.err.c_str());
      return 1;
    }
    RunResult told = Cli(daemon, {"--json", "tell", map, "--robot", "r1", "--", text.text});
    v1::ConverseResponse reply;
    if (told.exit_code != 0 ||
        !google::protobuf::util::JsonStringToMessage(told.out, &reply).ok()) {
      std::fprintf(stderr, "%s: tell failed (%d): %s\n", text.id.c_str(), told.exit_code,
                   told.err.c_str());
    }
    (*replies_out.mutable_fields())[text.id].set_string_value(reply.reply());
    auto* asked = (*questions_out.mutable_fields())[text.id].mutable_list_value();
    for (const v1::OpenQuestion& question : reply.questions()) {
      asked->add_values()->set_string_value(question.text());
    }
    Score score = ScoreText(daemon, map, text, floor);
    score.questions = reply.questions_size();
    if (verbose) {
      for (const std::string& miss : score.misses) std::printf("  %s\n", miss.c_str());
    }
    if (replies) std::printf("  %s reply: %s\n", text.id.c_str(), reply.reply().c_str());
    first.Add(score);
    if (dialogue) {
      auto it = answers_json.struct_value().fields().find(text.id);
      if (it != answers_json.struct_value().fields().end()) {
        for (const Value& answer : it->second.list_value().values()) {
          RunResult said =
              Cli(daemon, {"--json", "tell", map, "--robot", "r1", "--", answer.string_value()});
          if (verbose) {
            v1::ConverseResponse r;
            (void)google::protobuf::util::JsonStringToMessage(said.out, &r);
            std::printf("  %s answer: %s\n    -> %s\n", text.id.c_str(),
                        answer.string_value().c_str(), r.reply().c_str());
          }
        }
      }
      Score again = ScoreText(daemon, map, text, floor);
      if (verbose) {
        for (const std::string& miss : again.misses) std::printf("  after: %s\n", miss.c_str());
      }
      after.Add(again);
    }
  }
  std::string json;
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = true;
  (void)google::protobuf::util::MessageToJsonString(questions_out, &json, options);
  std::ofstream(fs::path(dir) / "questions.json") << json;
  json.clear();
  (void)google::protobuf::util::MessageToJsonString(replies_out, &json,
                                                    options);
  std::ofstream(fs::path(dir) / "replies.json") << json;
  Print("first read", first);
  if (dialogue) Print("dialogue", after);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string usage =
      "usage: language_round floors --out DIR [--floors N] [--seed S]\n"
      "       language_round run DIR [--verbose] [--replies] [--dialogue]\n";
  if (argc < 2) {
    std::fputs(usage.c_str(), stderr);
    return 2;
  }
  const std::string command = argv[1];
  if (command == "floors") {
    std::string out;
    int count = 12;
    uint32_t seed = 7;
    for (int i = 2; i < argc; ++i) {
      const std::string arg = argv[i];
      if (arg == "--out" && i + 1 < argc) out = argv[++i];
      else if (arg == "--floors" && i + 1 < argc) count = std::max(1, std::atoi(argv[++i]));
      else if (arg == "--seed" && i + 1 < argc) seed = static_cast<uint32_t>(std::atoi(argv[++i]));
      else {
        std::fputs(usage.c_str(), stderr);
        return 2;
      }
    }
    if (out.empty()) {
      std::fputs(usage.c_str(), stderr);
      return 2;
    }
    return MakeFloors(out, count, seed);
  }
  if (command == "run" && argc >= 3) {
    bool verbose = false, dialogue = false, replies = false;
    for (int i = 3; i < argc; ++i) {
      const std::string arg = argv[i];
      if (arg == "--verbose") verbose = true;
      else if (arg == "--replies") replies = true;
      else if (arg == "--dialogue") dialogue = true;
      else {
        std::fputs(usage.c_str(), stderr);
        return 2;
      }
    }
    return RunRound(argv[2], verbose, dialogue, replies);
  }
  std::fputs(usage.c_str(), stderr);
  return 2;
}
