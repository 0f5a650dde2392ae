#include "server/gr2to/glass_wall.h"

#include <cmath>

namespace hyselam::gr2to {
namespace {

// Half the depth of the band searched across the edge: walls drawn a few
// cells thick, or slightly off the ray's end point, still count.
constexpr double kBandHalfDepth = 0.4;
constexpr double kMinLength = 0.3;

uint8_t CellValue(const OccupancyGrid& grid, Vec2 p) {
  const GridCell cell = grid.frame.CellAt(p);
  if (!grid.frame.Contains(cell)) return kUnknown;
  return grid.cells.at<uint8_t>(cell.row, cell.col);
}

// True when some cell of the band across the edge at `p` is occupied.
bool OccupiedAcross(const OccupancyGrid& grid, Vec2 p, Vec2 along_ray) {
  const double step = grid.frame.resolution / 2;
  for (double u = -kBandHalfDepth; u <= kBandHalfDepth; u += step) {
    if (CellValue(grid, p + u * along_ray) == kOccupied) return true;
  }
  return false;
}

}  // namespace

absl::StatusOr<GlassWall> FindGlassWall(const OccupancyGrid& grid,
                                        const std::function<bool(GridCell)>& in_place,
                                        Vec2 robot, double bearing, double max_range) {
  const Vec2 d{std::cos(bearing), std::sin(bearing)};
  const Vec2 n{-d.y, d.x};
  const double step = grid.frame.resolution / 2;

  // The edge of the place along the bearing.
  bool found = false;
  Vec2 edge;
  for (double t = 0; t <= max_range; t += step) {
    const Vec2 p = robot + t * d;
    const GridCell cell = grid.frame.CellAt(p);
    if (!grid.frame.Contains(cell) || !in_place(cell) ||
        grid.cells.at<uint8_t>(cell.row, cell.col) != kFree) {
      edge = p;
      found = true;
      break;
    }
  }
  if (!found) {
    return absl::NotFoundError("I found no edge of this place in that direction");
  }

  // Along the edge, both ways, to where it changes: a gap (the glass the
  // laser saw through) ends at wall corners; a wall the map already has ends
  // where it opens.
  const bool edge_is_wall = OccupiedAcross(grid, edge, d);
  Vec2 corners[2];
  for (int side = 0; side < 2; ++side) {
    const Vec2 dir = side == 0 ? n : -1.0 * n;
    bool reached = false;
    for (double s = step; s <= max_range; s += step) {
      const Vec2 p = edge + s * dir;
      if (OccupiedAcross(grid, p, d) != edge_is_wall) {
        corners[side] = edge_is_wall ? edge + (s - step) * dir : p;
        reached = true;
        break;
      }
    }
    if (!reached) {
      return absl::NotFoundError("I found no corner bounding that side of the place");
    }
  }
  GlassWall wall;
  wall.start = corners[0];
  wall.end = corners[1];
  wall.center = 0.5 * (corners[0] + corners[1]);
  wall.normal = -1.0 * d;
  wall.length = Distance(corners[0], corners[1]);
  if (wall.length < kMinLength) {
    return absl::NotFoundError("the opening in that direction is too narrow for a wall");
  }
  return wall;
}

}  // namespace hyselam::gr2to
