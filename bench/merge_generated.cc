// The whole chain on generated floors no one tuned for: gridmap -> Gr2To ->
// description -> TopoMerg -> names on rooms, through the real server and
// CLI, on many random floors and every phrasing of the description
// generator (tests/testing/synthetic_description.h).
//
//   merge_generated [--floors N] [--seed S] [--verbose] [--out DIR]
//                   [--openings P]
//
// --out keeps every floor (gN.yaml, gN.pgm, gN.txt with the pose and text)
// in DIR, to look at one with `hyselam segment` or replay it.
//
// Each floor: 1 to 8 rooms on the two sides of a corridor 1.4 to 3 m wide,
// door widths drawn from 0.8-1.2 m or, with probability P per room
// (default 0.1), an opening as wide as the room but 0.3 m each side (no
// door Gr2To can find: the room joins the corridor's place), furniture,
// speckle and an unknown border at random, a random origin; the robot
// stands near one end of the corridor facing along it (either way). Per
// floor, on one hyselamd with its own SQLite file:
//   hyselam map create; hyselam map upload floor.yaml
//   hyselam robot pose MAP r1 X Y YAW; hyselam tell MAP --robot r1 TEXT
//   hyselam --json place at MAP CX CY (each room's centre)
//   hyselam ask MAP --robot r1 "where is the OBJECT?"
// A room is right when its place carries its name and its alias (if one
// was given). The baseline, in the same run, is the share a merge that
// guessed would get: each described room on a random one of the floor's
// rooms, so 1 / rooms per room.

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "hyselam/v1/conversation_service.pb.h"
#include "hyselam/v1/map_service.pb.h"
#include "hyselam/v1/place_service.pb.h"
#include "server/common/text.h"
#include "server/map/words.h"
#include "tests/testing/json.h"
#include "tests/testing/process.h"
#include "tests/testing/synthetic_description.h"
#include "tests/testing/synthetic_floor.h"
#include "tests/testing/temp_dir.h"

namespace {

using namespace hyselam;
using namespace hyselam::testing;

std::string Num(double value) { return absl::StrCat(value); }

FloorSpec RandomSpec(std::mt19937& random, uint32_t seed, double openings) {
  auto uniform = [&](double a, double b) {
    return std::uniform_real_distribution<double>(a, b)(random);
  };
  auto chance = [&](double p) { return uniform(0, 1) < p; };
  FloorSpec spec;
  spec.seed = seed;
  do {
    spec.rooms_above = static_cast<int>(random() % 5);
    spec.rooms_below = static_cast<int>(random() % 5);
  } while (spec.rooms_above + spec.rooms_below < 1);
  spec.corridor_width = uniform(1.4, 3.0);
  spec.origin = {uniform(-20, 5), uniform(-20, 5)};
  spec.door_widths.clear();
  const double widths[] = {0.8, 0.9, 1.0, 1.2, 0.0};
  for (int i = 0; i < 8; ++i) {
    spec.door_widths.push_back(widths[chance(openings) ? 4 : random() % 4]);
  }
  spec.furniture = chance(0.5);
  spec.speckle = chance(0.3);
  spec.unknown_border = chance(0.25);
  return spec;
}

}  // namespace

int main(int argc, char** argv) {
  int floors = 60;
  uint32_t seed = 1;
  bool verbose = false;
  std::string out;  // keep each floor's YAML, PGM and text there
  double openings = 0.1;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--floors" && i + 1 < argc) floors = std::max(1, std::atoi(argv[++i]));
    else if (arg == "--seed" && i + 1 < argc) seed = static_cast<uint32_t>(std::atoi(argv[++i]));
    else if (arg == "--verbose") verbose = true;
    else if (arg == "--out" && i + 1 < argc) out = argv[++i];
    else if (arg == "--openings" && i + 1 < argc) openings = std::atof(argv[++i]);
    else {
      std::fprintf(stderr, "usage: merge_generated [--floors N] [--seed S] [--verbose] [--out DIR] [--openings P]\n");
      return 2;
    }
  }
  TempDir dir;
  Daemon daemon(dir.File("bench.db"), dir.path(), {"--log-level", "warning"});
  if (!daemon.running()) {
    std::fprintf(stderr, "hyselamd did not start\n");
    return 1;
  }
  auto hy = [&](const std::vector<std::string>& args) { return Cli(daemon, args); };
  std::mt19937 random(seed);
  int rooms = 0, right = 0, objects = 0, objects_right = 0, failed_floors = 0;
  double guess = 0;
  std::vector<int> style_rooms(DescriptionStyles(), 0), style_right(DescriptionStyles(), 0);
  for (int f = 0; f < floors; ++f) {
    const FloorSpec spec = RandomSpec(random, seed * 1000 + f, openings);
    const SyntheticFloor floor = MakeOfficeFloor(spec);
    const int style = f % DescriptionStyles();
    const bool reversed = random() % 2 == 1;
    const FloorDescription description = DescribeFloor(floor, spec.seed, style, reversed);
    const std::string map = "g" + std::to_string(f);
    std::ofstream(dir.File(map + ".pgm"), std::ios::binary) << floor.Pgm();
    std::ofstream(dir.File(map + ".yaml")) << floor.Yaml(map + ".pgm");
    if (!out.empty()) {
      std::ofstream(out + "/" + map + ".pgm", std::ios::binary) << floor.Pgm();
      std::ofstream(out + "/" + map + ".yaml") << floor.Yaml(map + ".pgm");
      std::ofstream(out + "/" + map + ".txt")
          << description.x << " " << description.y << " " << description.yaw << "\n"
          << description.text << "\n";
    }
    int open_doors = 0;
    for (const SyntheticDoor& door : floor.doors) open_doors += door.opening ? 1 : 0;
    const int n = static_cast<int>(description.rooms.size());
    rooms += n;
    style_rooms[style] += n;
    guess += 1.0;  // n rooms, each right with probability 1 / n
    RunResult step = hy({"map", "create", map});
    if (step.exit_code == 0) step = hy({"map", "upload", map, dir.File(map + ".yaml")});
    if (step.exit_code == 0) {
      step = hy({"robot", "pose", map, "r1", Num(description.x), Num(description.y),
                 Num(description.yaw)});
    }
    RunResult told;
    if (step.exit_code == 0) {
      told = hy({"--json", "tell", map, "--robot", "r1", description.text});
      step = told;
    }
    if (step.exit_code != 0) {
      ++failed_floors;
      std::printf("floor %d (seed %u): a command failed: %s\n", f, spec.seed, step.err.c_str());
      continue;
    }
    const auto reply = FromJson<v1::ConverseResponse>(told);
    const auto shown = FromJson<v1::GetMapResponse>(hy({"--json", "map", "show", map}));
    const int places = shown.map().place_count();
    int floor_right = 0;
    std::string wrong;
    for (const DescribedRoom& room : description.rooms) {
      const auto at = hy({"--json", "place", "at", map, Num(room.center.x), Num(room.center.y)});
      const v1::Place place = FromJson<v1::PlaceAtResponse>(at).place();
      const bool ok = map::HasWord(place, room.name) && (room.alias.empty() || map::HasWord(place, room.alias));
      floor_right += ok ? 1 : 0;
      if (!ok) {
        std::string words;
        for (const v1::Word& word : place.words()) absl::StrAppend(&words, " '", word.text(), "'");
        absl::StrAppend(&wrong, "  ", room.name, room.alias.empty() ? "" : " / ", room.alias,
                        " -> ", place.id().empty() ? "(no place)" : place.category(),
                        place.id().empty() ? "" : absl::StrCat(" of ", place.area(), " m2,"),
                        words.empty() ? " no words" : words, "\n");
      }
    }
    right += floor_right;
    style_right[style] += floor_right;
    const auto where = hy({"ask", map, "--robot", "r1", "where is the " + description.object + "?"});
    ++objects;
    // Names are kept as said ("Office 7" from a list, "office 7" later).
    const bool object_ok =
        where.exit_code == 0 &&
        absl::AsciiStrToLower(where.out).find(
            absl::AsciiStrToLower(StripArticle(description.object_room))) != std::string::npos;
    objects_right += object_ok ? 1 : 0;
    if (floor_right < n || !object_ok || verbose) {
      std::printf("floor %d (seed %u, style %d, %s, %d+%d rooms, %d openings, %d places, corridor %.2f m%s%s%s): "
                  "%d/%d rooms%s\n",
                  f, spec.seed, style, reversed ? "reversed" : "forward", spec.rooms_above,
                  spec.rooms_below, open_doors, places, spec.corridor_width, spec.furniture ? ", furniture" : "",
                  spec.speckle ? ", speckle" : "", spec.unknown_border ? ", unknown border" : "",
                  floor_right, n, object_ok ? "" : ", object answer wrong");
      std::printf("  text: %s\n  reply: %s\n%s", description.text.c_str(),
                  reply.reply().c_str(), wrong.c_str());
      if (!object_ok) std::printf("  where is the %s: %s", description.object.c_str(), where.out.c_str());
    }
  }
  std::printf("\n%d generated floors (seed %u, openings %.2f per room), %d rooms, %d floors "
              "where a command failed\n",
              floors, seed, openings, rooms, failed_floors);
  std::printf("rooms named right (name and alias): %d/%d = %.3f; baseline (a guess per room) "
              "%.3f; ratio %.1f\n",
              right, rooms, static_cast<double>(right) / rooms, guess / rooms,
              (static_cast<double>(right) / rooms) / (guess / rooms));
  std::printf("objects found in the right room: %d/%d\n", objects_right, objects);
  for (int s = 0; s < DescriptionStyles(); ++s) {
    std::printf("  phrasing %d: %d/%d rooms\n", s, style_right[s], style_rooms[s]);
  }
  return daemon.Stop() == 0 ? 0 : 1;
}
