// The reader: chunks to a Reading. Each sentence is read by a few clause
// readers over chunk types (confirmations, questions, missions, PlaceMan
// statements, the robot's place, object frames, and places with their
// sides, positions, aliases and sizes); what they leave is reported as not
// understood. The discourse state (the side being told, which end positions
// count from, door numbering, the last place and object mentioned, pending
// relations) is one explicit struct carried from sentence to sentence.
#ifndef HYSELAM_SERVER_LANGUAGE_READER_H_
#define HYSELAM_SERVER_LANGUAGE_READER_H_

#include <string>
#include <vector>

#include "absl/strings/string_view.h"
#include "server/language/reading.h"

namespace hyselam::language {

// The reasons of not-understood spans that say only that nothing in them was
// about places: a reply counts these rather than quoting each.
inline constexpr char kNoStatementReason[] =
    "not a statement about places, objects or missions that I know";
inline constexpr char kHeadingReason[] = "a heading";

// A question the speaker was asked and may be answering.
struct Expectation {
  enum class Kind : uint8_t {
    kPlaceOfName,
    kNameOfRoom,
    kPlaceOfObject,
    kNamesOfSide
  };
  Kind kind = Kind::kPlaceOfName;
  std::string id;       // the question's id
  std::string subject;  // kPlaceOfName, kPlaceOfObject: what was asked about
  Side side = Side::kNone;  // kNameOfRoom: the room asked about; kPlaceOfName:
  int order = 0;  // the side, when it is known; kNamesOfSide: the side
};

// What the reader may know before it reads: names the map already has
// (so "in Narnia" is read as a place), and what the speaker was just asked
// (so "right, the third one" answers "which door is the library?").
struct ReadContext {
  std::vector<std::string> known_places;
  // Open questions, the one asked first first.
  std::vector<Expectation> expecting;
};

// REQUIRES: valid UTF-8.
Reading Read(absl::string_view text, const ReadContext& context = {});

// The sentence a short answer completes: "right, third one" to "which door
// is the library?" reads as "The library is right, third one"; "the den" to
// "what is the third room on your left called?" as "The third room on your
// left is the den". Empty when the answer says who it is about already.
std::string CompleteAnswer(absl::string_view answer, const Expectation& expectation);

}  // namespace hyselam::language

#endif  // HYSELAM_SERVER_LANGUAGE_READER_H_
