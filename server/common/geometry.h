// Planar geometry in the map frame (metres).
#ifndef HYSELAM_SERVER_COMMON_GEOMETRY_H_
#define HYSELAM_SERVER_COMMON_GEOMETRY_H_

#include <vector>

#include "absl/status/status.h"

namespace hyselam {

struct Vec2 {
  double x = 0;
  double y = 0;
};

inline Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
inline Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
double Distance(Vec2 a, Vec2 b);
double Cross(Vec2 a, Vec2 b);

// Signed area: positive for counter-clockwise polygons.
double SignedArea(const std::vector<Vec2>& polygon);
// The area centroid; the vertex mean for a degenerate polygon.
Vec2 Centroid(const std::vector<Vec2>& polygon);

// Even-odd rule; points on the boundary count as inside.
bool PointInPolygon(const std::vector<Vec2>& polygon, Vec2 p);

// True when segments [a, b] and [c, d] share a point.
bool SegmentsIntersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d);

double DistanceToSegment(Vec2 p, Vec2 a, Vec2 b);
// The smallest distance from p to the polygon's boundary.
double DistanceToBoundary(const std::vector<Vec2>& polygon, Vec2 p);

// OK for a simple polygon: at least 3 finite points, an area above
// 1e-6 m², and no two non-adjacent edges touching. INVALID_ARGUMENT saying
// which rule failed otherwise.
absl::Status ValidatePolygon(const std::vector<Vec2>& polygon);

// OK when every value is finite; INVALID_ARGUMENT naming `what` otherwise.
absl::Status ValidateFinite(std::initializer_list<double> values,
                            const char* what);

// The convex hull, counter-clockwise (Andrew's monotone chain); fewer than
// three points come back as they are.
std::vector<Vec2> ConvexHull(std::vector<Vec2> points);

// Normalises an angle to (-pi, pi].
double NormalizeAngle(double angle);

}  // namespace hyselam

#endif  // HYSELAM_SERVER_COMMON_GEOMETRY_H_
