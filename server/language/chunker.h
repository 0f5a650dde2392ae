// The chunker: tokens to typed chunks. A name is open class (any noun
// phrase the lexicon does not claim: "the quiet study", "Dr. Lee's office",
// "room 1.42", "the first aid room"); everything else is a chunk of a
// closed class: a side ("on your left-hand side"), a position ("the second
// door", "number 3", "the one before the last"), a size ("about 5 by 4 m"),
// a count ("three rooms"), a frame word (copula, existence, alias...) or
// punctuation. Hedges, fillers and greetings are dropped here.
#ifndef HYSELAM_SERVER_LANGUAGE_CHUNKER_H_
#define HYSELAM_SERVER_LANGUAGE_CHUNKER_H_

#include <string>
#include <vector>

#include "hyselam/v1/semantic_map.pb.h"
#include "server/language/lexicon.h"
#include "server/language/tokenizer.h"

namespace hyselam::language {

// A word as a string_view, so that comparing it with a literal checks the
// size first (std::string == const char* measures the literal each time);
// the chunker and the reader compare words a lot.
inline absl::string_view SV(const std::string& s) { return s; }

enum class Side : uint8_t { kNone, kLeft, kRight, kFront, kBehind };

enum class ChunkKind : uint8_t {
  kName,
  kSide,
  kPosition,
  kSize,
  kCount,
  kSequence,   // "then", "followed by"
  kCopula,     // "is", "lies", ":" is punctuation
  kExist,      // "there is", "you have", "has"
  kAlias,      // "also known as", "or"
  kCalled,     // "called", "named"
  kHere,       // "you are in"
  kThisPlace,  // "this is", "welcome to"
  kLabel,      // a note's key: "Object:", "Size:", "Alias:"
  kRelation,   // an object's relation: "on", "under", "next to"
  kOpposite,
  kBetween,
  kAfter,
  kBefore,
  kNextTo,
  kEndOf,
  kFarEnd,
  kNearEnd,
  kParity,
  kQuestion,
  kImperative,
  kLook,
  kYes,
  kNo,
  kPronoun,
  kConj,
  kNegation,
  kVerb,
  kPunct,
  kOther,      // a word of a class no reading uses here
};

const char* ChunkKindName(ChunkKind kind);

struct Chunk {
  ChunkKind kind = ChunkKind::kOther;
  int first = 0, last = 0;  // tokens [first, last)
  int begin = 0, end = 0;   // bytes of the message
  ClassSet classes;         // the lexicon classes of its words
  std::string lower;        // its words, lower case

  // kSide
  Side side = Side::kNone;
  // kPosition: 1-based from the robot, negative from the far end (-1 the
  // last), 0 with `middle`. `door_number` when said as a number ("door 3",
  // "#3", "3."), which odd/even numbering can turn into a side.
  int position = 0;
  bool middle = false;
  bool door_number = false;
  bool item_marker = false;  // "1." or "2)" starting a list item
  // kSize
  double width = 0, length = 0, area = 0;
  bool approximate = false;
  // kCount
  int count = 0;
  // kRelation
  v1::RelationWord relation = v1::RELATION_WORD_UNSPECIFIED;
  // kPunct
  Punct punct = Punct::kNone;
  // kParity: "odd" or "even".
  std::string value;

  // kName
  std::string text;         // as written, without a leading article
  int name_begin = 0;       // where the name starts, after the article
  bool has_article = false;
  bool indefinite = false;  // "a", "an", "some"
  bool owned = false;       // after "your", "my", "our", "her"...
  bool quoted = false;
  bool capitalized = false;   // some word after the first is capitalised
  bool place_head = false;    // ends in a place word: "kitchen", "room 3"
  bool furniture = false;     // ends in a furniture word
  bool corridor = false;      // "the corridor", "main hallway"
  bool generic = false;       // only "room", "door", "one", "office"...
  bool code = false;          // "I-109", "3.04", "B12"
  bool number = false;        // only a number: "204"
  std::string head;           // its last word, lower case
  std::string kind_word;      // what it is: "kitchen", "room", "office"
  int words = 0;
};

// REQUIRES: `tokens` from Tokenize of `text`.
std::vector<Chunk> ChunkTokens(absl::string_view text, const std::vector<Token>& tokens);

// A short picture of the chunks, for tests and debugging: "NAME(kitchen)
// SIDE(left) ...".
std::string DebugString(const std::vector<Chunk>& chunks);

// The kind a name says ("John's office" -> "office", "I-109" -> "room"), or
// "" when it says none.
std::string KindOfName(absl::string_view name);

// True when a word could be a room code ("I-109", "B12", "2.14").
bool IsRoomCode(absl::string_view word);

}  // namespace hyselam::language

#endif  // HYSELAM_SERVER_LANGUAGE_CHUNKER_H_
