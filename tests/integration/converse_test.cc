// The conversation end to end, through hyselamd and the hyselam CLI: floors
// and descriptions generated here, uploaded, a robot's pose reported, the
// description told, and the names read back at each room's centre.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>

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

namespace hyselam::testing {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

std::string Num(double value) { return std::to_string(value); }

class ConverseTest : public ::testing::Test {
 protected:
  void SetUp() override { daemon_ = std::make_unique<Daemon>(dir_.File("h.db"), dir_.path()); }
  RunResult Hy(const std::vector<std::string>& args) { return Cli(*daemon_, args); }

  // Creates `map` from a generated floor; returns the floor.
  SyntheticFloor Upload(const std::string& map, const FloorSpec& spec) {
    SyntheticFloor floor = MakeOfficeFloor(spec);
    std::ofstream(dir_.File(map + ".pgm"), std::ios::binary) << floor.Pgm();
    std::ofstream(dir_.File(map + ".yaml")) << floor.Yaml(map + ".pgm");
    EXPECT_EQ(Hy({"map", "create", map}).exit_code, 0);
    RunResult upload = Hy({"map", "upload", map, dir_.File(map + ".yaml")});
    EXPECT_EQ(upload.exit_code, 0) << upload.err;
    return floor;
  }

  void Pose(const std::string& map, const std::string& robot, double x, double y, double yaw) {
    RunResult pose = Hy({"robot", "pose", map, robot, Num(x), Num(y), Num(yaw)});
    ASSERT_EQ(pose.exit_code, 0) << pose.err;
  }

  v1::ConverseResponse Tell(const std::string& map, const std::string& robot,
                            const std::string& text) {
    std::vector<std::string> args = {"--json", "tell", map};
    if (!robot.empty()) args.insert(args.end(), {"--robot", robot});
    args.push_back(text);
    RunResult told = Hy(args);
    EXPECT_EQ(told.exit_code, 0) << told.err;
    return FromJson<v1::ConverseResponse>(told);
  }

  v1::Place PlaceAt(const std::string& map, Vec2 p) {
    RunResult at = Hy({"--json", "place", "at", map, Num(p.x), Num(p.y)});
    EXPECT_EQ(at.exit_code, 0) << at.err;
    return FromJson<v1::PlaceAtResponse>(at).place();
  }

  // Uploads "office" from a generated floor and poses robot r1 at its
  // corridor's start, facing along it.
  SyntheticFloor PosedFloor(uint32_t seed, int rooms_above, int rooms_below);
  std::vector<Vec2> TwoRoomsOnTheLeft(uint32_t seed);

  int64_t Version(const std::string& map) {
    return FromJson<v1::GetMapResponse>(Hy({"--json", "map", "show", map})).map().version();
  }

  TempDir dir_;
  std::unique_ptr<Daemon> daemon_;
};

TEST_F(ConverseTest, GeneratedFloorsGetTheirHumanNamesOnTheRightRooms) {
  int rooms = 0, named_right = 0;
  for (int floor_index = 0; floor_index < 8; ++floor_index) {
    FloorSpec spec;
    spec.seed = 100 + floor_index;
    spec.rooms_above = 2 + floor_index % 3;
    spec.rooms_below = 1 + (floor_index / 2) % 3;
    spec.furniture = floor_index % 2 == 1;
    spec.speckle = floor_index % 3 == 2;
    spec.door_widths = {0.8, 1.0, 0.9};
    const std::string map = "floor" + std::to_string(floor_index);
    const SyntheticFloor floor = Upload(map, spec);
    const FloorDescription description =
        DescribeFloor(floor, spec.seed, floor_index % DescriptionStyles(), floor_index >= 5);
    Pose(map, "r1", description.x, description.y, description.yaw);
    const v1::ConverseResponse told = Tell(map, "r1", description.text);
    EXPECT_TRUE(told.merge().anchored()) << told.reply();
    EXPECT_TRUE(told.merge().proven_optimal());

    for (const DescribedRoom& room : description.rooms) {
      ++rooms;
      const v1::Place place = PlaceAt(map, room.center);
      const bool right = map::HasWord(place, room.name) &&
                         (room.alias.empty() || map::HasWord(place, room.alias));
      named_right += right ? 1 : 0;
      EXPECT_TRUE(right) << map << ": the room of " << room.name << " got "
                         << place.ShortDebugString() << "\ntext: " << description.text
                         << "\nreply: " << told.reply();
    }
    RunResult where =
        Hy({"ask", map, "--robot", "r1", "where is the " + description.object + "?"});
    ASSERT_EQ(where.exit_code, 0) << where.err;
    EXPECT_THAT(where.out, HasSubstr(StripArticle(description.object_room))) << description.text;
  }
  EXPECT_EQ(named_right, rooms);
}

TEST_F(ConverseTest, ASecondDescriptionKeepsTheFirstOnesNames) {
  FloorSpec spec;
  spec.seed = 21;
  spec.rooms_above = 4;
  spec.rooms_below = 2;
  const SyntheticFloor floor = Upload("office", spec);
  const FloorDescription description = DescribeFloor(floor, 21, 0, false);
  // The first room above the corridor is the first door on the robot's left.
  int first_left = -1;
  for (size_t i = 0; i < floor.rooms.size(); ++i) {
    if (floor.room_above[i] &&
        (first_left < 0 || floor.rooms[i].x0 < floor.rooms[first_left].x0)) {
      first_left = static_cast<int>(i);
    }
  }
  ASSERT_GE(first_left, 0);
  Pose("office", "r1", description.x, description.y, description.yaw);
  Tell("office", "r1",
       "You are in the corridor. The first door on your left is " +
           description.rooms[first_left].name + ".");
  const std::string first_id = PlaceAt("office", description.rooms[first_left].center).id();

  // Another robot, elsewhere in the corridor, describes the whole floor.
  Pose("office", "r2", description.x + 0.5, description.y, description.yaw);
  const v1::ConverseResponse whole = Tell("office", "r2", description.text);
  for (const DescribedRoom& room : description.rooms) {
    const v1::Place place = PlaceAt("office", room.center);
    EXPECT_TRUE(map::HasWord(place, room.name)) << room.name << " got " << place.ShortDebugString()
                                            << "\n" << whole.reply();
  }
  EXPECT_EQ(PlaceAt("office", description.rooms[first_left].center).id(), first_id);
  RunResult found = Hy({"--json", "place", "find", "office", description.rooms[first_left].name});
  EXPECT_EQ(FromJson<v1::FindPlacesResponse>(found).places_size(), 1) << "one place, not two";
}

TEST_F(ConverseTest, ConfirmUndoAndTheirRefusals) {
  FloorSpec spec;
  spec.seed = 7;
  const SyntheticFloor floor = Upload("office", spec);
  const FloorDescription description = DescribeFloor(floor, 7, 0, false);
  Pose("office", "r1", description.x, description.y, description.yaw);

  // Undo restores the unnamed places; a second undo is refused.
  const v1::ConverseResponse first = Tell("office", "r1", description.text);
  const int64_t merged = first.merge().version();
  ASSERT_GT(merged, 0);
  RunResult undo = Hy({"merge", "undo", "office", std::to_string(merged)});
  ASSERT_EQ(undo.exit_code, 0) << undo.err;
  EXPECT_TRUE(PlaceAt("office", description.rooms[0].center).words().empty());
  RunResult again = Hy({"merge", "undo", "office", std::to_string(merged)});
  EXPECT_NE(again.exit_code, 0);
  EXPECT_THAT(again.err, HasSubstr("undone already"));
  RunResult not_a_merge = Hy({"merge", "undo", "office", "1"});
  EXPECT_NE(not_a_merge.exit_code, 0);

  // Told again and confirmed: "yes, that is right".
  const v1::ConverseResponse second = Tell("office", "r1", description.text);
  const v1::ConverseResponse yes = Tell("office", "r1", "Yes, that is right.");
  EXPECT_THAT(yes.reply(), HasSubstr("confirmed"));
  const v1::Place room = PlaceAt("office", description.rooms[0].center);
  ASSERT_FALSE(room.words().empty());
  for (const v1::Word& word : room.words()) EXPECT_TRUE(word.confirmed()) << word.text();

  // A later change to a merged place blocks the undo, naming the place.
  RunResult rename = Hy({"place", "rename", "office", room.id(), "the cafe"});
  ASSERT_EQ(rename.exit_code, 0) << rename.err;
  RunResult blocked =
      Hy({"merge", "undo", "office", std::to_string(second.merge().version())});
  EXPECT_NE(blocked.exit_code, 0);
  EXPECT_THAT(blocked.err, HasSubstr(room.id()));
  EXPECT_THAT(blocked.err, HasSubstr("FAILED_PRECONDITION"));
}

TEST_F(ConverseTest, DescriptionsWithoutAnAnchorOrAgainstThePoseAreReported) {
  FloorSpec spec;
  spec.seed = 9;
  const SyntheticFloor floor = Upload("office", spec);
  const FloorDescription description = DescribeFloor(floor, 9, 3, false);
  const int64_t before = Version("office");

  // No robot: nothing is known about left and right.
  const v1::ConverseResponse lost = Tell("office", "", description.text);
  EXPECT_THAT(lost.reply(), HasSubstr("do not know where I am"));
  EXPECT_EQ(lost.map_version(), before) << "the objects wait for their room's name";
  EXPECT_TRUE(PlaceAt("office", description.rooms[0].center).words().empty());

  // The pose is in a room, the text says corridor: merged with less confidence.
  Pose("office", "r1", floor.rooms[0].Center().x, floor.rooms[0].Center().y, 0);
  const v1::ConverseResponse doubtful = Tell("office", "r1", description.text);
  EXPECT_THAT(doubtful.reply(), HasSubstr("less confidence"));
  for (const v1::MergeMatch& match : doubtful.merge().matches()) {
    EXPECT_LE(match.confidence(), 0.5) << match.human_place();
  }
}

TEST_F(ConverseTest, NamingsPendingObjectsVirtualPlacesAndGlassWalls) {
  FloorSpec spec;
  spec.seed = 11;
  spec.rooms_above = 2;
  spec.rooms_below = 1;
  spec.door_widths = {0.9, 0.0, 0.9};  // room 1 opens onto the corridor
  const SyntheticFloor floor = Upload("office", spec);
  const Vec2 room0 = floor.rooms[0].Center();
  Pose("office", "r1", room0.x, room0.y, 0);

  // An object in a place nobody has named yet waits for the name.
  const v1::ConverseResponse pending = Tell("office", "r1", "There is a fridge in the kitchen.");
  ASSERT_EQ(pending.effects_size(), 1);
  EXPECT_EQ(pending.effects(0).kind(), v1::Effect::KIND_PENDING);

  const v1::ConverseResponse named = Tell("office", "r1", "This is the kitchen.");
  EXPECT_THAT(named.reply(), HasSubstr("the fridge in the kitchen"));
  v1::Place kitchen = PlaceAt("office", room0);
  ASSERT_TRUE(map::HasWord(kitchen, "kitchen"));
  EXPECT_TRUE(kitchen.words(0).confirmed());
  RunResult where = Hy({"ask", "office", "where can I find the fridge"});
  EXPECT_THAT(where.out, HasSubstr("kitchen"));

  // A second name for a place with a confirmed one becomes an alias.
  const v1::ConverseResponse second = Tell("office", "r1", "The name of this place is room 5.");
  EXPECT_THAT(second.reply(), HasSubstr("already called kitchen"));
  kitchen = PlaceAt("office", room0);
  EXPECT_TRUE(map::HasWord(kitchen, "room 5"));
  EXPECT_EQ(kitchen.words(0).text(), "kitchen");

  // A virtual place around the robot.
  const v1::ConverseResponse spot =
      Tell("office", "r1", "You are in a virtual place with 1 meter of radius.");
  EXPECT_THAT(spot.reply(), HasSubstr("virtual place"));
  EXPECT_EQ(PlaceAt("office", room0).kind(), v1::PLACE_KIND_VIRTUAL);
  EXPECT_EQ(PlaceAt("office", {room0.x + 1.5, room0.y}).id(), kitchen.id());

  // A glass wall where room 1 opens onto the corridor: the robot stands in
  // the room looking at the opening (rooms[1] is above the corridor: -y).
  const Rect& open_room = floor.rooms[1];
  Pose("office", "r1", open_room.Center().x, open_room.Center().y, -M_PI / 2);
  const v1::ConverseResponse glass =
      Tell("office", "r1", "You have a glass wall in front of you.");
  EXPECT_THAT(glass.reply(), HasSubstr("glass wall"));
  const v1::Place with_wall = PlaceAt("office", open_room.Center());
  const v1::Wall* found = nullptr;
  for (const v1::Wall& wall : with_wall.walls()) {
    if (wall.existence() == 0.5) found = &wall;
  }
  ASSERT_NE(found, nullptr) << glass.reply();
  const double opening = open_room.x1 - open_room.x0 - 0.6;
  EXPECT_NEAR(found->length(), opening, 0.4);
  EXPECT_NEAR(found->center().y(), open_room.y0, 0.4);
}

// Two rooms of 3 m x 4 m side by side with a door between them: Gr2To makes
// two places of them, a description of one big lab makes one place of both,
// and `place split` takes them apart again.
TEST_F(ConverseTest, MergedPiecesBecomeOnePlaceAndSplitApartAgain) {
  const int width = 120, height = 80;  // 6 m x 4 m at 0.05 m
  std::string pixels(width * height, static_cast<char>(254));
  for (int r = 0; r < height; ++r) {
    for (int c = 0; c < width; ++c) {
      const bool border = r < 2 || c < 2 || r >= height - 2 || c >= width - 2;
      const bool wall = (c == 60 || c == 61) && !(r >= 30 && r < 48);
      if (border || wall) pixels[r * width + c] = 0;
    }
  }
  std::ofstream(dir_.File("two.pgm"), std::ios::binary)
      << "P5\n" << width << " " << height << "\n255\n" << pixels;
  std::ofstream(dir_.File("two.yaml"))
      << "image: two.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
         "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  ASSERT_EQ(Hy({"map", "create", "lab"}).exit_code, 0);
  RunResult upload = Hy({"--json", "map", "upload", "lab", dir_.File("two.yaml")});
  ASSERT_EQ(upload.exit_code, 0) << upload.err;
  ASSERT_EQ(FromJson<v1::UploadResult>(upload).places(), 2);
  const Vec2 left{1.5, 2.0}, right{4.5, 2.0};
  ASSERT_NE(PlaceAt("lab", left).id(), PlaceAt("lab", right).id());

  Pose("lab", "r1", left.x, left.y, 0);
  const v1::ConverseResponse told =
      Tell("lab", "r1", "You are in the big lab. The big lab is 6 meters by 4 meters.");
  const v1::Place joined = PlaceAt("lab", left);
  EXPECT_EQ(PlaceAt("lab", right).id(), joined.id()) << told.reply();
  EXPECT_EQ(joined.vertices_size(), 2);
  EXPECT_TRUE(map::HasWord(joined, "big lab"));
  RunResult unnamed = Hy({"ask", "lab", "which places have no name"});
  EXPECT_THAT(unnamed.out, HasSubstr("Every place"));

  RunResult split = Hy({"--json", "place", "split", "lab", "big lab"});
  ASSERT_EQ(split.exit_code, 0) << split.err;
  EXPECT_EQ(FromJson<v1::SplitPlaceResponse>(split).places_size(), 2);
  const v1::Place a = PlaceAt("lab", left), b = PlaceAt("lab", right);
  ASSERT_NE(a.id(), b.id());
  EXPECT_NE(map::HasWord(a, "big lab"), map::HasWord(b, "big lab")) << "one piece keeps the name";
  RunResult neighbours = Hy({"--json", "neighbours", "lab", a.id()});
  EXPECT_THAT(neighbours.out, HasSubstr(b.id())) << "their door is a connection again";
  RunResult again = Hy({"place", "split", "lab", a.id()});
  EXPECT_NE(again.exit_code, 0);
  EXPECT_THAT(again.err, HasSubstr("FAILED_PRECONDITION"));
}

TEST_F(ConverseTest, QuestionsAreAnsweredFromTheMap) {
  FloorSpec spec;
  spec.seed = 13;
  const SyntheticFloor floor = Upload("office", spec);
  const FloorDescription description = DescribeFloor(floor, 13, 0, false);
  Pose("office", "r1", description.x, description.y, description.yaw);
  Tell("office", "r1", description.text);

  RunResult where_am_i = Hy({"ask", "office", "--robot", "r1", "where am I"});
  EXPECT_THAT(where_am_i.out, HasSubstr("corridor"));
  RunResult unnamed = Hy({"ask", "office", "which places have no name?"});
  EXPECT_THAT(unnamed.out, HasSubstr("Every place"));
  RunResult count = Hy({"ask", "office", "how many rooms are there"});
  EXPECT_THAT(count.out, HasSubstr(std::to_string(floor.rooms.size()) + " rooms"));
  const std::string target = description.rooms.back().name;
  RunResult route = Hy({"ask", "office", "--robot", "r1", "how do I get to " + target + "?"});
  EXPECT_THAT(route.out, HasSubstr("door on your"));
  EXPECT_THAT(route.out, HasSubstr(StripArticle(target)));
  RunResult what = Hy({"ask", "office", "what is in " + description.object_room});
  EXPECT_THAT(what.out, HasSubstr(description.object));
}

// The rooms of one side in the order a robot facing +x meets them.
std::vector<int> SideRooms(const SyntheticFloor& floor, bool above) {
  std::vector<int> side;
  for (size_t i = 0; i < floor.rooms.size(); ++i) {
    if (floor.room_above[i] == above) side.push_back(static_cast<int>(i));
  }
  std::sort(side.begin(), side.end(),
            [&](int a, int b) { return floor.rooms[a].x0 < floor.rooms[b].x0; });
  return side;
}

TEST_F(ConverseTest, TheServerAsksAboutWhatItCouldNotPlaceAndTakesTheAnswers) {
  FloorSpec spec;
  spec.seed = 31;
  spec.rooms_above = 3;
  spec.rooms_below = 2;
  const SyntheticFloor floor = Upload("office", spec);
  const FloorDescription description = DescribeFloor(floor, 31, 0, false);
  const std::vector<int> left = SideRooms(floor, true), right = SideRooms(floor, false);
  Pose("office", "r1", description.x, description.y, description.yaw);

  // The left side told with a gap; the right side not told at all.
  const v1::ConverseResponse told = Tell(
      "office", "r1",
      "You are in the corridor. On your left, the first door is the lab and the third is the "
      "den.");
  ASSERT_EQ(told.questions_size(), 1) << told.reply();
  const v1::OpenQuestion& asked = told.questions(0);
  EXPECT_EQ(asked.kind(), v1::OpenQuestion::KIND_NAME_OF_ROOM);
  EXPECT_EQ(asked.direction(), v1::DIRECTION_LEFT);
  EXPECT_EQ(asked.order(), 2);
  EXPECT_THAT(told.reply(), HasSubstr("second door on your left"));
  EXPECT_EQ(asked.place_id(), PlaceAt("office", floor.rooms[left[1]].Center()).id());

  // The answer survives a restart, and a short answer is enough.
  EXPECT_EQ(daemon_->Stop(), 0);
  daemon_ = std::make_unique<Daemon>(dir_.File("h.db"), dir_.path());
  const v1::ConverseResponse answer = Tell("office", "r1", "the print room");
  EXPECT_THAT(answer.parse().answered(), ::testing::ElementsAre(asked.id()));
  EXPECT_TRUE(map::HasWord(PlaceAt("office", floor.rooms[left[1]].Center()), "print room"))
      << answer.reply();
  EXPECT_THAT(answer.reply(), HasSubstr("print room"));
  EXPECT_EQ(answer.questions_size(), 0);
  // Answered is closed: the same words again are no answer.
  const v1::ConverseResponse again = Tell("office", "r1", "the print room");
  EXPECT_TRUE(again.parse().answered().empty());

  // A name it cannot put on one door is asked about by side; the answer
  // places it.
  const v1::ConverseResponse gym = Tell("office", "r1", "The gym is on your right.");
  ASSERT_GE(gym.questions_size(), 1) << gym.reply();
  EXPECT_EQ(gym.questions(0).kind(), v1::OpenQuestion::KIND_PLACE_OF_NAME);
  EXPECT_EQ(gym.questions(0).subject(), "gym");
  EXPECT_THAT(gym.reply(), HasSubstr("Which door on your right is the gym?"));
  const v1::ConverseResponse placed = Tell("office", "r1", "the second one");
  EXPECT_THAT(placed.parse().answered(), ::testing::Contains(gym.questions(0).id()))
      << placed.reply();
  EXPECT_TRUE(map::HasWord(PlaceAt("office", floor.rooms[right[1]].Center()), "gym"))
      << placed.reply();
  EXPECT_FALSE(map::HasWord(PlaceAt("office", floor.rooms[right[0]].Center()), "gym"));
}

// Map "office": a corridor with two rooms on the robot's left, robot r1 at
// the corridor's start; returns the rooms' centres, nearest first.
SyntheticFloor ConverseTest::PosedFloor(uint32_t seed, int rooms_above, int rooms_below) {
  FloorSpec spec;
  spec.seed = seed;
  spec.rooms_above = rooms_above;
  spec.rooms_below = rooms_below;
  SyntheticFloor floor = Upload("office", spec);
  const FloorDescription description = DescribeFloor(floor, seed, 0, false);
  Pose("office", "r1", description.x, description.y, description.yaw);
  return floor;
}

std::vector<Vec2> ConverseTest::TwoRoomsOnTheLeft(uint32_t seed) {
  const SyntheticFloor floor = PosedFloor(seed, 2, 0);
  std::vector<Vec2> centres;
  for (int room : SideRooms(floor, true)) centres.push_back(floor.rooms[room].Center());
  return centres;
}

TEST_F(ConverseTest, ANameWithNothingThatPlacesItIsAskedAboutNotPutOnTheRoomLeftOver) {
  const std::vector<Vec2> left = TwoRoomsOnTheLeft(33);
  ASSERT_EQ(left.size(), 2u);
  // The first door is placed; "the den" is said with no side or position,
  // and only the second door is left for it: a guess, so a question.
  const v1::ConverseResponse told = Tell(
      "office", "r1", "There is a room called the den. You are in the corridor. On your left, "
                      "the first door is the lab.");
  EXPECT_TRUE(map::HasWord(PlaceAt("office", left[0]), "lab")) << told.reply();
  EXPECT_FALSE(map::HasWord(PlaceAt("office", left[1]), "den")) << told.reply();
  bool asked_for_den = false;
  for (const v1::OpenQuestion& q : told.questions()) {
    asked_for_den |= q.kind() == v1::OpenQuestion::KIND_PLACE_OF_NAME && q.subject() == "den";
  }
  EXPECT_TRUE(asked_for_den) << told.reply();
}

// A reading that takes a few words for a room ("planted closer together")
// gives a side more names than the map has rooms: the words that name
// nothing are put on no room, the names go where they were said.
TEST_F(ConverseTest, WordsThatNameNothingGetNoRoom) {
  const std::vector<Vec2> left = TwoRoomsOnTheLeft(35);
  ASSERT_EQ(left.size(), 2u);
  const v1::ConverseResponse told = Tell(
      "office", "r1",
      "You are in the corridor. On your left there are two, planted closer together: the "
      "pantry first, then the den.");
  const v1::Place first = PlaceAt("office", left[0]);
  const v1::Place second = PlaceAt("office", left[1]);
  EXPECT_TRUE(map::HasWord(first, "pantry")) << told.reply();
  EXPECT_TRUE(map::HasWord(second, "den")) << told.reply();
  EXPECT_FALSE(map::HasWord(first, "planted closer together")) << told.reply();
  EXPECT_FALSE(map::HasWord(second, "planted closer together")) << told.reply();
}

// A writer who capitalises the rooms' names and then writes "the meeting
// room" describes a room rather than naming it: the words keep their slot
// in the order, go on no room, and the door they stood for is asked its
// name.
TEST_F(ConverseTest, ALowerCaseNameAmongCapitalisedOnesIsAskedAboutNotPutOnARoom) {
  const SyntheticFloor floor = PosedFloor(37, 2, 1);
  const std::vector<int> left = SideRooms(floor, true), right = SideRooms(floor, false);
  ASSERT_EQ(left.size(), 2u);
  ASSERT_EQ(right.size(), 1u);
  const v1::ConverseResponse told =
      Tell("office", "r1",
           "On your left: first the meeting room, then the Kestrel Room. On your right, "
           "Payroll.");
  EXPECT_FALSE(map::HasWord(PlaceAt("office", floor.rooms[left[0]].Center()), "meeting room"))
      << told.reply();
  EXPECT_TRUE(map::HasWord(PlaceAt("office", floor.rooms[left[1]].Center()), "Kestrel Room"))
      << told.reply();
  EXPECT_TRUE(map::HasWord(PlaceAt("office", floor.rooms[right[0]].Center()), "Payroll"))
      << told.reply();
  bool asked = false;
  for (const v1::OpenQuestion& q : told.questions()) {
    EXPECT_NE(q.subject(), "meeting room") << q.text();
    asked |= q.kind() == v1::OpenQuestion::KIND_NAME_OF_ROOM &&
             q.direction() == v1::DIRECTION_LEFT && q.order() == 1;
  }
  EXPECT_TRUE(asked) << told.reply();
}

// "No, no, listen" opening a description is the speaker's manner: the
// message's own merge stays.
TEST_F(ConverseTest, ANoThatOpensADescriptionKeepsItsOwnMerge) {
  const std::vector<Vec2> left = TwoRoomsOnTheLeft(39);
  ASSERT_EQ(left.size(), 2u);
  const v1::ConverseResponse told =
      Tell("office", "r1",
           "No, Dave, no, I'll tell you myself. You are in the corridor. On your left, the "
           "first door is the lab, the second the Kestrel Room.");
  EXPECT_TRUE(map::HasWord(PlaceAt("office", left[0]), "lab")) << told.reply();
  EXPECT_TRUE(map::HasWord(PlaceAt("office", left[1]), "Kestrel Room")) << told.reply();
  EXPECT_THAT(told.reply(), Not(HasSubstr("took back"))) << told.reply();
}

TEST_F(ConverseTest, StaleAndDeclinedAnswersAreSaidAndChangeNothing) {
  FloorSpec spec;
  spec.seed = 32;
  spec.rooms_above = 3;
  spec.rooms_below = 2;
  const SyntheticFloor floor = Upload("office", spec);
  const FloorDescription description = DescribeFloor(floor, 32, 0, false);
  const std::vector<int> left = SideRooms(floor, true);
  Pose("office", "r1", description.x, description.y, description.yaw);
  const v1::ConverseResponse told = Tell(
      "office", "r1", "On your left, the first door is the lab and the last one is the den. "
                      "Nothing on the right.");
  ASSERT_EQ(told.questions_size(), 1) << told.reply();
  const std::string middle = PlaceAt("office", floor.rooms[left[1]].Center()).id();
  EXPECT_EQ(told.questions(0).place_id(), middle);

  // Meanwhile a robot standing in that room names it.
  const Vec2 inside = floor.rooms[left[1]].Center();
  Pose("office", "r2", inside.x, inside.y, 0);
  Tell("office", "r2", "This is the archive.");
  const v1::ConverseResponse late = Tell("office", "r1", "the studio");
  EXPECT_THAT(late.reply(), HasSubstr("meanwhile that room was named archive"));
  const v1::Place place = PlaceAt("office", inside);
  EXPECT_TRUE(map::HasWord(place, "archive"));
  EXPECT_FALSE(map::HasWord(place, "studio"));

  // "No idea" closes a question without naming anything.
  Pose("office", "r3", description.x, description.y, description.yaw);
  const v1::ConverseResponse second =
      Tell("office", "r3", "On your right, the first door is the workshop.");
  ASSERT_GE(second.questions_size(), 1) << second.reply();
  const int64_t before = Version("office");
  const v1::ConverseResponse declined = Tell("office", "r3", "no idea, sorry");
  EXPECT_THAT(declined.parse().declined(), ::testing::Contains(second.questions(0).id()));
  EXPECT_EQ(Version("office"), before);
  // Another speaker's message is no answer to r3's questions.
  const v1::ConverseResponse other = Tell("office", "r2", "the second one");
  EXPECT_TRUE(other.parse().answered().empty());
}

TEST_F(ConverseTest, BadInputGetsClearErrorsAndGibberishChangesNothing) {
  FloorSpec spec;
  spec.seed = 15;
  Upload("office", spec);
  const int64_t before = Version("office");

  RunResult empty = Hy({"tell", "office", "   "});
  EXPECT_NE(empty.exit_code, 0);
  EXPECT_THAT(empty.err, HasSubstr("INVALID_ARGUMENT"));
  RunResult huge = Hy({"tell", "office", std::string(70 * 1024, 'a')});
  EXPECT_NE(huge.exit_code, 0);
  EXPECT_THAT(huge.err, HasSubstr("RESOURCE_EXHAUSTED"));
  RunResult control = Hy({"tell", "office", std::string("hello\x01there")});
  EXPECT_NE(control.exit_code, 0);
  EXPECT_THAT(control.err, HasSubstr("INVALID_ARGUMENT"));
  RunResult unknown_map = Hy({"tell", "nowhere", "this is the kitchen"});
  EXPECT_NE(unknown_map.exit_code, 0);
  EXPECT_THAT(unknown_map.err, HasSubstr("NOT_FOUND"));
  RunResult unknown_robot = Hy({"tell", "office", "--robot", "r9", "this is the kitchen"});
  EXPECT_NE(unknown_robot.exit_code, 0);
  EXPECT_THAT(unknown_robot.err, HasSubstr("NOT_FOUND"));

  RunResult gibberish = Hy({"tell", "office", "flurb wob zizzle quark"});
  EXPECT_EQ(gibberish.exit_code, 0) << gibberish.err;
  EXPECT_THAT(gibberish.out, HasSubstr("did not understand"));
  EXPECT_EQ(Version("office"), before);
}

}  // namespace
}  // namespace hyselam::testing
