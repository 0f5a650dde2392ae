// TopoParser: ordinary English about places and objects, to structure.
//
// Layers, each doing one thing: the tokenizer (words, numbers, punctuation,
// chat spellings and typos of closed-class words), the lexicon (closed-class
// and frame words as data, lexicon.txt), the chunker (names as open class,
// sides, positions, sizes, frame words), and the reader (clause readers over
// chunk types and one discourse state) which builds a Reading; this file
// turns it into v1::ParseResult at the edge. What the reader cannot use
// comes back as not-understood spans with a reason.
//
// Thread-safety: Parse is a pure function.
#ifndef HYSELAM_SERVER_LANGUAGE_PARSER_H_
#define HYSELAM_SERVER_LANGUAGE_PARSER_H_

#include <string>

#include "absl/strings/string_view.h"
#include "hyselam/v1/language.pb.h"
#include "server/language/reader.h"
#include "server/language/reading.h"

namespace hyselam::language {

// REQUIRES: valid UTF-8 (the caller checks limits and encoding).
v1::ParseResult Parse(absl::string_view text);

// As Parse, knowing the map's place names and the questions the speaker
// was asked: a short answer ("the second on the left") is read as the
// answer to them, and their ids come back in `answered` and `declined`.
v1::ParseResult Parse(absl::string_view text, const ReadContext& context);

// The API's form of a reading.
v1::ParseResult ToProto(const Reading& reading);

// The kind a place name says ("John's office" -> "office", "I-109" ->
// "room"), or "" when it says none.
std::string PlaceKind(absl::string_view name);

// True when a noun phrase names a place rather than an object: it ends in a
// place word ("kitchen", "room 204", "Sam's office") or is a room code.
bool IsPlaceLike(absl::string_view name);

// Clears every span in the result (tests compare parses without them).
void ClearSpans(v1::ParseResult* result);

}  // namespace hyselam::language

#endif  // HYSELAM_SERVER_LANGUAGE_PARSER_H_
