#include "tests/testing/synthetic_floor.h"

#include <octomap/OcTree.h>

#include <random>
#include <sstream>

#include "absl/strings/str_format.h"

namespace hyselam::testing {
namespace {

constexpr uint8_t kFreeValue = 254;
constexpr uint8_t kOccupiedValue = 0;
constexpr uint8_t kUnknownValue = 205;

bool Inside(const Rect& rect, Vec2 p) {
  return p.x >= rect.x0 && p.x < rect.x1 && p.y >= rect.y0 && p.y < rect.y1;
}

}  // namespace

SyntheticFloor MakeOfficeFloor(const FloorSpec& spec) {
  std::mt19937 random(spec.seed);
  auto uniform = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(random); };
  SyntheticFloor floor;
  floor.spec = spec;
  const double margin = 1.0, wall = spec.wall;

  // Room sizes first, then positions: rooms below the corridor, the
  // corridor, rooms above, left to right from x = margin + wall.
  std::vector<double> width_above, width_below, depth_above, depth_below;
  for (int i = 0; i < spec.rooms_above; ++i) {
    width_above.push_back(uniform(3.5, 5.5));
    depth_above.push_back(uniform(3.5, 5.5));
  }
  for (int i = 0; i < spec.rooms_below; ++i) {
    width_below.push_back(uniform(3.5, 5.5));
    depth_below.push_back(uniform(3.5, 5.5));
  }
  double length_above = 0, length_below = 0, deepest_below = 0, deepest_above = 0;
  for (int i = 0; i < spec.rooms_above; ++i) {
    length_above += width_above[i] + wall;
    deepest_above = std::max(deepest_above, depth_above[i]);
  }
  for (int i = 0; i < spec.rooms_below; ++i) {
    length_below += width_below[i] + wall;
    deepest_below = std::max(deepest_below, depth_below[i]);
  }
  const double x_start = spec.origin.x + margin + wall;
  const double length = std::max(length_above, length_below) - wall;
  const double corridor_y0 = spec.origin.y + margin + wall + deepest_below + wall;
  floor.corridor = {x_start, corridor_y0, x_start + length, corridor_y0 + spec.corridor_width};
  const double x_end = x_start + length + wall + margin;
  const double y_end = floor.corridor.y1 + wall + deepest_above + wall + margin;

  double x = x_start;
  for (int i = 0; i < spec.rooms_above; ++i) {
    floor.rooms.push_back({x, floor.corridor.y1 + wall, x + width_above[i],
                           floor.corridor.y1 + wall + depth_above[i]});
    floor.room_above.push_back(true);
    x += width_above[i] + wall;
  }
  x = x_start;
  for (int i = 0; i < spec.rooms_below; ++i) {
    floor.rooms.push_back({x, floor.corridor.y0 - wall - depth_below[i], x + width_below[i],
                           floor.corridor.y0 - wall});
    floor.room_above.push_back(false);
    x += width_below[i] + wall;
  }

  // Doors in the walls between the rooms and the corridor.
  std::vector<Rect> holes;
  for (size_t i = 0; i < floor.rooms.size(); ++i) {
    const Rect& room = floor.rooms[i];
    double width = spec.door_widths[i % spec.door_widths.size()];
    const bool opening = width <= 0;
    if (opening) width = room.x1 - room.x0 - 0.6;
    const double centre_x = opening ? room.Center().x
                                    : uniform(room.x0 + 0.4 + width / 2, room.x1 - 0.4 - width / 2);
    const double wall_y0 = floor.room_above[i] ? floor.corridor.y1 : room.y1;
    holes.push_back({centre_x - width / 2, wall_y0 - 0.01, centre_x + width / 2, wall_y0 + wall + 0.01});
    floor.doors.push_back({{centre_x, wall_y0 + wall / 2}, width, static_cast<int>(i), opening});
  }

  // Furniture: a table standing free in each room, and a cabinet against
  // the wall across from the door.
  if (spec.furniture) {
    for (size_t i = 0; i < floor.rooms.size(); ++i) {
      const Rect& room = floor.rooms[i];
      const Vec2 c = room.Center();
      const double tw = uniform(1.2, 1.8), td = uniform(0.7, 0.9);
      floor.furniture.push_back({{c.x - tw / 2, c.y - td / 2, c.x + tw / 2, c.y + td / 2}, 0.75});
      const double cw = uniform(1.0, 1.5), cd = uniform(0.4, 0.6);
      const double cx = uniform(room.x0 + 0.2, room.x1 - 0.2 - cw);
      const Rect cabinet = floor.room_above[i] ? Rect{cx, room.y1 - cd, cx + cw, room.y1}
                                               : Rect{cx, room.y0, cx + cw, room.y0 + cd};
      floor.furniture.push_back({cabinet, 1.2});
    }
  }

  const double res = spec.resolution;
  floor.frame.resolution = res;
  floor.frame.origin_x = spec.origin.x;
  floor.frame.origin_y = spec.origin.y;
  floor.frame.width = static_cast<int>(std::ceil((x_end - spec.origin.x) / res));
  floor.frame.height = static_cast<int>(std::ceil((y_end - spec.origin.y) / res));
  const Rect building{spec.origin.x + margin, spec.origin.y + margin, x_end - margin, y_end - margin};
  floor.pixels = cv::Mat(floor.frame.height, floor.frame.width, CV_8U, cv::Scalar(kUnknownValue));
  floor.walls = cv::Mat(floor.frame.height, floor.frame.width, CV_8U, cv::Scalar(0));
  for (int r = 0; r < floor.frame.height; ++r) {
    for (int c = 0; c < floor.frame.width; ++c) {
      const Vec2 p = floor.frame.CellCenter({c, r});
      if (!Inside(building, p)) continue;
      bool free = Inside(floor.corridor, p);
      for (const Rect& room : floor.rooms) free |= Inside(room, p);
      for (const Rect& hole : holes) free |= Inside(hole, p);
      floor.pixels.at<uint8_t>(r, c) = free ? kFreeValue : kOccupiedValue;
      floor.walls.at<uint8_t>(r, c) = free ? 0 : 255;
      if (free) {
        for (const Furniture& f : floor.furniture) {
          if (Inside(f.footprint, p)) floor.pixels.at<uint8_t>(r, c) = kOccupiedValue;
        }
      }
    }
  }
  if (spec.speckle) {
    // Isolated occupied cells in free space, and free ones in the unknown.
    std::uniform_int_distribution<int> col(0, floor.frame.width - 1), row(0, floor.frame.height - 1);
    for (int placed = 0, tries = 0; placed < 60 && tries < 100000; ++tries) {
      const int r = row(random), c = col(random);
      if (floor.pixels.at<uint8_t>(r, c) == kFreeValue) {
        floor.pixels.at<uint8_t>(r, c) = kOccupiedValue;
        ++placed;
      }
    }
    for (int placed = 0, tries = 0; placed < 30 && tries < 100000; ++tries) {
      const int r = row(random), c = col(random);
      if (floor.pixels.at<uint8_t>(r, c) == kUnknownValue) {
        floor.pixels.at<uint8_t>(r, c) = kFreeValue;
        ++placed;
      }
    }
  }
  if (spec.unknown_border) {
    // Unobserved patches against the outer walls, as a SLAM run leaves.
    for (const Rect& room : floor.rooms) {
      const double y = room.y0 > floor.corridor.y1 ? room.y1 - 0.25 : room.y0;
      const double x0 = uniform(room.x0, room.x1 - 1.0);
      for (int r = 0; r < floor.frame.height; ++r) {
        for (int c = 0; c < floor.frame.width; ++c) {
          const Vec2 p = floor.frame.CellCenter({c, r});
          if (p.x >= x0 && p.x < x0 + 0.8 && p.y >= y && p.y < y + 0.25 &&
              floor.pixels.at<uint8_t>(r, c) == kFreeValue) {
            floor.pixels.at<uint8_t>(r, c) = kUnknownValue;
          }
        }
      }
    }
  }
  return floor;
}

std::string SyntheticFloor::Pgm() const {
  std::string out = absl::StrFormat("P5\n%d %d\n255\n", pixels.cols, pixels.rows);
  for (int r = 0; r < pixels.rows; ++r) {
    out.append(reinterpret_cast<const char*>(pixels.ptr<uint8_t>(r)), pixels.cols);
  }
  return out;
}

std::string SyntheticFloor::Yaml(const std::string& image_name) const {
  return absl::StrFormat(
      "image: %s\nresolution: %.4f\norigin: [%.4f, %.4f, 0.0]\nnegate: 0\n"
      "occupied_thresh: 0.65\nfree_thresh: 0.196\n",
      image_name, frame.resolution, frame.origin_x, frame.origin_y);
}

cv::Mat SyntheticFloor::FreeWithoutFurniture() const { return walls == 0; }

std::string SyntheticFloor::Octree(bool binary) const {
  const double res = frame.resolution;
  octomap::OcTree tree(res);
  const int levels = static_cast<int>(std::lround(2.6 / res));
  for (int r = 0; r < frame.height; ++r) {
    for (int c = 0; c < frame.width; ++c) {
      const uint8_t value = pixels.at<uint8_t>(r, c);
      const bool wall = walls.at<uint8_t>(r, c) != 0;
      if (value == kUnknownValue && !wall) continue;  // never observed
      const Vec2 p = frame.CellCenter({c, r});
      double furniture_height = 0;
      for (const Furniture& f : furniture) {
        if (p.x >= f.footprint.x0 && p.x < f.footprint.x1 && p.y >= f.footprint.y0 &&
            p.y < f.footprint.y1) {
          furniture_height = std::max(furniture_height, f.height);
        }
      }
      for (int level = 0; level <= levels; ++level) {
        const double z = (level + 0.5) * res;
        const bool occupied = wall || level == levels || z <= furniture_height;
        tree.updateNode(octomap::point3d(p.x, p.y, z), occupied, true);
      }
    }
  }
  tree.updateInnerOccupancy();
  std::ostringstream out(std::ios::binary);
  if (binary) tree.writeBinary(out);
  else tree.write(out);
  return out.str();
}

}  // namespace hyselam::testing
