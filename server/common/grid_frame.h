// The frame of a 2D grid in the map frame, as ROS map_server defines it: the
// origin is the pose of the lower-left cell's corner, image row 0 is the top
// row of the map, x grows with the column and y with the row from the bottom.
#ifndef HYSELAM_SERVER_COMMON_GRID_FRAME_H_
#define HYSELAM_SERVER_COMMON_GRID_FRAME_H_

#include <cmath>

#include "server/common/geometry.h"

namespace hyselam {

struct GridCell {
  int col = 0;
  // Image row: 0 is the top of the map.
  int row = 0;
};

struct GridFrame {
  int width = 0;
  int height = 0;
  double resolution = 0.05;
  double origin_x = 0;
  double origin_y = 0;
  double origin_yaw = 0;

  // The centre of a cell in the map frame.
  Vec2 CellCenter(GridCell cell) const { return CellPoint(cell.col + 0.5, cell.row + 0.5); }

  // A point given in (fractional) column and image-row units: (0, 0) is the
  // top-left corner of the image.
  Vec2 CellPoint(double col, double row) const {
    const double lx = col * resolution;
    const double ly = (height - row) * resolution;
    const double c = std::cos(origin_yaw), s = std::sin(origin_yaw);
    return {origin_x + c * lx - s * ly, origin_y + s * lx + c * ly};
  }

  // The cell containing a point (it may lie outside the grid).
  GridCell CellAt(Vec2 p) const {
    const double dx = p.x - origin_x, dy = p.y - origin_y;
    const double c = std::cos(origin_yaw), s = std::sin(origin_yaw);
    const double lx = c * dx + s * dy, ly = -s * dx + c * dy;
    const double fc = std::floor(lx / resolution), fr = std::floor(ly / resolution);
    // Far away or not finite: a cell that is outside every grid.
    if (!(std::abs(fc) < 1e9 && std::abs(fr) < 1e9)) return {-1, -1};
    const int col = static_cast<int>(fc);
    const int row_from_bottom = static_cast<int>(fr);
    return {col, height - 1 - row_from_bottom};
  }

  bool Contains(GridCell cell) const {
    return cell.col >= 0 && cell.row >= 0 && cell.col < width && cell.row < height;
  }
};

}  // namespace hyselam

#endif  // HYSELAM_SERVER_COMMON_GRID_FRAME_H_
