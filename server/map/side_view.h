// The doors of the place a robot stands in, as a person beside it sees
// them: on its left or right, counted from the robot along its heading
// ("the second door on your left") and from the far end ("the last one").
// The dialogue asks about these doors; TopoMerg ranks them the same way.
#ifndef HYSELAM_SERVER_MAP_SIDE_VIEW_H_
#define HYSELAM_SERVER_MAP_SIDE_VIEW_H_

#include <string>
#include <vector>

#include "hyselam/v1/language.pb.h"
#include "server/map/map_snapshot.h"

namespace hyselam::map {

struct SeenDoor {
  std::string place_id;  // the place behind the door
  v1::Direction side = v1::DIRECTION_UNSPECIFIED;  // LEFT or RIGHT
  int order = 0;           // 1 for the nearest on its side
  int order_from_end = 0;  // -1 for the farthest on its side
  double along = 0;        // metres from the robot along its heading
};

// The doors ahead of the robot (a door just behind it, within half a metre,
// counts), left and right, each side in order. Empty when the pose is in no
// place of the map.
std::vector<SeenDoor> SideView(const MapSnapshot& snapshot, const v1::Pose2D& pose);

// "first", "second", ... "tenth", then "11th".
std::string OrdinalInWords(int n);

// "the second door on your left", "the last door on your right".
std::string DoorWords(const SeenDoor& door, int doors_on_side);

}  // namespace hyselam::map

#endif  // HYSELAM_SERVER_MAP_SIDE_VIEW_H_
