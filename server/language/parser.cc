#include "server/language/parser.h"

#include <algorithm>
#include <cctype>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "absl/types/span.h"
#include "server/common/text.h"
#include "server/language/tokenizer.h"

namespace hyselam::language {
namespace {

using v1::Direction;
using v1::RelationWord;

// ---------------------------------------------------------------------------
// Vocabulary.

// Words that name a kind of place; the last word of a place's name is
// usually one ("the living room", "John's office", "lab 3").
const std::set<std::string>& PlaceWords() {
  static const auto* words = new std::set<std::string>{
      "room", "rooms", "corridor", "hallway", "hall", "corridors", "kitchen", "bathroom",
      "toilet", "toilets", "restroom", "wc", "office", "offices", "lab", "laboratory",
      "library", "lounge", "gym", "reception", "archive", "archives", "storage", "store",
      "storeroom", "workshop", "garage", "garden", "lobby", "entrance", "foyer", "stairs",
      "staircase", "stairwell", "elevator", "lift", "bedroom", "closet", "cafeteria",
      "canteen", "studio", "classroom", "auditorium", "warehouse", "pantry", "balcony",
      "terrace", "basement", "attic", "cellar", "den", "study", "nursery", "shower",
      "laundry", "hangar", "atrium", "passage", "area", "place", "spot", "zone", "space",
      "wing", "suite", "cubicle", "booth", "ward", "theatre", "theater", "bar", "shop",
      "pharmacy", "clinic", "chapel", "dormitory"};
  return *words;
}

// Two-word kinds, kept whole ("living room" is a kind, not a room).
const std::set<std::string>& PlacePhrases() {
  static const auto* phrases = new std::set<std::string>{
      "living room", "dining room", "meeting room", "server room", "copy room", "print room",
      "storage room", "conference room", "waiting room", "control room", "break room",
      "class room", "rest room", "changing room", "locker room", "computer room",
      "mail room", "board room", "boiler room", "store room", "utility room", "guest room",
      "tea room", "coffee room", "staff room", "quiet room", "sitting room", "family room",
      "laundry room", "charging place", "charger place", "charging station"};
  return *phrases;
}

bool IsRoomCode(absl::string_view word) {
  // "1st", "2nd", "3rd", "4th" are positions, not codes.
  if (word.size() >= 3) {
    const std::string suffix = absl::AsciiStrToLower(word.substr(word.size() - 2));
    bool digits = true;
    for (char c : word.substr(0, word.size() - 2)) digits &= std::isdigit(static_cast<unsigned char>(c)) != 0;
    if (digits && (suffix == "st" || suffix == "nd" || suffix == "rd" || suffix == "th")) return false;
  }
  // I-109, B12, 2.14: letters and digits mixed, or a number with a dot.
  int letters = 0, digits = 0, others = 0;
  for (char c : word) {
    if (std::isalpha(static_cast<unsigned char>(c))) ++letters;
    else if (std::isdigit(static_cast<unsigned char>(c))) ++digits;
    else if (c == '-' || c == '.') continue;
    else ++others;
  }
  return others == 0 && digits > 0 && letters <= 2 && (letters > 0 || word.find_first_of("-.") != absl::string_view::npos);
}

// Words that end a noun phrase.
const std::set<std::string>& NameStops() {
  static const auto* words = new std::set<std::string>{
      "and", "then", "followed", "is", "are", "was", "were", "also", "with", "which", "that",
      "who", "where", "in", "on", "at", "to", "from", "next", "near", "beside", "behind",
      "under", "over", "inside", "by", "of", "there", "you", "we", "it", "has", "have",
      "measures", "measure", "lies", "lie", "stands", "connects", "connected", "leads",
      "opens", "or", "but", "after", "before", "right", "left", "into", "onto", "for",
      "aka", "called", "known", "as", "between", "above", "below", "beneath", "underneath",
      "close", "opposite", "across", "sits", "can", "will", "must", "should", "if", "when",
      "so", "plus", "a", "an", "the", "this", "these", "those", "your", "my", "our", "its",
      "their", "his", "her", "some", "any", "now", "currently", "here", "today", "please",
      "too", "again", "finally", "up", "facing", "looking", "heading", "beyond", "past",
      "contains", "holds", "houses", "keeps", "comes", "come", "follows", "located", "situated",
      "rests", "lives", "hangs", "alias", "nickname", "shall", "may", "might", "would",
      "could", "additionally", "alternatively", "bears", "termed", "housed", "installed",
      "goes", "doubles"};
  return *words;
}

const std::set<std::string>& Articles() {
  static const auto* words = new std::set<std::string>{"the", "a", "an"};
  return *words;
}

struct RelationPhrase {
  const char* words;
  RelationWord relation;
};

// Longest first: "on the left of" before "on".
const std::vector<RelationPhrase>& RelationPhrases() {
  static const auto* phrases = new std::vector<RelationPhrase>{
      {"on the left hand side of", v1::RELATION_LEFT},
      {"on the right hand side of", v1::RELATION_RIGHT},
      {"on the left side of", v1::RELATION_LEFT},
      {"on the right side of", v1::RELATION_RIGHT},
      {"to the left of", v1::RELATION_LEFT},
      {"to the right of", v1::RELATION_RIGHT},
      {"on the left of", v1::RELATION_LEFT},
      {"on the right of", v1::RELATION_RIGHT},
      {"at the left of", v1::RELATION_LEFT},
      {"at the right of", v1::RELATION_RIGHT},
      {"in front of", v1::RELATION_IN_FRONT_OF},
      {"on top of", v1::RELATION_TOP},
      {"at the top of", v1::RELATION_TOP},
      {"on the top of", v1::RELATION_TOP},
      {"inside of", v1::RELATION_INSIDE},
      {"next to", v1::RELATION_NEXT_TO},
      {"close to", v1::RELATION_NEAR},
      {"near to", v1::RELATION_NEAR},
      {"left of", v1::RELATION_LEFT},
      {"right of", v1::RELATION_RIGHT},
      {"underneath", v1::RELATION_UNDER},
      {"beneath", v1::RELATION_UNDER},
      {"below", v1::RELATION_UNDER},
      {"under", v1::RELATION_UNDER},
      {"above", v1::RELATION_OVER},
      {"over", v1::RELATION_OVER},
      {"onto", v1::RELATION_ON},
      {"upon", v1::RELATION_ON},
      {"on", v1::RELATION_ON},
      {"from the top of", v1::RELATION_TOP},
      {"from", v1::RELATION_ON},  // "you can pick up a pen from the desk"
      {"inside", v1::RELATION_INSIDE},
      {"within", v1::RELATION_INSIDE},
      {"in", v1::RELATION_IN},
      {"at", v1::RELATION_AT},
      {"behind", v1::RELATION_BEHIND},
      {"beside", v1::RELATION_NEXT_TO},
      {"by", v1::RELATION_NEXT_TO},
      {"near", v1::RELATION_NEAR},
  };
  return *phrases;
}

int OrdinalValue(absl::string_view word) {
  static const auto* table = new std::map<std::string, int>{
      {"first", 1},  {"second", 2}, {"third", 3},  {"fourth", 4}, {"fifth", 5},
      {"sixth", 6},  {"seventh", 7}, {"eighth", 8}, {"ninth", 9},  {"tenth", 10},
      {"1st", 1},    {"2nd", 2},    {"3rd", 3},    {"4th", 4},    {"5th", 5},
      {"6th", 6},    {"7th", 7},    {"8th", 8},    {"9th", 9},    {"10th", 10}};
  auto it = table->find(std::string(word));
  return it == table->end() ? 0 : it->second;
}

std::string Singular(const std::string& word) {
  static const std::set<std::string> kKeep = {"glass", "grass", "boss", "bus", "lens",
                                              "series", "news", "species", "chess", "press"};
  if (kKeep.count(word) || word.size() < 4) return word;
  if (absl::EndsWith(word, "ies")) return word.substr(0, word.size() - 3) + "y";
  if (absl::EndsWith(word, "ves")) return word.substr(0, word.size() - 3) + "f";
  if (absl::EndsWith(word, "ches") || absl::EndsWith(word, "shes") ||
      absl::EndsWith(word, "xes") || absl::EndsWith(word, "sses")) {
    return word.substr(0, word.size() - 2);
  }
  if (absl::EndsWith(word, "s") && !absl::EndsWith(word, "ss") && !absl::EndsWith(word, "us")) {
    return word.substr(0, word.size() - 1);
  }
  return word;
}

// ---------------------------------------------------------------------------
// A cursor over one sentence's tokens.

class Cursor {
 public:
  explicit Cursor(const std::vector<Token>& tokens) : tokens_(tokens) {}

  size_t pos() const { return pos_; }
  void set_pos(size_t pos) { pos_ = pos; }
  bool AtEnd() const { return pos_ >= tokens_.size(); }
  size_t size() const { return tokens_.size(); }
  const Token& At(size_t i) const {
    static const Token kNone;
    return i < tokens_.size() ? tokens_[i] : kNone;
  }
  const Token& Peek(size_t k = 0) const { return At(pos_ + k); }

  // True when the words of `phrase` come next; "#" matches any number.
  bool Looking(absl::string_view phrase, size_t offset = 0) const {
    size_t i = pos_ + offset;
    for (absl::string_view word : absl::StrSplit(phrase, ' ', absl::SkipEmpty())) {
      if (i >= tokens_.size()) return false;
      if (word == "#") {
        if (!tokens_[i].is_number) return false;
      } else if (tokens_[i].lower != word) {
        return false;
      }
      ++i;
    }
    return true;
  }
  size_t Words(absl::string_view phrase) const {
    return static_cast<size_t>(
        std::count_if(phrase.begin(), phrase.end(), [](char c) { return c == ' '; }) + 1);
  }
  bool Accept(absl::string_view phrase) {
    if (!Looking(phrase)) return false;
    pos_ += Words(phrase);
    return true;
  }
  // The first phrase of the list that comes next; "" when none does.
  std::string AcceptAny(std::initializer_list<absl::string_view> phrases) {
    return AcceptAny(absl::MakeConstSpan(phrases.begin(), phrases.size()));
  }
  std::string AcceptAny(absl::Span<const absl::string_view> phrases) {
    for (absl::string_view phrase : phrases) {
      if (Accept(phrase)) return std::string(phrase);
    }
    return "";
  }
  bool AcceptPunctuation() {
    if (Peek().is_punctuation) {
      ++pos_;
      return true;
    }
    return false;
  }
  void SkipPunctuation() {
    while (AcceptPunctuation()) {
    }
  }
  int SpanBegin(size_t from) const { return At(from).begin; }
  int SpanEnd(size_t to) const { return to > 0 ? At(to - 1).end : 0; }

 private:
  const std::vector<Token>& tokens_;
  size_t pos_ = 0;
};

struct Phrase {
  std::string text;  // as said, no leading article
  size_t begin = 0;  // token range
  size_t end = 0;
  std::vector<std::string> aliases;  // ", also known as ..." right after it
  bool sized = false;                // a size right after it ("room D (5 x 4 m)")
  bool last = false;                 // "... and the last one is X" in a list
  bool positioned = false;           // ", the first room on your left" after it
};

// Tidies a place name: "room room3" -> "room3", "room i-109" -> "I-109",
// codes in upper case.
std::string TidyPlaceName(std::vector<std::string> words) {
  for (std::string& word : words) {
    if (IsRoomCode(word)) word = absl::AsciiStrToUpper(word);
  }
  // "room a" is room A.
  if (words.size() == 2 && words[1].size() == 1 &&
      std::isalpha(static_cast<unsigned char>(words[1][0])) &&
      PlaceWords().count(absl::AsciiStrToLower(words[0]))) {
    words[1] = absl::AsciiStrToUpper(words[1]);
  }
  if (words.size() == 2 && absl::AsciiStrToLower(words[0]) == "room") {
    const std::string second = absl::AsciiStrToLower(words[1]);
    if (absl::StartsWith(second, "room") || (IsRoomCode(words[1]) && words[1].find('-') != std::string::npos)) {
      return words[1];
    }
  }
  return absl::StrJoin(words, " ");
}

// ---------------------------------------------------------------------------
// The parser: one message, sentence by sentence, clause by clause.

struct RobotStatement {
  std::string name;
  std::vector<std::string> aliases;
  v1::TextSpan span;
};

class Parser {
 public:
  explicit Parser(absl::string_view text) : text_(text) {}

  v1::ParseResult Run() {
    std::vector<Sentence> sentences = Tokenize(text_);
    result_.set_sentences(static_cast<int>(sentences.size()));
    for (const Sentence& sentence : sentences) ParseSentence(sentence);
    Finish();
    return std::move(result_);
  }

 private:
  // --- Sentences and clauses ---------------------------------------------

  void ParseSentence(const Sentence& sentence) {
    Cursor cursor(sentence.tokens);
    question_ = sentence.question;
    // Once per sentence, for the loose reading (a scan per clause would be
    // quadratic in a long sentence).
    first_side_word_ = first_from_end_ = cursor.size();
    for (size_t i = 0; i < cursor.size(); ++i) {
      Direction side;
      if (first_side_word_ == cursor.size() && SideWordAt(cursor, i, &side)) first_side_word_ = i;
      Cursor probe = cursor;
      probe.set_pos(i);
      if (first_from_end_ == cursor.size() && probe.AcceptAny(FromTheEnd()).size() > 0) {
        first_from_end_ = i;
      }
    }
    while (!cursor.AtEnd()) {
      const size_t start = cursor.pos();
      cursor.SkipPunctuation();
      cursor.Accept("and");
      cursor.Accept("also");
      // "Right, robot, ...", "All right, ...": a word to start with, no side.
      if (cursor.pos() == 0 && (cursor.Looking("right , robot") || cursor.Looking("right , so") ||
                                cursor.Looking("right , now") || cursor.Looking("all right"))) {
        cursor.set_pos(cursor.Looking("all right") ? 2 : 1);
        cursor.SkipPunctuation();
      }
      // Asides that open a clause and say nothing: "by the way, ...", "I
      // think ...".
      while (cursor.AcceptAny({"by the way", "i think that", "i think", "i believe that",
                               "i believe", "i guess", "i suppose", "actually", "oh and", "oh",
                               "so", "well", "ok so", "okay so", "anyway", "basically",
                               "just so you know", "for your information", "fyi", "note that",
                               "remember that", "keep in mind that", "please note that",
                               "as you go down the corridor", "as you go down the hallway",
                               "as you walk down the corridor", "as you walk down the hallway",
                               "going down the corridor", "going down the hallway",
                               "looking down the corridor", "looking down it",
                               "let me tell you about the doors", "let me tell you",
                               "here is the layout", "here is how it is",
                               "please be advised that", "be advised that", "please note",
                               "it should be noted that", "it is to be noted that",
                               "it must be noted that", "kindly note that",
                               "walking down it", "walking down the corridor",
                               "walking down the hallway", "walking along it",
                               "for the record", "to summarise", "to summarize", "in short",
                               "we begin with", "we start with", "let us start with",
                               "let us begin with", "starting with",
                               "to begin with", "to start with", "first up is", "first up",
                               "doors counted from the robot", "counted from the robot",
                               "counting from the robot", "counting from you",
                               "while", "whereas", "counting back from the end",
                               "counting from the end",
                               "counting from the far end",
                               "keep going", "keep walking", "carry on", "go on", "walk on",
                               "go forward", "go straight on", "go straight", "move forward",
                               "walk forward", "go ahead"})
                 .size()) {
        cursor.SkipPunctuation();
      }
      // A heading: "Notes: ...", "NOTES - corridor", "Reported: ...".
      if ((cursor.Looking("notes") || cursor.Looking("note") || cursor.Looking("reported") ||
           cursor.Looking("nb") || cursor.Looking("ps") ||
           cursor.Looking("remarks") || cursor.Looking("comment") || cursor.Looking("update")) &&
          cursor.Peek(1).text == ":") {
        cursor.set_pos(cursor.pos() + 2);
      }
      if (cursor.AtEnd()) break;
      const size_t clause = cursor.pos();
      if (!ParseClause(cursor) || cursor.pos() == clause) {
        cursor.set_pos(clause);
        if (!LooseSides(cursor) || cursor.pos() == clause) {
          cursor.set_pos(clause);
          SkipUnderstood(cursor, clause);
        }
      }
      if (cursor.pos() == start) break;  // no progress: stop rather than loop
    }
  }

  // "..., in that order.": the order was already taken from the list.
  bool Filler(Cursor& cursor) {
    if (cursor.AcceptAny({"in order of increasing distance", "in that order", "in this order",
                          "in order", "respectively", "in that sequence", "in this sequence",
                          "in sequence"})
            .empty()) {
      return false;
    }
    return cursor.AtEnd() || cursor.Peek().is_punctuation;
  }

  bool ParseClause(Cursor& cursor) {
    using Rule = bool (Parser::*)(Cursor&);
    static constexpr Rule kRules[] = {
        &Parser::Filler,       &Parser::Confirmation, &Parser::Question,      &Parser::Mission,
        &Parser::VirtualPlace, &Parser::GlassWall,     &Parser::RobotPlace,
        &Parser::Naming,       &Parser::Count,         &Parser::Note,
        &Parser::AliasStatement,
        &Parser::Ordinal,
        &Parser::SideList,     &Parser::Directions,   &Parser::ObjectsInPlace,
        &Parser::ObjectsOfPlace,     &Parser::ExistentialSide,    &Parser::AfterComes,
        &Parser::InvertedConnection, &Parser::ObjectsAfterRelation,
        &Parser::ThereIs,      &Parser::EndOf,         &Parser::PositionOfLast,
        &Parser::YouReach,     &Parser::BetweenThem,  &Parser::Fragment,
        &Parser::SubjectFirst,
    };
    const size_t start = cursor.pos();
    for (Rule rule : kRules) {
      cursor.set_pos(start);
      if ((this->*rule)(cursor)) return true;
    }
    cursor.set_pos(start);
    return false;
  }

  // Records what could not be used, up to the next clause boundary.
  void SkipUnderstood(Cursor& cursor, size_t from) {
    const size_t end = ClauseEnd(cursor, cursor.pos());
    v1::NotUnderstood* missed = result_.add_not_understood();
    const int begin = cursor.SpanBegin(from), stop = cursor.SpanEnd(end);
    missed->mutable_span()->set_begin(begin);
    missed->mutable_span()->set_end(stop);
    missed->set_text(std::string(text_.substr(begin, stop - begin)));
    missed->set_reason(Reason(cursor, from));
    cursor.set_pos(end);
  }

  // Where the clause at `from` ends: before the next word that starts one.
  size_t ClauseEnd(const Cursor& cursor, size_t from) const {
    size_t end = from + 1;
    while (end < cursor.size()) {
      const Token& token = cursor.At(end);
      if (token.is_punctuation || token.lower == "and") {
        Cursor probe = cursor;
        probe.set_pos(end + 1);
        if (LooksLikeClauseStart(probe)) break;
      }
      ++end;
    }
    return end;
  }

  std::string Reason(const Cursor& cursor, size_t from) const {
    const std::string first = cursor.At(from).lower;
    if (question_ || first == "what" || first == "where" || first == "how" || first == "which" ||
        first == "who" || first == "why" || first == "when") {
      return "a question I cannot answer";
    }
    return "not a statement about places, objects or missions that I know";
  }

  bool LooksLikeClauseStart(Cursor probe) const {
    probe.SkipPunctuation();
    probe.Accept("then");
    if (IsDirectionAhead(probe)) return true;
    static const std::initializer_list<absl::string_view> kStarts = {
        "you are", "we are", "there is", "there are", "you have", "this is", "the first",
        "the second", "the third", "the fourth", "the fifth", "the next", "it is",
        "left side", "right side", "left wall", "right wall", "left-hand side",
        "right-hand side", "the left has", "the right has", "the left side", "the right side",
        "while", "whereas",
        "the name of", "in front of you", "behind you", "go to", "bring", "at the end of"};
    for (absl::string_view start : kStarts) {
      if (probe.Looking(start)) return true;
    }
    return false;
  }

  // --- Noun phrases ---------------------------------------------------------

  // A noun phrase: an optional article, then words until a stop word or
  // punctuation. Possessives ("John's") and numbers stay in.
  std::optional<Phrase> ReadPhrase(Cursor& cursor, bool allow_number_start = true) {
    const size_t start = cursor.pos();
    while (Articles().count(cursor.Peek().lower) && !cursor.Peek().is_punctuation) cursor.Accept(cursor.Peek().lower);
    const size_t first = cursor.pos();
    std::vector<std::string> words;
    while (!cursor.AtEnd()) {
      const Token& token = cursor.Peek();
      if (token.is_punctuation) break;
      // "room A": a letter after a place word is its code, not an article.
      const bool letter_code = token.lower.size() == 1 && !words.empty() &&
                               (PlaceWords().count(absl::AsciiStrToLower(words.back())) > 0 ||
                                std::isupper(static_cast<unsigned char>(token.text[0])));
      if (NameStops().count(token.lower) && !letter_code &&
          !(words.empty() && token.lower == "right")) {
        break;
      }
      if (words.empty() && token.is_number && !allow_number_start) break;
      // "5 by 4 meters" is a size, not a name.
      if (words.empty() && token.is_number &&
          (cursor.Looking("x", 1) || cursor.Looking("by", 1) || cursor.Looking("m", 1) ||
           cursor.Looking("meters", 1) || cursor.Looking("metres", 1) ||
           cursor.Looking("square", 1))) {
        break;
      }
      // "Room D 5x4 m", "room A 4 x 5 m": the size after a name.
      // "I-109 about 5 by 4 m", "room E roughly 4 by 6 m".
      if (!words.empty() && cursor.Peek(1).is_number &&
          (token.lower == "about" || token.lower == "roughly" || token.lower == "around" ||
           token.lower == "approximately" || token.lower == "approx" || token.lower == "ca")) {
        break;
      }
      if (!words.empty() && token.is_number &&
          (cursor.Looking("x", 1) || cursor.Looking("by", 1) || cursor.Looking("m", 1) ||
           cursor.Looking("meters", 1) || cursor.Looking("metres", 1) ||
           cursor.Looking("square", 1) || cursor.Looking("m2", 1))) {
        break;
      }
      // "the room 204 is": a number right after a place word belongs to it.
      words.push_back(token.text);
      cursor.set_pos(cursor.pos() + 1);
    }
    if (words.empty()) {
      cursor.set_pos(start);
      return std::nullopt;
    }
    Phrase phrase;
    phrase.text = absl::StrJoin(words, " ");
    phrase.begin = first;
    phrase.end = cursor.pos();
    return phrase;
  }

  std::optional<Phrase> ReadPlaceName(Cursor& cursor) {
    const size_t start = cursor.pos();
    std::optional<Phrase> phrase = ReadPhrase(cursor);
    if (!phrase) return phrase;
    std::vector<std::string> words;
    for (size_t i = phrase->begin; i < phrase->end; ++i) words.push_back(cursor.At(i).text);
    // "room E nearest, lab 3 furthest": where it is, not part of its name.
    while (words.size() > 1 && TrailingRemarks().count(absl::AsciiStrToLower(words.back()))) {
      words.pop_back();
    }
    if (IsNoName(words)) {
      cursor.set_pos(start);
      return std::nullopt;
    }
    phrase->text = TidyPlaceName(words);
    return phrase;
  }

  static const std::set<std::string>& TrailingRemarks() {
    static const auto* words = new std::set<std::string>{
        "nearest", "furthest", "farthest", "closest", "only", "too", "first", "last", "second",
        "third", "fourth", "fifth", "sixth", "size",
        "dimensions", "measurements", "1st", "2nd", "3rd", "4th", "5th", "6th"};
    return *words;
  }

  // Words a rule took for a name that cannot be one: "just" (past it),
  // "likewise", "going away", "measuring", "found" ("are found the ...").
  static bool IsNoName(const std::vector<std::string>& words) {
    static const auto* kNeverFirst = new std::set<std::string>{
        "just", "likewise", "found", "closest", "nearest", "furthest", "farthest", "only",
        "even", "further", "farther", "directly", "immediately", "straight", "namely",
        "respectively", "located", "situated", "placed", "rooms", "doors", "ones", "both",
        "each", "every", "several", "many", "two", "three", "four", "five", "six", "seven",
        "eight", "nine", "ten", "then", "starting", "counting", "going", "walking",
        "measuring", "heading", "looking", "keep", "continue", "continuing", "pair", "order",
        "sequence",
        "afterwards", "afterward", "approximately",
        // orders: "turn left and go to the lab"
        "go", "bring", "take", "turn", "fetch", "come", "get", "deliver", "carry", "move",
        "drive", "navigate", "find", "search", "pick", "put", "tell", "show", "guide", "let",
        "begin"};
    if (words.empty()) return true;
    std::string first = absl::AsciiStrToLower(words.front());
    if (kNeverFirst->count(first)) return true;
    // "the big one", "the other one": a remark, not a name ("room one" is).
    const std::string final_word = absl::AsciiStrToLower(words.back());
    if (words.size() > 1 && (final_word == "one" || final_word == "ones") &&
        !PlaceWords().count(first)) {
      return true;
    }
    // "the right three": a side and a count.
    static const std::set<std::string> kCounts = {"one", "two", "three", "four", "five",
                                                  "six", "seven", "eight", "nine", "ten"};
    if (words.size() > 1 && (first == "right" || first == "left") &&
        (kCounts.count(absl::AsciiStrToLower(words[1])) ||
         std::isdigit(static_cast<unsigned char>(words[1][0])))) {
      return true;
    }
    // A kind alone or a side is no name: "the door", "right (after it)".
    if (words.size() == 1 && (first == "door" || first == "room" || first == "one" ||
                              first == "right" || first == "left" || first == "side" ||
                              OrdinalValue(first) > 0)) {
      return true;
    }
    // A word in -ing alone is a verb ("proceeding"); "meeting room",
    // "docking station" are names.
    return words.size() == 1 && absl::EndsWith(first, "ing") && first.size() > 4 &&
           !PlaceWords().count(first);
  }

  static bool IsCountPhrase(const std::string& text) {
    std::vector<std::string> words =
        absl::StrSplit(absl::AsciiStrToLower(text), ' ', absl::SkipEmpty());
    if (words.empty() || words.size() > 4) return false;
    static const std::set<std::string> kNouns = {"room", "rooms", "door", "doors", "office",
                                                 "offices", "place", "places", "one", "ones",
                                                 "rm", "rms"};
    static const std::set<std::string> kCounts = {
        "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten",
        "single", "only", "just", "a", "more", "other", "few", "several", "many", "some",
        "but"};
    if (!kNouns.count(words.back())) return false;
    words.pop_back();
    if (words.empty()) return false;
    for (const std::string& word : words) {
      if (!kCounts.count(word) && !std::isdigit(static_cast<unsigned char>(word[0]))) return false;
    }
    return true;
  }

  // What a name's aside says: "room A (John's office)", "room D (5 by 4
  // m)", "room D, 5 m x 4 m, and ...".
  void ReadAside(Cursor& cursor, Phrase* name) {
    if (cursor.Peek().text == "(") {
      const size_t open = cursor.pos();
      cursor.set_pos(open + 1);
      // "server room (size 4 x 5 m)", "(dimensions: 4 by 5 m)", "(approx. 5 x 4 m)".
      if (cursor.AcceptAny({"size", "dimensions", "measurements"}).size()) cursor.Accept(":");
      cursor.AcceptAny({"approximately", "approx", "ca", "circa", "about", "roughly"});
      if (Size(cursor, *name)) {
        name->sized = true;
      } else {
        cursor.set_pos(open + 1);
        cursor.AcceptAny({"also known as", "aka", "also called", "known as", "called", "or",
                          "alias", "people call it", "we call it", "everyone calls it",
                          "they call it", "people call this", "we also call it", "people say",
                          "everyone says", "also"});
        if (cursor.Peek().text == ":") cursor.SkipPunctuation();  // "(alias: the print room)"
        std::optional<Phrase> alias = ReadPlaceName(cursor);
        // "(projector on the trolley)" says what is in it, not its name.
        const bool object = alias && (cursor.Looking("on") || cursor.Looking("in") ||
                                      cursor.Looking("under") || cursor.Looking("inside") ||
                                      cursor.Looking("by"));
        if (alias && !object) name->aliases.push_back(alias->text);
      }
      while (!cursor.AtEnd() && cursor.Peek().text != ")") cursor.set_pos(cursor.pos() + 1);
      if (!cursor.AtEnd()) cursor.set_pos(cursor.pos() + 1);
      return;
    }
    const size_t before = cursor.pos();
    cursor.SkipPunctuation();
    const bool number_next =
        cursor.Peek().is_number || ((cursor.Looking("roughly") || cursor.Looking("about") ||
                                     cursor.Looking("around") || cursor.Looking("approximately") ||
                                     cursor.Looking("some")) &&
                                    cursor.Peek(1).is_number);
    if (number_next && Size(cursor, *name)) {
      name->sized = true;
      return;
    }
    // "the reception, the first room on your left, ...", "office 12, which
    // is the last room on the left": where it is, said beside the name.
    cursor.set_pos(before);
    if (!cursor.Peek().is_punctuation || cursor.Peek().text == ".") return;
    cursor.SkipPunctuation();
    cursor.AcceptAny({"which is", "that is", "which will be", "being"});
    Direction side;
    int order;
    // "the meeting room, on your right, is ...", "... the archive, on your
    // right.": a side alone, between commas, then a verb or the end ("on
    // the left, A, on the right, B" is two lists).
    if (ReadDirection(cursor, &side) && (side == v1::DIRECTION_LEFT || side == v1::DIRECTION_RIGHT) &&
        (cursor.AtEnd() ||
         (cursor.Peek().text == "," &&
          (cursor.Looking("is", 1) || cursor.Looking("lies", 1) || cursor.Looking("has", 1) ||
           cursor.Looking("sits", 1) || cursor.Looking("across", 1) ||
           cursor.Looking("opposite", 1) || cursor.Looking("facing", 1) ||
           cursor.Looking("which", 1))))) {
      NotePosition(*name, side, 0, cursor);
      name->positioned = true;
      return;
    }
    cursor.set_pos(before);
    cursor.SkipPunctuation();
    cursor.AcceptAny({"which is", "that is", "which will be", "being"});
    if (ReadPosition(cursor, &side, &order) &&
        !cursor.AcceptAny({"is", "leads", "belongs", "opens", "goes", "comes", "has"}).size()) {
      if (side == v1::DIRECTION_UNSPECIFIED) side = last_side_;
      if (side == v1::DIRECTION_LEFT || side == v1::DIRECTION_RIGHT) {
        NotePosition(*name, side, order, cursor);
        name->positioned = true;
        return;
      }
    }
    cursor.set_pos(before);
  }

  // A list of place names: "the bathroom, and then room1, room2 and room3".
  std::vector<Phrase> ReadPlaceList(Cursor& cursor) {
    // Words that only say where in the list a name comes: "first room 1,
    // then room 2, and finally room 3", "room 1 first".
    static const std::initializer_list<absl::string_view> kSequence = {
        "first of all", "firstly", "first", "1st", "afterwards", "afterward", "finally", "lastly", "at last", "at the end",
        "last of all", "last", "next", "then", "right after it", "just after it",
        "right after that", "just after that", "immediately after it", "immediately after that",
        "after is", "after this is",
        "after that", "after it", "beyond it", "beyond that", "past that", "past it",
        "further along the corridor", "further along the hallway", "further along",
        "farther along", "a bit further", "a little further", "further on", "further down",
        "adjacent to it", "adjacent to that", "next to it", "beside it", "a bit further down",
        "a little further down", "a bit further along", "a little further along"};
    std::vector<Phrase> names;
    bool last_next = false;  // the joiner said the next is the last
    while (true) {
      const size_t before = cursor.pos();
      // "..., then room A, and the last one is I-109".
      bool last = std::exchange(last_next, false) ||
          (!names.empty() &&
          !cursor.AcceptAny({"the last one is", "the last room is", "the last door is",
                             "the last is", "the one at the end is", "the room at the end is",
                             "the door at the end is", "at the end there is", "at the end is",
                             "last of all", "the last one", "the very last one is",
                             "last one is", "last is", "and last one is"})
               .empty());
      if (!last && !names.empty()) {
        // "..., and the very last door on this side is room B".
        Cursor probe = cursor;
        Direction side;
        int order = 0;
        if (ReadPosition(probe, &side, &order) && order == -1 && probe.Accept("is")) {
          cursor.set_pos(probe.pos());
          last = true;
        }
      }
      if (!last && !names.empty() && cursor.Looking("after") && !cursor.Looking("after that") &&
          !cursor.Looking("after it")) {
        // "room A, after lab 3, after office 12 and after room B": "after"
        // as "then", when no verb follows the name ("after X comes Y").
        Cursor probe = cursor;
        probe.Accept("after");
        if (ReadPlaceName(probe) &&
            (probe.AtEnd() || probe.Peek().is_punctuation || probe.Looking("and"))) {
          cursor.Accept("after");
        }
      }
      // "..., second the library and third room D": the position a list
      // gives anyway.
      if (!last && !names.empty() && OrdinalValue(cursor.Peek().lower) > 0 &&
          !cursor.Looking("door", 1) && !cursor.Looking("one", 1) && !cursor.Looking("is", 1) &&
          !cursor.Peek(1).is_punctuation) {
        cursor.set_pos(cursor.pos() + 1);
      }
      if (!last && !cursor.AcceptAny(kSequence).empty()) {
        cursor.SkipPunctuation();
        // "..., and further along there is I-109".
        cursor.AcceptAny({"there is", "there are", "you have", "you will find", "you find",
                          "you will see", "you see", "we have", "comes", "is", "you will reach",
                          "you reach", "you come to", "you will come to", "you get to",
                          "you pass"});
      }
      std::optional<Phrase> name = ReadPlaceName(cursor);
      if (!name) {
        cursor.set_pos(before);
        break;
      }
      // "..., then the gym, and the living room is 5 m by 5 m": a clause
      // of its own, not one more item.
      if (!names.empty() && !last &&
          (cursor.Looking("is") || cursor.Looking("has") || cursor.Looking("measures") ||
           cursor.Looking("lies") || cursor.Looking("sits"))) {
        cursor.set_pos(before);
        break;
      }
      name->last = last;
      // "There are two rooms on the right", "a single door, room D": a
      // count, not a name.
      if (IsCountPhrase(name->text)) {
        const size_t after_count = cursor.pos();
        cursor.SkipPunctuation();
        cursor.AcceptAny({"on that side", "on this side", "there"});
        cursor.SkipPunctuation();
        cursor.AcceptAny({"namely", "which is", "which are", "that is", "called"});
        cursor.SkipPunctuation();
        if (cursor.AtEnd() || cursor.pos() == after_count) {
          cursor.set_pos(after_count);
          break;
        }
        continue;
      }
      for (absl::string_view trailing :
           {" first", " firstly", " last", " lastly", " at the end", " at the very end",
            " right at the end"}) {
        if (name->text.size() > trailing.size() + 1 && absl::EndsWith(name->text, trailing)) {
          name->text.resize(name->text.size() - trailing.size());
        }
      }
      const size_t name_end = cursor.pos();
      ReadAliases(cursor, &name->aliases);
      ReadAside(cursor, &*name);
      // "..., and the lounge, also called the quiet room, is last": that
      // item is a clause of its own.
      if (!names.empty() && !last && cursor.pos() != name_end && cursor.Peek().text == "," &&
          (cursor.Looking("is", 1) || cursor.Looking("has", 1) || cursor.Looking("comes", 1))) {
        cursor.set_pos(before);
        break;
      }
      names.push_back(*name);
      {
        // "the kitchen, which is quite big, and the lab": a remark on one
        // item of the list, up to the next comma, does not end the list.
        const size_t before_clause = cursor.pos();
        cursor.SkipPunctuation();
        // "room E, which is 4 m by 6 m, then ...": the size of this item;
        // "the library, which is also John's office, ...": another name.
        if (!ReadListItemRemark(cursor, &names.back())) {
          cursor.set_pos(before_clause);
          // Any other remark up to the next comma; a clause with a number
          // is left for the subject's rules.
          cursor.SkipPunctuation();
          bool remark = cursor.AcceptAny({"which is", "which are", "that is", "who is"}).size() &&
                        !cursor.Looking("also") && !cursor.Looking("known") &&
                        !cursor.Looking("called");
          size_t end = cursor.pos();
          while (remark && end < cursor.size() && !cursor.At(end).is_punctuation) {
            if (cursor.At(end).is_number) remark = false;
            ++end;
          }
          cursor.set_pos(remark ? end : before_clause);
        }
      }
      const size_t after = cursor.pos();
      cursor.SkipPunctuation();
      const std::string joiner =
          cursor.AcceptAny({"and then", "and after that", "and next", "followed by", "then",
                            "and finally", "and lastly", "and last", "and at the end",
                            "finally", "lastly", "and", "as well as", "plus", "next to it",
                            "after that"});
      const bool joined = !joiner.empty();
      cursor.SkipPunctuation();
      // "..., and next is the kitchen", "and last one is I-109".
      if (joined && joiner != "and" && joiner != "plus" && joiner != "as well as" &&
          cursor.AcceptAny({"one is", "is", "comes", "there is"}).size()) {
        last_next = absl::EndsWith(joiner, "last") || absl::EndsWith(joiner, "lastly") ||
                    absl::EndsWith(joiner, "at the end") || absl::EndsWith(joiner, "finally");
      }
      // "... and the one to your right is the lab": "one" starts a clause
      // of its own, it is no name.
      const bool one_clause = cursor.Looking("one") || cursor.Looking("other") ||
                              (cursor.Looking("the") && (cursor.Looking("one", 1) ||
                                                         cursor.Looking("other", 1)));
      if (one_clause || LooksLikeClauseStart(cursor) || cursor.AtEnd() ||
          (!joined && cursor.pos() == after)) {
        cursor.set_pos(after);
        break;
      }
      if (!joined && !cursor.At(after).is_punctuation) {
        cursor.set_pos(after);
        break;
      }
    }
    return names;
  }

  // A size or another name said of one item of a list; false, having read
  // nothing, when the clause says neither.
  bool ReadListItemRemark(Cursor& cursor, Phrase* item) {
    const size_t start = cursor.pos();
    if (cursor.AcceptAny({"which is", "that is", "which measures", "measuring"}).size() &&
        Size(cursor, *item)) {
      item->sized = true;
      return true;
    }
    cursor.set_pos(start);
    if (cursor.AcceptAny({"which is", "that is"}).empty()) return false;
    const bool also = cursor.Accept("also");
    Cursor probe = cursor;
    std::optional<Phrase> alias = ReadPlaceName(probe);
    // A name, not a remark: "also X", "John's office", "the Blue Room".
    if (alias && (also || absl::StrContains(alias->text, "'s") ||
                  std::isupper(static_cast<unsigned char>(alias->text[0]))) &&
        (probe.AtEnd() || probe.Peek().is_punctuation || probe.Looking("and"))) {
      item->aliases.push_back(alias->text);
      cursor.set_pos(probe.pos());
      return true;
    }
    cursor.set_pos(start);
    return false;
  }

  // --- The description (human graph) -------------------------------------

  // The index of a place already described under this name, or -1.
  int FindPlace(const std::string& name) const {
    auto it = place_index_.find(NameKey(name));
    if (it != place_index_.end()) return it->second;
    // "room I-109" and "I-109" are one place.
    for (const std::string& other : NameKeys(name)) {
      it = place_index_.find(other);
      if (it != place_index_.end()) return it->second;
    }
    return -1;
  }

  v1::HumanPlace* Place(const std::string& name, size_t begin, size_t end, const Cursor& cursor) {
    int index = FindPlace(name);
    if (index < 0) {
      v1::HumanPlace* place = result_.mutable_description()->add_places();
      place->set_name(name);
      place->set_kind(PlaceKind(name));
      place->mutable_span()->set_begin(cursor.SpanBegin(begin));
      place->mutable_span()->set_end(cursor.SpanEnd(end));
      index = result_.description().places_size() - 1;
      place_index_.emplace(NameKey(name), index);
    }
    if (index != last_mentioned_) previous_mentioned_ = last_mentioned_;
    last_mentioned_ = index;
    return result_.mutable_description()->mutable_places(index);
  }

  // Reads a name and gives it to place `index` as an alias; false, having
  // read nothing, when no name comes next.
  bool ReadAliasOf(Cursor& cursor, int index) {
    std::optional<Phrase> alias = ReadPlaceName(cursor);
    if (!alias) return false;
    AddAlias(result_.mutable_description()->mutable_places(index), alias->text);
    described_ = true;
    return true;
  }

  // What may follow a name said with its position: other names and a size
  // ("room C (alias: the print room)", "the lounge, 3 m wide x 6 m long").
  void ReadNameRemarks(Cursor& cursor, Phrase* name, v1::HumanPlace* place) {
    ReadAliases(cursor, &name->aliases);
    ReadAside(cursor, name);
    {
      // "..., which is 5 by 4 meters".
      const size_t before = cursor.pos();
      cursor.SkipPunctuation();
      if (!ReadListItemRemark(cursor, name)) cursor.set_pos(before);
    }
    // Places are held by pointer in the repeated field: `place` stays valid
    // while reading adds others.
    for (const std::string& alias : name->aliases) AddAlias(place, alias);
  }

  // The place named last, when it has a side and a position.
  const v1::HumanPlace* last_placed_ref() const {
    if (last_mentioned_ < 0) return nullptr;
    const v1::HumanPlace& place = result_.description().places(last_mentioned_);
    if (place.order() == 0 || (place.direction() != v1::DIRECTION_LEFT &&
                               place.direction() != v1::DIRECTION_RIGHT)) {
      return nullptr;
    }
    return &place;
  }

  // The place named last, as a subject ("it is 4 by 5 metres").
  // REQUIRES: last_mentioned_ >= 0.
  Phrase LastMentioned() const {
    Phrase phrase;
    phrase.text = result_.description().places(last_mentioned_).name();
    return phrase;
  }

  // "We call room A John's office", "people call the lounge the quiet
  // room", "it's also known as the print room", "the quiet room is another
  // name for the lounge", "the lounge is what we call the quiet room".
  bool AliasStatement(Cursor& cursor) {
    const size_t start = cursor.pos();
    // "Room 2.05 and Dr. Okafor's office are the same room": the name told
    // before is the name, the other its alias.
    if (std::optional<Phrase> one = ReadPlaceName(cursor); one && cursor.Accept("and")) {
      std::optional<Phrase> other = ReadPlaceName(cursor);
      if (other && !cursor.AcceptAny({"are the same room", "are the same place",
                                      "are the same office", "are one and the same",
                                      "are the same"})
                        .empty() &&
          (cursor.AtEnd() || cursor.Peek().is_punctuation)) {
        if (FindPlace(one->text) < 0 && FindPlace(other->text) >= 0) std::swap(one, other);
        AddAlias(Place(one->text, one->begin, one->end, cursor), other->text);
        described_ = true;
        return true;
      }
    }
    cursor.set_pos(start);
    if (!cursor.AcceptAny({"most people", "some people", "the staff", "we", "people",
                           "everyone", "everybody", "they", "folks", "colleagues", "staff"})
             .empty()) {
      cursor.AcceptAny({"also", "usually", "often", "sometimes", "normally", "all", "just"});
      if (cursor.AcceptAny({"call", "calls", "refer to", "name"}).empty()) {
        cursor.set_pos(start);
        return false;
      }
      // "the staff call it the den": the place just named.
      if (cursor.Accept("it") && last_mentioned_ >= 0) {
        if (ReadAliasOf(cursor, last_mentioned_)) return true;
        cursor.set_pos(start);
        return false;
      }
      // The place is one already described: the longest run of words that
      // names one; the alias is the rest.
      for (size_t end = cursor.size(); end > cursor.pos(); --end) {
        std::vector<std::string> words;
        size_t first = cursor.pos();
        while (first < end && Articles().count(cursor.At(first).lower)) ++first;
        bool punctuated = false;
        for (size_t i = first; i < end; ++i) {
          punctuated |= cursor.At(i).is_punctuation;
          words.push_back(cursor.At(i).text);
        }
        if (punctuated) continue;
        if (words.empty()) continue;
        const int known = FindPlace(TidyPlaceName(words));
        if (known < 0) continue;
        Cursor rest = cursor;
        rest.set_pos(end);
        rest.AcceptAny({"as", "also", ","});
        if (!ReadAliasOf(rest, known)) break;
        cursor.set_pos(rest.pos());
        return true;
      }
      // A place not described yet: the alias starts at an article or a
      // possessive ("we call room A the den", "... John's office").
      const size_t from = cursor.pos();
      for (size_t split = from + 1; split + 1 < cursor.size(); ++split) {
        const Token& token = cursor.At(split);
        if (token.is_punctuation) break;
        if (token.lower != "the" && token.lower != "our" && !absl::EndsWith(token.lower, "'s")) {
          continue;
        }
        std::vector<std::string> words;
        for (size_t i = from; i < split; ++i) {
          if (!Articles().count(cursor.At(i).lower) || !words.empty()) words.push_back(cursor.At(i).text);
        }
        Cursor rest = cursor;
        rest.set_pos(split);
        std::optional<Phrase> alias = ReadPlaceName(rest);
        if (words.empty() || !alias) break;
        const std::string name = TidyPlaceName(words);
        AddAlias(Place(name, from, split, cursor), alias->text);
        cursor.set_pos(rest.pos());
        described_ = true;
        return true;
      }
      cursor.set_pos(start);
      return false;
    }
    if (cursor.AcceptAny({"it", "this one", "that one", "the latter", "this room", "that room"})
            .size() && last_mentioned_ >= 0) {
      const size_t after_it = cursor.pos();
      if (cursor.AcceptAny(AliasPhrases()).size() && ReadAliasOf(cursor, last_mentioned_)) {
        return true;
      }
      // "It's 4 by 5 metres."
      cursor.set_pos(after_it);
      if (Size(cursor, LastMentioned())) return true;
    }
    cursor.set_pos(start);
    // "Its dimensions are 4 by 5 metres", "it is followed by the gym and the
    // lab".
    if (last_mentioned_ >= 0 && cursor.AcceptAny({"its dimensions are", "its size is"}).size()) {
      if (Size(cursor, LastMentioned())) return true;
      cursor.set_pos(start);
    }
    if (last_mentioned_ >= 0 &&
        cursor.AcceptAny({"it is followed by", "this is followed by", "that is followed by"})
            .size()) {
      const v1::HumanPlace& it = result_.description().places(last_mentioned_);
      std::vector<Phrase> names = ReadPlaceList(cursor);
      if (!names.empty() && it.order() > 0 &&
          (it.direction() == v1::DIRECTION_LEFT || it.direction() == v1::DIRECTION_RIGHT)) {
        AddSideList(names, it.direction(), it.order(), cursor);
        return true;
      }
      cursor.set_pos(start);
    }
    // "Room C is first on the left. Also known as the print room."
    if (last_mentioned_ >= 0 &&
        cursor.AcceptAny({"also known as", "known as", "also called", "aka", "otherwise known as",
                          "better known as", "nicknamed"})
            .size() &&
        ReadAliasOf(cursor, last_mentioned_)) {
      return true;
    }
    cursor.set_pos(start);
    // "Its other name is the den."
    if (cursor.AcceptAny({"its other name is", "its second name is", "another name for it is",
                          "its nickname is"})
            .size() &&
        last_mentioned_ >= 0 && ReadAliasOf(cursor, last_mentioned_)) {
      return true;
    }
    cursor.set_pos(start);
    // Notes: "Alias for the reception: the robotics lab".
    if (cursor.AcceptAny({"alias for", "alias of", "other name for", "other name of",
                          "another name for", "nickname for", "nickname of"})
            .size()) {
      std::optional<Phrase> place = ReadPlaceName(cursor);
      if (place && (cursor.Peek().text == ":" || cursor.Looking("is"))) {
        if (!cursor.Accept("is")) cursor.SkipPunctuation();
        std::optional<Phrase> alias = ReadPlaceName(cursor);
        if (alias) {
          AddAlias(Place(place->text, place->begin, place->end, cursor), alias->text);
          described_ = true;
          return true;
        }
      }
      cursor.set_pos(start);
    }
    // "It is also Sam's office", "it's Marta's office too", "..., which is
    // John's office by the way".
    if (last_mentioned_ >= 0 &&
        cursor.AcceptAny({"it is also", "it is", "this is also", "which is also", "which is",
                          "that is also"})
            .size()) {
      const bool also = cursor.At(cursor.pos() - 1).lower == "also";
      std::optional<Phrase> alias = ReadPlaceName(cursor);
      const bool too = cursor.AcceptAny({"too", "as well"}).size();
      cursor.AcceptAny({"by the way", "actually"});
      if (alias && (also || too || absl::StrContains(alias->text, "'s")) &&
          (cursor.AtEnd() || cursor.Peek().is_punctuation) && !IsCountPhrase(alias->text)) {
        AddAlias(result_.mutable_description()->mutable_places(last_mentioned_), alias->text);
        described_ = true;
        return true;
      }
      cursor.set_pos(start);
    }
    std::optional<Phrase> first = ReadPlaceName(cursor);
    if (!first) return false;
    {
      // "Reception other name is the lab", "the reception's other name is".
      const std::string lower = absl::AsciiStrToLower(first->text);
      for (absl::string_view suffix : {"'s other name", " other name", "'s nickname"}) {
        if (absl::EndsWith(lower, suffix) && lower.size() > suffix.size() &&
            cursor.Accept("is")) {
          std::optional<Phrase> alias = ReadPlaceName(cursor);
          if (!alias) break;
          const std::string name = TidyPlaceName(absl::StrSplit(
              first->text.substr(0, first->text.size() - suffix.size()), ' ', absl::SkipEmpty()));
          AddAlias(Place(name, first->begin, first->end, cursor), alias->text);
          described_ = true;
          return true;
        }
      }
    }
    {
      // Notes: "lab 3 alias: Sam's office", "room C, also: the print room",
      // "the reception's other name is the lab", "reception other name is".
      const size_t after_first = cursor.pos();
      cursor.Accept(",");
      const std::string word = cursor.AcceptAny({"alias", "also", "aka"});
      const bool colon = cursor.Peek().text == ":";
      if (colon) cursor.SkipPunctuation();
      // "also" needs its colon: "lab 3 also goes by ..." is no note.
      // "Room 204 also John's office": a name without a verb.
      const bool also_name = word == "also" && !colon &&
                             (absl::StrContains(cursor.Peek().lower, "'s") ||
                              absl::StrContains(cursor.Peek(1).lower, "'s"));
      const bool note = !word.empty() &&
                        (colon || also_name || (word != "also" && !cursor.Peek().is_punctuation));
      const bool other_name =
          !note && cursor.AcceptAny({"other name is", "'s other name is", "s other name is",
                                     "nickname is", "'s nickname is"})
                       .size();
      if (note || other_name) {
        std::optional<Phrase> alias = ReadPlaceName(cursor);
        if (alias) {
          AddAlias(Place(first->text, first->begin, first->end, cursor), alias->text);
          described_ = true;
          return true;
        }
      }
      cursor.set_pos(after_first);
    }
    const std::string form = cursor.AcceptAny(
        {"is another name for", "is just another name for", "is also a name for",
         "is a name for", "is another word for", "is what we call", "is what people call",
         "is what we also call", "is what everyone calls", "is what they call"});
    if (form.empty()) {
      cursor.set_pos(start);
      return false;
    }
    std::optional<Phrase> second = ReadPlaceName(cursor);
    if (!second) {
      cursor.set_pos(start);
      return false;
    }
    const bool first_is_alias = absl::StrContains(form, "name for") || absl::StrContains(form, "word for");
    const Phrase& place = first_is_alias ? *second : *first;
    const Phrase& alias = first_is_alias ? *first : *second;
    AddAlias(Place(place.text, place.begin, place.end, cursor), alias.text);
    described_ = true;
    return true;
  }

  void AddAlias(v1::HumanPlace* place, const std::string& alias) {
    if (SameName(place->name(), alias)) return;
    for (const std::string& existing : place->aliases()) {
      if (SameName(existing, alias)) return;
    }
    place->add_aliases(alias);
  }

  void SetDirection(v1::HumanPlace* place, Direction direction, int order) {
    place->set_direction(direction);
    if (order != 0) place->set_order(order);
    described_ = true;
  }

  // Reads "first", "2nd", "last", "second to last", "penultimate": 1-based
  // positions along the heading, or -1 for the last, -2 for the one before
  // it. Returns 0, having read nothing, for anything else.
  static int ReadOrdinal(Cursor& cursor) {
    const size_t start = cursor.pos();
    cursor.Accept("very");
    if (!cursor.AcceptAny({"penultimate", "next to last", "last but one", "second to last",
                           "second from last", "second last", "one just before the last",
                           "one right before the last", "one before the last",
                           "one before last", "door before the last", "room before the last"})
             .empty()) {
      return -2;
    }
    if (!cursor.AcceptAny({"third to last", "third from last", "third last"}).empty()) return -3;
    if (cursor.Accept("last") || cursor.Accept("final")) {
      cursor.AcceptAny({"and final", "and last"});
      return -1;
    }
    // "the only room on your right" is the first there; "the nearest" too.
    if (cursor.AcceptAny({"one and only", "only", "single", "sole", "nearest", "closest", "near",
                          "nearer", "closer"})
            .size()) {
      cursor.AcceptAny({"to you", "to us", "to the robot"});  // "nearest to you is X"
      return 1;
    }
    if (cursor.Looking("further along") || cursor.Looking("further on") ||
        cursor.Looking("further down") || cursor.Looking("farther along")) {
      return 0;  // "the lounge is further along": the next, not the last
    }
    if (cursor.AcceptAny({"farthest", "furthest", "far", "farther", "further"}).size()) {
      cursor.AcceptAny({"away from you", "away", "from you", "from us"});
      return -1;
    }
    const int order = OrdinalValue(cursor.Peek().lower);
    if (order > 0) {
      cursor.set_pos(cursor.pos() + 1);
      cursor.AcceptAny({"and last", "and final"});  // "the fourth and last door"
      return order;
    }
    cursor.set_pos(start);
    return 0;
  }

  // An ordinal without an article, as in "first on your left is A" or
  // "second: B"; 0, having read nothing, when none starts the clause so.
  static int ReadBareOrdinal(Cursor& cursor) {
    const size_t start = cursor.pos();
    const int order = ReadOrdinal(cursor);
    if (order != 0 && (cursor.Looking("is") || cursor.Looking("on") || cursor.Looking("to") ||
                       cursor.Looking("left") || cursor.Looking("right") ||
                       cursor.Looking("door") || cursor.Looking("room") ||
                       cursor.Looking("the") || cursor.Looking("and") ||
                       cursor.Peek().is_punctuation || cursor.AtEnd())) {
      return order;
    }
    cursor.set_pos(start);
    return 0;
  }

  static constexpr double kMaxDoorNumber = 100;

  static absl::Span<const absl::string_view> WalkingClauses() {
    static constexpr absl::string_view kPhrases[] = {
        "that you pass", "that you will pass", "you will pass by", "you will pass",
        "you pass by", "you pass", "you will come to", "you come to", "you will reach",
        "you reach", "you will see", "you see", "you get to", "you walk past", "you go past"};
    return kPhrases;
  }

  static absl::Span<const absl::string_view> FromTheEnd() {
    static constexpr absl::string_view kPhrases[] = {
        "from the end", "from the far end", "from the other end", "from the back",
        "counting from the end", "counting from the far end"};
    return kPhrases;
  }

  // A position along a side said as a noun phrase: "the first room on your
  // left", "the last door on this side", "the second one from the end".
  // False, having read nothing, when none comes next; `side` stays
  // unspecified when none is said.
  bool ReadPosition(Cursor& cursor, Direction* side, int* order) const {
    const size_t start = cursor.pos();
    cursor.AcceptAny({"the", "your"});
    int value = ReadOrdinal(cursor);
    if (value == 0 ||
        cursor.AcceptAny({"room", "door", "one", "office", "place", "entrance"}).empty()) {
      cursor.set_pos(start);
      return false;
    }
    // "2nd room E" is a name after its position, not "the second room".
    static const std::set<std::string> kAfterNoun = {"on", "to", "at", "in", "from", "counting",
                                                     "that", "you", "is", "along", "down"};
    if (!cursor.AtEnd() && !cursor.Peek().is_punctuation && !kAfterNoun.count(cursor.Peek().lower)) {
      cursor.set_pos(start);
      return false;
    }
    cursor.AcceptAny(WalkingClauses());
    if (value > 0 && cursor.AcceptAny(FromTheEnd()).size()) value = -value;
    *side = v1::DIRECTION_UNSPECIFIED;
    Direction said;
    if (cursor.AcceptAny({"on this side", "on that side", "on the same side"}).size()) {
      *side = last_side_;
    } else if (ReadDirection(cursor, &said) &&
               (said == v1::DIRECTION_LEFT || said == v1::DIRECTION_RIGHT)) {
      *side = said;
    }
    if (value > 0 && cursor.AcceptAny(FromTheEnd()).size()) value = -value;
    *order = value;
    return true;
  }

  // Remembers the position just said, for "the next one"; a position from
  // the far end says nothing about the next.
  void NoteOrder(Direction side, int order) {
    last_side_ = side;
    if (order <= 0) return;
    last_order_ = order;
    last_order_on_[side] = std::max(last_order_on_[side], order);
  }

  // --- Rules ----------------------------------------------------------------

  bool Confirmation(Cursor& cursor) {
    static const std::initializer_list<absl::string_view> kYes = {
        "yes that is right", "yes that is correct", "yes it is", "yes", "that is right",
        "that is correct", "correct", "exactly", "yep", "yeah", "indeed", "right", "sure"};
    static const std::initializer_list<absl::string_view> kNo = {
        "no that is wrong", "no that is not right", "no", "that is wrong", "that is not right",
        "wrong", "incorrect", "nope"};
    const size_t start = cursor.pos();
    bool affirmative;
    std::string said = cursor.AcceptAny(kYes);
    if (!said.empty()) {
      affirmative = true;
    } else {
      said = cursor.AcceptAny(kNo);
      if (said.empty()) return false;
      affirmative = false;
    }
    // "Yes, that is right" with the comma.
    cursor.SkipPunctuation();
    if (affirmative) cursor.AcceptAny({"that is right", "that is correct", "it is"});
    else cursor.AcceptAny({"that is wrong", "that is not right"});
    // "right" alone must not eat "right of the table".
    if (said == "right" && !cursor.AtEnd() && !cursor.Peek().is_punctuation) return false;
    if (said == "no" && !cursor.AtEnd() && !cursor.Peek().is_punctuation &&
        !cursor.At(cursor.pos() - 1).is_punctuation) {
      return false;
    }
    v1::Confirmation* confirmation = result_.add_confirmations();
    confirmation->set_affirmative(affirmative);
    confirmation->mutable_span()->set_begin(cursor.SpanBegin(start));
    confirmation->mutable_span()->set_end(cursor.SpanEnd(cursor.pos()));
    return true;
  }

  bool Question(Cursor& cursor) {
    const size_t start = cursor.pos();
    v1::Question question;
    cursor.AcceptAny({"can you tell me", "could you tell me", "tell me", "do you know"});
    if (!cursor.AcceptAny({"where am i", "where are we", "where are you", "where is the robot",
                           "where do you think you are", "where are you now", "where am i now",
                           "which room are you in", "which place are you in",
                           "what room are you in", "what place are you in", "which room am i in",
                           "what room am i in", "which room are we in", "what room are we in",
                           "which place are we in", "in which room are you",
                           "in which room are we"})
             .empty()) {
      question.set_kind(v1::Question::KIND_WHERE_AM_I);
    } else if (!cursor.AcceptAny({"what is this place", "what place is this", "where is this",
                                  "what is this room", "which room is this", "what room is this",
                                  "which place is this", "what is the name of this place",
                                  "what is this", "where are we now"})
                    .empty()) {
      question.set_kind(v1::Question::KIND_WHAT_IS_THIS_PLACE);
    } else if (!cursor.AcceptAny({"which places have no name", "which places have no names",
                                  "what places have no name", "what places have no names",
                                  "which rooms have no name", "which rooms have no names",
                                  "which places are unnamed", "what places are unnamed",
                                  "which places do not have a name", "which places do not have names",
                                  "what places do not have a name", "which rooms are unnamed",
                                  "which places are not named", "what is still unnamed",
                                  "which places still have no name", "list the unnamed places",
                                  "which places lack a name", "are there any unnamed rooms",
                                  "are there any unnamed places", "are there unnamed rooms",
                                  "are there unnamed places", "are there any places without a name",
                                  "are there any rooms without a name",
                                  "are there places without names", "are there rooms without names",
                                  "is there any place without a name",
                                  "is there a place without a name", "what is unnamed",
                                  "which places are still unnamed", "show me the unnamed places"})
                    .empty()) {
      question.set_kind(v1::Question::KIND_UNNAMED_PLACES);
    } else if (cursor.Accept("how many")) {
      std::optional<Phrase> counted = ReadPhrase(cursor);
      question.set_kind(v1::Question::KIND_COUNT_PLACES);
      std::string what = counted ? absl::AsciiStrToLower(counted->text) : "rooms";
      // "how many offices does this floor have": the noun, not the verb.
      for (const char* verb : {" does", " do", " did", " have", " has", " can"}) {
        const size_t at = what.find(verb);
        if (at != std::string::npos) what.resize(at);
      }
      question.set_counted(what);
      while (!cursor.AtEnd() && !cursor.Peek().is_punctuation) cursor.set_pos(cursor.pos() + 1);
    } else if (!cursor.AcceptAny({"how do i get from", "how can i get from", "how do i go from",
                                  "how to get from", "how do we get from", "what is the way from",
                                  "how can i go from", "how do you get from"})
                    .empty()) {
      std::optional<Phrase> from = ReadPlaceName(cursor);
      if (!from || !cursor.Accept("to")) return false;
      std::optional<Phrase> to = ReadPlaceName(cursor);
      if (!to) return false;
      question.set_kind(v1::Question::KIND_ROUTE);
      question.set_from(from->text);
      question.set_to(to->text);
    } else if (!cursor.AcceptAny({"how do i get to", "how can i get to", "how do i go to",
                                  "how to get to", "how do we get to", "how can i reach",
                                  "how do i reach", "which way to", "what is the way to",
                                  "which way is", "how can i go to", "how do you get to",
                                  "show me the way to", "how far is", "what is the route to",
                                  "how do i find", "how can we get to", "the way to"})
                    .empty()) {
      std::optional<Phrase> to = ReadPlaceName(cursor);
      if (!to) return false;
      question.set_kind(v1::Question::KIND_ROUTE);
      question.set_to(to->text);
      if (cursor.Accept("from") && !cursor.Accept("here")) {
        std::optional<Phrase> from = ReadPlaceName(cursor);
        if (!from) return false;
        question.set_from(from->text);
      }
    } else if (!cursor.AcceptAny({"what is in", "what is inside", "what is there in",
                                  "what can i find in", "what do we have in", "what is kept in",
                                  "what objects are in", "what things are in", "what is at",
                                  "which objects are in", "what do you know about the contents of",
                                  "what is stored in", "what does", "list the objects in",
                                  "what have we got in"})
                    .empty()) {
      std::optional<Phrase> place = ReadPlaceName(cursor);
      if (!place) return false;
      cursor.AcceptAny({"contain", "have", "hold"});
      question.set_kind(v1::Question::KIND_WHAT_IS_IN);
      question.set_subject(place->text);
    } else if (!cursor.AcceptAny({"where is", "where are", "where can i find", "where do i find",
                                  "where could i find", "where would i find", "where can we find",
                                  "where can i get", "where is there", "where did you see",
                                  "where did i leave", "where was", "where might i find",
                                  "where should i look for", "where do we keep", "where do you keep",
                                  "where are the", "where will i find", "where can one find"})
                    .empty()) {
      const bool robot = cursor.Accept("robot");
      cursor.AcceptAny({"my", "our", "your", "his", "her", "their"});
      std::optional<Phrase> subject = ReadPhrase(cursor);
      if (!subject) return false;
      cursor.AcceptAny({"is", "are", "located", "kept"});
      question.set_kind(robot ? v1::Question::KIND_WHERE_IS_ROBOT : v1::Question::KIND_WHERE_IS);
      question.set_subject(subject->text);
    } else if (cursor.At(start).lower != "where" && cursor.Accept("where")) {
      // "do you know where the stapler is"
      cursor.AcceptAny({"my", "our", "your", "his", "her", "their"});
      std::optional<Phrase> subject = ReadPhrase(cursor);
      if (!subject || cursor.AcceptAny({"is", "are", "is kept", "are kept"}).empty()) return false;
      question.set_kind(v1::Question::KIND_WHERE_IS);
      question.set_subject(subject->text);
    } else {
      return false;
    }
    cursor.AcceptAny({"now", "from here", "please"});
    cursor.SkipPunctuation();
    if (!cursor.AtEnd() && !LooksLikeClauseStart(cursor) && !cursor.Looking("and")) return false;
    question.mutable_span()->set_begin(cursor.SpanBegin(start));
    question.mutable_span()->set_end(cursor.SpanEnd(cursor.pos()));
    *result_.add_questions() = std::move(question);
    return true;
  }

  bool Mission(Cursor& cursor) {
    const size_t start = cursor.pos();
    cursor.AcceptAny({"and then", "then", "after that", "first", "now"});
    v1::Mission mission;
    while (true) {
      const size_t goal_start = cursor.pos();
      if (!MissionGoal(cursor, &mission)) {
        cursor.set_pos(goal_start);
        break;
      }
      const size_t after = cursor.pos();
      const bool comma = cursor.AcceptPunctuation();
      if (cursor.AcceptAny({"and then", "and after that", "then", "and", "after that"}).empty() &&
          !comma) {
        cursor.set_pos(after);
        break;
      }
      cursor.SkipPunctuation();
    }
    if (mission.goals().empty()) return false;
    mission.mutable_span()->set_begin(cursor.SpanBegin(start));
    mission.mutable_span()->set_end(cursor.SpanEnd(cursor.pos()));
    *result_.add_missions() = std::move(mission);
    return true;
  }

  bool MissionGoal(Cursor& cursor, v1::Mission* mission) {
    if (!cursor.AcceptAny({"go back to", "come back to", "go to", "move to", "drive to",
                           "navigate to", "head to", "come to", "return to", "walk to",
                           "proceed to", "travel to", "take me to", "lead me to", "guide me to",
                           "get to", "go into", "enter"})
             .empty()) {
      std::optional<Phrase> place = ReadPlaceName(cursor);
      if (!place) return false;
      v1::MissionGoal* goal = mission->add_goals();
      goal->set_action(v1::MissionGoal::ACTION_GO);
      goal->set_target(place->text);
      // "the Room D, which is near to C": a fact about where it is.
      const size_t after = cursor.pos();
      cursor.SkipPunctuation();
      if (cursor.AcceptAny({"which is", "that is", "it is"}).size() > 0) {
        const std::string relation =
            cursor.AcceptAny({"near to", "near", "next to", "close to", "beside", "opposite",
                              "across from", "behind", "in front of"});
        std::optional<Phrase> other = relation.empty() ? std::nullopt : ReadPlaceName(cursor);
        if (other) {
          AddConnection(place->text, other->text, relation == "near to" ? "near" : relation,
                        place->begin, other->end, cursor);
          return true;
        }
      }
      cursor.set_pos(after);
      return true;
    }
    // "bring it to Anna": the object fetched just before.
    if (cursor.AcceptAny({"bring it", "bring them", "take it", "take them", "give it", "give them"})
            .size()) {
      v1::MissionGoal* bring = mission->add_goals();
      bring->set_action(v1::MissionGoal::ACTION_BRING);
      bring->set_target("speaker");
      if (cursor.AcceptAny({"to me", "back"}).empty() && cursor.Accept("to")) {
        std::optional<Phrase> person = ReadPhrase(cursor);
        if (person) bring->set_target(person->text);
      }
      return true;
    }
    std::string verb = cursor.AcceptAny({"bring me", "bring us", "bring", "fetch me", "fetch",
                                         "get me", "pick up", "grab", "take", "get", "find me",
                                         "find", "look for", "search for", "locate"});
    if (verb.empty()) return false;
    std::optional<Phrase> object = ReadPhrase(cursor);
    if (!object) return false;
    v1::MissionGoal* goal = mission->add_goals();
    const bool find = verb == "find" || verb == "find me" || verb == "look for" ||
                      verb == "search for" || verb == "locate";
    goal->set_action(find ? v1::MissionGoal::ACTION_FIND : v1::MissionGoal::ACTION_FETCH);
    goal->set_object(object->text);
    const size_t after = cursor.pos();
    cursor.SkipPunctuation();
    cursor.AcceptAny({"that is", "which is", "that are", "which are", "lying", "sitting"});
    RelationWord relation;
    std::optional<Phrase> support;
    if (ReadRelation(cursor, &relation) && (support = ReadPhrase(cursor))) {
      goal->set_relation(relation);
      goal->set_support(support->text);
    } else {
      cursor.set_pos(after);
    }
    if (absl::StartsWith(verb, "bring") || verb == "fetch me" || verb == "get me") {
      v1::MissionGoal* bring = mission->add_goals();
      bring->set_action(v1::MissionGoal::ACTION_BRING);
      bring->set_target("speaker");
      if (cursor.Accept("to")) {
        std::optional<Phrase> person = ReadPhrase(cursor);
        if (person) bring->set_target(person->text);
      }
    }
    return true;
  }

  // "a virtual place with 1 meter of radius", "a circle of half a meter
  // around you".
  std::optional<double> ReadRadius(Cursor& cursor) {
    const size_t start = cursor.pos();
    cursor.SkipPunctuation();
    cursor.AcceptAny({"with a radius of", "with radius", "of radius", "with", "of", "radius"});
    if (!cursor.Peek().is_number) {
      cursor.set_pos(start);
      return std::nullopt;
    }
    double radius = cursor.Peek().value;
    cursor.set_pos(cursor.pos() + 1);
    const std::string unit = cursor.AcceptAny({"meters", "metres", "meter", "metre", "m",
                                                "centimeters", "centimetres", "cm"});
    if (unit == "centimeters" || unit == "centimetres" || unit == "cm") radius /= 100;
    cursor.AcceptAny({"of radius", "radius", "in radius", "around you", "around here"});
    return radius;
  }

  bool VirtualPlace(Cursor& cursor) {
    const size_t start = cursor.pos();
    v1::VirtualPlaceStatement statement;
    if (!cursor.AcceptAny({"you are in", "you are at", "you are standing in", "we are in",
                           "this is", "here is", "there is", "this spot is", "this place is"})
             .empty()) {
      cursor.AcceptAny({"a", "an", "the"});
      if (cursor.AcceptAny({"virtual place", "virtual spot", "virtual area", "virtual zone",
                            "virtual room"})
              .empty()) {
        // "this spot is the charging place, a circle of half a meter around
        // you": a name, then the circle.
        std::optional<Phrase> name = ReadPlaceName(cursor);
        if (!name) return false;
        cursor.SkipPunctuation();
        if (!cursor.AcceptAny({"a circle of", "a circle with a radius of", "a virtual place of",
                               "a spot of", "an area of"})
                 .size()) {
          return false;
        }
        std::optional<double> radius = ReadRadius(cursor);
        if (!radius) return false;
        statement.set_name(name->text);
        statement.set_radius_m(*radius);
      } else {
        std::optional<double> radius = ReadRadius(cursor);
        statement.set_radius_m(radius.value_or(1.0));
        const size_t after = cursor.pos();
        cursor.SkipPunctuation();
        if (cursor.AcceptAny({"called", "named", "which is called", "and its name is"}).size()) {
          std::optional<Phrase> name = ReadPlaceName(cursor);
          if (name) statement.set_name(name->text);
        } else {
          cursor.set_pos(after);
        }
      }
    } else {
      return false;
    }
    statement.mutable_span()->set_begin(cursor.SpanBegin(start));
    statement.mutable_span()->set_end(cursor.SpanEnd(cursor.pos()));
    *result_.add_virtual_places() = std::move(statement);
    return true;
  }

  // "on your left", "to the right-hand side", "in front of you", "behind you".
  bool IsDirectionAhead(Cursor probe) const {
    Direction direction;
    return ReadDirection(probe, &direction);
  }

  static bool ReadDirection(Cursor& cursor, Direction* direction) {
    const size_t start = cursor.pos();
    if (!cursor.AcceptAny({"in front of you", "in your front", "at your front", "in front",
                           "straight ahead of you", "straight ahead", "ahead of you", "ahead",
                           "opposite you", "facing you", "in front of the robot"})
             .empty()) {
      *direction = v1::DIRECTION_FRONT;
      // "Opposite you on the right is the archive": the side says more.
      Cursor probe = cursor;
      probe.SkipPunctuation();
      Direction side;
      if (ReadDirection(probe, &side) &&
          (side == v1::DIRECTION_LEFT || side == v1::DIRECTION_RIGHT)) {
        *direction = side;
        cursor.set_pos(probe.pos());
      }
      return true;
    }
    if (!cursor.AcceptAny({"behind you", "at your back", "behind your back", "behind the robot",
                           "behind"})
             .empty()) {
      // "behind the table" is an object's place, not the robot's back.
      if (cursor.Looking("the") && cursor.At(start).lower == "behind" && cursor.pos() == start + 1) {
        cursor.set_pos(start);
        return false;
      }
      *direction = v1::DIRECTION_BEHIND;
      return true;
    }
    // "left of you", "to the right of you", "on the left of the robot".
    for (absl::string_view prefix : {"", "to the ", "on the ", "at the "}) {
      for (absl::string_view side : {"left", "right"}) {
        for (absl::string_view of : {" of you", " of the robot", " of me"}) {
          if (cursor.Accept(absl::StrCat(prefix, side, of))) {
            *direction = side == "left" ? v1::DIRECTION_LEFT : v1::DIRECTION_RIGHT;
            return true;
          }
        }
      }
    }
    // "over on your right".
    if (cursor.Looking("over") && (cursor.Looking("on", 1) || cursor.Looking("to", 1))) {
      cursor.Accept("over");
    }
    if (cursor.AcceptAny({"on", "to", "at", "in", "by"}).empty()) {
      cursor.set_pos(start);
      return false;
    }
    const bool yours = !cursor.AcceptAny({"your", "its", "the robot's", "the"}).empty() &&
                       (cursor.At(cursor.pos() - 1).lower == "your" ||
                        cursor.At(cursor.pos() - 1).lower == "its");
    std::string side = cursor.AcceptAny({"left-hand", "right-hand", "left", "right"});
    if (absl::EndsWith(side, "-hand")) side = side.substr(0, side.size() - 5);
    if (side.empty()) {
      cursor.set_pos(start);
      return false;
    }
    cursor.AcceptAny({"hand side", "-hand side", "hand wall", "hand", "side", "wall"});
    // "on the left of the table" relates an object, not the robot.
    if (!yours && cursor.Looking("of")) {
      cursor.set_pos(start);
      return false;
    }
    *direction = side == "left" ? v1::DIRECTION_LEFT : v1::DIRECTION_RIGHT;
    return true;
  }

  bool GlassWall(Cursor& cursor) {
    const size_t start = cursor.pos();
    Direction direction;
    bool direction_first = ReadDirection(cursor, &direction);
    if (direction_first) {
      cursor.SkipPunctuation();
      cursor.AcceptAny({"you have", "there is", "is", "there's"});
    } else {
      cursor.AcceptAny({"you have", "there is", "there's", "we have"});
    }
    cursor.AcceptAny({"a", "one", "the"});
    if (!cursor.Accept("glass wall") && !cursor.Accept("glass window") &&
        !cursor.Accept("glass partition")) {
      return false;
    }
    if (!direction_first) {
      if (!ReadDirection(cursor, &direction)) return false;
    }
    v1::GlassWallStatement wall;
    wall.set_direction(direction);
    wall.mutable_span()->set_begin(cursor.SpanBegin(start));
    wall.mutable_span()->set_end(cursor.SpanEnd(cursor.pos()));
    *result_.add_glass_walls() = std::move(wall);
    return true;
  }

  // The verb phrases that give a place another name: "room A is also
  // known as John's office", "... is referred to as", "... goes by".
  static absl::Span<const absl::string_view> AliasPhrases() {
    static constexpr absl::string_view kPhrases[] = {
            "is known also as", "is called also", "is named also", "is also known as",
            "is also called", "is known as", "is called",
            "is also named", "is named", "is also referred to as", "is referred to as",
            "is sometimes called", "is sometimes known as", "is otherwise known as",
            "is often called", "is usually called", "is commonly called", "also goes by",
            "goes by", "is known also as", "is called also", "also is called",
            "also is known as", "is also known like", "is known like", "can also be called",
            "is also nicknamed", "is nicknamed", "is also aka", "is aka", "is better known as",
            "is otherwise referred to as", "is designated", "is designated as",
            "is also designated", "is labelled", "is labeled", "is signposted as",
            "is know also as", "is know as", "is also know as", "also is known as",
            "is commonly referred to as", "is often referred to as", "is usually referred to as",
            "is sometimes referred to as", "is also commonly called", "is also call",
            "is call", "is called as", "is also labelled", "is also labeled",
            "also goes under the name", "goes under the name", "also goes by the name of",
            "goes by the name of", "also goes by the name", "goes by the name", "is also listed as", "is listed as",
            "shall also be referred to as", "shall be referred to as",
            "should also be referred to as", "should be referred to as",
            "may also be referred to as", "may be referred to as", "is also to be called",
            "shall also be called", "shall be called", "may also be called",
            "is additionally known by the name", "is additionally known as",
            "is known by the name", "is also known by the name", "is alternatively termed",
            "is alternatively called", "is alternatively known as", "is also termed",
            "is termed", "bears the alternative name", "bears the name", "also bears the name",
            "is known informally as", "is informally known as", "is informally called",
            "is known to staff as", "is known to everyone as", "is more commonly called",
            "is more commonly known as", "has a second name", "has another name",
            "has a nickname", "has an alias", "also has the name", "doubles as",
            "also doubles as", "is the same room as", "is the same place as"};
    // Longest first: "goes by the name" before "goes by".
    static const auto* sorted = [] {
      auto* phrases = new std::vector<absl::string_view>(std::begin(kPhrases), std::end(kPhrases));
      std::stable_sort(phrases->begin(), phrases->end(), [](absl::string_view a, absl::string_view b) {
        return std::count(a.begin(), a.end(), ' ') > std::count(b.begin(), b.end(), ' ');
      });
      return phrases;
    }();
    return *sorted;
  }

  // Aliases after a name: ", also known as John's office".
  void ReadAliases(Cursor& cursor, std::vector<std::string>* aliases) {
    while (true) {
      const size_t before = cursor.pos();
      cursor.SkipPunctuation();
      // ", which we also call the print room".
      bool we_call =
          !cursor.AcceptAny({"which we", "which people", "that we", "that people", "which they",
                             "which everybody", "which everyone", "which the staff",
                             "which most people", "what we", "what people"})
               .empty() &&
          !cursor.AcceptAny({"also call", "call", "calls", "usually call", "sometimes call",
                             "often call", "also calls"})
               .empty();
      if (!we_call && cursor.Looking("which") && cursor.Looking("the", 1)) {
        // "which the students call the robotics lab".
        for (size_t k = 2; k <= 4 && cursor.pos() + k < cursor.size(); ++k) {
          const std::string& word = cursor.At(cursor.pos() + k).lower;
          if (cursor.At(cursor.pos() + k).is_punctuation) break;
          if (word == "call" || word == "calls") {
            cursor.set_pos(cursor.pos() + k + 1);
            we_call = true;
            break;
          }
        }
      }
      if (!we_call) cursor.AcceptAny({"which is", "that is"});
      // "room A, also John's office".
      if (!we_call && cursor.Looking("also") && absl::StrContains(cursor.Peek(1).lower, "'s")) {
        cursor.Accept("also");
        if (std::optional<Phrase> alias = ReadPlaceName(cursor)) {
          aliases->push_back(alias->text);
          continue;
        }
        cursor.set_pos(before);
        return;
      }
      if (!we_call && cursor.AcceptAny(AliasPhrases()).empty() &&
          cursor.AcceptAny({"also known as", "aka", "also called", "otherwise known as",
                            "known as", "sometimes called", "also referred to as",
                            "referred to as", "also named", "also goes by",
                            "better known as", "otherwise referred to as", "also designated",
                            "known to all as", "known to everyone as", "known to us as",
                            "designated", "also labelled", "also labeled",
                            "which bears the alternative name", "which bears the name",
                            "bearing the name", "or"})
              .empty()) {
        cursor.set_pos(before);
        return;
      }
      std::optional<Phrase> alias = ReadPlaceName(cursor);
      if (!alias) {
        cursor.set_pos(before);
        return;
      }
      aliases->push_back(alias->text);
      SkipWhoSaysIt(cursor);
    }
  }

  // "..., or the quiet room as everyone calls it", "known to all as X":
  // who uses the other name says nothing about the map.
  static void SkipWhoSaysIt(Cursor& cursor) {
    const size_t start = cursor.pos();
    if (!cursor.Accept("as")) return;
    size_t end = cursor.pos();
    while (end < cursor.size() && end < start + 6 && !cursor.At(end).is_punctuation) {
      const std::string& word = cursor.At(end).lower;
      if (word == "call" || word == "calls" || word == "say" || word == "says" ||
          word == "know" || word == "knows" || word == "name" || word == "names") {
        size_t stop = end + 1;
        if (stop < cursor.size() && (cursor.At(stop).lower == "it" || cursor.At(stop).lower == "them")) {
          ++stop;
        }
        cursor.set_pos(stop);
        return;
      }
      ++end;
    }
    cursor.set_pos(start);
  }

  bool RobotPlace(Cursor& cursor) {
    const size_t start = cursor.pos();
    cursor.AcceptAny({"now", "ok", "okay", "so", "well", "alright", "right now"});
    cursor.SkipPunctuation();
    // "In this corridor, the first door ..." / "Here in the hallway, ...".
    {
      const size_t here = cursor.pos();
      cursor.Accept("here");
      const std::string in = cursor.AcceptAny({"in this", "in the", "inside this", "along this"});
      if (!in.empty()) {
        // "In the kitchen, there is a book": a room said with "the" is
        // where the object is, not where the robot stands.
        const std::string kind =
            in == "in the" ? cursor.AcceptAny({"corridor", "hallway", "hall", "passage"})
                           : cursor.AcceptAny({"corridor", "hallway", "hall", "passage", "room",
                                               "office", "lab", "kitchen"});
        Cursor after = cursor;
        after.SkipPunctuation();
        const bool object_follows =
            !after.AcceptAny({"there is", "there are", "you will find", "you can find",
                              "you find", "you will see", "you can see", "we have", "is a",
                              "is an", "are"})
                 .empty();
        if (!kind.empty() && (cursor.Peek().is_punctuation || cursor.AtEnd()) && !object_follows) {
          AddRobotStatement(kind, {}, start, cursor);
          return true;
        }
      }
      cursor.set_pos(here);
    }
    {
      // Notes: "Corridor.", "In corridor.", "You: corridor.", "Current
      // location: hallway."
      const size_t here = cursor.pos();
      if (cursor.AcceptAny({"current location", "your location", "robot location",
                            "robot's location", "location", "you", "robot"})
              .size()) {
        if (cursor.Peek().text != ":") cursor.set_pos(here);
        cursor.SkipPunctuation();
      }
      cursor.AcceptAny({"in the", "in", "on the", "at the"});
      const std::string kind = cursor.AcceptAny({"corridor", "hallway", "hall", "passage"});
      // "Robot location: corridor, facing down it."
      if (!kind.empty() && cursor.Peek().text == "," &&
          (cursor.Looking("facing", 1) || cursor.Looking("looking", 1) ||
           cursor.Looking("heading", 1))) {
        cursor.set_pos(cursor.size());
      }
      if (!kind.empty() && cursor.AtEnd()) {
        AddRobotStatement(kind, {}, start, cursor);
        return true;
      }
      cursor.set_pos(here);
    }
    if (cursor.AcceptAny({"you are", "we are", "the robot is", "robot is", "you stand",
                          "you find yourself", "you stay", "you are standing", "you are now",
                          "here we are", "here you are", "here we stand", "we stand",
                          "we begin", "we start", "our tour starts", "the tour starts",
                          "we are standing", "we're standing"})
            .empty()) {
      return false;
    }
    cursor.AcceptAny({"positioned", "presently located", "currently located", "presently",
                      "stationed"});
    cursor.AcceptAny({"now", "currently", "right now", "at the moment", "here", "at present",
                      "presently"});
    cursor.AcceptAny({"standing", "sitting", "located", "parked", "waiting", "situated", "placed"});
    const bool at_part =
        !cursor.AcceptAny({"at the start of", "at the beginning of", "at the entrance of",
                           "at the entrance to", "at one end of", "at the near end of"})
             .empty();
    if (!at_part &&
        cursor.AcceptAny({"in", "on", "at", "inside", "within", "in the middle of"}).empty()) {
      return false;
    }
    std::optional<Phrase> name = ReadPlaceName(cursor);
    if (!name) return false;
    std::vector<std::string> aliases;
    ReadAliases(cursor, &aliases);
    cursor.AcceptAny({"now", "right now", "at the moment"});
    // "..., facing the exit": the heading comes from the pose, not words.
    {
      const size_t before = cursor.pos();
      cursor.SkipPunctuation();
      if (cursor.AcceptAny({"facing", "looking at", "looking towards", "looking toward",
                            "looking down", "heading to", "heading towards", "looking"})
              .size() &&
          ReadPhrase(cursor)) {
      } else {
        cursor.set_pos(before);
      }
    }
    AddRobotStatement(name->text, std::move(aliases), start, cursor);
    return true;
  }

  // The robot is in the place `name`, as the words from `start` to the
  // cursor say.
  void AddRobotStatement(std::string name, std::vector<std::string> aliases, size_t start,
                         const Cursor& cursor) {
    RobotStatement statement;
    statement.name = std::move(name);
    statement.aliases = std::move(aliases);
    statement.span.set_begin(cursor.SpanBegin(start));
    statement.span.set_end(cursor.SpanEnd(cursor.pos()));
    robot_statements_.push_back(std::move(statement));
  }

  bool Naming(Cursor& cursor) {
    const size_t start = cursor.pos();
    const std::string form = cursor.AcceptAny({"the name of this place is", "the name of this room is",
                          "the name of this area is", "this place is called", "this place is named",
                          "this room is called", "this room is named", "this place is known as",
                          "this area is called", "this spot is called", "we call this place",
                          "we call this room", "we call this", "people call this place",
                          "people call this room", "call this room", "this room is known as",
                          "call this place", "name this place", "this place is", "this room is",
                          "this is called", "this is", "here is", "it is called", "you can call this place",
                          "this area is"});
    if (form.empty()) return false;
    std::optional<Phrase> name = ReadPlaceName(cursor);
    if (!name) return false;
    if (form == "this is" || form == "here is" || form == "this place is" ||
        form == "this room is") {
      // Like "you are in X": it names the robot's place when said alone,
      // and anchors a description said with it ("This is the corridor.
      // On your left ...").
      std::vector<std::string> aliases;
      ReadAliases(cursor, &aliases);
      AddRobotStatement(name->text, std::move(aliases), start, cursor);
      return true;
    }
    v1::Naming naming;
    naming.set_name(name->text);
    naming.set_kind(PlaceKind(name->text));
    std::vector<std::string> aliases;
    ReadAliases(cursor, &aliases);
    for (const std::string& alias : aliases) naming.add_aliases(alias);
    naming.mutable_span()->set_begin(cursor.SpanBegin(start));
    naming.mutable_span()->set_end(cursor.SpanEnd(cursor.pos()));
    *result_.add_namings() = std::move(naming);
    return true;
  }

  bool Count(Cursor& cursor) {
    // "8 rooms.", "3 rooms total", "rooms: 3".
    if (cursor.Peek().is_number && (cursor.Looking("rooms", 1) || cursor.Looking("room", 1))) {
      const size_t start = cursor.pos();
      const double n = cursor.Peek().value;
      cursor.set_pos(cursor.pos() + 2);
      cursor.AcceptAny({"in total", "total", "altogether", "on this floor", "on the floor"});
      if (cursor.AtEnd()) {
        result_.mutable_description()->set_room_count(static_cast<int>(n));
        described_ = true;
        return true;
      }
      cursor.set_pos(start);
    }
    if (cursor.AcceptAny({"there are"}).size()) {
      if (!cursor.Peek().is_number) return false;
      const double n = cursor.Peek().value;
      cursor.set_pos(cursor.pos() + 1);
      if (cursor.AcceptAny({"rooms", "places", "offices"}).empty()) return false;
      // "there are 3 rooms on your left" lists them: not a count of the floor.
      if (IsDirectionAhead(cursor) || cursor.Looking("there")) return false;
      cursor.AcceptAny({"on this floor", "in this house", "here", "in total", "on the floor",
                        "in this building"});
      result_.mutable_description()->set_room_count(static_cast<int>(n));
      described_ = true;
      return true;
    }
    cursor.AcceptAny({"in", "on"});
    cursor.AcceptAny({"this", "the", "our"});
    if (cursor.AcceptAny({"floor", "house", "building", "flat", "apartment", "level", "storey",
                          "story", "place", "office", "home", "area", "department", "wing"})
            .empty()) {
      return false;
    }
    if (cursor.AcceptAny({"is divided into", "is divided in", "is split into", "is split in",
                          "is made of", "is made up of", "consists of", "contains", "has",
                          "have", "is composed of", "has got", "layout", "are",
                          "is organised in", "is organized in", "comprises"})
            .empty()) {
      return false;
    }
    cursor.SkipPunctuation();
    cursor.AcceptAny({"exactly", "about", "only"});
    if (!cursor.Peek().is_number) return false;
    const double n = cursor.Peek().value;
    cursor.set_pos(cursor.pos() + 1);
    if (cursor.AcceptAny({"rooms", "places", "offices", "spaces", "areas", "room"}).empty()) {
      return false;
    }
    // "... six rooms and a corridor": the corridor is not one of the rooms.
    const size_t after = cursor.pos();
    cursor.SkipPunctuation();
    if (cursor.AcceptAny({"and", "plus"}).empty() ||
        cursor.AcceptAny({"a", "one", "the", "two", "#"}).empty() ||
        cursor.AcceptAny({"corridor", "corridors", "hallway", "hallways", "hall"}).empty()) {
      cursor.set_pos(after);
    }
    result_.mutable_description()->set_room_count(static_cast<int>(n));
    described_ = true;
    return true;
  }

  // "the first door on your left is the copy room", "the second one is
  // room E".
  bool Ordinal(Cursor& cursor) {
    int order = 0;
    cursor.Accept("and");
    {
      // "Right at the end is I-109": the last on the side being told.
      const size_t start = cursor.pos();
      if ((last_side_ == v1::DIRECTION_LEFT || last_side_ == v1::DIRECTION_RIGHT) &&
          cursor.AcceptAny({"right at the end", "at the very end", "at the far end",
                            "all the way at the end", "at the end"})
              .size() &&
          cursor.AcceptAny({"there is", "is", "comes", "you have", "you will find", "we have",
                            "lies"})
              .size()) {
        std::optional<Phrase> name = ReadPlaceName(cursor);
        if (name) {
          v1::HumanPlace* place = Place(name->text, name->begin, name->end, cursor);
          SetDirection(place, last_side_, -1);
          ReadNameRemarks(cursor, &*name, place);
          return true;
        }
      }
      cursor.set_pos(start);
    }
    static constexpr absl::string_view kDoorVerbs[] = {
        "is for", "leads to", "leads into", "opens to", "opens into", "opens onto", "goes to",
        "belongs to", "is", "to"};
    if (cursor.Looking("door") && cursor.Peek(1).is_number &&
        (cursor.Peek(2).text == ":" || [&] {
          Cursor probe = cursor;
          probe.set_pos(probe.pos() + 2);
          return !probe.AcceptAny(kDoorVerbs).empty();
        }()) &&
        last_side_ != v1::DIRECTION_UNSPECIFIED) {
      // "Door 2: the living room", "door one leads to the copy room, door
      // two to room E", on the side being told.
      bool more = true;
      int placed = 0;
      while (more) {
        const double number = cursor.Peek(1).value;
        const size_t item = cursor.pos();
        cursor.set_pos(cursor.pos() + 2);
        if (cursor.Peek().text == ":") cursor.SkipPunctuation();
        else cursor.AcceptAny(kDoorVerbs);
        std::optional<Phrase> name = ReadPlaceName(cursor);
        // A door number is a position on one side: a few, not thousands.
        if (!name || !(number >= 1 && number <= kMaxDoorNumber)) {
          if (placed == 0) return false;
          cursor.set_pos(item);  // "door 1: room A, door 2." keeps room A
          break;
        }
        order = static_cast<int>(number);
        ++placed;
        v1::HumanPlace* place = Place(name->text, name->begin, name->end, cursor);
        SetDirection(place, last_side_, order);
        ReadNameRemarks(cursor, &*name, place);  // "Door 3: room A, known as John's office"
        NoteOrder(last_side_, order);
        const size_t after = cursor.pos();
        cursor.SkipPunctuation();
        cursor.AcceptAny({"and", "then"});
        more = cursor.Looking("door") && cursor.Peek(1).is_number;
        if (!more) cursor.set_pos(after);
      }
      return true;
    }
    bool noun_read = false;
    if (cursor.Accept("the") || cursor.Accept("your")) {
      order = ReadOrdinal(cursor);
      // "the door closest to you", "the room furthest from us".
      const size_t noun = cursor.pos();
      if (order == 0 && cursor.AcceptAny({"door", "room", "one", "office"}).size()) {
        if (cursor.AcceptAny({"closest to you", "nearest to you", "nearest you", "closest to us",
                              "nearest to us", "nearest us", "closest to the robot",
                              "nearest to the robot", "closest", "nearest"})
                .size()) {
          order = 1;
        } else if (cursor.AcceptAny({"farthest from you", "furthest from you", "farthest from us",
                                     "furthest from us", "farthest away", "furthest away",
                                     "farthest", "furthest"})
                       .size()) {
          order = -1;
        }
        if (order != 0) noun_read = true;
        else cursor.set_pos(noun);
      }
      if (order == 0) {
        // "the next one", "the one after that", "the following door".
        if (cursor.AcceptAny({"one after that", "one after it", "one after", "room after that",
                              "door after that", "one that follows", "following"})
                .size()) {
          order = last_order_ + 1;
        } else if (cursor.AcceptAny({"one before it", "one before that", "door before it",
                                     "room before it"})
                       .size() &&
                   last_placed_ref() != nullptr) {
          // "The last one on the left is I-109, and the one before it is
          // room A": one nearer than the place just placed.
          const int at = last_placed_ref()->order();
          order = at > 1 || at < 0 ? at - 1 : 0;
          if (order == 0) return false;
          if (last_side_ == v1::DIRECTION_UNSPECIFIED) last_side_ = last_placed_ref()->direction();
        } else if (!cursor.Accept("next")) {
          return false;
        } else {
          order = last_order_ + 1;
        }
      }
    } else if ((order = ReadBareOrdinal(cursor)) != 0) {
      // "First on your left is the kitchen, second is the lab", "last is
      // the gym", "second: the lab".
      bool colon = cursor.Peek().text == ":";
      cursor.SkipPunctuation();
      Direction direction = last_side_;
      // "1st left: the server room", "first door at your left is ..."; after
      // a colon ("first: room A") the name begins.
      bool noun = false;
      if (!colon) {
        // "2nd room E" is a name, "1st door copy room" a position and a name.
        noun = cursor.Accept("door") || (cursor.Looking("room") && cursor.Looking("on", 1) &&
                                         cursor.Accept("room"));
        if (cursor.Accept("left")) direction = v1::DIRECTION_LEFT;
        else if (cursor.Accept("right")) direction = v1::DIRECTION_RIGHT;
        else ReadDirection(cursor, &direction);
      }
      if (direction == v1::DIRECTION_UNSPECIFIED) return false;
      colon |= cursor.Peek().text == ":";
      const bool comma = cursor.Peek().text == ",";
      cursor.SkipPunctuation();
      // Notes without a verb: "on your left 1st door copy room, 2nd room E,
      // 3rd I-109", "right side 1st the bathroom, 2nd the archive".
      const bool bare = !colon && !comma && (noun || last_side_ == direction);
      if (cursor.AcceptAny({"is", "comes", "there is", "you have"}).empty() && !colon && !bare) {
        return false;
      }
      std::optional<Phrase> name = ReadPlaceName(cursor);
      if (!name) return false;
      v1::HumanPlace* place = Place(name->text, name->begin, name->end, cursor);
      SetDirection(place, direction, order);
      ReadNameRemarks(cursor, &*name, place);
      NoteOrder(direction, order);
      // ", 2nd lab 3, 3rd office 12": more of the same, each with its own
      // position.
      while (true) {
        const size_t before = cursor.pos();
        cursor.SkipPunctuation();
        cursor.AcceptAny({"and", "then"});
        const int next = ReadOrdinal(cursor);
        if (next == 0) {
          cursor.set_pos(before);
          break;
        }
        cursor.Accept("door");
        cursor.SkipPunctuation();
        cursor.AcceptAny({"is", "comes"});
        std::optional<Phrase> more = ReadPlaceName(cursor);
        if (!more) {
          cursor.set_pos(before);
          break;
        }
        v1::HumanPlace* next_place = Place(more->text, more->begin, more->end, cursor);
        SetDirection(next_place, direction, next);
        ReadNameRemarks(cursor, &*more, next_place);
        NoteOrder(direction, next);
      }
      return true;
    } else if (cursor.AcceptAny({"next", "right after that", "right after it", "just after that",
                                 "just after it", "immediately after that", "after that",
                                 "then", "after is", "after it is", "after this is",
                                 "after this", "and after", "further along",
                                 "farther along", "further on", "further down"})
                   .size()) {
      // "..., then comes the living room, and right after that room A,
      // which is John's office, then the gym".
      cursor.AcceptAny({"there is", "comes", "is", "you have", "we have", "you will find"});
      if (last_side_ == v1::DIRECTION_UNSPECIFIED) return false;
      std::vector<Phrase> names = ReadPlaceList(cursor);
      if (names.empty()) return false;
      AddSideList(names, last_side_, last_order_, cursor);
      return true;
    } else {
      return false;
    }
    // "the second door", "the second one", or "the second" alone before
    // its verb.
    if (!noun_read &&
        cursor.AcceptAny({"door", "room", "one", "place", "entrance", "opening", "office"}).empty() &&
        !cursor.Looking("is") && !IsDirectionAhead(cursor)) {
      return false;
    }
    // "the first door you pass on your left": told walking.
    cursor.AcceptAny(WalkingClauses());
    // "the second door from the end on the left", "the last one on this side".
    if (order > 0 && cursor.AcceptAny(FromTheEnd()).size()) order = -order;
    Direction direction = last_side_;
    if (cursor.AcceptAny({"on this side", "on that side", "on the same side"}).empty()) {
      ReadDirection(cursor, &direction);
    }
    if (order > 0 && cursor.AcceptAny(FromTheEnd()).size()) order = -order;
    if (direction == v1::DIRECTION_UNSPECIFIED) return false;
    cursor.SkipPunctuation();
    if (cursor.AcceptAny({"is for", "leads to", "leads into", "belongs to", "opens to", "is",
                          "goes to"})
            .empty()) {
      return false;
    }
    std::optional<Phrase> name = ReadPlaceName(cursor);
    if (!name) return false;
    v1::HumanPlace* place = Place(name->text, name->begin, name->end, cursor);
    SetDirection(place, direction, order);
    ReadNameRemarks(cursor, &*name, place);  // "..., also John's office", ", 5 by 4 m"
    NoteOrder(direction, order);
    ReadFollowers(cursor, direction, order);
    return true;
  }

  // ", followed by the lab and the gym" after a place said with its order.
  void ReadFollowers(Cursor& cursor, Direction direction, int order) {
    const size_t before = cursor.pos();
    cursor.SkipPunctuation();
    if (order <= 0 || cursor.AcceptAny({"followed by", "and then", "then", "and after it",
                                        "after it", "and after that", "after that"})
                          .empty()) {
      cursor.set_pos(before);
      return;
    }
    cursor.SkipPunctuation();
    cursor.AcceptAny({"come", "comes", "there is", "there are", "is", "you have"});
    std::vector<Phrase> names = ReadPlaceList(cursor);
    if (names.empty()) {
      cursor.set_pos(before);
      return;
    }
    AddSideList(names, direction, order, cursor);
  }

  // "On your left you have the bathroom, and then room1", "To your right:
  // office 14 and the lounge", "at your left there are 2 rooms, A and B".
  bool Directions(Cursor& cursor) {
    Direction direction;
    // "further down on the left is room 9": the side's list goes on.
    // "beyond it is the lab": the last side's list goes on.
    const bool after_it = !cursor.AcceptAny({"and beyond it", "beyond it", "and after it",
                                             "after it", "and past it", "past it",
                                             "and next to it", "next to it", "and beyond that",
                                             "beyond that one", "after that one",
                                             "and on the same side", "on the same side",
                                             "on that same side", "on that side"})
                               .empty();
    const bool continued = !after_it &&
                           !cursor.AcceptAny({"further down", "further along", "further on",
                                              "farther down", "farther along", "beyond that",
                                              "after that", "then", "next", "and then"})
                                .empty();
    if (after_it) {
      direction = last_side_;
      if (direction == v1::DIRECTION_UNSPECIFIED) return false;
      ReadDirection(cursor, &direction);
    } else if (cursor.AcceptAny({"turn left and", "if you turn left", "turning left"}).size()) {
      // "Turn left and you will find the kitchen."
      direction = v1::DIRECTION_LEFT;
    } else if (cursor.AcceptAny({"turn right and", "if you turn right", "turning right"})
                   .size()) {
      direction = v1::DIRECTION_RIGHT;
    } else if ((cursor.Looking("left") || cursor.Looking("right")) &&
               (cursor.Peek(1).text == ":" || cursor.Peek(1).text == ",")) {
      // "Left: the kitchen and the lab."
      direction = cursor.Peek().lower == "left" ? v1::DIRECTION_LEFT : v1::DIRECTION_RIGHT;
      cursor.set_pos(cursor.pos() + 1);
    } else if (cursor.Looking("your") && (cursor.Looking("left", 1) || cursor.Looking("right", 1)) &&
               (cursor.Looking("has", 2) || cursor.Looking("contains", 2))) {
      // "Your left has the kitchen and the lab."
      direction = cursor.Peek(1).lower == "left" ? v1::DIRECTION_LEFT : v1::DIRECTION_RIGHT;
      cursor.set_pos(cursor.pos() + 3);
    } else if (last_side_ != v1::DIRECTION_UNSPECIFIED && last_side_ != v1::DIRECTION_FRONT &&
               last_side_ != v1::DIRECTION_BEHIND &&
               !cursor.Looking("opposite you") &&
               cursor.AcceptAny({"on the other side of the corridor", "on the other side",
                                 "on the other wall", "on the opposite wall",
                                 "on the opposite side", "across the corridor", "across the hall",
                                 "across the hallway", "directly opposite", "opposite"})
                   .size() &&
               // "Opposite the copy room is ..." relates two places.
               (cursor.AtEnd() || cursor.Peek().is_punctuation ||
                cursor.Looking("is") || cursor.Looking("are") || cursor.Looking("there") ||
                cursor.Looking("you") || cursor.Looking("we") || cursor.Looking("lies") ||
                cursor.Looking("sits") || cursor.Looking("from"))) {
      if (cursor.Looking("from")) return false;  // "across the corridor from X is Y"
      // "On the other side, ...": the side opposite the one just listed.
      direction = last_side_ == v1::DIRECTION_LEFT ? v1::DIRECTION_RIGHT : v1::DIRECTION_LEFT;
    } else if (!ReadSideHeading(cursor, &direction) && !ReadDirection(cursor, &direction)) {
      return false;
    }
    cursor.SkipPunctuation();
    cursor.AcceptAny(InOrderPhrases());
    SkipRemarkToColon(cursor);
    cursor.SkipPunctuation();
    // "On your left, the first door is the lab": the ordinal's own rule,
    // on this side.
    {
      Cursor probe = cursor;
      const bool article = probe.Accept("the");
      // "Left wall, door 1: the reception".
      const bool numbered_door =
          probe.Looking("door") && probe.Peek(1).is_number &&
          (probe.Peek(2).text == ":" || probe.Looking("is", 2) || probe.Looking("leads", 2) ||
           probe.Looking("opens", 2) || probe.Looking("goes", 2) || probe.Looking("to", 2));
      const bool only = probe.Looking("only") || probe.Looking("just");  // "only room C"
      const bool superlative =
          article && (probe.Looking("door") || probe.Looking("room") || probe.Looking("one")) &&
          (probe.Looking("closest", 1) || probe.Looking("nearest", 1) ||
           probe.Looking("farthest", 1) || probe.Looking("furthest", 1));
      if ((numbered_door || superlative ||
           (!only && (article ? ReadOrdinal(probe) : ReadBareOrdinal(probe)) != 0 &&
                           (probe.Looking("is") || probe.Looking("door") ||
                            probe.Looking("room") || probe.Looking("one") ||
                            probe.Looking("office") || probe.Peek().text == ":" ||
                            (!article && probe.Looking("the"))))) &&
          !continued && !after_it) {
        return OnSide(direction, [&] { return Ordinal(cursor); });
      }
    }
    // "On the left, the library is second."
    {
      Cursor probe = cursor;
      std::optional<Phrase> name = ReadPlaceName(probe);
      if (name && !continued && !after_it && probe.AcceptAny({"is", "comes"}).size()) {
        probe.Accept("the");
        if (ReadOrdinal(probe) != 0) {
          return OnSide(direction, [&] { return SubjectFirst(cursor); });
        }
      }
      // "On the right, the archive is after the bathroom", "on the left,
      // the library sits between the kitchen and room D".
      Cursor relation = cursor;
      name = ReadPlaceName(relation);
      if (name && !continued && !after_it &&
          relation.AcceptAny({"is", "lies", "sits", "comes", "stands"}).size()) {
        relation.AcceptAny({"just", "right", "directly", "immediately"});
        if (relation.AcceptAny({"after", "before", "beyond", "past", "between", "next to",
                             "opposite", "across from", "beside"})
                .size()) {
          const size_t clause = cursor.pos();
          return OnSide(direction, [&] {
            if (!AfterComes(cursor) && !(cursor.set_pos(clause), SubjectFirst(cursor))) return false;
            v1::HumanPlace* place = Place(name->text, name->begin, name->end, cursor);
            if (place->direction() == v1::DIRECTION_UNSPECIFIED) SetDirection(place, direction, 0);
            return true;
          });
        }
      }
    }
    cursor.AcceptAny({"first", "first of all"});
    // "In front of you, at the end of the hallway, there is the lab."
    std::optional<Phrase> end_of;
    {
      const size_t before = cursor.pos();
      if (cursor.Accept("at the end of")) end_of = ReadPlaceName(cursor);
      if (!end_of) cursor.set_pos(before);
      cursor.SkipPunctuation();
    }
    cursor.AcceptAny({"we have got", "you have got", "there are", "are located", "is located",
                      "are found", "is found", "are situated",
                      "is situated", "one finds", "one will find", "you will pass by",
                      "you pass by",
                      "you have got", "you have", "you can see", "you will find", "you find",
                      "you will see", "you see", "there is", "there are", "we have", "is", "are",
                      "lies", "lie", "stands", "you can find", "there should be", "sits",
                      "you will have", "comes", "come", "you will pass", "you pass",
                      "you will come to", "you will come across", "you will reach",
                      "you will get to", "you will notice", "you can also find", "has", "have",
                      "contains", "it is", "they are", "there you have"});
    cursor.SkipPunctuation();
    cursor.AcceptAny(InOrderPhrases());  // "are located, in order of increasing distance, A"
    cursor.SkipPunctuation();
    // "there are three: A, B and C": the number counts the list.
    if (cursor.Peek().is_number && cursor.Peek(1).is_punctuation) {
      cursor.set_pos(cursor.pos() + 1);
      cursor.SkipPunctuation();
    }
    if (cursor.AcceptAny({"in order", "in that order", "in this order", "from first to last"})
            .size()) {
      cursor.SkipPunctuation();
    }
    cursor.AcceptAny({"only", "just", "solely", "merely"});
    // "2 rooms, room A and room B": the number counts the list.
    const size_t counted = cursor.pos();
    bool has_count = false;
    if (cursor.Peek().is_number &&
        (cursor.Looking("rooms", 1) || cursor.Looking("doors", 1) || cursor.Looking("offices", 1) ||
         cursor.Looking("places", 1))) {
      has_count = true;
      cursor.set_pos(cursor.pos() + 2);
      cursor.SkipPunctuation();
      cursor.AcceptAny({"namely", "which are", "they are", "called"});
      cursor.SkipPunctuation();
      cursor.AcceptAny(InOrderPhrases());  // "4 rooms, nearest first, ..."
      cursor.SkipPunctuation();
    }
    std::vector<Phrase> names = ReadPlaceList(cursor);
    if (names.empty() && cursor.AtEnd() && !has_count) {
      // "Look to the left." / "Now your left:": what follows is on it.
      last_side_ = direction;
      last_order_ = 0;
      return true;
    }
    if (names.empty()) {
      if (!has_count) return false;
      last_side_ = direction;  // "On your left you have four rooms." then their names
      last_order_ = 0;
      // Places without names are no use to the map: say so.
      v1::NotUnderstood* missed = result_.add_not_understood();
      const int begin = cursor.SpanBegin(counted), stop = cursor.SpanEnd(counted + 2);
      missed->mutable_span()->set_begin(begin);
      missed->mutable_span()->set_end(stop);
      missed->set_text(std::string(text_.substr(begin, stop - begin)));
      missed->set_reason("places without names: tell me what they are called");
      cursor.set_pos(counted + 2);
      return true;
    }
    if (after_it && last_order_on_[direction] == 0 && last_placed_ != nullptr) {
      // "The kitchen is on your left, and beyond it is the lab": the first
      // was said without an order; it comes first.
      SetDirection(last_placed_, direction, 1);
      last_order_on_[direction] = 1;
    }
    AddSideList(names, direction,
                continued || after_it ? last_order_on_[direction] : 0, cursor);
    if (end_of) {
      AddConnection(names.back().text, end_of->text, "at the end of", end_of->begin,
                    names.back().end, cursor);
    }
    return true;
  }

  // A remark between a side and the colon before its list: "the left side,
  // starting nearest us: ...", "let's look right first: ...". Words that
  // could be a place, or a verb, are no remark.
  static void SkipRemarkToColon(Cursor& cursor) {
    const size_t start = cursor.pos();
    for (size_t end = start; end < cursor.size() && end < start + 8; ++end) {
      const Token& token = cursor.At(end);
      if (token.text == ":") {
        if (end > start) cursor.set_pos(end);
        return;
      }
      // "second door:" is a position, not a remark.
      if ((token.is_punctuation && token.text != ",") || PlaceWords().count(token.lower) ||
          IsRoomCode(token.text) || token.lower == "is" || token.lower == "are" ||
          token.is_number || OrdinalValue(token.lower) > 0 || token.lower == "door" ||
          token.lower == "last" || token.lower == "next") {
        return;
      }
    }
  }

  // Runs `rule` with `side` as the side being told ("On your left, the
  // first door is ..."); the side told before comes back when it fails.
  template <typename Rule>
  bool OnSide(Direction side, Rule rule) {
    const Direction before = last_side_;
    last_side_ = side;
    if (rule()) return true;
    last_side_ = before;
    return false;
  }

  // The place "it" stands for when `subject` is itself the place named
  // last ("room A, known as Marta's office, is just beyond it"), or -1.
  int ItBesides(int subject) const {
    return last_mentioned_ != subject ? last_mentioned_ : previous_mentioned_;
  }

  // Keeps a position said beside a name, for ResolvePending, and the place.
  void NotePosition(const Phrase& name, Direction side, int order, const Cursor& cursor) {
    pending_positions_.push_back({name.text, side, order});
    Place(name.text, name.begin, name.end, cursor);
    described_ = true;
  }

  // What may stand between a side and its list: "on your left, from
  // nearest to farthest: ...".
  static absl::Span<const absl::string_view> InOrderPhrases() {
    static constexpr absl::string_view kPhrases[] = {
        "from nearest to farthest", "from nearest to furthest",
        "from the nearest to the farthest", "from near to far", "from first to last",
        "starting from here", "starting here", "starting from the nearest",
        "as you go down the corridor", "as you walk down the corridor",
        "as you go down the hallway", "as you walk down the hallway",
        "going down the corridor", "going down the hallway", "as you go down", "as you go",
        "one after the other", "one after another", "in order from your position",
        "in order from where you are", "in order from here", "from your position",
        "from where you are", "from where you stand", "from here", "nearest first",
        "closest first", "starting with the nearest", "starting with the closest",
        "in sequence", "first to last", "first to fourth", "first to third", "first to second",
        "in order of increasing distance", "in order of distance", "likewise in order",
        "likewise", "in sequence", "in that sequence", "in order", "in this order",
        "going away from you", "going away from the robot", "moving away from you",
        "away from you", "going away", "the rooms are", "the doors are",
        "the rooms there are", "the doors there are"};
    return kPhrases;
  }

  // A side said as a heading: "Left side: ...", "the left side has ...",
  // "along the left you have ...", "if you look to your left, ...".
  static bool ReadSideHeading(Cursor& cursor, Direction* direction) {
    const size_t start = cursor.pos();
    cursor.AcceptAny({"if you look", "when you look", "looking", "as you look", "along",
                      "now look", "look", "start with", "now turn to", "turn to", "moving on to",
                      "let us look", "let us do", "let us start with", "let us turn to",
                      "let us begin with", "let us begin on", "let us start on",
                      "let us begin", "let us start", "we begin on", "we start on",
                      "beginning on", "starting on",
                      "i will start with", "i will begin with", "starting with", "now"});
    const bool lead = cursor.pos() != start;
    if (lead) cursor.AcceptAny({"to", "on", "at"});
    cursor.AcceptAny({"your", "the"});
    std::string side = cursor.AcceptAny({"left-hand", "right-hand", "left", "right"});
    if (side.empty()) {
      cursor.set_pos(start);
      return false;
    }
    const bool noun =
        !cursor.AcceptAny({"hand side", "side", "doors", "door", "wall", "rooms", "hand"}).empty();
    cursor.AcceptAny({"of the corridor", "of the hallway", "of the hall"});
    // A heading needs what marks it as one: a lead-in, or a noun and then a
    // colon, comma or verb ("Left side: A", "the left side has A").
    // "the left has four: ..." needs no noun.
    const bool has = cursor.Looking("has") || cursor.Looking("have");
    const bool marked =
        lead || (has && cursor.pos() >= 2 && cursor.At(cursor.pos() - 2).lower == "the") ||
        (noun && (cursor.Peek().is_punctuation || cursor.AtEnd() ||
                          cursor.Looking("has") || cursor.Looking("have") ||
                          cursor.Looking("contains") || cursor.Looking("is") ||
                          cursor.Looking("are") || cursor.Looking("there") ||
                          OrdinalValue(cursor.Peek().lower) > 0));
    if (!marked) {
      cursor.set_pos(start);
      return false;
    }
    *direction = absl::StartsWith(side, "left") ? v1::DIRECTION_LEFT : v1::DIRECTION_RIGHT;
    return true;
  }

  // Places listed on one side, in order along the heading after `before`.
  void AddSideList(const std::vector<Phrase>& names, Direction direction, int before,
                   const Cursor& cursor) {
    int order = before;
    for (const Phrase& name : names) {
      v1::HumanPlace* place = Place(name.text, name.begin, name.end, cursor);
      SetDirection(place, direction, name.last ? -1 : ++order);
      for (const std::string& alias : name.aliases) AddAlias(place, alias);
    }
    last_side_ = direction;
    last_order_ = order;
    last_order_on_[direction] = order;
  }

  // "The rooms on your left are, in order, room 1, room 2 and room 3", "the
  // doors on your right open into the lab and the gym", "there is one room on
  // the right, the archive", "there are three rooms to your left: A, B, C".
  bool SideList(Cursor& cursor) {
    // "Four are on your left: ...", "one is on your right: room E".
    if (cursor.Peek().is_number && (cursor.Looking("are", 1) || cursor.Looking("is", 1))) {
      cursor.set_pos(cursor.pos() + 2);
      Direction direction;
      if (!ReadDirection(cursor, &direction) ||
          (direction != v1::DIRECTION_LEFT && direction != v1::DIRECTION_RIGHT)) {
        return false;
      }
      cursor.SkipPunctuation();
      cursor.AcceptAny(InOrderPhrases());
      cursor.SkipPunctuation();
      std::vector<Phrase> names = ReadPlaceList(cursor);
      last_side_ = direction;
      last_order_ = 0;
      if (names.empty()) return cursor.AtEnd();
      AddSideList(names, direction, 0, cursor);
      return true;
    }
    const bool there = !cursor.AcceptAny({"there are", "there is", "you have", "we have"}).empty();
    if (there && cursor.Peek().is_number) cursor.set_pos(cursor.pos() + 1);
    if (there) cursor.AcceptAny({"a", "one", "the", "only one", "just one"});
    // "Those on the right are ...": the doors, said before.
    const bool those = !there && cursor.AcceptAny({"those", "the ones", "the others"}).size();
    if (!there && !those) cursor.AcceptAny({"the", "your"});
    if (!there) cursor.AcceptAny({"only", "just"});
    // "just one door on your left: that's room A".
    if (cursor.Looking("one door") || cursor.Looking("one room") || cursor.Looking("a single") ||
        cursor.Looking("single")) {
      cursor.AcceptAny({"one", "a single", "single"});
    }
    // "the two doors"; "the one to your right" is no count.
    bool counted = false;
    if (!there && cursor.Peek().is_number && !cursor.Looking("one")) {
      cursor.set_pos(cursor.pos() + 1);
      counted = true;
    }
    if (!there) cursor.AcceptAny({"other"});
    // "Two on the left: A and B", "the four on your left are ...".
    if (!those &&
        cursor.AcceptAny({"rooms", "room", "doors", "door", "offices", "office", "places",
                          "entrances", "ones", "one"})
            .empty() &&
        !(counted && IsDirectionAhead(cursor))) {
      return false;
    }
    // "Four rooms are situated on its left-hand side: ...".
    const bool verb_first = !cursor.AcceptAny({"are situated", "are located", "are found",
                                               "is situated", "is located", "is found"})
                                 .empty();
    Direction direction;
    if (!ReadDirection(cursor, &direction)) return false;
    // "Rooms on your left: 101, 102 and 103": a colon stands for the verb.
    const bool colon = cursor.Peek().text == ":";
    cursor.SkipPunctuation();
    if (!there) {
      const bool comma = cursor.At(cursor.pos() - 1).text == "," || verb_first;
      if (cursor.AcceptAny({"are", "is", "open into", "open onto", "open to", "lead to",
                            "lead into", "belong to", "are for", "go to", "goes to", "leads to",
                            "leads into", "opens to", "opens into", "opens onto", "belongs to",
                            "is for"})
              .empty() &&
          !colon && !comma) {
        return false;
      }
    } else {
      cursor.SkipPunctuation();
      cursor.AcceptAny({"namely", "which are", "they are", "called", "that is", "which is",
                        "and that is", "and it is", "and those are", "and they are"});
    }
    cursor.SkipPunctuation();
    cursor.AcceptAny({"only", "just"});
    cursor.AcceptAny(InOrderPhrases());
    cursor.SkipPunctuation();
    cursor.AcceptAny({"that is", "it is", "they are", "namely"});
    std::vector<Phrase> names = ReadPlaceList(cursor);
    // "There are two rooms on the right." says how many, not which.
    if (names.empty()) {
      if (!there || !cursor.AtEnd()) return false;
      // What follows counts along this side: "The lab is the third one."
      last_side_ = direction;
      last_order_ = 0;
      return true;
    }
    AddSideList(names, direction, 0, cursor);
    return true;
  }

  bool ReadRelation(Cursor& cursor, RelationWord* relation) {
    for (const RelationPhrase& phrase : RelationPhrases()) {
      if (cursor.Accept(phrase.words)) {
        *relation = phrase.relation;
        return true;
      }
    }
    return false;
  }

  // An object: "a red mug", "two chairs", "one pen"; the head noun is its
  // type, the words before it its attributes.
  bool ReadObject(Cursor& cursor, v1::ObjectFact* fact) {
    const size_t start = cursor.pos();
    int count = 1;
    if (cursor.Peek().is_number) {
      count = static_cast<int>(cursor.Peek().value);
      cursor.set_pos(cursor.pos() + 1);
    } else {
      cursor.AcceptAny({"a", "an", "the", "some", "several", "another", "many", "a few"});
    }
    std::optional<Phrase> phrase = ReadPhrase(cursor, false);
    if (!phrase) {
      cursor.set_pos(start);
      return false;
    }
    std::vector<std::string> words;
    for (size_t i = phrase->begin; i < phrase->end; ++i) words.push_back(cursor.At(i).text);
    // "a pen lying on the desk": the participle is no part of the name.
    static const std::set<std::string> kPosture = {
        "sitting", "lying", "laying", "standing", "placed", "located", "kept", "left",
        "resting", "stored", "parked", "hanging", "mounted", "sat", "found", "seen", "spotted",
        "noticed"};
    while (words.size() > 1 && kPosture.count(absl::AsciiStrToLower(words.back())) > 0) {
      words.pop_back();
    }
    std::string head = absl::AsciiStrToLower(words.back());
    if (count != 1 || words.size() == 1) head = Singular(head);
    std::vector<std::string> name_words = words;
    if (count != 1) name_words.back() = Singular(absl::AsciiStrToLower(words.back())) == head &&
                                                words.back() != head
                                            ? head
                                            : words.back();
    fact->set_object(absl::StrJoin(name_words, " "));
    fact->set_type(head);
    fact->clear_attributes();
    for (size_t i = 0; i + 1 < words.size(); ++i) fact->add_attributes(words[i]);
    fact->set_count(count);
    return true;
  }

  // Objects in a list: "a PC and one pen", each with an optional "with X on
  // top" of its own.
  std::vector<v1::ObjectFact> ReadObjects(Cursor& cursor, std::vector<v1::ObjectFact>* nested) {
    std::vector<v1::ObjectFact> objects;
    while (true) {
      v1::ObjectFact fact;
      const size_t start = cursor.pos();
      if (!ReadObject(cursor, &fact)) break;
      fact.mutable_span()->set_begin(cursor.SpanBegin(start));
      fact.mutable_span()->set_end(cursor.SpanEnd(cursor.pos()));
      // "a table with a PC monitor on top (of it)".
      const size_t after = cursor.pos();
      if (cursor.Accept("with")) {
        v1::ObjectFact inner;
        RelationWord relation = v1::RELATION_ON;
        if (ReadObject(cursor, &inner)) {
          if (cursor.AcceptAny({"on top of it", "on top", "on it", "on it"}).size()) {
            relation = cursor.At(cursor.pos() - 1).lower == "top" ||
                               cursor.At(cursor.pos() - 2).lower == "top"
                           ? v1::RELATION_TOP
                           : v1::RELATION_ON;
          } else if (cursor.AcceptAny({"in it", "inside it", "inside"}).size()) {
            relation = v1::RELATION_INSIDE;
          } else if (cursor.AcceptAny({"under it", "underneath"}).size()) {
            relation = v1::RELATION_UNDER;
          }
          inner.set_relation(relation);
          inner.set_target(fact.object());
          inner.set_target_is_place(false);
          inner.mutable_span()->set_begin(cursor.SpanBegin(after));
          inner.mutable_span()->set_end(cursor.SpanEnd(cursor.pos()));
          nested->push_back(inner);
        } else {
          cursor.set_pos(after);
        }
      }
      objects.push_back(fact);
      const size_t before_join = cursor.pos();
      cursor.SkipPunctuation();
      if (cursor.AcceptAny({"and", "as well as", "plus"}).empty() &&
          !cursor.At(before_join).is_punctuation) {
        cursor.set_pos(before_join);
        break;
      }
      // A comma may also end the list ("..., and then...").
      if (cursor.AtEnd() || LooksLikeClauseStart(cursor)) {
        cursor.set_pos(before_join);
        break;
      }
    }
    return objects;
  }

  // The target of a relation: an object, or a place ("in the kitchen", "the
  // door of room A").
  bool ReadTarget(Cursor& cursor, RelationWord relation, std::string* target, bool* is_place) {
    const size_t start = cursor.pos();
    // "the kitchen has a book on its shelf".
    cursor.AcceptAny({"its", "their"});
    if (!last_object_.empty() && !cursor.AcceptAny({"it", "them"}).empty()) {
      *target = last_object_;
      *is_place = false;
      return true;
    }
    if (cursor.Looking("the door of") || cursor.Looking("the entrance of") ||
        cursor.Looking("the door to") || cursor.Looking("the entrance to")) {
      cursor.set_pos(cursor.pos() + 3);
      std::optional<Phrase> place = ReadPlaceName(cursor);
      if (!place) {
        cursor.set_pos(start);
        return false;
      }
      *target = place->text;
      *is_place = true;
      return true;
    }
    std::optional<Phrase> phrase = ReadPhrase(cursor);
    if (!phrase) return false;
    std::vector<std::string> words;
    for (size_t i = phrase->begin; i < phrase->end; ++i) words.push_back(cursor.At(i).text);
    // "on the reception's table", "on the kitchen shelf": the place in
    // front of the object, when the description knows it.
    target_place_.clear();
    for (size_t split = words.size() - 1; split >= 1 && words.size() >= 2; --split) {
      std::vector<std::string> head(words.begin(), words.begin() + split);
      std::string& last = head.back();
      if (absl::EndsWith(last, "'s")) last.resize(last.size() - 2);
      const std::string name = TidyPlaceName(head);
      if (FindPlace(name) >= 0 || (relation != v1::RELATION_IN && IsPlaceLike(name) &&
                                   absl::EndsWith(words[split - 1], "'s"))) {
        target_place_ = name;
        words.erase(words.begin(), words.begin() + split);
        break;
      }
      if (split == 1) break;
    }
    const std::string tidy = TidyPlaceName(words);
    *is_place = IsPlaceLike(tidy) || place_index_.count(NameKey(tidy)) > 0 ||
                (relation == v1::RELATION_IN && IsProperName(words));
    *target = *is_place ? tidy : absl::StrJoin(words, " ");
    return true;
  }

  static bool IsProperName(const std::vector<std::string>& words) {
    for (const std::string& word : words) {
      if (absl::EndsWith(word, "'s")) return true;
    }
    return false;
  }

  // Adds facts for objects related to a target, and for the target's own
  // place when one was given.
  void AddObjectFacts(std::vector<v1::ObjectFact> objects, const std::vector<v1::ObjectFact>& nested,
                      RelationWord relation, const std::string& target, bool target_is_place,
                      const std::string& place) {
    if (!target.empty() && !target_is_place && !place.empty()) {
      v1::ObjectFact support;
      support.set_object(target);
      std::vector<std::string> words = absl::StrSplit(target, ' ');
      support.set_type(absl::AsciiStrToLower(words.back()));
      for (size_t i = 0; i + 1 < words.size(); ++i) support.add_attributes(words[i]);
      support.set_count(1);
      support.set_relation(v1::RELATION_AT);
      support.set_target(place);
      support.set_target_is_place(true);
      *result_.add_objects() = support;
    }
    for (v1::ObjectFact& fact : objects) {
      if (!target.empty()) {
        fact.set_relation(target_is_place ? v1::RELATION_AT : relation);
        if (target_is_place && relation != v1::RELATION_IN && relation != v1::RELATION_INSIDE &&
            relation != v1::RELATION_AT && relation != v1::RELATION_ON) {
          fact.set_relation(relation);  // "next to the door of room A"
        }
        fact.set_target(target);
        fact.set_target_is_place(target_is_place);
      } else if (!place.empty()) {
        fact.set_relation(v1::RELATION_AT);
        fact.set_target(place);
        fact.set_target_is_place(true);
      }
      *result_.add_objects() = fact;
    }
    for (const v1::ObjectFact& fact : nested) *result_.add_objects() = fact;
    if (!place.empty()) object_place_ = place;
    if (!objects.empty()) last_object_ = objects.back().object();
  }

  // Groups of objects with their own relations, all in `place` unless
  // their relation says otherwise: "a computer on the desk and a plant by
  // the window".
  bool ReadObjectGroups(Cursor& cursor, const std::string& place) {
    bool any = false;
    while (true) {
      const size_t start = cursor.pos();
      std::vector<v1::ObjectFact> nested;
      std::vector<v1::ObjectFact> objects = ReadObjects(cursor, &nested);
      if (objects.empty()) {
        cursor.set_pos(start);
        break;
      }
      RelationWord relation = v1::RELATION_WORD_UNSPECIFIED;
      std::string target, where = place;
      bool target_is_place = false;
      const size_t after = cursor.pos();
      if (ReadRelation(cursor, &relation) &&
          ReadTarget(cursor, relation, &target, &target_is_place)) {
        const size_t after_target = cursor.pos();
        if (!target_is_place && where.empty() &&
            cursor.AcceptAny({"in", "inside", "at", "of", "in the middle of"}).size()) {
          std::optional<Phrase> in = ReadPlaceName(cursor);
          if (in) where = in->text;
          else cursor.set_pos(after_target);
        }
        if (!target_is_place && where.empty()) where = target_place_;
      } else {
        cursor.set_pos(after);
        target.clear();
      }
      if (target.empty() && where.empty()) {
        // Objects with nowhere: only if the previous sentence gave a place.
        if (object_place_.empty()) {
          cursor.set_pos(start);
          break;
        }
        where = object_place_;
      }
      AddObjectFacts(objects, nested, relation, target, target_is_place, where);
      any = true;
      const size_t before_join = cursor.pos();
      cursor.SkipPunctuation();
      if (cursor.AcceptAny({"and", "as well as", "plus"}).empty() &&
          !cursor.At(before_join).is_punctuation) {
        cursor.set_pos(before_join);
        break;
      }
      if (cursor.AtEnd() || LooksLikeClauseStart(cursor)) {
        cursor.set_pos(before_join);
        break;
      }
    }
    return any;
  }

  // "In John's office there is a PC and one pen over the table."
  bool ObjectsInPlace(Cursor& cursor) {
    if (cursor.AcceptAny({"in", "inside", "at", "within"}).empty()) return false;
    std::optional<Phrase> place = ReadPlaceName(cursor);
    if (!place) return false;
    cursor.SkipPunctuation();
    if (cursor.AcceptAny({"there is", "there are", "you have", "you can find", "you will find",
                          "we have", "you see", "you can see", "you will see", "we keep",
                          "is", "are", "stands", "lies", "you'll find", "you will notice"})
            .empty()) {
      // "In office 12 a cup sits on the table."
      std::vector<v1::ObjectFact> nested;
      std::vector<v1::ObjectFact> objects = ReadObjects(cursor, &nested);
      if (objects.empty() || cursor.AcceptAny({"sits", "rests", "lies", "stands", "is", "are",
                                               "is kept", "is placed", "can be found"})
                                 .empty()) {
        return false;
      }
      RelationWord relation = v1::RELATION_WORD_UNSPECIFIED;
      std::string target;
      bool target_is_place = false;
      const size_t before_relation = cursor.pos();
      if (!(ReadRelation(cursor, &relation) &&
            ReadTarget(cursor, relation, &target, &target_is_place))) {
        cursor.set_pos(before_relation);
        target.clear();
      }
      AddObjectFacts(objects, nested, relation, target, target_is_place, place->text);
      return true;
    }
    return ReadObjectGroups(cursor, place->text);
  }

  // "The kitchen has a fridge", "lab 3 contains a printer", "I left a pen
  // on the desk in the reception".
  bool ObjectsOfPlace(Cursor& cursor) {
    const size_t start = cursor.pos();
    if (cursor.AcceptAny({"i left", "i put", "i placed", "i have left", "i have put",
                          "someone left", "somebody left", "someone put", "somebody put",
                          "we left", "we put", "we keep", "you left", "there should be",
                          "you can pick up", "you can get", "you can take", "you can grab",
                          "you can also find", "you can find", "you will also find",
                          "you will find", "you will also see", "you will see", "you can see",
                          "you will notice", "you will spot", "i saw", "i have seen",
                          "i noticed"})
            .size()) {
      return ReadObjectGroups(cursor, "");
    }
    std::optional<Phrase> place = ReadPlaceName(cursor);
    if (!place || !(IsPlaceLike(place->text) || FindPlace(place->text) >= 0)) {
      cursor.set_pos(start);
      return false;
    }
    cursor.AcceptAny({"also", "now"});
    if (cursor.AcceptAny({"has got", "has", "contains", "holds", "houses", "keeps",
                          "is home to", "is equipped with"})
            .empty()) {
      cursor.set_pos(start);
      return false;
    }
    // "the floor has six rooms" is a count, "the lab has a size of" a size.
    if (cursor.Peek().is_number && (cursor.Looking("rooms", 1) || cursor.Looking("doors", 1))) {
      cursor.set_pos(start);
      return false;
    }
    if (cursor.Looking("a second name") || cursor.Looking("another name") ||
        cursor.Looking("a nickname") || cursor.Looking("an alias") ||
        cursor.Looking("a size") || cursor.Looking("an area") || cursor.Looking("a floor area") ||
        cursor.Looking("a surface") || cursor.Looking("dimensions") ||
        cursor.Looking("the dimensions") || cursor.Looking("a width") ||
        cursor.Looking("a length")) {
      cursor.set_pos(start);
      return false;
    }
    if (ReadObjectGroups(cursor, place->text)) return true;
    cursor.set_pos(start);
    return false;
  }

  // "There is room A on your left", "there's the copy room on your left,
  // followed by I-109 and the kitchen", "you have room A on your left and
  // room D on your right".
  bool ExistentialSide(Cursor& cursor) {
    if (cursor.AcceptAny({"there is", "there are", "you have", "you have got", "we have",
                          "you will find", "you will see", "you can see", "you can find",
                          "you will pass", "you pass", "you first have", "you first pass"})
            .empty()) {
      return false;
    }
    bool any = false;
    while (true) {
      const size_t before = cursor.pos();
      cursor.AcceptAny({"first", "also"});
      std::vector<Phrase> names = ReadPlaceList(cursor);
      Direction direction;
      if (names.empty() || !ReadDirection(cursor, &direction) ||
          direction == v1::DIRECTION_UNSPECIFIED) {
        cursor.set_pos(before);
        break;
      }
      // "There is a printer on your left" is an object, not a room.
      bool places = true;
      for (const Phrase& name : names) {
        places &= IsPlaceLike(name.text) || FindPlace(name.text) >= 0 ||
                  std::isupper(static_cast<unsigned char>(name.text[0]));
      }
      if (!places) {
        cursor.set_pos(before);
        break;
      }
      AddSideList(names, direction, 0, cursor);
      ReadFollowers(cursor, direction, last_order_on_[direction]);
      any = true;
      const size_t after = cursor.pos();
      cursor.SkipPunctuation();
      if (cursor.AcceptAny({"and", "while", "whereas", "but"}).empty()) {
        cursor.set_pos(after);
        break;
      }
      cursor.AcceptAny({"you have", "there is", "there are", "we have"});
    }
    return any;
  }

  // "After the kitchen comes the library", "the library comes after the
  // kitchen", "the lab follows the gym": one door further on the same side.
  bool AfterComes(Cursor& cursor) {
    const size_t start = cursor.pos();
    std::optional<Phrase> earlier, later;
    std::vector<Phrase> more;
    bool before = false;  // "before X is Y", "Y comes before X"
    Direction stated_side = v1::DIRECTION_UNSPECIFIED;
    const std::string lead = cursor.AcceptAny(
        {"right after", "just after", "after", "past", "beyond", "right before", "just before",
         "immediately before", "before"});
    if (lead.size()) {
      before = absl::EndsWith(lead, "before");
      earlier = ReadPlaceName(cursor);
      Direction side;
      ReadDirection(cursor, &side);  // "after room 204 on the right come ..."
      cursor.SkipPunctuation();
      if (!earlier || cursor.AcceptAny({"comes", "come", "there is", "there are", "is", "are",
                                        "you have", "you will find", "you find", "we have",
                                        "you get to", "you reach", "lies", "lie", "sits",
                                        "you will see", "you see", "you come to",
                                        "is located", "is situated", "stands"})
                          .empty()) {
        cursor.set_pos(start);
        return false;
      }
      more = ReadPlaceList(cursor);
      if (!more.empty()) {
        later = more.front();
        more.erase(more.begin());
      }
    } else {
      later = ReadPlaceName(cursor);
      if (!later) {
        cursor.set_pos(start);
        return false;
      }
      ReadAliases(cursor, &later->aliases);  // "room A, known as Marta's office, is after it"
      cursor.SkipPunctuation();
      if (cursor.AcceptAny({"comes right after", "comes just after", "comes after", "follows",
                            "is right after", "is just after", "is found after",
                            "is found beyond", "is after", "is beyond", "is past",
                            "lies beyond", "lies past", "is the next door after",
                            "is the next room after", "is the one after"})
              .empty()) {
        before = cursor.AcceptAny({"comes right before", "comes just before", "comes before",
                                   "precedes", "is right before", "is just before",
                                   "is immediately before", "is before", "lies before",
                                   "is the one before", "is the door before",
                                   "is the room before"})
                     .size();
        if (!before) {
          // "room A is just beyond it", "the lab lies right after the gym".
          const bool verb =
              cursor.AcceptAny({"is", "lies", "comes", "sits", "stands", "is located"}).size();
          const bool adverb =
              cursor.AcceptAny({"just", "right", "immediately", "directly", "straight"}).size();
          const std::string preposition =
              verb && adverb ? cursor.AcceptAny({"after", "beyond", "past", "before"}) : "";
          if (preposition.empty()) {
            cursor.set_pos(start);
            return false;
          }
          before = preposition == "before";
        }
      }
      if (cursor.AcceptAny({"it", "that one", "that"}).size() && last_mentioned_ >= 0) {
        // "room A, known as Marta's office, is just beyond it": the place
        // named before the subject.
        const int subject = FindPlace(later->text);
        const int it = ItBesides(subject);
        if (it < 0) {
          cursor.set_pos(start);
          return false;
        }
        earlier = Phrase();
        earlier->text = result_.description().places(it).name();
      } else {
        earlier = ReadPlaceName(cursor);
      }
      // "Lab 3 is after room E on the right": both on that side.
      if (ReadDirection(cursor, &stated_side) && stated_side != v1::DIRECTION_LEFT &&
          stated_side != v1::DIRECTION_RIGHT) {
        stated_side = v1::DIRECTION_UNSPECIFIED;
      }
      // "The living room comes after it, then room A, then I-109".
      const size_t after_earlier = cursor.pos();
      cursor.SkipPunctuation();
      if (cursor.AcceptAny({"then", "followed by", "and then"}).size()) {
        more = ReadPlaceList(cursor);
      } else {
        cursor.set_pos(after_earlier);
      }
    }
    const int known = earlier ? FindPlace(earlier->text) : -1;
    if (!later || !earlier || (known < 0 && !IsPlaceLike(earlier->text))) {
      cursor.set_pos(start);
      return false;
    }
    if (stated_side != v1::DIRECTION_UNSPECIFIED) {
      v1::HumanPlace* said = Place(earlier->text, earlier->begin, earlier->end, cursor);
      if (said->direction() == v1::DIRECTION_UNSPECIFIED) SetDirection(said, stated_side, 0);
      said = Place(later->text, later->begin, later->end, cursor);
      if (said->direction() == v1::DIRECTION_UNSPECIFIED) SetDirection(said, stated_side, 0);
    }
    const int reference_index = FindPlace(earlier->text);
    const v1::HumanPlace* reference =
        reference_index >= 0 ? &result_.description().places(reference_index) : nullptr;
    if (before || reference == nullptr ||
        (reference->direction() != v1::DIRECTION_LEFT &&
         reference->direction() != v1::DIRECTION_RIGHT)) {
      // Placed once the whole text is read: the reference may get its side
      // later ("after the kitchen comes the lab. The kitchen is second.").
      Place(earlier->text, earlier->begin, earlier->end, cursor);
      NoteRelative(later->text, earlier->text, "", before ? "before" : "after");
      std::string previous = later->text;
      v1::HumanPlace* place = Place(later->text, later->begin, later->end, cursor);
      for (const std::string& alias : later->aliases) AddAlias(place, alias);
      for (const Phrase& next : more) {
        Place(next.text, next.begin, next.end, cursor);
        NoteRelative(next.text, previous, "", "after");
        previous = next.text;
      }
      described_ = true;
      return true;
    }
    const Direction side = reference->direction();
    const int order = reference->order() > 0 ? reference->order() + 1 : 0;
    v1::HumanPlace* place = Place(later->text, later->begin, later->end, cursor);
    SetDirection(place, side, order);
    for (const std::string& alias : later->aliases) AddAlias(place, alias);
    NoteOrder(side, order);
    if (order > 0 && !more.empty()) AddSideList(more, side, order, cursor);
    return true;
  }

  // "On the left of the table there is a chair."
  bool ObjectsAfterRelation(Cursor& cursor) {
    RelationWord relation;
    if (!ReadRelation(cursor, &relation)) return false;
    std::string target;
    bool target_is_place = false;
    if (!ReadTarget(cursor, relation, &target, &target_is_place)) return false;
    std::string place;
    {
      const size_t after_target = cursor.pos();
      cursor.SkipPunctuation();
      std::optional<Phrase> where;
      if (!target_is_place && cursor.AcceptAny({"in", "inside"}).size() &&
          (where = ReadPlaceName(cursor))) {
        place = where->text;
      } else {
        cursor.set_pos(after_target);
        if (!target_is_place) place = target_place_;
      }
    }
    cursor.SkipPunctuation();
    if (cursor.AcceptAny({"there is", "there are", "you have", "you can find", "you will find",
                          "we have", "you see", "you can see", "you will see", "you will notice",
                          "you can notice", "you notice", "is", "are", "stands", "lies", "sits",
                          "rests"})
            .empty()) {
      return false;
    }
    std::vector<v1::ObjectFact> nested;
    std::vector<v1::ObjectFact> objects = ReadObjects(cursor, &nested);
    if (objects.empty()) return false;
    const size_t after = cursor.pos();
    if (!target_is_place && place.empty() && cursor.AcceptAny({"in", "inside"}).size()) {
      std::optional<Phrase> where = ReadPlaceName(cursor);
      if (where) place = where->text;
      else cursor.set_pos(after);
    }
    AddObjectFacts(objects, nested, relation, target, target_is_place, place);
    return true;
  }

  // "There is a fridge in the kitchen", "there is a pen on the desk in the
  // reception".
  bool ThereIs(Cursor& cursor) {
    if (cursor.AcceptAny({"there is", "there are", "you have", "we have", "you can find",
                          "you will find", "you will notice", "you can notice", "notice", "note"})
            .empty()) {
      return false;
    }
    cursor.AcceptAny({"also", "too"});
    const size_t start = cursor.pos();
    if (ReadObjectGroups(cursor, "")) return true;
    // Objects and nowhere to put them: ask for it.
    std::vector<v1::ObjectFact> nested;
    if (ReadObjects(cursor, &nested).empty()) return false;
    v1::NotUnderstood* missed = result_.add_not_understood();
    const int begin = cursor.SpanBegin(start), stop = cursor.SpanEnd(cursor.pos());
    missed->mutable_span()->set_begin(begin);
    missed->mutable_span()->set_end(stop);
    missed->set_text(std::string(text_.substr(begin, stop - begin)));
    missed->set_reason("where is it? say which place it is in, or what it is on");
    return true;
  }

  // The relation word a connection is stored with, one per meaning.
  static std::string ConnectionWord(const std::string& said) {
    if (said == "near to" || said == "close to") return "near";
    if (said == "right next to" || said == "just next to" || said == "beside" ||
        said == "adjoining") {
      return "next to";
    }
    if (said == "connects with" || said == "linked to" || said == "connected to" ||
        said == "joined to") {
      return "connects to";
    }
    if (said == "opposite to" || said == "across from" || said == "facing") return "opposite";
    return said;
  }

  // "Next to the lab is the library", "across from the kitchen is room 4":
  // a connection said the other way round. Objects ("next to the table is a
  // chair") are left to ObjectsAfterRelation.
  bool InvertedConnection(Cursor& cursor) {
    // "On the right, opposite room 204, is the lab": the side first.
    Direction said_side = v1::DIRECTION_UNSPECIFIED;
    if (ReadDirection(cursor, &said_side)) cursor.SkipPunctuation();
    cursor.AcceptAny({"directly", "right", "just", "immediately", "straight"});
    std::string relation = cursor.AcceptAny(
        {"next to", "beside", "adjacent to", "opposite to", "opposite", "across from",
         "across the corridor from", "across the hallway from", "across the hall from",
         "on the other side of the corridor from", "facing", "near", "close to"});
    if (relation.empty()) return false;
    if (absl::StartsWith(relation, "across") || absl::StartsWith(relation, "on the other")) {
      relation = "across from";
    }
    std::optional<Phrase> first = ReadPlaceName(cursor);
    if (!first || !(IsPlaceLike(first->text) || place_index_.count(NameKey(first->text)))) {
      return false;
    }
    // "Facing room A on your left is ...": where the reference is.
    Direction first_side;
    if (ReadDirection(cursor, &first_side) &&
        (first_side == v1::DIRECTION_LEFT || first_side == v1::DIRECTION_RIGHT)) {
      v1::HumanPlace* reference = Place(first->text, first->begin, first->end, cursor);
      if (reference->direction() == v1::DIRECTION_UNSPECIFIED) SetDirection(reference, first_side, 0);
    }
    cursor.SkipPunctuation();
    if (said_side == v1::DIRECTION_UNSPECIFIED && ReadDirection(cursor, &said_side)) {
      cursor.SkipPunctuation();  // "Across from the reception, on your right, is room D"
    }
    if (cursor.AcceptAny({"there is", "there are", "you have", "you will find", "you find",
                          "you can find", "is", "are", "lies", "you can see"})
            .empty()) {
      return false;
    }
    std::optional<Phrase> second = ReadPlaceName(cursor);
    if (!second || !(IsPlaceLike(second->text) || place_index_.count(NameKey(second->text)))) {
      return false;
    }
    AddConnection(second->text, first->text, ConnectionWord(relation), first->begin,
                  second->end, cursor);
    NoteRelative(second->text, first->text, "", relation);
    v1::HumanPlace* place = Place(second->text, second->begin, second->end, cursor);
    if ((said_side == v1::DIRECTION_LEFT || said_side == v1::DIRECTION_RIGHT) &&
        place->direction() == v1::DIRECTION_UNSPECIFIED) {
      SetDirection(place, said_side, 0);
    }
    // "First on your left is room E. Next to room E is the workshop": told
    // walking along, the next door on that side.
    const int known = FindPlace(first->text);
    if (known < 0) return true;
    v1::HumanPlace* along = result_.mutable_description()->mutable_places(known);
    const bool sided =
        along->direction() == v1::DIRECTION_LEFT || along->direction() == v1::DIRECTION_RIGHT;
    if (place->direction() != v1::DIRECTION_UNSPECIFIED || !sided) return true;
    if (relation == "next to" || relation == "right next to" || relation == "just next to" ||
        relation == "beside") {
      // Said without an order, the first one comes first.
      if (along->order() == 0 && last_order_on_[along->direction()] == 0) {
        along->set_order(1);
        last_order_on_[along->direction()] = 1;
      }
      if (along->order() > 0) {
        const Direction side = along->direction();
        const int order = along->order() + 1;
        SetDirection(place, side, order);
        NoteOrder(side, order);
      }
    } else if (ConnectionWord(relation) == "opposite") {
      // Across the corridor: the other side, at about the same place.
      SetDirection(place, along->direction() == v1::DIRECTION_LEFT ? v1::DIRECTION_RIGHT
                                                                   : v1::DIRECTION_LEFT,
                   0);
    }
    return true;
  }

  // Labelled notes: "alias room 204: John's office", "also called: office
  // 12 -> the print room", "size: room D 5 by 4 m", "size I-109: 5 by 4 m",
  // "object: pen, desk, reception", "object: plant in office 14".
  bool Note(Cursor& cursor) {
    const std::string label =
        cursor.AcceptAny({"also called", "called", "other names", "other name", "aliases", "alias", "aka",
                          "sizes", "size", "dimensions", "objects", "object", "items", "item"});
    if (label.empty()) return false;
    const bool colon_first = cursor.Peek().text == ":";
    if (colon_first) cursor.SkipPunctuation();
    if (label == "size" || label == "sizes" || label == "dimensions") {
      std::optional<Phrase> place = ReadPlaceName(cursor);
      if (!place) return false;
      if (cursor.Peek().text == ":") cursor.SkipPunctuation();
      return Size(cursor, *place);
    }
    if (label == "object" || label == "objects" || label == "items" || label == "item") {
      if (!colon_first) return false;
      const size_t items = cursor.pos();
      {
        // "cup (table) in office 12": what it is on, in parentheses.
        v1::ObjectFact object;
        std::optional<Phrase> support;
        if (ReadObject(cursor, &object) && cursor.Peek().text == "(") {
          cursor.SkipPunctuation();
          support = ReadPhrase(cursor);
          if (support && cursor.Peek().text == ")") {
            cursor.SkipPunctuation();
            cursor.AcceptAny({"in", "at", "inside"});
            std::optional<Phrase> place = ReadPlaceName(cursor);
            if (place && cursor.AtEnd()) {
              AddObjectFacts({object}, {}, v1::RELATION_ON, support->text, false, place->text);
              return true;
            }
          }
        }
        cursor.set_pos(items);
      }
      // "pen, desk, reception": the object, what it is on, the room;
      // "printer, server room": the object and the room.
      std::vector<Phrase> parts;
      while (std::optional<Phrase> part = ReadPhrase(cursor)) {
        parts.push_back(*part);
        if (cursor.AtEnd() || cursor.Peek().text != ",") break;
        cursor.SkipPunctuation();
      }
      if (cursor.AtEnd() && parts.size() >= 2 && parts.size() <= 3 &&
          (IsPlaceLike(parts.back().text) || FindPlace(parts.back().text) >= 0)) {
        Cursor object_cursor(cursor);
        object_cursor.set_pos(parts[0].begin);
        v1::ObjectFact object;
        if (!ReadObject(object_cursor, &object)) return false;
        const std::string& place = parts.back().text;
        AddObjectFacts({object}, {}, v1::RELATION_ON, parts.size() == 3 ? parts[1].text : "",
                       false, place);
        return true;
      }
      // Otherwise the object's own words: "plant in office 14", and maybe
      // its room after a comma: "pen on desk, archive".
      cursor.set_pos(items);
      const int facts = result_.objects_size();
      if (!SubjectFirst(cursor)) return false;
      const size_t after = cursor.pos();
      cursor.SkipPunctuation();
      std::optional<Phrase> place = ReadPlaceName(cursor);
      if (!place || !cursor.AtEnd() || cursor.pos() == after) {
        cursor.set_pos(after);
        return true;
      }
      for (int i = facts; i < result_.objects_size(); ++i) {
        const v1::ObjectFact fact = result_.objects(i);
        if (!fact.target_is_place() && !fact.target().empty()) {
          AddObjectFacts({}, {}, fact.relation(), fact.target(), false, place->text);
          break;
        }
      }
      return true;
    }
    // An alias: "X: Y", "X is Y", "X -> Y", "X = Y".
    std::optional<Phrase> place = ReadPlaceName(cursor);
    if (!place) return false;
    if (cursor.Peek().text == ":") cursor.SkipPunctuation();
    else cursor.AcceptAny({"is", "aka", "is also"});
    std::optional<Phrase> alias = ReadPlaceName(cursor);
    if (!alias || !(cursor.AtEnd() || cursor.Peek().is_punctuation)) return false;
    AddAlias(Place(place->text, place->begin, place->end, cursor), alias->text);
    described_ = true;
    return true;
  }

  // "..., which is the last room on the left", or the position alone after
  // a clause that named the place: it is the last place named.
  bool PositionOfLast(Cursor& cursor) {
    if (last_mentioned_ < 0) return false;
    cursor.AcceptAny({"which is", "that is", "it is", "this is", "that one is", "which will be"});
    const std::string last = result_.description().places(last_mentioned_).name();
    {
      // "..., opposite I-109.", "..., right next to the kitchen."
      const size_t start = cursor.pos();
      cursor.AcceptAny({"directly", "right", "just", "immediately"});
      const std::string relation = cursor.AcceptAny(
          {"opposite to", "opposite", "across from", "across the corridor from", "facing",
           "next to", "beside", "after", "before", "beyond", "past"});
      std::optional<Phrase> other = relation.empty() ? std::nullopt : ReadPlaceName(cursor);
      if (other && (cursor.AtEnd() || cursor.Peek().is_punctuation) &&
          FindPlace(other->text) != last_mentioned_ &&
          (IsPlaceLike(other->text) || FindPlace(other->text) >= 0)) {
        const std::string word = relation == "beyond" || relation == "past" ? "after"
                                 : absl::StartsWith(relation, "across") ? "across from"
                                                                         : relation;
        if (word != "after" && word != "before") {
          AddConnection(last, other->text, ConnectionWord(word), other->begin, other->end,
                        cursor);
        } else {
          Place(other->text, other->begin, other->end, cursor);
        }
        NoteRelative(last, other->text, "", word);
        described_ = true;
        return true;
      }
      cursor.set_pos(start);
    }
    {
      // "..., with the kitchen nearest to us": the first on the side told.
      const size_t start = cursor.pos();
      std::optional<Phrase> name = cursor.Accept("with") ? ReadPlaceName(cursor) : std::nullopt;
      // The name's reader leaves the remark out of the name, not the text.
      std::string which = name ? cursor.At(cursor.pos() - 1).lower : "";
      if (name && !TrailingRemarks().count(which)) {
        which = cursor.AcceptAny({"nearest", "closest", "first", "furthest", "farthest", "last"});
      }
      if (which == "only" || which == "too") which.clear();
      cursor.AcceptAny({"to us", "to you", "to the robot", "from us", "from you", "away"});
      if (!which.empty() && (cursor.AtEnd() || cursor.Peek().is_punctuation) &&
          (last_side_ == v1::DIRECTION_LEFT || last_side_ == v1::DIRECTION_RIGHT)) {
        const bool near = which == "nearest" || which == "closest" || which == "first";
        NotePosition(*name, last_side_, near ? 1 : -1, cursor);
        return true;
      }
      cursor.set_pos(start);
    }
    Direction side;
    int order;
    if (!ReadPosition(cursor, &side, &order) || !(cursor.AtEnd() || cursor.Peek().is_punctuation)) {
      return false;
    }
    if (side == v1::DIRECTION_UNSPECIFIED) side = last_side_;
    if (side != v1::DIRECTION_LEFT && side != v1::DIRECTION_RIGHT) return false;
    pending_positions_.push_back({last, side, order});
    described_ = true;
    return true;
  }

  // Told walking: "keep going and you reach the reception", "at the end you
  // reach the lounge", "on your left you first pass the copy room".
  bool YouReach(Cursor& cursor) {
    cursor.Accept("and");
    const bool at_end = cursor.AcceptAny({"at the end", "at the very end", "finally"}).size();
    cursor.SkipPunctuation();
    Direction side = last_side_;
    if (ReadDirection(cursor, &side)) cursor.SkipPunctuation();
    if (cursor.AcceptAny({"you will reach", "you reach", "you will come to", "you come to",
                          "you get to", "you will pass", "you first pass", "you then pass",
                          "you pass", "you finally reach", "you will finally reach"})
            .empty()) {
      return false;
    }
    if (side != v1::DIRECTION_LEFT && side != v1::DIRECTION_RIGHT) return false;
    std::vector<Phrase> names = ReadPlaceList(cursor);
    if (names.empty()) return false;
    if (at_end) names.back().last = true;
    AddSideList(names, side, last_order_on_[side], cursor);
    return true;
  }

  // "Between them is the living room", "the living room is between them":
  // between the two places named last.
  bool BetweenThem(Cursor& cursor) {
    if (last_mentioned_ < 0 || previous_mentioned_ < 0) return false;
    std::optional<Phrase> name;
    if (cursor.AcceptAny({"between them", "between the two", "in between"}).size()) {
      cursor.SkipPunctuation();
      if (cursor.AcceptAny({"there is", "is", "lies", "you find", "you will find", "comes"})
              .empty()) {
        return false;
      }
      name = ReadPlaceName(cursor);
    } else {
      name = ReadPlaceName(cursor);
      if (!name || cursor.AcceptAny({"is between them", "lies between them", "is in between",
                                     "sits between them", "is between the two"})
                       .empty()) {
        return false;
      }
    }
    if (!name || !(cursor.AtEnd() || cursor.Peek().is_punctuation)) return false;
    const std::string first = result_.description().places(previous_mentioned_).name();
    const std::string second = result_.description().places(last_mentioned_).name();
    if (FindPlace(name->text) == last_mentioned_ || FindPlace(name->text) == previous_mentioned_) {
      return false;
    }
    AddConnection(name->text, first, "between", name->begin, name->end, cursor);
    NoteRelative(name->text, first, second, "between");
    return true;
  }

  // Fragments of notes: "Reception: left, first.", "Room A - left, 1st.",
  // "Gym second on the left.", "Kitchen left, lab right."
  bool Fragment(Cursor& cursor) {
    std::optional<Phrase> name = ReadPlaceName(cursor);
    if (!name || !(IsPlaceLike(name->text) || FindPlace(name->text) >= 0)) return false;
    Direction side = v1::DIRECTION_UNSPECIFIED;
    int order = 0;
    bool said = false;
    // "Gym second on the left": the name's reader left the ordinal out.
    if (const int position = OrdinalValue(cursor.At(cursor.pos() - 1).lower);
        position > 0 && cursor.pos() - 1 > name->begin) {
      order = position;
      said = true;
    }
    size_t boundary = cursor.pos();
    while (true) {
      boundary = cursor.pos();
      cursor.SkipPunctuation();
      if (cursor.AtEnd()) break;
      Direction direction;
      int position;
      if (cursor.AcceptAny({"left side", "left-hand side", "left"}).size()) {
        side = v1::DIRECTION_LEFT;
      } else if (cursor.AcceptAny({"right side", "right-hand side", "right"}).size()) {
        side = v1::DIRECTION_RIGHT;
      } else if (ReadDirection(cursor, &direction) &&
                 (direction == v1::DIRECTION_LEFT || direction == v1::DIRECTION_RIGHT)) {
        side = direction;
      } else if (cursor.Accept("the"), (position = ReadOrdinal(cursor)) != 0) {
        order = position;
        cursor.AcceptAny({"door", "room", "one"});
        if (position > 0 && cursor.AcceptAny(FromTheEnd()).size()) order = -position;
      } else {
        // The next fragment ("..., lab right"): stop before it; anything
        // else ("the workshop, on your right, is ...") is a sentence.
        Cursor probe = cursor;
        std::optional<Phrase> next = ReadPlaceName(probe);
        if (!said || cursor.pos() == boundary || !next || !IsPlaceLike(next->text)) return false;
        cursor.set_pos(boundary);
        break;
      }
      said = true;
    }
    if (!said) return false;
    if (side == v1::DIRECTION_UNSPECIFIED) side = last_side_;
    if (side != v1::DIRECTION_LEFT && side != v1::DIRECTION_RIGHT) return false;
    v1::HumanPlace* place = Place(name->text, name->begin, name->end, cursor);
    SetDirection(place, side, order);
    NoteOrder(side, order);
    last_side_ = side;
    return true;
  }

  // --- A loose reading of what no rule read --------------------------------
  //
  // Places told along a side in words no rule knows: "Going down your left:
  // A, B and C", "Door number one on your left is A, number two is B",
  // "Over on your left you'll see A, then B comes next, with C last". Runs
  // only where every rule failed, on a clause that names a side (or goes on
  // with a side this sentence named). The clause is cut into items at
  // commas, colons, "and" and "then"; each item may say a side, a position
  // ("first", "number two", "last") and one name: the first run of words
  // that are not the frame's ("you'll see", "comes next", "belongs to").
  // A side or position without a name goes with the name before it when
  // that one had none of its own ("A, second on the right"), else with the
  // next ("Last on the left, number four, is B").

  struct LooseItem {
    size_t begin = 0, end = 0;  // tokens
    Direction side = v1::DIRECTION_UNSPECIFIED;
    int position = 0;           // 1-based, -1 the last, 0 unsaid
    std::optional<Phrase> name;
    bool alias = false;         // "which some call X": a name for the one before
    bool sized = false;         // "4 by 5 meters"
    bool object = false;        // "where the printer is": not ours
    bool reference = false;     // "after the prayer room": a place told before
    bool opposite = false;      // "and opposite it, the lab": across from the one before
    int opposite_place = -1;    // "the lab across from room 204": that place
  };

  // Words of the frame around the names of a loose list.
  static const std::set<std::string>& FrameWords() {
    static const auto* words = new std::set<std::string>{
        // pronouns, determiners, conjunctions, prepositions
        "i", "you", "we", "he", "she", "they", "it", "me", "us", "them", "one", "ones",
        "this", "that", "these", "those", "your", "my", "our", "their", "its", "his", "her",
        "a", "an", "the", "some", "any", "all", "both", "each", "every", "other", "others",
        "another", "more", "rest", "same", "and", "or", "but", "nor", "so", "then", "than",
        "as", "if", "when", "while", "whereas", "which", "who", "whom", "whose", "what",
        "where", "there", "here", "in", "on", "at", "to", "of", "from", "by", "with",
        "without", "for", "into", "onto", "across", "opposite", "facing", "beside", "besides",
        "between", "behind", "before", "after", "past", "beyond", "near", "along", "down",
        "up", "over", "out", "off", "back", "ahead", "around", "about", "through", "via",
        "namely", "respectively", "including", "like",
        // verbs
        "is", "are", "was", "were", "be", "been", "being", "am", "have", "has", "had", "got",
        "get", "gets", "see", "sees", "find", "finds", "will", "would", "can", "could",
        "may", "might", "shall", "should", "must", "do", "does", "did", "come", "comes",
        "coming", "follow", "follows", "followed", "following", "lead", "leads", "belong",
        "belongs", "open", "opens", "go", "goes", "going", "gone", "sit", "sits", "lie", "lies",
        "stand", "stands", "reach", "pass", "look", "looking", "turn", "turning", "keep",
        "keeping", "carry", "carrying", "walk", "walking", "start", "starting", "starts",
        "count", "counting", "list", "listed", "listing", "say", "said", "located",
        "situated", "placed", "found", "contain", "contains", "hold", "holds", "give",
        "gives", "meet", "meets", "put", "let", "continue", "continuing", "proceed", "move",
        "moving", "head", "heading", "take", "takes", "make", "makes", "think", "know",
        "mean", "means", "want", "need",
        // adverbs and frame nouns
        "first", "second", "third", "fourth", "fifth", "sixth", "seventh", "eighth", "ninth",
        "tenth", "last", "final", "finally", "lastly", "next", "also", "too", "only",
        "just", "right", "left", "straight", "away", "still", "again", "further", "farther",
        "now", "already", "well", "very", "quite", "really", "directly", "immediately",
        "exactly", "approximately", "roughly", "nearly", "almost", "then", "afterwards",
        "nearest", "closest", "farthest", "furthest", "near", "far", "end", "side", "sides",
        "hand", "left-hand", "right-hand", "corridor", "hallway", "corridors", "floor",
        "door", "doors", "rooms", "number", "no", "pair", "order", "sequence", "direction",
        "case", "cases", "way", "bit", "little", "lot", "total", "altogether", "single",
        "robot", "ok", "okay", "yes", "hi", "hello", "hey", "please", "thanks", "alone",
        "itself", "by itself", "entrance", "entrances", "wall", "thing", "things", "not",
        "none", "nothing", "two", "three", "four", "five", "six", "seven", "eight", "nine",
        "ten", "start", "beginning", "somewhere", "fine", "good",
        // the words of an alias said in passing
        "known", "called", "call", "calls", "aka", "alias", "named", "name", "nickname",
        "nicknamed", "dubbed", "doubles", "people", "everyone", "everybody", "folks", "staff",
        "students", "usually", "sometimes", "often",
        // sizes
        "meters", "metres", "meter", "metre", "m", "m2", "square", "sq", "x", "wide", "long",
        "deep", "size", "big", "large", "small",
        // more of the frame: "better known as", "in the middle", "adjacent to it"
        "middle", "better", "otherwise", "commonly", "referred", "christened", "famous",
        "nearer", "closer", "proximity", "adjacent", "mirrors", "1st", "2nd", "3rd", "4th",
        "5th", "6th", "7th", "8th", "9th", "10th", "respectively", "likewise", "similarly",
        "opposite", "across", "facing", "mentioned", "said", "described", "listed", "face",
        "faces", "middle"};
    return *words;
  }

  // Whether token `i` says a side: "on your left", "Going down your right:",
  // "L: ..."; not "right now", "right after it", "Right, robot".
  static bool SideWordAt(const Cursor& cursor, size_t i, Direction* side) {
    const Token& token = cursor.At(i);
    const std::string& word = token.lower;
    const Token& next = cursor.At(i + 1);
    if ((token.text == "L" || token.text == "R") && next.text == ":") {
      *side = token.text == "L" ? v1::DIRECTION_LEFT : v1::DIRECTION_RIGHT;
      return true;
    }
    const bool left = word == "left" || word == "left-hand";
    const bool right = word == "right" || word == "right-hand";
    if (!left && !right) return false;
    // "to the right of room A" places by room A; "to the left of you" is a side.
    if (next.lower == "of") {
      const std::string& whose = cursor.At(i + 2).lower;
      if (whose != "you" && whose != "me" && whose != "us" && whose != "the" &&
          whose != "it") {
        return false;
      }
      if (whose == "the" && cursor.At(i + 3).lower != "robot" &&
          cursor.At(i + 3).lower != "corridor" && cursor.At(i + 3).lower != "hallway" &&
          cursor.At(i + 3).lower != "hall") {
        return false;
      }
    }
    const std::string before = i > 0 ? cursor.At(i - 1).lower : "";
    // "first right, the lab" and "next left" too.
    static const std::set<std::string> kBefore = {
        "your", "the", "to", "on", "at", "looking", "look", "turn", "my", "its", "far",
        "and", "or", "down", "along", "hand", "his", "her", "their", "our", "first", "second",
        "third", "fourth", "fifth", "sixth", "last", "next", "1st", "2nd", "3rd", "4th"};
    static const std::set<std::string> kAfter = {"side", "hand", "wall", ":", "-hand"};
    if (left) {
      static const std::set<std::string> kVerbFirst = {
          "i", "we", "he", "she", "they", "who", "was", "were", "been", "have", "has", "had",
          "is", "are", "nothing", "anything", "someone"};
      if (kVerbFirst.count(before)) return false;
      *side = v1::DIRECTION_LEFT;
      return true;
    }
    if (kBefore.count(before) || kAfter.count(next.lower) || next.text == ":") {
      *side = v1::DIRECTION_RIGHT;
      return true;
    }
    return false;
  }

  // "the middle one": between the first and the last told with it.
  static constexpr int kMiddle = 1000;
  // "the nearest": the first from the robot, however the list counts.
  static constexpr int kNearest = 1001;

  // A position said in an item: "first", "number two", "door 3", "the last".
  static int LoosePosition(const Cursor& cursor, size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) {
      const Token& token = cursor.At(i);
      if (const int value = OrdinalValue(token.lower); value > 0) {
        // "first-aid room" is one token; "first and only" is the only one.
        return value;
      }
      if ((token.lower == "number" || token.lower == "no" || token.lower == "door" ||
           token.lower == "#" || token.lower == "pair") &&
          i + 1 < end && cursor.At(i + 1).is_number && cursor.At(i + 1).value >= 1 &&
          cursor.At(i + 1).value <= 100) {
        return static_cast<int>(cursor.At(i + 1).value);
      }
      if (token.lower == "last" || token.lower == "final" || token.lower == "farthest" ||
          token.lower == "furthest") {
        return -1;
      }
      if (token.lower == "nearest" || token.lower == "closest") return kNearest;
      if (token.lower == "middle") return kMiddle;
    }
    return 0;
  }

  // The first run of name words in [begin, end): a place name, or nothing.
  std::optional<Phrase> LooseName(const Cursor& cursor, size_t begin, size_t end) const {
    const std::set<std::string>& frame = FrameWords();
    for (size_t i = begin; i < end; ++i) {
      const Token& token = cursor.At(i);
      // "the IT helpdesk": a word in capitals is no pronoun.
      const bool capitals = token.text.size() > 1 && std::all_of(token.text.begin(),
                                                                   token.text.end(), [](char c) {
                                                                     return std::isupper(
                                                                         static_cast<unsigned char>(c));
                                                                   });
      Direction side;
      if (token.is_punctuation || token.is_number || (frame.count(token.lower) && !capitals) ||
          SideWordAt(cursor, i, &side)) {
        continue;
      }
      std::vector<std::string> words;
      size_t j = i;
      for (; j < end; ++j) {
        const Token& word = cursor.At(j);
        if (word.is_punctuation) break;
        const bool caps = word.text.size() > 1 &&
                          std::all_of(word.text.begin(), word.text.end(), [](char c) {
                            return std::isupper(static_cast<unsigned char>(c));
                          });
        // Numbers and letters after a name word are its code: "room 3.14",
        // "studio 2", "room A".
        const bool code = !words.empty() &&
                          (word.is_number || IsRoomCode(word.text) ||
                           (word.text.size() == 1 && std::isalpha(static_cast<unsigned char>(
                                                         word.text[0]))));
        if (!code && !caps && frame.count(word.lower)) break;
        words.push_back(word.text);
      }
      while (words.size() > 1 && TrailingRemarks().count(absl::AsciiStrToLower(words.back()))) {
        words.pop_back();
      }
      if (IsNoName(words)) {
        i = j;
        continue;
      }
      Phrase phrase;
      phrase.text = TidyPlaceName(words);
      if (IsCountPhrase(phrase.text)) {
        i = j;
        continue;
      }
      phrase.begin = i;
      phrase.end = i + words.size();
      return phrase;
    }
    return std::nullopt;
  }

  // One clause first, since what follows may be the rules' again; the rest
  // of the sentence when that clause names something but cannot place it
  // ("Pair four: the games room, a.k.a. the rec room, on the left").
  bool LooseSides(Cursor& cursor) {
    const size_t start = cursor.pos(), clause_end = ClauseEnd(cursor, start);
    if (LooseSidesIn(cursor, clause_end)) return true;
    cursor.set_pos(start);
    if (clause_end >= cursor.size() || !LooseName(cursor, start, clause_end)) return false;
    // A few clauses on at most, so that a long sentence stays linear.
    if (LooseSidesIn(cursor, std::min(cursor.size(), clause_end + 64))) return true;
    cursor.set_pos(start);
    return false;
  }

  // Reads a sized item ("which is 5 by 4 meters") as the size of place
  // `name`; false when it is not one, within the item.
  bool LooseSize(const Cursor& cursor, const LooseItem& item, const std::string& name) {
    Cursor probe = cursor;
    probe.set_pos(item.begin);
    probe.AcceptAny({"that is", "which is", "it is", "or"});
    probe.AcceptAny({"is", "measures", "measuring", "of", "at"});
    Phrase subject;
    subject.text = name;
    return Size(probe, subject) && probe.pos() <= item.end;
  }

  bool LooseSidesIn(Cursor& cursor, size_t stop) {
    const size_t start = cursor.pos();
    if (question_) return false;
    // Orders and errands are the missions' ("turn left and go to the lab").
    static const std::set<std::string> kImperatives = {
        "turn", "go", "take", "bring", "fetch", "find", "move", "drive", "navigate", "head",
        "walk", "come", "get", "pick", "deliver", "put", "carry", "follow", "search", "check",
        "open", "close", "stop", "wait", "keep", "tell", "show", "guide", "lead"};
    size_t first = 0;
    while (cursor.At(first).lower == "please" || cursor.At(first).lower == "robot" ||
           cursor.At(first).is_punctuation) {
      ++first;
    }
    if (kImperatives.count(cursor.At(start).lower) || kImperatives.count(cursor.At(first).lower)) {
      return false;
    }
    Direction side;
    bool side_here = false;
    for (size_t i = start; i < stop && !side_here; ++i) side_here = SideWordAt(cursor, i, &side);
    // Or a side this sentence named, when the clause goes on with it.
    bool side_before = first_side_word_ < start;
    side_before = side_before &&
                  (last_side_ == v1::DIRECTION_LEFT || last_side_ == v1::DIRECTION_RIGHT);
    if (!side_here && !side_before) return false;
    // "with room 204 before it and room 205 between them": relations are
    // the relation rules', not a list.
    for (size_t i = start; i < stop; ++i) {
      const std::string& word = cursor.At(i).lower;
      if (word == "between" ||
          (word == "before" && cursor.At(i + 1).lower != "the" && cursor.At(i + 1).lower != "last")) {
        return false;
      }
    }

    static const std::set<std::string> kAliasWords = {
        "call", "calls", "called", "known", "aka", "alias", "nickname", "nicknamed", "named",
        "name", "dubbed", "doubles", "also", "i.e", "ie", "referred", "christened", "termed"};
    static const std::set<std::string> kNotObjects = {"bit", "little", "few", "single",
                                                      "couple", "number", "pair", "total"};
    std::vector<LooseItem> items;
    size_t begin = start;
    for (size_t i = start; i <= stop; ++i) {
      const bool cut = i == stop || cursor.At(i).is_punctuation ||
                       cursor.At(i).lower == "and" || cursor.At(i).lower == "then" ||
                       cursor.At(i).lower == "plus";
      if (!cut) continue;
      if (i > begin) {
        LooseItem item;
        item.begin = begin;
        item.end = i;
        bool alias_word = false;
        for (size_t k = begin; k < i; ++k) {
          Direction direction;
          if (item.side == v1::DIRECTION_UNSPECIFIED && SideWordAt(cursor, k, &direction)) {
            item.side = direction;
          }
          const std::string& word = cursor.At(k).lower;
          if (kAliasWords.count(word)) alias_word = true;
          // "where the printer is", "a pen", "the tripod on the stage": an
          // object's clause ("on the right", "in the same order" are not).
          // ("room A" is a name.)
          if (word == "where" || word == "contains" ||
              ((cursor.At(k).text == "a" || cursor.At(k).text == "an") &&
               !kNotObjects.count(cursor.At(k + 1).lower))) {
            item.object = true;
          }
          if ((word == "on" || word == "in" || word == "inside" || word == "under" ||
               word == "atop") &&
              k > begin) {
            size_t m = k + 1;
            while (m < i && (cursor.At(m).lower == "the" || cursor.At(m).lower == "top" ||
                             cursor.At(m).lower == "of")) {
              ++m;
            }
            Direction direction;
            if (m < i && !cursor.At(m).is_number && !FrameWords().count(cursor.At(m).lower) &&
                !SideWordAt(cursor, m, &direction)) {
              item.object = true;
            }
          }
        }
        item.position = LoosePosition(cursor, begin, i);
        Cursor probe = cursor;
        probe.set_pos(begin);
        const bool remark = probe.AcceptAny({"that is", "which is", "it is", "or"}).size() > 0;
        probe.AcceptAny({"is", "measures", "measuring", "of", "at"});
        probe.AcceptAny({"about", "approximately", "approx", "roughly", "around", "some"});
        item.sized = probe.Peek().is_number && !probe.Looking("rooms", 1) &&
                     !probe.Looking("doors", 1) && !probe.Looking("more", 1);
        if (!item.sized && !item.object) item.name = LooseName(cursor, begin, i);
        // "the den is nearer to you than room 5": room 5 is compared, not placed.
        for (size_t k = begin; item.name && k < item.name->begin; ++k) {
          if (cursor.At(k).lower == "than") item.name.reset();
        }
        // "which is also X", "that is X": another name for the one before.
        // "(Dr. K's office)" too.
        const bool bracketed = begin > 0 && cursor.At(begin - 1).text == "(";
        item.alias = item.name && item.side == v1::DIRECTION_UNSPECIFIED &&
                     item.position == 0 && (alias_word || remark || bracketed);
        // "opposite it": across from the name before; "across from room
        // 204": from that one.
        for (size_t k = begin; k < i && !item.opposite; ++k) {
          const std::string& word = cursor.At(k).lower;
          size_t after = k + 1;
          if (word == "across") {
            if (cursor.At(after).lower == "from") ++after;
          } else if (word != "opposite" && word != "facing") {
            continue;
          }
          const std::string& what = cursor.At(after).lower;
          if (what == "it" || what == "that" || what == "this" || what == "them") {
            item.opposite = true;
          } else if (std::optional<Phrase> across = LooseName(cursor, after, i);
                     across && item.name && across->begin > item.name->begin) {
            item.opposite_place = FindPlace(across->text);
          }
        }
        item.reference = item.name && (cursor.At(begin).lower == "after" ||
                                       cursor.At(begin).lower == "past" ||
                                       cursor.At(begin).lower == "beyond");
        items.push_back(std::move(item));
      }
      begin = i + 1;
    }

    // Sides and positions, item by item.
    struct Named {
      int item;
      Direction side;
      int position;
      size_t end;  // of the last item that said something of it
      int opposite_of = -1;  // the named item it faces
    };
    std::vector<Named> named;
    // "Then E-310, third on the left": what leads the clause may be said of
    // the place the clause before it named.
    int said_of = -1;
    Direction said_side = v1::DIRECTION_UNSPECIFIED;
    int said_position = 0;
    size_t said_end = start;
    int said_size = -1;  // the item with its size
    if (start > 0 && cursor.At(start - 1).text == "," && last_mentioned_ >= 0 &&
        result_.description().places(last_mentioned_).span().begin() >= cursor.SpanBegin(0)) {
      said_of = last_mentioned_;
    }
    Direction current = side_before ? last_side_ : v1::DIRECTION_UNSPECIFIED;
    Direction pending_side = v1::DIRECTION_UNSPECIFIED;
    int pending_position = 0;
    bool own_side = false, own_position = false;  // of the last named item
    std::vector<std::pair<int, int>> sizes;       // item, the named item it is of
    std::vector<std::pair<int, int>> alias_of;    // likewise
    int last_of_named = -1;  // the last item of, or said of, the last name
    for (int k = 0; k < static_cast<int>(items.size()); ++k) {
      LooseItem& item = items[k];
      if (item.object) continue;
      // Right after the last name, or after what was said of it.
      const bool after_named = !named.empty() && last_of_named == k - 1;
      if (item.alias) {
        if (!named.empty()) {
          items[named.back().item].name->aliases.push_back(item.name->text);
          alias_of.push_back({k, static_cast<int>(named.size()) - 1});
          last_of_named = k;
        }
        continue;
      }
      if (item.sized) {
        if (named.empty() && said_of >= 0 && k > 0 && said_end == items[k - 1].end) {
          said_size = k;
        } else if (!named.empty()) {
          sizes.push_back({k, static_cast<int>(named.size()) - 1});
          last_of_named = k;
        }
        continue;
      }
      if (!item.name) {
        if (item.side == v1::DIRECTION_UNSPECIFIED && item.position == 0) continue;
        // "A, second on the right": said of A, when A did not say it.
        bool used = false;
        // "..., and four to your right, the server room, ...": a side that
        // names come after is theirs.
        const bool leads = k + 1 < static_cast<int>(items.size()) && items[k + 1].name &&
                           !items[k + 1].alias && !items[k + 1].object &&
                           items[k + 1].side == v1::DIRECTION_UNSPECIFIED;
        if (after_named && item.side != v1::DIRECTION_UNSPECIFIED && !own_side && !leads) {
          named.back().side = current = item.side;
          own_side = used = true;
        }
        if (after_named && item.position != 0 && !own_position) {
          named.back().position = item.position;
          own_position = used = true;
        }
        if (used) {
          named.back().end = item.end;
          last_of_named = k;
        }
        if (!used && named.empty() && said_of >= 0 &&
            (k == 0 || said_end == items[k - 1].end)) {
          if (item.side != v1::DIRECTION_UNSPECIFIED) said_side = current = item.side;
          if (item.position != 0) said_position = item.position;
          said_end = item.end;
          used = true;
        }
        if (!used) {
          if (item.side != v1::DIRECTION_UNSPECIFIED) pending_side = item.side;
          if (item.position != 0 && pending_position == 0) pending_position = item.position;
        }
        continue;
      }
      Direction item_side = item.side != v1::DIRECTION_UNSPECIFIED ? item.side
                            : pending_side != v1::DIRECTION_UNSPECIFIED ? pending_side
                                                                        : current;
      // "and opposite it, the lab": the other side.
      if (item.opposite && item.side == v1::DIRECTION_UNSPECIFIED && !named.empty()) {
        if (named.back().side == v1::DIRECTION_LEFT) item_side = v1::DIRECTION_RIGHT;
        if (named.back().side == v1::DIRECTION_RIGHT) item_side = v1::DIRECTION_LEFT;
      }
      own_side = item.side != v1::DIRECTION_UNSPECIFIED;
      own_position = item.position != 0;
      named.push_back(
          {k, item_side, item.position != 0 ? item.position : pending_position, item.end,
           item.opposite && !named.empty() ? static_cast<int>(named.size()) - 1 : -1});
      pending_side = v1::DIRECTION_UNSPECIFIED;
      pending_position = 0;
      current = item_side;
      last_of_named = k;
    }

    // Orders along each side: said, or one after the one before; counted
    // back when the clause counts from the far end.
    bool from_end = false, goes_on = side_before;
    static const std::set<std::string> kGoesOn = {"next", "further", "farther", "still",
                                                  "more", "carrying", "continuing", "back",
                                                  "pair", "later", "beyond", "past"};
    // (The sentence's opening may have said how it counts.)
    from_end = first_from_end_ < stop;
    for (size_t i = start; i < stop; ++i) goes_on = goes_on || kGoesOn.count(cursor.At(i).lower) > 0;
    std::map<int, int> order_on, back_on;
    if (goes_on) order_on = last_order_on_;
    size_t used_end = start;
    std::vector<v1::HumanPlace*> places(named.size(), nullptr);
    std::vector<int> orders(named.size(), 0);
    for (size_t n = 0; n < named.size(); ++n) {
      Named& told = named[n];
      const LooseItem& item = items[told.item];
      if (item.reference) {
        // "After the prayer room, ... comes B": B is the one after it.
        const int index = FindPlace(item.name->text);
        if (index >= 0) {
          const v1::HumanPlace& known = result_.description().places(index);
          if (known.order() > 0) {
            order_on[known.direction()] = known.order();
            current = known.direction();
          }
          used_end = std::max(used_end, item.end);
          continue;
        }
      }
      if (told.side != v1::DIRECTION_LEFT && told.side != v1::DIRECTION_RIGHT) continue;
      if (told.position == kMiddle) {
        int on_side = 0;
        for (const Named& other : named) on_side += other.side == told.side;
        told.position = from_end ? -((on_side + 1) / 2) : (on_side + 1) / 2;
      }
      int order;
      if (told.position == kNearest) {
        order = 1;
        order_on[told.side] = std::max(order_on[told.side], 1);
      } else if (from_end) {
        int& back = back_on[told.side];
        order = told.position > 0 ? -told.position : told.position < 0 ? told.position : -(back + 1);
        back = std::max(back, -order);
      } else {
        int& last = order_on[told.side];
        // Facing a place said with its order: the same order across.
        int facing = told.opposite_of >= 0 ? orders[told.opposite_of] : 0;
        if (item.opposite_place >= 0 && told.position == 0) {
          const v1::HumanPlace& across = result_.description().places(item.opposite_place);
          if (across.order() > 0 && across.direction() != told.side) facing = across.order();
        }
        order = told.position != 0 ? told.position : facing > 0 ? facing : last + 1;
        if (order > 0) last = std::max(last, order);
      }
      orders[n] = order;
      // A place told before with its side and order keeps them; the rest
      // count from it.
      if (const int index = FindPlace(item.name->text); index >= 0) {
        const v1::HumanPlace& known = result_.description().places(index);
        if ((known.direction() == v1::DIRECTION_LEFT ||
             known.direction() == v1::DIRECTION_RIGHT) &&
            known.order() != 0) {
          if (known.order() > 0) order_on[known.direction()] = known.order();
          orders[n] = known.order();
          places[n] = result_.mutable_description()->mutable_places(index);
          for (const std::string& alias : item.name->aliases) AddAlias(places[n], alias);
          used_end = std::max(used_end, told.end);
          continue;
        }
      }
      v1::HumanPlace* place = Place(item.name->text, item.name->begin, item.name->end, cursor);
      SetDirection(place, told.side, order);
      for (const std::string& alias : item.name->aliases) AddAlias(place, alias);
      if (order > 0) NoteOrder(told.side, order);
      last_side_ = told.side;
      places[n] = place;
      used_end = std::max(used_end, told.end);
    }
    if (said_side == v1::DIRECTION_LEFT || said_side == v1::DIRECTION_RIGHT) {
      v1::HumanPlace* place = result_.mutable_description()->mutable_places(said_of);
      if (said_position == kNearest) said_position = 1;
      if (said_position == kMiddle) said_position = 0;
      SetDirection(place, said_side, said_position);
      if (said_position > 0) NoteOrder(said_side, said_position);
      used_end = std::max(used_end, said_end);
      if (said_size >= 0 && LooseSize(cursor, items[said_size], place->name())) {
        used_end = std::max(used_end, items[said_size].end);
      }
    } else if (std::none_of(places.begin(), places.end(),
                            [](auto* p) { return p != nullptr; })) {
      return false;
    }
    for (auto [k, n] : sizes) {
      if (places[n] != nullptr && LooseSize(cursor, items[k], items[named[n].item].name->text)) {
        used_end = std::max(used_end, items[k].end);
      }
    }
    for (auto [k, n] : alias_of) {
      if (places[n] != nullptr) used_end = std::max(used_end, items[k].end);
    }
    cursor.set_pos(used_end);
    return true;
  }

  // "At the end of the corridor is the lab."
  bool EndOf(Cursor& cursor) {
    if (cursor.AcceptAny({"at the end of", "at the far end of", "at the other end of"}).empty()) {
      return false;
    }
    std::optional<Phrase> first = ReadPlaceName(cursor);
    if (!first) return false;
    cursor.SkipPunctuation();
    cursor.AcceptAny({"there is", "there are", "you have", "you will find", "you find", "is", "are",
                      "lies", "you can see"});
    std::optional<Phrase> second = ReadPlaceName(cursor);
    if (!second) return false;
    Place(first->text, first->begin, first->end, cursor);
    Place(second->text, second->begin, second->end, cursor);
    AddConnection(second->text, first->text, "at the end of", first->begin, second->end, cursor);
    return true;
  }

  // Keeps a relation that places `subject` along a side from where
  // `reference` is, for ResolvePending.
  void NoteRelative(const std::string& subject, const std::string& reference,
                    const std::string& second, absl::string_view relation) {
    static const auto* kRelatives = new std::map<std::string, Relative, std::less<>>{
        {"next to", Relative::kAfter},         {"right next to", Relative::kAfter},
        {"just next to", Relative::kAfter},    {"beside", Relative::kAfter},
        {"adjacent to", Relative::kAfter},     {"adjoining", Relative::kAfter},
        {"after", Relative::kAfter},           {"before", Relative::kBefore},
        {"opposite", Relative::kOpposite},     {"opposite to", Relative::kOpposite},
        {"across from", Relative::kOpposite},  {"facing", Relative::kOpposite},
        {"between", Relative::kBetween}};
    auto it = kRelatives->find(relation);
    if (it == kRelatives->end()) return;
    if (it->second == Relative::kBetween && second.empty()) return;
    pending_relations_.push_back({subject, reference, second, it->second});
  }

  void AddConnection(const std::string& a, const std::string& b, const std::string& relation,
                     size_t begin, size_t end, const Cursor& cursor) {
    Place(a, begin, end, cursor);
    Place(b, begin, end, cursor);
    v1::HumanConnection* connection = result_.mutable_description()->add_connections();
    connection->set_place_a(a);
    connection->set_place_b(b);
    connection->set_relation(relation);
    described_ = true;
  }

  // Statements that start with what they are about: aliases, sizes,
  // connections, "X is on your left", and objects' places. A subject may
  // carry a relative clause: "the lab, also known as the robot room, is on
  // your left", "the kitchen, which is 4 by 4 meters, is on your right".
  bool SubjectFirst(Cursor& cursor) {
    const size_t start = cursor.pos();
    // A list of places on one side: "room A and room B are on your left".
    std::vector<Phrase> subjects = ReadPlaceList(cursor);
    if (subjects.empty()) return false;
    const Phrase& subject = subjects.front();
    bool said_something = false;
    for (const Phrase& name : subjects) {
      said_something |= name.sized || name.positioned;
      if (name.aliases.empty()) continue;
      v1::HumanPlace* place = Place(name.text, name.begin, name.end, cursor);
      for (const std::string& alias : name.aliases) AddAlias(place, alias);
      described_ = said_something = true;
    }
    if (subjects.size() == 1) {
      while (true) {
        const size_t before = cursor.pos();
        std::vector<std::string> aliases;
        ReadAliases(cursor, &aliases);
        if (!aliases.empty()) {
          v1::HumanPlace* place = Place(subject.text, subject.begin, subject.end, cursor);
          for (const std::string& alias : aliases) AddAlias(place, alias);
          described_ = said_something = true;
          continue;
        }
        cursor.SkipPunctuation();
        if (cursor.AcceptAny({"which is", "that is", "which measures", "measuring"}).size() &&
            Size(cursor, subject)) {
          said_something = true;
          continue;
        }
        cursor.set_pos(before);
        break;
      }
      cursor.SkipPunctuation();
      if (cursor.AcceptAny(AliasPhrases()).size()) {
        if (cursor.Peek().text == "," || cursor.Peek().text == ":") cursor.SkipPunctuation();
        std::optional<Phrase> alias = ReadPlaceName(cursor);
        if (!alias) return false;
        v1::HumanPlace* place = Place(subject.text, subject.begin, subject.end, cursor);
        AddAlias(place, alias->text);
        std::vector<std::string> aliases;
        ReadAliases(cursor, &aliases);
        for (const std::string& more : aliases) AddAlias(place, more);
        described_ = true;
        return true;
      }
    }
    // "the pen you want is on the desk": who wants it says nothing.
    cursor.AcceptAny({"that you want", "that you need", "you want", "you need", "you will need",
                      "you may need", "you are looking for", "you asked about", "i mentioned",
                      "we use"});
    const size_t after_subject = cursor.pos();
    // "Room C also is the print room".
    const bool also_first = cursor.Looking("also") && cursor.Looking("is", 1);
    if (also_first) cursor.Accept("also");
    const std::string verb = cursor.AcceptAny(
        {"has been placed", "has been left", "has been put", "was left", "was placed",
         "may be found", "can be found", "is kept", "is placed", "is left", "is found",
         "is located", "is installed", "is mounted", "should be", "is usually", "is normally",
         "is housed", "is stored", "are housed", "are stored",
         "is", "are", "lies", "lie", "sits", "stands", "comes", "rests", "lives", "hangs"});
    if (verb.empty()) {
      // Sizes and connections with other verbs; "Lounge: 3 m x 6 m".
      if (cursor.Peek().text == ":") cursor.SkipPunctuation();
      if (subjects.size() == 1 && Size(cursor, subject)) return true;
      cursor.set_pos(after_subject);
      if (subjects.size() == 1 && Connection(cursor, subject)) return true;
      cursor.set_pos(after_subject);
      // "The reception, also called the lab, has a cup on its table."
      if (subjects.size() == 1 &&
          (IsPlaceLike(subject.text) || FindPlace(subject.text) >= 0) &&
          cursor.AcceptAny({"has got", "has", "contains", "holds"}).size() &&
          ReadObjectGroups(cursor, subject.text)) {
        return true;
      }
      cursor.set_pos(after_subject);
      // Notes without a verb: "fridge in lab 3", "pen on the desk in the
      // reception", "fridge located in lab 3", "cup left on the table".
      cursor.AcceptAny({"located", "kept", "stored", "placed", "left", "found", "seen"});
      if (subjects.size() == 1 && !said_something && ObjectRelation(cursor, subject, start)) {
        return true;
      }
      cursor.set_pos(after_subject);
      return said_something;
    }
    const size_t after_verb = cursor.pos();
    // "The lab is second", "room 204 comes first": the side is the one
    // being told, or the one the place already has.
    if (subjects.size() == 1) {
      int order = ReadBareOrdinal(cursor);
      if (order == 0 && cursor.AcceptAny({"further along", "further on", "further down",
                                          "farther along", "next"})
                            .size() &&
          (cursor.AtEnd() || cursor.Peek().is_punctuation || cursor.Looking("and"))) {
        // After "room 204 is on the right", said without an order: it
        // was the first.
        if (last_order_ == 0 && last_placed_ != nullptr && last_placed_->order() == 0 &&
            last_placed_->direction() == last_side_) {
          last_placed_->set_order(1);
          last_order_ = 1;
        }
        order = last_order_ + 1;
      }
      if (order != 0) {
        Direction side = last_side_;
        ReadDirection(cursor, &side);
        if (const int known = FindPlace(subject.text);
            known >= 0 && result_.description().places(known).direction() != v1::DIRECTION_UNSPECIFIED) {
          side = result_.description().places(known).direction();
        }
        if (side == v1::DIRECTION_LEFT || side == v1::DIRECTION_RIGHT) {
          SetDirection(Place(subject.text, subject.begin, subject.end, cursor), side, order);
          NoteOrder(side, order);
          ReadFollowers(cursor, side, order);  // "room 204 is nearest, then come ..."
          return true;
        }
      }
      cursor.set_pos(after_verb);
    }
    // "X is the first room on your left", "and Y is the second (one)".
    if (subjects.size() == 1 && cursor.Accept("the")) {
      int order = ReadOrdinal(cursor);
      if (order == 0 && cursor.Accept("next")) order = last_order_ + 1;
      if (order != 0) {
        cursor.AcceptAny({"door", "room", "one", "place", "office", "entrance"});
        Direction side = last_side_;
        const bool said_side = ReadDirection(cursor, &side);
        // "Room C, also called the print room, is the first one": a place
        // listed on its side already keeps it.
        if (const int known = FindPlace(subject.text); !said_side && known >= 0 &&
            result_.description().places(known).direction() != v1::DIRECTION_UNSPECIFIED) {
          side = result_.description().places(known).direction();
        }
        if (side != v1::DIRECTION_UNSPECIFIED && (said_side || last_side_ != v1::DIRECTION_UNSPECIFIED)) {
          SetDirection(Place(subject.text, subject.begin, subject.end, cursor), side, order);
          NoteOrder(side, order);
          Phrase sized = subject;
          ReadAside(cursor, &sized);  // "..., six by six metres"
          ReadFollowers(cursor, side, order);
          return true;
        }
      }
      cursor.set_pos(after_verb);
    }
    // "Room C is the door on your right": a side without a position.
    if (subjects.size() == 1 && cursor.Accept("the") &&
        cursor.AcceptAny({"door", "room", "one", "office"}).size()) {
      Direction side;
      if (ReadDirection(cursor, &side) && side != v1::DIRECTION_UNSPECIFIED) {
        last_placed_ = Place(subject.text, subject.begin, subject.end, cursor);
        SetDirection(last_placed_, side, 0);
        last_side_ = side;
        return true;
      }
    }
    cursor.set_pos(after_verb);
    // "X is on your left" / "X and Y are to the right" / "X is alone on
    // your right".
    Direction direction;
    cursor.AcceptAny({"located", "situated"});
    const bool alone = cursor.AcceptAny({"alone", "by itself", "on its own", "all alone"}).size();
    if (ReadDirection(cursor, &direction)) {
      int order = alone && subjects.size() == 1 ? 1 : 0;
      for (const Phrase& name : subjects) {
        last_placed_ = Place(name.text, name.begin, name.end, cursor);
        SetDirection(last_placed_, direction, subjects.size() > 1 ? ++order : order);
      }
      last_side_ = direction;
      last_order_ = order;
      return true;
    }
    if (subjects.size() != 1) return false;
    cursor.set_pos(after_verb);
    if (Size(cursor, subject)) return true;
    cursor.set_pos(after_verb);
    if (Connection(cursor, subject)) return true;
    cursor.set_pos(after_verb);
    // "the pen is on the table", "the printer is next to the door of room A".
    cursor.AcceptAny({"located", "situated", "kept", "stored", "placed", "sitting", "lying",
                      "standing", "to be found", "always", "usually", "now"});
    if (!said_something && ObjectRelation(cursor, subject, start)) return true;
    // "Room A is Marta's office", "office 12 is also the print room": a
    // place already described, said to be another name; "Marta's office is
    // room A" the other way round; "lab 3 is also Sam's office" of a place
    // not described yet, when the words say it is a name.
    cursor.set_pos(after_verb);
    const bool also = cursor.AcceptAny({"also", "too"}).size() || also_first;
    if (verb == "is" && !IsDirectionAhead(cursor)) {
      Cursor probe = cursor;
      std::optional<Phrase> other = ReadPlaceName(probe);
      const bool too = probe.AcceptAny({"too", "as well"}).size();
      if (other && (probe.AtEnd() || probe.Peek().is_punctuation) && !other->text.empty() &&
          !probe.Looking("(") && !IsCountPhrase(other->text)) {
        const int known = FindPlace(subject.text);
        const int other_known = FindPlace(other->text);
        const bool other_is_name = also || too || absl::StrContains(other->text, "'s");
        const bool subject_is_name = absl::StrContains(subject.text, "'s");
        const Phrase* place = nullptr;
        const Phrase* alias = nullptr;
        if (known >= 0) {
          place = &subject, alias = &*other;
        } else if (other_known >= 0 || (subject_is_name && IsPlaceLike(other->text) &&
                                        !absl::StrContains(other->text, "'s"))) {
          place = &*other, alias = &subject;
        } else if (other_is_name && IsPlaceLike(subject.text)) {
          place = &subject, alias = &*other;
        }
        if (place != nullptr) {
          AddAlias(Place(place->text, place->begin, place->end, cursor), alias->text);
          cursor.set_pos(probe.pos());
          described_ = true;
          return true;
        }
      }
    }
    cursor.set_pos(after_subject);
    return said_something;
  }

  // An object said first and where it is: "the pen is on the table (in the
  // reception)", "fridge in lab 3". `cursor` is at the relation.
  bool ObjectRelation(Cursor& cursor, const Phrase& subject, size_t start) {
    RelationWord relation;
    std::string target;
    bool target_is_place = false;
    if (!IsPlaceLike(subject.text) &&
        place_index_.count(NameKey(subject.text)) == 0 && ReadRelation(cursor, &relation) &&
        ReadTarget(cursor, relation, &target, &target_is_place)) {
      // "Let's begin on the right": a side, not something to put things on.
      const std::string support = absl::AsciiStrToLower(target);
      if (support == "right" || support == "left" || support == "right side" ||
          support == "left side") {
        return false;
      }
      Cursor object_cursor(cursor);
      object_cursor.set_pos(subject.begin > 0 && Articles().count(cursor.At(subject.begin - 1).lower)
                                ? subject.begin - 1
                                : subject.begin);
      v1::ObjectFact fact;
      ReadObject(object_cursor, &fact);
      fact.mutable_span()->set_begin(cursor.SpanBegin(start));
      fact.mutable_span()->set_end(cursor.SpanEnd(cursor.pos()));
      std::string place;
      const size_t after = cursor.pos();
      if (!target_is_place && cursor.AcceptAny({"in", "inside", "at"}).size()) {
        std::optional<Phrase> where = ReadPlaceName(cursor);
        if (where) place = where->text;
        else cursor.set_pos(after);
      }
      if (!target_is_place && place.empty()) place = target_place_;
      AddObjectFacts({fact}, {}, relation, target, target_is_place, place);
      return true;
    }
    return false;
  }

  // "Room2 is 6 meters by 8 meters", "the lounge measures 3 by 6 m", "the
  // hall has about 30 square meters".
  bool Size(Cursor& cursor, const Phrase& subject) {
    cursor.AcceptAny({"has a floor area of", "has an area of", "has a surface of",
                      "covers an area of", "has a floor space of", "is of",
                      "measures", "measure", "measuring", "has a size of", "have a size of",
                      "has dimensions of", "have dimensions of", "with dimensions of",
                      "dimensions are", "dimensions", "is", "are", "has", "have", "covers",
                      "of"});
    cursor.AcceptAny({"big", "large", "small", "quite big", "quite small", "quite large"});
    cursor.SkipPunctuation();
    cursor.AcceptAny({"a", "an"});
    bool approximate = !cursor.AcceptAny({"about", "around", "roughly", "approximately",
                                          "nearly", "almost", "more or less", "some"})
                            .empty();
    if (!cursor.Peek().is_number) return false;
    const double first = cursor.Peek().value;
    cursor.set_pos(cursor.pos() + 1);
    static const std::initializer_list<absl::string_view> kUnits = {
        "meters", "metres", "meter", "metre", "m", "meters long", "metres long"};
    static const std::initializer_list<absl::string_view> kSquare = {
        "square meters", "square metres", "square meter", "square metre", "sq m", "m2",
        "sqm", "meters squared", "metres squared"};
    v1::HumanPlace* place = nullptr;
    if (!cursor.AcceptAny(kSquare).empty()) {
      place = Place(subject.text, subject.begin, subject.end, cursor);
      place->set_has_size(true);
      place->set_area_m2(first);
    } else {
      cursor.AcceptAny(kUnits);
      // "4 metres long and 5 metres wide", "3 metres in width and 6 in
      // length".
      if (cursor.AcceptAny({"long", "wide", "deep", "across", "in width", "in length"}).size()) {
        cursor.SkipPunctuation();
        cursor.AcceptAny({"and", "by", "x"});
        if (!cursor.Peek().is_number) return false;
        const double second = cursor.Peek().value;
        cursor.set_pos(cursor.pos() + 1);
        cursor.AcceptAny(kUnits);
        if (cursor.AcceptAny({"wide", "long", "deep", "across", "in width", "in length"})
                .empty()) {
          return false;
        }
        place = Place(subject.text, subject.begin, subject.end, cursor);
        place->set_has_size(true);
        place->set_width_m(first);
        place->set_length_m(second);
        place->set_area_m2(first * second);
        place->set_size_approximate(approximate);
        described_ = true;
        return true;
      }
      // "5 metres on each side", "5 m square": a square room.
      const bool square = cursor.AcceptAny({"on each side", "on every side", "each side",
                                            "on a side", "square"})
                              .size();
      if (!square && cursor.AcceptAny({"by", "x", "times", "*", "for", "per"}).empty()) {
        return false;
      }
      if (!square && !cursor.Peek().is_number) return false;
      const double second = square ? first : cursor.Peek().value;
      if (!square) cursor.set_pos(cursor.pos() + 1);
      cursor.AcceptAny(kUnits);
      place = Place(subject.text, subject.begin, subject.end, cursor);
      place->set_has_size(true);
      place->set_width_m(first);
      place->set_length_m(second);
      place->set_area_m2(first * second);
    }
    cursor.AcceptAny({"room", "office", "space", "area"});
    cursor.AcceptAny({"in size", "big", "large", "wide", "in area", "approximately", "or so",
                      "give or take", "more or less", "or thereabouts", "roughly"});
    place->set_size_approximate(approximate);
    described_ = true;
    return true;
  }

  bool Connection(Cursor& cursor, const Phrase& subject) {
    cursor.AcceptAny({"directly", "just", "immediately", "straight"});
    const std::string relation = cursor.AcceptAny(
        {"next to", "beside", "adjacent to", "near to", "near", "close to", "opposite to",
         "opposite", "across from", "connected to", "connects to", "connects with",
         "linked to", "leads to", "leads into", "opens to", "opens onto", "opens into",
         "at the end of", "between", "right next to", "just next to", "behind", "in front of",
         "joined to", "adjoining"});
    if (relation.empty()) return false;
    // Objects next to things are object facts, not the floor's layout.
    if (!IsPlaceLike(subject.text) && place_index_.count(NameKey(subject.text)) == 0) return false;
    std::optional<Phrase> other;
    if (cursor.AcceptAny({"it", "that one", "that room"}).size()) {
      // "Room 204, also known as John's office, is across from it": the
      // place named before the subject.
      const int subject_index = FindPlace(subject.text);
      const int it = ItBesides(subject_index);
      if (it < 0 || it == subject_index) return false;
      other = Phrase();
      other->text = result_.description().places(it).name();
      other->begin = subject.begin;
      other->end = subject.end;
    } else {
      other = ReadPlaceName(cursor);
    }
    if (!other || !(IsPlaceLike(other->text) || place_index_.count(NameKey(other->text)))) {
      return false;
    }
    // "Room E is opposite the server room on the right".
    Direction side;
    if (ReadDirection(cursor, &side) &&
        (side == v1::DIRECTION_LEFT || side == v1::DIRECTION_RIGHT)) {
      v1::HumanPlace* place = Place(subject.text, subject.begin, subject.end, cursor);
      if (place->direction() == v1::DIRECTION_UNSPECIFIED) SetDirection(place, side, 0);
      last_side_ = side;
    }
    AddConnection(subject.text, other->text, ConnectionWord(relation), subject.begin, other->end,
                  cursor);
    std::string second;
    if (relation == "between" && cursor.Accept("and")) {
      std::optional<Phrase> third = ReadPlaceName(cursor);
      if (third) {
        AddConnection(subject.text, third->text, "next to", subject.begin, third->end, cursor);
        second = third->text;
      }
    }
    NoteRelative(subject.text, other->text, second, relation);
    return true;
  }

  // --- Wrapping up ----------------------------------------------------------

  // Applies what was said beside names and relative to other places where
  // nothing else gave a place its side or position.
  void ResolvePending() {
    auto* places = result_.mutable_description()->mutable_places();
    for (const PendingPosition& said : pending_positions_) {
      const int index = FindPlace(said.name);
      if (index < 0) continue;
      v1::HumanPlace* place = places->Mutable(index);
      if (place->direction() == v1::DIRECTION_UNSPECIFIED ||
          (place->direction() == said.side && place->order() == 0)) {
        SetDirection(place, said.side, said.order);
      }
    }
    const auto sided = [](const v1::HumanPlace& place) {
      return place.direction() == v1::DIRECTION_LEFT || place.direction() == v1::DIRECTION_RIGHT;
    };
    // A chain ("beyond A is B; beyond B is C") takes one pass per link;
    // every change gives a place a side or an order, so the passes end. The
    // cap bounds hostile texts (a chain of thousands told backwards); a side
    // of a corridor has far fewer doors.
    constexpr int kMaxPasses = 64;
    bool changed = true;
    for (int pass = 0; changed && pass < kMaxPasses; ++pass) {
      changed = false;
      for (const PendingRelation& relation : pending_relations_) {
        const int subject = FindPlace(relation.subject);
        const int reference = FindPlace(relation.reference);
        const int second = relation.second.empty() ? -1 : FindPlace(relation.second);
        if (subject < 0 || reference < 0 || subject == reference || subject == second) continue;
        v1::HumanPlace* place = places->Mutable(subject);
        // A place said to be in front of or behind the robot keeps that.
        const auto stated_elsewhere = [&](const v1::HumanPlace& p) {
          return p.direction() != v1::DIRECTION_UNSPECIFIED && !sided(p);
        };
        if (stated_elsewhere(*place) || stated_elsewhere(places->Get(reference))) continue;
        if (sided(*place) && !sided(places->Get(reference)) &&
            relation.relative != Relative::kBetween) {
          // Read the other way: "the archive, on the right, is after the
          // bathroom" puts the bathroom on the right too, one door nearer.
          const int at = place->order();
          int order = 0;
          Direction side = place->direction();
          if (relation.relative == Relative::kAfter) order = at > 1 || at < 0 ? at - 1 : 0;
          if (relation.relative == Relative::kBefore) order = at > 0 || at < -1 ? at + 1 : 0;
          if (relation.relative == Relative::kOpposite) {
            side = side == v1::DIRECTION_LEFT ? v1::DIRECTION_RIGHT : v1::DIRECTION_LEFT;
          }
          SetDirection(places->Mutable(reference), side, order);
          changed = true;
          continue;
        }
        if (sided(*place) && place->order() != 0) continue;
        const v1::HumanPlace& near = places->Get(reference);
        const v1::HumanPlace* far = second >= 0 ? &places->Get(second) : nullptr;
        Direction side = v1::DIRECTION_UNSPECIFIED;
        int order = 0;
        switch (relation.relative) {
          case Relative::kAfter:
            if (!sided(near)) continue;
            side = near.direction();
            order = near.order() > 0 ? near.order() + 1 : near.order() < -1 ? near.order() + 1 : 0;
            break;
          case Relative::kBefore:
            if (!sided(near)) continue;
            side = near.direction();
            order = near.order() > 1 ? near.order() - 1 : near.order() < 0 ? near.order() - 1 : 0;
            break;
          case Relative::kOpposite:
            if (!sided(near) || sided(*place)) continue;
            side = near.direction() == v1::DIRECTION_LEFT ? v1::DIRECTION_RIGHT
                                                           : v1::DIRECTION_LEFT;
            break;
          case Relative::kBetween: {
            // Between the second and the fourth is the third; between the
            // last and an unplaced one, the one before the last.
            std::vector<int> nearer, from_end;
            for (const v1::HumanPlace* end : {&near, far}) {
              if (end == nullptr || !sided(*end)) continue;
              if (side != v1::DIRECTION_UNSPECIFIED && end->direction() != side) continue;
              side = end->direction();
              if (end->order() > 0) nearer.push_back(end->order());
              if (end->order() < 0) from_end.push_back(end->order());
            }
            if (side == v1::DIRECTION_UNSPECIFIED) continue;
            if (!nearer.empty()) order = *std::min_element(nearer.begin(), nearer.end()) + 1;
            else if (!from_end.empty()) order = *std::max_element(from_end.begin(), from_end.end()) - 1;
            break;
          }
        }
        if (sided(*place) && (place->direction() != side || order == 0)) continue;
        SetDirection(place, side, order);
        changed = true;
      }
      // "B is between A and C", A first and B second: C is third.
      for (const PendingRelation& relation : pending_relations_) {
        if (relation.relative != Relative::kBetween) continue;
        const int middle = FindPlace(relation.subject);
        int ends[2] = {FindPlace(relation.reference), FindPlace(relation.second)};
        if (middle < 0 || ends[0] < 0 || ends[1] < 0) continue;
        const v1::HumanPlace& between = places->Get(middle);
        if (!sided(between) || between.order() <= 0) continue;
        for (int i = 0; i < 2; ++i) {
          const v1::HumanPlace& known = places->Get(ends[i]);
          v1::HumanPlace* other = places->Mutable(ends[1 - i]);
          if (known.direction() != between.direction() || known.order() <= 0 ||
              other->direction() != v1::DIRECTION_UNSPECIFIED) {
            continue;
          }
          const int order = 2 * between.order() - known.order();
          if (order > 0) {
            SetDirection(other, between.direction(), order);
            changed = true;
          }
        }
      }
    }
  }

  void Finish() {
    ResolvePending();
    // "You are in X" among other facts about places anchors the description;
    // alone, it names the robot's place.
    if (described_) {
      for (const RobotStatement& statement : robot_statements_) {
        v1::HumanPlace* place = Place(statement.name, 0, 0, Cursor(dummy_));
        place->mutable_span()->set_begin(statement.span.begin());
        place->mutable_span()->set_end(statement.span.end());
        place->set_robot_is_here(true);
        for (const std::string& alias : statement.aliases) AddAlias(place, alias);
        if (result_.description().robot_place().empty()) {
          result_.mutable_description()->set_robot_place(place->name());
        }
      }
    } else {
      for (const RobotStatement& statement : robot_statements_) {
        v1::Naming* naming = result_.add_namings();
        naming->set_name(statement.name);
        naming->set_kind(PlaceKind(statement.name));
        for (const std::string& alias : statement.aliases) naming->add_aliases(alias);
        *naming->mutable_span() = statement.span;
      }
    }
    if (!described_ && result_.description().places().empty() &&
        result_.description().connections().empty()) {
      result_.clear_description();
    }
  }

  absl::string_view text_;
  v1::ParseResult result_;
  std::map<std::string, int> place_index_;  // NameKey -> description place
  std::vector<RobotStatement> robot_statements_;
  bool described_ = false;
  bool question_ = false;
  Direction last_side_ = v1::DIRECTION_UNSPECIFIED;
  // The place "X is on your left" put on a side last, for "beyond it".
  v1::HumanPlace* last_placed_ = nullptr;
  // The place ReadTarget found in front of its object ("the kitchen shelf").
  std::string target_place_;
  // The place named last, for "it is also known as ...".
  int last_mentioned_ = -1;
  int previous_mentioned_ = -1;  // the one named before it
  int last_order_ = 0;
  // The last order given on each side, for lists that go on ("further down").
  std::map<int, int> last_order_on_;
  std::string object_place_;
  std::string last_object_;
  // Positions said beside a name ("X, the first room on your left"), and
  // places said only relative to others ("Y lies between X and Z"), applied
  // once the whole text is read: the other place may be placed later.
  struct PendingPosition {
    std::string name;
    Direction side;
    int order;
  };
  std::vector<PendingPosition> pending_positions_;
  enum class Relative { kAfter, kBefore, kOpposite, kBetween };
  struct PendingRelation {
    std::string subject;
    std::string reference;
    std::string second;  // kBetween only
    Relative relative;
  };
  std::vector<PendingRelation> pending_relations_;
  // In the sentence being read: the first word that says a side, and the
  // first "from the far end" (the sentence's size when none).
  size_t first_side_word_ = 0;
  size_t first_from_end_ = 0;
  const std::vector<Token> dummy_;
};

}  // namespace

std::string PlaceKind(absl::string_view name) {
  std::vector<std::string> words = absl::StrSplit(absl::AsciiStrToLower(name), ' ', absl::SkipEmpty());
  if (words.empty()) return "";
  if (words.size() == 1 && IsRoomCode(words[0])) return "room";
  // "room 204", "lab 3", "office 12": the word before the number.
  std::string last = words.back();
  if ((IsRoomCode(last) || std::isdigit(static_cast<unsigned char>(last[0])) || last.size() == 1) &&
      words.size() >= 2) {
    words.pop_back();
    last = words.back();
  }
  if (words.size() >= 2) {
    const std::string pair = words[words.size() - 2] + " " + last;
    if (PlacePhrases().count(pair)) return pair;
  }
  if (absl::StartsWith(last, "room") && last.size() > 4 &&
      std::isdigit(static_cast<unsigned char>(last[4]))) {
    return "room";  // "room3"
  }
  if (last == "hallway" || last == "hall") return last;
  if (PlaceWords().count(last)) return Singular(last) == "archive" ? "archive" : last;
  return "";
}

bool IsPlaceLike(absl::string_view name) {
  const std::string kind = PlaceKind(name);
  if (!kind.empty()) return true;
  std::vector<std::string> words = absl::StrSplit(name, ' ', absl::SkipEmpty());
  return words.size() == 1 && IsRoomCode(words[0]);
}

v1::ParseResult Parse(absl::string_view text) { return Parser(text).Run(); }

void ClearSpans(v1::ParseResult* result) {
  if (result->has_description()) {
    for (v1::HumanPlace& place : *result->mutable_description()->mutable_places()) {
      place.clear_span();
    }
  }
  for (v1::Naming& naming : *result->mutable_namings()) naming.clear_span();
  for (v1::VirtualPlaceStatement& v : *result->mutable_virtual_places()) v.clear_span();
  for (v1::GlassWallStatement& g : *result->mutable_glass_walls()) g.clear_span();
  for (v1::ObjectFact& o : *result->mutable_objects()) o.clear_span();
  for (v1::Question& q : *result->mutable_questions()) q.clear_span();
  for (v1::Mission& m : *result->mutable_missions()) m.clear_span();
  for (v1::Confirmation& c : *result->mutable_confirmations()) c.clear_span();
  for (v1::NotUnderstood& n : *result->mutable_not_understood()) n.clear_span();
}

}  // namespace hyselam::language
