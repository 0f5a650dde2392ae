#include "server/map/map_snapshot.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "server/map/edits.h"

namespace hyselam::map {
namespace {

v1::Place Square(const std::string& id, const std::string& name, double x0, double y0,
                 double size, v1::PlaceKind kind = v1::PLACE_KIND_ROOM) {
  NewPlace spec;
  spec.id = id;
  spec.name = name;
  spec.polygon = {{x0, y0}, {x0 + size, y0}, {x0 + size, y0 + size}, {x0, y0 + size}};
  spec.kind = kind;
  auto place = MakePlace(spec);
  EXPECT_TRUE(place.ok()) << place.status();
  return *place;
}

MapSnapshot Snapshot(std::vector<v1::Place> places) {
  v1::MapInfo info;
  info.set_id("map_1");
  info.set_name("test");
  info.set_version(1);
  return MapSnapshot(info, std::move(places), {}, {}, nullptr);
}

TEST(MapSnapshotTest, FindsPlacesByAnyWordIgnoringCaseAndArticles) {
  v1::Place kitchen = Square("place_1", "Kitchen", 0, 0, 4);
  kitchen.add_words()->set_text("the galley");
  MapSnapshot snapshot = Snapshot({kitchen, Square("place_2", "Room I-109", 4, 0, 4)});
  ASSERT_EQ(snapshot.FindPlacesByName("the kitchen").size(), 1u);
  ASSERT_EQ(snapshot.FindPlacesByName("GALLEY").size(), 1u);
  ASSERT_EQ(snapshot.FindPlacesByName("i-109").size(), 1u);
  EXPECT_TRUE(snapshot.FindPlacesByName("lab").empty());
}

TEST(MapSnapshotTest, AmbiguousNamesAreReportedWithEveryCandidate) {
  MapSnapshot snapshot =
      Snapshot({Square("place_1", "office", 0, 0, 4), Square("place_2", "Office", 4, 0, 4)});
  EXPECT_EQ(snapshot.FindPlacesByName("office").size(), 2u);
  auto resolved = snapshot.ResolvePlace("office");
  ASSERT_FALSE(resolved.ok());
  EXPECT_EQ(resolved.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(resolved.status().message()),
              ::testing::AllOf(::testing::HasSubstr("place_1"), ::testing::HasSubstr("place_2")));
  auto by_id = snapshot.ResolvePlace("place_2");
  ASSERT_TRUE(by_id.ok());
  EXPECT_EQ((*by_id)->id(), "place_2");
  EXPECT_EQ(snapshot.ResolvePlace("lab").status().code(), absl::StatusCode::kNotFound);
}

TEST(MapSnapshotTest, AnIdIsNeverReadAsAName) {
  // A place whose name looks like a number or like another place's id
  // prefix is still found by name, and ids win.
  MapSnapshot snapshot = Snapshot({Square("place_1", "204", 0, 0, 4)});
  auto resolved = snapshot.ResolvePlace("204");
  ASSERT_TRUE(resolved.ok());
  EXPECT_EQ((*resolved)->id(), "place_1");
}

TEST(MapSnapshotTest, PlaceAtPrefersVirtualPlacesThenTheSmallestPolygon) {
  MapSnapshot snapshot = Snapshot({
      Square("place_hall", "hall", 0, 0, 10),
      Square("place_desk", "desk area", 2, 2, 2),
      Square("place_spot", "charger", 2.5, 2.5, 1, v1::PLACE_KIND_VIRTUAL),
  });
  EXPECT_EQ(snapshot.PlaceAt({8, 8})->id(), "place_hall");
  EXPECT_EQ(snapshot.PlaceAt({2.2, 2.2})->id(), "place_desk");
  EXPECT_EQ(snapshot.PlaceAt({3, 3})->id(), "place_spot");
  EXPECT_EQ(snapshot.PlaceAt({11, 11}), nullptr);
}

TEST(MapSnapshotTest, ApplyingADeltaLeavesTheOldSnapshotAlone) {
  MapSnapshot before = Snapshot({Square("place_1", "kitchen", 0, 0, 4)});
  v1::MapDelta delta;
  delta.set_version(2);
  *delta.add_places_changed() = Square("place_2", "hall", 4, 0, 4);
  delta.add_places_removed("place_1");
  auto after = before.Apply(delta, nullptr);
  EXPECT_EQ(after->version(), 2);
  EXPECT_EQ(after->info().place_count(), 1);
  EXPECT_EQ(after->FindPlace("place_1"), nullptr);
  EXPECT_NE(before.FindPlace("place_1"), nullptr);
  EXPECT_EQ(after->FindPlacesByName("kitchen").size(), 0u);
  EXPECT_EQ(after->PlaceAt({5, 1})->id(), "place_2");
}

}  // namespace
}  // namespace hyselam::map
