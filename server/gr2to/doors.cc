// Doors: the thesis' candidate test, and the geometry of a neck.

#include <cmath>

#include "server/gr2to/internal.h"

namespace hyselam::gr2to::internal {
namespace {

bool IsOpen(const cv::Mat& open, double x, double y) {
  const int c = static_cast<int>(std::floor(x)), r = static_cast<int>(std::floor(y));
  return r >= 0 && c >= 0 && r < open.rows && c < open.cols && open.at<uint8_t>(r, c) != 0;
}

// Distance (cells) from (x, y) along (dx, dy) to the first cell that is not
// open, up to `limit`.
double Ray(const cv::Mat& open, double x, double y, double dx, double dy, double limit) {
  constexpr double kStep = 0.5;
  for (double t = kStep; t < limit; t += kStep) {
    if (!IsOpen(open, x + t * dx, y + t * dy)) return t;
  }
  return limit;
}

}  // namespace

bool OpensOut(const cv::Mat& open, cv::Point2f centre, cv::Point2f along, double width,
              double resolution, const std::vector<Cut>& blockers) {
  // Space opens out on a side when, a little past the wall, the free chord
  // parallel to the door line is clearly longer than the door.
  const double needed = width + std::max(0.4 / resolution, 0.4 * width);
  const double chord_limit = needed + 2;
  // The ray's length up to the first blocker it crosses.
  auto limit = [&](double qx, double qy, double dx, double dy) {
    double reach = chord_limit;
    for (const Cut& cut : blockers) {
      const double ex = cut.b.x - cut.a.x, ey = cut.b.y - cut.a.y;
      const double denominator = dx * ey - dy * ex;
      if (std::abs(denominator) < 1e-9) continue;
      const double wx = cut.a.x - qx, wy = cut.a.y - qy;
      const double t = (wx * ey - wy * ex) / denominator;  // along the ray
      const double u = (wx * dy - wy * dx) / denominator;  // along the cut
      const double slack = 1.5 / std::max(1e-6, cut.length);
      if (t > 0 && u >= -slack && u <= 1 + slack) reach = std::min(reach, t);
    }
    return Ray(open, qx, qy, dx, dy, reach);
  };
  auto opens_out = [&](double side) {
    for (double metres : {0.35, 0.6, 0.9, 1.2}) {
      const double t = metres / resolution;
      const double qx = centre.x - side * t * along.y, qy = centre.y + side * t * along.x;
      if (!IsOpen(open, qx, qy)) continue;
      const double chord = limit(qx, qy, along.x, along.y) + limit(qx, qy, -along.x, -along.y);
      if (chord >= needed) return true;
    }
    return false;
  };
  return opens_out(1) && opens_out(-1);
}

Neck MeasureNeck(const cv::Mat& open, cv::Point cell, double clearance,
                 const config::Gr2ToOptions& options, double resolution) {
  Neck neck;
  const double x = cell.x + 0.5, y = cell.y + 0.5;
  // The jambs: two obstacle points, roughly opposite, nearest to the cell.
  constexpr int kRays = 48;
  const double reach = clearance * 1.6 + 4;
  double hit[kRays];
  for (int i = 0; i < kRays; ++i) {
    const double angle = 2 * M_PI * i / kRays;
    hit[i] = Ray(open, x, y, std::cos(angle), std::sin(angle), reach);
  }
  double best = INFINITY;
  int best_i = -1, best_j = -1;
  for (int i = 0; i < kRays; ++i) {
    if (hit[i] >= reach) continue;
    // Opposite within +-40 degrees.
    for (int k = -kRays / 9; k <= kRays / 9; ++k) {
      const int j = (i + kRays / 2 + k + kRays) % kRays;
      if (hit[j] >= reach) continue;
      const double sum = hit[i] + hit[j];
      if (sum < best) {
        best = sum;
        best_i = i;
        best_j = j;
      }
    }
  }
  if (best_i < 0) return neck;
  auto point = [&](int i) {
    const double angle = 2 * M_PI * i / kRays;
    return cv::Point2f(static_cast<float>(x + hit[i] * std::cos(angle)),
                       static_cast<float>(y + hit[i] * std::sin(angle)));
  };
  neck.found = true;
  neck.jamb_a = point(best_i);
  neck.jamb_b = point(best_j);
  const double ux = neck.jamb_b.x - neck.jamb_a.x, uy = neck.jamb_b.y - neck.jamb_a.y;
  neck.width = std::hypot(ux, uy);
  if (neck.width <= 0) return neck;
  const double dx = ux / neck.width, dy = uy / neck.width;  // along the door line
  const double nx = -dy, ny = dx;                           // through the door

  neck.opens_out = OpensOut(open, cv::Point2f(static_cast<float>(x), static_cast<float>(y)),
                            cv::Point2f(static_cast<float>(dx), static_cast<float>(dy)), neck.width,
                            resolution, {});

  // How long the narrow part is along the passage: a door is a hole in a
  // wall, as deep as the wall is thick; a cabinet standing against a wall
  // makes a narrow part as long as the cabinet. The ends of the narrow
  // part, where space widens again, are where such a passage opens out.
  const double narrow = neck.width + std::max(0.15 / resolution, 0.15 * neck.width);
  const double longest = 4.0 / resolution;
  for (int side = 0; side < 2; ++side) {
    const double sign = side == 0 ? 1 : -1;
    double t = 0;
    double left = 0, right = 0;
    for (; t < longest; t += 1) {
      const double qx = x + sign * t * nx, qy = y + sign * t * ny;
      if (!IsOpen(open, qx, qy)) break;
      const double l = Ray(open, qx, qy, -dx, -dy, narrow + 2);
      const double r = Ray(open, qx, qy, dx, dy, narrow + 2);
      if (l + r > narrow) break;
      left = l;
      right = r;
    }
    neck.depth += t;
    const double ex = x + sign * std::max(0.0, t - 1) * nx, ey = y + sign * std::max(0.0, t - 1) * ny;
    neck.end[side][0] = cv::Point2f(static_cast<float>(ex - left * dx), static_cast<float>(ey - left * dy));
    neck.end[side][1] = cv::Point2f(static_cast<float>(ex + right * dx), static_cast<float>(ey + right * dy));
  }
  // A door is a hole in a wall: past each jamb a wall runs on along the
  // door line, with the two spaces the door joins on its two sides. A neck
  // between a cabinet's face and a wall, or across a corridor between walls
  // that do not line up, has a jamb on a long face instead, and past it the
  // obstacle runs across the door line.
  auto in_wall = [&](cv::Point2f jamb, double ux, double uy) {
    for (double t : {0.2, 0.3, 0.4}) {
      const double cx = jamb.x + t / resolution * ux, cy = jamb.y + t / resolution * uy;
      bool wall = false;  // the door line, continued, is in the wall
      for (int k = -2; k <= 2; ++k) wall |= !IsOpen(open, cx + k * nx, cy + k * ny);
      if (!wall) continue;
      bool sides[2] = {false, false};
      for (int side = 0; side < 2; ++side) {
        for (double h : {0.3, 0.45}) {
          const double sign = side == 0 ? 1 : -1;
          const double along = t / resolution, across = sign * h / resolution;
          sides[side] |= IsOpen(open, jamb.x + along * ux + across * nx,
                                jamb.y + along * uy + across * ny);
        }
      }
      if (sides[0] && sides[1]) return true;
    }
    return false;
  };
  neck.in_wall = in_wall(neck.jamb_a, -dx, -dy) && in_wall(neck.jamb_b, dx, dy);
  (void)options;
  return neck;
}

bool IsDoorCandidate(const cv::Mat& distance, cv::Point cell, double d_min, double d_max) {
  const float d = distance.at<float>(cell);
  if (!(d > d_min && d < d_max)) return false;
  bool above[8];
  for (int i = 0; i < 8; ++i) {
    const double angle = 2 * M_PI * i / 8;
    const int c = static_cast<int>(std::lround(cell.x + d_min * std::cos(angle)));
    const int r = static_cast<int>(std::lround(cell.y + d_min * std::sin(angle)));
    above[i] = r >= 0 && c >= 0 && r < distance.rows && c < distance.cols &&
               distance.at<float>(r, c) > d;
  }
  for (int i = 0; i < 8; ++i) {
    if (!above[i]) continue;
    for (int k = 3; k <= 5; ++k) {
      if (above[(i + k) % 8]) return true;
    }
  }
  return false;
}

}  // namespace hyselam::gr2to::internal
