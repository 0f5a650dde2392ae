#include "server/objects/object_map.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "server/language/parser.h"
#include "server/map/edits.h"

namespace hyselam::objects {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

v1::Place Square(const std::string& id, const std::string& name, double x0, double y0) {
  map::NewPlace spec;
  spec.id = id;
  spec.name = name;
  spec.polygon = {{x0, y0}, {x0 + 4, y0}, {x0 + 4, y0 + 4}, {x0, y0 + 4}};
  auto place = map::MakePlace(spec);
  EXPECT_TRUE(place.ok()) << place.status();
  return *place;
}

class ObjectMapTest : public ::testing::Test {
 protected:
  ObjectMapTest()
      : dictionary_(Dictionary::Builtin()),
        snapshot_(MakeSnapshot({})) {}

  map::MapSnapshot MakeSnapshot(std::vector<v1::ObjectInstance> objects) {
    v1::MapInfo info;
    info.set_id("map_1");
    info.set_version(1);
    return map::MapSnapshot(
        info, {Square("place_1", "John's office", 0, 0), Square("place_2", "kitchen", 4, 0)}, {},
        std::move(objects), nullptr);
  }

  // Parses `text` and fills its object facts into the current map.
  FillResult Tell(const std::string& text) {
    const v1::ParseResult parse = language::Parse(text);
    std::vector<v1::ObjectFact> facts(parse.objects().begin(), parse.objects().end());
    FillResult result = FillMap(snapshot_, dictionary_, facts, "tester",
                                [this] { return "obj_" + std::to_string(++next_id_); });
    std::map<std::string, v1::ObjectInstance> all;
    for (const auto& [id, object] : snapshot_.objects()) all[id] = object;
    for (const v1::ObjectInstance& object : result.objects) all[object.id()] = object;
    std::vector<v1::ObjectInstance> objects;
    for (auto& [id, object] : all) objects.push_back(object);
    snapshot_ = MakeSnapshot(std::move(objects));
    return result;
  }

  Dictionary dictionary_;
  map::MapSnapshot snapshot_;
  int next_id_ = 0;
};

TEST_F(ObjectMapTest, FactsBecomeObjectsWithChainsToTheirPlace) {
  const FillResult result =
      Tell("In John's office there is a PC and one pen over the table. On the left of the "
           "table there is a chair.");
  EXPECT_TRUE(result.conflicts.empty());
  EXPECT_TRUE(result.pending.empty());
  std::vector<Location> pen = Locate(snapshot_, dictionary_, "pen");
  ASSERT_EQ(pen.size(), 1u);
  EXPECT_EQ(pen[0].sentence, "the pen is over the table in John's office");
  ASSERT_NE(pen[0].place, nullptr);
  EXPECT_EQ(pen[0].place->id(), "place_1");
  // The chair is beside the table, and so in the office too.
  std::vector<Location> chair = Locate(snapshot_, dictionary_, "chair");
  ASSERT_EQ(chair.size(), 1u);
  ASSERT_NE(chair[0].place, nullptr);
  EXPECT_EQ(chair[0].place->id(), "place_1");
  EXPECT_EQ(ObjectsIn(snapshot_, "place_1").size(), 4u);  // PC, table, pen, chair
  EXPECT_TRUE(ObjectsIn(snapshot_, "place_2").empty());
}

TEST_F(ObjectMapTest, SynonymsAndCategoriesFindObjects) {
  Tell("There is a PC in the kitchen. There is a fridge in the kitchen.");
  std::vector<Location> computer = Locate(snapshot_, dictionary_, "computer");
  ASSERT_EQ(computer.size(), 1u);
  EXPECT_EQ(computer[0].object->name(), "PC");
  EXPECT_EQ(computer[0].object->type(), "computer");
  EXPECT_EQ(ObjectsOfType(snapshot_, dictionary_, "appliance").size(), 1u);  // the fridge
  EXPECT_EQ(ObjectsOfType(snapshot_, dictionary_, "refrigerator").size(), 1u);
}

TEST_F(ObjectMapTest, UnknownTypesGetAnUnlearnedEntry) {
  const FillResult result = Tell("There is a theremin in the kitchen.");
  ASSERT_EQ(result.new_entries.size(), 1u);
  EXPECT_EQ(result.new_entries[0].type(), "theremin");
  EXPECT_FALSE(result.new_entries[0].learned());
  EXPECT_TRUE(Tell("There is a fridge in the kitchen.").new_entries.empty());
}

TEST_F(ObjectMapTest, UnknownPlacesArePendingAndSoIsWhatRestsThere) {
  const FillResult result = Tell("There is a pen on the desk in the library.");
  EXPECT_TRUE(result.objects.empty());
  EXPECT_EQ(result.pending.size(), 2u) << "the desk in the library, and the pen on it";
}

TEST_F(ObjectMapTest, SupportCyclesAreRefused) {
  Tell("There is a box on the table in the kitchen.");
  const v1::ObjectInstance* table = nullptr;
  const v1::ObjectInstance* box = nullptr;
  for (const auto& [id, object] : snapshot_.objects()) {
    if (object.name() == "table") table = &object;
    if (object.name() == "box") box = &object;
  }
  ASSERT_NE(table, nullptr);
  ASSERT_NE(box, nullptr);
  v1::Relation on_box;
  on_box.set_word(v1::RELATION_ON);
  on_box.set_object_id(box->id());
  EXPECT_TRUE(MakesCycle(snapshot_, table->id(), {on_box}));
  EXPECT_EQ(ValidateRelations(snapshot_, table->id(), {on_box}).code(),
            absl::StatusCode::kInvalidArgument);
  v1::Relation itself;
  itself.set_word(v1::RELATION_ON);
  itself.set_object_id(table->id());
  EXPECT_EQ(ValidateRelations(snapshot_, table->id(), {itself}).code(),
            absl::StatusCode::kInvalidArgument);
  v1::Relation nowhere;
  nowhere.set_word(v1::RELATION_AT);
  nowhere.set_place_id("place_9");
  EXPECT_EQ(ValidateRelations(snapshot_, table->id(), {nowhere}).code(),
            absl::StatusCode::kNotFound);
  // Next to is not a support: no cycle.
  v1::Relation beside;
  beside.set_word(v1::RELATION_NEXT_TO);
  beside.set_object_id(box->id());
  EXPECT_FALSE(MakesCycle(snapshot_, table->id(), {beside}));
}

TEST_F(ObjectMapTest, ResolveAndNear) {
  Tell("There is a mug in the kitchen. There is a mug in John's office.");
  EXPECT_EQ(ResolveObject(snapshot_, "mug").status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(ResolveObject(snapshot_, "violin").status().code(), absl::StatusCode::kNotFound);
  std::vector<const v1::ObjectInstance*> near = ObjectsNear(snapshot_, {6, 2}, 1.0);
  ASSERT_EQ(near.size(), 1u) << "the kitchen's mug, by its place";
  EXPECT_THAT(LocationOf(snapshot_, *near[0]).sentence, HasSubstr("kitchen"));
}

}  // namespace
}  // namespace hyselam::objects
