// Openings: gaps in a straight wall too wide or too plain to show as a neck
// of the distance map (a wide door, a corridor opening into a hall). Found
// on the outline of free space: a corner where a wall ends, whose wall,
// continued across free space, meets another wall end whose wall points
// back. People close such gaps with a line when they draw rooms.

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "server/gr2to/internal.h"

namespace hyselam::gr2to::internal {
namespace {

struct WallEnd {
  cv::Point2f at;
  cv::Point2f direction;  // the wall's direction continued past its end
};

bool IsOpen(const cv::Mat& open, double x, double y) {
  const int c = static_cast<int>(std::floor(x)), r = static_cast<int>(std::floor(y));
  return r >= 0 && c >= 0 && r < open.rows && c < open.cols && open.at<uint8_t>(r, c) != 0;
}

double Ray(const cv::Mat& open, cv::Point2f from, cv::Point2f direction, double limit) {
  for (double t = 0.5; t < limit; t += 0.5) {
    if (!IsOpen(open, from.x + t * direction.x, from.y + t * direction.y)) return t;
  }
  return limit;
}

cv::Point2f Unit(cv::Point2f v) {
  const float n = std::hypot(v.x, v.y);
  return n > 0 ? v / n : v;
}

}  // namespace

std::vector<Cut> OpeningCuts(const cv::Mat& open, const config::Gr2ToOptions& options,
                             double resolution) {
  std::vector<Cut> cuts;
  const double max_length = options.max_opening() / resolution;
  const double min_length = options.door_min() / resolution;
  const double min_wall = 0.4 / resolution;
  const double cos_tolerance = std::cos(12 * M_PI / 180);
  const double epsilon = std::max(1.5, 0.075 / resolution);

  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(open.clone(), contours, cv::RETR_LIST, cv::CHAIN_APPROX_NONE);
  std::vector<WallEnd> ends;
  for (const std::vector<cv::Point>& contour : contours) {
    if (contour.size() < 8) continue;
    std::vector<cv::Point> polygon;
    cv::approxPolyDP(contour, polygon, epsilon, true);
    const size_t n = polygon.size();
    if (n < 3) continue;
    for (size_t i = 0; i < n; ++i) {
      const cv::Point2f u = polygon[(i + n - 1) % n], v = polygon[i], w = polygon[(i + 1) % n];
      const cv::Point2f a = Unit(u - v), b = Unit(w - v);
      // A real corner, not a kink of a straight wall.
      if (a.dot(b) < std::cos(150 * M_PI / 180)) continue;
      // Where the obstacle is inside the turn, free space bends around an
      // obstacle's corner: a wall end.
      const cv::Point2f inside = Unit(a + b);
      if (IsOpen(open, v.x + 0.5 + 2 * inside.x, v.y + 0.5 + 2 * inside.y)) continue;
      const cv::Point2f centre(v.x + 0.5f, v.y + 0.5f);
      if (cv::norm(u - v) >= min_wall) ends.push_back({centre, -a});
      if (cv::norm(w - v) >= min_wall) ends.push_back({centre, -b});
    }
  }

  // Pair each end with the nearest end its wall points at, that points
  // back; keep mutual choices.
  std::vector<int> best(ends.size(), -1);
  for (size_t i = 0; i < ends.size(); ++i) {
    double nearest = max_length;
    for (size_t j = 0; j < ends.size(); ++j) {
      if (i == j) continue;
      const cv::Point2f gap = ends[j].at - ends[i].at;
      const double length = std::hypot(gap.x, gap.y);
      if (length < min_length || length > nearest) continue;
      const cv::Point2f along = gap / static_cast<float>(length);
      if (along.dot(ends[i].direction) < cos_tolerance) continue;
      if ((-along).dot(ends[j].direction) < cos_tolerance) continue;
      // The gap must be free space all along.
      bool clear = true;
      for (double t = 2; t < length - 2 && clear; t += 1) {
        clear = IsOpen(open, ends[i].at.x + t * along.x, ends[i].at.y + t * along.y);
      }
      if (!clear) continue;
      nearest = length;
      best[i] = static_cast<int>(j);
    }
  }
  for (size_t i = 0; i < ends.size(); ++i) {
    const int j = best[i];
    if (j < static_cast<int>(i) || best[j] != static_cast<int>(i)) continue;
    Cut cut;
    cut.a = ends[i].at;
    cut.b = ends[j].at;
    cut.length = cv::norm(cut.b - cut.a);
    cut.kind = Cut::kOpening;
    // Accept the cut when space opens out on both sides, or when one side
    // is a deep space (a hall a corridor leads into): not a junction of
    // two corridors of the same width.
    const cv::Point2f along = Unit(cut.b - cut.a);
    const cv::Point2f normal(-along.y, along.x);
    const cv::Point2f middle = (cut.a + cut.b) * 0.5f;
    const double needed = cut.length + std::max(0.4 / resolution, 0.4 * cut.length);
    bool opens[2];
    double depth[2];
    for (int side = 0; side < 2; ++side) {
      const cv::Point2f n = side == 0 ? normal : -normal;
      depth[side] = Ray(open, middle, n, 10 / resolution);
      opens[side] = false;
      for (double metres : {0.35, 0.6, 0.9, 1.2}) {
        const cv::Point2f q = middle + n * static_cast<float>(metres / resolution);
        if (!IsOpen(open, q.x, q.y)) continue;
        const double chord = Ray(open, q, along, needed + 2) + Ray(open, q, -along, needed + 2);
        if (chord >= needed) {
          opens[side] = true;
          break;
        }
      }
    }
    const double deep = std::max(2.5 * cut.length, 3.0 / resolution);
    const bool accepted = (opens[0] && opens[1]) || (opens[0] && depth[0] >= deep) ||
                          (opens[1] && depth[1] >= deep);
    if (accepted) cuts.push_back(cut);
  }
  return cuts;
}

}  // namespace hyselam::gr2to::internal
