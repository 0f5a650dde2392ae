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

// Whether the face running from a corner along `face` (the obstacle on the
// side of `other`) is the side of a wall or of big structure, and not of
// furniture standing against a wall: behind the face the obstacle is thin
// (a wall, free space beyond) or deep (the building's outside), but not
// of a cabinet's depth with a wall behind; and a deep obstacle has a long
// face (a short one with a wide block behind is the side of a cabinet in a
// room's corner). A thick wall passes too when it is a stub: the other face
// ends at a corner of the obstacle (not at a wall the obstacle stands
// against) and the face is long for what lies behind.
bool IsWallFace(const cv::Mat& open, cv::Point2f corner, cv::Point2f face, double face_length,
                cv::Point2f other, bool other_ends_convex, double resolution) {
  cv::Point2f into = other - face * face.dot(other);
  const float n = std::hypot(into.x, into.y);
  if (n <= 0) return true;
  into /= n;
  const double thin = 0.45 / resolution, deep = 1.2 / resolution;
  const double deep_face = 0.6 / resolution;
  for (double t : {0.2, 0.35}) {
    const cv::Point2f from = corner + face * static_cast<float>(t / resolution) + into;
    double through = deep;
    for (double s = 0.5; s < deep; s += 0.5) {
      if (IsOpen(open, from.x + s * into.x, from.y + s * into.y)) {
        through = s;
        break;
      }
    }
    if (through <= thin || (through >= deep && face_length >= deep_face)) return true;
    if (other_ends_convex && face_length >= 1.5 * through) return true;
  }
  return false;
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
    // Whether the outline, leaving vertex `from` for `at`, turns around
    // the obstacle there (a convex corner of it) rather than into it;
    // kinks of a straight face are passed over.
    auto ends_convex = [&](size_t from, size_t at, int step) {
      for (int hop = 0; hop < 3; ++hop) {
        const size_t next = (at + n + step) % n;
        const cv::Point2f p = polygon[at];
        const cv::Point2f a = Unit(cv::Point2f(polygon[from]) - p);
        const cv::Point2f b = Unit(cv::Point2f(polygon[next]) - p);
        if (a.dot(b) >= std::cos(150 * M_PI / 180)) {
          const cv::Point2f inside = Unit(a + b);
          return !IsOpen(open, p.x + 0.5 + 2 * inside.x, p.y + 0.5 + 2 * inside.y);
        }
        from = at;
        at = next;
      }
      return false;
    };
    // How far the face leaving vertex `at` towards its neighbour `step`
    // runs on straight: the outline staying within a narrow band of its
    // line (a jagged face is several edges, some askew).
    auto face_length = [&](size_t at, int step) {
      const cv::Point2f start = polygon[at];
      const cv::Point2f direction = Unit(cv::Point2f(polygon[(at + n + step) % n]) - start);
      double length = 0;
      for (size_t hop = 0; hop < n; ++hop) {
        at = (at + n + step) % n;
        const cv::Point2f offset = cv::Point2f(polygon[at]) - start;
        const double along = offset.dot(direction);
        if (std::abs(offset.cross(direction)) > 2 * epsilon || along < length - 2 * epsilon) break;
        length = std::max(length, along);
      }
      return length;
    };
    for (size_t i = 0; i < n; ++i) {
      const size_t prev = (i + n - 1) % n, next = (i + 1) % n;
      const cv::Point2f u = polygon[prev], v = polygon[i], w = polygon[next];
      const cv::Point2f a = Unit(u - v), b = Unit(w - v);
      // A real corner, not a kink of a straight wall.
      if (a.dot(b) < std::cos(150 * M_PI / 180)) continue;
      // Where the obstacle is inside the turn, free space bends around an
      // obstacle's corner: a wall end.
      const cv::Point2f inside = Unit(a + b);
      if (IsOpen(open, v.x + 0.5 + 2 * inside.x, v.y + 0.5 + 2 * inside.y)) continue;
      const cv::Point2f centre(v.x + 0.5f, v.y + 0.5f);
      if (cv::norm(u - v) >= min_wall &&
          IsWallFace(open, centre, a, face_length(i, -1), b, ends_convex(i, next, 1), resolution)) {
        ends.push_back({centre, -a});
      }
      if (cv::norm(w - v) >= min_wall &&
          IsWallFace(open, centre, b, face_length(i, 1), a, ends_convex(i, prev, -1), resolution)) {
        ends.push_back({centre, -b});
      }
    }
  }

  // Candidate gaps between wall ends, nearest first per end:
  //  - in a wall line: each end's wall points at the other end;
  //  - closing a wall: one end's wall points at the other end (an L of
  //    walls left open at the corner);
  //  - the mouth of a U: both walls run the same way and end side by side
  //    (a corridor or an alcove opening into a wider space).
  auto clear = [&](cv::Point2f from, cv::Point2f to) {
    const cv::Point2f gap = to - from;
    const double length = std::hypot(gap.x, gap.y);
    const cv::Point2f along = gap / static_cast<float>(length);
    for (double t = 2; t < length - 2; t += 1) {
      if (!IsOpen(open, from.x + t * along.x, from.y + t * along.y)) return false;
    }
    return true;
  };
  const double cos_parallel = std::cos(15 * M_PI / 180);
  const double sin_square = std::sin(15 * M_PI / 180);
  struct Candidate {
    int j = -1;
    double length = 0;
  };
  // Per end, the nearest gap of any kind, and the nearest its own wall
  // points at: a wall continued across a gap to another end is the best
  // evidence of an opening, and a nearer mouth, or a wall pointing back at
  // this end, must not hide it (a room open along its side onto a
  // corridor, across from a wall end on the corridor's far side).
  std::vector<Candidate> best(ends.size()), line(ends.size());
  for (size_t i = 0; i < ends.size(); ++i) {
    for (size_t j = 0; j < ends.size(); ++j) {
      if (i == j) continue;
      const cv::Point2f gap = ends[j].at - ends[i].at;
      const double length = std::hypot(gap.x, gap.y);
      if (length < min_length || length > max_length) continue;
      const bool nearer = best[i].j < 0 || length < best[i].length;
      const bool nearer_line = line[i].j < 0 || length < line[i].length;
      if (!nearer && !nearer_line) continue;
      const cv::Point2f along = gap / static_cast<float>(length);
      const bool i_points = along.dot(ends[i].direction) >= cos_tolerance;
      const bool j_points = (-along).dot(ends[j].direction) >= cos_tolerance;
      const bool mouth = ends[i].direction.dot(ends[j].direction) >= cos_parallel &&
                         std::abs(along.dot(ends[i].direction)) <= sin_square;
      if (!i_points && !j_points && !mouth) continue;
      if (!(nearer || (nearer_line && i_points))) continue;
      if (!clear(ends[i].at, ends[j].at)) continue;
      if (nearer) best[i] = {static_cast<int>(j), length};
      if (nearer_line && i_points) line[i] = {static_cast<int>(j), length};
    }
  }
  auto add = [&](size_t i, int j) {
    Cut cut;
    cut.a = ends[i].at;
    cut.b = ends[j].at;
    cut.length = cv::norm(cut.b - cut.a);
    cut.kind = Cut::kOpening;
    for (const Cut& other : cuts) {
      if ((cv::norm(other.a - cut.a) < 3 && cv::norm(other.b - cut.b) < 3) ||
          (cv::norm(other.a - cut.b) < 3 && cv::norm(other.b - cut.a) < 3)) {
        return;
      }
    }
    cuts.push_back(cut);
  };
  for (size_t i = 0; i < ends.size(); ++i) {
    const int j = best[i].j;
    // Each gap once: from the end with the lower index, or from the only
    // end that chose it.
    if (j < 0 || (best[j].j == static_cast<int>(i) && j < static_cast<int>(i))) continue;
    add(i, j);
  }
  for (size_t i = 0; i < ends.size(); ++i) {
    if (line[i].j >= 0 && line[i].j != best[i].j) add(i, line[i].j);
  }
  // A wall end with no other end in sight: its wall continued to the first
  // obstacle (an opening closed against a wall that does not end there).
  std::vector<size_t> loose;  // ends whose wall runs on into open space
  for (size_t i = 0; i < ends.size(); ++i) {
    if (best[i].j >= 0) continue;
    const double length = Ray(open, ends[i].at, ends[i].direction, max_length);
    if (length >= max_length) loose.push_back(i);
    if (length >= max_length || length < min_length) continue;
    Cut cut;
    cut.a = ends[i].at;
    cut.b = ends[i].at + ends[i].direction * static_cast<float>(length);
    cut.length = length;
    cut.kind = Cut::kOpening;
    cuts.push_back(cut);
  }
  // Two such walls at right angles, both stopping short (by 0.3 m or more)
  // of the corner where their lines meet: the room's corner is open, closed
  // by the line between the two ends.
  for (size_t x = 0; x < loose.size(); ++x) {
    for (size_t y = x + 1; y < loose.size(); ++y) {
      const WallEnd& i = ends[loose[x]];
      const WallEnd& j = ends[loose[y]];
      if (std::abs(i.direction.dot(j.direction)) > sin_square) continue;
      const cv::Point2f gap = j.at - i.at;
      const double length = std::hypot(gap.x, gap.y);
      if (length < min_length || length > max_length) continue;
      const double denominator = i.direction.cross(j.direction);
      const double ti = gap.cross(j.direction) / denominator;
      const double tj = gap.cross(i.direction) / denominator;
      if (ti < min_length / 2 || tj < min_length / 2) continue;
      if (Ray(open, i.at, i.direction, ti) < ti || Ray(open, j.at, j.direction, tj) < tj) continue;
      if (!clear(i.at, j.at)) continue;
      Cut cut;
      cut.a = i.at;
      cut.b = j.at;
      cut.length = length;
      cut.kind = Cut::kOpening;
      cuts.push_back(cut);
    }
  }
  return cuts;
}

}  // namespace hyselam::gr2to::internal
