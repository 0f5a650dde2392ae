// Converse and UndoMerge against in-memory fakes of the map, the log of
// descriptions and the dictionary: which commits a message makes, what is
// written with them and after them, and that a failed commit leaves no
// description behind.

#include "server/conversation/conversation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>

#include "server/map/edits.h"
#include "server/map/words.h"

namespace hyselam::conversation {
namespace {

using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::Not;
using ::testing::SizeIs;

// A map in memory: commits apply the change at the next version, keep it
// in the history and write its description (MapChange::told) as a store
// would, in the same step. `fail_commits` makes the next commits fail as a
// busy database would.
class FakeMap : public MapAccess, public DescriptionLog {
 public:
  FakeMap() {
    v1::MapInfo info;
    info.set_id("map_1");
    info.set_name("office");
    current_ = std::make_shared<const map::MapSnapshot>(
        info, std::vector<v1::Place>{}, std::vector<v1::Connection>{},
        std::vector<v1::ObjectInstance>{}, nullptr);
  }

  absl::StatusOr<SnapshotPtr> Commit(const Mutation& mutation) override {
    // The real map runs the mutation under its write lock: committing or
    // writing a description from inside it would hang there.
    if (in_commit_) return absl::InternalError("Commit from inside a mutation");
    in_commit_ = true;
    absl::StatusOr<storage::MapChange> change = mutation(*current_);
    in_commit_ = false;
    if (!change.ok()) return change.status();
    if (map::IsEmpty(*change)) return current_;
    if (fail_commits > 0) {
      --fail_commits;
      return absl::UnavailableError("database is locked");
    }
    v1::MapDelta delta = change->delta;
    delta.set_version(current_->version() + 1);
    for (v1::Place& place : *delta.mutable_places_changed())
      place.set_version(delta.version());
    history_.push_back({delta, change->undo});
    if (change->told.has_value()) PutNow(*change->told);
    current_ = current_->Apply(delta, nullptr);
    return current_;
  }
  absl::StatusOr<SnapshotPtr> Current() const override { return current_; }
  absl::StatusOr<std::vector<storage::ChangeRecord>> History(
      int64_t after_version, int limit) const override {
    std::vector<storage::ChangeRecord> out;
    for (const storage::ChangeRecord& record : history_) {
      if (record.delta.version() > after_version &&
          static_cast<int>(out.size()) < limit) {
        out.push_back(record);
      }
    }
    return out;
  }
  absl::StatusOr<gr2to::DecodedGridmap> Gridmap(
      const map::MapSnapshot&) const override {
    return absl::FailedPreconditionError(
        "map office has no gridmap yet: upload one");
  }
  absl::StatusOr<std::vector<v1::StoredDescription>> List() const override {
    std::vector<v1::StoredDescription> out;
    for (const auto& [id, told] : descriptions_) out.push_back(told);
    return out;
  }
  absl::Status Put(const v1::StoredDescription& told) override {
    if (in_commit_) return absl::InternalError("Put from inside a mutation");
    if (fail_puts > 0) {
      --fail_puts;
      return absl::UnavailableError("database is locked");
    }
    PutNow(told);
    return absl::OkStatus();
  }

  const map::MapSnapshot& snapshot() const { return *current_; }
  const std::map<std::string, v1::StoredDescription>& descriptions() const {
    return descriptions_;
  }
  // The name word of the place at (x, y), or "".
  std::string NameAt(double x, double y) const {
    const v1::Place* place = current_->PlaceAt({x, y});
    if (place == nullptr) return "";
    const v1::Word* name = map::NameWord(*place);
    return name == nullptr ? "" : name->text();
  }

  int fail_commits = 0;
  int fail_puts = 0;

 private:
  void PutNow(const v1::StoredDescription& told) {
    descriptions_[told.id()] = told;
  }

  bool in_commit_ = false;
  SnapshotPtr current_;
  std::vector<storage::ChangeRecord> history_;
  std::map<std::string, v1::StoredDescription> descriptions_;
};

class FakeWords : public ObjectWords {
 public:
  std::shared_ptr<const objects::Dictionary> Current() override {
    return std::make_shared<const objects::Dictionary>(entries);
  }
  absl::Status Learn(const v1::GenericObject& entry) override {
    entries.push_back(entry);
    return absl::OkStatus();
  }
  std::vector<v1::GenericObject> entries = objects::Dictionary::Builtin();
};

class ConversationTest : public ::testing::Test {
 protected:
  // A corridor along +x, three unnamed rooms on its left (+y), the named
  // kitchen on its right; the robot at the corridor's start facing +x.
  void SetUp() override {
    AddPlace("corridor", "corridor", {{0, 0}, {12, 0}, {12, 2}, {0, 2}},
             v1::PLACE_KIND_CORRIDOR);
    for (int k = 0; k < 3; ++k) {
      const double x = 4.0 * k;
      const std::string id = "room_" + std::to_string(k + 1);
      AddPlace(id, "", {{x, 2}, {x + 4, 2}, {x + 4, 6}, {x, 6}},
               v1::PLACE_KIND_ROOM);
      Connect(id, {x + 2, 2});
    }
    AddPlace("kitchen", "kitchen", {{0, -4}, {6, -4}, {6, 0}, {0, 0}},
             v1::PLACE_KIND_ROOM);
    Connect("kitchen", {3, 0});

    parts_.map = &map_;
    parts_.descriptions = &map_;
    parts_.dictionary = &words_;
    speaker_.robot_id = "robot_1";
    speaker_.robot_name = "r1";
    speaker_.who = "ana";
    v1::RobotPose pose;
    pose.set_robot_id("robot_1");
    pose.set_map_id("map_1");
    pose.mutable_pose()->set_x(0.5);
    pose.mutable_pose()->set_y(1);
    speaker_.pose = pose;
  }

  void AddPlace(const std::string& id, const std::string& name,
                std::vector<Vec2> polygon, v1::PlaceKind kind) {
    map::NewPlace spec;
    spec.id = id;
    spec.name = name;
    spec.polygon = std::move(polygon);
    spec.kind = kind;
    // As Gr2To makes them: without a name until someone gives one.
    absl::StatusOr<v1::Place> place = map::MakePlace(spec);
    ASSERT_TRUE(place.ok()) << place.status();
    absl::StatusOr<SnapshotPtr> added =
        map_.Commit([&](const map::MapSnapshot&) {
          storage::MapChange change;
          *change.delta.add_places_changed() = *place;
          return absl::StatusOr<storage::MapChange>(change);
        });
    ASSERT_TRUE(added.ok()) << added.status();
  }
  void Connect(const std::string& room, Vec2 door) {
    map::NewConnection spec;
    spec.id = "door_" + room;
    spec.place_a = "corridor";
    spec.place_b = room;
    spec.door = door;
    spec.width = 0.9;
    absl::StatusOr<SnapshotPtr> connected = map_.Commit(
        [&](const map::MapSnapshot& s) { return map::Connect(s, spec); });
    ASSERT_TRUE(connected.ok()) << connected.status();
  }

  absl::StatusOr<v1::ConverseResponse> Say(const std::string& text) {
    return Converse(parts_, *map_.Current(), speaker_, text);
  }

  FakeMap map_;
  FakeWords words_;
  ConversationParts parts_;
  Speaker speaker_;
};

TEST_F(ConversationTest, ADescriptionIsOneMergeWrittenWithItsDescription) {
  const int64_t before = map_.snapshot().version();
  absl::StatusOr<v1::ConverseResponse> reply =
      Say("On your left are the lab, the library and the archive.");
  ASSERT_TRUE(reply.ok()) << reply.status();
  EXPECT_EQ(map_.snapshot().version(), before + 1)
      << "one commit for the whole description";
  EXPECT_EQ(map_.NameAt(2, 4), "lab");
  EXPECT_EQ(map_.NameAt(6, 4), "library");
  EXPECT_EQ(map_.NameAt(10, 4), "archive");
  ASSERT_THAT(map_.descriptions(), SizeIs(1));
  const v1::StoredDescription& told = map_.descriptions().begin()->second;
  EXPECT_EQ(told.status(), "merged");
  EXPECT_EQ(told.speaker(), "ana");
  EXPECT_EQ(told.merge().version(), before + 1);
  EXPECT_EQ(reply->map_version(), before + 1);
  EXPECT_THAT(reply->reply(), HasSubstr("named 3 places"));
}

TEST_F(ConversationTest, TheReplyShowsEachSideDoorByDoor) {
  absl::StatusOr<v1::ConverseResponse> reply =
      Say("The first room on your left is the lab.");
  ASSERT_TRUE(reply.ok()) << reply.status();
  EXPECT_THAT(
      reply->reply(),
      HasSubstr("Seen from where I stand, on your left: 1 lab, 2 no name yet, "
                "3 no name yet"));
}

TEST_F(ConversationTest, SentencesAboutNothingAreCountedNotQuoted) {
  absl::StatusOr<v1::ConverseResponse> reply =
      Say("Dear all. On your left are the lab, the library and the archive. "
          "The weather is "
          "nice today. Colourless green ideas sleep furiously.");
  ASSERT_TRUE(reply.ok()) << reply.status();
  EXPECT_THAT(reply->reply(),
              HasSubstr("I left out 3 sentences that say nothing"));
  EXPECT_THAT(reply->reply(), Not(HasSubstr("weather")));
  // Alone, a sentence that says nothing is quoted back.
  absl::StatusOr<v1::ConverseResponse> alone =
      Say("Colourless green ideas sleep furiously.");
  ASSERT_TRUE(alone.ok()) << alone.status();
  EXPECT_THAT(alone->reply(), HasSubstr("Colourless green ideas"));
}

TEST_F(ConversationTest, ACorrectionMovesNamesToTheDoorsTheReplyListed) {
  ASSERT_TRUE(
      Say("On your left are the lab, the library and the archive.").ok());
  absl::StatusOr<v1::ConverseResponse> reply =
      Say("No, the archive is the second on the left and the library is the "
          "third on the left.");
  ASSERT_TRUE(reply.ok()) << reply.status();
  EXPECT_EQ(map_.NameAt(2, 4), "lab")
      << "the no is the correction's, not an undo";
  EXPECT_EQ(map_.NameAt(6, 4), "archive") << reply->reply();
  EXPECT_EQ(map_.NameAt(10, 4), "library") << reply->reply();
  EXPECT_FALSE(map::HasWord(*map_.snapshot().PlaceAt({6, 4}), "library"))
      << "the name the merge guessed for that door is gone, not kept as an "
         "alias";
  EXPECT_THAT(reply->reply(),
              HasSubstr("on your left: 1 lab, 2 archive, 3 library"));
}

TEST_F(ConversationTest, ADeniedNameComesOffItsRoomUnlessAPersonGaveIt) {
  ASSERT_TRUE(
      Say("On your left are the lab, the library and the archive.").ok());
  absl::StatusOr<v1::ConverseResponse> reply =
      Say("The archive is not a room.");
  ASSERT_TRUE(reply.ok()) << reply.status();
  EXPECT_EQ(map_.NameAt(10, 4), "") << reply->reply();
  EXPECT_EQ(map_.NameAt(2, 4), "lab") << "a denial is no undo of the merge";
  EXPECT_THAT(reply->reply(),
              HasSubstr("took the name off the last door on your left"));
  absl::StatusOr<v1::ConverseResponse> kept = Say("The kitchen is not a room.");
  ASSERT_TRUE(kept.ok()) << kept.status();
  EXPECT_EQ(map_.NameAt(3, -2), "kitchen");
  EXPECT_THAT(kept->reply(), HasSubstr("I kept it"));
}

TEST_F(ConversationTest, ADenialAtADoorThatIsNotThereOrWithoutAPoseIsSafe) {
  ASSERT_TRUE(
      Say("On your left are the lab, the library and the archive.").ok());
  absl::StatusOr<v1::ConverseResponse> no_door =
      Say("The fifth on the left is not the lab.");
  ASSERT_TRUE(no_door.ok()) << no_door.status();
  EXPECT_EQ(map_.NameAt(2, 4), "lab") << no_door->reply();
  // A speaker with no pose on the map: the name still comes off.
  speaker_.pose.reset();
  absl::StatusOr<v1::ConverseResponse> unposed = Say("The lab is not a room.");
  ASSERT_TRUE(unposed.ok()) << unposed.status();
  EXPECT_EQ(map_.NameAt(2, 4), "") << unposed->reply();
}

TEST_F(ConversationTest, AStatementOfItsOwnIsNoAnswerToTheQuestionAsked) {
  absl::StatusOr<v1::ConverseResponse> first =
      Say("The first room on your left is the lab.");
  ASSERT_TRUE(first.ok()) << first.status();
  ASSERT_FALSE(first->questions().empty()) << first->reply();
  absl::StatusOr<v1::ConverseResponse> reply =
      Say("The archive is the third on the left.");
  ASSERT_TRUE(reply.ok()) << reply.status();
  EXPECT_EQ(map_.NameAt(10, 4), "archive") << reply->reply();
  EXPECT_EQ(map_.NameAt(6, 4), "") << reply->reply();
}

TEST_F(ConversationTest, ASideWithSeveralRoomsWithoutANameIsAskedWhole) {
  absl::StatusOr<v1::ConverseResponse> first =
      Say("The first room on your left is the lab.");
  ASSERT_TRUE(first.ok()) << first.status();
  ASSERT_EQ(first->questions_size(), 1) << first->reply();
  EXPECT_EQ(first->questions(0).kind(), v1::OpenQuestion::KIND_NAMES_OF_SIDE);
  EXPECT_EQ(first->questions(0).direction(), v1::DIRECTION_LEFT);
  EXPECT_THAT(
      first->reply(),
      HasSubstr("I see 3 doors there; I have no name for the second and "
                "third."));
  // The rooms without a name, nearest first.
  absl::StatusOr<v1::ConverseResponse> answer =
      Say("the library and then the archive");
  ASSERT_TRUE(answer.ok()) << answer.status();
  EXPECT_EQ(map_.NameAt(2, 4), "lab");
  EXPECT_EQ(map_.NameAt(6, 4), "library") << answer->reply();
  EXPECT_EQ(map_.NameAt(10, 4), "archive") << answer->reply();
}

TEST_F(ConversationTest,
       ALongMessageUnderstoodNotAtAllAsksForTheRoomsOfEachSide) {
  absl::StatusOr<v1::ConverseResponse> reply = Say(
      "Hello robot, nice to meet you. I am going to tell you all about this "
      "floor of ours, "
      "which has been the home of our team for a long while, so listen well.");
  ASSERT_TRUE(reply.ok()) << reply.status();
  ASSERT_GE(reply->questions_size(), 1) << reply->reply();
  EXPECT_EQ(reply->questions(0).kind(), v1::OpenQuestion::KIND_NAMES_OF_SIDE);
  EXPECT_THAT(reply->reply(), HasSubstr("none of them has a name yet"));
  // A greeting is no description: nothing is asked.
  absl::StatusOr<v1::ConverseResponse> hello = Say("Hello robot!");
  ASSERT_TRUE(hello.ok()) << hello.status();
  EXPECT_EQ(hello->questions_size(), 0) << hello->reply();
}

TEST_F(ConversationTest, ASideListedAgainWholeIsTheSide) {
  ASSERT_TRUE(
      Say("On your left are the lab, the library and the archive.").ok());
  absl::StatusOr<v1::ConverseResponse> reply =
      Say("You are in the corridor. Your list is not right. Left side: the "
          "lab, the study, the "
          "archive. Right side: the kitchen.");
  ASSERT_TRUE(reply.ok()) << reply.status();
  EXPECT_EQ(map_.NameAt(6, 4), "study") << reply->reply();
  EXPECT_FALSE(map::HasWord(*map_.snapshot().PlaceAt({6, 4}), "library"))
      << reply->reply();
  EXPECT_EQ(map_.NameAt(2, 4), "lab");
  EXPECT_EQ(map_.NameAt(10, 4), "archive");
}

TEST_F(ConversationTest, TheDoorListShowsEveryWordOfARoom) {
  absl::StatusOr<v1::ConverseResponse> reply =
      Say("On your left are the lab, which we call the den, the library and "
          "the archive.");
  ASSERT_TRUE(reply.ok()) << reply.status();
  EXPECT_THAT(reply->reply(), HasSubstr("1 lab (also den)"));
}

TEST_F(ConversationTest, ASideAnswerKeepsANameWithAndWhole) {
  ASSERT_TRUE(Say("The first room on your left is the lab.").ok());
  absl::StatusOr<v1::ConverseResponse> answer =
      Say("Bread and Butter, then the archive");
  ASSERT_TRUE(answer.ok()) << answer.status();
  EXPECT_EQ(map_.NameAt(6, 4), "Bread and Butter") << answer->reply();
  EXPECT_EQ(map_.NameAt(10, 4), "archive") << answer->reply();
}

TEST_F(ConversationTest, ADoorAskedAboutIsAnsweredByItsPositionAlone) {
  ASSERT_TRUE(Say("On your left are the lab and the library.").ok());
  // The archive's door is the one asked about: "third is ..." answers it.
  std::string question;
  for (const auto& [id, told] : map_.descriptions()) {
    for (const v1::OpenQuestion& q : told.questions()) question = q.text();
  }
  ASSERT_THAT(question, HasSubstr("last door on your left"));
  absl::StatusOr<v1::ConverseResponse> answer = Say("Third is the archive");
  ASSERT_TRUE(answer.ok()) << answer.status();
  EXPECT_EQ(map_.NameAt(10, 4), "archive") << answer->reply();
}

TEST_F(ConversationTest, NamesItCannotPlaceWaitAsAPendingDescription) {
  const int64_t before = map_.snapshot().version();
  absl::StatusOr<v1::ConverseResponse> reply =
      Say("The quiet study has a big window.");
  ASSERT_TRUE(reply.ok()) << reply.status();
  EXPECT_EQ(map_.snapshot().version(), before) << "nothing committed";
  ASSERT_THAT(map_.descriptions(), SizeIs(1));
  EXPECT_EQ(map_.descriptions().begin()->second.status(), "pending");
}

TEST_F(ConversationTest, AFailedCommitWritesNoDescriptionAndReturnsTheError) {
  map_.fail_commits = 1;
  const int64_t before = map_.snapshot().version();
  absl::StatusOr<v1::ConverseResponse> reply =
      Say("On your left are the lab, the library and the archive.");
  EXPECT_TRUE(absl::IsUnavailable(reply.status())) << reply.status();
  EXPECT_EQ(map_.snapshot().version(), before);
  EXPECT_THAT(map_.descriptions(), IsEmpty());
  EXPECT_EQ(map_.NameAt(2, 4), "");
  // The same message once the database is free again.
  ASSERT_TRUE(
      Say("On your left are the lab, the library and the archive.").ok());
  EXPECT_EQ(map_.NameAt(2, 4), "lab");
}

TEST_F(ConversationTest, AFailedDescriptionWriteIsAnErrorNotASilentLoss) {
  map_.fail_puts = 1;
  absl::StatusOr<v1::ConverseResponse> reply =
      Say("The quiet study has a big window.");
  EXPECT_TRUE(absl::IsUnavailable(reply.status())) << reply.status();
  EXPECT_THAT(map_.descriptions(), IsEmpty());
}

TEST_F(ConversationTest, ObjectsOfUnknownTypesAreStoredAndTheirTypeLearned) {
  const size_t known = words_.entries.size();
  absl::StatusOr<v1::ConverseResponse> reply =
      Say("The flux capacitor is in the kitchen.");
  ASSERT_TRUE(reply.ok()) << reply.status();
  ASSERT_THAT(map_.snapshot().objects(), SizeIs(1));
  EXPECT_EQ(map_.snapshot().objects().begin()->second.name(), "flux capacitor");
  EXPECT_EQ(words_.entries.size(), known + 1);
  absl::StatusOr<v1::ConverseResponse> where =
      Say("Where is the flux capacitor?");
  ASSERT_TRUE(where.ok()) << where.status();
  EXPECT_THAT(where->reply(), HasSubstr("kitchen"));
}

TEST_F(ConversationTest, NoUndoesTheLastMergeAndMarksItsDescription) {
  ASSERT_TRUE(
      Say("On your left are the lab, the library and the archive.").ok());
  const int64_t merged = map_.snapshot().version();
  absl::StatusOr<v1::ConverseResponse> no = Say("No, that is wrong.");
  ASSERT_TRUE(no.ok()) << no.status();
  EXPECT_EQ(map_.snapshot().version(), merged + 1);
  EXPECT_EQ(map_.NameAt(2, 4), "");
  EXPECT_EQ(map_.descriptions().begin()->second.status(), "undone");
  // Twice is refused with the reason.
  absl::StatusOr<v1::UndoMergeResponse> again = UndoMerge(map_, map_, merged);
  EXPECT_TRUE(absl::IsFailedPrecondition(again.status())) << again.status();
  EXPECT_THAT(std::string(again.status().message()),
              HasSubstr("undone already"));
}

TEST_F(ConversationTest, UndoRefusesWhatWasNotAMergeOrIsNotThereYet) {
  EXPECT_TRUE(absl::IsInvalidArgument(UndoMerge(map_, map_, 0).status()));
  EXPECT_TRUE(absl::IsNotFound(UndoMerge(map_, map_, 999).status()));
  EXPECT_TRUE(absl::IsFailedPrecondition(UndoMerge(map_, map_, 1).status()))
      << "version 1 added a place";
}

TEST_F(ConversationTest, AnOpenQuestionIsAnsweredInTheNextMessage) {
  // Only two of the three rooms on the left: the reply asks about the gap.
  absl::StatusOr<v1::ConverseResponse> first =
      Say("The first room on your left is the lab.");
  ASSERT_TRUE(first.ok()) << first.status();
  EXPECT_EQ(map_.NameAt(2, 4), "lab");
  ASSERT_FALSE(first->questions().empty()) << first->reply();
  const v1::OpenQuestion question = first->questions(0);
  EXPECT_EQ(question.speaker(), "ana");
  bool stored = false;
  for (const auto& [id, told] : map_.descriptions())
    stored |= told.questions_size() > 0;
  EXPECT_TRUE(stored) << "the question is kept with its description";

  absl::StatusOr<v1::ConverseResponse> answer = Say("the library");
  ASSERT_TRUE(answer.ok()) << answer.status();
  EXPECT_THAT(answer->parse().answered(), ::testing::Contains(question.id()))
      << answer->reply();
  bool still_open = false;
  for (const auto& [id, told] : map_.descriptions()) {
    for (const v1::OpenQuestion& q : told.questions())
      still_open |= q.id() == question.id();
  }
  EXPECT_FALSE(still_open);
}

TEST_F(ConversationTest, TimersAreToldOfParsesAndMerges) {
  int parses = 0, merges = 0;
  parts_.parse_timer = [&](std::chrono::steady_clock::time_point) { ++parses; };
  parts_.merge_timer = [&](std::chrono::steady_clock::time_point) { ++merges; };
  ASSERT_TRUE(
      Say("On your left are the lab, the library and the archive.").ok());
  EXPECT_EQ(parses, 1);
  EXPECT_EQ(merges, 1);
}

}  // namespace
}  // namespace hyselam::conversation
