#include "server/map/side_view.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"

namespace hyselam::map {
namespace {

// A door this far behind the robot is still "the first" (the robot stands
// in its frame or just past it).
constexpr double kBehind = -0.5;

const char* OrdinalWord(int n) {
  static const char* kWords[] = {"first", "second", "third",   "fourth", "fifth",
                                 "sixth", "seventh", "eighth", "ninth",  "tenth"};
  return n >= 1 && n <= 10 ? kWords[n - 1] : nullptr;
}

}  // namespace

std::vector<SeenDoor> SideView(const MapSnapshot& snapshot, const v1::Pose2D& pose) {
  std::vector<SeenDoor> doors;
  const Vec2 robot{pose.x(), pose.y()};
  const v1::Place* here = snapshot.PlaceAt(robot);
  if (here == nullptr) return doors;
  const Vec2 heading{std::cos(pose.yaw()), std::sin(pose.yaw())};
  for (const auto& [id, connection] : snapshot.connections()) {
    std::string other;
    if (connection.place_a() == here->id()) other = connection.place_b();
    else if (connection.place_b() == here->id()) other = connection.place_a();
    if (other.empty() || other == here->id()) continue;
    const v1::Place* behind = snapshot.FindPlace(other);
    if (behind == nullptr || behind->kind() == v1::PLACE_KIND_VIRTUAL) continue;
    const Vec2 door{connection.door().center().x(), connection.door().center().y()};
    const double along = (door.x - robot.x) * heading.x + (door.y - robot.y) * heading.y;
    if (along < kBehind) continue;
    const Vec2 inward{behind->center().x() - door.x, behind->center().y() - door.y};
    const bool left = heading.x * inward.y - heading.y * inward.x > 0;
    SeenDoor seen;
    seen.place_id = other;
    seen.side = left ? v1::DIRECTION_LEFT : v1::DIRECTION_RIGHT;
    seen.along = along;
    doors.push_back(seen);
  }
  std::sort(doors.begin(), doors.end(), [](const SeenDoor& a, const SeenDoor& b) {
    return std::make_tuple(a.side, a.along, a.place_id) <
           std::make_tuple(b.side, b.along, b.place_id);
  });
  for (v1::Direction side : {v1::DIRECTION_LEFT, v1::DIRECTION_RIGHT}) {
    int count = 0;
    for (const SeenDoor& d : doors) count += d.side == side ? 1 : 0;
    int n = 0;
    for (SeenDoor& d : doors) {
      if (d.side != side) continue;
      d.order = ++n;
      d.order_from_end = n - count - 1;
    }
  }
  return doors;
}

std::string OrdinalInWords(int n) {
  if (const char* word = OrdinalWord(n)) return word;
  return absl::StrCat(n, "th");
}

std::string DoorWords(const SeenDoor& door, int doors_on_side) {
  const char* side = door.side == v1::DIRECTION_LEFT ? "left" : "right";
  if (doors_on_side == 1) return absl::StrCat("the only door on your ", side);
  if (door.order_from_end == -1 && door.order > 2) {
    return absl::StrCat("the last door on your ", side);
  }
  if (const char* word = OrdinalWord(door.order)) {
    return absl::StrCat("the ", word, " door on your ", side);
  }
  return absl::StrCat("door ", door.order, " on your ", side);
}

}  // namespace hyselam::map
