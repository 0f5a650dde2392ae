// Handler tests: requests straight to the handlers, on a real SQLite store.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "server/handlers/map_handlers.h"
#include "server/handlers/object_handlers.h"
#include "server/handlers/place_handlers.h"
#include "server/handlers/robot_handlers.h"
#include "tests/testing/test_context.h"

namespace hyselam::handlers {
namespace {

using ::testing::HasSubstr;

class HandlersTest : public ::testing::Test {
 protected:
  void SetUp() override {
    v1::CreateMapRequest create;
    create.set_name("office");
    auto map = HandleCreateMap(context_.context(), create);
    ASSERT_TRUE(map.ok()) << map.status();
    map_id_ = map->map().id();
  }

  v1::Place AddSquare(const std::string& name, double x0, double y0, double size) {
    v1::AddPlaceRequest request;
    request.set_map("office");
    request.set_name(name);
    for (auto [x, y] : std::vector<std::pair<double, double>>{
             {x0, y0}, {x0 + size, y0}, {x0 + size, y0 + size}, {x0, y0 + size}}) {
      v1::Point2* p = request.mutable_polygon()->add_points();
      p->set_x(x);
      p->set_y(y);
    }
    auto response = HandleAddPlace(context_.context(), request);
    EXPECT_TRUE(response.ok()) << response.status();
    return response.ok() ? response->place() : v1::Place();
  }

  // Robot r1 at (x, y) on the office map, registered when new.
  static v1::ReportPoseRequest PoseOfR1(double x, double y) {
    v1::ReportPoseRequest pose;
    pose.set_map("office");
    pose.set_robot("r1");
    pose.set_register_if_missing(true);
    pose.mutable_pose()->set_x(x);
    pose.mutable_pose()->set_y(y);
    return pose;
  }

  int64_t Version() {
    v1::GetMapRequest request;
    request.set_map(map_id_);
    return HandleGetMap(context_.context(), request)->map().version();
  }

  testing::TestContext context_;
  std::string map_id_;
};

TEST_F(HandlersTest, MapsAreFoundByIdOrNameAndNamesAreUnique) {
  v1::GetMapRequest by_name;
  by_name.set_map("office");
  auto map = HandleGetMap(context_.context(), by_name);
  ASSERT_TRUE(map.ok());
  EXPECT_EQ(map->map().id(), map_id_);
  EXPECT_THAT(map_id_, ::testing::StartsWith("map_"));
  v1::CreateMapRequest again;
  again.set_name("office");
  EXPECT_EQ(HandleCreateMap(context_.context(), again).status().code(),
            absl::StatusCode::kAlreadyExists);
  v1::CreateMapRequest empty;
  EXPECT_EQ(HandleCreateMap(context_.context(), empty).status().code(),
            absl::StatusCode::kInvalidArgument);
  v1::GetMapRequest unknown;
  unknown.set_map("lab");
  EXPECT_EQ(HandleGetMap(context_.context(), unknown).status().code(),
            absl::StatusCode::kNotFound);
}

TEST_F(HandlersTest, EveryEditBumpsTheVersionAndAFailedOneChangesNothing) {
  const int64_t start = Version();
  v1::Place room = AddSquare("room 204", 0, 0, 4);
  EXPECT_EQ(Version(), start + 1);
  EXPECT_THAT(room.id(), ::testing::StartsWith("place_"));

  v1::AddPlaceRequest bad;
  bad.set_map("office");
  bad.set_name("bow tie");
  for (auto [x, y] : std::vector<std::pair<double, double>>{{0, 0}, {2, 2}, {2, 0}, {0, 3}}) {
    v1::Point2* p = bad.mutable_polygon()->add_points();
    p->set_x(x);
    p->set_y(y);
  }
  auto refused = HandleAddPlace(context_.context(), bad);
  EXPECT_EQ(refused.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(refused.status().message()), HasSubstr("intersects itself"));
  bad.mutable_polygon()->mutable_points(1)->set_x(NAN);
  EXPECT_EQ(HandleAddPlace(context_.context(), bad).status().code(),
            absl::StatusCode::kInvalidArgument);
  bad.clear_name();
  EXPECT_EQ(HandleAddPlace(context_.context(), bad).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(Version(), start + 1);
}

TEST_F(HandlersTest, NamesAliasesAndLookups) {
  v1::Place room = AddSquare("Room 204", 0, 0, 4);
  v1::AddNameRequest alias;
  alias.set_map("office");
  alias.set_place("room 204");
  alias.set_text("John's office");
  auto aliased = HandleAddName(context_.context(), alias);
  ASSERT_TRUE(aliased.ok()) << aliased.status();
  ASSERT_EQ(aliased->place().words_size(), 2);
  EXPECT_EQ(aliased->place().words(1).role(), v1::WORD_ROLE_ALIAS);
  EXPECT_TRUE(aliased->place().words(1).confirmed());

  v1::FindPlacesRequest find;
  find.set_map("office");
  find.set_name("the john's office");
  auto found = HandleFindPlaces(context_.context(), find);
  ASSERT_TRUE(found.ok());
  ASSERT_EQ(found->places_size(), 1);
  EXPECT_EQ(found->places(0).id(), room.id());

  v1::RenamePlaceRequest rename;
  rename.set_map("office");
  rename.set_place(room.id());
  rename.set_name("lab 3");
  auto renamed = HandleRenamePlace(context_.context(), rename);
  ASSERT_TRUE(renamed.ok());
  EXPECT_EQ(renamed->place().words(0).text(), "lab 3");
  find.set_name("room 204");
  EXPECT_EQ(HandleFindPlaces(context_.context(), find)->places_size(), 0);

  v1::RemoveNameRequest remove;
  remove.set_map("office");
  remove.set_place("lab 3");
  remove.set_text("kitchen");
  EXPECT_EQ(HandleRemoveName(context_.context(), remove).status().code(),
            absl::StatusCode::kNotFound);
}

TEST_F(HandlersTest, AmbiguousPlaceNamesListTheCandidates) {
  v1::Place a = AddSquare("office", 0, 0, 4);
  v1::Place b = AddSquare("Office", 4, 0, 4);
  v1::GetPlaceRequest get;
  get.set_map("office");
  get.set_place("office");
  auto response = HandleGetPlace(context_.context(), get);
  EXPECT_EQ(response.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(response.status().message()), HasSubstr(a.id()));
  EXPECT_THAT(std::string(response.status().message()), HasSubstr(b.id()));
}

TEST_F(HandlersTest, PlaceAtNeighboursAndRoutes) {
  v1::Place a = AddSquare("A", 0, 0, 4);
  v1::Place b = AddSquare("B", 4, 0, 4);
  v1::Place c = AddSquare("C", 8, 0, 4);
  for (auto [x, y, p, q] : std::vector<std::tuple<double, double, std::string, std::string>>{
           {4, 2, "A", "B"}, {8, 2, "B", "C"}}) {
    v1::ConnectRequest connect;
    connect.set_map("office");
    connect.set_place_a(p);
    connect.set_place_b(q);
    connect.mutable_door()->set_x(x);
    connect.mutable_door()->set_y(y);
    ASSERT_TRUE(HandleConnect(context_.context(), connect).ok());
  }
  v1::PlaceAtRequest at;
  at.set_map("office");
  at.set_x(5);
  at.set_y(1);
  EXPECT_EQ(HandlePlaceAt(context_.context(), at)->place().id(), b.id());
  at.set_x(-5);
  auto nowhere = HandlePlaceAt(context_.context(), at);
  EXPECT_EQ(nowhere.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(nowhere.status().message()), HasSubstr("no place at (-5, 1)"));
  at.set_x(INFINITY);
  EXPECT_EQ(HandlePlaceAt(context_.context(), at).status().code(),
            absl::StatusCode::kInvalidArgument);

  v1::NeighboursRequest neighbours;
  neighbours.set_map("office");
  neighbours.set_place("B");
  EXPECT_EQ(HandleNeighbours(context_.context(), neighbours)->neighbours_size(), 2);

  v1::RouteRequest route;
  route.set_map("office");
  route.set_from("A");
  route.set_to("C");
  auto path = HandleRoute(context_.context(), route);
  ASSERT_TRUE(path.ok()) << path.status();
  ASSERT_EQ(path->steps_size(), 3);
  EXPECT_EQ(path->steps(2).place().id(), c.id());
  EXPECT_NEAR(path->length(), 8.0, 1e-9);

  v1::ConnectRequest self;
  self.set_map("office");
  self.set_place_a("A");
  self.set_place_b(a.id());
  EXPECT_EQ(HandleConnect(context_.context(), self).status().code(),
            absl::StatusCode::kInvalidArgument);
}

TEST_F(HandlersTest, DeletingAPlaceRemovesItsConnections) {
  AddSquare("A", 0, 0, 4);
  AddSquare("B", 4, 0, 4);
  v1::ConnectRequest connect;
  connect.set_map("office");
  connect.set_place_a("A");
  connect.set_place_b("B");
  ASSERT_TRUE(HandleConnect(context_.context(), connect).ok());
  v1::DeletePlaceRequest remove;
  remove.set_map("office");
  remove.set_place("A");
  ASSERT_TRUE(HandleDeletePlace(context_.context(), remove).ok());
  context_.Restart();
  v1::GetMapRequest get;
  get.set_map("office");
  auto map = HandleGetMap(context_.context(), get);
  ASSERT_TRUE(map.ok());
  EXPECT_EQ(map->map().place_count(), 1);
  EXPECT_EQ(map->map().connection_count(), 0);
}

TEST_F(HandlersTest, PosesGiveTheCurrentPlaceWithoutChangingTheMapVersion) {
  v1::Place room = AddSquare("kitchen", 0, 0, 4);
  const int64_t version = Version();
  v1::ReportPoseRequest pose = PoseOfR1(1, 1);
  auto first = HandleReportPose(context_.context(), pose);
  ASSERT_TRUE(first.ok()) << first.status();
  EXPECT_EQ(first->place().id(), room.id());
  EXPECT_TRUE(first->entered());
  EXPECT_EQ(first->pose().sequence(), 1);
  pose.mutable_pose()->set_x(50);
  auto outside = HandleReportPose(context_.context(), pose);
  ASSERT_TRUE(outside.ok()) << "a pose outside the map is not an error";
  EXPECT_FALSE(outside->has_place());
  EXPECT_EQ(outside->left_place_id(), room.id());
  EXPECT_EQ(outside->pose().sequence(), 2);
  EXPECT_EQ(Version(), version);

  pose.mutable_pose()->set_yaw(NAN);
  EXPECT_EQ(HandleReportPose(context_.context(), pose).status().code(),
            absl::StatusCode::kInvalidArgument);
  pose.mutable_pose()->set_yaw(0);
  pose.set_register_if_missing(false);
  pose.set_robot("r404");
  EXPECT_EQ(HandleReportPose(context_.context(), pose).status().code(),
            absl::StatusCode::kNotFound);

  context_.Restart();
  v1::GetRobotRequest get;
  get.set_robot("r1");
  auto robot = HandleGetRobot(context_.context(), get);
  ASSERT_TRUE(robot.ok());
  ASSERT_EQ(robot->state().poses_size(), 1);
  EXPECT_EQ(robot->state().poses(0).sequence(), 2);
  EXPECT_EQ(robot->state().poses(0).pose().x(), 50);
}

TEST_F(HandlersTest, UploadRefusesBadGridmapsAndStoresNothing) {
  const int64_t version = Version();
  auto upload = [&](const std::string& yaml, const std::string& data, double resolution) {
    GridmapUpload request;
    request.header.set_map("office");
    request.header.set_yaml(yaml);
    request.header.set_resolution(resolution);
    request.data = data;
    return HandleUploadGridmap(context_.context(), request, [](const v1::UploadProgress&) {});
  };
  const std::string pgm = std::string("P5\n4 2\n255\n") + std::string(8, '\xfe');
  EXPECT_EQ(upload("", "not an image", 0).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(upload("", pgm.substr(0, pgm.size() - 3), 0).status().code(),
            absl::StatusCode::kInvalidArgument)
      << "truncated";
  EXPECT_EQ(upload("", pgm, -1).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(upload("image: a.pgm\norigin: [0, 0, 0]\n", pgm, 0).status().code(),
            absl::StatusCode::kInvalidArgument)
      << "no resolution";
  EXPECT_EQ(upload("image: a.pgm\nresolution: 0.05\norigin: [nan, 0, 0]\n", pgm, 0)
                .status()
                .code(),
            absl::StatusCode::kInvalidArgument);
  const std::string walls = std::string("P5\n4 2\n255\n") + std::string(8, '\0');
  auto empty = upload("", walls, 0.05);
  EXPECT_EQ(empty.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(empty.status().message()), HasSubstr("no free space"));
  EXPECT_EQ(Version(), version);
}

// --- Watch ---------------------------------------------------------------

std::vector<int64_t> DeltaVersions(const std::vector<v1::WatchResponse>& events) {
  std::vector<int64_t> versions;
  for (const v1::WatchResponse& event : events) {
    if (event.has_delta()) versions.push_back(event.delta().version());
  }
  return versions;
}

TEST_F(HandlersTest, WatchReplaysMissedDeltasThenFollowsTheMap) {
  const int64_t from = Version();
  AddSquare("a", 0, 0, 4);
  AddSquare("b", 4, 0, 4);
  v1::WatchRequest request;
  request.set_map("office");
  request.set_from_version(from);
  auto start = HandleWatchStart(context_.context(), request);
  ASSERT_TRUE(start.ok()) << start.status();
  EXPECT_THAT(DeltaVersions(start->backlog), ::testing::ElementsAre(from + 1, from + 2));
  AddSquare("c", 8, 0, 4);
  auto next = start->subscription->Next(1000);
  ASSERT_TRUE(next.has_value());
  EXPECT_EQ(next->delta().version(), from + 3);
  context_->events->Unsubscribe(start->subscription);

  request.set_from_version(0);
  auto fresh = HandleWatchStart(context_.context(), request);
  ASSERT_TRUE(fresh.ok());
  ASSERT_FALSE(fresh->backlog.empty());
  EXPECT_EQ(fresh->backlog[0].snapshot().places_size(), 3) << "from 0: a snapshot first";
  context_->events->Unsubscribe(fresh->subscription);

  request.set_from_version(Version() + 5);
  EXPECT_EQ(HandleWatchStart(context_.context(), request).status().code(),
            absl::StatusCode::kInvalidArgument);
  request.set_map("nowhere");
  request.set_from_version(0);
  EXPECT_EQ(HandleWatchStart(context_.context(), request).status().code(),
            absl::StatusCode::kNotFound);
}

TEST_F(HandlersTest, AWatcherThatStopsReadingIsDroppedAndWritersGoOn) {
  core::EventHub small(4);
  small.Attach(context_->maps, context_->robots);
  auto slow = small.Subscribe(map_id_, false);
  for (int i = 0; i < 10; ++i) AddSquare("room " + std::to_string(i), 5.0 * i, 0, 4);
  EXPECT_TRUE(slow->dropped());
  EXPECT_FALSE(slow->Next(10).has_value());
  EXPECT_EQ(Version(), 11) << "every write went through";
}

TEST_F(HandlersTest, AskForNameOncePerEntryWithdrawnWhenNamedOrLeft) {
  const v1::Place room = AddSquare("tmp", 0, 0, 4);
  AddSquare("hall", 4, 0, 4);
  v1::RemoveNameRequest unname;
  unname.set_map("office");
  unname.set_place(room.id());
  unname.set_text("tmp");
  ASSERT_TRUE(HandleRemoveName(context_.context(), unname).ok());
  auto watcher = context_->events->Subscribe(map_id_, false);
  auto next_ask = [&]() -> std::optional<v1::AskForName> {
    while (auto event = watcher->Next(200)) {
      if (event->has_ask_for_name()) return event->ask_for_name();
    }
    return std::nullopt;
  };
  v1::ReportPoseRequest pose = PoseOfR1(2, 2);
  ASSERT_TRUE(HandleReportPose(context_.context(), pose).ok());
  auto ask = next_ask();
  ASSERT_TRUE(ask.has_value());
  EXPECT_EQ(ask->place_id(), room.id());
  EXPECT_FALSE(ask->cancelled());
  pose.mutable_pose()->set_x(2.5);
  ASSERT_TRUE(HandleReportPose(context_.context(), pose).ok());
  EXPECT_FALSE(next_ask().has_value()) << "once per entry, not per pose";
  EXPECT_EQ(context_->events->OpenAsks(map_id_).size(), 1u);

  // Leaving withdraws it; coming back asks again; a name withdraws it.
  pose.mutable_pose()->set_x(6);
  ASSERT_TRUE(HandleReportPose(context_.context(), pose).ok());
  auto left = next_ask();
  ASSERT_TRUE(left.has_value());
  EXPECT_TRUE(left->cancelled());
  EXPECT_THAT(left->reason(), HasSubstr("left"));
  pose.mutable_pose()->set_x(2);
  ASSERT_TRUE(HandleReportPose(context_.context(), pose).ok());
  auto again = next_ask();
  ASSERT_TRUE(again.has_value());
  EXPECT_FALSE(again->cancelled());
  v1::AddNameRequest name;
  name.set_map("office");
  name.set_place(room.id());
  name.set_text("kitchen");
  name.set_role(v1::WORD_ROLE_NAME);
  ASSERT_TRUE(HandleAddName(context_.context(), name).ok());
  auto named = next_ask();
  ASSERT_TRUE(named.has_value());
  EXPECT_TRUE(named->cancelled());
  EXPECT_THAT(named->reason(), HasSubstr("name"));
  EXPECT_TRUE(context_->events->OpenAsks(map_id_).empty());
  context_->events->Unsubscribe(watcher);
}

// --- Objects -------------------------------------------------------------

TEST_F(HandlersTest, ObjectsAddLocateMoveAndRefuseCycles) {
  const v1::Place office = AddSquare("John's office", 0, 0, 4);
  v1::AddObjectRequest add;
  add.set_map("office");
  add.mutable_object()->set_name("table");
  v1::Relation* at = add.mutable_object()->add_relations();
  at->set_word(v1::RELATION_AT);
  at->set_place_id(office.id());
  auto table = HandleAddObject(context_.context(), add);
  ASSERT_TRUE(table.ok()) << table.status();
  EXPECT_FALSE(table->new_dictionary_entry());

  add.mutable_object()->set_name("PC");
  add.mutable_object()->clear_relations();
  v1::Relation* on = add.mutable_object()->add_relations();
  on->set_word(v1::RELATION_ON);
  on->set_object_id(table->object().id());
  auto pc = HandleAddObject(context_.context(), add);
  ASSERT_TRUE(pc.ok()) << pc.status();
  EXPECT_EQ(pc->object().type(), "computer");

  v1::LocateObjectRequest locate;
  locate.set_map("office");
  locate.set_object("computer");
  auto where = HandleLocateObject(context_.context(), locate);
  ASSERT_TRUE(where.ok()) << where.status();
  ASSERT_EQ(where->locations_size(), 1);
  EXPECT_EQ(where->locations(0).sentence(), "the PC is on the table in John's office");
  EXPECT_EQ(where->locations(0).place().id(), office.id());

  // The table on the PC that stands on it: a cycle.
  v1::MoveObjectRequest move;
  move.set_map("office");
  move.set_object("table");
  v1::Relation* cycle = move.add_relations();
  cycle->set_word(v1::RELATION_ON);
  cycle->set_object_id(pc->object().id());
  const int64_t version = Version();
  EXPECT_EQ(HandleMoveObject(context_.context(), move).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(Version(), version);

  add.mutable_object()->set_name("zither");
  auto zither = HandleAddObject(context_.context(), add);
  ASSERT_TRUE(zither.ok());
  EXPECT_TRUE(zither->new_dictionary_entry());

  v1::RemoveObjectRequest remove;
  remove.set_map("office");
  remove.set_object("table");
  ASSERT_TRUE(HandleRemoveObject(context_.context(), remove).ok());
  v1::GetObjectRequest get;
  get.set_map("office");
  get.set_object("PC");
  auto orphan = HandleGetObject(context_.context(), get);
  ASSERT_TRUE(orphan.ok());
  ASSERT_EQ(orphan->object().relations_size(), 1) << "it stays in the office";
  EXPECT_EQ(orphan->object().relations(0).place_id(), office.id());
  get.set_object("table");
  EXPECT_EQ(HandleGetObject(context_.context(), get).status().code(),
            absl::StatusCode::kNotFound);
}

// Loading the robots once locked a robot under the registry's lock and
// ReportPose took them in the other order: absl's deadlock detector killed
// the server at the first pose after a restart.
TEST_F(HandlersTest, PosesFlowAfterARestart) {
  AddSquare("hall", 0, 0, 10);
  v1::ReportPoseRequest pose = PoseOfR1(1, 1);
  ASSERT_TRUE(HandleReportPose(context_.context(), pose).ok());
  context_.Restart();
  auto watcher = context_->events->Subscribe(map_id_, /*include_poses=*/true);
  pose.mutable_pose()->set_x(2);
  auto moved = HandleReportPose(context_.context(), pose);
  ASSERT_TRUE(moved.ok()) << moved.status();
  EXPECT_EQ(moved->pose().sequence(), 2);
  EXPECT_TRUE(watcher->Next(1000).has_value());
  context_->events->Unsubscribe(watcher);
}


}  // namespace
}  // namespace hyselam::handlers
