// Writes the example floor of the README: a gridmap (floor.yaml +
// floor.png, as ROS map_server saves them), a description of it in
// English (description.txt) and where the robot stands (robot.txt: x y
// yaw). Made with the tests' floor generator, so the example is a floor
// the project itself can draw, not someone's real building.
//
//   make_example_floor DIR

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "tests/testing/synthetic_floor.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_example_floor DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  hyselam::testing::FloorSpec spec;
  spec.seed = 7;
  spec.rooms_above = 3;  // on the robot's left
  spec.rooms_below = 2;  // on its right
  spec.corridor_width = 2.0;
  spec.furniture = true;
  const hyselam::testing::SyntheticFloor floor = hyselam::testing::MakeOfficeFloor(spec);
  if (!cv::imwrite(dir + "/floor.png", floor.pixels)) {
    std::fprintf(stderr, "cannot write %s/floor.png\n", dir.c_str());
    return 1;
  }
  std::ofstream(dir + "/floor.yaml") << floor.Yaml("floor.png");
  // The robot at the corridor's west end, facing along it (+x).
  const double x = floor.corridor.x0 + 1.0, y = floor.corridor.Center().y;
  std::ofstream(dir + "/robot.txt") << x << " " << y << " 0\n";
  std::ofstream(dir + "/description.txt")
      << "Robot, you are in the corridor. On your left you have the kitchen, then the lab, "
         "and the last door on the left is room 3.12. On your right there are two rooms: "
         "first the meeting room, then Dr. Silva's office. Room 3.12 is also known as the "
         "library. In the kitchen there is a red mug on the table.\n";
  std::printf("wrote %s/floor.yaml, floor.png, robot.txt (%.2f %.2f 0), description.txt\n",
              dir.c_str(), x, y);
  return 0;
}
