// The name likelihood on names testers invented and on words that name
// nothing, as readings have taken them for rooms.

#include "server/language/name_likelihood.h"

#include <gtest/gtest.h>

namespace hyselam::language {
namespace {

TEST(WordSenseTest, ReadsWordNetsSenses) {
  EXPECT_EQ(SenseOf("pantry"), WordSense::kPlace);
  EXPECT_EQ(SenseOf("airlock"), WordSense::kPlace);
  EXPECT_EQ(SenseOf("labs"), WordSense::kPlace);  // a plural as its singular
  EXPECT_EQ(SenseOf("tray"), WordSense::kThing);
  EXPECT_EQ(SenseOf("door"), WordSense::kThing);  // a barrier, not a place
  EXPECT_EQ(SenseOf("fool"), WordSense::kPerson);
  EXPECT_EQ(SenseOf("likewise"), WordSense::kAdverbOrVerb);
  EXPECT_EQ(SenseOf("xqzzy"), WordSense::kUnknown);
}

TEST(NameLikelihoodTest, NamesOfPlacesAreLikely) {
  for (const char* name :
       {"B-214", "room 1.42", "Lab 2", "Bay A", "Dr. Nakamura's office",
        "the quiet study room", "the orangery", "the sweatbox", "the hub",
        "vault of second editions", "the fika room"}) {
    EXPECT_GE(NameLikelihood(name), 0.95) << name;
  }
  // Proper names may be anything.
  for (const char* name :
       {"Narnia", "the Kiln", "Bramble", "the Last Chance Lounge"}) {
    EXPECT_GE(NameLikelihood(name), 0.9) << name;
  }
  // A noun nobody listed is a possible name.
  EXPECT_NEAR(NameLikelihood("the bilge"), 0.65, 1e-9);
}

TEST(NameLikelihoodTest, WordsThatNameNothingAreUnlikely) {
  EXPECT_LT(NameLikelihood("planted closer together"), kNoName);
  EXPECT_LT(NameLikelihood("likewise"), kNoName);
  EXPECT_LT(NameLikelihood("known unto"), kNoName);
  EXPECT_GE(NameLikelihood("Goods In"), kPlainWord);  // in capitals, a name
  EXPECT_LT(NameLikelihood("i.e."), kNoName);
  EXPECT_LT(NameLikelihood("Cmdr"), kNoName);  // a title alone
  EXPECT_EQ(NameLikelihood(""), 0);
  EXPECT_EQ(NameLikelihood("  , "), 0);
}

// Whom one calls or greets is a person: "Uncle Mike", "Hi Priya"; a place
// of theirs, or a place named after one, is a room.
TEST(NameLikelihoodTest, PeopleAreNoRooms) {
  for (const char* person : {"Uncle Mike", "Dr. Varga", "Dad", "Hi Priya", "Ma'am Connie"}) {
    EXPECT_TRUE(NamesPerson(person)) << person;
    EXPECT_LT(NameLikelihood(person), 0.3) << person;
  }
  for (const char* place : {"Dr. Ito's office", "Dad's Den", "Turing", "Mr Fox Room"}) {
    EXPECT_FALSE(NamesPerson(place)) << place;
    EXPECT_GE(NameLikelihood(place), kPlainWord) << place;
  }
}

// "Think Tank", "IT Helpdesk": capitals make a name even of a verb or a
// grammar word; in lower case they make a clause.
TEST(NameLikelihoodTest, CapitalisedWordsBeforeTheHeadAreTheName) {
  for (const char* name : {"Think Tank", "IT Helpdesk", "Merge Conflict Room", "Podcast Booth",
                           "lab two", "Studio Eleven"}) {
    EXPECT_GE(NameLikelihood(name), kPlainWord) << name;
  }
  EXPECT_LT(NameLikelihood("smells like toner"), kPlainWord);
  EXPECT_LT(NameLikelihood("tiptoe"), kPlainWord);
  EXPECT_LT(NameLikelihood("meeting"), kPlainWord);
}

// "Marketing Den - big room, lots of space": a room described, not named.
TEST(NameLikelihoodTest, ARoomWordWithWordsOfSizeOnlyDescribes) {
  EXPECT_LT(NameLikelihood("big room"), kNoName);
  EXPECT_LT(NameLikelihood("same room"), kNoName);
  EXPECT_LT(NameLikelihood("compact little space"), kNoName);
  // Words that name: a quality of its own, capitals, a place word.
  EXPECT_GE(NameLikelihood("quiet room"), kNoName);
  EXPECT_GE(NameLikelihood("dark room"), kNoName);
  EXPECT_GE(NameLikelihood("Big Room"), kNoName);
  EXPECT_GE(NameLikelihood("big kitchen"), kNoName);
  // A kind of room with words of size only ranks below a name.
  EXPECT_LT(NameLikelihood("big meeting room"), kPlainWord);
  EXPECT_LT(NameLikelihood("wee office"), kPlainWord);
  EXPECT_GE(NameLikelihood("Big Meeting Room"), kPlainWord);
  EXPECT_GE(NameLikelihood("quiet meeting room"), kPlainWord);
}

TEST(NameLikelihoodTest, ThingsAndPeopleRankBelowPlaces) {
  const double place = NameLikelihood("the pantry");
  const double thing = NameLikelihood("the seedling tray");
  const double furniture = NameLikelihood("the bed");
  const double person = NameLikelihood("the iron servant");
  EXPECT_GT(place, thing);
  EXPECT_GT(thing, person);
  EXPECT_GT(furniture, person);
  EXPECT_GE(person,
            kNoName);  // less likely, still placed when nothing competes
  // A verb or a preposition inside makes a clause of it.
  EXPECT_LT(NameLikelihood("smells like toner"), NameLikelihood("the toner"));
}

}  // namespace
}  // namespace hyselam::language
