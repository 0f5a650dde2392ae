// TopoParser: ordinary English about places and objects, to structure.
//
// A deterministic grammar written for the things people tell robots:
// descriptions of a floor around the robot ("on your left you have the
// kitchen, and then room A"), namings of the robot's place ("this is the
// lab"), PlaceMan statements (virtual places, glass walls), object facts,
// questions, missions and confirmations. A clause no rule reads but that
// names a side gets a looser reading: the side, positions ("number two",
// "last") and the names between the words of the frame ("Going down your
// left: A, B and C"). What it cannot use comes back as not-understood spans
// with a reason.
//
// Thread-safety: Parse is a pure function.
#ifndef HYSELAM_SERVER_LANGUAGE_PARSER_H_
#define HYSELAM_SERVER_LANGUAGE_PARSER_H_

#include <string>

#include "absl/strings/string_view.h"
#include "hyselam/v1/language.pb.h"

namespace hyselam::language {

// REQUIRES: valid UTF-8 (the caller checks limits and encoding).
v1::ParseResult Parse(absl::string_view text);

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
