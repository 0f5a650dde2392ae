#include "tests/testing/synthetic_views.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>

#include "absl/strings/str_cat.h"

namespace hyselam::testing {
namespace {

constexpr double kCeilingHeight = 2.5;
constexpr double kPersonRadius = 0.22;
constexpr double kPersonHeight = 1.7;
constexpr double kHeadRadius = 0.11;
constexpr double kPi = 3.14159265358979323846;

uint32_t Hash(int32_t x, int32_t y, uint32_t seed) {
  uint32_t h = seed * 0x9E3779B1u ^ static_cast<uint32_t>(x) * 0x85EBCA77u ^
               static_cast<uint32_t>(y) * 0xC2B2AE3Du;
  h ^= h >> 15;
  h *= 0x2C1B3C6Du;
  h ^= h >> 12;
  h *= 0x297A2D39u;
  h ^= h >> 15;
  return h;
}

double Hash01(int32_t x, int32_t y, uint32_t seed) {
  return Hash(x, y, seed) / 4294967296.0;
}

// Smooth value noise in [0, 1] with unit cells.
double ValueNoise(double x, double y, uint32_t seed) {
  const double fx = std::floor(x), fy = std::floor(y);
  const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
  const double tx = x - fx, ty = y - fy;
  const double sx = tx * tx * (3 - 2 * tx), sy = ty * ty * (3 - 2 * ty);
  const double a = Hash01(ix, iy, seed), b = Hash01(ix + 1, iy, seed);
  const double c = Hash01(ix, iy + 1, seed), d = Hash01(ix + 1, iy + 1, seed);
  const double top = a + (b - a) * sx, bottom = c + (d - c) * sx;
  return top + (bottom - top) * sy;
}

double Frac(double v) { return v - std::floor(v); }

// sRGB bytes to linear RGB.
cv::Vec3f Linear(int r, int g, int b) {
  auto decode = [](int v) {
    return static_cast<float>(std::pow(v / 255.0, 2.2));
  };
  return {decode(r), decode(g), decode(b)};
}

cv::Vec3f Mix(const cv::Vec3f& a, const cv::Vec3f& b, double t) {
  const float f = static_cast<float>(t);
  return a * (1 - f) + b * f;
}

cv::Vec3f LinearFromHsv(double hue_degrees, double s, double v) {
  const double c = v * s;
  const double h = std::fmod(hue_degrees, 360.0) / 60.0;
  const double x = c * (1 - std::abs(std::fmod(h, 2.0) - 1));
  double r = 0, g = 0, b = 0;
  if (h < 1) r = c, g = x;
  else if (h < 2) r = x, g = c;
  else if (h < 3) g = c, b = x;
  else if (h < 4) g = x, b = c;
  else if (h < 5) r = x, b = c;
  else r = c, b = x;
  const double m = v - c;
  return Linear(static_cast<int>((r + m) * 255), static_cast<int>((g + m) * 255),
                static_cast<int>((b + m) * 255));
}

// Planck's law at a red, a green and a blue wavelength, relative to a
// 6500 K light and to green: the per-channel gain of a light of `kelvin`.
cv::Vec3f LightGains(double kelvin) {
  constexpr double kC2 = 1.4388e-2;  // metre kelvin
  const double wavelengths[3] = {600e-9, 550e-9, 450e-9};
  double gains[3];
  for (int c = 0; c < 3; ++c) {
    const double x = kC2 / wavelengths[c];
    gains[c] = std::expm1(x / 6500.0) / std::expm1(x / kelvin);
  }
  return {static_cast<float>(gains[0] / gains[1]), 1.0f,
          static_cast<float>(gains[2] / gains[1])};
}

}  // namespace

Lighting TrainingLight() { return {1.0, 6500}; }
Lighting TestLight() { return {0.55, 3800}; }

namespace {

// The colours of one palette, each shared by a pair of rooms: wall, wall
// accent, floor, floor accent, and two furniture colours.
const std::vector<std::array<cv::Vec3f, 6>>& Palettes() {
  static const std::vector<std::array<cv::Vec3f, 6>> palettes = {
      // Cream walls, slate floor, brown and charcoal furniture.
      {Linear(205, 185, 125), Linear(160, 140, 88), Linear(92, 112, 142),
       Linear(62, 78, 104), Linear(122, 80, 50), Linear(52, 52, 58)},
      // Green walls, brown floor, white and blue furniture.
      {Linear(140, 188, 130), Linear(96, 138, 90), Linear(152, 102, 66),
       Linear(106, 70, 42), Linear(205, 205, 210), Linear(60, 92, 152)},
      // Blue walls, terracotta floor, grey and beech furniture.
      {Linear(132, 162, 204), Linear(88, 112, 152), Linear(172, 88, 72),
       Linear(122, 58, 46), Linear(92, 92, 98), Linear(182, 152, 92)},
      // The corridor: grey walls, dark floor.
      {Linear(192, 192, 186), Linear(122, 122, 128), Linear(72, 72, 78),
       Linear(150, 150, 150), Linear(170, 40, 40), Linear(60, 60, 60)},
  };
  return palettes;
}

}  // namespace

SyntheticScene::SyntheticScene(const SyntheticFloor& floor,
                               const SceneOptions& options)
    : floor_(floor), options_(options) {
  places_.push_back(floor.corridor);
  openings_.push_back({});
  looks_.push_back({3, 3});
  for (size_t i = 0; i < floor.rooms.size(); ++i) {
    places_.push_back(floor.rooms[i]);
    const int pair = static_cast<int>(i / 2);
    looks_.push_back({pair % 3, (pair + static_cast<int>(i % 2)) % 3});
    openings_.push_back({});
  }
  for (const SyntheticDoor& door : floor.doors) {
    const Rect& room = floor.rooms[door.room];
    const bool above = floor.room_above[door.room];
    const double wall_y0 = above ? floor.corridor.y1 : room.y1;
    // As MakeOfficeFloor cuts it.
    openings_[1 + door.room] = {door.center.x - door.width / 2, wall_y0 - 0.01,
                                door.center.x + door.width / 2,
                                wall_y0 + floor.spec.wall + 0.01};
    doors_.push_back({0, 1 + door.room, door.center});
  }

  const GridFrame& frame = floor.frame;
  labels_ = cv::Mat(frame.height, frame.width, CV_16S, cv::Scalar(-1));
  for (int r = 0; r < frame.height; ++r) {
    for (int c = 0; c < frame.width; ++c) {
      if (floor.walls.at<uint8_t>(r, c) != 0) continue;
      const Vec2 p = frame.CellCenter({c, r});
      int16_t label = -1;
      for (size_t k = 0; k < places_.size(); ++k) {
        auto inside = [&](const Rect& rect) {
          return p.x >= rect.x0 && p.x < rect.x1 && p.y >= rect.y0 &&
                 p.y < rect.y1;
        };
        if (inside(places_[k]) || (k > 0 && inside(openings_[k]))) {
          label = static_cast<int16_t>(k);
          if (k > 0) break;  // rooms win over the corridor at openings
        }
      }
      labels_.at<int16_t>(r, c) = label;
    }
  }

  // Furniture per room: a tall cabinet on the back wall, a low one on a side
  // wall, a table with two chairs; nothing in front of the door.
  std::mt19937 random(options.seed);
  auto uniform = [&](double a, double b) {
    return std::uniform_real_distribution<double>(a, b)(random);
  };
  for (size_t i = 0; i < floor.rooms.size(); ++i) {
    const Rect& room = floor.rooms[i];
    const auto& palette = Palettes()[looks_[1 + i].palette];
    const bool above = floor.room_above[i];
    const Vec2 door = doors_[i].center;
    const Rect entrance = above
                              ? Rect{door.x - 0.8, room.y0, door.x + 0.8, room.y0 + 1.4}
                              : Rect{door.x - 0.8, room.y1 - 1.4, door.x + 0.8, room.y1};
    std::vector<Box> placed;
    auto overlaps = [](const Rect& a, const Rect& b, double gap) {
      return a.x0 < b.x1 + gap && b.x0 < a.x1 + gap && a.y0 < b.y1 + gap &&
             b.y0 < a.y1 + gap;
    };
    auto try_place = [&](auto make) {
      for (int attempt = 0; attempt < 60; ++attempt) {
        Box box = make();
        bool ok = box.footprint.x0 >= room.x0 && box.footprint.x1 <= room.x1 &&
                  box.footprint.y0 >= room.y0 && box.footprint.y1 <= room.y1 &&
                  !overlaps(box.footprint, entrance, 0.0);
        for (const Box& other : placed) {
          ok = ok && !overlaps(box.footprint, other.footprint, 0.5);
        }
        if (ok) {
          placed.push_back(box);
          return;
        }
      }
    };
    try_place([&] {
      const double w = uniform(0.8, 1.4), d = 0.45;
      const double x = uniform(room.x0 + 0.1, room.x1 - 0.1 - w);
      const Rect r = above ? Rect{x, room.y1 - d, x + w, room.y1}
                           : Rect{x, room.y0, x + w, room.y0 + d};
      return Box{r, uniform(1.3, 1.9), palette[5]};
    });
    try_place([&] {
      const double l = uniform(0.8, 1.5), d = 0.4;
      const double y = uniform(room.y0 + 0.2, room.y1 - 0.2 - l);
      const bool west = uniform(0, 1) < 0.5;
      const Rect r = west ? Rect{room.x0, y, room.x0 + d, y + l}
                          : Rect{room.x1 - d, y, room.x1, y + l};
      return Box{r, uniform(0.8, 1.2), palette[4]};
    });
    const size_t before_table = placed.size();
    try_place([&] {
      const double w = uniform(0.9, 1.4), d = uniform(0.6, 0.8);
      const double x = uniform(room.x0 + 0.9, std::max(room.x0 + 0.9, room.x1 - 0.9 - w));
      const double y = uniform(room.y0 + 0.9, std::max(room.y0 + 0.9, room.y1 - 0.9 - d));
      return Box{{x, y, x + w, y + d}, 0.74, palette[4]};
    });
    if (placed.size() > before_table) {
      const Rect table = placed.back().footprint;
      for (int side = 0; side < 2; ++side) {
        const double x = uniform(table.x0, table.x1 - 0.45);
        const Rect chair = side == 0 ? Rect{x, table.y0 - 0.5, x + 0.45, table.y0 - 0.05}
                                     : Rect{x, table.y1 + 0.05, x + 0.45, table.y1 + 0.5};
        if (chair.y0 >= room.y0 && chair.y1 <= room.y1 &&
            !overlaps(chair, entrance, 0.0)) {
          placed.push_back({chair, 0.85, palette[5]});
        }
      }
    }
    boxes_.insert(boxes_.end(), placed.begin(), placed.end());
  }

  // People: each walks a circle in its place.
  std::mt19937 people_random(options.people_seed * 7919u + 13u);
  auto people_uniform = [&](double a, double b) {
    return std::uniform_real_distribution<double>(a, b)(people_random);
  };
  const std::array<cv::Vec3f, 4> trousers = {Linear(40, 40, 50), Linear(32, 44, 86),
                                             Linear(96, 84, 60), Linear(72, 72, 72)};
  const std::array<cv::Vec3f, 3> skins = {Linear(224, 180, 150), Linear(170, 120, 90),
                                          Linear(110, 75, 55)};
  for (int place = 0; place < place_count(); ++place) {
    const Rect& rect = places_[place];
    for (int k = 0; k < options.people_per_place; ++k) {
      Person person;
      person.place = place;
      const double radius = place == 0 ? 0.3 : people_uniform(0.3, 0.8);
      const double margin = std::min(radius + 0.4, (rect.x1 - rect.x0) / 2 - 0.05);
      const double margin_y = std::min(radius + 0.4, (rect.y1 - rect.y0) / 2 - 0.05);
      person.center = {people_uniform(rect.x0 + margin, rect.x1 - margin),
                       people_uniform(rect.y0 + margin_y, rect.y1 - margin_y)};
      person.radius = radius;
      person.speed = people_uniform(0.2, 0.5) * (people_uniform(0, 1) < 0.5 ? -1 : 1);
      person.phase = people_uniform(0, 2 * kPi);
      person.shirt = LinearFromHsv(people_uniform(0, 360), people_uniform(0.3, 0.9),
                                   people_uniform(0.35, 0.9));
      person.trousers = trousers[people_random() % trousers.size()];
      person.skin = skins[people_random() % skins.size()];
      people_.push_back(person);
    }
  }
}

std::string SyntheticScene::PlaceName(int place) const {
  return place == 0 ? "corridor" : absl::StrCat("room ", place);
}

int SyntheticScene::PlaceAt(Vec2 p) const {
  const GridCell cell = floor_.frame.CellAt(p);
  if (!floor_.frame.Contains(cell)) return -1;
  return labels_.at<int16_t>(cell.row, cell.col);
}

std::vector<Vec2> SyntheticScene::PlacePolygon(int place) const {
  const Rect& r = places_[place];
  if (place == 0) return {{r.x0, r.y0}, {r.x1, r.y0}, {r.x1, r.y1}, {r.x0, r.y1}};
  const Rect& o = openings_[place];
  const bool above = o.y0 < r.y0;
  if (above) {
    // The opening hangs below the room's bottom edge.
    return {{r.x0, r.y0}, {o.x0, r.y0}, {o.x0, o.y0}, {o.x1, o.y0},
            {o.x1, r.y0}, {r.x1, r.y0}, {r.x1, r.y1}, {r.x0, r.y1}};
  }
  return {{r.x0, r.y0}, {r.x1, r.y0}, {r.x1, r.y1}, {o.x1, r.y1},
          {o.x1, o.y1}, {o.x0, o.y1}, {o.x0, r.y1}, {r.x0, r.y1}};
}

bool SyntheticScene::Clear(Vec2 p, double radius) const {
  const int place = PlaceAt(p);
  if (place < 0) return false;
  for (int k = 0; k < 8; ++k) {
    const double a = k * kPi / 4;
    if (PlaceAt({p.x + radius * std::cos(a), p.y + radius * std::sin(a)}) < 0) {
      return false;
    }
  }
  for (const Box& box : boxes_) {
    const double dx = std::max({box.footprint.x0 - p.x, 0.0, p.x - box.footprint.x1});
    const double dy = std::max({box.footprint.y0 - p.y, 0.0, p.y - box.footprint.y1});
    if (dx * dx + dy * dy < radius * radius) return false;
  }
  return true;
}

Vec2 SyntheticScene::PersonAt(const Person& person, double time) const {
  const double angle = person.phase + person.speed * time / std::max(person.radius, 0.1);
  return {person.center.x + person.radius * std::cos(angle),
          person.center.y + person.radius * std::sin(angle)};
}

cv::Vec3f SyntheticScene::WallAlbedo(int place, double s, double z) const {
  const PlaceLook& look = looks_[std::max(place, 0)];
  const auto& palette = Palettes()[look.palette];
  const cv::Vec3f& base = palette[0];
  const cv::Vec3f& accent = palette[1];
  const uint32_t seed = options_.seed + 17u * static_cast<uint32_t>(place);
  switch (look.texture) {
    case 0: {  // vertical stripes, 30% accent
      const double f = Frac(s / 0.3);
      const double edge = 0.05 * ValueNoise(s * 40, z * 40, seed);
      return f < 0.3 + edge ? accent : base;
    }
    case 1: {  // bricks with thick mortar
      const int row = static_cast<int>(std::floor(z / 0.1));
      const double shifted = s + (row % 2 != 0 ? 0.125 : 0.0);
      const int column = static_cast<int>(std::floor(shifted / 0.25));
      const double fs = Frac(shifted / 0.25) * 0.25, fz = Frac(z / 0.1) * 0.1;
      if (fs < 0.025 || fz < 0.02) return accent;
      const double tone = 0.88 + 0.24 * Hash01(row, column, seed);
      return base * static_cast<float>(tone);
    }
    case 2: {  // speckled plaster: blotches of accent
      const double n = 0.65 * ValueNoise(s / 0.035, z / 0.035, seed) +
                       0.35 * ValueNoise(s / 0.012, z / 0.012, seed + 1);
      return n > 0.6 ? accent : base;
    }
    default: {  // corridor: panelled wainscot below a rail
      if (z < 0.95) {
        return Frac(s / 0.15) < 0.12 ? accent * 0.7f : accent;
      }
      if (z < 1.02) return accent * 0.6f;
      return base;
    }
  }
}

cv::Vec3f SyntheticScene::FloorAlbedo(int place, double x, double y) const {
  const PlaceLook& look = looks_[std::max(place, 0)];
  const auto& palette = Palettes()[look.palette];
  const cv::Vec3f& base = palette[2];
  const cv::Vec3f& accent = palette[3];
  const uint32_t seed = options_.seed + 31u * static_cast<uint32_t>(place);
  switch (look.texture) {
    case 0: {  // large tiles, dark grout
      const double fx = Frac(x / 0.6) * 0.6, fy = Frac(y / 0.6) * 0.6;
      if (fx < 0.035 || fy < 0.035) return accent;
      const double tone =
          0.9 + 0.2 * Hash01(static_cast<int>(std::floor(x / 0.6)),
                             static_cast<int>(std::floor(y / 0.6)), seed);
      return base * static_cast<float>(tone);
    }
    case 1: {  // planks with wood grain
      const int board = static_cast<int>(std::floor(y / 0.15));
      const double along = x + 1.2 * Hash01(board, 0, seed);
      if (Frac(y / 0.15) * 0.15 < 0.01 || Frac(along / 1.2) * 1.2 < 0.01) {
        return accent * 0.8f;
      }
      const double grain =
          0.5 + 0.5 * std::sin(along * 35 + 4 * ValueNoise(along * 3, y * 25, seed));
      return Mix(base, accent, 0.65 * grain);
    }
    case 2: {  // carpet: fine mottled fibres
      const double n = 0.6 * ValueNoise(x / 0.02, y / 0.02, seed) +
                       0.4 * ValueNoise(x / 0.007, y / 0.007, seed + 2);
      return Mix(base, accent, std::clamp((n - 0.3) * 1.6, 0.0, 1.0));
    }
    default: {  // corridor: checker of small tiles
      const int cx = static_cast<int>(std::floor(x / 0.3));
      const int cy = static_cast<int>(std::floor(y / 0.3));
      return ((cx + cy) & 1) != 0 ? accent : base;
    }
  }
}

cv::Vec3f SyntheticScene::CeilingRadiance(double x, double y) const {
  // Ceiling tiles of 0.6 m with a lamp panel every 2.4 m.
  const double fx = Frac(x / 2.4) * 2.4, fy = Frac(y / 2.4) * 2.4;
  if (fx > 0.9 && fx < 1.5 && fy > 0.9 && fy < 1.5) return {1.4f, 1.4f, 1.4f};
  const double tx = Frac(x / 0.6) * 0.6, ty = Frac(y / 0.6) * 0.6;
  const float albedo = (tx < 0.015 || ty < 0.015) ? 0.35f : 0.62f;
  return {albedo, albedo, albedo * 0.97f};
}

cv::Mat SyntheticScene::Render(const ViewPose& pose, double time,
                               const Lighting& light, const CameraModel& camera,
                               uint32_t noise_seed) const {
  const int width = camera.width, height = camera.height;
  const double focal = (width / 2.0) / std::tan(camera.horizontal_fov / 2);
  const double horizon = height * camera.horizon;
  const double eye = camera.height_above_floor;
  const Vec2 eye_xy = pose.position;
  std::vector<cv::Vec3f> radiance(static_cast<size_t>(width) * height);

  std::vector<Vec2> people_now;
  for (const Person& person : people_) people_now.push_back(PersonAt(person, time));

  const GridFrame& frame = floor_.frame;
  const double res = frame.resolution;
  // A light from above one side: walls facing it are brighter.
  const double light_x = 0.6, light_y = 0.8;
  auto lambert = [&](double nx, double ny) {
    return static_cast<float>(0.72 + 0.28 * std::max(0.0, nx * light_x + ny * light_y));
  };
  auto falloff = [](double t) { return static_cast<float>(1.0 / (1.0 + 0.012 * t * t)); };

  struct Hit {
    double t_in = 0, t_out = 0;
    int box = -1, person = -1;
    double nx = 0, ny = 0;
  };
  std::vector<Hit> hits;

  for (int u = 0; u < width; ++u) {
    const double offset = std::atan2(width / 2.0 - (u + 0.5), focal);
    const double theta = pose.yaw + offset;
    const double dx = std::cos(theta), dy = std::sin(theta);
    const double cos_offset = std::cos(offset);

    // Walls: a DDA walk over the grid (columns right, rows up).
    const double gx = (eye_xy.x - frame.origin_x) / res;
    const double gy = (eye_xy.y - frame.origin_y) / res;
    int col = static_cast<int>(std::floor(gx));
    int row_up = static_cast<int>(std::floor(gy));
    const int step_x = dx > 0 ? 1 : -1, step_y = dy > 0 ? 1 : -1;
    const double inf = std::numeric_limits<double>::infinity();
    double t_max_x = dx != 0 ? ((col + (dx > 0 ? 1 : 0)) - gx) / dx : inf;
    double t_max_y = dy != 0 ? ((row_up + (dy > 0 ? 1 : 0)) - gy) / dy : inf;
    const double t_delta_x = dx != 0 ? std::abs(1 / dx) : inf;
    const double t_delta_y = dy != 0 ? std::abs(1 / dy) : inf;
    int owner = PlaceAt(eye_xy);
    double t_wall = 60.0 / res;
    int side = 0;
    for (int steps = 0; steps < 4000; ++steps) {
      double t;
      if (t_max_x < t_max_y) {
        col += step_x;
        t = t_max_x;
        t_max_x += t_delta_x;
        side = 0;
      } else {
        row_up += step_y;
        t = t_max_y;
        t_max_y += t_delta_y;
        side = 1;
      }
      const int row = frame.height - 1 - row_up;
      if (col < 0 || row < 0 || col >= frame.width || row >= frame.height) {
        t_wall = t;
        break;
      }
      if (floor_.walls.at<uint8_t>(row, col) != 0) {
        t_wall = t;
        break;
      }
      const int label = labels_.at<int16_t>(row, col);
      if (label >= 0) owner = label;
    }
    t_wall *= res;  // metres along the ray
    const Vec2 hit{eye_xy.x + t_wall * dx, eye_xy.y + t_wall * dy};
    const double wall_s = side == 0 ? hit.y : hit.x;
    const float wall_shade =
        (side == 0 ? lambert(-step_x, 0) : lambert(0, -step_y)) * falloff(t_wall);
    const double wall_depth = t_wall * cos_offset;
    const double wall_top = horizon - focal * (kCeilingHeight - eye) / wall_depth;
    const double wall_bottom = horizon + focal * eye / wall_depth;

    for (int v = 0; v < height; ++v) {
      const double vc = v + 0.5;
      cv::Vec3f colour;
      if (vc < wall_top) {
        const double depth = focal * (kCeilingHeight - eye) / (horizon - vc);
        const double t = depth / cos_offset;
        colour = CeilingRadiance(eye_xy.x + t * dx, eye_xy.y + t * dy) * (0.9f * falloff(t));
      } else if (vc <= wall_bottom) {
        const double z = eye + (horizon - vc) * wall_depth / focal;
        colour = WallAlbedo(owner, wall_s, z) * wall_shade;
      } else {
        const double depth = focal * eye / (vc - horizon);
        const double t = depth / cos_offset;
        const Vec2 p{eye_xy.x + t * dx, eye_xy.y + t * dy};
        int place = PlaceAt(p);
        if (place < 0) place = owner;
        colour = FloorAlbedo(place, p.x, p.y) * falloff(t);
      }
      radiance[static_cast<size_t>(v) * width + u] = colour;
    }

    // Furniture and people in front of the wall, painted far to near.
    hits.clear();
    for (size_t b = 0; b < boxes_.size(); ++b) {
      const Rect& r = boxes_[b].footprint;
      double t0 = -inf, t1 = inf, nx = 0, ny = 0;
      auto slab = [&](double origin, double d, double lo, double hi, bool x_axis) {
        if (d == 0) return origin >= lo && origin <= hi;
        double a = (lo - origin) / d, c = (hi - origin) / d;
        if (a > c) std::swap(a, c);
        if (a > t0) {
          t0 = a;
          nx = x_axis ? (d > 0 ? -1 : 1) : 0;
          ny = x_axis ? 0 : (d > 0 ? -1 : 1);
        }
        t1 = std::min(t1, c);
        return true;
      };
      if (!slab(eye_xy.x, dx, r.x0, r.x1, true) || !slab(eye_xy.y, dy, r.y0, r.y1, false)) {
        continue;
      }
      if (t0 < t1 && t0 > 0.25 && t0 < t_wall) {
        hits.push_back({t0, t1, static_cast<int>(b), -1, nx, ny});
      }
    }
    for (size_t k = 0; k < people_now.size(); ++k) {
      const double ox = eye_xy.x - people_now[k].x, oy = eye_xy.y - people_now[k].y;
      const double b = dx * ox + dy * oy;
      const double c = ox * ox + oy * oy - kPersonRadius * kPersonRadius;
      const double disc = b * b - c;
      if (disc <= 0) continue;
      const double t0 = -b - std::sqrt(disc);
      if (t0 > 0.25 && t0 < t_wall) {
        const double px = ox + t0 * dx, py = oy + t0 * dy;
        hits.push_back({t0, -b + std::sqrt(disc), -1, static_cast<int>(k),
                        px / kPersonRadius, py / kPersonRadius});
      }
    }
    std::sort(hits.begin(), hits.end(),
              [](const Hit& a, const Hit& b) { return a.t_in > b.t_in; });
    auto row_of = [&](double t, double z) {
      return horizon - focal * (z - eye) / (t * cos_offset);
    };
    auto paint = [&](double from, double to, auto colour_at) {
      const int v0 = std::max(0, static_cast<int>(std::ceil(from - 0.5)));
      const int v1 = std::min(height - 1, static_cast<int>(std::floor(to - 0.5)));
      for (int v = v0; v <= v1; ++v) {
        radiance[static_cast<size_t>(v) * width + u] = colour_at(v + 0.5);
      }
    };
    for (const Hit& h : hits) {
      const float shade = lambert(h.nx, h.ny) * falloff(h.t_in);
      const double depth = h.t_in * cos_offset;
      if (h.box >= 0) {
        const Box& box = boxes_[h.box];
        paint(row_of(h.t_in, box.height), row_of(h.t_in, 0), [&](double vc) {
          const double z = eye + (horizon - vc) * depth / focal;
          // A darker band under the top edge, and a plinth.
          const bool band = z > box.height - 0.04 || z < 0.08;
          return box.colour * (band ? shade * 0.6f : shade);
        });
        if (box.height < eye) {
          paint(row_of(h.t_out, box.height), row_of(h.t_in, box.height),
                [&](double) { return box.colour * (1.1f * falloff(h.t_in)); });
        }
      } else {
        const Person& person = people_[h.person];
        const Vec2 at = people_now[h.person];
        const double ox = eye_xy.x - at.x, oy = eye_xy.y - at.y;
        const double along = dx * ox + dy * oy;
        const double miss = std::sqrt(std::max(0.0, ox * ox + oy * oy - along * along));
        const double top = miss < kHeadRadius ? kPersonHeight : 1.45;
        paint(row_of(h.t_in, top), row_of(h.t_in, 0), [&](double vc) {
          const double z = eye + (horizon - vc) * depth / focal;
          const cv::Vec3f& cloth =
              z < 0.85 ? person.trousers : (z < 1.45 ? person.shirt : person.skin);
          return cloth * shade;
        });
      }
    }
  }

  // The camera: light colour, vignetting, gamma, brightness, noise.
  const cv::Vec3f gains = LightGains(light.kelvin);
  static const std::array<float, 4096> encode = [] {
    std::array<float, 4096> table{};
    for (int i = 0; i < 4096; ++i) {
      table[i] = static_cast<float>(255.0 * std::pow(i / 4095.0, 1 / 2.2));
    }
    return table;
  }();
  uint32_t state = noise_seed * 2654435761u + 0x6D2B79F5u;
  if (state == 0) state = 1;
  auto next = [&state] {
    state ^= state << 13;
    state ^= state >> 17;
    state ^= state << 5;
    return state;
  };
  // Irwin-Hall: the sum of four uniform bytes is close to a Gaussian with a
  // standard deviation of 147.2.
  const float noise_scale = static_cast<float>(camera.noise_sigma / 147.2);
  cv::Mat image(height, width, CV_8UC3);
  const double middle = height / 2.0;
  const double half_diagonal2 = middle * middle + (width / 2.0) * (width / 2.0);
  for (int v = 0; v < height; ++v) {
    cv::Vec3b* out = image.ptr<cv::Vec3b>(v);
    for (int u = 0; u < width; ++u) {
      const double r2 = ((v + 0.5 - middle) * (v + 0.5 - middle) +
                         (u + 0.5 - width / 2.0) * (u + 0.5 - width / 2.0)) /
                        half_diagonal2;
      const float vignette = static_cast<float>(1.0 - 0.3 * r2);
      const cv::Vec3f& value = radiance[static_cast<size_t>(v) * width + u];
      for (int c = 0; c < 3; ++c) {
        const float linear = std::clamp(value[c] * gains[c] * vignette, 0.0f, 1.0f);
        const uint32_t bits = next();
        const float noise = static_cast<float>(static_cast<int>(bits & 255) +
                                               static_cast<int>((bits >> 8) & 255) +
                                               static_cast<int>((bits >> 16) & 255) +
                                               static_cast<int>(bits >> 24) - 510) *
                            noise_scale;
        const float pixel =
            encode[static_cast<int>(linear * 4095)] * static_cast<float>(light.brightness) +
            noise;
        out[u][2 - c] = static_cast<uint8_t>(std::clamp(pixel + 0.5f, 0.0f, 255.0f));
      }
    }
  }
  return image;
}

std::vector<WalkFrame> PlanWalk(const SyntheticScene& scene, const WalkOptions& options) {
  std::mt19937 random(options.seed);
  auto uniform = [&](double a, double b) {
    return std::uniform_real_distribution<double>(a, b)(random);
  };
  const SyntheticFloor& floor = scene.floor();
  const Rect& corridor = floor.corridor;
  const double corridor_y = (corridor.y0 + corridor.y1) / 2;
  std::vector<WalkFrame> frames;
  Vec2 position{corridor.x0 + 0.6, corridor_y + uniform(-0.3, 0.3)};
  double yaw = 0;
  const double time0 = uniform(0, 1000);
  const double pan_phase = uniform(0, 2 * kPi);
  auto record = [&] {
    WalkFrame frame;
    const int n = static_cast<int>(frames.size());
    frame.pose = {position, NormalizeAngle(yaw + 0.12 * std::sin(0.21 * n + pan_phase))};
    frame.time = time0 + n * options.frame_seconds;
    frame.place = scene.PlaceAt(position);
    frames.push_back(frame);
  };
  auto go_to = [&](Vec2 target) {
    for (int guard = 0; guard < 2000; ++guard) {
      const Vec2 delta = target - position;
      const double distance = std::hypot(delta.x, delta.y);
      if (distance < options.step / 2) return;
      const double wanted = std::atan2(delta.y, delta.x);
      const double turn = NormalizeAngle(wanted - yaw);
      yaw += std::clamp(turn, -options.turn, options.turn);
      if (std::abs(turn) < 0.6) {
        const double move = std::min(options.step, distance);
        position = position + (move / distance) * delta;
      }
      record();
    }
  };
  auto path_clear = [&](Vec2 a, Vec2 b) {
    const double length = Distance(a, b);
    for (double s = 0; s <= length; s += 0.1) {
      if (!scene.Clear(a + (s / std::max(length, 1e-9)) * (b - a), 0.3)) return false;
    }
    return true;
  };

  std::vector<SyntheticScene::Door> doors = scene.doors();
  std::sort(doors.begin(), doors.end(), [](const auto& a, const auto& b) {
    return a.center.x < b.center.x;
  });
  record();
  for (const SyntheticScene::Door& door : doors) {
    const int room_index = door.place_b - 1;
    const Rect& room = floor.rooms[room_index];
    const bool above = floor.room_above[room_index];
    const Vec2 outside{door.center.x, corridor_y + uniform(-0.3, 0.3)};
    const Vec2 inside{door.center.x, above ? room.y0 + 0.7 : room.y1 - 0.7};
    go_to(outside);
    go_to(inside);
    std::vector<Vec2> route = {inside};
    for (int k = 0; k < options.waypoints_per_room; ++k) {
      for (int attempt = 0; attempt < 300; ++attempt) {
        const Vec2 p{uniform(room.x0 + 0.6, room.x1 - 0.6),
                     uniform(room.y0 + 0.6, room.y1 - 0.6)};
        if (scene.Clear(p, 0.45) && path_clear(route.back(), p)) {
          route.push_back(p);
          break;
        }
      }
    }
    for (size_t k = 1; k < route.size(); ++k) go_to(route[k]);
    // Back to the door the way it came when the direct line is blocked.
    if (!path_clear(route.back(), inside)) {
      for (size_t k = route.size() - 1; k-- > 0;) go_to(route[k]);
    }
    go_to(inside);
    go_to(outside);
  }
  go_to({corridor.x1 - 0.6, corridor_y + uniform(-0.3, 0.3)});
  go_to({corridor.x0 + 0.6, corridor_y + uniform(-0.3, 0.3)});
  return frames;
}

}  // namespace hyselam::testing
