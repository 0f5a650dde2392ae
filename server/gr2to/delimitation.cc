// Stage 5: space delimitation with real and virtual walls (eq. 4.4).

#include <cmath>

#include "server/gr2to/internal.h"

namespace hyselam::gr2to::internal {

void DelimitPlace(const cv::Mat& labels, const cv::Mat& occupied, int region,
                  const std::vector<cv::Point2f>& circle_centres,
                  const std::vector<double>& circle_radii, const GridFrame& frame,
                  Place* place) {
  const cv::Point2f centre = circle_centres[region - 1];
  const double radius = circle_radii[region - 1];
  const int rows = labels.rows, cols = labels.cols;
  auto inside = [&](double x, double y) {
    const int c = static_cast<int>(std::floor(x)), r = static_cast<int>(std::floor(y));
    return r >= 0 && c >= 0 && r < rows && c < cols && labels.at<int>(r, c) == region;
  };
  const double longest = std::hypot(rows, cols);
  constexpr int kBeams = 8;
  constexpr int kRaysPerBeam = 9;
  std::vector<cv::Point2f> vertices;
  for (int beam = 0; beam < kBeams; ++beam) {
    const double axis = 2 * M_PI * beam / kBeams;
    const double half_aperture = M_PI / kBeams;
    // Eq. 4.4: no further than r_i / (r_i + r_j) of the way to the nearest
    // other circle j inside the beam.
    double limit = longest;
    for (size_t j = 0; j < circle_centres.size(); ++j) {
      if (static_cast<int>(j) == region - 1) continue;
      const double dx = circle_centres[j].x - centre.x, dy = circle_centres[j].y - centre.y;
      // Image rows grow downwards; angles here are in image coordinates.
      double offset = std::atan2(dy, dx) - axis;
      offset = std::atan2(std::sin(offset), std::cos(offset));
      if (std::abs(offset) > half_aperture) continue;
      const double distance = std::hypot(dx, dy);
      limit = std::min(limit, radius / (radius + circle_radii[j]) * distance);
    }
    // The vertex goes to the farthest boundary point the beam reaches.
    double best = -1, best_angle = axis;
    for (int k = 0; k < kRaysPerBeam; ++k) {
      const double angle = axis - half_aperture + 2 * half_aperture * k / (kRaysPerBeam - 1);
      const double dx = std::cos(angle), dy = std::sin(angle);
      double t = 0;
      while (t < longest && inside(centre.x + t * dx, centre.y + t * dy)) t += 0.5;
      if (t > best) {
        best = t;
        best_angle = angle;
      }
    }
    const double reach = std::min(best, limit);
    vertices.emplace_back(static_cast<float>(centre.x + reach * std::cos(best_angle)),
                          static_cast<float>(centre.y + reach * std::sin(best_angle)));
  }
  // Image y grows downwards, map y upwards: reverse to keep the polygon
  // counter-clockwise in the map frame.
  std::reverse(vertices.begin(), vertices.end());
  place->polygon.clear();
  place->walls.clear();
  for (const cv::Point2f& v : vertices) place->polygon.push_back(frame.CellPoint(v.x, v.y));
  // A wall is real when over 80% of its edge lies on occupied cells (a cell
  // touching the sample point counts: the vertices sit on the boundary).
  for (size_t i = 0; i < vertices.size(); ++i) {
    const cv::Point2f a = vertices[i], b = vertices[(i + 1) % vertices.size()];
    const double length = std::hypot(b.x - a.x, b.y - a.y);
    const int samples = std::max(2, static_cast<int>(length * 2));
    int on_wall = 0;
    for (int s = 0; s < samples; ++s) {
      const double t = (s + 0.5) / samples;
      const int c = static_cast<int>(std::floor(a.x + t * (b.x - a.x)));
      const int r = static_cast<int>(std::floor(a.y + t * (b.y - a.y)));
      bool hit = false;
      for (int dr = -1; dr <= 1 && !hit; ++dr) {
        for (int dc = -1; dc <= 1 && !hit; ++dc) {
          const int rr = r + dr, cc = c + dc;
          hit = rr >= 0 && cc >= 0 && rr < rows && cc < cols && occupied.at<uint8_t>(rr, cc);
        }
      }
      on_wall += hit;
    }
    WallSegment wall;
    wall.start = place->polygon[i];
    wall.end = place->polygon[(i + 1) % vertices.size()];
    wall.existence = on_wall > 0.8 * samples ? 1.0 : 0.0;
    place->walls.push_back(wall);
  }
}

}  // namespace hyselam::gr2to::internal
