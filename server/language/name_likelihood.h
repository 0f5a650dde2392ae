// How much a phrase looks like the name of a place, from its words alone.
//
// A reading can take a few words for a room that name nothing ("planted
// closer together", "likewise", "the blue door", "the audience"). The
// merge weighs each said name by this likelihood, so when a side of the
// corridor gets more names than it has rooms, or two names one position,
// the words that look least like a place's name are the ones left out (and
// asked about); a phrase that is no noun at all is put on no room.
//
// The head word (the last, or the one before "of") decides: a code or a
// number, a possessive ("Dr. Ito's office") or a place word of the lexicon
// or of WordNet ("pantry", "airlock") is a place's name; a capitalised
// name may be anything ("Narnia", "the Kiln"); a thing ("tray"), a person
// ("fool") or a word that is no noun ("together") is less and less likely.
//
// Thread-safety: the tables are built once and immutable afterwards.
#ifndef HYSELAM_SERVER_LANGUAGE_NAME_LIKELIHOOD_H_
#define HYSELAM_SERVER_LANGUAGE_NAME_LIKELIHOOD_H_

#include "absl/strings/string_view.h"

namespace hyselam::language {

// What WordNet's commonest senses of a word are (word_senses_gen.cc).
enum class WordSense : char {
  kUnknown = 0,   // not in WordNet, or a noun of another kind
  kPlace = 'P',   // a room, a building, a chamber
  kThing = 'T',   // furniture, a container, a device
  kPerson = 'H',  // a person
  kAdverbOrVerb = 'V',
  kAdjective = 'A',
};

// `word` in lower case; plural nouns are read as their singular.
WordSense SenseOf(absl::string_view word);

// Whether a word (lower case) only tells a room's size or worth: "big",
// "small", "decent", "lovely". With a generic room word ("big room",
// "decent space") it describes a room and names none.
bool DescribesSizeOrWorth(absl::string_view word);

// Whether the phrase calls a person, or greets one: "Uncle Mike", "Dr.
// Varga", "Dad", "Hi Priya" (not "Dr. Ito's office").
bool NamesPerson(absl::string_view name);

// In (0, 1]; 0 for an empty phrase. Below kNoName the phrase names no place.
double NameLikelihood(absl::string_view name);
inline constexpr double kNoName = 0.2;
// Below this a phrase is a common word or a clause, not a room's name
// ("meeting", "the report", "tiptoe", "clear water"): the reader does not
// put it in a side's order. Measured on four rounds of testers' texts:
// every placed phrase below it but one was no room's name (101 of 102).
inline constexpr double kPlainWord = 0.7;
// What a name the reading doubts (PlaceFact::weak_name) is given: below
// the merge's minimum, so it goes on no room and is asked about.
inline constexpr double kWeakName = 0.5;

}  // namespace hyselam::language

#endif  // HYSELAM_SERVER_LANGUAGE_NAME_LIKELIHOOD_H_
