#include "server/common/text.h"

#include <gtest/gtest.h>

namespace hyselam {
namespace {

TEST(NameKeyTest, IgnoresCaseArticlesSpacesAndTrailingPunctuation) {
  EXPECT_EQ(NameKey("The Kitchen"), "kitchen");
  EXPECT_EQ(NameKey("  the   living  room. "), "living room");
  EXPECT_EQ(NameKey("A lab"), "lab");
  EXPECT_EQ(NameKey("Theatre"), "theatre") << "'the' only as a whole word";
  EXPECT_EQ(NameKey("the nurses' station"), NameKey("nurses station"));
  EXPECT_EQ(NameKey("Dr. Lee's office"), NameKey("dr lee's office"));
  EXPECT_NE(NameKey("John's office"), NameKey("Johns office")) << "only a plural's apostrophe";
}

TEST(NameKeyTest, JoinsAWordWithTheNumberAfterIt) {
  EXPECT_EQ(NameKey("Room 3"), NameKey("room3"));
  EXPECT_EQ(NameKey("office 12"), "office12");
  EXPECT_NE(NameKey("room A"), NameKey("rooma"));
}

TEST(NameKeyTest, CurlyApostrophesAreStraight) {
  EXPECT_EQ(NameKey("John\xE2\x80\x99s office"), NameKey("john's office"));
}

TEST(SameNameTest, RoomCodesMatchWithOrWithoutRoom) {
  EXPECT_TRUE(SameName("room I-109", "I-109"));
  EXPECT_TRUE(SameName("i-109", "Room I-109"));
  EXPECT_FALSE(SameName("room 204", "204")) << "a bare number is not a code";
  EXPECT_FALSE(SameName("room A", "A"));
}

TEST(SameNameTest, SpelledNumbersMatchDigits) {
  EXPECT_TRUE(SameName("room one point oh seven", "Room 1.07"));
  EXPECT_TRUE(SameName("lab twenty two", "lab 22"));
  EXPECT_TRUE(SameName("bedroom two", "Bedroom 2"));
  EXPECT_FALSE(SameName("bedroom two", "bedroom 3"));
}

TEST(SameNameTest, OwnersMatchWithOrWithoutTitleAndOf) {
  EXPECT_TRUE(SameName("Halvorsen's office", "Professor Halvorsen's office"));
  EXPECT_TRUE(SameName("the office of Dr. Albrecht", "Dr. Albrecht's office"));
  EXPECT_TRUE(SameName("the office from Dr. Albrecht", "Albrecht's office"));
  EXPECT_TRUE(SameName("office of the dean", "the dean's office"));
  EXPECT_FALSE(SameName("Halvorsen's office", "Petrakis's office"));
  EXPECT_FALSE(SameName("Dr. Smith", "Smith")) << "a person is not a place";
}

TEST(ValidateTextTest, AcceptsUtf8AndRejectsControlsAndBadBytes) {
  EXPECT_TRUE(ValidateText("caf\xC3\xA9 \xE2\x82\xAC\tok\n", "text").ok());
  EXPECT_EQ(ValidateText(std::string("a\0b", 3), "text").code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(ValidateText("bell\x07", "text").code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(ValidateText("\xC3", "text").code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(ValidateText("\xC0\xAF", "text").code(), absl::StatusCode::kInvalidArgument)
      << "overlong encoding";
  EXPECT_EQ(ValidateText("\xED\xA0\x80", "text").code(), absl::StatusCode::kInvalidArgument)
      << "surrogate";
}

TEST(ValidateNameTest, EmptyAndBlankNamesAreRefused) {
  EXPECT_FALSE(ValidateName("", "name").ok());
  EXPECT_FALSE(ValidateName("   ", "name").ok());
  EXPECT_TRUE(ValidateName("room 204", "name").ok());
  EXPECT_FALSE(ValidateName(std::string(201, 'a'), "name").ok());
}

}  // namespace
}  // namespace hyselam
