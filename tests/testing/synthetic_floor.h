// Synthetic office floors for tests: a corridor along x with rooms on both
// sides, doors of chosen widths, optional furniture, speckle and unknown
// borders, as a ROS map (PGM + YAML) and as a 3D OctoMap. The generator
// knows the truth: rooms, doors and the corridor, in the map frame.
#ifndef HYSELAM_TESTS_TESTING_SYNTHETIC_FLOOR_H_
#define HYSELAM_TESTS_TESTING_SYNTHETIC_FLOOR_H_

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "server/common/geometry.h"
#include "server/common/grid_frame.h"

namespace hyselam::testing {

struct Rect {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // metres, map frame
  Vec2 Center() const { return {(x0 + x1) / 2, (y0 + y1) / 2}; }
  double Area() const { return (x1 - x0) * (y1 - y0); }
};

struct FloorSpec {
  uint32_t seed = 1;
  double resolution = 0.05;
  Vec2 origin{0, 0};
  int rooms_above = 3;  // +y of the corridor: the left of a robot facing +x
  int rooms_below = 2;
  double corridor_width = 2.0;
  double wall = 0.15;
  // Door widths, cycled over the rooms; a width of 0 means an opening as
  // wide as the room minus 0.3 m on each side.
  std::vector<double> door_widths = {0.9};
  bool furniture = false;  // tables standing free, cabinets against walls
  bool speckle = false;    // isolated noise cells
  bool unknown_border = false;
};

struct SyntheticDoor {
  Vec2 center;
  double width = 0;
  int room = 0;  // index into rooms
  bool opening = false;
};

struct Furniture {
  Rect footprint;
  double height = 0.75;  // metres
};

struct SyntheticFloor {
  FloorSpec spec;
  GridFrame frame;
  // Map_server values: 254 free, 0 occupied, 205 unknown. Row 0 is the top.
  cv::Mat pixels;
  Rect corridor;
  std::vector<Rect> rooms;
  std::vector<bool> room_above;
  std::vector<SyntheticDoor> doors;
  std::vector<Furniture> furniture;
  // Wall cells (no furniture), for building a 3D version.
  cv::Mat walls;

  std::string Pgm() const;
  std::string Yaml(const std::string& image_name) const;
  // A 3D OctoMap of the floor: walls from the floor to 2.5 m, furniture up
  // to its height, a ceiling at 2.6 m and free space in between; the
  // octree's resolution is the grid's. `binary` for .bt, else .ot.
  std::string Octree(bool binary) const;
  // The free cells of the walls-only map, as the generator drew them.
  cv::Mat FreeWithoutFurniture() const;
};

SyntheticFloor MakeOfficeFloor(const FloorSpec& spec);

}  // namespace hyselam::testing

#endif  // HYSELAM_TESTS_TESTING_SYNTHETIC_FLOOR_H_
