// Place outlines as a person draws them by hand, for tests that add places
// over the API.
#ifndef HYSELAM_TESTS_TESTING_POLYGONS_H_
#define HYSELAM_TESTS_TESTING_POLYGONS_H_

#include <utility>

#include "hyselam/v1/semantic_map.pb.h"

namespace hyselam::testing {

// The square with its lower-left corner at (x, y), counter-clockwise.
inline v1::Polygon Square(double x, double y, double size) {
  v1::Polygon polygon;
  for (auto [dx, dy] :
       {std::pair{0.0, 0.0}, {size, 0.0}, {size, size}, {0.0, size}}) {
    v1::Point2* p = polygon.add_points();
    p->set_x(x + dx);
    p->set_y(y + dy);
  }
  return polygon;
}

}  // namespace hyselam::testing

#endif  // HYSELAM_TESTS_TESTING_POLYGONS_H_
