// Gr2To against synthetic floors whose truth the generator knows.

#include "server/gr2to/gr2to.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <octomap/OcTree.h>

#include <set>

#include "server/gr2to/compress.h"
#include "server/gr2to/decode.h"
#include "server/gr2to/options.h"
#include "tests/testing/synthetic_floor.h"

namespace hyselam::gr2to {
namespace {

using testing::FloorSpec;
using testing::MakeOfficeFloor;
using testing::SyntheticFloor;

config::Gr2ToOptions Defaults() { return WithDefaults(config::Gr2ToOptions()); }

Result SegmentFloor(const SyntheticFloor& floor, Wanted wanted = {}) {
  GridmapSource source;
  source.yaml = floor.Yaml("floor.pgm");
  source.data = floor.Pgm();
  auto decoded = DecodeGridmap(source, Defaults());
  EXPECT_TRUE(decoded.ok()) << decoded.status();
  auto result = Segment(decoded->grid, Defaults(), wanted);
  EXPECT_TRUE(result.ok()) << result.status();
  return *result;
}

int LabelAt(const Result& result, Vec2 p) {
  const GridCell cell = result.frame.CellAt(p);
  if (!result.frame.Contains(cell)) return 0;
  return result.regions.at<uint16_t>(cell.row, cell.col);
}

// Every room and the corridor is exactly one place, and every door is
// found where the generator put it.
void ExpectTruth(const SyntheticFloor& floor, const Result& result) {
  ASSERT_EQ(result.places.size(), floor.rooms.size() + 1);
  std::set<int> seen;
  const int corridor = LabelAt(result, floor.corridor.Center());
  ASSERT_GT(corridor, 0);
  seen.insert(corridor);
  for (const testing::Rect& room : floor.rooms) {
    // Off the centre, where no furniture stands.
    const Vec2 probe{room.x0 + 0.25, (room.y0 + room.y1) / 2};
    const int k = LabelAt(result, probe);
    EXPECT_GT(k, 0);
    EXPECT_TRUE(seen.insert(k).second) << "two rooms share place " << k;
    // The whole room is that place.
    for (Vec2 corner : {Vec2{room.x0 + 0.1, room.y0 + 0.1}, Vec2{room.x1 - 0.1, room.y1 - 0.1}}) {
      EXPECT_EQ(LabelAt(result, corner), k);
    }
  }
  EXPECT_TRUE(result.places[corridor - 1].corridor);
  ASSERT_EQ(result.doors.size(), floor.doors.size());
  for (const testing::SyntheticDoor& truth : floor.doors) {
    double nearest = INFINITY;
    for (const Door& door : result.doors) nearest = std::min(nearest, Distance(door.center, truth.center));
    EXPECT_LT(nearest, 0.3) << "door at (" << truth.center.x << ", " << truth.center.y << ")";
  }
}

TEST(Gr2ToTest, RoomsCorridorAndDoorsOfAnOfficeFloor) {
  FloorSpec spec;
  spec.seed = 7;
  const SyntheticFloor floor = MakeOfficeFloor(spec);
  ExpectTruth(floor, SegmentFloor(floor));
}

TEST(Gr2ToTest, DoorsOfSeveralWidthsWideAndDoubleDoorsIncluded) {
  FloorSpec spec;
  spec.seed = 11;
  spec.rooms_above = 4;
  spec.rooms_below = 3;
  spec.door_widths = {0.8, 1.2, 1.6, 1.9};
  const SyntheticFloor floor = MakeOfficeFloor(spec);
  const Result result = SegmentFloor(floor);
  ExpectTruth(floor, result);
  for (const Door& door : result.doors) {
    EXPECT_GT(door.width, 0.6);
    EXPECT_LT(door.width, 2.2);
  }
}

TEST(Gr2ToTest, FurnitureSpeckleAndUnknownPatchesDoNotSplitRooms) {
  for (uint32_t seed : {3u, 5u, 8u}) {
    FloorSpec spec;
    spec.seed = seed;
    spec.furniture = true;
    spec.speckle = true;
    spec.unknown_border = true;
    const SyntheticFloor floor = MakeOfficeFloor(spec);
    SCOPED_TRACE(seed);
    ExpectTruth(floor, SegmentFloor(floor));
  }
}

TEST(Gr2ToTest, LabelsCarryPlacesOnFreeCellsOnly) {
  FloorSpec spec;
  spec.furniture = true;
  const SyntheticFloor floor = MakeOfficeFloor(spec);
  const Result result = SegmentFloor(floor, Wanted{false, false});
  ASSERT_EQ(result.labels.size(), floor.pixels.size());
  for (int r = 0; r < floor.pixels.rows; ++r) {
    for (int c = 0; c < floor.pixels.cols; ++c) {
      if (floor.pixels.at<uint8_t>(r, c) != 254) {
        ASSERT_EQ(result.labels.at<uint16_t>(r, c), 0) << "cell " << c << "," << r;
      }
    }
  }
  // Places are numbered 1..K and every label is one of them.
  double max_label = 0;
  cv::minMaxLoc(result.labels, nullptr, &max_label);
  EXPECT_EQ(static_cast<size_t>(max_label), result.places.size());
  for (size_t k = 0; k < result.places.size(); ++k) EXPECT_EQ(result.places[k].index, int(k) + 1);
}

// People give a room's size wall to wall: a table standing free in a room
// counts in its area, though its cells are not free.
TEST(Gr2ToTest, AreasCountTheFurnitureARoomEncloses) {
  FloorSpec spec;
  spec.seed = 5;
  spec.furniture = true;
  const SyntheticFloor floor = MakeOfficeFloor(spec);
  const Result result = SegmentFloor(floor, Wanted{false, false});
  const double cell_area = spec.resolution * spec.resolution;
  int rooms_with_tables = 0;
  for (const testing::Rect& room : floor.rooms) {
    const int k = LabelAt(result, room.Center());
    ASSERT_GT(k, 0);
    const Place& place = result.places[k - 1];
    double tables = 0;  // furniture at least 0.3 m from every wall
    for (const testing::Furniture& piece : floor.furniture) {
      const testing::Rect& f = piece.footprint;
      if (f.x0 > room.x0 + 0.3 && f.x1 < room.x1 - 0.3 && f.y0 > room.y0 + 0.3 &&
          f.y1 < room.y1 - 0.3) {
        tables += f.Area();
      }
    }
    if (tables > 0) ++rooms_with_tables;
    EXPECT_NEAR(place.area - place.cells * cell_area, tables, 0.2 * tables + 0.1)
        << "room at " << room.Center().x << ", " << room.Center().y;
  }
  EXPECT_GT(rooms_with_tables, 0) << "the floor has no table to test with";
}

TEST(Gr2ToTest, LabelsAndCentresLineUpWithOriginAndResolution) {
  FloorSpec spec;
  spec.seed = 21;
  spec.resolution = 0.1;
  spec.origin = {-12.5, 3.25};
  const SyntheticFloor floor = MakeOfficeFloor(spec);
  const Result result = SegmentFloor(floor);
  ExpectTruth(floor, result);
  for (const testing::Rect& room : floor.rooms) {
    const int k = LabelAt(result, room.Center());
    ASSERT_GT(k, 0);
    const Place& place = result.places[k - 1];
    EXPECT_NEAR(place.center.x, room.Center().x, 0.2);
    EXPECT_NEAR(place.center.y, room.Center().y, 0.2);
    EXPECT_NEAR(place.area, room.Area(), 0.15 * room.Area());
  }
  // y grows upwards: the rooms above the corridor have larger y and lie in
  // smaller image rows.
  const int above = LabelAt(result, floor.rooms.front().Center());
  const GridCell cell = result.frame.CellAt(floor.rooms.front().Center());
  EXPECT_LT(cell.row, result.frame.CellAt(floor.corridor.Center()).row);
  EXPECT_EQ(result.regions.at<uint16_t>(cell.row, cell.col), above);
}

TEST(Gr2ToTest, RealWallsWhereWallsAreAndVirtualOnesAcrossOpenings) {
  FloorSpec spec;
  spec.seed = 4;
  spec.rooms_above = 2;
  spec.rooms_below = 1;
  spec.door_widths = {0.9, 2.5};  // room 1 opens on the corridor, 2.5 m wide
  const SyntheticFloor floor = MakeOfficeFloor(spec);
  const Result result = SegmentFloor(floor);
  ExpectTruth(floor, result);
  auto walls_of = [&](int room) {
    const int k = LabelAt(result, floor.rooms[room].Center());
    return result.places[k - 1].walls;
  };
  // The room with a door: its walls away from the corridor are real.
  const testing::Rect& closed = floor.rooms[0];
  int real_far = 0;
  for (const WallSegment& wall : walls_of(0)) {
    ASSERT_EQ(walls_of(0).size(), 8u);
    const double mid_y = (wall.start.y + wall.end.y) / 2;
    if (mid_y > closed.y1 - 0.3 && wall.existence == 1) ++real_far;
  }
  EXPECT_GE(real_far, 1);
  // The open room: the polygon edge along the opening is virtual.
  const testing::Rect& open = floor.rooms[1];
  bool virtual_front = false;
  for (const WallSegment& wall : walls_of(1)) {
    const double mid_y = (wall.start.y + wall.end.y) / 2;
    const double mid_x = (wall.start.x + wall.end.x) / 2;
    if (mid_y < open.y0 + 0.4 && mid_x > open.x0 + 0.5 && mid_x < open.x1 - 0.5 &&
        wall.existence == 0) {
      virtual_front = true;
    }
  }
  EXPECT_TRUE(virtual_front);
  bool found_virtual_door = false;
  for (const Door& door : result.doors) found_virtual_door |= !door.real && door.width > 2.2;
  EXPECT_TRUE(found_virtual_door);
}

// A corridor crossing a wall line where four rooms have their doors at the
// crossing: the neck across the corridor there opens out only through the
// side doors, and the corridor stays one place.
TEST(Gr2ToTest, CorridorPastFacingDoorsAtAWallLineStaysOnePlace) {
  constexpr double kRes = 0.05;
  const int size = static_cast<int>(16 / kRes);
  OccupancyGrid grid;
  grid.frame = {size, size, kRes, 0, 0, 0};
  grid.cells = cv::Mat(size, size, CV_8U, cv::Scalar(kFree));
  auto px = [&](double metres) { return static_cast<int>(std::lround(metres / kRes)); };
  auto wall = [&](double x0, double y0, double x1, double y1) {
    grid.cells(cv::Rect(px(x0), px(y0), px(x1) - px(x0), px(y1) - px(y0))).setTo(kOccupied);
  };
  // Outer walls, 0.2 m.
  wall(0, 0, 16, 0.2);
  wall(0, 15.8, 16, 16);
  wall(0, 0, 0.2, 16);
  wall(15.8, 0, 16, 16);
  // The corridor runs from top to bottom between x 7.1 and 8.9; the wall
  // line at y 7.9 to 8.1 separates the rooms above from those below.
  wall(0.2, 7.9, 7.1, 8.1);
  wall(8.9, 7.9, 15.8, 8.1);
  // Corridor walls, with a 1.1 m door into each room next to the wall line.
  for (const double x : {6.95, 8.9}) {
    wall(x, 0.2, x + 0.15, 6.8);
    wall(x, 9.2, x + 0.15, 15.8);
  }
  const Result result = *Segment(grid, Defaults());
  auto label = [&](double x, double y) {
    return static_cast<int>(result.labels.at<uint16_t>(px(y), px(x)));
  };
  const int corridor = label(8, 2);
  ASSERT_GT(corridor, 0);
  EXPECT_EQ(label(8, 8), corridor);
  EXPECT_EQ(label(8, 14), corridor);
  std::set<int> rooms;
  for (const double x : {3.0, 12.0}) {
    for (const double y : {4.0, 12.0}) rooms.insert(label(x, y));
  }
  EXPECT_EQ(rooms.size(), 4u);
  EXPECT_EQ(rooms.count(corridor), 0u);
  EXPECT_EQ(result.places.size(), 5u);
}

TEST(Gr2ToTest, SameInputSameOutput) {
  FloorSpec spec;
  spec.seed = 13;
  spec.furniture = true;
  spec.speckle = true;
  const SyntheticFloor floor = MakeOfficeFloor(spec);
  const Result a = SegmentFloor(floor);
  const Result b = SegmentFloor(floor);
  EXPECT_EQ(cv::countNonZero(a.labels != b.labels), 0);
  ASSERT_EQ(a.places.size(), b.places.size());
  for (size_t k = 0; k < a.places.size(); ++k) {
    EXPECT_EQ(a.places[k].cells, b.places[k].cells);
    EXPECT_EQ(a.places[k].center.x, b.places[k].center.x);
  }
  ASSERT_EQ(a.doors.size(), b.doors.size());
  for (size_t d = 0; d < a.doors.size(); ++d) EXPECT_EQ(a.doors[d].center.x, b.doors[d].center.x);
  EXPECT_EQ(a.voronoi.nodes.size(), b.voronoi.nodes.size());
}

TEST(Gr2ToTest, VoronoiGraphCoversTheFloor) {
  const SyntheticFloor floor = MakeOfficeFloor(FloorSpec());
  const Result result = SegmentFloor(floor);
  ASSERT_FALSE(result.voronoi.nodes.empty());
  ASSERT_FALSE(result.voronoi.edges.empty());
  // A node in the corridor with the corridor's clearance.
  bool in_corridor = false;
  for (const VoronoiNode& node : result.voronoi.nodes) {
    if (node.position.y > floor.corridor.y0 && node.position.y < floor.corridor.y1 &&
        std::abs(node.clearance - floor.spec.corridor_width / 2) < 0.15) {
      in_corridor = true;
    }
  }
  EXPECT_TRUE(in_corridor);
}

TEST(Gr2ToTest, OctreeFloorLosesItsFurnitureAndKeepsItsRooms) {
  FloorSpec spec;
  spec.seed = 9;
  spec.resolution = 0.1;
  spec.origin = {2.0, -3.0};
  spec.furniture = true;
  const SyntheticFloor floor = MakeOfficeFloor(spec);
  for (bool binary : {true, false}) {
    SCOPED_TRACE(binary ? ".bt" : ".ot");
    GridmapSource source;
    source.data = floor.Octree(binary);
    auto decoded = DecodeGridmap(source, Defaults());
    ASSERT_TRUE(decoded.ok()) << decoded.status();
    EXPECT_NEAR(decoded->grid.frame.resolution, 0.1, 1e-9);
    // The furniture is below the band: its cells are free in 2D.
    for (const testing::Furniture& f : floor.furniture) {
      if (f.height > 1.0) continue;  // cabinets reach into the band
      const GridCell cell = decoded->grid.frame.CellAt(f.footprint.Center());
      ASSERT_TRUE(decoded->grid.frame.Contains(cell));
      EXPECT_EQ(decoded->grid.cells.at<uint8_t>(cell.row, cell.col), kFree);
    }
    auto result = Segment(decoded->grid, Defaults());
    ASSERT_TRUE(result.ok()) << result.status();
    ExpectTruth(floor, *result);
  }
}

TEST(Gr2ToTest, CompressionFollowsEquation41) {
  // Columns at 0.1 m, three cells deep in y so that none is isolated: a
  // wall (occupied through the band), a table (occupied up to 0.75 m, free
  // above), free space, and a column never observed.
  octomap::OcTree tree(0.1);
  for (int row = 0; row < 3; ++row) {
    const float y = 0.05f + 0.1f * row;
    for (int col = 0; col < 8; ++col) {
      const float x = 0.05f + 0.1f * col;
      if (col == 7) continue;  // unobserved
      for (int level = 0; level < 25; ++level) {
        const float z = 0.05f + 0.1f * level;
        const bool occupied = col < 2 || (col >= 3 && col < 5 && level <= 7);
        tree.updateNode(octomap::point3d(x, y, z), occupied);
      }
    }
  }
  tree.updateNode(octomap::point3d(0.75f, 0.05f, 2.45f), true);  // the x extent
  auto grid = CompressOctree(tree, Defaults());
  ASSERT_TRUE(grid.ok()) << grid.status();
  ASSERT_EQ(grid->cells.rows, 3);
  ASSERT_EQ(grid->cells.cols, 8);
  EXPECT_EQ(grid->cells.at<uint8_t>(1, 0), kOccupied);  // wall
  EXPECT_EQ(grid->cells.at<uint8_t>(1, 3), kFree);      // table: gone
  EXPECT_EQ(grid->cells.at<uint8_t>(1, 5), kFree);      // free
  EXPECT_EQ(grid->cells.at<uint8_t>(1, 7), kUnknown);   // never seen
  EXPECT_DOUBLE_EQ(grid->frame.origin_x, 0);
  EXPECT_DOUBLE_EQ(grid->frame.origin_y, 0);
}

// A walled room of `width` by `height` metres (0.05 m cells, 0.1 m walls)
// in unknown space, for placing unknown patches inside.
OccupancyGrid WalledRoom(double width, double height) {
  constexpr double kResolution = 0.05;
  const int cols = static_cast<int>(width / kResolution) + 8;
  const int rows = static_cast<int>(height / kResolution) + 8;
  OccupancyGrid grid;
  grid.frame = {cols, rows, kResolution, 0, 0, 0};
  grid.cells = cv::Mat(rows, cols, CV_8U, cv::Scalar(kUnknown));
  grid.cells(cv::Rect(2, 2, cols - 4, rows - 4)).setTo(kOccupied);
  grid.cells(cv::Rect(4, 4, cols - 8, rows - 8)).setTo(kFree);
  return grid;
}

// Metres to a cell rectangle of the grid above (walls start at 0.2 m).
cv::Rect CellsOf(double x, double y, double w, double h) {
  return cv::Rect(4 + static_cast<int>(x / 0.05), 4 + static_cast<int>(y / 0.05),
                  static_cast<int>(w / 0.05), static_cast<int>(h / 0.05));
}

// The 8 x 3 m walled room with `unknown` cells never seen, segmented.
Result SegmentRoomWithUnknown(const cv::Rect& unknown) {
  OccupancyGrid grid = WalledRoom(8, 3);
  grid.cells(unknown).setTo(kUnknown);
  auto result = Segment(grid, Defaults());
  EXPECT_TRUE(result.ok()) << result.status();
  return result.ok() ? *std::move(result) : Result();
}

TEST(Gr2ToTest, AnUnknownHoleAgainstAWallIsPartOfTheRoomAndNotAJamb) {
  // 8 x 3 m; from the bottom wall a 0.6 x 2.0 m patch the scan never saw
  // (behind a cabinet) leaves a 1 m gap: with the patch taken as wall, a
  // door-like neck would split the room in two.
  const cv::Rect hole = CellsOf(3.7, 1.0, 0.6, 2.0);
  const Result result = SegmentRoomWithUnknown(hole);
  ASSERT_EQ(result.places.size(), 1u);
  EXPECT_TRUE(result.doors.empty());
  // The hole shapes the place but is not one of its cells.
  EXPECT_EQ(cv::countNonZero(result.regions(hole)), 0);
  EXPECT_EQ(result.regions.at<uint16_t>(20, 20), 1);
}

TEST(Gr2ToTest, AWallDrawnInGreyStillSeparatesRooms) {
  // Some maps draw thin walls in mid grey (unknown): 0.15 m thick across
  // the room with a 0.9 m door, it stays a wall.
  const Result result = SegmentRoomWithUnknown(CellsOf(4.0, 0, 0.15, 2.1));
  EXPECT_EQ(result.places.size(), 2u);
  EXPECT_EQ(result.doors.size(), 1u);
}

TEST(Gr2ToTest, EmptyOrWallOnlyGridsAreRefused) {
  OccupancyGrid grid;
  EXPECT_EQ(Segment(grid, Defaults()).status().code(), absl::StatusCode::kInvalidArgument);
  grid.frame = {10, 10, 0.05, 0, 0, 0};
  grid.cells = cv::Mat(10, 10, CV_8U, cv::Scalar(kOccupied));
  auto result = Segment(grid, Defaults());
  EXPECT_EQ(result.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(result.status().message()), ::testing::HasSubstr("no free space"));
}

}  // namespace
}  // namespace hyselam::gr2to
