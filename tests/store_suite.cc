#include "tests/store_suite.h"

#include <gmock/gmock.h>

#include "server/common/time_util.h"

namespace hyselam::testing {
namespace {

using storage::MapChange;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

v1::MapInfo NewMap(const std::string& id, const std::string& name) {
  v1::MapInfo info;
  info.set_id(id);
  info.set_name(name);
  info.set_version(1);
  *info.mutable_created() = NowTimestamp();
  return info;
}

v1::Place NewPlace(const std::string& id, const std::string& name) {
  v1::Place place;
  place.set_id(id);
  place.set_kind(v1::PLACE_KIND_ROOM);
  v1::Word* word = place.add_words();
  word->set_text(name);
  word->set_role(v1::WORD_ROLE_NAME);
  place.set_area(12);
  return place;
}

v1::Connection NewConnection(const std::string& id, const std::string& a,
                             const std::string& b) {
  v1::Connection connection;
  connection.set_id(id);
  connection.set_place_a(a);
  connection.set_place_b(b);
  return connection;
}

MapChange ChangeAt(int64_t base) {
  MapChange change;
  change.base_version = base;
  change.delta.set_cause("test");
  return change;
}

}  // namespace

void StoreSuite::SetUp() { store_ = GetParam().open(dir_, "store"); }

void StoreSuite::Reopen() {
  store_.reset();
  store_ = GetParam().open(dir_, "store");
}

TEST_P(StoreSuite, CreatedMapsAreListedByName) {
  ASSERT_TRUE(store_->CreateMap(NewMap("map_b", "second")).ok());
  ASSERT_TRUE(store_->CreateMap(NewMap("map_a", "first")).ok());
  auto maps = store_->ListMaps();
  ASSERT_TRUE(maps.ok());
  ASSERT_EQ(maps->size(), 2u);
  EXPECT_EQ((*maps)[0].name(), "first");
  EXPECT_EQ((*maps)[1].name(), "second");
  EXPECT_EQ((*maps)[0].version(), 1);
}

TEST_P(StoreSuite, DuplicateMapNameIsAlreadyExists) {
  ASSERT_TRUE(store_->CreateMap(NewMap("map_a", "office")).ok());
  absl::Status status = store_->CreateMap(NewMap("map_b", "office"));
  EXPECT_EQ(status.code(), absl::StatusCode::kAlreadyExists);
}

TEST_P(StoreSuite, UnknownMapIsNotFound) {
  EXPECT_EQ(store_->LoadMap("map_none").status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(store_->DeleteMap("map_none").code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(store_->CommitMapChange("map_none", ChangeAt(1)).status().code(),
            absl::StatusCode::kNotFound);
}

TEST_P(StoreSuite, CommitWritesEverythingAndStampsTheNewVersion) {
  ASSERT_TRUE(store_->CreateMap(NewMap("map_a", "office")).ok());
  MapChange change = ChangeAt(1);
  *change.delta.add_places_changed() = NewPlace("place_1", "kitchen");
  *change.delta.add_places_changed() = NewPlace("place_2", "hall");
  *change.delta.add_connections_changed() = NewConnection("conn_1", "place_1", "place_2");
  v1::ObjectInstance* object = change.delta.add_objects_changed();
  object->set_id("obj_1");
  object->set_name("red mug");
  auto delta = store_->CommitMapChange("map_a", change);
  ASSERT_TRUE(delta.ok()) << delta.status();
  EXPECT_EQ(delta->version(), 2);
  EXPECT_EQ(delta->places_changed(0).version(), 2);
  EXPECT_EQ(delta->places_changed(0).map_id(), "map_a");
  EXPECT_TRUE(IsSet(delta->time()));

  Reopen();
  auto contents = store_->LoadMap("map_a");
  ASSERT_TRUE(contents.ok());
  EXPECT_EQ(contents->info.version(), 2);
  ASSERT_EQ(contents->places.size(), 2u);
  EXPECT_EQ(contents->places[0].words(0).text(), "kitchen");
  ASSERT_EQ(contents->connections.size(), 1u);
  EXPECT_EQ(contents->connections[0].place_b(), "place_2");
  ASSERT_EQ(contents->objects.size(), 1u);
  EXPECT_EQ(contents->objects[0].name(), "red mug");
}

TEST_P(StoreSuite, ChangeComputedOnAnOldVersionIsAbortedAndWritesNothing) {
  ASSERT_TRUE(store_->CreateMap(NewMap("map_a", "office")).ok());
  MapChange first = ChangeAt(1);
  *first.delta.add_places_changed() = NewPlace("place_1", "kitchen");
  ASSERT_TRUE(store_->CommitMapChange("map_a", first).ok());
  MapChange stale = ChangeAt(1);
  *stale.delta.add_places_changed() = NewPlace("place_2", "hall");
  EXPECT_EQ(store_->CommitMapChange("map_a", stale).status().code(),
            absl::StatusCode::kAborted);
  auto contents = store_->LoadMap("map_a");
  ASSERT_TRUE(contents.ok());
  EXPECT_EQ(contents->info.version(), 2);
  EXPECT_EQ(contents->places.size(), 1u);
}

TEST_P(StoreSuite, ConnectionToAMissingPlaceFailsTheWholeChange) {
  ASSERT_TRUE(store_->CreateMap(NewMap("map_a", "office")).ok());
  MapChange change = ChangeAt(1);
  *change.delta.add_places_changed() = NewPlace("place_1", "kitchen");
  *change.delta.add_connections_changed() = NewConnection("conn_1", "place_1", "place_404");
  EXPECT_EQ(store_->CommitMapChange("map_a", change).status().code(),
            absl::StatusCode::kFailedPrecondition);
  auto contents = store_->LoadMap("map_a");
  ASSERT_TRUE(contents.ok());
  EXPECT_TRUE(contents->places.empty()) << "half a change was written";
  EXPECT_EQ(contents->info.version(), 1);
}

TEST_P(StoreSuite, PlaceWithConnectionsCannotBeRemovedAlone) {
  ASSERT_TRUE(store_->CreateMap(NewMap("map_a", "office")).ok());
  MapChange change = ChangeAt(1);
  *change.delta.add_places_changed() = NewPlace("place_1", "kitchen");
  *change.delta.add_places_changed() = NewPlace("place_2", "hall");
  *change.delta.add_connections_changed() = NewConnection("conn_1", "place_1", "place_2");
  ASSERT_TRUE(store_->CommitMapChange("map_a", change).ok());
  MapChange remove = ChangeAt(2);
  remove.delta.add_places_removed("place_1");
  EXPECT_EQ(store_->CommitMapChange("map_a", remove).status().code(),
            absl::StatusCode::kFailedPrecondition);
  remove.delta.add_connections_removed("conn_1");
  ASSERT_TRUE(store_->CommitMapChange("map_a", remove).ok());
  auto contents = store_->LoadMap("map_a");
  ASSERT_TRUE(contents.ok());
  EXPECT_EQ(contents->places.size(), 1u);
  EXPECT_TRUE(contents->connections.empty());
}

TEST_P(StoreSuite, AnIdOfAnotherMapCannotBeWrittenOrRemoved) {
  ASSERT_TRUE(store_->CreateMap(NewMap("map_a", "office")).ok());
  ASSERT_TRUE(store_->CreateMap(NewMap("map_b", "lab")).ok());
  MapChange change = ChangeAt(1);
  *change.delta.add_places_changed() = NewPlace("place_1", "kitchen");
  ASSERT_TRUE(store_->CommitMapChange("map_a", change).ok());
  EXPECT_EQ(store_->CommitMapChange("map_b", change).status().code(),
            absl::StatusCode::kFailedPrecondition);
  MapChange remove = ChangeAt(1);
  remove.delta.add_places_removed("place_1");
  EXPECT_EQ(store_->CommitMapChange("map_b", remove).status().code(),
            absl::StatusCode::kFailedPrecondition);
}

TEST_P(StoreSuite, GridmapAndTopologyRoundTrip) {
  ASSERT_TRUE(store_->CreateMap(NewMap("map_a", "office")).ok());
  EXPECT_EQ(store_->LoadGridmap("map_a").status().code(), absl::StatusCode::kNotFound);
  MapChange change = ChangeAt(1);
  storage::GridmapBlob blob;
  blob.info.set_format(v1::GRIDMAP_FORMAT_ROS_YAML);
  blob.info.set_width(3);
  blob.info.set_revision(1);
  blob.yaml = "image: a.pgm\n";
  blob.data = std::string("P5\n3 1\n255\n\0\1\2", 14);
  change.gridmap = blob;
  v1::Topology topology;
  topology.set_width(3);
  topology.add_vertices()->set_index(1);
  change.topology = topology;
  auto delta = store_->CommitMapChange("map_a", change);
  ASSERT_TRUE(delta.ok());
  EXPECT_TRUE(delta->gridmap_changed());
  EXPECT_TRUE(delta->topology_changed());
  Reopen();
  auto stored = store_->LoadGridmap("map_a");
  ASSERT_TRUE(stored.ok());
  EXPECT_EQ(stored->data, blob.data);
  EXPECT_EQ(stored->yaml, blob.yaml);
  EXPECT_EQ(stored->info.width(), 3);
  auto contents = store_->LoadMap("map_a");
  ASSERT_TRUE(contents.ok());
  ASSERT_TRUE(contents->topology.has_value());
  EXPECT_EQ(contents->topology->vertices_size(), 1);
  EXPECT_TRUE(contents->info.has_topology());
  EXPECT_EQ(contents->info.gridmap().width(), 3);
}

TEST_P(StoreSuite, HistoryKeepsDeltasAndUndoInOrder) {
  ASSERT_TRUE(store_->CreateMap(NewMap("map_a", "office")).ok());
  for (int i = 0; i < 3; ++i) {
    MapChange change = ChangeAt(1 + i);
    *change.delta.add_places_changed() = NewPlace("place_" + std::to_string(i), "p");
    if (i == 1) {
      v1::MapDelta undo;
      undo.add_places_removed("place_1");
      change.undo = undo;
    }
    ASSERT_TRUE(store_->CommitMapChange("map_a", change).ok());
  }
  auto changes = store_->ListChanges("map_a", 2, 10);
  ASSERT_TRUE(changes.ok());
  ASSERT_EQ(changes->size(), 2u);
  EXPECT_EQ((*changes)[0].delta.version(), 3);
  ASSERT_TRUE((*changes)[0].undo.has_value());
  EXPECT_THAT((*changes)[0].undo->places_removed(), ElementsAre("place_1"));
  EXPECT_FALSE((*changes)[1].undo.has_value());
  ASSERT_TRUE(store_->TrimChanges("map_a", 3).ok());
  changes = store_->ListChanges("map_a", 0, 10);
  ASSERT_TRUE(changes.ok());
  ASSERT_EQ(changes->size(), 1u);
  EXPECT_EQ((*changes)[0].delta.version(), 4);
}

TEST_P(StoreSuite, DeleteMapRemovesEverythingOnIt) {
  ASSERT_TRUE(store_->CreateMap(NewMap("map_a", "office")).ok());
  MapChange change = ChangeAt(1);
  *change.delta.add_places_changed() = NewPlace("place_1", "kitchen");
  *change.delta.add_places_changed() = NewPlace("place_2", "hall");
  *change.delta.add_connections_changed() = NewConnection("conn_1", "place_1", "place_2");
  ASSERT_TRUE(store_->CommitMapChange("map_a", change).ok());
  v1::Robot robot;
  robot.set_id("robot_1");
  robot.set_name("r1");
  ASSERT_TRUE(store_->CreateRobot(robot).ok());
  storage::PoseRecord pose;
  pose.pose.set_robot_id("robot_1");
  pose.pose.set_map_id("map_a");
  ASSERT_TRUE(store_->RecordPose(pose).ok());
  ASSERT_TRUE(store_->DeleteMap("map_a").ok());
  EXPECT_EQ(store_->LoadMap("map_a").status().code(), absl::StatusCode::kNotFound);
  auto poses = store_->ListLastPoses();
  ASSERT_TRUE(poses.ok());
  EXPECT_TRUE(poses->empty());
  // The name is free again.
  EXPECT_TRUE(store_->CreateMap(NewMap("map_c", "office")).ok());
}

TEST_P(StoreSuite, RobotsPosesAndVisits) {
  ASSERT_TRUE(store_->CreateMap(NewMap("map_a", "office")).ok());
  v1::Robot robot;
  robot.set_id("robot_1");
  robot.set_name("r1");
  ASSERT_TRUE(store_->CreateRobot(robot).ok());
  EXPECT_EQ(store_->CreateRobot(robot).code(), absl::StatusCode::kAlreadyExists);

  storage::PoseRecord enter;
  enter.pose.set_robot_id("robot_1");
  enter.pose.set_map_id("map_a");
  enter.pose.set_sequence(1);
  enter.pose.set_place_id("place_1");
  v1::Visit visit;
  visit.set_robot_id("robot_1");
  visit.set_map_id("map_a");
  visit.set_place_id("place_1");
  *visit.mutable_entered() = NanosToTimestamp(1000);
  enter.open_visit = visit;
  ASSERT_TRUE(store_->RecordPose(enter).ok());

  storage::PoseRecord move = enter;
  move.pose.set_sequence(2);
  move.pose.set_place_id("place_2");
  move.close_visit_at = 2000;
  visit.set_place_id("place_2");
  *visit.mutable_entered() = NanosToTimestamp(2000);
  move.open_visit = visit;
  ASSERT_TRUE(store_->RecordPose(move).ok());

  Reopen();
  auto poses = store_->ListLastPoses();
  ASSERT_TRUE(poses.ok());
  ASSERT_EQ(poses->size(), 1u);
  EXPECT_EQ((*poses)[0].sequence(), 2);
  auto visits = store_->ListVisits("robot_1", "map_a", 0, 0);
  ASSERT_TRUE(visits.ok());
  ASSERT_EQ(visits->size(), 2u);
  EXPECT_EQ((*visits)[0].place_id(), "place_2");
  EXPECT_FALSE(IsSet((*visits)[0].left()));
  EXPECT_EQ(TimestampToNanos((*visits)[1].left()), 2000);
  ASSERT_TRUE(store_->PruneVisits(2500).ok());
  visits = store_->ListVisits("robot_1", "map_a", 0, 0);
  ASSERT_TRUE(visits.ok());
  EXPECT_EQ(visits->size(), 1u) << "the open visit stays";

  storage::PoseRecord unknown = enter;
  unknown.pose.set_robot_id("robot_404");
  EXPECT_EQ(store_->RecordPose(unknown).code(), absl::StatusCode::kNotFound);
}

TEST_P(StoreSuite, DictionarySignaturesClassifiersAndDescriptions) {
  ASSERT_TRUE(store_->CreateMap(NewMap("map_a", "office")).ok());
  v1::GenericObject entry;
  entry.set_type("computer");
  entry.add_synonyms("PC");
  ASSERT_TRUE(store_->PutDictionaryEntry(entry).ok());
  entry.set_learned(true);
  ASSERT_TRUE(store_->PutDictionaryEntry(entry).ok());
  auto dictionary = store_->ListDictionary();
  ASSERT_TRUE(dictionary.ok());
  ASSERT_EQ(dictionary->size(), 1u);
  EXPECT_TRUE((*dictionary)[0].learned());

  v1::VisualSignature signature;
  signature.set_id("sig_1");
  signature.set_place_id("place_1");
  signature.add_features(0.5f);
  signature.set_has_image(true);
  signature.set_image("jpeg bytes");
  ASSERT_TRUE(store_->AddSignature("map_a", signature).ok());
  auto without = store_->ListSignatures("map_a", false);
  ASSERT_TRUE(without.ok());
  ASSERT_EQ(without->size(), 1u);
  EXPECT_TRUE((*without)[0].image().empty());
  EXPECT_EQ((*without)[0].features(0), 0.5f);
  auto with = store_->ListSignatures("map_a", true);
  ASSERT_TRUE(with.ok());
  EXPECT_EQ((*with)[0].image(), "jpeg bytes");

  EXPECT_EQ(store_->LoadClassifier("map_a").status().code(), absl::StatusCode::kNotFound);
  v1::ClassifierInfo info;
  info.set_classes(3);
  ASSERT_TRUE(store_->PutClassifier("map_a", info, "model bytes").ok());
  auto classifier = store_->LoadClassifier("map_a");
  ASSERT_TRUE(classifier.ok());
  EXPECT_EQ(classifier->first.classes(), 3);
  EXPECT_EQ(classifier->second, "model bytes");

  v1::StoredDescription told;
  told.set_id("desc_1");
  told.set_text("you are in the corridor");
  told.set_status("pending");
  ASSERT_TRUE(store_->PutDescription("map_a", told).ok());
  MapChange change = ChangeAt(1);
  told.set_status("merged");
  change.told = told;
  ASSERT_TRUE(store_->CommitMapChange("map_a", change).ok());
  auto descriptions = store_->ListDescriptions("map_a");
  ASSERT_TRUE(descriptions.ok());
  ASSERT_EQ(descriptions->size(), 1u);
  EXPECT_EQ((*descriptions)[0].status(), "merged");
}

}  // namespace hyselam::testing
