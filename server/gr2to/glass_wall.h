// The glass-wall detector (thesis section 3.2.3, PlaceMan): a laser sees
// through glass, so a glass wall leaves a gap in the gridmap where the place
// seems to open onto the next one. Told "you have a glass wall in front of
// you", the robot looks along that bearing for the edge of its place, then
// along the edge, both ways, for the corners that bound the gap: the wall
// runs between them.
#ifndef HYSELAM_SERVER_GR2TO_GLASS_WALL_H_
#define HYSELAM_SERVER_GR2TO_GLASS_WALL_H_

#include <functional>

#include "absl/status/statusor.h"
#include "server/common/geometry.h"
#include "server/gr2to/gridmap_io.h"

namespace hyselam::gr2to {

struct GlassWall {
  Vec2 start;  // the two corners
  Vec2 end;
  Vec2 center;
  Vec2 normal;  // unit, pointing back at the robot
  double length = 0;
};

// `in_place` says whether a cell belongs to the robot's place. Searches up
// to `max_range` metres along `bearing` (map frame, radians) and up to
// `max_range` along the edge. NOT_FOUND (saying what was missing) when no
// edge or no corner is found.
absl::StatusOr<GlassWall> FindGlassWall(const OccupancyGrid& grid,
                                        const std::function<bool(GridCell)>& in_place,
                                        Vec2 robot, double bearing, double max_range = 10);

}  // namespace hyselam::gr2to

#endif  // HYSELAM_SERVER_GR2TO_GLASS_WALL_H_
