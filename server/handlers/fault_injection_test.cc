// Every mutating RPC against a store whose commit fails (a busy database,
// a full disk): the caller gets UNAVAILABLE or RESOURCE_EXHAUSTED with the
// store's message, and memory, the store and the change stream are as
// before the call. Then the disk "frees up" and the same call succeeds.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>
#include <opencv2/core.hpp>
#include <string>

#include "absl/strings/str_cat.h"
#include "google/protobuf/text_format.h"
#include "server/handlers/conversation_handlers.h"
#include "server/handlers/localization_handlers.h"
#include "server/handlers/map_handlers.h"
#include "server/handlers/object_handlers.h"
#include "server/handlers/place_handlers.h"
#include "server/handlers/robot_handlers.h"
#include "server/imaging/png_codec.h"
#include "tests/testing/polygons.h"
#include "tests/testing/synthetic_floor.h"
#include "tests/testing/test_context.h"

namespace hyselam::handlers {
namespace {

using testing::Fault;

std::string Text(const google::protobuf::Message& message) {
  std::string out;
  google::protobuf::TextFormat::PrintToString(message, &out);
  return out;
}

std::string Png() {
  cv::Mat image(48, 64, CV_8UC3);
  cv::randu(image, cv::Scalar::all(0), cv::Scalar::all(255));
  return imaging::EncodePng(image, 1);
}

// Everything a call could change, in memory and in the store, as text.
std::string StateOf(testing::TestContext& t) {
  core::ServerContext& c = t.context();
  std::string out;
  for (const core::SnapshotPtr& map : c.maps->List()) {
    absl::StrAppend(&out, "memory map ", Text(map->info()));
    for (const auto& [id, place] : map->places())
      absl::StrAppend(&out, Text(place));
    for (const auto& [id, connection] : map->connections())
      absl::StrAppend(&out, Text(connection));
    for (const auto& [id, object] : map->objects())
      absl::StrAppend(&out, Text(object));
    auto stored = t.faults().LoadMap(map->id());
    if (!stored.ok()) {
      absl::StrAppend(&out, "store: ", stored.status().ToString());
      continue;
    }
    absl::StrAppend(&out, "store map ", Text(stored->info));
    for (const auto& p : stored->places) absl::StrAppend(&out, Text(p));
    for (const auto& p : stored->connections) absl::StrAppend(&out, Text(p));
    for (const auto& p : stored->objects) absl::StrAppend(&out, Text(p));
    auto changes = t.faults().ListChanges(map->id(), 0, 100000);
    if (changes.ok()) absl::StrAppend(&out, "changes ", changes->size(), "\n");
    auto told = t.faults().ListDescriptions(map->id());
    if (told.ok()) {
      for (const auto& d : *told) absl::StrAppend(&out, Text(d));
    }
    auto signatures = t.faults().ListSignatures(map->id(), false);
    if (signatures.ok())
      absl::StrAppend(&out, "signatures ", signatures->size(), "\n");
    // The classifier Classify would use, and the one stored.
    v1::GetClassifierRequest get;
    get.set_map(map->id());
    auto in_use = HandleGetClassifier(c, get);
    absl::StrAppend(&out, "classifier ",
                    in_use.ok() ? Text(*in_use) : in_use.status().ToString());
    auto classifier = t.faults().LoadClassifier(map->id());
    if (classifier.ok())
      absl::StrAppend(&out, "stored classifier ", Text(classifier->first));
  }
  auto maps = t.faults().ListMaps();
  if (maps.ok()) absl::StrAppend(&out, "stored maps ", maps->size(), "\n");
  for (const v1::RobotState& robot : c.robots->List(""))
    absl::StrAppend(&out, Text(robot));
  auto robots = t.faults().ListRobots();
  if (robots.ok()) {
    for (const auto& r : *robots) absl::StrAppend(&out, Text(r));
  }
  auto poses = t.faults().ListLastPoses();
  if (poses.ok()) {
    for (const auto& p : *poses) absl::StrAppend(&out, Text(p));
  }
  auto dictionary = t.faults().ListDictionary();
  if (dictionary.ok()) {
    for (const auto& e : *dictionary) absl::StrAppend(&out, Text(e));
  }
  return out;
}

// A floor to act on: a corridor and two rooms drawn by hand, a door, an
// object, a robot standing in the corridor, a name merged from a
// description (unconfirmed), and a signature.
struct Floor {
  std::string map_id, corridor, kitchen, lab, door, mug, robot;
  int64_t merge_version = 0;
  std::string merged_place, merged_word;  // a word the merge added
};

// Where two states first differ, for a failure message that reads.
std::string FirstDifference(const std::string& a, const std::string& b) {
  size_t at = 0;
  while (at < a.size() && at < b.size() && a[at] == b[at]) ++at;
  const size_t from =
      a.rfind('\n', at) == std::string::npos ? 0 : a.rfind('\n', at) + 1;
  return absl::StrCat("before: ...", a.substr(from, 120), "\nafter:  ...",
                      b.substr(from, 120));
}

class FaultInjectionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    core::ServerContext& c = t_.context();
    v1::CreateMapRequest create;
    create.set_name("office");
    auto map = HandleCreateMap(c, create);
    ASSERT_TRUE(map.ok()) << map.status();
    floor_.map_id = map->map().id();
    floor_.corridor =
        Add("corridor", testing::Square(0, 0, 4), v1::PLACE_KIND_CORRIDOR);
    floor_.kitchen =
        Add("kitchen", testing::Square(0, 4, 4), v1::PLACE_KIND_ROOM);
    floor_.lab = Add("", testing::Square(4, 0, 4), v1::PLACE_KIND_ROOM);
    v1::ConnectRequest connect;
    connect.set_map("office");
    connect.set_place_a(floor_.corridor);
    connect.set_place_b(floor_.kitchen);
    connect.mutable_door()->set_x(2);
    connect.mutable_door()->set_y(4);
    connect.set_width(0.9);
    auto door = HandleConnect(c, connect);
    ASSERT_TRUE(door.ok()) << door.status();
    floor_.door = door->connection().id();
    v1::AddObjectRequest object;
    object.set_map("office");
    object.mutable_object()->set_name("mug");
    v1::Relation* at = object.mutable_object()->add_relations();
    at->set_word(v1::RELATION_AT);
    at->set_place_id(floor_.kitchen);
    auto mug = HandleAddObject(c, object);
    ASSERT_TRUE(mug.ok()) << mug.status();
    floor_.mug = mug->object().id();
    v1::ReportPoseRequest pose;
    pose.set_map("office");
    pose.set_robot("r1");
    pose.set_register_if_missing(true);
    pose.mutable_pose()->set_x(1);
    pose.mutable_pose()->set_y(2);
    auto posed = HandleReportPose(c, pose);
    ASSERT_TRUE(posed.ok()) << posed.status();
    floor_.robot = posed->pose().robot_id();
    // A name from a description: merged, so not confirmed, and undoable.
    auto told = Converse("You are in the corridor. On your right is the lab.");
    ASSERT_TRUE(told.ok()) << told.status();
    // Camera views of two places, for training.
    for (int i = 0; i < 10; ++i) {
      v1::AddSignatureRequest view;
      view.set_map("office");
      view.set_image(Png());
      view.mutable_pose()->set_x(i < 5 ? 1 : 2);
      view.mutable_pose()->set_y(i < 5 ? 2 : 6);
      view.mutable_pose()->set_yaw(0.7 * i);
      auto added = HandleAddSignature(c, view);
      ASSERT_TRUE(added.ok()) << added.status();
    }
    floor_.merge_version = told->merge().version();
    ASSERT_GT(floor_.merge_version, 0) << told->DebugString();
    for (const auto& [id, place] : (*c.maps->Get("office"))->places()) {
      for (const v1::Word& word : place.words()) {
        if (word.source() == v1::WORD_SOURCE_MERGE && !word.confirmed()) {
          floor_.merged_place = id;
          floor_.merged_word = word.text();
        }
      }
    }
    ASSERT_FALSE(floor_.merged_place.empty()) << "the merge named nothing";
  }

  std::string Add(const std::string& name, const v1::Polygon& polygon,
                  v1::PlaceKind kind) {
    v1::AddPlaceRequest request;
    request.set_map("office");
    request.set_name(name.empty() ? "unnamed" : name);
    *request.mutable_polygon() = polygon;
    request.set_kind(kind);
    auto added = HandleAddPlace(t_.context(), request);
    EXPECT_TRUE(added.ok()) << added.status();
    if (name.empty() && added.ok()) {
      v1::RemoveNameRequest remove;
      remove.set_map("office");
      remove.set_place(added->place().id());
      remove.set_text("unnamed");
      EXPECT_TRUE(HandleRemoveName(t_.context(), remove).ok());
    }
    return added.ok() ? added->place().id() : "";
  }

  absl::StatusOr<v1::ConverseResponse> Converse(const std::string& text) {
    v1::ConverseRequest request;
    request.set_map("office");
    request.set_robot("r1");
    request.set_text(text);
    return HandleConverse(t_.context(), request);
  }

  testing::TestContext t_;
  Floor floor_;
};

struct Case {
  const char* rpc;
  std::function<absl::Status(core::ServerContext&, const Floor&)> call;
};

template <typename Response>
absl::Status StatusOf(const absl::StatusOr<Response>& result) {
  return result.status();
}

const std::vector<Case>& Cases() {
  static const auto* cases = new std::vector<Case>{
      {"CreateMap",
       [](core::ServerContext& c, const Floor&) {
         v1::CreateMapRequest r;
         r.set_name("lab floor");
         return StatusOf(HandleCreateMap(c, r));
       }},
      {"DeleteMap",
       [](core::ServerContext& c, const Floor&) {
         v1::DeleteMapRequest r;
         r.set_map("office");
         return StatusOf(HandleDeleteMap(c, r));
       }},
      {"UploadGridmap",
       [](core::ServerContext& c, const Floor&) {
         testing::FloorSpec spec;
         const testing::SyntheticFloor floor = testing::MakeOfficeFloor(spec);
         GridmapUpload upload;
         upload.header.set_map("office");
         upload.header.set_yaml(floor.Yaml("f.pgm"));
         upload.data = floor.Pgm();
         return StatusOf(
             HandleUploadGridmap(c, upload, [](const v1::UploadProgress&) {}));
       }},
      {"AddPlace",
       [](core::ServerContext& c, const Floor&) {
         v1::AddPlaceRequest r;
         r.set_map("office");
         r.set_name("store");
         *r.mutable_polygon() = testing::Square(8, 0, 3);
         return StatusOf(HandleAddPlace(c, r));
       }},
      {"RenamePlace",
       [](core::ServerContext& c, const Floor& f) {
         v1::RenamePlaceRequest r;
         r.set_map("office");
         r.set_place(f.kitchen);
         r.set_name("galley");
         return StatusOf(HandleRenamePlace(c, r));
       }},
      {"AddName",
       [](core::ServerContext& c, const Floor& f) {
         v1::AddNameRequest r;
         r.set_map("office");
         r.set_place(f.kitchen);
         r.set_text("tea point");
         r.set_role(v1::WORD_ROLE_ALIAS);
         return StatusOf(HandleAddName(c, r));
       }},
      {"RemoveName",
       [](core::ServerContext& c, const Floor& f) {
         v1::RemoveNameRequest r;
         r.set_map("office");
         r.set_place(f.kitchen);
         r.set_text("kitchen");
         return StatusOf(HandleRemoveName(c, r));
       }},
      {"ConfirmName",
       [](core::ServerContext& c, const Floor& f) {
         v1::ConfirmNameRequest r;
         r.set_map("office");
         r.set_place(f.merged_place);
         r.set_text(f.merged_word);
         return StatusOf(HandleConfirmName(c, r));
       }},
      {"DeletePlace",
       [](core::ServerContext& c, const Floor& f) {
         v1::DeletePlaceRequest r;
         r.set_map("office");
         r.set_place(f.lab);
         return StatusOf(HandleDeletePlace(c, r));
       }},
      {"Connect",
       [](core::ServerContext& c, const Floor& f) {
         v1::ConnectRequest r;
         r.set_map("office");
         r.set_place_a(f.corridor);
         r.set_place_b(f.lab);
         r.mutable_door()->set_x(4);
         r.mutable_door()->set_y(2);
         r.set_width(0.9);
         return StatusOf(HandleConnect(c, r));
       }},
      {"Disconnect",
       [](core::ServerContext& c, const Floor& f) {
         v1::DisconnectRequest r;
         r.set_map("office");
         r.set_connection(f.door);
         return StatusOf(HandleDisconnect(c, r));
       }},
      {"SetDoorState",
       [](core::ServerContext& c, const Floor& f) {
         v1::SetDoorStateRequest r;
         r.set_map("office");
         r.set_connection(f.door);
         r.set_state(v1::DOOR_STATE_CLOSED);
         return StatusOf(HandleSetDoorState(c, r));
       }},
      {"RegisterRobot",
       [](core::ServerContext& c, const Floor&) {
         v1::RegisterRobotRequest r;
         r.set_name("r2");
         return StatusOf(HandleRegisterRobot(c, r));
       }},
      {"ReportPose",
       [](core::ServerContext& c, const Floor&) {
         v1::ReportPoseRequest r;
         r.set_map("office");
         r.set_robot("r1");
         r.mutable_pose()->set_x(2);
         r.mutable_pose()->set_y(
             6);  // into the kitchen: a visit closes, one opens
         return StatusOf(HandleReportPose(c, r));
       }},
      {"Converse (a description)",
       [](core::ServerContext& c, const Floor&) {
         v1::ConverseRequest r;
         r.set_map("office");
         r.set_robot("r1");
         r.set_text("You are in the corridor. On your left is the pantry.");
         return StatusOf(HandleConverse(c, r));
       }},
      {"Converse (naming where the robot is)",
       [](core::ServerContext& c, const Floor&) {
         v1::ConverseRequest r;
         r.set_map("office");
         r.set_robot("r1");
         r.set_text("This is the main hallway.");
         return StatusOf(HandleConverse(c, r));
       }},
      {"Converse (an object)",
       [](core::ServerContext& c, const Floor&) {
         v1::ConverseRequest r;
         r.set_map("office");
         r.set_text("There is a kettle on the counter in the kitchen.");
         return StatusOf(HandleConverse(c, r));
       }},
      {"UndoMerge",
       [](core::ServerContext& c, const Floor& f) {
         v1::UndoMergeRequest r;
         r.set_map("office");
         r.set_version(f.merge_version);
         return StatusOf(HandleUndoMerge(c, r));
       }},
      {"AddObject",
       [](core::ServerContext& c, const Floor& f) {
         v1::AddObjectRequest r;
         r.set_map("office");
         r.mutable_object()->set_name("stapler");
         v1::Relation* at = r.mutable_object()->add_relations();
         at->set_word(v1::RELATION_AT);
         at->set_place_id(f.lab);
         return StatusOf(HandleAddObject(c, r));
       }},
      {"MoveObject",
       [](core::ServerContext& c, const Floor& f) {
         v1::MoveObjectRequest r;
         r.set_map("office");
         r.set_object(f.mug);
         v1::Relation* at = r.add_relations();
         at->set_word(v1::RELATION_AT);
         at->set_place_id(f.lab);
         return StatusOf(HandleMoveObject(c, r));
       }},
      {"RemoveObject",
       [](core::ServerContext& c, const Floor& f) {
         v1::RemoveObjectRequest r;
         r.set_map("office");
         r.set_object(f.mug);
         return StatusOf(HandleRemoveObject(c, r));
       }},
      {"PutDictionaryEntry",
       [](core::ServerContext& c, const Floor&) {
         v1::PutDictionaryEntryRequest r;
         r.mutable_entry()->set_type("theodolite");
         r.mutable_entry()->add_categories("instrument");
         return StatusOf(HandlePutDictionaryEntry(c, r));
       }},
      {"Train",
       [](core::ServerContext& c, const Floor&) {
         v1::TrainRequest r;
         r.set_map("office");
         return StatusOf(HandleTrain(c, r, [](const v1::TrainProgress&) {}));
       }},
      {"AddSignature",
       [](core::ServerContext& c, const Floor&) {
         v1::AddSignatureRequest r;
         r.set_map("office");
         r.set_image(Png());
         r.mutable_pose()->set_x(2);
         r.mutable_pose()->set_y(6);
         return StatusOf(HandleAddSignature(c, r));
       }},
  };
  return *cases;
}

class FaultInjectionCaseTest : public FaultInjectionTest,
                               public ::testing::WithParamInterface<size_t> {};

TEST_P(FaultInjectionCaseTest, AFailedCommitChangesNothingAndTheRetryWorks) {
  const Case& c = Cases()[GetParam()];
  core::ServerContext& context = t_.context();
  testing::FaultyStore& store = t_.faults();
  const std::string before = StateOf(t_);
  auto watcher =
      context.events->Subscribe(floor_.map_id, /*include_poses=*/true);

  for (Fault fault : {Fault::kBusy, Fault::kDiskFull}) {
    const int64_t writes = store.writes();
    store.FailAllWrites(fault);
    const absl::Status failed = c.call(context, floor_);
    store.Heal();
    EXPECT_GT(store.writes(), writes) << c.rpc << " never reached the store";
    EXPECT_EQ(failed.code(), fault == Fault::kBusy
                                 ? absl::StatusCode::kUnavailable
                                 : absl::StatusCode::kResourceExhausted)
        << c.rpc << ": " << failed;
    EXPECT_THAT(std::string(failed.message()),
                ::testing::HasSubstr("injected fault"))
        << c.rpc << " lost the store's message: " << failed;
    const std::string after = StateOf(t_);
    EXPECT_TRUE(after == before) << c.rpc << " left a change behind:\n"
                                 << FirstDifference(before, after);
    EXPECT_FALSE(watcher->Next(20).has_value())
        << c.rpc << " told watchers of a failed change";
  }

  // The disk has room again: the same call goes through and changes something.
  const absl::Status retried = c.call(context, floor_);
  EXPECT_TRUE(retried.ok()) << c.rpc << ": " << retried;
  EXPECT_TRUE(StateOf(t_) != before)
      << c.rpc << " changed nothing when it worked";
  context.events->Unsubscribe(watcher);
}

// A commit that fails halfway through a call's writes (its second write):
// what the first wrote may stay, but nothing the caller cannot see, and the
// call says it failed.
TEST_P(FaultInjectionCaseTest, TheSecondWriteFailingIsReportedToo) {
  const Case& c = Cases()[GetParam()];
  testing::FaultyStore& store = t_.faults();
  const int64_t writes = store.writes();
  store.FailWrite(2, Fault::kBusy);
  const absl::Status status = c.call(t_.context(), floor_);
  const int64_t made = store.writes() - writes;
  store.Heal();
  if (made < 2) {
    EXPECT_TRUE(status.ok()) << c.rpc << ": one write, not failed: " << status;
  } else {
    EXPECT_EQ(status.code(), absl::StatusCode::kUnavailable)
        << c.rpc << ": " << status;
  }
  // Memory and the store agree, whatever was written.
  testing::TestContext& t = t_;
  const std::string in_memory = StateOf(t);
  t.Restart();
  const std::string reloaded = StateOf(t);
  EXPECT_TRUE(reloaded == in_memory)
      << c.rpc << ": memory and the store disagree:\n"
      << FirstDifference(in_memory, reloaded);
}

INSTANTIATE_TEST_SUITE_P(EveryMutatingRpc, FaultInjectionCaseTest,
                         ::testing::Range<size_t>(0, Cases().size()),
                         [](const ::testing::TestParamInfo<size_t>& info) {
                           std::string name;
                           for (char ch :
                                std::string(Cases()[info.param].rpc)) {
                             if (std::isalnum(static_cast<unsigned char>(ch)))
                               name += ch;
                           }
                           return name;
                         });

// A disk that fills up while the server runs: writes are refused, reads
// keep working, writes resume when space returns.
TEST_F(FaultInjectionTest, AFullDiskRefusesWritesKeepsReadsAndRecovers) {
  core::ServerContext& c = t_.context();
  t_.faults().FailAllWrites(Fault::kDiskFull);
  for (int i = 0; i < 3; ++i) {
    v1::AddPlaceRequest add;
    add.set_map("office");
    add.set_name("store " + std::to_string(i));
    *add.mutable_polygon() = testing::Square(8 + 4 * i, 0, 3);
    EXPECT_EQ(HandleAddPlace(c, add).status().code(),
              absl::StatusCode::kResourceExhausted);
  }
  v1::FindPlacesRequest find;
  find.set_map("office");
  find.set_name("kitchen");
  auto found = HandleFindPlaces(c, find);
  ASSERT_TRUE(found.ok()) << found.status();
  EXPECT_EQ(found->places_size(), 1);
  v1::ConverseRequest ask;
  ask.set_map("office");
  ask.set_text("Where is the mug?");
  auto answer = HandleConverse(c, ask);
  EXPECT_TRUE(answer.ok()) << answer.status();

  t_.faults().Heal();
  v1::AddPlaceRequest add;
  add.set_map("office");
  add.set_name("store");
  *add.mutable_polygon() = testing::Square(8, 0, 3);
  EXPECT_TRUE(HandleAddPlace(c, add).ok());
}

}  // namespace
}  // namespace hyselam::handlers
