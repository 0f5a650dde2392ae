#include "server/map/routing.h"

#include <gtest/gtest.h>

#include "server/map/edits.h"

namespace hyselam::map {
namespace {

// A corridor along y = 0..2 with rooms above it, and one big room on the
// right reachable both from the corridor and from room B.
class RoutingTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::vector<v1::Place> places = {Box("place_c", "corridor", 0, 0, 20, 2),
                                     Box("place_a", "A", 0, 2, 5, 5),
                                     Box("place_b", "B", 5, 2, 5, 5),
                                     Box("place_d", "D", 10, 2, 10, 5)};
    std::vector<v1::Connection> connections = {
        Door("conn_ca", "place_c", "place_a", 2.5, 2),
        Door("conn_cb", "place_c", "place_b", 7.5, 2),
        Door("conn_cd", "place_c", "place_d", 18, 2),
        Door("conn_bd", "place_b", "place_d", 10, 4.5),
    };
    v1::MapInfo info;
    info.set_id("map_1");
    snapshot_ = std::make_unique<MapSnapshot>(info, places, connections,
                                              std::vector<v1::ObjectInstance>{}, nullptr);
  }

  static v1::Place Box(const std::string& id, const std::string& name, double x, double y,
                       double w, double h) {
    NewPlace spec;
    spec.id = id;
    spec.name = name;
    spec.polygon = {{x, y}, {x + w, y}, {x + w, y + h}, {x, y + h}};
    return *MakePlace(spec);
  }
  static v1::Connection Door(const std::string& id, const std::string& a, const std::string& b,
                             double x, double y) {
    v1::Connection c;
    c.set_id(id);
    c.set_place_a(a);
    c.set_place_b(b);
    c.mutable_door()->mutable_center()->set_x(x);
    c.mutable_door()->mutable_center()->set_y(y);
    return c;
  }

  std::unique_ptr<MapSnapshot> snapshot_;
};

TEST_F(RoutingTest, ShortestRouteGoesThroughTheNearestDoors) {
  auto route = ShortestRoute(*snapshot_, "place_a", "place_d", false);
  ASSERT_TRUE(route.ok()) << route.status();
  ASSERT_EQ(route->legs.size(), 4u);
  EXPECT_EQ(route->legs[0].place_id, "place_a");
  EXPECT_EQ(route->legs[1].place_id, "place_c");
  EXPECT_EQ(route->legs[2].place_id, "place_b");
  EXPECT_EQ(route->legs[3].place_id, "place_d");
  EXPECT_EQ(route->legs[3].via_connection_id, "conn_bd");
  // centre A (2.5, 4.5) -> (2.5, 2) -> (7.5, 2) -> (10, 4.5) -> centre D (15, 4.5)
  const double expected = 2.5 + 5 + std::hypot(2.5, 2.5) + 5;
  EXPECT_NEAR(route->length, expected, 1e-9);
}

TEST_F(RoutingTest, ClosedDoorsAreAvoidedUnlessAllowed) {
  std::vector<v1::Connection> connections;
  for (const auto& [id, c] : snapshot_->connections()) connections.push_back(c);
  for (auto& c : connections) {
    if (c.id() == "conn_bd") c.mutable_door()->set_last_state(v1::DOOR_STATE_CLOSED);
  }
  std::vector<v1::Place> places;
  for (const auto& [id, p] : snapshot_->places()) places.push_back(p);
  MapSnapshot closed(snapshot_->info(), places, connections, {}, nullptr);
  auto route = ShortestRoute(closed, "place_a", "place_d", false);
  ASSERT_TRUE(route.ok());
  EXPECT_EQ(route->legs.back().via_connection_id, "conn_cd");
  auto through = ShortestRoute(closed, "place_a", "place_d", true);
  ASSERT_TRUE(through.ok());
  EXPECT_EQ(through->legs.back().via_connection_id, "conn_bd");
}

TEST_F(RoutingTest, NoRouteIsNotFoundAndTheSamePlaceIsOneLeg) {
  std::vector<v1::Place> places;
  for (const auto& [id, p] : snapshot_->places()) places.push_back(p);
  places.push_back(Box("place_x", "island", 40, 40, 2, 2));
  MapSnapshot island(snapshot_->info(), places, {}, {}, nullptr);
  EXPECT_EQ(ShortestRoute(island, "place_a", "place_x", false).status().code(),
            absl::StatusCode::kNotFound);
  auto same = ShortestRoute(*snapshot_, "place_a", "place_a", false);
  ASSERT_TRUE(same.ok());
  EXPECT_EQ(same->legs.size(), 1u);
  EXPECT_EQ(same->length, 0);
}

}  // namespace
}  // namespace hyselam::map
