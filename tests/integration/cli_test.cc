// End to end through the real binaries: hyselamd on 127.0.0.1:0 with a real
// SQLite file, driven by the real hyselam CLI.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "hyselam/v1/map_service.pb.h"
#include "hyselam/v1/place_service.pb.h"
#include "hyselam/v1/robot_service.pb.h"
#include "server/imaging/png_codec.h"
#include "tests/testing/json.h"
#include "tests/testing/process.h"
#include "tests/testing/synthetic_floor.h"
#include "tests/testing/temp_dir.h"

namespace hyselam::testing {
namespace {

using ::testing::HasSubstr;
using ::hyselam::testing::FloorSpec;
using ::hyselam::testing::MakeOfficeFloor;
using ::hyselam::testing::Rect;
using ::hyselam::testing::SyntheticFloor;

// Parses the CLI's --json output back into the response message: this
// checks stdout is exactly one JSON document of that message.
// A 60x40-cell floor at 0.05 m: two rooms side by side with a door.
void WriteFloor(const std::string& dir) {
  const int width = 60, height = 40;
  std::string pixels(width * height, static_cast<char>(254));
  for (int r = 0; r < height; ++r) {
    for (int c = 0; c < width; ++c) {
      const bool border = r == 0 || c == 0 || r == height - 1 || c == width - 1;
      const bool wall = c == 30 && !(r >= 15 && r < 25);
      if (border || wall) pixels[r * width + c] = 0;
    }
  }
  std::ofstream(dir + "/floor.pgm", std::ios::binary)
      << "P5\n" << width << " " << height << "\n255\n" << pixels;
  std::ofstream(dir + "/floor.yaml")
      << "image: floor.pgm\nresolution: 0.05\norigin: [-1.0, 2.0, 0.0]\nnegate: 0\n"
         "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
}

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override { daemon_ = std::make_unique<Daemon>(db(), dir_.path()); }
  std::string db() const { return dir_.File("var/hyselam.db"); }
  RunResult Hy(const std::vector<std::string>& args) { return Cli(*daemon_, args); }

  TempDir dir_;
  std::unique_ptr<Daemon> daemon_;
};

TEST_F(CliTest, CreateUploadQueryRestartAndReadBackUnchanged) {
  WriteFloor(dir_.path());
  ASSERT_EQ(Hy({"map", "create", "office"}).exit_code, 0);
  RunResult upload =
      Hy({"map", "upload", "office", dir_.File("floor.yaml"), "--no-segment", "--json"});
  ASSERT_EQ(upload.exit_code, 0) << upload.err;
  auto uploaded = FromJson<v1::UploadResult>(upload);
  EXPECT_EQ(uploaded.map().gridmap().width(), 60);
  EXPECT_EQ(uploaded.map().gridmap().format(), v1::GRIDMAP_FORMAT_ROS_YAML);
  EXPECT_DOUBLE_EQ(uploaded.map().gridmap().origin().x(), -1.0);

  RunResult add = Hy({"--json", "place", "add", "office", "--name", "Room 204", "--polygon",
                      "-1,2;0.5,2;0.5,4;-1,4", "--alias", "John's office"});
  ASSERT_EQ(add.exit_code, 0) << add.err;
  auto room = FromJson<v1::AddPlaceResponse>(add).place();
  ASSERT_EQ(room.words_size(), 2);
  EXPECT_EQ(room.words(1).text(), "John's office");
  EXPECT_TRUE(room.words(1).confirmed());
  ASSERT_EQ(Hy({"place", "add", "office", "--name", "lab", "--polygon",
                "0.5,2;2,2;2,4;0.5,4"}).exit_code, 0);
  ASSERT_EQ(Hy({"connect", "office", "room 204", "lab", "--door", "0.5,3"}).exit_code, 0);

  // Global options may come after the command; negative numbers are
  // arguments.
  RunResult at = Hy({"place", "at", "office", "-0.5", "3", "--json"});
  ASSERT_EQ(at.exit_code, 0) << at.err;
  EXPECT_EQ(FromJson<v1::PlaceAtResponse>(at).place().id(), room.id());
  RunResult nowhere = Hy({"place", "at", "office", "-9", "-9"});
  EXPECT_EQ(nowhere.exit_code, 1);
  EXPECT_THAT(nowhere.err, HasSubstr("no place at (-9, -9)"));

  RunResult find = Hy({"--json", "place", "find", "office", "the JOHN'S OFFICE"});
  ASSERT_EQ(find.exit_code, 0);
  EXPECT_EQ(FromJson<v1::FindPlacesResponse>(find).places(0).id(), room.id());
  RunResult route = Hy({"--json", "route", "office", "Room 204", "lab"});
  ASSERT_EQ(route.exit_code, 0) << route.err;
  EXPECT_EQ(FromJson<v1::RouteResponse>(route).steps_size(), 2);

  RunResult pose = Hy({"--json", "robot", "pose", "office", "r1", "1.2", "3.1", "-1.57"});
  ASSERT_EQ(pose.exit_code, 0) << pose.err;
  EXPECT_EQ(FromJson<v1::ReportPoseResponse>(pose).place().words(0).text(), "lab");

  RunResult before = Hy({"--json", "map", "show", "office", "--contents"});
  ASSERT_EQ(before.exit_code, 0);
  RunResult robot_before = Hy({"--json", "robot", "show", "r1"});

  EXPECT_EQ(daemon_->Stop(), 0) << daemon_->Log();
  daemon_ = std::make_unique<Daemon>(db(), dir_.path());

  RunResult after = Hy({"--json", "map", "show", "office", "--contents"});
  ASSERT_EQ(after.exit_code, 0);
  EXPECT_EQ(after.out, before.out);
  EXPECT_EQ(Hy({"--json", "robot", "show", "r1"}).out, robot_before.out);
  RunResult download = Hy({"map", "download", "office", dir_.File("back.yaml")});
  ASSERT_EQ(download.exit_code, 0) << download.err;
  std::ifstream original(dir_.File("floor.pgm"), std::ios::binary);
  std::ifstream back(dir_.File("back.pgm"), std::ios::binary);
  std::string a((std::istreambuf_iterator<char>(original)), {});
  std::string b((std::istreambuf_iterator<char>(back)), {});
  EXPECT_EQ(a, b);
}

TEST_F(CliTest, ErrorsPrintTheServersMessageAndExitNonZero) {
  RunResult missing = Hy({"map", "show", "nowhere"});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_THAT(missing.err, HasSubstr("unknown map 'nowhere'"));
  ASSERT_EQ(Hy({"map", "create", "office"}).exit_code, 0);
  RunResult twice = Hy({"map", "create", "office"});
  EXPECT_EQ(twice.exit_code, 1);
  EXPECT_THAT(twice.err, HasSubstr("already exists"));
  RunResult bad_polygon =
      Hy({"place", "add", "office", "--name", "x", "--polygon", "0,0;2,2;2,0;0,3"});
  EXPECT_EQ(bad_polygon.exit_code, 1);
  EXPECT_THAT(bad_polygon.err, HasSubstr("intersects itself"));
  RunResult nan = Hy({"robot", "pose", "office", "r1", "nan", "0", "0"});
  EXPECT_EQ(nan.exit_code, 1);
  EXPECT_THAT(nan.err, HasSubstr("finite"));
  EXPECT_EQ(Hy({"place", "at", "office", "1"}).exit_code, 2) << "usage error";
  EXPECT_EQ(Hy({"frobnicate"}).exit_code, 2);
  RunResult unknown_robot = Hy({"robot", "show", "r404"});
  EXPECT_EQ(unknown_robot.exit_code, 1);
  EXPECT_THAT(unknown_robot.err, HasSubstr("unknown robot"));
}

TEST_F(CliTest, TextAfterDoubleDashIsNeverTakenForAnOption) {
  ASSERT_EQ(Hy({"map", "create", "office"}).exit_code, 0);
  // A list pasted from notes starts with dashes; "--json" and "--help" after
  // "--" are text, not options.
  for (const std::string text : {"-- the kitchen is on the left", "--json", "--help"}) {
    RunResult told = Hy({"--json", "tell", "office", "--", text});
    EXPECT_EQ(told.exit_code, 0) << text << ": " << told.err;
    EXPECT_THAT(told.out, HasSubstr("reply")) << text;
  }
  RunResult without = Hy({"tell", "office", "--json-ish"});
  EXPECT_EQ(without.exit_code, 2) << "without --, a dash word is an option";
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

TEST_F(CliTest, UploadedFloorBecomesNamedPlacesThatSurviveAReupload) {
  FloorSpec spec;
  spec.seed = 31;
  spec.furniture = true;
  spec.speckle = true;
  const SyntheticFloor floor = MakeOfficeFloor(spec);
  std::ofstream(dir_.File("floor.pgm"), std::ios::binary) << floor.Pgm();
  std::ofstream(dir_.File("floor.yaml")) << floor.Yaml("floor.pgm");
  ASSERT_EQ(Hy({"map", "create", "office"}).exit_code, 0);
  RunResult upload = Hy({"map", "upload", "office", dir_.File("floor.yaml"), "--json"});
  ASSERT_EQ(upload.exit_code, 0) << upload.err;
  EXPECT_THAT(upload.err, HasSubstr("storing")) << "progress on stderr";
  const auto first = FromJson<v1::UploadResult>(upload);
  EXPECT_EQ(first.places(), static_cast<int>(floor.rooms.size()) + 1);
  EXPECT_EQ(first.doors(), static_cast<int>(floor.doors.size()));

  std::set<std::string> ids;
  for (const Rect& room : floor.rooms) {
    const Vec2 probe = room.Center();
    RunResult at = Hy({"--json", "place", "at", "office", std::to_string(probe.x),
                       std::to_string(probe.y)});
    ASSERT_EQ(at.exit_code, 0) << at.err;
    ids.insert(FromJson<v1::PlaceAtResponse>(at).place().id());
  }
  EXPECT_EQ(ids.size(), floor.rooms.size()) << "one place per room";
  const Vec2 room0 = floor.rooms[0].Center();
  const std::string x = std::to_string(room0.x), y = std::to_string(room0.y);
  const std::string id =
      FromJson<v1::PlaceAtResponse>(Hy({"--json", "place", "at", "office", x, y})).place().id();
  ASSERT_EQ(Hy({"place", "rename", "office", id, "kitchen"}).exit_code, 0);

  // The same floor seen again, a little differently: the kitchen stays.
  FloorSpec again = spec;
  again.speckle = false;
  again.unknown_border = true;
  std::ofstream(dir_.File("floor.pgm"), std::ios::binary) << MakeOfficeFloor(again).Pgm();
  RunResult reupload = Hy({"--json", "map", "upload", "office", dir_.File("floor.yaml")});
  ASSERT_EQ(reupload.exit_code, 0) << reupload.err;
  EXPECT_EQ(FromJson<v1::UploadResult>(reupload).names_kept(), 1);
  auto kitchen = FromJson<v1::PlaceAtResponse>(Hy({"--json", "place", "at", "office", x, y}));
  ASSERT_EQ(kitchen.place().words_size(), 1);
  EXPECT_EQ(kitchen.place().words(0).text(), "kitchen");
  EXPECT_EQ(kitchen.place().id(), id) << "ids of places that stayed are kept";

  RunResult render = Hy({"map", "render", "office", dir_.File("office.png")});
  ASSERT_EQ(render.exit_code, 0) << render.err;
  EXPECT_TRUE(imaging::PngSize(Slurp(dir_.File("office.png"))).ok());
}

TEST_F(CliTest, OctomapUploadsWorkEndToEnd) {
  FloorSpec spec;
  spec.seed = 5;
  spec.resolution = 0.1;
  spec.furniture = true;
  spec.rooms_above = 2;
  spec.rooms_below = 1;
  const SyntheticFloor floor = MakeOfficeFloor(spec);
  std::ofstream(dir_.File("floor.bt"), std::ios::binary) << floor.Octree(true);
  ASSERT_EQ(Hy({"map", "create", "lab"}).exit_code, 0);
  RunResult upload = Hy({"--json", "map", "upload", "lab", dir_.File("floor.bt")});
  ASSERT_EQ(upload.exit_code, 0) << upload.err;
  const auto result = FromJson<v1::UploadResult>(upload);
  EXPECT_EQ(result.map().gridmap().format(), v1::GRIDMAP_FORMAT_OCTOMAP_BT);
  EXPECT_EQ(result.places(), 4);
  const Vec2 centre = floor.corridor.Center();
  RunResult at = Hy({"--json", "place", "at", "lab", std::to_string(centre.x),
                     std::to_string(centre.y)});
  ASSERT_EQ(at.exit_code, 0) << at.err;
  EXPECT_EQ(FromJson<v1::PlaceAtResponse>(at).place().kind(), v1::PLACE_KIND_CORRIDOR);
  // A truncated tree is refused and stores nothing.
  const std::string tree = floor.Octree(true);
  std::ofstream(dir_.File("broken.bt"), std::ios::binary) << tree.substr(0, tree.size() / 2);
  RunResult broken = Hy({"map", "upload", "lab", dir_.File("broken.bt")});
  EXPECT_EQ(broken.exit_code, 1);
  EXPECT_THAT(broken.err, HasSubstr("truncated"));
  auto show = FromJson<v1::GetMapResponse>(Hy({"--json", "map", "show", "lab"}));
  EXPECT_EQ(show.map().version(), result.map().version());
}

TEST(SegmentCommandTest, LabelsRenderAndJsonOffline) {
  TempDir dir;
  FloorSpec spec;
  spec.seed = 17;
  const SyntheticFloor floor = MakeOfficeFloor(spec);
  std::ofstream(dir.File("floor.pgm"), std::ios::binary) << floor.Pgm();
  RunResult run = ::hyselam::testing::Run({CliPath(), "segment", dir.File("floor.pgm"),
                                           "--resolution", "0.05", "--labels",
                                           dir.File("labels.png"), "--render",
                                           dir.File("render.png")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  auto labels = imaging::DecodePngGrey16(Slurp(dir.File("labels.png")), 1 << 24);
  ASSERT_TRUE(labels.ok()) << labels.status();
  EXPECT_EQ(labels->cols, floor.pixels.cols);
  EXPECT_EQ(labels->rows, floor.pixels.rows);
  EXPECT_TRUE(imaging::PngSize(Slurp(dir.File("render.png"))).ok());
  RunResult json = ::hyselam::testing::Run({CliPath(), "segment", dir.File("floor.pgm"), "--json"});
  ASSERT_EQ(json.exit_code, 0) << json.err;
  auto topology = FromJson<v1::Topology>(json);
  EXPECT_EQ(topology.vertices_size(), static_cast<int>(floor.rooms.size()) + 1);
  EXPECT_EQ(topology.doors_size(), static_cast<int>(floor.doors.size()));
  double max_label = 0;
  cv::minMaxLoc(*labels, nullptr, &max_label);
  EXPECT_EQ(static_cast<int>(max_label), topology.vertices_size());
  RunResult missing = ::hyselam::testing::Run({CliPath(), "segment", dir.File("nope.pgm")});
  EXPECT_NE(missing.exit_code, 0);
  std::ofstream(dir.File("bad.yaml")) << "image: missing.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n";
  RunResult bad = ::hyselam::testing::Run({CliPath(), "segment", dir.File("bad.yaml")});
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_THAT(bad.err, HasSubstr("missing.pgm"));
}

TEST(DaemonConfigTest, LimitsComeFromTheConfigFileAndUnknownFieldsAreErrors) {
  TempDir dir;
  std::ofstream(dir.File("small.conf")) << "limits { max_upload_bytes: 1000 }\n";
  Daemon daemon(dir.File("a.db"), dir.path(), {"--config", dir.File("small.conf")});
  ASSERT_EQ(Cli(daemon, {"map", "create", "office"}).exit_code, 0);
  std::ofstream(dir.File("big.pgm"), std::ios::binary)
      << "P5\n100 100\n255\n" << std::string(10000, static_cast<char>(254));
  RunResult upload = Cli(daemon, {"map", "upload", "office", dir.File("big.pgm")});
  EXPECT_EQ(upload.exit_code, 1);
  EXPECT_THAT(upload.err, HasSubstr("over the limit of 1000 bytes"));
  RunResult show = Cli(daemon, {"--json", "map", "show", "office"});
  EXPECT_FALSE(FromJson<v1::GetMapResponse>(show).map().has_gridmap()) << "nothing stored";

  std::ofstream(dir.File("bad.conf")) << "limits { max_upload_bites: 1000 }\n";
  RunResult bad = ::hyselam::testing::Run({DaemonPath(), "--db", dir.File("b.db"), "--config", dir.File("bad.conf")});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("max_upload_bites"));
}

TEST_F(CliTest, DaemonStopsCleanlyOnSigterm) {
  EXPECT_EQ(Hy({"health"}).exit_code, 0);
  EXPECT_EQ(daemon_->Stop(), 0);
  EXPECT_THAT(daemon_->Log(), HasSubstr("stopped"));
}

}  // namespace
}  // namespace hyselam::testing
