#include "server/common/geometry.h"

#include <gtest/gtest.h>

#include <cmath>

#include "server/common/grid_frame.h"

namespace hyselam {
namespace {

TEST(PolygonTest, AreaCentroidAndContainment) {
  const std::vector<Vec2> square = {{0, 0}, {4, 0}, {4, 2}, {0, 2}};
  EXPECT_DOUBLE_EQ(SignedArea(square), 8);
  const Vec2 c = Centroid(square);
  EXPECT_DOUBLE_EQ(c.x, 2);
  EXPECT_DOUBLE_EQ(c.y, 1);
  EXPECT_TRUE(PointInPolygon(square, {1, 1}));
  EXPECT_TRUE(PointInPolygon(square, {4, 1})) << "the boundary is inside";
  EXPECT_FALSE(PointInPolygon(square, {5, 1}));
}

TEST(PolygonTest, FarFromTheOriginTheCentroidIsStillExact) {
  const std::vector<Vec2> square = {{1e6, 1e6}, {1e6 + 2, 1e6}, {1e6 + 2, 1e6 + 2}, {1e6, 1e6 + 2}};
  const Vec2 c = Centroid(square);
  EXPECT_NEAR(c.x, 1e6 + 1, 1e-6);
  EXPECT_NEAR(c.y, 1e6 + 1, 1e-6);
}

TEST(ValidatePolygonTest, RefusesBadPolygonsWithReasons) {
  EXPECT_TRUE(ValidatePolygon({{0, 0}, {1, 0}, {0, 1}}).ok());
  EXPECT_FALSE(ValidatePolygon({{0, 0}, {1, 0}}).ok()) << "two points";
  EXPECT_FALSE(ValidatePolygon({{0, 0}, {1, 1}, {2, 2}}).ok()) << "collinear";
  EXPECT_FALSE(ValidatePolygon({{0, 0}, {2, 2}, {2, 0}, {0, 3}}).ok()) << "bow tie";
  EXPECT_FALSE(ValidatePolygon({{0, 0}, {NAN, 0}, {0, 1}}).ok());
  EXPECT_FALSE(ValidatePolygon({{0, 0}, {1, 0}, {1, 0}, {0, 1}}).ok()) << "repeated point";
}

TEST(NormalizeAngleTest, WrapsIntoMinusPiPi) {
  EXPECT_NEAR(NormalizeAngle(3 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(NormalizeAngle(-M_PI / 2 - 2 * M_PI), -M_PI / 2, 1e-12);
}

TEST(GridFrameTest, RowZeroIsTheTopAndTheOriginIsTheLowerLeftCorner) {
  GridFrame frame{10, 5, 0.5, 2.0, -1.0, 0};
  // The lower-left cell is the last image row.
  const Vec2 lower_left = frame.CellCenter({0, 4});
  EXPECT_DOUBLE_EQ(lower_left.x, 2.25);
  EXPECT_DOUBLE_EQ(lower_left.y, -0.75);
  const GridCell top_right = frame.CellAt({2.0 + 4.9, -1.0 + 2.4});
  EXPECT_EQ(top_right.col, 9);
  EXPECT_EQ(top_right.row, 0);
  // World to cell and back.
  for (int r = 0; r < 5; ++r) {
    for (int c = 0; c < 10; ++c) {
      const GridCell cell = frame.CellAt(frame.CellCenter({c, r}));
      EXPECT_EQ(cell.col, c);
      EXPECT_EQ(cell.row, r);
    }
  }
  EXPECT_FALSE(frame.Contains(frame.CellAt({1.9, 0})));
  EXPECT_FALSE(frame.Contains(frame.CellAt({NAN, 0})));
}

TEST(GridFrameTest, RotatedOriginRotatesTheGrid) {
  GridFrame frame{4, 4, 1.0, 0, 0, M_PI / 2};
  // Column direction is +y in the map frame.
  const Vec2 p = frame.CellCenter({3, 3});  // lower row, right column
  EXPECT_NEAR(p.x, -0.5, 1e-9);
  EXPECT_NEAR(p.y, 3.5, 1e-9);
  const GridCell back = frame.CellAt(p);
  EXPECT_EQ(back.col, 3);
  EXPECT_EQ(back.row, 3);
}

}  // namespace
}  // namespace hyselam
