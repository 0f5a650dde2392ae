// Descriptions of synthetic floors, as people give them to a robot standing
// in the corridor: the rooms on each side in order, an alias, a size and an
// object, in one of several phrasings (some from the thesis, some not). The
// generator knows which name belongs to which room.
#ifndef HYSELAM_TESTS_TESTING_SYNTHETIC_DESCRIPTION_H_
#define HYSELAM_TESTS_TESTING_SYNTHETIC_DESCRIPTION_H_

#include <cstdint>
#include <string>
#include <vector>

#include "tests/testing/synthetic_floor.h"

namespace hyselam::testing {

struct DescribedRoom {
  std::string name;
  std::string alias;  // empty when none was given
  Vec2 center;
};

struct FloorDescription {
  std::string text;
  // The robot's pose while it hears the text: in the corridor, near one
  // end, looking along it (+x, or -x when `reversed`).
  double x = 0, y = 0, yaw = 0;
  bool reversed = false;
  std::vector<DescribedRoom> rooms;  // the floor's rooms, in its order
  std::string corridor_name;         // "corridor" or "hallway"
  std::string object;                // "pen"
  std::string object_room;           // the room's name
};

// How many phrasings DescribeFloor knows.
int DescriptionStyles();

// REQUIRES: 0 <= style < DescriptionStyles(); at most 8 rooms.
FloorDescription DescribeFloor(const SyntheticFloor& floor, uint32_t seed, int style,
                               bool reversed);

}  // namespace hyselam::testing

#endif  // HYSELAM_TESTS_TESTING_SYNTHETIC_DESCRIPTION_H_
