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

// What the reader may know before it reads: names the map already has
// (so "in Narnia" is read as a place), and what the speaker was just asked
// (so "the third one" answers "which door is the library?").
struct ReadContext {
  std::vector<std::string> known_places;
  // The open question the message may answer, if any.
  enum class Expecting : uint8_t { kNothing, kPlaceOfName, kNameOfRoom, kPlaceOfObject };
  Expecting expecting = Expecting::kNothing;
  std::string subject;         // kPlaceOfName, kPlaceOfObject: what was asked about
  Side side = Side::kNone;     // kNameOfRoom: the room asked about
  int order = 0;
};

// REQUIRES: valid UTF-8.
Reading Read(absl::string_view text, const ReadContext& context = {});

}  // namespace hyselam::language

#endif  // HYSELAM_SERVER_LANGUAGE_READER_H_
