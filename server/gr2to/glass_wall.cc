#include "server/gr2to/glass_wall.h"

#include <cmath>
#include <optional>
#include <utility>
#include <vector>

#include "server/common/status_macros.h"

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

namespace {

struct Across {
  double extent = 0;  // free width across the ray
  Vec2 left, right;   // where it ends on each side
};

// The free width across the ray at `p`: to the first occupied or unknown
// cell on each side, up to `reach`.
Across MeasureAcross(const OccupancyGrid& grid, Vec2 p, Vec2 n, double reach) {
  const double step = grid.frame.resolution / 2;
  Across across;
  double sides[2] = {reach, reach};
  for (int side = 0; side < 2; ++side) {
    const Vec2 dir = side == 0 ? n : -1.0 * n;
    for (double s = step; s <= reach; s += step) {
      if (CellValue(grid, p + s * dir) != kFree) {
        sides[side] = s;
        break;
      }
    }
  }
  across.extent = sides[0] + sides[1];
  across.left = p + sides[0] * n;
  across.right = p - sides[1] * n;
  return across;
}

// Corners along the edge at `edge`, both ways: a gap (the glass the laser
// saw through) ends at wall corners; a wall the map already has ends where
// it opens.
absl::StatusOr<std::pair<Vec2, Vec2>> CornersAlongEdge(const OccupancyGrid& grid, Vec2 edge,
                                                       Vec2 d, Vec2 n, double max_range) {
  const double step = grid.frame.resolution / 2;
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
  return std::make_pair(corners[0], corners[1]);
}

// The wall between two corners, facing back along the ray `d`.
absl::StatusOr<GlassWall> WallBetween(Vec2 a, Vec2 b, Vec2 d) {
  GlassWall wall;
  wall.start = a;
  wall.end = b;
  wall.center = 0.5 * (a + b);
  wall.normal = -1.0 * d;
  wall.length = Distance(a, b);
  if (wall.length < kMinLength) {
    return absl::NotFoundError("the opening in that direction is too narrow for a wall");
  }
  return wall;
}

}  // namespace

absl::StatusOr<GlassWall> FindGlassWall(const OccupancyGrid& grid,
                                        const std::function<bool(GridCell)>& in_place,
                                        Vec2 robot, double bearing, double max_range) {
  const Vec2 d{std::cos(bearing), std::sin(bearing)};
  const Vec2 n{-d.y, d.x};
  const double step = grid.frame.resolution / 2;
  // A jump in the free width across the ray: the side walls end there.
  constexpr double kJumpRatio = 1.3, kJumpMetres = 0.5, kLookBack = 0.6, kSideGrowth = 0.2;

  // Walk the ray: it leaves the place (a door Gr2To found), hits a wall, or
  // runs out of the place's walls where the width across it jumps (a gap
  // Gr2To took for part of the place).
  std::vector<std::pair<double, Across>> widths;
  std::optional<Vec2> edge;
  for (double t = 0; t <= max_range; t += step) {
    const Vec2 p = robot + t * d;
    const GridCell cell = grid.frame.CellAt(p);
    if (!grid.frame.Contains(cell) || !in_place(cell) ||
        grid.cells.at<uint8_t>(cell.row, cell.col) != kFree) {
      edge = p;
      break;
    }
    const Across across = MeasureAcross(grid, p, n, max_range);
    if (!widths.empty() && t > kLookBack) {
      const Across& last = widths.back().second;
      const double before = last.extent;
      // Both sides open up: a door in a side wall opens only one.
      const bool both_sides = Distance(across.left, p) > Distance(last.left, p) + kSideGrowth &&
                              Distance(across.right, p) > Distance(last.right, p) + kSideGrowth;
      if (across.extent > kJumpRatio * before && across.extent - before > kJumpMetres &&
          both_sides) {
        // The gap is the narrowest width just before the jump: the jambs.
        const Across* narrowest = nullptr;
        for (auto it = widths.rbegin(); it != widths.rend() && t - it->first <= kLookBack; ++it) {
          if (narrowest == nullptr || it->second.extent < narrowest->extent) {
            narrowest = &it->second;
          }
        }
        return WallBetween(narrowest->left, narrowest->right, d);
      }
    }
    widths.push_back({t, across});
  }
  if (!edge.has_value()) {
    return absl::NotFoundError("I found no edge of this place in that direction");
  }
  ASSIGN_OR_RETURN(auto corners, CornersAlongEdge(grid, *edge, d, n, max_range));
  return WallBetween(corners.first, corners.second, d);
}

}  // namespace hyselam::gr2to
