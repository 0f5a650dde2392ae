#include "server/common/geometry.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"

namespace hyselam {

double Distance(Vec2 a, Vec2 b) { return std::hypot(a.x - b.x, a.y - b.y); }
double Cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }

double SignedArea(const std::vector<Vec2>& polygon) {
  double twice = 0;
  for (size_t i = 0, n = polygon.size(); i < n; ++i) {
    twice += Cross(polygon[i], polygon[(i + 1) % n]);
  }
  return twice / 2;
}

Vec2 Centroid(const std::vector<Vec2>& polygon) {
  const double area = SignedArea(polygon);
  Vec2 mean;
  for (const Vec2& p : polygon) mean = mean + p;
  if (polygon.empty()) return mean;
  mean = (1.0 / polygon.size()) * mean;
  if (std::abs(area) < 1e-12) return mean;
  // Centred on the mean for numerical stability far from the origin.
  Vec2 c;
  for (size_t i = 0, n = polygon.size(); i < n; ++i) {
    const Vec2 a = polygon[i] - mean, b = polygon[(i + 1) % n] - mean;
    const double w = Cross(a, b);
    c = c + w * (a + b);
  }
  return mean + (1.0 / (6 * area)) * c;
}

bool PointInPolygon(const std::vector<Vec2>& polygon, Vec2 p) {
  bool inside = false;
  for (size_t i = 0, n = polygon.size(), j = n - 1; i < n; j = i++) {
    const Vec2 a = polygon[i], b = polygon[j];
    if (DistanceToSegment(p, a, b) < 1e-9) return true;
    if ((a.y > p.y) != (b.y > p.y) &&
        p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) {
      inside = !inside;
    }
  }
  return inside;
}

namespace {

int Orientation(Vec2 a, Vec2 b, Vec2 c) {
  const double v = Cross(b - a, c - a);
  const double scale = std::max({1.0, std::abs(b.x - a.x), std::abs(b.y - a.y),
                                 std::abs(c.x - a.x), std::abs(c.y - a.y)});
  if (std::abs(v) < 1e-12 * scale * scale) return 0;
  return v > 0 ? 1 : -1;
}

bool OnSegment(Vec2 a, Vec2 b, Vec2 p) {
  return std::min(a.x, b.x) - 1e-12 <= p.x && p.x <= std::max(a.x, b.x) + 1e-12 &&
         std::min(a.y, b.y) - 1e-12 <= p.y && p.y <= std::max(a.y, b.y) + 1e-12;
}

}  // namespace

bool SegmentsIntersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const int o1 = Orientation(a, b, c), o2 = Orientation(a, b, d);
  const int o3 = Orientation(c, d, a), o4 = Orientation(c, d, b);
  if (o1 != o2 && o3 != o4) return true;
  if (o1 == 0 && OnSegment(a, b, c)) return true;
  if (o2 == 0 && OnSegment(a, b, d)) return true;
  if (o3 == 0 && OnSegment(c, d, a)) return true;
  if (o4 == 0 && OnSegment(c, d, b)) return true;
  return false;
}

double DistanceToSegment(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double length2 = ab.x * ab.x + ab.y * ab.y;
  if (length2 == 0) return Distance(p, a);
  const double t =
      std::clamp(((p.x - a.x) * ab.x + (p.y - a.y) * ab.y) / length2, 0.0, 1.0);
  return Distance(p, a + t * ab);
}

double DistanceToBoundary(const std::vector<Vec2>& polygon, Vec2 p) {
  double best = INFINITY;
  for (size_t i = 0, n = polygon.size(); i < n; ++i) {
    best = std::min(best, DistanceToSegment(p, polygon[i], polygon[(i + 1) % n]));
  }
  return best;
}

absl::Status ValidatePolygon(const std::vector<Vec2>& polygon) {
  const size_t n = polygon.size();
  if (n < 3) {
    return absl::InvalidArgumentError(absl::StrCat(
        "a polygon needs at least 3 points, this one has ", n));
  }
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(polygon[i].x) || !std::isfinite(polygon[i].y)) {
      return absl::InvalidArgumentError(
          absl::StrCat("polygon point ", i + 1, " is not finite"));
    }
  }
  if (std::abs(SignedArea(polygon)) < 1e-6) {
    return absl::InvalidArgumentError("the polygon is degenerate (no area)");
  }
  for (size_t i = 0; i < n; ++i) {
    if (Distance(polygon[i], polygon[(i + 1) % n]) == 0) {
      return absl::InvalidArgumentError(absl::StrCat(
          "polygon points ", i + 1, " and ", (i + 1) % n + 1, " are the same"));
    }
  }
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      const bool adjacent = j == i + 1 || (i == 0 && j == n - 1);
      if (adjacent) continue;
      if (SegmentsIntersect(polygon[i], polygon[(i + 1) % n], polygon[j],
                            polygon[(j + 1) % n])) {
        return absl::InvalidArgumentError(absl::StrCat(
            "the polygon intersects itself (edges ", i + 1, " and ", j + 1, ")"));
      }
    }
  }
  return absl::OkStatus();
}

absl::Status ValidateFinite(std::initializer_list<double> values,
                            const char* what) {
  for (double v : values) {
    if (!std::isfinite(v)) {
      return absl::InvalidArgumentError(
          absl::StrCat(what, " must be finite numbers"));
    }
  }
  return absl::OkStatus();
}

double NormalizeAngle(double angle) {
  double a = std::fmod(angle, 2 * M_PI);
  if (a <= -M_PI) a += 2 * M_PI;
  if (a > M_PI) a -= 2 * M_PI;
  return a;
}

std::vector<Vec2> ConvexHull(std::vector<Vec2> points) {
  std::sort(points.begin(), points.end(),
            [](Vec2 a, Vec2 b) { return a.x != b.x ? a.x < b.x : a.y < b.y; });
  if (points.size() < 3) return points;
  std::vector<Vec2> hull(2 * points.size());
  size_t k = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    while (k >= 2 && Cross(hull[k - 1] - hull[k - 2], points[i] - hull[k - 2]) <= 0) --k;
    hull[k++] = points[i];
  }
  for (size_t i = points.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && Cross(hull[k - 1] - hull[k - 2], points[i - 1] - hull[k - 2]) <= 0) --k;
    hull[k++] = points[i - 1];
  }
  hull.resize(k - 1);
  return hull;
}

}  // namespace hyselam
