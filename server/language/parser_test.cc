// The parser on sentences written for these tests, each with its whole
// expected parse; and its behaviour on spans, codes and odd input.

#include "server/language/parser.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "google/protobuf/text_format.h"
#include "google/protobuf/util/message_differencer.h"

namespace hyselam::language {
namespace {

struct Case {
  const char* text;
  const char* expected;  // v1::ParseResult in text format
};

#include "server/language/parser_test_cases.inc"

void PrintTo(const Case& c, std::ostream* out) { *out << '"' << c.text << '"'; }

class ParserCaseTest : public ::testing::TestWithParam<Case> {};

TEST_P(ParserCaseTest, ParsesExactly) {
  const Case& c = GetParam();
  v1::ParseResult expected;
  ASSERT_TRUE(google::protobuf::TextFormat::ParseFromString(c.expected, &expected)) << c.expected;
  v1::ParseResult actual = Parse(c.text);
  ClearSpans(&actual);
  // The name likelihood is a score of the words, tested on its own
  // (name_likelihood_test.cc); the cases say what was read.
  if (actual.has_description()) {
    for (v1::HumanPlace& place : *actual.mutable_description()->mutable_places()) {
      place.clear_name_likelihood();
    }
  }
  // One line each, so that a failure reads at a glance.
  google::protobuf::TextFormat::Printer printer;
  printer.SetSingleLineMode(true);
  std::string printed, wanted;
  printer.PrintToString(actual, &printed);
  printer.PrintToString(expected, &wanted);
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(expected, actual))
      << "text: " << c.text << "\nwanted: " << wanted << "\nparsed: " << printed;
}

INSTANTIATE_TEST_SUITE_P(Sentences, ParserCaseTest, ::testing::ValuesIn(kCases));

TEST(ParserTest, HoldsAtLeastEightySentences) {
  EXPECT_GE(sizeof(kCases) / sizeof(kCases[0]), 80u);
}

TEST(ParserTest, SpansPointAtTheWordsInTheMessage) {
  const std::string text = "Hi robot! On your left you have the kitchen. Where is the red mug?";
  const v1::ParseResult result = Parse(text);
  ASSERT_EQ(result.description().places_size(), 1);
  const v1::TextSpan& span = result.description().places(0).span();
  EXPECT_EQ(text.substr(span.begin(), span.end() - span.begin()), "kitchen");
  ASSERT_EQ(result.questions_size(), 1);
  const v1::TextSpan& question = result.questions(0).span();
  EXPECT_EQ(text.substr(question.begin(), question.end() - question.begin()),
            "Where is the red mug");
}

TEST(ParserTest, NotUnderstoodPartsAreReportedNotDropped) {
  const std::string text = "On your left is the lab. Flibber the jabberwock. Go to the lab.";
  const v1::ParseResult result = Parse(text);
  ASSERT_EQ(result.not_understood_size(), 1);
  EXPECT_EQ(result.not_understood(0).text(), "Flibber the jabberwock");
  const v1::TextSpan& span = result.not_understood(0).span();
  EXPECT_EQ(text.substr(span.begin(), span.end() - span.begin()), "Flibber the jabberwock");
  EXPECT_FALSE(result.not_understood(0).reason().empty());
  EXPECT_EQ(result.missions_size(), 1);
}

const v1::HumanPlace* FindPlace(const v1::ParseResult& result, const std::string& name) {
  for (const v1::HumanPlace& place : result.description().places()) {
    if (place.name() == name) return &place;
  }
  return nullptr;
}

// Names the reading doubts keep their slot and get a likelihood below the
// merge's minimum (0.7): a number alone or before words, and where the
// writer title-cases the rooms' names, lower case, sentence case and
// capitals ("HR" is a name).
TEST(ParserTest, DoubtedNamesKeepTheirSlotWithALowLikelihood) {
  struct DoubtCase {
    std::string text, doubted, kept;
  };
  const std::string mixed =
      "On the left: first the Kestrel Room, then the meeting room, then 207. On the right: "
      "Payroll, then Room 2.11.";
  const std::vector<DoubtCase> cases = {
      {mixed, "meeting room", "Kestrel Room"},
      {mixed, "207", "Room 2.11"},
      {"On the left: the Kestrel Room, then Lab coats. On the right: Payroll.", "Lab coats",
       "Payroll"},
      {"On the left: the Kestrel Room, then HAZARDS IDENTIFIED, then HR. On the right: Payroll.",
       "HAZARDS IDENTIFIED", "HR"},
      {"On the left: the Kestrel Room, then 2 pcs, then 4-A. On the right: Payroll.", "2 pcs",
       "4-A"},
      {"On the left: the Kestrel Room, then Exhale. On the right: Payroll.", "Exhale",
       "Payroll"},
  };
  for (const DoubtCase& c : cases) {
    const v1::ParseResult result = Parse(c.text);
    const v1::HumanPlace* doubted = FindPlace(result, c.doubted);
    const v1::HumanPlace* kept = FindPlace(result, c.kept);
    ASSERT_NE(doubted, nullptr) << c.text;
    ASSERT_NE(kept, nullptr) << c.text;
    EXPECT_LT(doubted->name_likelihood(), 0.7) << c.doubted;
    EXPECT_GE(kept->name_likelihood(), 0.7) << c.kept;
  }
  // The doubted keep their slots in the side's order.
  const v1::ParseResult result = Parse(mixed);
  ASSERT_NE(FindPlace(result, "meeting room"), nullptr);
  ASSERT_NE(FindPlace(result, "207"), nullptr);
  EXPECT_EQ(FindPlace(result, "meeting room")->order(), 2);
  EXPECT_EQ(FindPlace(result, "207")->order(), 3);
  // A writer who writes every name in lower case names rooms so.
  const v1::ParseResult lower =
      Parse("on the left the kitchen then the mail room. on the right the snack cave");
  ASSERT_EQ(lower.description().places_size(), 3);
  for (const v1::HumanPlace& place : lower.description().places()) {
    EXPECT_GE(place.name_likelihood(), 0.7) << place.name();
  }
}

// Another name is kept only when it could name a place.
TEST(ParserTest, AliasesThatNameNoPlaceAreLeftOut) {
  for (const std::string alias : {"12", "cancel", "Mrs Achterberg"}) {
    const v1::ParseResult result =
        Parse("First on the left is the Kestrel Room, also known as " + alias + ".");
    ASSERT_EQ(result.description().places_size(), 1) << alias;
    EXPECT_EQ(result.description().places(0).aliases_size(), 0) << alias;
  }
  const v1::ParseResult hall =
      Parse("First on the left is the Kestrel Room, also known as the big hall.");
  ASSERT_EQ(hall.description().places_size(), 1);
  ASSERT_EQ(hall.description().places(0).aliases_size(), 1);
  EXPECT_EQ(hall.description().places(0).aliases(0), "big hall");
}

TEST(ParserTest, EmptyAndGreetingOnlyMessagesSayNothing) {
  EXPECT_EQ(Parse("").sentences(), 0);
  const v1::ParseResult hello = Parse("Hi robot!");
  EXPECT_EQ(hello.sentences(), 0);
  EXPECT_EQ(hello.not_understood_size(), 0);
  EXPECT_FALSE(hello.has_description());
}

TEST(ParserTest, CasePunctuationAndCurlyApostrophes) {
  const v1::ParseResult a = Parse("ROBOT, YOU ARE IN THE KITCHEN!!!");
  ASSERT_EQ(a.namings_size(), 1);
  EXPECT_EQ(a.namings(0).name(), "KITCHEN");
  const v1::ParseResult b = Parse("we\xE2\x80\x99re in John\xE2\x80\x99s office");
  ASSERT_EQ(b.namings_size(), 1);
  EXPECT_EQ(b.namings(0).kind(), "office");
}

TEST(PlaceWordsTest, KindsAndPlaceLikeNames) {
  EXPECT_EQ(PlaceKind("John's office"), "office");
  EXPECT_EQ(PlaceKind("I-109"), "room");
  EXPECT_EQ(PlaceKind("room 204"), "room");
  EXPECT_EQ(PlaceKind("lab 3"), "lab");
  EXPECT_EQ(PlaceKind("the living room"), "living room");
  EXPECT_EQ(PlaceKind("red mug"), "");
  EXPECT_TRUE(IsPlaceLike("B-12"));
  EXPECT_TRUE(IsPlaceLike("Sam's office"));
  EXPECT_FALSE(IsPlaceLike("table"));
  EXPECT_FALSE(IsPlaceLike("PC monitor"));
}

ReadContext Asked(Expectation::Kind kind, const std::string& id, const std::string& subject,
                  Side side = Side::kNone, int order = 0) {
  ReadContext context;
  Expectation e;
  e.kind = kind;
  e.id = id;
  e.subject = subject;
  e.side = side;
  e.order = order;
  context.expecting.push_back(e);
  return context;
}

TEST(AnswerTest, ShortAnswersAreCompletedWithTheQuestion) {
  const v1::ParseResult r = Parse("third one", Asked(Expectation::Kind::kPlaceOfName, "q_1",
                                                     "library", Side::kLeft));
  ASSERT_EQ(r.answered_size(), 1);
  EXPECT_EQ(r.answered(0), "q_1");
  ASSERT_EQ(r.description().places_size(), 1);
  EXPECT_EQ(r.description().places(0).direction(), v1::DIRECTION_LEFT);
  EXPECT_EQ(r.description().places(0).order(), 3);
  const v1::ParseResult right = Parse("right, the third one", Asked(Expectation::Kind::kPlaceOfName,
                                                                   "q_1", "library", Side::kLeft));
  ASSERT_EQ(right.answered_size(), 1);
  ASSERT_EQ(right.description().places_size(), 1);
  EXPECT_EQ(right.description().places(0).order(), 3);
}

TEST(AnswerTest, APositionIsNoNameForTheRoomBehindADoor) {
  ReadContext context = Asked(Expectation::Kind::kNameOfRoom, "q_1", "", Side::kLeft, 2);
  EXPECT_EQ(Parse("the first one", context).answered_size(), 0);
  const v1::ParseResult named = Parse("that's the pantry", context);
  ASSERT_EQ(named.answered_size(), 1);
  ASSERT_EQ(named.description().places_size(), 1);
  EXPECT_EQ(named.description().places(0).name(), "pantry");
}

TEST(AnswerTest, ASentenceThatNamesTheRoomGivesItsNameNotItsWords) {
  ReadContext context = Asked(Expectation::Kind::kNameOfRoom, "q_1", "", Side::kLeft, 2);
  const v1::ParseResult r = Parse("There is a room called the den.", context);
  ASSERT_EQ(r.answered_size(), 1);
  ASSERT_EQ(r.description().places_size(), 1);
  EXPECT_EQ(r.description().places(0).name(), "den");
  EXPECT_EQ(r.description().places(0).direction(), v1::DIRECTION_LEFT);
  EXPECT_EQ(r.description().places(0).order(), 2);
}

TEST(AnswerTest, ANoInsideAnAnswerIsAboutTheQuestionNotTheLastMerge) {
  ReadContext context = Asked(Expectation::Kind::kPlaceOfName, "q_1", "bicycle room", Side::kLeft);
  const v1::ParseResult r =
      Parse("No, the bicycle room is not at the left, it is on your right, the second door.",
            context);
  EXPECT_EQ(r.confirmations_size(), 0);
  // Alone, "no" still takes the last merge back.
  const v1::ParseResult alone = Parse("no, wrong", context);
  ASSERT_EQ(alone.confirmations_size(), 1);
  EXPECT_FALSE(alone.confirmations(0).affirmative());
}

TEST(AnswerTest, NotARoomDeclinesTheQuestionAboutIt) {
  ReadContext context = Asked(Expectation::Kind::kPlaceOfName, "q_1", "audience");
  context.expecting.push_back(context.expecting[0]);
  context.expecting[1].id = "q_2";
  context.expecting[1].subject = "Kevin's office";
  const v1::ParseResult r = Parse("Ha, the audience isn't a room, buddy, that was you.", context);
  ASSERT_EQ(r.declined_size(), 1);
  EXPECT_EQ(r.declined(0), "q_1");
  EXPECT_EQ(r.confirmations_size(), 0);
}

}  // namespace
}  // namespace hyselam::language
