#include "server/language/chunker.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <set>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_replace.h"
#include "absl/strings/str_split.h"
#include "server/common/text.h"
#include "server/language/name_likelihood.h"

namespace hyselam::language {
namespace {

using WC = WordClass;

// Classes that a name never runs through (a capitalised word of a softer
// class can be part of a name: "the Walking Lab").
bool IsStructural(ClassSet c) {
  for (WC w : {WC::kDet, WC::kSide, WC::kCopula, WC::kExist, WC::kAlias, WC::kAliasOf, WC::kCalled,
               WC::kSequence, WC::kRelation, WC::kHere, WC::kThisPlace, WC::kConj,
               WC::kQuestion, WC::kNegation, WC::kPronoun, WC::kOpposite, WC::kBetween,
               WC::kAfter, WC::kBefore, WC::kNextTo, WC::kEndOf, WC::kPossessive,
               WC::kOrdinal, WC::kLast, WC::kBeforeLast, WC::kFarEnd, WC::kNearEnd,
               WC::kNumberWord, WC::kYes, WC::kNo}) {
    if (c.Has(w)) return true;
  }
  return false;
}

// "Dr.", "Prof", "Mrs": a person's title.
bool IsTitle(absl::string_view lower) {
  static const std::set<std::string> kTitles = {
      "dr", "dr.", "doctor", "prof", "prof.", "professor", "mr", "mr.", "mrs", "mrs.", "ms",
      "ms.", "miss", "mme", "mme.", "madame", "herr", "frau", "sister", "dame", "sir", "engr",
      "engr.", "eng.", "rev", "rev.", "reverend", "fr.", "father", "brother", "br.", "capt",
      "capt.", "captain", "maj.", "major", "sgt.", "nurse", "matron", "coach", "dean", "chef",
      "lady", "lord", "judge", "mx", "mx.", "señor", "señora", "sra.", "senhor", "senhora", "insp.",
      "inspector", "pastor", "imam", "rabbi"};
  return kTitles.count(std::string(lower)) > 0;
}

// Words after which a single letter or a number belongs to the name ("room
// B", "lab 3").
bool TakesCode(absl::string_view lower) {
  static const std::set<std::string> kHeads = {
      "room", "lab", "office", "block", "wing", "building", "section", "zone", "area", "level",
      "floor", "unit", "suite", "ward", "bay", "studio", "class", "classroom", "cell", "box",
      "dock", "pod", "gate", "hall", "sector", "bldg", "laboratory", "booth", "station",
      "kitchen", "toilet", "bathroom", "storage", "store", "meeting", "conference", "lecture",
      "seminar", "workshop", "space", "cubicle", "desk", "bench", "locker", "apartment", "flat",
      "corridor", "hallway", "wc", "stair", "stairs", "staircase", "elevator", "lift", "door",
      "number", "no.", "nr", "#", "bedroom", "pantry", "library", "lounge", "garage", "studio",
      "theatre", "theater", "auditorium", "court", "pitch", "gym", "depot", "vault", "chamber",
      "quarters", "cabin", "shed", "hub", "lair", "den"};
  return kHeads.count(std::string(lower)) > 0;
}

std::string UpperCode(std::string word) {
  for (char& c : word) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return word;
}

}  // namespace

bool IsRoomCode(absl::string_view word) {
  if (word.size() >= 3) {
    // "1st", "2nd": positions, not codes.
    const std::string suffix = absl::AsciiStrToLower(word.substr(word.size() - 2));
    bool digits = true;
    for (char c : word.substr(0, word.size() - 2)) {
      digits &= std::isdigit(static_cast<unsigned char>(c)) != 0;
    }
    if (digits && (suffix == "st" || suffix == "nd" || suffix == "rd" || suffix == "th")) {
      return false;
    }
  }
  int letters = 0, digits = 0, others = 0;
  for (char c : word) {
    if (std::isalpha(static_cast<unsigned char>(c))) ++letters;
    else if (std::isdigit(static_cast<unsigned char>(c))) ++digits;
    else if (c == '-' || c == '.') continue;
    else ++others;
  }
  return others == 0 && digits > 0 && letters <= 2 &&
         (letters > 0 || word.find_first_of("-.") != absl::string_view::npos);
}

std::string KindOfName(absl::string_view name) {
  std::vector<std::string> words = absl::StrSplit(ToLower(name), ' ', absl::SkipEmpty());
  if (words.empty()) return "";
  const Lexicon& lexicon = Lexicon::Get();
  // "the office of Mme Lefèvre", "office from Dr. Hahn": the kind is before.
  for (size_t w = 1; w + 1 < words.size(); ++w) {
    if (words[w] != "of" && words[w] != "from") continue;
    const std::string before = absl::StrJoin(words.begin(), words.begin() + w, " ");
    const std::string kind = KindOfName(before);
    if (!kind.empty()) return kind;
    break;
  }
  // A number or code after a place word: "lab 3" is a lab, "room 1.42" a
  // room.
  // Or said in words: "bedroom two", "room one point oh seven".
  static const auto* kSpelled = new std::set<std::string>{
      "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten", "eleven",
      "twelve", "oh", "zero", "point", "twenty", "thirty", "forty", "fifty", "hundred"};
  while (words.size() > 1 && (IsRoomCode(words.back()) || kSpelled->count(words.back()) ||
                              std::all_of(words.back().begin(), words.back().end(),
                                          [](char c) { return std::isdigit(c) || c == '.'; }) ||
                              words.back().size() == 1)) {
    words.pop_back();
  }
  if (words.size() == 1 && IsRoomCode(words[0])) return "room";
  const std::string last = words.back();
  // "room3"
  if (absl::StartsWith(last, "room") && last.size() > 4 &&
      std::isdigit(static_cast<unsigned char>(last[4]))) {
    return "room";
  }
  if (words.size() >= 2) {
    const std::string two = words[words.size() - 2] + " " + last;
    if (lexicon.Is(two, WC::kPlaceHead)) return two;
  }
  if (lexicon.Is(last, WC::kCorridor)) {
    // "main hallway" is a hallway.
    return last == "hall" ? "hall" : last;
  }
  if (lexicon.Is(last, WC::kPlaceHead)) {
    if (last == "rooms") return "room";
    if (last == "offices") return "office";
    return last;
  }
  return "";
}

const char* ChunkKindName(ChunkKind kind) {
  switch (kind) {
    case ChunkKind::kName: return "NAME";
    case ChunkKind::kSide: return "SIDE";
    case ChunkKind::kPosition: return "POS";
    case ChunkKind::kSize: return "SIZE";
    case ChunkKind::kCount: return "COUNT";
    case ChunkKind::kSequence: return "SEQ";
    case ChunkKind::kCopula: return "IS";
    case ChunkKind::kExist: return "EXIST";
    case ChunkKind::kAlias: return "ALIAS";
    case ChunkKind::kCalled: return "CALLED";
    case ChunkKind::kHere: return "HERE";
    case ChunkKind::kThisPlace: return "THIS";
    case ChunkKind::kLabel: return "LABEL";
    case ChunkKind::kRelation: return "REL";
    case ChunkKind::kOpposite: return "OPPOSITE";
    case ChunkKind::kBetween: return "BETWEEN";
    case ChunkKind::kAfter: return "AFTER";
    case ChunkKind::kBefore: return "BEFORE";
    case ChunkKind::kNextTo: return "NEXTTO";
    case ChunkKind::kEndOf: return "ENDOF";
    case ChunkKind::kFarEnd: return "FAREND";
    case ChunkKind::kNearEnd: return "NEAREND";
    case ChunkKind::kParity: return "PARITY";
    case ChunkKind::kQuestion: return "Q";
    case ChunkKind::kImperative: return "DO";
    case ChunkKind::kLook: return "LOOK";
    case ChunkKind::kYes: return "YES";
    case ChunkKind::kNo: return "NO";
    case ChunkKind::kPronoun: return "PRON";
    case ChunkKind::kConj: return "CONJ";
    case ChunkKind::kNegation: return "NOT";
    case ChunkKind::kVerb: return "VERB";
    case ChunkKind::kPunct: return "P";
    case ChunkKind::kOther: return "OTHER";
  }
  return "?";
}

std::string DebugString(const std::vector<Chunk>& chunks) {
  std::vector<std::string> parts;
  for (const Chunk& c : chunks) {
    std::string detail;
    switch (c.kind) {
      case ChunkKind::kName:
        detail = (c.indefinite ? "a " : "") + c.text + (c.generic ? "*" : "");
        break;
      case ChunkKind::kSide:
        detail = c.side == Side::kLeft    ? "left"
                 : c.side == Side::kRight ? "right"
                 : c.side == Side::kFront ? "front"
                 : c.side == Side::kBehind ? "behind"
                 : c.value;  // "same", "other"
        break;
      case ChunkKind::kPosition:
        detail = c.middle ? "middle" : absl::StrCat(c.position, c.door_number ? "#" : "",
                                                    c.item_marker ? "." : "");
        break;
      case ChunkKind::kSize: detail = absl::StrCat(c.width, "x", c.length, "=", c.area); break;
      case ChunkKind::kCount: detail = absl::StrCat(c.count); break;
      case ChunkKind::kPunct: detail = SV(c.lower) == "\n" ? "\\n" : c.lower; break;
      default: detail = c.lower; break;
    }
    parts.push_back(absl::StrCat(ChunkKindName(c.kind), "(", detail, ")"));
  }
  return absl::StrJoin(parts, " ");
}

namespace {

class Chunker {
 public:
  Chunker(absl::string_view text, const std::vector<Token>& tokens)
      : text_(text), tokens_(tokens), lexicon_(Lexicon::Get()) {
    for (const Token& t : tokens_) words_.push_back(t.lower);
    // Each token's longest phrase and its own classes, looked up once.
    matches_.resize(tokens_.size());
    single_.resize(tokens_.size());
    size_t run_end = 0;
    for (size_t k = 0; k < tokens_.size(); ++k) {
      if (tokens_[k].punct != Punct::kNone) continue;
      if (run_end <= k) {
        run_end = k;
        while (run_end < tokens_.size() && tokens_[run_end].punct == Punct::kNone) ++run_end;
      }
      // A phrase does not run over punctuation.
      matches_[k] = lexicon_.Longest(words_, k, run_end);
      single_[k] = lexicon_.ClassesOf(tokens_[k].lower);
    }
    MatchOverFillers();
    MarkItemMarkers();
    // Lines written in capitals, once per line.
    caps_line_.assign(tokens_.size(), false);
    for (size_t a = 0; a < tokens_.size();) {
      size_t b = a;
      int upper = 0, lower = 0;
      while (b < tokens_.size() && tokens_[b].punct != Punct::kNewline) {
        for (char ch : tokens_[b].text) {
          if (std::isupper(static_cast<unsigned char>(ch))) ++upper;
          if (std::islower(static_cast<unsigned char>(ch))) ++lower;
        }
        ++b;
      }
      for (size_t k = a; k < b; ++k) caps_line_[k] = upper > 3 && lower == 0;
      a = b + 1;
    }
    StopPhrasesAtCapitalisedNames();
    OpenWordsOfCapitalisedNames();
  }

  std::vector<Chunk> Run() {
    chunks_.reserve(tokens_.size());
    size_t i = 0;
    while (i < tokens_.size()) {
      const size_t used = Step(i);
      i += std::max<size_t>(used, 1);
    }
    SplitSideKeys();
    SideHeadingsOfRelations();
    JoinOrdinalNames();
    JoinOrdinalsInsideNames();
    JoinOrdinalAndLast();
    DropCompassNames();
    JoinKindWithOwner();
    JoinOwnersWithAnd();
    MarkAsTheyCallIt();
    JoinWhoCallsIt();
    DropDoorLabels();
    DropWhereRemarks();
    DropListItemRemarks();
    DropAppositiveDescriptions();
    DropDeniedNames();
    ContainsWithoutSubject();
    DropReasons();
    DropPeople();
    DropWhoCallsItBy();
    return std::move(chunks_);
  }

 private:
  // "LEFT of the line of sight:", "To the right of the corridor:": a
  // line that opens with a side's relation and ends in a colon heads the
  // side's list; what the side is taken from is no place.
  void SideHeadingsOfRelations() {
    for (size_t i = 0; i < chunks_.size(); ++i) {
      Chunk& c = chunks_[i];
      if (c.kind != ChunkKind::kRelation) continue;
      const absl::string_view words = absl::StripPrefix(absl::StripPrefix(c.lower, "to "), "the ");
      Side side = Side::kNone;
      if (words == "left of") side = Side::kLeft;
      if (words == "right of") side = Side::kRight;
      if (side == Side::kNone) continue;
      const bool line_start = i == 0 || (chunks_[i - 1].kind == ChunkKind::kPunct &&
                                         (chunks_[i - 1].punct == Punct::kNewline ||
                                          chunks_[i - 1].punct == Punct::kBullet));
      if (!line_start) continue;
      size_t end = i + 1;
      while (end < chunks_.size() && end < i + 8 &&
             !(chunks_[end].kind == ChunkKind::kPunct &&
               (chunks_[end].punct == Punct::kNewline || chunks_[end].punct == Punct::kColon ||
                chunks_[end].punct == Punct::kPeriod))) {
        ++end;
      }
      if (end >= chunks_.size() || chunks_[end].punct != Punct::kColon) continue;
      if (end + 1 < chunks_.size() && !(chunks_[end + 1].kind == ChunkKind::kPunct &&
                                         chunks_[end + 1].punct == Punct::kNewline)) {
        continue;
      }
      c.kind = ChunkKind::kSide;
      c.side = side;
      for (size_t k = i + 1; k < end; ++k) chunks_[k].kind = ChunkKind::kOther;
    }
  }

  // Whether a chunk of kind `a` is followed by one of kind `b` somewhere.
  bool PairExists(ChunkKind a, ChunkKind b) const {
    for (size_t i = 0; i + 1 < chunks_.size(); ++i) {
      if (chunks_[i].kind == a && chunks_[i + 1].kind == b) return true;
    }
    return false;
  }

  // "(4) Left room 1: Electrical Riser ER-6.", "Right door 2: the lab":
  // a side, a room word and a number before a colon and a name are a key
  // (the side and the position), not a name.
  void SplitSideKeys() {
    auto is_key = [&](size_t i) {
      const Chunk& c = chunks_[i];
      const size_t a = static_cast<size_t>(c.first);
      return c.kind == ChunkKind::kName && !c.quoted && c.last - c.first == 3 &&
             i + 2 < chunks_.size() && chunks_[i + 1].kind == ChunkKind::kPunct &&
             chunks_[i + 1].punct == Punct::kColon && chunks_[i + 2].kind == ChunkKind::kName &&
             (SV(Lower(a)) == "left" || SV(Lower(a)) == "right") &&
             (SV(Lower(a + 1)) == "room" || SV(Lower(a + 1)) == "door") &&
             tokens_[a + 2].is_number && tokens_[a + 2].value >= 1 &&
             tokens_[a + 2].value <= 50 &&
             tokens_[a + 2].value == std::floor(tokens_[a + 2].value);
    };
    // (Most texts have no such key: the chunks stay where they are.)
    size_t first_key = 0;
    while (first_key < chunks_.size() && !is_key(first_key)) ++first_key;
    if (first_key == chunks_.size()) return;
    std::vector<Chunk> out;
    out.reserve(chunks_.size() + 1);
    for (size_t i = 0; i < chunks_.size(); ++i) {
      const size_t a = static_cast<size_t>(chunks_[i].first);
      const bool key = i >= first_key && is_key(i);
      if (!key) {
        out.push_back(std::move(chunks_[i]));
        continue;
      }
      Chunk side = Make(ChunkKind::kSide, a, a + 1);
      side.side = SV(Lower(a)) == "left" ? Side::kLeft : Side::kRight;
      Chunk position = Make(ChunkKind::kPosition, a + 1, a + 3);
      position.position = static_cast<int>(tokens_[a + 2].value);
      out.push_back(std::move(side));
      out.push_back(std::move(position));
    }
    chunks_ = std::move(out);
  }

  // "then the second kitchen", "the second reading room is on the left":
  // an ordinal before a place word that the rest of the clause does not
  // make a position ("the second office on the left is Dr. Lee's", "the
  // second kitchen is the tea hatch") is part of the name.
  void JoinOrdinalNames() {
    // Only a position before a name can join it (most chunks stay).
    if (!PairExists(ChunkKind::kPosition, ChunkKind::kName)) return;
    std::vector<Chunk> out;
    out.reserve(chunks_.size());
    for (size_t i = 0; i < chunks_.size(); ++i) {
      // "3. Second archive": after a list's marker, a capitalised ordinal
      // starts the name (the marker says the position).
      const bool after_marker =
          i > 0 && i + 1 < chunks_.size() && chunks_[i - 1].kind == ChunkKind::kPosition &&
          chunks_[i - 1].item_marker && chunks_[i].kind == ChunkKind::kPosition &&
          !chunks_[i].door_number && !chunks_[i].item_marker &&
          chunks_[i].last - chunks_[i].first == 1 && tokens_[chunks_[i].first].capitalized &&
          chunks_[i + 1].kind == ChunkKind::kName && chunks_[i + 1].first == chunks_[i].last &&
          !chunks_[i + 1].has_article;
      if (after_marker || (i + 1 < chunks_.size() && OrdinalBeforeKind(i))) {
        const Chunk& ordinal = chunks_[i];
        const int first = ordinal.first + (SV(Lower(ordinal.first)) == "the" ? 1 : 0);
        out.push_back(WithOrdinalWord(ordinal, first, ordinal.lower, chunks_[i + 1]));
        ++i;
        continue;
      }
      out.push_back(std::move(chunks_[i]));
    }
    chunks_ = std::move(out);
  }
  // `name` with the words of `ordinal` from token `first` on in front of
  // it: "the second" + "kitchen" is "second kitchen" (with its article).
  Chunk WithOrdinalWord(const Chunk& ordinal, int first, absl::string_view ordinal_lower,
                        Chunk name) const {
    name.first = ordinal.first;
    name.begin = ordinal.begin;
    name.name_begin = tokens_[first].begin;
    name.has_article = name.has_article || first > ordinal.first;
    name.text = CollapseSpaces(text_.substr(name.name_begin, name.end - name.name_begin));
    name.lower = absl::StrCat(ordinal_lower, " ", name.lower);
    name.words += 1;
    return name;
  }

  // "Fourth right, last one - the second dock office", "the vault of
  // second editions": an ordinal the clause has no use for, or one after
  // "of", is a word of the name that follows it.
  void JoinOrdinalsInsideNames() {
    auto ordinal_word = [&](int token) {
      return ClassesAt(static_cast<size_t>(token)).Has(WC::kOrdinal);
    };
    // Only a word of another kind before a name, or a name before "of", can
    // join (most chunks stay).
    if (!PairExists(ChunkKind::kOther, ChunkKind::kName) &&
        !PairExists(ChunkKind::kName, ChunkKind::kOther)) {
      return;
    }
    std::vector<Chunk> out;
    out.reserve(chunks_.size());
    for (size_t i = 0; i < chunks_.size(); ++i) {
      Chunk& c = chunks_[i];
      const bool spare_ordinal = c.kind == ChunkKind::kOther && i + 1 < chunks_.size() &&
                                 c.last - c.first >= 1 && ordinal_word(c.last - 1) &&
                                 chunks_[i + 1].kind == ChunkKind::kName &&
                                 chunks_[i + 1].first == c.last && !chunks_[i + 1].has_article &&
                                 !chunks_[i + 1].quoted && chunks_[i + 1].place_head &&
                                 !chunks_[i + 1].number && !chunks_[i + 1].code;
      if (spare_ordinal) {
        const int first = c.last - 1;
        Chunk name = WithOrdinalWord(c, first, Lower(first), chunks_[i + 1]);
        name.has_article = chunks_[i + 1].has_article || (first > c.first && SV(Lower(c.first)) == "the");
        out.push_back(std::move(name));
        ++i;
        continue;
      }
      const bool of_ordinal = c.kind == ChunkKind::kName && !c.quoted && i + 2 < chunks_.size() &&
                              chunks_[i + 1].kind == ChunkKind::kOther &&
                              SV(chunks_[i + 1].lower) == "of" && chunks_[i + 1].first == c.last &&
                              chunks_[i + 2].kind == ChunkKind::kName &&
                              chunks_[i + 2].first == chunks_[i + 1].last &&
                              ordinal_word(chunks_[i + 2].first);
      if (of_ordinal) {
        const Chunk& rest = chunks_[i + 2];
        c.last = rest.last;
        c.end = rest.end;
        c.text = CollapseSpaces(text_.substr(c.name_begin, c.end - c.name_begin));
        c.lower = absl::StrCat(c.lower, " of ", rest.lower);
        c.words += 1 + rest.words;
        out.push_back(std::move(c));
        i += 2;
        continue;
      }
      out.push_back(std::move(c));
    }
    chunks_ = std::move(out);
  }

  // "the third and last pair", "fifth and final": the third, which is
  // also the last.
  void JoinOrdinalAndLast() {
    auto joins = [&](size_t i) {
      return i + 2 < chunks_.size() && chunks_[i].kind == ChunkKind::kPosition &&
             chunks_[i].position > 0 && !chunks_[i].door_number && !chunks_[i].item_marker &&
             chunks_[i + 1].kind == ChunkKind::kConj && SV(chunks_[i + 1].lower) == "and" &&
             chunks_[i + 2].kind == ChunkKind::kPosition && chunks_[i + 2].position == -1;
    };
    size_t first = 0;
    while (first < chunks_.size() && !joins(first)) ++first;
    if (first == chunks_.size()) return;  // the common case: nothing to move
    std::vector<Chunk> out;
    out.reserve(chunks_.size());
    for (size_t i = 0; i < chunks_.size(); ++i) {
      if (joins(i)) {
        Chunk joined = chunks_[i];
        joined.last = chunks_[i + 2].last;
        joined.end = chunks_[i + 2].end;
        joined.lower = absl::StrCat(joined.lower, " and ", chunks_[i + 2].lower);
        if (joined.value.empty()) joined.value = chunks_[i + 2].value;  // "pair"
        out.push_back(std::move(joined));
        i += 2;
        continue;
      }
      out.push_back(std::move(chunks_[i]));
    }
    chunks_ = std::move(out);
  }

  // "Left (east) side", "facing south": a compass point alone names no
  // room here.
  void DropCompassNames() {
    auto is_compass = [](const Chunk& c) {
      if (c.kind != ChunkKind::kName || c.quoted || c.words != 1) return false;
      const std::string w = absl::AsciiStrToLower(c.text);
      return w == "north" || w == "south" || w == "east" || w == "west" || w == "northeast" ||
             w == "northwest" || w == "southeast" || w == "southwest" || w == "north-east" ||
             w == "north-west" || w == "south-east" || w == "south-west";
    };
    if (std::none_of(chunks_.begin(), chunks_.end(), is_compass)) return;
    std::vector<Chunk> out;
    out.reserve(chunks_.size());
    for (Chunk& c : chunks_) {
      const bool compass = is_compass(c);
      if (!compass) {
        out.push_back(std::move(c));
        continue;
      }
      // "Room 1 North", "Block C East": capitalised right after a name,
      // the compass word is the name's last word.
      if (!out.empty() && out.back().kind == ChunkKind::kName && !out.back().quoted &&
          out.back().last == c.first && tokens_[c.first].capitalized &&
          !tokens_[c.first].line_start) {
        Chunk& name = out.back();
        name.last = c.last;
        name.end = c.end;
        name.text = CollapseSpaces(text_.substr(name.name_begin, name.end - name.name_begin));
        name.lower = absl::StrCat(name.lower, " ", c.lower);
        name.words += 1;
        name.capitalized = true;
        continue;
      }
      c.kind = ChunkKind::kOther;
      out.push_back(std::move(c));
    }
    chunks_ = std::move(out);
  }

  // Remarks that run from an opening chunk to the next punctuation mark,
  // dropped unless a chunk in them tells a fact (`keeps`). `lone`: the
  // opening word is dropped even with nothing after it.
  template <typename Opens, typename Keeps>
  void DropRemarks(Opens opens, Keeps keeps, bool lone) {
    size_t first = 0;
    while (first < chunks_.size() && !opens(first)) ++first;
    if (first == chunks_.size()) return;  // the common case: nothing to move
    std::vector<Chunk> out;
    out.reserve(chunks_.size());
    for (size_t i = 0; i < chunks_.size(); ++i) {
      if (opens(i)) {
        size_t end = i;
        bool kept = false;
        while (end + 1 < chunks_.size() && chunks_[end + 1].kind != ChunkKind::kPunct) {
          ++end;
          kept |= keeps(chunks_[end]);
        }
        if (!kept && (lone || end > i)) {
          i = end;
          continue;
        }
      }
      out.push_back(std::move(chunks_[i]));
    }
    chunks_ = std::move(out);
  }

  // "aka the sweatbox because the aircon is dead", "the interview room when
  // HR borrow it": a reason or a time says nothing of the floor, unless
  // it places something ("because it is on your left").
  void DropReasons() {
    DropRemarks(
        [&](size_t i) {
          const Chunk& c = chunks_[i];
          if (i == 0 || c.kind != ChunkKind::kConj) return false;
          const absl::string_view w = c.lower;
          return w == "because" || w == "when" || w == "while" || w == "since" ||
                 w == "although" || w == "though" || w == "whereas" || w == "unless" ||
                 w == "whenever";
        },
        [](const Chunk& k) {
          return k.kind == ChunkKind::kSide || k.kind == ChunkKind::kPosition ||
                 k.kind == ChunkKind::kExist || k.kind == ChunkKind::kHere ||
                 k.kind == ChunkKind::kRelation || k.kind == ChunkKind::kSequence ||
                 k.kind == ChunkKind::kAlias || k.kind == ChunkKind::kCalled ||
                 k.kind == ChunkKind::kSize;
        },
        /*lone=*/false);
  }

  // "Nobody on this floor calls it Lambda Lab", "we never call it the
  // Cave": another name denied is none.
  void DropDeniedNames() {
    for (size_t i = 1; i + 1 < chunks_.size(); ++i) {
      if (chunks_[i].kind != ChunkKind::kAlias && chunks_[i].kind != ChunkKind::kCalled) continue;
      bool denied = false;
      for (size_t b = i; b-- > 0;) {
        const Chunk& k = chunks_[b];
        if (k.kind == ChunkKind::kPunct || k.kind == ChunkKind::kName) break;
        denied |= k.kind == ChunkKind::kNegation;
      }
      if (!denied || chunks_[i + 1].kind != ChunkKind::kName) continue;
      chunks_[i].kind = ChunkKind::kOther;
      chunks_[i + 1].kind = ChunkKind::kOther;
    }
  }

  // "Room 9B, the new interns' room.", "Ikoyi Hall, our big conference
  // room.": after a proper name and a comma, a room word in lower case
  // with words before it describes the room named, and names no other.
  void DropAppositiveDescriptions() {
    static const std::set<std::string> kGenericHeads = {"room", "space", "office", "area",
                                                        "one", "place", "spot"};
    for (size_t i = 0; i + 2 < chunks_.size(); ++i) {
      const Chunk& name = chunks_[i];
      const Chunk& comma = chunks_[i + 1];
      Chunk& description = chunks_[i + 2];
      if (name.kind != ChunkKind::kName || !(name.capitalized || name.code || name.quoted ||
                                             tokens_[name.first].capitalized)) {
        continue;
      }
      if (comma.kind != ChunkKind::kPunct || comma.punct != Punct::kComma) continue;
      // ("the Centre's flagship space": capitals in the owner only.)
      const bool lower_head = description.last >= 2 &&
                              !tokens_[description.last - 1].capitalized &&
                              !tokens_[description.last - 2].capitalized;
      if (description.kind != ChunkKind::kName || (description.capitalized && !lower_head) ||
          description.code || description.quoted ||
          !(description.owned || description.has_article) || description.words < 2 ||
          !kGenericHeads.count(description.head)) {
        continue;
      }
      // Not a list of such names: "Room 9B, the big room, the small room",
      // "the bilge, Lab 2, the map room, and the archive".
      auto comma_at = [&](size_t k) {
        return k < chunks_.size() && chunks_[k].kind == ChunkKind::kPunct &&
               chunks_[k].punct == Punct::kComma;
      };
      if ((i >= 1 && comma_at(i - 1)) || comma_at(i + 3) ||
          (i + 3 < chunks_.size() && (chunks_[i + 3].kind == ChunkKind::kConj ||
                                      chunks_[i + 3].kind == ChunkKind::kSequence))) {
        continue;
      }
      description.kind = ChunkKind::kOther;
    }
  }

  // "Houses the HR business partners.", "Contains the old servers.": a
  // verb of holding with no subject says what the room before holds, not
  // that another room is there (unless the sentence places it).
  void ContainsWithoutSubject() {
    for (size_t i = 0; i < chunks_.size(); ++i) {
      Chunk& c = chunks_[i];
      if (c.kind != ChunkKind::kExist) continue;
      const bool starts = i == 0 || (chunks_[i - 1].kind == ChunkKind::kPunct &&
                                     (chunks_[i - 1].punct == Punct::kPeriod ||
                                      chunks_[i - 1].punct == Punct::kNewline));
      if (!starts || !tokens_[c.first].capitalized) continue;
      const absl::string_view w = c.lower;
      if (w != "houses" && w != "contains" && w != "holds" && w != "hosts" && w != "has" &&
          w != "features" && w != "includes" && w != "is home to") {
        continue;
      }
      bool places = false;
      for (size_t k = i + 1; k < chunks_.size(); ++k) {
        if (chunks_[k].kind == ChunkKind::kPunct && (chunks_[k].punct == Punct::kPeriod ||
                                                     chunks_[k].punct == Punct::kNewline)) {
          break;
        }
        places |= chunks_[k].kind == ChunkKind::kSide || chunks_[k].kind == ChunkKind::kPosition;
      }
      if (!places) c.kind = ChunkKind::kVerb;
    }
  }

  // "- Position 1: People & Culture - reports to the COO.", "3. Room
  // 4.02 - podcast booth + green screen": on a list line, after its one
  // room and a dash, a remark to the sentence's end; its names are no
  // rooms unless it places something, names the room again or gives its
  // size ("- Lab 3 - also called the Den", "- Kitchen - 5 x 4").
  void DropListItemRemarks() {
    auto line_item = [&](size_t name) {
      for (size_t b = name; b-- > 0;) {
        const Chunk& c = chunks_[b];
        if (c.kind == ChunkKind::kPunct && c.punct == Punct::kNewline) return true;
        if (c.kind == ChunkKind::kPunct || c.kind == ChunkKind::kPosition) continue;
        return false;
      }
      return true;
    };
    std::vector<bool> drop(chunks_.size(), false);
    bool any = false;
    for (size_t i = 1; i + 1 < chunks_.size(); ++i) {
      const Chunk& dash = chunks_[i];
      if (dash.kind != ChunkKind::kPunct || dash.punct != Punct::kDash ||
          chunks_[i - 1].kind != ChunkKind::kName || !line_item(i - 1)) {
        continue;
      }
      // The line must start with a marker: a bullet, "1.", "Position 2:".
      size_t start = i - 1;
      while (start > 0 && !(chunks_[start - 1].kind == ChunkKind::kPunct &&
                            chunks_[start - 1].punct == Punct::kNewline)) {
        --start;
      }
      if (start == i - 1) continue;
      size_t end = i + 1;
      bool kept = false, words = false;
      for (; end < chunks_.size(); ++end) {
        const Chunk& k = chunks_[end];
        if (k.kind == ChunkKind::kPunct &&
            (k.punct == Punct::kPeriod || k.punct == Punct::kNewline ||
             k.punct == Punct::kSemicolon || k.punct == Punct::kDash)) {
          break;
        }
        kept |= k.kind == ChunkKind::kSide || k.kind == ChunkKind::kPosition ||
                k.kind == ChunkKind::kAlias || k.kind == ChunkKind::kCalled ||
                k.kind == ChunkKind::kSize || k.kind == ChunkKind::kRelation ||
                k.kind == ChunkKind::kHere || k.kind == ChunkKind::kSequence ||
                k.kind == ChunkKind::kExist;
        words |= k.kind != ChunkKind::kName && k.kind != ChunkKind::kPunct;
      }
      // "- Kitchen - the Den": a name alone may be another name.
      if (kept || (!words && end == i + 2)) continue;
      for (size_t k = i; k < end; ++k) drop[k] = true;
      any = true;
      i = end;
    }
    if (!any) return;
    std::vector<Chunk> out;
    out.reserve(chunks_.size());
    for (size_t i = 0; i < chunks_.size(); ++i) {
      if (!drop[i]) out.push_back(std::move(chunks_[i]));
    }
    chunks_ = std::move(out);
  }

  // "second the Orchard, where the plants lean toward the glass; third
  // ...": a remark on the place before, up to the next comma or stop.
  void DropWhereRemarks() {
    // "Turing is where the leadership team holds its planning session,
    // so ...": what happens there, up to the comma, unless it places a
    // thing ("is where the mop lives, on the hook").
    DropRemarks(
        [&](size_t i) {
          return i >= 1 && chunks_[i].kind == ChunkKind::kCopula &&
                 (SV(chunks_[i].lower) == "is where" || SV(chunks_[i].lower) == "was where") &&
                 chunks_[i - 1].kind == ChunkKind::kName;
        },
        [](const Chunk& k) {
          return k.kind == ChunkKind::kRelation || k.kind == ChunkKind::kSide ||
                 k.kind == ChunkKind::kPosition;
        },
        /*lone=*/true);
    DropRemarks(
        [&](size_t i) {
          return i > 1 && chunks_[i].kind != ChunkKind::kPunct && SV(chunks_[i].lower) == "where" &&
                 chunks_[i - 1].kind == ChunkKind::kPunct &&
                 chunks_[i - 1].punct == Punct::kComma && chunks_[i - 2].kind == ChunkKind::kName;
        },
        // "where you will find a bell on the desk" tells an object.
        [](const Chunk& k) {
          return k.kind == ChunkKind::kExist || k.kind == ChunkKind::kRelation ||
                 SV(k.lower) == "find" || SV(k.lower) == "keep" || SV(k.lower) == "keeps";
        },
        /*lone=*/true);
  }

  // "Door L-1: Plant Room 6A", "Door B - the lab": a door's label before
  // the name of the room behind it names no room; the list's order places
  // the room. (A door number, "Door 3:", is a position already.)
  // "WP1 - Hangar Bay", "WP2 - Battery Lab": codes of one prefix that open
  // list lines before a name are the list's labels (waypoints, asset tags),
  // not rooms. Returns the chunks that are such labels.
  std::vector<bool> ListLabels() const {
    std::vector<bool> label(chunks_.size(), false);
    std::map<std::string, std::vector<size_t>> by_prefix;
    for (size_t i = 0; i + 2 < chunks_.size(); ++i) {
      const Chunk& c = chunks_[i];
      if (c.kind != ChunkKind::kName || c.words != 1 || !c.code || c.has_article) continue;
      const bool line_start = i == 0 || (chunks_[i - 1].kind == ChunkKind::kPunct &&
                                         (chunks_[i - 1].punct == Punct::kNewline ||
                                          chunks_[i - 1].punct == Punct::kBullet));
      if (!line_start || chunks_[i + 1].kind != ChunkKind::kPunct ||
          !(chunks_[i + 1].punct == Punct::kColon || chunks_[i + 1].punct == Punct::kDash) ||
          chunks_[i + 2].kind != ChunkKind::kName) {
        continue;
      }
      size_t digits = 0;
      while (digits < c.lower.size() && !std::isdigit(static_cast<unsigned char>(c.lower[digits]))) {
        ++digits;
      }
      if (digits == 0 || digits == c.lower.size()) continue;
      std::string prefix = c.lower.substr(0, digits);
      while (!prefix.empty() && (prefix.back() == '-' || prefix.back() == '.')) prefix.pop_back();
      if (prefix.empty() || DoorCodeNumber(c.lower) > 0) continue;
      by_prefix[prefix].push_back(i);
    }
    for (const auto& [prefix, at] : by_prefix) {
      if (at.size() < 3) continue;  // a run of them, not one room's code
      for (size_t i : at) label[i] = true;
    }
    return label;
  }

  void DropDoorLabels() {
    // Every label here is a name two chunks before another name.
    bool any = false;
    for (size_t i = 0; i + 2 < chunks_.size() && !any; ++i) {
      any = chunks_[i].kind == ChunkKind::kName && chunks_[i + 2].kind == ChunkKind::kName;
    }
    if (!any) return;
    const std::vector<bool> list_label = ListLabels();
    std::vector<Chunk> out;
    out.reserve(chunks_.size());
    for (size_t i = 0; i < chunks_.size(); ++i) {
      const Chunk& c = chunks_[i];
      if (list_label[i]) {
        ++i;  // the label and its dash
        continue;
      }
      const bool label = c.kind == ChunkKind::kName && c.words == 2 && !c.has_article &&
                         (absl::StartsWith(c.lower, "door ") ||
                          absl::StartsWith(c.lower, "doorway ")) &&
                         i + 2 < chunks_.size() && chunks_[i + 1].kind == ChunkKind::kPunct &&
                         (chunks_[i + 1].punct == Punct::kColon ||
                          chunks_[i + 1].punct == Punct::kDash) &&
                         chunks_[i + 2].kind == ChunkKind::kName;
      if (label) {
        ++i;  // the label and its colon
        continue;
      }
      // "Right: 2 is Ines's office, 4 is the hatchery": a small number that
      // opens a clause naming a room is its door's number.
      if (c.kind == ChunkKind::kName && c.number && c.words == 1 && !c.has_article &&
          i + 2 < chunks_.size() && chunks_[i + 1].kind == ChunkKind::kCopula &&
          SV(chunks_[i + 1].lower) == "is" && chunks_[i + 2].kind == ChunkKind::kName &&
          (i == 0 || chunks_[i - 1].kind == ChunkKind::kPunct ||
           (chunks_[i - 1].kind == ChunkKind::kConj && SV(chunks_[i - 1].lower) == "and"))) {
        int number = 0;
        if (absl::SimpleAtoi(c.text, &number) && number >= 1 && number <= 9) {
          out.push_back(DoorNumber(c, number));
          continue;
        }
      }
      // "D3 - the lab", "Dr4: ...": a door's number, as plans write it.
      if (c.kind == ChunkKind::kName && c.words == 1 && c.code && !c.has_article &&
          i + 2 < chunks_.size() && chunks_[i + 1].kind == ChunkKind::kPunct &&
          (chunks_[i + 1].punct == Punct::kColon || chunks_[i + 1].punct == Punct::kDash) &&
          chunks_[i + 2].kind == ChunkKind::kName) {
        const int number = DoorCodeNumber(c.lower);
        if (number > 0) {
          out.push_back(DoorNumber(c, number));
          ++i;
          continue;
        }
      }
      out.push_back(std::move(chunks_[i]));
    }
    chunks_ = std::move(out);
  }

  // A name chunk read as the number of its door.
  static Chunk DoorNumber(const Chunk& name, int number) {
    Chunk door = name;
    door.kind = ChunkKind::kPosition;
    door.position = number;
    door.door_number = true;
    return door;
  }

  // "d3", "dr12", "d-4": the number of a door label, or 0.
  static int DoorCodeNumber(absl::string_view code) {
    for (absl::string_view prefix : {"door-", "dr-", "dr", "d-", "d"}) {
      if (!absl::StartsWith(code, prefix)) continue;
      absl::string_view digits = code.substr(prefix.size());
      int n = 0;
      if (digits.size() <= 2 && absl::SimpleAtoi(digits, &n) && n >= 1) return n;
      return 0;
    }
    return 0;
  }

  // "the second office on the left is Dr. Lee's (office)": the kind after
  // an ordinal says what the position holds, no name of its own; an owner
  // with nothing after ("is the bursar's") owns a place of that kind.
  // "Gwen and Tom's Office": two owners of one room, read as "Gwen and"
  // and "Tom's Office".
  void JoinOwnersWithAnd() {
    for (size_t i = 0; i + 1 < chunks_.size(); ++i) {
      Chunk& first = chunks_[i];
      const Chunk& second = chunks_[i + 1];
      if (first.kind != ChunkKind::kName || second.kind != ChunkKind::kName ||
          !absl::EndsWith(first.lower, " and") || first.end > second.begin ||
          !absl::StrContains(second.lower, "'s ")) {
        continue;
      }
      first.last = second.last;
      first.end = second.end;
      first.text = CollapseSpaces(text_.substr(first.name_begin, first.end - first.name_begin));
      first.lower = absl::AsciiStrToLower(first.text);
      first.words += second.words;
      first.place_head = second.place_head;
      first.head = second.head;
      first.kind_word = second.kind_word;
      first.capitalized = first.capitalized || second.capitalized;
      chunks_.erase(chunks_.begin() + static_cast<std::ptrdiff_t>(i) + 1);
    }
  }

  void JoinKindWithOwner() {
    for (size_t i = 0; i + 1 < chunks_.size(); ++i) {
      if (chunks_[i].kind != ChunkKind::kPosition || chunks_[i].door_number) continue;
      Chunk& kind = chunks_[i + 1];
      if (kind.kind != ChunkKind::kName || kind.first != chunks_[i].last || kind.words != 1 ||
          kind.has_article || !kind.place_head || kind.code || kind.capitalized) {
        continue;
      }
      size_t k = i + 2;
      if (k < chunks_.size() && chunks_[k].kind == ChunkKind::kSide) ++k;
      if (k + 1 >= chunks_.size() || chunks_[k].kind != ChunkKind::kCopula ||
          chunks_[k + 1].kind != ChunkKind::kName) {
        continue;
      }
      Chunk& owner = chunks_[k + 1];
      const bool owner_only = k + 2 < chunks_.size() && chunks_[k + 2].kind == ChunkKind::kCopula &&
                              SV(chunks_[k + 2].lower) == "'s" &&
                              (k + 3 == chunks_.size() || chunks_[k + 3].kind == ChunkKind::kPunct);
      if (owner_only) {
        // "is the bursar's" is "is the bursar's office".
        owner.text = absl::StrCat(owner.text, "'s ", kind.text);
        owner.lower = absl::StrCat(owner.lower, " 's ", kind.lower);
        owner.end = chunks_[k + 2].end;
        owner.last = chunks_[k + 2].last;
        owner.head = kind.head;
        owner.kind_word = kind.kind_word;
        owner.place_head = true;
        chunks_[k + 2].kind = ChunkKind::kOther;
      }
      // The kind joins the position: "the second office".
      chunks_[i].last = kind.last;
      chunks_[i].end = kind.end;
      chunks_[i].lower = absl::StrCat(chunks_[i].lower, " ", kind.lower);
      chunks_.erase(chunks_.begin() + static_cast<long>(i) + 1);
    }
  }

  // "the bullpen, or the pit as the regulars call it", "the morning room,
  // or the breakfast parlour, as the owners so charmingly called it": the
  // name before "as ... call it" is another name of the one before.
  void MarkAsTheyCallIt() {
    for (size_t i = 2; i + 1 < chunks_.size(); ++i) {
      if (chunks_[i].kind != ChunkKind::kConj || SV(chunks_[i].lower) != "as") continue;
      size_t name = i - 1;
      if (chunks_[name].kind == ChunkKind::kPunct && chunks_[name].punct == Punct::kComma) --name;
      if (name < 1 || chunks_[name].kind != ChunkKind::kName) continue;
      // Who calls it, and how ("the owners so charmingly"), up to the verb.
      size_t call = i + 1;
      while (call < chunks_.size() && call <= i + 3 &&
             (chunks_[call].kind == ChunkKind::kName || chunks_[call].kind == ChunkKind::kConj ||
              chunks_[call].kind == ChunkKind::kOther)) {
        ++call;
      }
      if (call >= chunks_.size() ||
          (chunks_[call].kind != ChunkKind::kAlias && chunks_[call].kind != ChunkKind::kCalled)) {
        continue;
      }
      if (!absl::StrContains(chunks_[call].lower, "call") &&
          !absl::StrContains(chunks_[call].lower, "know")) {
        continue;
      }
      if (call + 1 < chunks_.size() && chunks_[call + 1].kind == ChunkKind::kName) continue;
      size_t marker = name - 1;
      // "the morning room - or the breakfast parlour": the dash is a pause.
      if (chunks_[marker].kind == ChunkKind::kConj && SV(chunks_[marker].lower) == "or" &&
          marker >= 1 && chunks_[marker - 1].kind == ChunkKind::kPunct &&
          (chunks_[marker - 1].punct == Punct::kComma || chunks_[marker - 1].punct == Punct::kDash)) {
        chunks_[marker - 1].kind = ChunkKind::kOther;
      }
      Chunk& before = chunks_[marker];
      if (before.kind == ChunkKind::kConj && SV(before.lower) == "or") {
        before.kind = ChunkKind::kAlias;
      } else if (before.kind == ChunkKind::kPunct && before.punct == Punct::kComma) {
        before.kind = ChunkKind::kAlias;
        before.punct = Punct::kNone;
      } else {
        continue;
      }
      for (size_t k = name + 1; k <= call; ++k) chunks_[k].kind = ChunkKind::kOther;
    }
  }

  // "is also called "the rest place" by staff": who calls it, no name.
  void DropWhoCallsItBy() {
    for (size_t i = 2; i + 1 < chunks_.size(); ++i) {
      const Chunk& by = chunks_[i];
      if (by.kind != ChunkKind::kRelation || SV(by.lower) != "by") continue;
      const Chunk& alias = chunks_[i - 1];
      const Chunk& marker = chunks_[i - 2];
      Chunk& agent = chunks_[i + 1];
      if (alias.kind != ChunkKind::kName ||
          (marker.kind != ChunkKind::kAlias && marker.kind != ChunkKind::kCalled) ||
          agent.kind != ChunkKind::kName || agent.place_head || agent.code || agent.quoted) {
        continue;
      }
      chunks_[i].kind = ChunkKind::kOther;
      agent.kind = ChunkKind::kOther;
    }
  }

  // "after the cat who slept on the bed", "Mr Lee, who": someone, not a
  // room ("the office who" is no English). "Kunle measured it": a name
  // that did something to "it" is someone's.
  void DropPeople() {
    for (size_t i = 0; i + 2 < chunks_.size(); ++i) {
      Chunk& who = chunks_[i];
      if (who.kind != ChunkKind::kName || who.place_head || who.code || who.quoted || who.words != 1 ||
          !tokens_[who.first].capitalized) {
        continue;
      }
      if (chunks_[i + 1].kind == ChunkKind::kVerb && chunks_[i + 2].kind == ChunkKind::kPronoun &&
          (SV(chunks_[i + 2].lower) == "it" || SV(chunks_[i + 2].lower) == "them")) {
        who.kind = ChunkKind::kOther;
      }
      // "Maureen says the kiln is hot": a person speaks (a sign or a door
      // that says something names: "the door says Staff Only").
      if (chunks_[i + 1].kind == ChunkKind::kCalled &&
          (SV(chunks_[i + 1].lower) == "says" || SV(chunks_[i + 1].lower) == "said") &&
          SenseOf(who.lower) != WordSense::kThing) {
        who.kind = ChunkKind::kOther;
        chunks_[i + 1].kind = ChunkKind::kVerb;
      }
    }
    for (size_t i = 0; i + 1 < chunks_.size(); ++i) {
      if (chunks_[i].kind != ChunkKind::kName || chunks_[i].place_head || chunks_[i].code) continue;
      size_t next = i + 1;
      if (chunks_[next].kind == ChunkKind::kPunct && chunks_[next].punct == Punct::kComma &&
          next + 1 < chunks_.size()) {
        ++next;
      }
      const absl::string_view w = chunks_[next].lower;
      if ((chunks_[next].kind == ChunkKind::kOther || chunks_[next].kind == ChunkKind::kPronoun) &&
          (w == "who" || w == "whom")) {
        // The person and what the clause says of them, to its end.
        for (size_t k = i; k < chunks_.size() && chunks_[k].kind != ChunkKind::kPunct; ++k) {
          if (k > next && chunks_[k].kind == ChunkKind::kName &&
              (chunks_[k].place_head || chunks_[k].code || chunks_[k].capitalized)) {
            break;
          }
          chunks_[k].kind = ChunkKind::kOther;
        }
      }
    }
  }

  // "which a lot of people just call X", "my grandson calls it X", "some
  // people are calling it also X", "folk call it X": whoever calls it, the
  // words up to the verb say another name.
  void JoinWhoCallsIt() {
    auto calls = [](const Chunk& c) {
      if (c.kind == ChunkKind::kName || c.kind == ChunkKind::kPunct) return false;
      for (absl::string_view verb : {"call", "calls", "calling", "called"}) {
        if (absl::EndsWith(c.lower, verb) || absl::EndsWith(c.lower, absl::StrCat(verb, " it"))) {
          return true;
        }
      }
      return false;
    };
    auto opens = [](const Chunk& c) {
      return c.kind == ChunkKind::kPunct &&
             (c.punct == Punct::kComma || c.punct == Punct::kDash || c.punct == Punct::kOpen ||
              c.punct == Punct::kPeriod || c.punct == Punct::kSemicolon);
    };
    for (size_t j = 1; j + 1 < chunks_.size(); ++j) {
      if (!calls(chunks_[j])) continue;
      size_t name = j + 1;
      if (name < chunks_.size() && chunks_[name].kind == ChunkKind::kPronoun &&
          SV(chunks_[name].lower) == "it") {
        ++name;
      }
      if (name >= chunks_.size() || chunks_[name].kind != ChunkKind::kName) continue;
      if (name + 1 < chunks_.size() && chunks_[name + 1].kind == ChunkKind::kName) continue;
      // Back over who calls it, to "which", a comma or the place named.
      size_t start = j;
      bool bounded = false;
      // "Grandpa Teodor called it the Tinkering Place": "it" is the room,
      // so the name before the verb is who calls it, not what is named.
      const bool calls_it = absl::EndsWith(chunks_[j].lower, " it");
      if (calls_it && j >= 1 && chunks_[j - 1].kind == ChunkKind::kName &&
          !chunks_[j - 1].place_head && !chunks_[j - 1].code && !chunks_[j - 1].quoted &&
          !absl::StrContains(chunks_[j - 1].lower, "'s") &&
          (j == 1 || opens(chunks_[j - 2]))) {
        start = j - 1;
        bounded = true;
      }
      for (size_t back = 0; back < 6 && start > 0 && !bounded; ++back) {
        const Chunk& b = chunks_[start - 1];
        if (opens(b) || (b.kind == ChunkKind::kName && (b.place_head || b.quoted || b.code ||
                                                        b.capitalized || b.words > 3))) {
          bounded = true;
          break;
        }
        if (b.kind == ChunkKind::kPronoun &&
            (SV(b.lower) == "which" || SV(b.lower) == "that" || SV(b.lower) == "who")) {
          --start;
          bounded = true;
          break;
        }
        // "..., but everybody is calling it Buka".
        if (b.kind == ChunkKind::kConj) {
          bounded = true;
          break;
        }
        if (b.kind != ChunkKind::kName && b.kind != ChunkKind::kPronoun &&
            b.kind != ChunkKind::kOther && b.kind != ChunkKind::kCopula &&
            b.kind != ChunkKind::kVerb) {
          break;
        }
        --start;
      }
      if (!bounded || start == 0 || (start == j && chunks_[j].kind == ChunkKind::kAlias)) continue;
      Chunk alias = chunks_[start];
      alias.kind = ChunkKind::kAlias;
      alias.last = chunks_[name - 1].last;
      alias.end = chunks_[name - 1].end;
      alias.lower = absl::AsciiStrToLower(text_.substr(alias.begin, alias.end - alias.begin));
      // "Nobody on this floor calls it Lambda Lab": a name denied.
      const std::vector<std::string> said = absl::StrSplit(alias.lower, ' ', absl::SkipEmpty());
      if (std::any_of(said.begin(), said.end(), [](const std::string& w) {
            return w == "nobody" || w == "never" || w == "not" || w == "no-one" ||
                   w == "don't" || w == "doesn't" || w == "noone";
          })) {
        alias.kind = ChunkKind::kOther;
        chunks_[name].kind = ChunkKind::kOther;
      }
      chunks_.erase(chunks_.begin() + start, chunks_.begin() + name);
      chunks_.insert(chunks_.begin() + start, std::move(alias));
      j = start;
    }
  }

  bool OrdinalBeforeKind(size_t i) const {
    const Chunk& ordinal = chunks_[i];
    const Chunk& name = chunks_[i + 1];
    if (ordinal.kind != ChunkKind::kPosition || ordinal.door_number || ordinal.item_marker ||
        ordinal.middle || ordinal.position > 12) {
      return false;
    }
    // "the second kitchen", "the end office"; "2nd pantry" in a list is a
    // marker.
    const bool end_word = ordinal.position == -1 && SV(Lower(ordinal.last - 1)) == "end";
    if (ordinal.position < 2 && !end_word) return false;
    // The article may have gone with the conjunction: "..., and the
    // second archive".
    const bool article_in_conj = ordinal.last - ordinal.first == 1 && i > 0 &&
                                 chunks_[i - 1].kind == ChunkKind::kConj &&
                                 chunks_[i - 1].last == ordinal.first &&
                                 chunks_[i - 1].last - chunks_[i - 1].first >= 2 &&
                                 SV(Lower(ordinal.first - 1)) == "the";
    if (!article_in_conj &&
        (ordinal.last - ordinal.first != 2 || SV(Lower(ordinal.first)) != "the")) {
      return false;
    }
    if (!(ClassesAt(ordinal.last - 1).Has(WC::kOrdinal) || end_word)) return false;
    if (name.kind != ChunkKind::kName || name.first != ordinal.last ||
        !(name.place_head || article_in_conj) || (name.generic && !article_in_conj) ||
        name.has_article || name.code || name.quoted) {
      return false;
    }
    // What follows: "on the left is ...", "is Dr. Lee's" make a position.
    size_t k = i + 2;
    if (k < chunks_.size() && chunks_[k].kind == ChunkKind::kSide) ++k;
    if (k < chunks_.size() && chunks_[k].kind == ChunkKind::kCopula) {
      const size_t after = k + 1;
      return after < chunks_.size() && (chunks_[after].kind == ChunkKind::kSide ||
                                         chunks_[after].kind == ChunkKind::kPosition) &&
             k == i + 2;
    }
    return k == i + 2;
  }

  // ---- token helpers

  bool IsWord(size_t k) const {
    return k < tokens_.size() && tokens_[k].punct == Punct::kNone;
  }
  bool IsPunct(size_t k, Punct p) const { return k < tokens_.size() && tokens_[k].punct == p; }
  const std::string& Lower(size_t k) const {
    static const std::string kEmpty;
    return k < tokens_.size() ? tokens_[k].lower : kEmpty;
  }
  // A filler inside a phrase ("most people just say", "which the staff
  // affectionately call", "we all call it"): the phrase is matched with
  // the fillers left out, when that makes it longer.
  bool SoftFiller(size_t k) const {
    if (tokens_[k].punct != Punct::kNone || tokens_[k].is_number) return false;
    const std::string& w = tokens_[k].lower;
    if (SV(w) == "all" || SV(w) == "also" || SV(w) == "just" || SV(w) == "even" || SV(w) == "still" ||
        SV(w) == "usually" || SV(w) == "sometimes" || SV(w) == "often" || SV(w) == "always" || SV(w) == "mostly" ||
        SV(w) == "really" || SV(w) == "actually" || SV(w) == "now" || SV(w) == "simply" || SV(w) == "normally") {
      return true;
    }
    return single_[k].Empty() && w.size() >= 6 && absl::EndsWith(w, "ly") && !tokens_[k].capitalized &&
           !(IsWord(k + 1) && MatchAt(k + 1).classes.Has(WC::kCopula));
  }
  // "and it's Left Luggage", "then it is Right Wing Lab": inside a
  // sentence, capitalised words one after another are a name, and a
  // phrase of the lexicon ("is left") does not take its first word.
  void StopPhrasesAtCapitalisedNames() {
    for (size_t k = 0; k < tokens_.size(); ++k) {
      const int length = matches_[k].length;
      if (tokens_[k].punct != Punct::kNone || length < 2) continue;
      for (size_t j = k + 1; j < k + static_cast<size_t>(length) && j + 1 < tokens_.size(); ++j) {
        if (CapitalisedInside(j) && IsWord(j + 1) && tokens_[j + 1].capitalized &&
            !tokens_[j + 1].line_start) {
          matches_[k] = lexicon_.Longest(words_, k, j);
          break;
        }
      }
    }
  }

  // "the Great Hall of Accounts", "the Hall of Mirrors", "the Big
  // Kitchen": inside a run of capitalised words, a word whose only
  // readings are soft ("great!", "mirror image", "big") is a word of the
  // name. Words that shape a clause (sides, ordinals, numbers, "is") keep
  // their readings; the name reader decides about those.
  void OpenWordsOfCapitalisedNames() {
    auto title_case = [&](size_t k) {
      if (!CapitalisedInside(k)) return false;
      for (char ch : tokens_[k].text) {
        if (std::islower(static_cast<unsigned char>(ch))) return true;
      }
      return false;  // "LEFT": emphasis, not a name
    };
    // A capitalised word of the run before k, across "of" and "of the".
    auto run_before = [&](size_t k) {
      if (k >= 1 && IsWord(k - 1) && title_case(k - 1)) return true;
      size_t j = k;
      if (j >= 1 && IsWord(j - 1) && SV(tokens_[j - 1].lower) == "the") --j;
      return j >= 2 && IsWord(j - 1) && SV(tokens_[j - 1].lower) == "of" && IsWord(j - 2) &&
             title_case(j - 2);
    };
    // "IT Helpdesk", "HR Office": an acronym opening a capitalised name.
    auto acronym = [&](size_t k) {
      const std::string& t = tokens_[k].text;
      if (t.size() < 2 || t.size() > 4 || caps_line_[k]) return false;
      for (char ch : t) {
        if (!std::isupper(static_cast<unsigned char>(ch))) return false;
      }
      return IsWord(k + 1) && title_case(k + 1);
    };
    // "People & Culture": capitalised words joined by an ampersand.
    auto ampersand = [&](size_t k) {
      return IsWord(k + 1) && Written(k + 1) == "&" && IsWord(k + 2) && title_case(k + 2);
    };
    for (size_t k = 0; k < tokens_.size(); ++k) {
      if (!IsWord(k) || single_[k].Empty() || matches_[k].length > 1) continue;
      // (At a sentence's start too: its capital is the name's.)
      const bool opens_name =
          acronym(k) || (tokens_[k].capitalized && !caps_line_[k] && ampersand(k));
      if (!title_case(k) && !opens_name) continue;
      if (!opens_name && !run_before(k) && !(IsWord(k + 1) && title_case(k + 1))) continue;
      ClassSet soft = single_[k];
      // "the People Team room": after "the", no pronoun.
      if (opens_name || (k > 0 && IsWord(k - 1) && SV(tokens_[k - 1].lower) == "the")) {
        soft.Remove(WC::kPronoun);
      }
      for (WC w : {WC::kYes, WC::kNo, WC::kOpposite, WC::kInterjection, WC::kHedge, WC::kFiller,
                   WC::kVerb, WC::kLook, WC::kImperative, WC::kPraise, WC::kApprox, WC::kSizeWord,
                   WC::kNotName}) {
        soft.Remove(w);
      }
      // "Goods In", "Walk In Freezer", "Hall of Holds": a preposition or a
      // verb in capitals after a capitalised word of the name is the
      // name's.
      if (title_case(k) && run_before(k)) {
        soft.Remove(WC::kRelation);
        soft.Remove(WC::kSidePrep);
        soft.Remove(WC::kExist);
      }
      // "Then Number Eleven", "Room Number Nine": "Number" in capitals with
      // a number spelt out in capitals is a name's ("number 11" is a door's).
      if (SV(tokens_[k].lower) == "number" && title_case(k) && IsWord(k + 1) &&
          tokens_[k + 1].is_number && !tokens_[k + 1].digits && tokens_[k + 1].capitalized) {
        soft.Remove(WC::kNumberWord);
      }
      if (!soft.Empty()) continue;
      single_[k] = ClassSet();
      matches_[k] = Lexicon::Match();
    }
  }

  void MatchOverFillers() {
    for (size_t k = 0; k < tokens_.size(); ++k) {
      if (tokens_[k].punct != Punct::kNone || SoftFiller(k)) continue;
      std::vector<absl::string_view> words;
      std::vector<size_t> at;
      int skipped = 0;
      for (size_t a = k; a < tokens_.size() && a < k + 10 && tokens_[a].punct == Punct::kNone; ++a) {
        if (a > k && SoftFiller(a)) {
          if (++skipped > 2) break;
          continue;
        }
        words.push_back(words_[a]);
        at.push_back(a);
      }
      if (skipped == 0 || words.size() < 2) continue;
      Lexicon::Match m = lexicon_.Longest(words, 0);
      if (m.length < 2) continue;
      const size_t span = at[m.length - 1] + 1 - k;
      if (span <= static_cast<size_t>(matches_[k].length) ||
          span == static_cast<size_t>(m.length)) {
        continue;
      }
      m.length = static_cast<int>(span);
      matches_[k] = m;
    }
  }

  // Whether a list item or clause ends before token k: the end, a comma,
  // full stop, line break, closing bracket or semicolon, or "then".
  bool ItemEndsAt(size_t k) const {
    return k >= tokens_.size() || IsPunct(k, Punct::kComma) || IsPunct(k, Punct::kPeriod) ||
           IsPunct(k, Punct::kNewline) || IsPunct(k, Punct::kClose) ||
           IsPunct(k, Punct::kSemicolon) || MatchAt(k).classes.Has(WC::kSequence);
  }
  // Token k as the message has it (before the lexicon's rewrites).
  absl::string_view Written(size_t k) const {
    return text_.substr(tokens_[k].begin, tokens_[k].end - tokens_[k].begin);
  }
  const Lexicon::Match& MatchAt(size_t k) const {
    static const Lexicon::Match kNone;
    return IsWord(k) ? matches_[k] : kNone;
  }
  ClassSet ClassesAt(size_t k) const { return IsWord(k) ? single_[k] : ClassSet(); }
  // Capitalised inside a sentence: a name's word.
  bool CapitalisedInside(size_t k) const {
    if (!IsWord(k) || !tokens_[k].capitalized || tokens_[k].line_start) return false;
    if (k == 0) return false;
    const Token& prev = tokens_[k - 1];
    if (prev.punct == Punct::kPeriod || prev.punct == Punct::kQuestion ||
        prev.punct == Punct::kNewline || prev.punct == Punct::kBullet) {
      return false;
    }
    // A whole line in capitals says nothing about names.
    return !caps_line_[k];
  }
  bool AllCapsLine(size_t k) const {
    int upper = 0, lower = 0;
    for (size_t a = k; a < tokens_.size() && tokens_[a].punct != Punct::kNewline; ++a) {
      for (char c : tokens_[a].text) {
        if (std::isupper(static_cast<unsigned char>(c))) ++upper;
        if (std::islower(static_cast<unsigned char>(c))) ++lower;
      }
    }
    for (size_t a = k; a-- > 0 && tokens_[a].punct != Punct::kNewline;) {
      for (char c : tokens_[a].text) {
        if (std::isupper(static_cast<unsigned char>(c))) ++upper;
        if (std::islower(static_cast<unsigned char>(c))) ++lower;
      }
    }
    return upper > 3 && lower == 0;
  }

  // The start of a clause: nothing before, or punctuation that ends one.
  bool AtClauseStart() const {
    if (chunks_.empty()) return true;
    const Chunk& last = chunks_.back();
    return last.kind == ChunkKind::kPunct &&
           (last.punct == Punct::kPeriod || last.punct == Punct::kQuestion ||
            last.punct == Punct::kNewline || last.punct == Punct::kSemicolon ||
            last.punct == Punct::kColon || last.punct == Punct::kBullet ||
            last.punct == Punct::kComma || last.punct == Punct::kOpen ||
            last.punct == Punct::kDash || last.punct == Punct::kPipe);
  }
  bool AtSentenceStart() const {
    if (chunks_.empty()) return true;
    const Chunk& last = chunks_.back();
    return last.kind == ChunkKind::kPunct &&
           (last.punct == Punct::kPeriod || last.punct == Punct::kQuestion ||
            last.punct == Punct::kNewline || last.punct == Punct::kSemicolon ||
            last.punct == Punct::kBullet || last.punct == Punct::kColon);
  }
  bool NextIsBoundary(size_t k) const {
    return k >= tokens_.size() || (tokens_[k].punct != Punct::kNone &&
                                   tokens_[k].punct != Punct::kQuote &&
                                   tokens_[k].punct != Punct::kHash);
  }

  Chunk Make(ChunkKind kind, size_t first, size_t last) const {
    Chunk c;
    c.kind = kind;
    c.name_begin = tokens_[first].begin;
    c.first = static_cast<int>(first);
    c.last = static_cast<int>(last);
    c.begin = tokens_[first].begin;
    c.end = tokens_[last - 1].end;
    for (size_t k = first; k < last; ++k) {
      if (k > first) c.lower += ' ';
      c.lower += tokens_[k].lower;
      c.classes.Merge(single_[k]);
    }
    if (last > first + 1) c.classes.Merge(lexicon_.ClassesOf(c.lower));
    return c;
  }

  // ---- list item markers

  // "1." / "2)" / "3 -" / "(4)" at a line start or in a run 1, 2, 3 on a
  // line: positions of list items, not names.
  // "i" to "xii" (either case, not mixed), or 0.
  int RomanNumeral(size_t k) const {
    if (!IsWord(k)) return 0;
    static const char* const kNumerals[] = {"i", "ii", "iii", "iv", "v", "vi",
                                            "vii", "viii", "ix", "x", "xi", "xii"};
    const std::string& t = tokens_[k].text;
    const bool lower = std::all_of(t.begin(), t.end(), [](char c) { return std::islower(static_cast<unsigned char>(c)); });
    const bool upper = std::all_of(t.begin(), t.end(), [](char c) { return std::isupper(static_cast<unsigned char>(c)); });
    if (!lower && !upper) return 0;
    for (int n = 0; n < 12; ++n) {
      if (SV(tokens_[k].lower) == kNumerals[n]) return n + 1;
    }
    return 0;
  }

  void MarkItemMarkers() {
    markers_.assign(tokens_.size(), false);
    letter_markers_.assign(tokens_.size(), 0);
    auto small_int = [&](size_t k) {
      return IsWord(k) && tokens_[k].digits && tokens_[k].value >= 1 && tokens_[k].value <= 20 &&
             std::floor(tokens_[k].value) == tokens_[k].value;
    };
    auto marker_punct = [&](size_t k) {
      return IsPunct(k, Punct::kPeriod) || IsPunct(k, Punct::kClose) ||
             IsPunct(k, Punct::kColon) || IsPunct(k, Punct::kDash);
    };
    for (size_t k = 0; k < tokens_.size(); ++k) {
      // "(a) Room 10.01; (b) the Archive", "a) the kitchen".
      if (IsWord(k) && tokens_[k].text.size() == 1 && tokens_[k].lower[0] >= 'a' &&
          tokens_[k].lower[0] <= 'h' && IsPunct(k + 1, Punct::kClose) &&
          (IsPunct(k - 1, Punct::kOpen) || tokens_[k].line_start)) {
        markers_[k] = true;
        letter_markers_[k] = tokens_[k].lower[0] - 'a' + 1;
        continue;
      }
      // "(i) Workshop 3", "(ii) Paint Store", "iii. the Snug": roman
      // numerals number items too.
      if (const int roman = RomanNumeral(k);
          roman > 0 && ((IsPunct(k - 1, Punct::kOpen) && IsPunct(k + 1, Punct::kClose)) ||
                        (tokens_[k].line_start && tokens_[k].text != "I" &&
                         (IsPunct(k + 1, Punct::kPeriod) || IsPunct(k + 1, Punct::kClose))))) {
        markers_[k] = true;
        letter_markers_[k] = roman;
        continue;
      }
      // "   a. Room 3.51\n   b. the Snug": letters of sub-items, in a run
      // from "a." ("a. tin of fuses" alone is an article).
      if (IsWord(k) && tokens_[k].line_start && tokens_[k].text.size() == 1 &&
          tokens_[k].lower[0] >= 'a' && tokens_[k].lower[0] <= 'h' && IsPunct(k + 1, Punct::kPeriod) &&
          LetterRunAt(k)) {
        markers_[k] = true;
        letter_markers_[k] = tokens_[k].lower[0] - 'a' + 1;
        continue;
      }
      // "2a. Hangar Office", "3b) the lab": a sub-item's letter is its
      // position in the list under "2.", "3.".
      if (IsWord(k) && tokens_[k].line_start && marker_punct(k + 1) && tokens_[k].text.size() == 2 &&
          std::isdigit(static_cast<unsigned char>(tokens_[k].text[0])) &&
          tokens_[k].lower[1] >= 'a' && tokens_[k].lower[1] <= 'h') {
        markers_[k] = true;
        letter_markers_[k] = tokens_[k].lower[1] - 'a' + 1;
        continue;
      }
      if (small_int(k) && tokens_[k].keycap) {
        markers_[k] = true;  // "1️⃣ the lab"
        continue;
      }
      if (!small_int(k) || !marker_punct(k + 1)) continue;
      // "Right side (4), nearest first": how many rooms the side has.
      if (k >= 2 && IsPunct(k - 1, Punct::kOpen) && IsPunct(k + 1, Punct::kClose) && IsWord(k - 2) &&
          (ClassesAt(k - 2).Has(WC::kSide) || ClassesAt(k - 2).Has(WC::kSideNoun))) {
        continue;
      }
      const bool starts = tokens_[k].line_start ||
                          (k > 0 && (IsPunct(k - 1, Punct::kBullet) ||
                                     IsPunct(k - 1, Punct::kNewline) ||
                                     IsPunct(k - 1, Punct::kOpen) || IsPunct(k - 1, Punct::kHash)));
      // The next number of the run on this line.
      bool run = false;
      // List items are short: look a few words ahead and back only.
      constexpr size_t kItemWords = 40;
      for (size_t a = k + 2; a < tokens_.size() && a < k + 2 + kItemWords &&
                             !IsPunct(a, Punct::kNewline);
           ++a) {
        if (small_int(a) && tokens_[a].value == tokens_[k].value + 1 &&
            IsPunct(a + 1, tokens_[k + 1].punct)) {
          run = true;
          break;
        }
      }
      bool previous_run = false;
      for (size_t a = k; a-- > 0 && a + kItemWords > k && !IsPunct(a, Punct::kNewline);) {
        if (small_int(a) && tokens_[a].value + 1 == tokens_[k].value && markers_[a]) {
          previous_run = true;
          break;
        }
      }
      // A run counts only from 1: "room 12. ... room 13." is no list.
      const bool run_start = run && tokens_[k].value == 1 &&
                             (k == 0 || !IsWord(k - 1) || !TakesCode(Lower(k - 1)));
      if (starts || run_start || previous_run) markers_[k] = true;
    }
  }

  // Whether the line-start letter at k ("a", "b") belongs to a run of
  // lettered lines: "a." with a "b." below it, or the letter before it
  // above it.
  bool LetterRunAt(size_t k) const {
    const char letter = tokens_[k].lower[0];
    auto letter_line = [&](size_t a, char want) {
      return IsWord(a) && tokens_[a].line_start && tokens_[a].text.size() == 1 &&
             tokens_[a].lower[0] == want && IsPunct(a + 1, Punct::kPeriod);
    };
    constexpr size_t kItemWords = 60;
    for (size_t a = k + 2; a < tokens_.size() && a < k + kItemWords; ++a) {
      if (letter_line(a, static_cast<char>(letter + 1))) return true;
    }
    if (letter == 'a') return false;
    for (size_t a = k; a-- > 0 && a + kItemWords > k;) {
      if (letter_line(a, static_cast<char>(letter - 1))) return true;
    }
    return false;
  }

  // ---- the steps

  size_t Step(size_t i) {
    const Token& t = tokens_[i];
    if (t.punct != Punct::kNone) return StepPunct(i);
    if (markers_[i]) {
      Chunk c = Make(ChunkKind::kPosition, i, i + 1);
      // "(2) the lab": the brackets are the marker's, no remark opens.
      if (IsPunct(i + 1, Punct::kClose) && !chunks_.empty() &&
          chunks_.back().kind == ChunkKind::kPunct && chunks_.back().punct == Punct::kOpen &&
          chunks_.back().last == static_cast<int>(i)) {
        c.first = chunks_.back().first;
        c.begin = chunks_.back().begin;
        chunks_.pop_back();
      }
      c.position = letter_markers_[i] > 0 ? letter_markers_[i] : static_cast<int>(tokens_[i].value);
      c.item_marker = true;
      c.door_number = true;
      chunks_.push_back(std::move(c));
      // The marker's punctuation is part of it.
      return IsWord(i + 1) ? 1 : 2;
    }
    // "count them with me: one, Beaver Room; two, Room 3; ... and five, the
    // first aid room": number words counting the doors.
    // "One! Studio 1!" on its own line, shouted.
    // "Right side, five rooms. One: the hub. Two: C-217.": keys counting
    // from one ("What's on your right? Three: the Hub, ..." counts rooms).
    const bool line_marker = (t.line_start && (IsPunct(i + 1, Punct::kPeriod) ||
                                               IsPunct(i + 1, Punct::kColon))) ||
                             (IsPunct(i + 1, Punct::kColon) && AtSentenceStart() &&
                              (t.value == 1 || t.value == last_word_key_ + 1));
    if (t.is_number && !t.digits && t.value >= 1 && t.value <= 12 &&
        t.value == static_cast<int>(t.value) && (IsPunct(i + 1, Punct::kComma) || line_marker) &&
        IsWord(i + 2) && !tokens_[i + 2].is_number) {
      const bool opens = (AtClauseStart() && !(!chunks_.empty() && chunks_.back().kind ==
                                                                       ChunkKind::kPunct &&
                                               chunks_.back().punct == Punct::kComma)) ||
                         (!chunks_.empty() && chunks_.back().kind == ChunkKind::kConj &&
                          chunks_.back().lower == "and") ||
                         line_marker;
      if (opens) {
        Chunk c = Make(ChunkKind::kPosition, i, i + 2);
        c.position = static_cast<int>(t.value);
        last_word_key_ = c.position;
        c.item_marker = true;
        chunks_.push_back(std::move(c));
        return 2;
      }
    }
    const Lexicon::Match match = MatchAt(i);
    if (match.classes.Has(WC::kHedge)) return match.length;
    // "the windowsill of Seminar Room Hypatia": furniture in a place.
    if (SV(t.lower) == "of" && !chunks_.empty() && chunks_.back().kind == ChunkKind::kName &&
        chunks_.back().furniture && chunks_.back().last == static_cast<int>(i) &&
        IsWord(i + 1)) {
      size_t after = i + 1;
      if (SV(Lower(after)) == "the") ++after;
      if (IsWord(after) && (tokens_[after].capitalized ||
                            MatchAt(after).classes.Has(WC::kPlaceHead))) {
        Chunk r = Make(ChunkKind::kRelation, i, i + 1);
        r.relation = v1::RELATION_IN;
        chunks_.push_back(std::move(r));
        return 1;
      }
    }
    // Adverbs the lexicon does not list ("affectionately", "officially"):
    // a word in "-ly" that no name word follows.
    // Not one said as the subject: "Ferngully is 5 by 5" (adverbs do not
    // stand before a copula).
    if (match.classes.Empty() && t.lower.size() >= 6 && absl::EndsWith(t.lower, "ly") &&
        !CapitalisedInside(i) && !t.is_number &&
        !(IsWord(i + 1) && MatchAt(i + 1).classes.Has(WC::kCopula)) &&
        !(IsWord(i + 1) && (MatchAt(i + 1).classes.Has(WC::kPlaceHead) ||
                            MatchAt(i + 1).classes.Has(WC::kFurniture) ||
                            CapitalisedInside(i + 1)))) {
      return 1;
    }
    // "known below stairs as", "referred to by staff as": another name,
    // with a few words between.
    if (size_t n = TryAliasAs(i)) return n;
    if (size_t n = TryInterjection(i, match)) return n;
    if (size_t n = TryHere(i)) return n;
    if (SV(Lower(i)) == "right" && match.length == 1 && IntensifyingRight(i) &&
        !(i > 0 && (ClassesAt(i - 1).Has(WC::kSidePrep) || ClassesAt(i - 1).Has(WC::kPossessive) ||
                    SV(Lower(i - 1)) == "the"))) {
      return 1;  // "right at the end", "Right, robot, ...": no side
    }
    if (size_t n = TrySide(i)) return n;
    if (size_t n = TryPosition(i)) return n;
    if (size_t n = TrySize(i)) return n;
    if (size_t n = TryCount(i)) return n;
    if (size_t n = TryKeySlot(i)) return n;
    if (size_t n = TryFrameWord(i, match)) return n;
    if (size_t n = TryName(i)) return n;
    return StepLeftover(i, match);
  }

  size_t StepPunct(size_t i) {
    const Token& t = tokens_[i];
    if (t.punct == Punct::kQuote) {
      if (size_t n = TryQuotedName(i)) return n;
      return 1;  // a stray quote says nothing
    }
    if (t.punct == Punct::kArrow && t.side_hint != 0 && AtClauseStart() && IsWord(i + 1) &&
        !(ClassesAt(i + 1).Has(WC::kSide))) {
      Chunk c = Make(ChunkKind::kSide, i, i + 1);
      c.side = t.side_hint == 'l' ? Side::kLeft : Side::kRight;
      chunks_.push_back(std::move(c));
      return 1;
    }
    if (t.punct == Punct::kHash && IsWord(i + 1) && tokens_[i + 1].digits) {
      Chunk c = Make(ChunkKind::kPosition, i, i + 2);
      c.position = static_cast<int>(tokens_[i + 1].value);
      c.door_number = true;
      chunks_.push_back(std::move(c));
      return 2 + (IsPunct(i + 2, Punct::kColon) || IsPunct(i + 2, Punct::kClose) ? 0 : 0);
    }
    Chunk c = Make(ChunkKind::kPunct, i, i + 1);
    c.punct = t.punct;
    c.lower = t.text;
    // "!" ends a sentence as "." does.
    chunks_.push_back(std::move(c));
    return 1;
  }

  // Greetings and sign-offs where they cannot be part of a name: at the
  // start of a clause before punctuation, a frame word or another greeting;
  // or standing alone between punctuation.
  size_t TryInterjection(size_t i, const Lexicon::Match& match) {
    if (!match.classes.Has(WC::kInterjection)) return 0;
    const size_t after = i + match.length;
    // "Step 3:" / "Note 2:" drop their numbers too.
    size_t numbered = after;
    if (IsWord(numbered) && tokens_[numbered].is_number &&
        (IsPunct(numbered + 1, Punct::kColon) || IsPunct(numbered + 1, Punct::kPeriod) ||
         IsPunct(numbered + 1, Punct::kClose) || IsPunct(numbered + 1, Punct::kDash))) {
      if (AtClauseStart()) return numbered + 2 - i;
    }
    if (!AtClauseStart()) {
      // At the end of a clause: "..., thanks!".
      return NextIsBoundary(after) && !chunks_.empty() &&
                     chunks_.back().kind == ChunkKind::kPunct
                 ? match.length
                 : 0;
    }
    if (NextIsBoundary(after)) return match.length;
    const Lexicon::Match next = MatchAt(after);
    const ClassSet n = next.classes;
    if (n.Has(WC::kInterjection) || n.Has(WC::kHedge) || n.Has(WC::kDet) ||
        n.Has(WC::kPossessive) || n.Has(WC::kSidePrep) || n.Has(WC::kSide) ||
        n.Has(WC::kHere) || n.Has(WC::kThisPlace) || n.Has(WC::kExist) || n.Has(WC::kPronoun) ||
        n.Has(WC::kQuestion) || n.Has(WC::kImperative) || n.Has(WC::kLook) ||
        n.Has(WC::kOrdinal) || n.Has(WC::kLast) || n.Has(WC::kSequence) || n.Has(WC::kYes) ||
        n.Has(WC::kNo) || n.Has(WC::kFiller) || n.Has(WC::kConj) || n.Has(WC::kVerb) ||
        SV(Lower(after)) == "you" || SV(Lower(after)) == "we" || SV(Lower(after)) == "i") {
      return match.length;
    }
    return 0;
  }

  // "You are in", "the robot is presently located in", "we're now standing
  // at the start of": who, a form of "be", words of standing, a
  // preposition.
  size_t TryHere(size_t i) {
    size_t k = i;
    // Not "I": "here I am at the kitchen table" is where the writer is.
    static const std::set<std::string> kSubjects = {"you", "we", "robot", "u"};
    if (SV(Lower(k)) == "the" && SV(Lower(k + 1)) == "robot") ++k;
    if (!IsWord(k) || !kSubjects.count(Lower(k))) return 0;
    ++k;
    // "The robot (hereinafter "the Unit") is ...": an aside before the verb.
    if (IsPunct(k, Punct::kOpen)) {
      size_t close = k + 1;
      while (close < tokens_.size() && close < k + 12 && !IsPunct(close, Punct::kClose)) ++close;
      if (IsPunct(close, Punct::kClose)) k = close + 1;
    }
    // "Robot unit positioned in ...": a robot's name or kind before the verb.
    if (IsWord(k) && (SV(Lower(k)) == "unit" || SV(Lower(k)) == "r1" || SV(Lower(k)) == "bot")) ++k;
    static const std::set<std::string> kBe = {"are", "is", "am", "'re", "'s", "were", "r"};
    // "you are", or a note without the verb: "Robot unit positioned in".
    if (IsWord(k) && kBe.count(Lower(k))) {
      ++k;
    } else if (!(IsWord(k) && (SV(Lower(k)) == "positioned" || SV(Lower(k)) == "parked" ||
                               SV(Lower(k)) == "located" || SV(Lower(k)) == "standing" ||
                               SV(Lower(k)) == "placed" || SV(Lower(k)) == "stationed"))) {
      return 0;
    }
    static const std::set<std::string> kStanding = {
        "located", "standing", "stood", "sitting", "positioned", "parked", "placed", "currently",
        "now", "presently", "right", "just", "still", "already", "situated", "waiting", "at",
        "present", "here", "actually", "basically", "probably", "physically", "starting",
        "beginning", "stationed", "docked", "idling", "resting", "hanging", "hovering",
        "rolling", "facing"};
    int skipped = 0;
    while (IsWord(k) && kStanding.count(Lower(k)) && skipped < 4) {
      if (SV(Lower(k)) == "at" || SV(Lower(k)) == "right") {
        // "right now", "at the moment", or the preposition itself.
        if (SV(Lower(k)) == "right" && SV(Lower(k + 1)) == "now") {
          k += 2;
          ++skipped;
          continue;
        }
        if (SV(Lower(k)) == "at" && SV(Lower(k + 1)) == "the" && SV(Lower(k + 2)) == "moment") {
          k += 3;
          ++skipped;
          continue;
        }
        break;
      }
      ++k;
      ++skipped;
    }
    static const std::set<std::string> kPrepositions = {"in", "at", "on", "inside", "within",
                                                        "by", "into"};
    if (!IsWord(k) || !kPrepositions.count(Lower(k))) return 0;
    ++k;
    // "at the start of", "at one end of", "in the middle of".
    static const std::vector<std::vector<std::string>> kParts = {
        {"the", "start", "of"}, {"the", "beginning", "of"}, {"one", "end", "of"},
        {"the", "end", "of"},   {"the", "entrance", "of"},  {"the", "entrance", "to"},
        {"the", "middle", "of"}, {"the", "mouth", "of"},    {"the", "near", "end", "of"},
        {"the", "head", "of"},  {"the", "top", "of"},       {"the", "bottom", "of"}};
    for (const auto& part : kParts) {
      bool all = true;
      for (size_t a = 0; a < part.size(); ++a) all &= Lower(k + a) == part[a];
      if (all) {
        k += part.size();
        break;
      }
    }
    chunks_.push_back(Make(ChunkKind::kHere, i, k));
    return k - i;
  }

  size_t TryAliasAs(size_t i) {
    static const std::set<std::string> kVerbs = {
        "known", "referred", "remembered", "listed", "signposted", "labelled", "labeled",
        "marked", "designated", "called", "named", "described"};
    // "which half the people here call the glass box": whoever calls it.
    if (IsWord(i) && (SV(Lower(i)) == "which" || SV(Lower(i)) == "that") && i > 0 &&
        IsPunct(i - 1, Punct::kComma)) {
      for (size_t k = i + 1; k < i + 8 && IsWord(k); ++k) {
        if (SV(Lower(k)) != "call" && SV(Lower(k)) != "calls") continue;
        size_t end = k + 1;
        while (end < k + 3 && (SV(Lower(end)) == "it" || SV(Lower(end)) == "also")) ++end;
        if (!StartsName(end)) return 0;
        chunks_.push_back(Make(ChunkKind::kAlias, i, end));
        return end - i;
      }
    }
    if (!IsWord(i) || !kVerbs.count(Lower(i))) return 0;
    for (size_t k = i + 1; k < i + 6 && IsWord(k); ++k) {
      if (SV(Lower(k)) == "as" && k > i + 1 && StartsName(k + 1)) {
        chunks_.push_back(Make(ChunkKind::kAlias, i, k + 1));
        return k + 1 - i;
      }
      const ClassSet c = ClassesAt(k);
      if (c.Has(WC::kSide) || c.Has(WC::kCopula) || c.Has(WC::kExist)) return 0;
    }
    return 0;
  }

  // "right" that only strengthens what follows: "right at the end".
  bool IntensifyingRight(size_t k) const {
    static const std::set<std::string> kNext = {
        "at", "by", "beside", "past", "beyond", "around", "outside", "inside", "up", "down",
        "into", "where", "as", "when", "under", "over", "away", "after", "before", "next",
        "there", "here", "now", "then", "in", "behind", "opposite", "across", "through", "off",
        "until", "till", "along", "towards", "toward", "for"};
    if (SV(Lower(k)) != "right") return false;
    if (IsWord(k + 1) && kNext.count(Lower(k + 1))) {
      // "right in front of you" is a side (a longer phrase matched first).
      return true;
    }
    // "..., right?" asks for agreement.
    if (IsPunct(k + 1, Punct::kQuestion)) return true;
    // "Right, robot, ..." / "Right, so ...".
    if (AtClauseStart() && IsPunct(k + 1, Punct::kComma)) {
      const ClassSet n = MatchAt(k + 2).classes;
      if (n.Has(WC::kInterjection) || n.Has(WC::kHedge) || n.Has(WC::kPronoun) ||
          SV(Lower(k + 2)) == "we" || SV(Lower(k + 2)) == "i" || SV(Lower(k + 2)) == "you" ||
          SV(Lower(k + 2)) == "let's" || SV(Lower(k + 2)) == "let") {
        return true;
      }
      // "Right, quick handover before I go home.": nothing in the sentence
      // that a side could hold.
      bool place = false;
      size_t at = k + 2;
      for (; at < tokens_.size() && at < k + 40; ++at) {
        const Token& t = tokens_[at];
        if (t.punct == Punct::kPeriod ||
            t.punct == Punct::kQuestion || t.punct == Punct::kNewline) {
          break;
        }
        if (t.punct != Punct::kNone || SV(t.lower) == "i") continue;
        const ClassSet c = MatchAt(at).classes;
        place |= c.Has(WC::kPlaceHead) || c.Has(WC::kOrdinal) || c.Has(WC::kDoor) ||
                 c.Has(WC::kSide) || t.is_number || IsRoomCode(t.text) || t.capitalized;
      }
      if (!place && at > k + 2) return true;
    }
    return false;
  }

  // "I left a pen on the desk".
  bool VerbLeft(size_t k) const {
    if (SV(Lower(k)) != "left") return false;
    // "Left the spare key ring hanging on the hook": a note's "I left",
    // the thing left, and where it is.
    if (IsWord(k + 1) && (ClassesAt(k + 1).Has(WC::kDet) || ClassesAt(k + 1).Has(WC::kPossessive)) &&
        (k == 0 || !IsWord(k - 1))) {
      for (size_t a = k + 2; a < k + 7 && IsWord(a); ++a) {
        const std::string& w = Lower(a);
        const bool participle = w.size() > 5 && absl::EndsWith(w, "ing") && !tokens_[a].capitalized &&
                                !ClassesAt(a).Has(WC::kPlaceHead) &&
                                !(IsWord(a + 1) && MatchAt(a + 1).classes.Has(WC::kPlaceHead));
        if (participle ||
            SV(w) == "on" || SV(w) == "under" || SV(w) == "inside" || SV(w) == "behind") {
          return true;
        }
      }
    }
    if (k == 0) return false;
    static const std::set<std::string> kBefore = {
        "i", "we", "you", "he", "she", "they", "someone", "somebody", "who", "that", "which",
        "was", "were", "been", "has", "have", "had", "just", "also", "is", "are", "be",
        "anyone", "everyone", "nobody", "people", "staff", "janitor", "cleaner", "guy"};
    static const std::set<std::string> kRelationAfter = {"on", "in", "under", "at", "by",
                                                         "next", "inside", "beside", "behind",
                                                         "lying", "sitting", "there", "over"};
    if (IsWord(k + 1) && kRelationAfter.count(Lower(k + 1)) && IsWord(k - 1) &&
        !ClassesAt(k - 1).Has(WC::kSidePrep) && !ClassesAt(k - 1).Has(WC::kPossessive) &&
        SV(Lower(k - 1)) != "the") {
      return true;
    }
    if (!kBefore.count(Lower(k - 1))) return false;
    const ClassSet n = ClassesAt(k + 1);
    return IsWord(k + 1) && !n.Has(WC::kSideNoun) && SV(Lower(k + 1)) != "of";
  }

  size_t TrySide(size_t i) {
    size_t k = i;
    // A side phrase with its own preposition: "in front of you", "behind
    // you", "straight ahead".
    if (const Lexicon::Match whole = MatchAt(i);
        whole.classes.Has(WC::kSide) && whole.length > 1) {
      const std::string value = lexicon_.ValueOf(Joined(i, whole.length), WC::kSide);
      if (!value.empty()) {
        Chunk s = Make(ChunkKind::kSide, i, i + whole.length);
        s.side = value == "left"    ? Side::kLeft
                 : value == "right" ? Side::kRight
                 : value == "front" ? Side::kFront
                 : value == "other" || value == "same" ? Side::kNone
                                    : Side::kBehind;
        if (value == "other" || value == "same") s.value = value;
        chunks_.push_back(std::move(s));
        return whole.length;
      }
    }
    // A relation phrase ("on the left of the desk") is a side only of the
    // corridor or the robot.
    const Lexicon::Match here = MatchAt(i);
    if (here.classes.Has(WC::kRelation) && !here.classes.Has(WC::kSide)) {
      const std::string& v = lexicon_.ValueOf(here.entries ? Joined(i, here.length) : "",
                                              WC::kRelation);
      if (v == "left" || v == "right") {
        size_t after = i + here.length;
        if (IsWord(after) && (SV(Lower(after)) == "the" || SV(Lower(after)) == "your")) ++after;
        const ClassSet c = ClassesAt(after);
        if (c.Has(WC::kCorridor) || SV(Lower(after)) == "you" || SV(Lower(after)) == "robot" ||
            SV(Lower(after)) == "me" || SV(Lower(after)) == "us") {
          size_t end = after + 1;
          Chunk s = Make(ChunkKind::kSide, i, end);
          s.side = v == "left" ? Side::kLeft : Side::kRight;
          chunks_.push_back(std::move(s));
          return end - i;
        }
        return 0;
      }
    }
    int preps = 0;
    while (preps < 2 && IsWord(k) && ClassesAt(k).Has(WC::kSidePrep)) {
      // "over on", "off to": at most two.
      ++k;
      ++preps;
    }
    bool determiner = false;
    if (IsWord(k) && (ClassesAt(k).Has(WC::kPossessive) || SV(Lower(k)) == "the")) {
      ++k;
      determiner = true;
    }
    // "along the ROBOT's left", "on the bot's right": the robot's own side.
    if (IsWord(k) && (SV(Lower(k)) == "robot" || SV(Lower(k)) == "bot") && IsWord(k + 1) &&
        SV(Lower(k + 1)) == "'s" && IsWord(k + 2) && ClassesAt(k + 2).Has(WC::kSide)) {
      k += 2;
      determiner = true;
    }
    // "on Pim's left", "to Sam's right": someone's own side, the robot's
    // or the person's who walks with it.
    if (preps > 0 && !determiner && IsWord(k) && tokens_[k].capitalized &&
        ClassesAt(k).Empty() && IsWord(k + 1) && SV(Lower(k + 1)) == "'s" && IsWord(k + 2) &&
        ClassesAt(k + 2).Has(WC::kSide) &&
        !(IsWord(k + 3) && MatchAt(k + 3).classes.Has(WC::kPlaceHead))) {
      k += 2;
      determiner = true;
    }
    if (!IsWord(k)) return 0;
    // "L side", "R-hand side", "R wall".
    if ((SV(Lower(k)) == "l" || SV(Lower(k)) == "r") && IsWord(k + 1) &&
        ClassesAt(k + 1).Has(WC::kSideNoun)) {
      size_t end = k + 1;
      while (IsWord(end) && ClassesAt(end).Has(WC::kSideNoun)) ++end;
      Chunk s = Make(ChunkKind::kSide, i, end);
      s.side = SV(Lower(k)) == "l" ? Side::kLeft : Side::kRight;
      chunks_.push_back(std::move(s));
      return end - i;
    }
    // "the left luggage room", "4. left workshop", "Left Annex" name a
    // room.
    const bool item_start = !chunks_.empty() && chunks_.back().kind == ChunkKind::kPosition &&
                            chunks_.back().item_marker;
    // Not "last on the left Dr. Haldane's Clinic": a side in lower case, then
    // a capitalised name.
    const bool name_follows = !tokens_[k].capitalized && IsWord(k + 1) && CapitalisedInside(k + 1);
    if (((determiner && SV(Lower(k - 1)) == "the" && !name_follows) || (preps == 0 && item_start) ||
                       (tokens_[k].capitalized && !caps_line_[k] && IsWord(k + 1) &&
                        tokens_[k + 1].capitalized && !tokens_[k + 1].line_start)) &&
        (OpenWord(k + 1) || (IsWord(k + 1) && MatchAt(k + 1).classes.Has(WC::kPlaceHead))) &&
        !ClassesAt(k + 1).Has(WC::kSideNoun)) {
      return 0;
    }
    // "then the Left Bank", "the Right Wing": capitalised inside a
    // sentence, with no preposition before it, a side word and the word
    // after it are a name, even a word that can follow a side ("bank").
    // Not a heading: "LEFT SIDE:", "Left Side: ...".
    auto all_caps = [&](size_t at) {
      bool upper = false;
      for (char ch : tokens_[at].text) {
        if (std::islower(static_cast<unsigned char>(ch))) return false;
        upper |= std::isupper(static_cast<unsigned char>(ch)) != 0;
      }
      return upper;
    };
    const bool heading = IsPunct(k + 2, Punct::kColon) || IsPunct(k + 2, Punct::kNewline) ||
                         (IsWord(k + 1) && all_caps(k) && all_caps(k + 1));
    if (preps == 0 && CapitalisedInside(k) && CapitalisedInside(k + 1) && !heading &&
        !(IsWord(k + 2) && (ClassesAt(k + 2).Has(WC::kSideNoun) || SV(Lower(k + 2)) == "of"))) {
      return 0;
    }
    Lexicon::Match m = MatchAt(k);
    if (!m.classes.Has(WC::kSide) && (preps > 0 || determiner) && ClassesAt(k).Has(WC::kSide)) {
      // "on your right there is ...": "right there" is no filler here.
      m.length = 1;
      m.classes = ClassesAt(k);
    }
    if (!m.classes.Has(WC::kSide)) return 0;
    // Relation phrases that start with the side word ("left of") win when
    // they are longer.
    if (m.classes.Has(WC::kRelation) && preps == 0 && !determiner) return 0;
    const std::string value = lexicon_.ValueOf(Joined(k, m.length), WC::kSide);
    if (value.empty()) return 0;
    if (value == "right" && m.length == 1 && preps == 0 && !determiner && IntensifyingRight(k)) {
      return 0;
    }
    if (value == "left" && m.length == 1 && preps == 0 && !determiner && VerbLeft(k)) return 0;
    size_t end = k + m.length;
    // "left-hand side", "left wall", "left side of the corridor".
    while (IsWord(end) && ClassesAt(end).Has(WC::kSideNoun)) ++end;
    // "West (left) elevation": the side in brackets, then its noun.
    if (end == k + m.length && k > 0 && IsPunct(k - 1, Punct::kOpen) && IsPunct(end, Punct::kClose) &&
        IsWord(end + 1) && ClassesAt(end + 1).Has(WC::kSideNoun)) {
      end += 2;
      while (IsWord(end) && ClassesAt(end).Has(WC::kSideNoun)) ++end;
    }
    if (IsWord(end) && SV(Lower(end)) == "of") {
      size_t a = end + 1;
      if (IsWord(a) && (SV(Lower(a)) == "the" || SV(Lower(a)) == "your" || SV(Lower(a)) == "this")) ++a;
      if (IsWord(a) && (ClassesAt(a).Has(WC::kCorridor) || SV(Lower(a)) == "you" ||
                        SV(Lower(a)) == "robot" || SV(Lower(a)) == "me")) {
        end = a + 1;
      }
    }
    Chunk s = Make(ChunkKind::kSide, i, end);
    s.side = value == "left"    ? Side::kLeft
             : value == "right" ? Side::kRight
             : value == "front" ? Side::kFront
             : value == "other" || value == "same" ? Side::kNone
                                : Side::kBehind;
    // "the other side", "the same side": the reader knows which that is.
    if (value == "other" || value == "same") s.value = value;
    chunks_.push_back(std::move(s));
    return end - i;
  }

  std::string Joined(size_t k, int n) const {
    std::vector<std::string> w;
    for (int a = 0; a < n && k + a < tokens_.size(); ++a) w.push_back(tokens_[k + a].lower);
    return absl::StrJoin(w, " ");
  }

  // Only words that are no name alone ("new", "order"): open class.
  // Words of a name's kind only: they describe, and can be part of a name.
  static bool OnlyNotName(ClassSet c) {
    ClassSet rest = c;
    return (c.Has(WC::kNotName) || c.Has(WC::kPraise)) &&
           Without(Without(rest, WC::kNotName), WC::kPraise).Empty();
  }
  static ClassSet& Without(ClassSet& c, WC w) {
    c.Remove(w);
    return c;
  }

  // A word that can only be part of a name here.
  bool OpenWord(size_t k) const {
    if (!IsWord(k) || tokens_[k].is_number || SV(tokens_[k].lower) == "i") return false;
    const ClassSet c = MatchAt(k).classes;
    if (c.Empty() || OnlyNotName(c)) return true;
    if (CapitalisedInside(k) && !IsStructural(c) && !c.Has(WC::kDoor)) return true;
    return false;
  }

  // Door words after a position: "the second door", "the last one".
  size_t SkipDoorWords(size_t k) const {
    while (IsWord(k) && ClassesAt(k).Has(WC::kDoor) && !tokens_[k].capitalized) {
      // "room B" after a position is a name ("the first room B"): stop
      // before a room that takes a code.
      if (IsWord(k + 1) && (tokens_[k + 1].digits || IsRoomCode(tokens_[k + 1].text) ||
                            (tokens_[k + 1].text.size() == 1 && tokens_[k + 1].capitalized))) {
        break;
      }
      ++k;
    }
    // "the second door on your left": the side is a chunk of its own.
    return k;
  }

  size_t TryPosition(size_t i) {
    size_t k = i;
    // "the very last", "the one before the last": a phrase of its own.
    const ClassSet whole = MatchAt(i).classes;
    const bool phrase_here = whole.Has(WC::kLast) || whole.Has(WC::kBeforeLast) ||
                             whole.Has(WC::kOrdinal) || whole.Has(WC::kMiddle);
    if (!phrase_here && (SV(Lower(k)) == "the" || SV(Lower(k)) == "your" || SV(Lower(k)) == "its")) ++k;
    if (!IsWord(k)) return 0;
    const Lexicon::Match m = MatchAt(k);
    if (!m.classes.Has(WC::kBeforeLast) && !m.classes.Has(WC::kLast) &&
        !m.classes.Has(WC::kMiddle) && !m.classes.Has(WC::kOrdinal) &&
        !m.classes.Has(WC::kDoor) && !m.classes.Has(WC::kNumberWord)) {
      return 0;
    }
    const std::string phrase = Joined(k, m.length);
    // "the Centre's flagship space": an owner, not the middle.
    if (IsWord(k + m.length) && SV(Lower(k + m.length)) == "'s") return 0;
    int position = 0;
    bool middle = false;
    if (m.classes.Has(WC::kBeforeLast)) {
      position = -2;
    } else if (m.classes.Has(WC::kLast)) {
      position = -1;
    } else if (m.classes.Has(WC::kMiddle)) {
      middle = true;
    } else if (m.classes.Has(WC::kOrdinal)) {
      std::string value = lexicon_.ValueOf(phrase, WC::kOrdinal);
      if (!absl::SimpleAtoi(value, &position)) return 0;
    } else if (m.classes.Has(WC::kDoor) && IsWord(k + 1)) {
      // "door 3", "door number 3", "door #3", "door one".
      size_t a = k + 1;
      if (ClassesAt(a).Has(WC::kNumberWord)) ++a;
      if (IsPunct(a, Punct::kHash)) ++a;
      if (IsWord(a) && tokens_[a].is_number && !markers_[a] &&
          (SV(Lower(k)) == "door" || SV(Lower(k)) == "doors" || SV(Lower(k)) == "entrance" ||
           SV(Lower(k)) == "doorway" || SV(Lower(k)) == "pair" || SV(Lower(k)) == "position" ||
           SV(Lower(k)) == "slot" || a > k + 1)) {
        Chunk c = Make(ChunkKind::kPosition, i, a + 1);
        if (SV(Lower(k)) == "pair") c.value = "pair";
        // A door number no floor has ("door 2147483647") places nothing.
        const bool plausible = tokens_[a].value >= 1 && tokens_[a].value <= 99 &&
                               std::floor(tokens_[a].value) == tokens_[a].value;
        c.position = plausible ? static_cast<int>(tokens_[a].value) : 0;
        c.door_number = plausible;
        if (!plausible) c.kind = ChunkKind::kOther;
        chunks_.push_back(std::move(c));
        return a + 1 - i;
      }
      return 0;
    } else if (m.classes.Has(WC::kNumberWord) && IsWord(k + m.length) &&
               tokens_[k + m.length].is_number) {
      // "number 3", "no. 3"
      const Token& n = tokens_[k + m.length];
      if (n.value < 1 || n.value > 99 || std::floor(n.value) != n.value) return 0;
      Chunk c = Make(ChunkKind::kPosition, i, k + m.length + 1);
      c.position = static_cast<int>(n.value);
      c.door_number = true;
      chunks_.push_back(std::move(c));
      return k + m.length + 1 - i;
    } else {
      return 0;
    }
    size_t end = k + m.length;
    // "the 8th floor", "the second level": which floor, no door.
    if (position > 0 && IsWord(end) && ClassesAt(end).Has(WC::kBuilding)) {
      chunks_.push_back(Make(ChunkKind::kOther, i, end + 1));
      return end + 1 - i;
    }
    // A word such as "first" inside a name: "the first aid room", "Last
    // Chance Saloon".
    // ... but not "the first R&D 1" (a position before a name in capitals)
    // nor "would first pass the mailroom" (before a verb and its object).
    bool inside_name = m.length == 1 &&
                       (OpenWord(end) || (IsWord(end) && tokens_[end].capitalized &&
                                          tokens_[k].capitalized && !tokens_[k].line_start));
    if (inside_name && OpenWord(end) && tokens_[end].capitalized && !tokens_[k].capitalized) {
      inside_name = false;
    }
    if (inside_name) {
      size_t a = end;
      while (OpenWord(a)) ++a;
      if (IsWord(a) && (ClassesAt(a).Has(WC::kDet) || ClassesAt(a).Has(WC::kPossessive))) {
        inside_name = false;
      }
    }
    if (inside_name) return 0;
    if (m.length == 1 && IsWord(end) && !ClassesAt(end).Has(WC::kDoor) &&
        (ClassesAt(end).Has(WC::kPlaceHead) || ClassesAt(end).Has(WC::kFurniture)) &&
        (OpenWord(end + 1) || ClassesAt(end + 1).Has(WC::kPlaceHead))) {
      return 0;  // "the first floor kitchen"
    }
    // "only" is a position only before a door word or a name's end: "the
    // only room", "the only one"; "only the bathroom" is a filler.
    if (phrase == "only" || phrase == "sole" || phrase == "single" || phrase == "lone") {
      if (!IsWord(end) || !(ClassesAt(end).Has(WC::kDoor) || ClassesAt(end).Has(WC::kPlaceHead))) {
        return 0;
      }
    }
    // "the third from the end", "second from last".
    if (position > 0 && IsWord(end) && SV(Lower(end)) == "from") {
      size_t a = end + 1;
      if (SV(Lower(a)) == "the") ++a;
      if (SV(Lower(a)) == "end" || SV(Lower(a)) == "last" || SV(Lower(a)) == "back" ||
          (SV(Lower(a)) == "far" && SV(Lower(a + 1)) == "end")) {
        position = -position;
        end = (SV(Lower(a)) == "far" ? a + 2 : a + 1);
      }
    }
    const size_t before_doors = end;
    end = SkipDoorWords(end);
    if (position > 0 && end == before_doors && IsWord(end) && SV(Lower(end)) == "from") {
      // "the second from the end" after the door word.
    }
    if (position > 0 && IsWord(end) && SV(Lower(end)) == "from") {
      size_t a = end + 1;
      if (SV(Lower(a)) == "the") ++a;
      if (SV(Lower(a)) == "end" || SV(Lower(a)) == "last" || SV(Lower(a)) == "back" ||
          (SV(Lower(a)) == "far" && SV(Lower(a + 1)) == "end")) {
        position = -position;
        end = (SV(Lower(a)) == "far" ? a + 2 : a + 1);
      }
    }
    Chunk c = Make(ChunkKind::kPosition, i, end);
    c.position = position;
    c.middle = middle;
    // "the second pair (of doors)": the second on both sides.
    for (size_t w = before_doors; w < end; ++w) {
      if (SV(Lower(w)) == "pair" || SV(Lower(w)) == "pairs") c.value = "pair";
    }
    chunks_.push_back(std::move(c));
    return end - i;
  }

  // "L1: the kitchen", "R2 = lab", "left1", "left_2": a side and a position
  // in one key.
  size_t TryKeySlot(size_t i) {
    const Token& t = tokens_[i];
    // "L: F-9, then the moose room. R: Nadia's office": a side's key.
    if (IsWord(i) && (t.text == "L" || t.text == "R") && IsPunct(i + 1, Punct::kColon) &&
        AtClauseStart()) {
      Chunk s = Make(ChunkKind::kSide, i, i + 1);
      s.side = t.text == "L" ? Side::kLeft : Side::kRight;
      chunks_.push_back(std::move(s));
      return 1;
    }
    if (!IsWord(i) || t.lower.size() < 2 || (t.lower[0] != 'l' && t.lower[0] != 'r') ||
        !std::isdigit(static_cast<unsigned char>(t.lower.back()))) {
      return 0;
    }
    std::string w = t.lower;
    Side side = Side::kNone;
    std::string digits;
    for (const auto& [prefix, s] : std::vector<std::pair<std::string, Side>>{
             {"left", Side::kLeft}, {"right", Side::kRight}, {"l", Side::kLeft},
             {"r", Side::kRight}}) {
      if (absl::StartsWith(w, prefix)) {
        std::string rest = w.substr(prefix.size());
        if (!rest.empty() && rest[0] == '-') rest = rest.substr(1);
        if (!rest.empty() && std::all_of(rest.begin(), rest.end(), ::isdigit)) {
          side = s;
          digits = rest;
          break;
        }
      }
    }
    if (side == Side::kNone) return 0;
    // Only as a key: at a clause start or before ":", "=", "-", ")".
    const bool key = AtClauseStart() || IsPunct(i + 1, Punct::kColon) ||
                     IsPunct(i + 1, Punct::kEquals) || IsPunct(i + 1, Punct::kDash) ||
                     IsPunct(i + 1, Punct::kArrow) || IsPunct(i + 1, Punct::kClose);
    if (!key || digits.size() > 2) return 0;
    Chunk s = Make(ChunkKind::kSide, i, i + 1);
    s.side = side;
    chunks_.push_back(std::move(s));
    Chunk p = Make(ChunkKind::kPosition, i, i + 1);
    p.position = std::stoi(digits);
    p.door_number = false;
    chunks_.push_back(std::move(p));
    return 1;
  }

  // A number and its unit.
  bool ReadLength(size_t* k, double* metres, bool* has_unit, bool* area_unit) const {
    if (!IsWord(*k) || !tokens_[*k].is_number) return false;
    double value = tokens_[*k].value;
    size_t a = *k + 1;
    *has_unit = false;
    *area_unit = false;
    double factor = 1;
    const Lexicon::Match m = MatchAt(a);
    const std::string phrase = Joined(a, m.length);
    if (m.classes.Has(WC::kAreaUnit)) {
      absl::SimpleAtod(lexicon_.ValueOf(phrase, WC::kAreaUnit), &factor);
      *area_unit = true;
      *has_unit = true;
      a += m.length;
    } else if (m.classes.Has(WC::kUnit)) {
      absl::SimpleAtod(lexicon_.ValueOf(phrase, WC::kUnit), &factor);
      *has_unit = true;
      a += m.length;
      // "5 meters squared"
      if (SV(Lower(a)) == "squared" || SV(Lower(a)) == "square") {
        *area_unit = true;
        factor *= factor;
        ++a;
      }
    }
    *metres = value * factor;
    *k = a;
    return true;
  }

  size_t TrySize(size_t i) {
    size_t k = i;
    bool approximate = false;
    while (IsWord(k) && !tokens_[k].is_number && MatchAt(k).classes.Has(WC::kApprox)) {
      const Lexicon::Match m = MatchAt(k);
      k += m.length;
      approximate = true;
    }
    if (!IsWord(k) || !tokens_[k].is_number || markers_[k]) return 0;
    size_t a = k;
    double first = 0, second = 0;
    bool unit1 = false, area1 = false, unit2 = false, area2 = false;
    ReadLength(&a, &first, &unit1, &area1);
    if (SV(Lower(a)) != "long" && SV(Lower(a)) != "wide" && SV(Lower(a)) != "deep") a = SkipSizeWords(a, k);
    // "five metres on each side", "5 m square": a square room.
    if (unit1 && !area1 &&
        ((SV(Lower(a)) == "on" && SV(Lower(a + 1)) == "each" && SV(Lower(a + 2)) == "side") ||
         (SV(Lower(a)) == "each" && (SV(Lower(a + 1)) == "side" || SV(Lower(a + 1)) == "way")) ||
         SV(Lower(a)) == "square")) {
      const size_t end = SV(Lower(a)) == "square" ? a + 1 : SV(Lower(a)) == "on" ? a + 3 : a + 2;
      Chunk c = Make(ChunkKind::kSize, i, end);
      c.width = c.length = first;
      c.area = first * first;
      c.approximate = approximate;
      if (first < 0.5 || first > 100) return 0;
      chunks_.push_back(std::move(c));
      return end - i;
    }
    // "long"/"wide" after the first number: "4 m long and 5 m wide", "5 m
    // frontage x 4 m depth".
    bool first_long = false, first_wide = false;
    if (SV(Lower(a)) == "long" || SV(Lower(a)) == "deep" || SV(Lower(a)) == "depth" || SV(Lower(a)) == "length") {
      first_long = true, ++a;
    } else if (SV(Lower(a)) == "wide" || SV(Lower(a)) == "across" || SV(Lower(a)) == "width" ||
               SV(Lower(a)) == "frontage") {
      first_wide = true, ++a;
    }
    if (area1) {
      Chunk c = Make(ChunkKind::kSize, i, a);
      c.area = first;
      c.approximate = approximate || ApproxAfter(a);
      if (first < 0.5 || first > 5000) return 0;
      chunks_.push_back(std::move(c));
      return SkipApproxAfter(a) - i;
    }
    size_t b = a;
    const std::string by = Lower(b);
    const bool by_word = by == "by" || by == "x" || by == "times" || by == "*" ||
                         ((by == "on" || by == "for") && (unit1 || IsUnitAfterNumber(b + 1))) ||
                         ((by == "and" || IsPunct(b, Punct::kComma)) && (first_long || first_wide));
    if (!by_word) return 0;
    ++b;
    while (IsWord(b) && !tokens_[b].is_number && MatchAt(b).classes.Has(WC::kApprox)) {
      b += MatchAt(b).length;
      approximate = true;
    }
    if (!IsWord(b) || !tokens_[b].is_number) return 0;
    size_t c_end = b;
    ReadLength(&c_end, &second, &unit2, &area2);
    if (area2) return 0;
    c_end = SkipSizeWords(c_end, b);
    if (SV(Lower(c_end)) == "long" || SV(Lower(c_end)) == "deep" || SV(Lower(c_end)) == "wide" ||
        SV(Lower(c_end)) == "across" || SV(Lower(c_end)) == "depth" || SV(Lower(c_end)) == "width" ||
        SV(Lower(c_end)) == "length" || SV(Lower(c_end)) == "frontage") {
      ++c_end;
    }
    // A unit given once applies to both: "5 by 4 meters", "5 m x 4".
    if (unit2 && !unit1) first = first * (second / tokens_[b].value);
    if (unit1 && !unit2) second = second * (first / tokens_[k].value);
    if (first < 0.3 || first > 200 || second < 0.3 || second > 200) return 0;
    // Two numbers with no unit read as a size only when they look like one.
    if (!unit1 && !unit2 && (first > 60 || second > 60)) return 0;
    Chunk c = Make(ChunkKind::kSize, i, c_end);
    // "4 m long and 5 m wide": the long one is the length.
    if (first_long) std::swap(first, second);
    c.width = first;
    c.length = second;
    c.area = first * second;
    c.approximate = approximate || ApproxAfter(c_end);
    chunks_.push_back(std::move(c));
    return SkipApproxAfter(c_end) - i;
  }
  // Words a size may carry after a length: "(5)" repeating the number,
  // "along the corridor", "in depth".
  size_t SkipSizeWords(size_t k, size_t number) const {
    if (IsPunct(k, Punct::kOpen) && IsWord(k + 1) && tokens_[k + 1].is_number &&
        tokens_[k + 1].value == tokens_[number].value && IsPunct(k + 2, Punct::kClose)) {
      k += 3;
      // The unit after the repeated number: "five (5) metres".
      if (IsWord(k) && MatchAt(k).classes.Has(WC::kUnit)) k += MatchAt(k).length;
    }
    static const std::vector<std::vector<std::string>> kPhrases = {
        {"along", "the", "corridor"}, {"along", "the", "hall"}, {"along", "the", "hallway"},
        {"along", "the", "wall"},     {"in", "depth"},          {"in", "width"},
        {"in", "length"},             {"in", "size"}};
    for (const auto& phrase : kPhrases) {
      bool all = true;
      for (size_t a = 0; a < phrase.size(); ++a) all &= Lower(k + a) == phrase[a];
      if (all) return k + phrase.size();
    }
    return k;
  }
  bool IsUnitAfterNumber(size_t k) const {
    return IsWord(k) && tokens_[k].is_number && IsWord(k + 1) &&
           (MatchAt(k + 1).classes.Has(WC::kUnit) || MatchAt(k + 1).classes.Has(WC::kAreaUnit));
  }
  bool ApproxAfter(size_t k) const {
    return SV(Lower(k)) == "ish" || SV(Lower(k)) == "-ish" ||
           (SV(Lower(k)) == "or" && SV(Lower(k + 1)) == "so") || SV(Lower(k)) == "approximately" ||
           SV(Lower(k)) == "roughly" || SV(Lower(k)) == "give";
  }
  size_t SkipApproxAfter(size_t k) const {
    if (SV(Lower(k)) == "ish" || SV(Lower(k)) == "-ish") return k + 1;
    if (SV(Lower(k)) == "or" && SV(Lower(k + 1)) == "so") return k + 2;
    if (SV(Lower(k)) == "approximately" || SV(Lower(k)) == "roughly") return k + 1;
    if (SV(Lower(k)) == "give" && SV(Lower(k + 1)) == "or" && SV(Lower(k + 2)) == "take") return k + 3;
    return k;
  }

  // "three rooms", "2 doors", "four are on your left", "one on the right".
  size_t TryCount(size_t i) {
    size_t k = i;
    // "only 2 rooms", "just three doors": the count is the number on.
    if (IsWord(k) && (SV(Lower(k)) == "only" || SV(Lower(k)) == "just") && IsWord(k + 1) &&
        tokens_[k + 1].is_number) {
      ++k;
    }
    if (!IsWord(k) || !tokens_[k].is_number || markers_[k]) return 0;
    const double value = tokens_[k].value;
    if (value < 0 || value > 50 || std::floor(value) != value) return 0;
    size_t a = k + 1;
    // "three more rooms", "two other doors", "3 small rooms".
    while (IsWord(a) && (SV(Lower(a)) == "more" || SV(Lower(a)) == "other" || SV(Lower(a)) == "small" ||
                         SV(Lower(a)) == "big" || SV(Lower(a)) == "large" || SV(Lower(a)) == "separate" ||
                         SV(Lower(a)) == "different" || SV(Lower(a)) == "further" ||
                         SV(Lower(a)) == "additional" || SV(Lower(a)) == "main")) {
      ++a;
    }
    const Lexicon::Match m = MatchAt(a);
    const bool noun = m.classes.Has(WC::kCountNoun) ||
                      (IsWord(a) && absl::EndsWith(Lower(a), "s") && !tokens_[a].capitalized &&
                       (ClassesAt(a).Has(WC::kPlaceHead) || ClassesAt(a).Has(WC::kDoor)));
    if (noun) {
      size_t end = a + m.length;
      if (m.length == 0) end = a + 1;
      // "rooms in total"
      if (SV(Lower(end)) == "in" && SV(Lower(end + 1)) == "total") end += 2;
      Chunk c = Make(ChunkKind::kCount, k, end);
      c.count = static_cast<int>(value);
      chunks_.push_back(std::move(c));
      return end - i;
    }
    // "On your left side have 4 room.": above one, a singular room word
    // that nothing names counts rooms (a writer whose language has no
    // plural).
    // "1 room on LH side, 4 rooms on RH side": one, and its side.
    if (value == 1 && IsWord(a) && (SV(Lower(a)) == "room" || SV(Lower(a)) == "door") &&
        IsWord(a + 1) && ClassesAt(a + 1).Has(WC::kSidePrep) && !IsRoomNumberContext(i)) {
      size_t s = a + 2;
      if (IsWord(s) && (SV(Lower(s)) == "the" || ClassesAt(s).Has(WC::kPossessive))) ++s;
      if (IsWord(s) && ClassesAt(s).Has(WC::kSide)) {
        Chunk c = Make(ChunkKind::kCount, k, a + 1);
        c.count = 1;
        chunks_.push_back(std::move(c));
        return a + 1 - i;
      }
    }
    if (value > 1 && IsWord(a) &&
        (SV(Lower(a)) == "room" || SV(Lower(a)) == "door" || SV(Lower(a)) == "office") &&
        (!IsWord(a + 1) || MatchAt(a + 1).classes.Has(WC::kSidePrep)) &&
        !IsRoomNumberContext(i)) {
      Chunk c = Make(ChunkKind::kCount, k, a + 1);
      c.count = static_cast<int>(value);
      chunks_.push_back(std::move(c));
      return a + 1 - i;
    }
    // "one room", "a single door": one room is a count only when nothing
    // names it ("one room on the right").
    if ((value == 1) && IsWord(a) && (SV(Lower(a)) == "room" || SV(Lower(a)) == "door") &&
        !IsWord(a + 1)) {
      Chunk c = Make(ChunkKind::kCount, k, a + 1);
      c.count = 1;
      chunks_.push_back(std::move(c));
      return a + 1 - i;
    }
    // "Four are on your left", "three on the right", "the left has four:".
    const ClassSet next = MatchAt(a).classes;
    const bool side_follows = next.Has(WC::kSidePrep) || next.Has(WC::kSide) ||
                              next.Has(WC::kCopula);
    const bool at_end = !IsWord(a) || IsPunct(a, Punct::kColon);
    if (!tokens_[k].digits || value <= 12) {
      if ((side_follows && !IsRoomNumberContext(i)) ||
          (at_end && !chunks_.empty() &&
           (chunks_.back().kind == ChunkKind::kExist || chunks_.back().kind == ChunkKind::kSide))) {
        if (side_follows) {
          // "one on the right" / "four are on your left": a count when a side
          // comes right after.
          size_t b = a;
          if (next.Has(WC::kCopula)) b += MatchAt(a).length;
          const bool side = MatchAt(b).classes.Has(WC::kSidePrep) ||
                            MatchAt(b).classes.Has(WC::kSide);
          if (!side) return 0;
          // "4 on the left is the Isolation Ward": one room, the fourth.
          if (!next.Has(WC::kCopula) && value >= 1 && tokens_[k].digits) {
            size_t s = b;
            for (int n = 0; n < 4 && IsWord(s) && !ClassesAt(s).Has(WC::kSide);
                 ++n)
              ++s;
            if (IsWord(s) && ClassesAt(s).Has(WC::kSide) && IsWord(s + 1) &&
                SV(Lower(s + 1)) == "is") {
              Chunk c = Make(ChunkKind::kPosition, k, k + 1);
              c.position = static_cast<int>(value);
              chunks_.push_back(std::move(c));
              return k + 1 - i;
            }
          }
        }
        Chunk c = Make(ChunkKind::kCount, k, a);
        c.count = static_cast<int>(value);
        chunks_.push_back(std::move(c));
        return a - i;
      }
    }
    return 0;
  }
  // After "room", a number names the room.
  bool IsRoomNumberContext(size_t i) const {
    return !chunks_.empty() && chunks_.back().kind == ChunkKind::kName &&
           chunks_.back().last == static_cast<int>(i);
  }

  // Frame words: "is", "there is", "also known as"...
  size_t TryFrameWord(size_t i, const Lexicon::Match& match) {
    const ClassSet c = match.classes;
    if (c.Empty()) {
      if (SV(Lower(i)) == "'s") return PossessiveOrIs(i);
      return 0;
    }
    const size_t n = match.length;
    auto emit = [&](ChunkKind kind) {
      chunks_.push_back(Make(kind, i, i + n));
      return n;
    };
    const bool after_name = !chunks_.empty() && chunks_.back().kind == ChunkKind::kName;
    // A capitalised word of a soft class inside a sentence is a name's.
    if (CapitalisedInside(i) && !IsStructural(c) && n == 1) return 0;
    // "Location: corridor": a one-word key only before a colon.
    if (c.Has(WC::kHere) && (n > 1 || (AtClauseStart() && (IsPunct(i + n, Punct::kColon) ||
                                                           IsPunct(i + n, Punct::kDash) ||
                                                           IsPunct(i + n, Punct::kEquals))))) {
      return emit(ChunkKind::kHere);
    }
    if (c.Has(WC::kThisPlace)) return emit(ChunkKind::kThisPlace);
    // "Object: pen, desk, room A", "Size: ...", "Alias: ...": a key.
    if (c.Has(WC::kLabel) && AtClauseStart() &&
        (IsPunct(i + n, Punct::kColon) || IsPunct(i + n, Punct::kDash) ||
         IsPunct(i + n, Punct::kEquals) || IsPunct(i + n, Punct::kArrow))) {
      Chunk l = Make(ChunkKind::kLabel, i, i + n);
      l.value = lexicon_.ValueOf(Joined(i, n), WC::kLabel);
      chunks_.push_back(std::move(l));
      return n;
    }
    if (c.Has(WC::kFarEnd)) return emit(ChunkKind::kFarEnd);
    if (c.Has(WC::kNearEnd) && n > 1) return emit(ChunkKind::kNearEnd);
    if (c.Has(WC::kParity) && (n > 1 || NextHasDoorOrSide(i + n))) {
      Chunk p = Make(ChunkKind::kParity, i, i + n);
      p.value = absl::StrContains(p.lower, "odd") || absl::StrContains(p.lower, "uneven")
                    ? "odd"
                    : "even";
      chunks_.push_back(std::move(p));
      return n;
    }
    if (c.Has(WC::kAliasOf)) {
      // "the den is another name for room A": the reverse of an alias.
      Chunk a = Make(ChunkKind::kAlias, i, i + n);
      a.value = "reverse";
      chunks_.push_back(std::move(a));
      return n;
    }
    if (c.Has(WC::kAlias) && lexicon_.ValueOf(Joined(i, n), WC::kAlias) == "same") {
      // "X and Y are the same room"
      Chunk a = Make(ChunkKind::kAlias, i, i + n);
      a.value = "same";
      chunks_.push_back(std::move(a));
      return n;
    }
    if (c.Has(WC::kAlias)) {
      // "or" and "also" name something else only between two names.
      if (match.length == 1 && (SV(Lower(i)) == "or" || SV(Lower(i)) == "also")) {
        if (after_name && StartsName(i + 1)) return emit(ChunkKind::kAlias);
        if (SV(Lower(i)) == "or") return emit(ChunkKind::kConj);
        return 1;  // "also" is a filler here
      }
      // "alias:" as a label.
      return emit(ChunkKind::kAlias);
    }
    if (c.Has(WC::kCalled)) return emit(ChunkKind::kCalled);
    if (c.Has(WC::kExist)) return emit(ChunkKind::kExist);
    if (c.Has(WC::kOpposite) && !c.Has(WC::kRelation)) return emit(ChunkKind::kOpposite);
    if (c.Has(WC::kBetween)) return emit(ChunkKind::kBetween);
    if (c.Has(WC::kEndOf)) return emit(ChunkKind::kEndOf);
    if (c.Has(WC::kSequence) && !(c.Has(WC::kAfter) && StartsName(i + n))) {
      return emit(ChunkKind::kSequence);
    }
    if (c.Has(WC::kAfter) && !c.Has(WC::kRelation)) return emit(ChunkKind::kAfter);
    if (c.Has(WC::kBefore) && !c.Has(WC::kRelation)) return emit(ChunkKind::kBefore);
    if (c.Has(WC::kRelation)) {
      Chunk r = Make(ChunkKind::kRelation, i, i + n);
      r.relation = RelationOf(lexicon_.ValueOf(Joined(i, n), WC::kRelation));
      chunks_.push_back(std::move(r));
      return n;
    }
    if (c.Has(WC::kNextTo)) return emit(ChunkKind::kNextTo);
    if (c.Has(WC::kOpposite)) return emit(ChunkKind::kOpposite);
    if (c.Has(WC::kImperative) && AtClauseStart() && !c.Has(WC::kPlaceHead)) {
      return emit(ChunkKind::kImperative);
    }
    if (c.Has(WC::kCopula)) return emit(ChunkKind::kCopula);
    if (c.Has(WC::kQuestion) && AtSentenceStart()) return emit(ChunkKind::kQuestion);
    if (c.Has(WC::kImperative) && !c.Has(WC::kPlaceHead)) {
      return emit(ChunkKind::kImperative);
    }
    if (c.Has(WC::kLook) && !c.Has(WC::kPlaceHead)) return emit(ChunkKind::kLook);
    if (c.Has(WC::kYes) && (AtClauseStart() || NextIsBoundary(i + n))) return emit(ChunkKind::kYes);
    if (c.Has(WC::kNo) && (AtClauseStart() || NextIsBoundary(i + n)) &&
        !(IsWord(i + n) && tokens_[i + n].is_number)) {
      return emit(ChunkKind::kNo);
    }
    if (c.Has(WC::kNo) && SV(Lower(i)) == "no" && !(IsWord(i + 1) && tokens_[i + 1].is_number)) {
      return emit(ChunkKind::kNegation);
    }
    if (c.Has(WC::kNegation)) return emit(ChunkKind::kNegation);
    if (c.Has(WC::kPronoun) && !StartsNameAfterDet(i, n)) return emit(ChunkKind::kPronoun);
    if (c.Has(WC::kConj)) return emit(ChunkKind::kConj);
    if (c.Has(WC::kVerb) && !c.Has(WC::kPlaceHead) && !c.Has(WC::kFurniture)) {
      return emit(ChunkKind::kVerb);
    }
    if (c.Has(WC::kFiller) && !c.Has(WC::kPlaceHead)) return n;
    // An interjection inside a sentence goes only where no name can go on.
    if (c.Has(WC::kInterjection) && !c.Has(WC::kPlaceHead) && !StartsName(i + n) &&
        !MatchAt(i + n).classes.Has(WC::kPlaceHead)) {
      return n;
    }
    return 0;
  }

  // "this one" / "that room" are pronouns; "that kitchen" is not.
  bool StartsNameAfterDet(size_t i, size_t n) const {
    if (n != 1) return false;
    const std::string& w = Lower(i);
    if (SV(w) != "that" && SV(w) != "this" && SV(w) != "these" && SV(w) != "those") return false;
    // "before that Quarry", "after this the gym": the place told before.
    if (i > 0 && IsWord(i - 1) &&
        (SV(Lower(i - 1)) == "before" || SV(Lower(i - 1)) == "after" || SV(Lower(i - 1)) == "past" ||
         SV(Lower(i - 1)) == "beyond") &&
        !(IsWord(i + 1) && ClassesAt(i + 1).Has(WC::kPlaceHead))) {
      return false;
    }
    return OpenWord(i + 1) || (IsWord(i + 1) && ClassesAt(i + 1).Has(WC::kPlaceHead) &&
                               !ClassesAt(i + 1).Has(WC::kDoor));
  }

  bool NextHasDoorOrSide(size_t k) const {
    for (size_t a = k; a < k + 4 && a < tokens_.size(); ++a) {
      const ClassSet c = ClassesAt(a);
      if (c.Has(WC::kDoor) || c.Has(WC::kSide) || c.Has(WC::kSidePrep) ||
          c.Has(WC::kCountNoun) || c.Has(WC::kCopula)) {
        return true;
      }
    }
    return false;
  }

  static v1::RelationWord RelationOf(const std::string& v) {
    if (v == "on") return v1::RELATION_ON;
    if (v == "top") return v1::RELATION_TOP;
    if (v == "in") return v1::RELATION_IN;
    if (v == "inside") return v1::RELATION_INSIDE;
    if (v == "at") return v1::RELATION_AT;
    if (v == "under") return v1::RELATION_UNDER;
    if (v == "over") return v1::RELATION_OVER;
    if (v == "next_to") return v1::RELATION_NEXT_TO;
    if (v == "near") return v1::RELATION_NEAR;
    if (v == "behind") return v1::RELATION_BEHIND;
    if (v == "in_front_of") return v1::RELATION_IN_FRONT_OF;
    if (v == "left") return v1::RELATION_LEFT;
    if (v == "right") return v1::RELATION_RIGHT;
    if (v == "against") return v1::RELATION_NEXT_TO;
    return v1::RELATION_WORD_UNSPECIFIED;
  }

  // A name can start at k (after an optional article).
  bool StartsName(size_t k) const {
    if (IsPunct(k, Punct::kQuote)) return true;
    if (IsWord(k) && (SV(Lower(k)) == "the" || SV(Lower(k)) == "a" || SV(Lower(k)) == "an")) ++k;
    if (!IsWord(k)) return false;
    const ClassSet c = MatchAt(k).classes;
    return OpenWord(k) || tokens_[k].is_number || IsRoomCode(tokens_[k].text) ||
           (c.Has(WC::kPlaceHead) && !c.Has(WC::kDoor)) || c.Has(WC::kFurniture) ||
           c.Has(WC::kCorridor) || tokens_[k].capitalized;
  }

  // "John's office": a possessive; "the lab's on the left": is.
  size_t PossessiveOrIs(size_t i) {
    chunks_.push_back(Make(ChunkKind::kCopula, i, i + 1));
    return 1;
  }

  // ---- names

  bool NameWordAt(size_t k, size_t start, bool* is_code) const {
    *is_code = false;
    if (!IsWord(k)) return false;
    const Token& t = tokens_[k];
    if (markers_[k]) return false;
    const ClassSet c = MatchAt(k).classes;
    const bool first = k == start;
    // "Sharma Ji's office I think": after a word in lower case "I" is the
    // speaker ("Meeting Room I" is a name's numeral).
    if (!first && t.text == "I" && !tokens_[k - 1].capitalized) return false;
    // After a code ("room A", "lab 3") a name goes on only with a place
    // word: "room D 5x4 m" is room D and a size, "room A John's office" two
    // names.
    if (!first && k > start + 1) {
      const Token& prev = tokens_[k - 1];
      const bool prev_code = prev.digits || IsRoomCode(prev.text) ||
                             (prev.text.size() == 1 && std::isalpha(static_cast<unsigned char>(prev.text[0])) &&
                              k - 1 > start);
      // "Tier 2 Support", "Studio 5 East": a capitalised name goes on
      // across its number ("Room 4 Anna's office" is two names).
      const bool capitalised_across = prev_code && tokens_[k - 2].capitalized &&
                                      CapitalisedInside(k) && t.capitalized && !IsStructural(c) &&
                                      !c.Has(WC::kDoor) &&
                                      !(k + 1 < tokens_.size() && SV(Lower(k + 1)) == "'s");
      if (prev_code && !c.Has(WC::kPlaceHead) && !capitalised_across) return false;
    }
    // "the count shed", "the drop zone": after "the", a word that could be
    // a verb is a name's word when a place word follows it, or a noun
    // that ends the item ("we call it the think tank.").
    if (first && k > 0 && SV(Lower(k - 1)) == "the" && c.Has(WC::kVerb) && !t.capitalized &&
        IsWord(k + 1) &&
        (MatchAt(k + 1).classes.Has(WC::kPlaceHead) ||
         (MatchAt(k + 1).classes.Empty() && !tokens_[k + 1].is_number && ItemEndsAt(k + 2)))) {
      ClassSet rest = c;
      if (Without(rest, WC::kVerb).Empty()) return true;
    }
    // A number that starts a size ("5 x 4") is no part of a name.
    if (t.is_number && IsWord(k + 1) && (SV(Lower(k + 1)) == "x" || SV(Lower(k + 1)) == "by") &&
        IsWord(k + 2) && tokens_[k + 2].is_number) {
      return false;
    }
    // Numbers and codes: after a word that takes them, or as the name.
    if (t.is_number || IsRoomCode(t.text)) {
      if (!t.digits && !first) {
        // "room twelve" / "lab two"; "Gallery 2B", "Archive One" in
        // capitals.
        return TakesCode(Lower(k - 1)) ||
               (tokens_[k - 1].capitalized && (t.capitalized || IsRoomCode(t.text)) &&
                !ClassesAt(k - 1).Has(WC::kSide) && !IsStructural(ClassesAt(k - 1)));
      }
      *is_code = IsRoomCode(t.text);
      if (first) {
        // A lone number is a name only when it looks like a room's ("204",
        // "3.04", "I-109") and is not counted ("3 rooms").
        if (!t.digits && !*is_code) return false;
        const Lexicon::Match after = MatchAt(k + 1);
        if (after.classes.Has(WC::kCountNoun) || after.classes.Has(WC::kUnit) ||
            after.classes.Has(WC::kAreaUnit)) {
          return false;
        }
        return true;
      }
      return true;
    }
    // A single letter after a word that takes codes: "room B", "lab a".
    if (!first && t.text.size() == 1 && std::isalpha(static_cast<unsigned char>(t.text[0])) &&
        TakesCode(Lower(k - 1)) &&
        (t.capitalized || NextIsBoundary(k + 1) || !OpenWord(k + 1))) {
      *is_code = true;
      return true;
    }
    // "Staging A", "Bay C.": a capital letter after a capitalised word ends
    // its name.
    if (!first && t.text.size() == 1 && std::isupper(static_cast<unsigned char>(t.text[0])) &&
        SV(t.lower) != "i" && CapitalisedInside(k) && tokens_[k - 1].capitalized &&
        tokens_[k - 1].punct == Punct::kNone && !IsWord(k + 1)) {
      *is_code = true;
      return true;
    }
    // "the staff affectionately call ...": an adverb ends a name.
    if (c.Empty() && t.lower.size() >= 6 && absl::EndsWith(t.lower, "ly") && !CapitalisedInside(k) &&
        !(IsWord(k + 1) && (MatchAt(k + 1).classes.Has(WC::kPlaceHead) ||
                            MatchAt(k + 1).classes.Has(WC::kCopula) ||
                            CapitalisedInside(k + 1)))) {
      return false;
    }
    if (c.Empty() || OnlyNotName(c)) return true;
    // "the spare boiler key": a note's key word ("Key:") inside a name.
    if (c.Has(WC::kLabel) && !first) {
      ClassSet rest = c;
      Without(rest, WC::kLabel);
      if (Without(rest, WC::kNotName).Empty() && !IsPunct(k + 1, Punct::kColon)) return true;
    }
    if (CapitalisedInside(k) && !IsStructural(c) && !c.Has(WC::kDoor)) return true;
    // "'s" of a possessive: "John's office".
    if (SV(t.lower) == "'s") return false;
    if (c.Has(WC::kPlaceHead) || c.Has(WC::kFurniture) || c.Has(WC::kCorridor)) {
      // "office" is a name's word unless a frame word claims it.
      return !IsStructural(c) || c.Has(WC::kPlaceHead);
    }
    if (c.Has(WC::kDoor) && !IsStructural(c)) return true;  // "room", "space"
    if (c.Has(WC::kSideNoun) && !IsStructural(c)) return true;   // "a silver hand bell"
    // "the left luggage room": a side word opening a name; "Conference
    // Room Left": one closing a name of capitals.
    if (first && c.Has(WC::kSide) &&
        (OpenWord(k + 1) || (IsWord(k + 1) && MatchAt(k + 1).classes.Has(WC::kPlaceHead)))) {
      return true;
    }
    if (!first && c.Has(WC::kSide) && CapitalisedInside(k) && tokens_[k - 1].capitalized &&
        !IsWord(k + 1)) {
      return true;
    }
    // Adjectives of size, and words of soft classes, can start or be in a
    // name: "the big kitchen", "the Walking Lab".
    if (c.Has(WC::kSizeWord) || c.Has(WC::kApprox) || c.Has(WC::kLook) ||
        c.Has(WC::kInterjection) || c.Has(WC::kUnit)) {
      return !IsStructural(c) && !c.Has(WC::kVerb) && (OpenWord(k + 1) ||
             (IsWord(k + 1) && (MatchAt(k + 1).classes.Has(WC::kPlaceHead) ||
                                MatchAt(k + 1).classes.Has(WC::kFurniture))));
    }
    // An ordinal, side or "last" word inside a name ("first aid room"):
    // TryPosition let it through because an open word follows.
    if ((c.Has(WC::kOrdinal) || c.Has(WC::kLast) || c.Has(WC::kMiddle)) &&
        (OpenWord(k + 1) || (IsWord(k + 1) && tokens_[k + 1].capitalized))) {
      return true;
    }
    return false;
  }

  size_t TryName(size_t i) {
    // "this floor", "the building": the whole, not a place of it.
    if (IsWord(i + 1) && ClassesAt(i + 1).Has(WC::kBuilding) &&
        (SV(Lower(i)) == "this" || SV(Lower(i)) == "the" || SV(Lower(i)) == "our" || SV(Lower(i)) == "my" ||
         SV(Lower(i)) == "your" || SV(Lower(i)) == "whole" || SV(Lower(i)) == "entire") &&
        !StartsName(i + 2) && !(IsWord(i + 2) && MatchAt(i + 2).classes.Has(WC::kPlaceHead))) {
      chunks_.push_back(Make(ChunkKind::kOther, i, i + 2));
      return 2;
    }
    size_t k = i;
    bool article = false, indefinite = false, owned = false;
    while (IsWord(k) && (ClassesAt(k).Has(WC::kDet) || ClassesAt(k).Has(WC::kPossessive)) &&
           SV(Lower(k)) != "that" && SV(Lower(k)) != "this" && k < i + 2) {
      indefinite |= SV(Lower(k)) == "a" || SV(Lower(k)) == "an" || SV(Lower(k)) == "some" ||
                    SV(Lower(k)) == "any" || SV(Lower(k)) == "another";
      owned |= ClassesAt(k).Has(WC::kPossessive);
      article = true;
      ++k;
    }
    if (IsWord(k) && (SV(Lower(k)) == "that" || SV(Lower(k)) == "this") && StartsNameAfterDet(k, 1)) {
      article = true;
      ++k;
    }
    // Caribbean and West African English: "de Sewing Room" is "the Sewing
    // Room" (a "de" inside a name stays: "Maison de Thé").
    if (!article && IsWord(k) && tokens_[k].text == "de" && IsWord(k + 1) &&
        tokens_[k + 1].capitalized && !tokens_[k + 1].line_start) {
      article = true;
      ++k;
    }
    // "this floor", "the building": the whole, not a place of it.
    if (article && IsWord(k) && ClassesAt(k).Has(WC::kBuilding) && !OpenWord(k + 1) &&
        !(IsWord(k + 1) && (tokens_[k + 1].is_number || IsRoomCode(tokens_[k + 1].text) ||
                            ClassesAt(k + 1).Has(WC::kPlaceHead))) &&
        (SV(Lower(i)) == "this" || SV(Lower(i)) == "the" || SV(Lower(i)) == "our" || SV(Lower(i)) == "my" ||
         SV(Lower(i)) == "your")) {
      chunks_.push_back(Make(ChunkKind::kOther, i, k + 1));
      return k + 1 - i;
    }
    // "a lovely big room": praise after the article opens the name's words.
    if (article) {
      while (IsWord(k) && !tokens_[k].capitalized && MatchAt(k).classes.Has(WC::kPraise)) {
        const size_t after = k + MatchAt(k).length;
        bool code = false;
        if (!NameWordAt(after, after, &code)) break;
        k = after;
      }
    }
    size_t start = k;
    bool is_code = false, any_code = false;
    size_t end = k;
    bool place_head = false, furniture = false, corridor = false, door_only = true;
    int capitalized = 0;
    while (end < tokens_.size()) {
      bool code = false;
      // "the gym John's office": a capitalised possessive after a word in
      // lower case starts another name.
      // ("the Dean's Parlour's last": one name owned twice.)
      if (end > start && tokens_[end].capitalized && SV(Lower(end + 1)) == "'s" &&
          !tokens_[end - 1].capitalized && !tokens_[end - 1].is_number &&
          SV(Lower(end - 1)) != "'s" &&
          !IsTitle(Lower(end - 1)) && Written(end - 1) != "&") {
        break;
      }
      if (NameWordAt(end, start, &code)) {
        const ClassSet c = MatchAt(end).classes;
        any_code |= code;
        const bool door = c.Has(WC::kDoor) && !c.Has(WC::kPlaceHead) &&
                          !(end > start && (tokens_[end].is_number || code));
        door_only &= door || (c.Has(WC::kDoor) && c.Has(WC::kPlaceHead) &&
                              (SV(Lower(end)) == "room" || SV(Lower(end)) == "rooms" ||
                               SV(Lower(end)) == "space" || SV(Lower(end)) == "place" ||
                               SV(Lower(end)) == "entrance" || SV(Lower(end)) == "spot"));
        if (end > start && tokens_[end].capitalized) ++capitalized;
        ++end;
        // A multi-word place word ("meeting room") is taken whole.
        continue;
      }
      // "John's office", "the nurse's station": "'s" before a name word.
      if (SV(Lower(end)) == "'s" && end > start && !(IsWord(end + 1) && tokens_[end + 1].is_number)) {
        bool code2 = false;
        if (NameWordAt(end + 1, start, &code2) && !ClassesAt(end + 1).Has(WC::kDoor)) {
          end += 1;
          door_only = false;
          continue;
        }
        if (IsWord(end + 1) && ClassesAt(end + 1).Has(WC::kPlaceHead)) {
          end += 1;
          door_only = false;
          continue;
        }
        // "then Chef Bastide's pass, then": after a possessive, a word that
        // could be a verb is the thing owned when the item ends with it.
        ClassSet owned = IsWord(end + 1) ? MatchAt(end + 1).classes : ClassSet();
        if (owned.Has(WC::kVerb) && Without(owned, WC::kVerb).Empty() &&
            tokens_[end - 1].capitalized && !tokens_[end + 1].is_number &&
            MatchAt(end + 1).length == 1 &&
            (end + 2 >= tokens_.size() || IsPunct(end + 2, Punct::kComma) ||
             IsPunct(end + 2, Punct::kPeriod) || IsPunct(end + 2, Punct::kNewline) ||
             MatchAt(end + 2).classes.Has(WC::kSequence))) {
          end += 2;
          door_only = false;
          break;
        }
      }
      // "first the coat check, then", "the bag drop.": after an article
      // and a noun, a word that could be a verb or an order is the
      // name's last noun when the item ends with it.
      if (article && !owned && end > start && IsWord(end) && !tokens_[end].is_number &&
          MatchAt(end).length == 1) {
        const ClassSet w = MatchAt(end).classes;
        const bool verbal = w.Has(WC::kVerb) || w.Has(WC::kLook) || w.Has(WC::kImperative);
        ClassSet rest = w;
        Without(Without(Without(rest, WC::kVerb), WC::kLook), WC::kImperative);
        // Not "if the door opens,": a verb with its -s has a subject.
        // Nor "the robot remembered,": a past tense tells what happened.
        const bool third_person = (absl::EndsWith(Lower(end), "s") && !absl::EndsWith(Lower(end), "ss")) ||
                                  absl::EndsWith(Lower(end), "ed");
        if (verbal && rest.Empty() && ItemEndsAt(end + 1) && !third_person) {
          end += 1;
          door_only = false;
          break;
        }
      }
      // "Department of Physics", "Hall of Fame", "the office of Dona
      // Fátima", "a tin of cookies", "a scale model of the pavilion"; not
      // "the desk of the reception" (a desk in a place).
      if (SV(Lower(end)) == "of" && end > start && IsWord(end + 1)) {
        size_t after = end + 1;
        if (SV(Lower(after)) == "the" || SV(Lower(after)) == "a" || SV(Lower(after)) == "an") ++after;
        // "... of the" at the end of the text: nothing to take in.
        if (!IsWord(after)) break;
        const ClassSet before = MatchAt(end - 1).classes;
        // "Room of the Three Printers": capitals on both sides of "of the".
        const bool capital = (tokens_[end + 1].capitalized || tokens_[after].capitalized) &&
                             (tokens_[end - 1].capitalized || tokens_[start].capitalized);
        const ClassSet next = MatchAt(after).classes;
        // "the door of room X", "the end of the corridor": no name.
        const bool door_of = before.Has(WC::kDoor) || before.Has(WC::kSideNoun) ||
                             OnlyNotName(before);
        // "the windowsill of Seminar Room Hypatia", "the desk of the Blue
        // Room": furniture in a place ("the cabinet of curiosities" is a
        // name).
        const bool furniture_in_place =
            (before.Has(WC::kFurniture) || door_of) &&
            (next.Has(WC::kPlaceHead) ||
             (tokens_[after].capitalized && !before.Has(WC::kPlaceHead)));
        const bool frame = !OpenWord(after) && !next.Has(WC::kPlaceHead) &&
                           !next.Has(WC::kFurniture) && !tokens_[after].capitalized;
        // "Room of the Three Printers": a number word in capitals is the
        // name's, not a count.
        if (capital && tokens_[after].is_number && !tokens_[after].digits &&
            tokens_[after].capitalized && IsWord(after + 1) && CapitalisedInside(after + 1)) {
          end = after + 1;
          continue;
        }
        if (capital || (!furniture_in_place && !frame && !door_of && IsWord(after) &&
                        !ClassesAt(end - 1).Has(WC::kCorridor) &&
                        !ClassesAt(end - 1).Has(WC::kBuilding) && !next.Has(WC::kCorridor))) {
          end = after;
          continue;
        }
      }
      // "the office from Dr. Albrecht": a non-native "of".
      if (SV(Lower(end)) == "from" && end > start && IsWord(end + 1) && tokens_[end + 1].capitalized &&
          MatchAt(end - 1).classes.Has(WC::kPlaceHead) && IsTitle(Lower(end + 1))) {
        end += 1;
        continue;
      }
      // "Reading Room No. 2", "Lab Nr. 4": a capitalised number word after
      // a capitalised name, and its number, are the name's.
      if ((SV(Lower(end)) == "no" || SV(Lower(end)) == "nr" || SV(Lower(end)) == "no.") &&
          end > start && tokens_[end].capitalized && tokens_[end - 1].capitalized &&
          IsWord(end + 1) && tokens_[end + 1].digits) {
        end += 2;
        continue;
      }
      // "room twelve oh three": "oh" between number words is a zero.
      if ((SV(Lower(end)) == "oh" || SV(Lower(end)) == "o") && end > start &&
          tokens_[end - 1].is_number && IsWord(end + 1) && tokens_[end + 1].is_number) {
        end += 2;
        continue;
      }
      // "Paint and Glue Corner", "Mail and Copy", "Storage and Returns":
      // "and" between capitalised words joins one name, unless both sides
      // are places of their own ("Kitchen and Library").
      if (SV(Lower(end)) == "and" && Written(end) == "and" && end > start &&
          tokens_[end - 1].capitalized && CapitalisedInside(end + 1)) {
        bool left_head = false, right_head = false;
        for (size_t k = start; k < end; ++k) left_head |= MatchAt(k).classes.Has(WC::kPlaceHead);
        for (size_t r = end + 1; IsWord(r) && CapitalisedInside(r); ++r) {
          right_head |= MatchAt(r).classes.Has(WC::kPlaceHead);
        }
        const size_t n = chunks_.size();
        // After a plural ("On the left are Turing and Babbage") the names
        // are a list too.
        const bool plural_before =
            n >= 1 && (chunks_[n - 1].kind == ChunkKind::kCopula ||
                       chunks_[n - 1].kind == ChunkKind::kExist) &&
            (absl::EndsWith(chunks_[n - 1].lower, "are") ||
             absl::EndsWith(chunks_[n - 1].lower, "were"));
        const bool in_list = plural_before || (n >= 2 && chunks_[n - 1].kind == ChunkKind::kPunct &&
                                               chunks_[n - 1].punct == Punct::kComma &&
                                               chunks_[n - 2].kind == ChunkKind::kName);
        bool code = false;
        // In a list, "Ellis and Grant Room" is one room; "Payroll and
        // Legal" two.
        // "Paint and Glue Corner": one word, then a name of its own words.
        size_t right_words = 0;
        for (size_t r = end + 1; IsWord(r) && CapitalisedInside(r); ++r) ++right_words;
        const bool one_name = end == start + 1 && right_words >= 2;
        if (!(left_head && right_head) && !(in_list && !right_head && !one_name) &&
            NameWordAt(end + 1, end + 1, &code)) {
          ++end;
          continue;
        }
      }
      // "R & D lab", "Okafor & Lindqvist's office": an ampersand (as
      // written: the lexicon reads it as "and") between capitalised words
      // joins one name.
      if (Written(end) == "&" && end > start && tokens_[end - 1].capitalized && IsWord(end + 1) &&
          tokens_[end + 1].capitalized) {
        ++end;
        continue;
      }
      break;
    }
    if (end == start) return 0;
    // Trailing words that cannot end a name ("the kitchen just").
    while (end > start + 1) {
      const ClassSet c = MatchAt(end - 1).classes;
      if (c.Has(WC::kApprox) && !c.Has(WC::kPlaceHead) && !tokens_[end - 1].capitalized) {
        --end;
        continue;
      }
      break;
    }
    // "the charming morning room", "the cosy snug", "a generous Studio 4B":
    // praise opening a name is no part of it.
    size_t praise = start;
    while (end - praise >= 2 && !tokens_[praise].capitalized) {
      const Lexicon::Match m = MatchAt(praise);
      // "lovely space" keeps its praise: a word for any room is no name.
      if (!m.classes.Has(WC::kPraise) || praise + m.length >= end ||
          (praise + m.length + 1 == end && ClassesAt(end - 1).Has(WC::kDoor))) {
        break;
      }
      praise += m.length;
    }
    if (praise > start) {
      start = praise;
      article = true;  // "charming morning room" reads as "the morning room"
    }
    // "the paper-strewn Reprographics", "the tiny Print Bay": words in lower
    // case that only describe, before a name in capitals, are no part of it.
    {
      size_t described = start;
      while (described + 1 < end && IsWord(described) && !tokens_[described].capitalized &&
             !tokens_[described].digits &&
             (absl::StrContains(tokens_[described].text, '-') ||
              SenseOf(tokens_[described].lower) == WordSense::kAdjective ||
              DescribesSizeOrWorth(tokens_[described].lower))) {
        ++described;
      }
      bool capitals = described > start;
      for (size_t w = described; w < end && capitals; ++w) {
        capitals = !IsWord(w) || tokens_[w].capitalized || tokens_[w].digits ||
                   SV(tokens_[w].lower) == "of" || SV(tokens_[w].lower) == "and";
      }
      if (capitals && IsWord(described) && tokens_[described].capitalized) {
        start = described;
        article = true;
      }
    }
    is_code = any_code;
    Chunk c = Make(ChunkKind::kName, i, end);
    c.name_begin = tokens_[start].begin;
    c.has_article = article;
    c.indefinite = indefinite;
    c.owned = owned;
    c.words = static_cast<int>(end - start);
    std::string written = CollapseSpaces(
        text_.substr(tokens_[start].begin, tokens_[end - 1].end - tokens_[start].begin));
    // Rewritten words (chat spellings, typos) are kept as read; an
    // ampersand stays one ("Okafor & Lindqvist's office").
    bool rewritten = false;
    for (size_t a = start; a < end; ++a) rewritten |= tokens_[a].rewritten && Written(a) != "&";
    if (rewritten) {
      std::vector<std::string> words;
      for (size_t a = start; a < end; ++a) {
        if (Written(a) == "&") words.push_back("&");
        else words.push_back(tokens_[a].rewritten ? tokens_[a].lower : tokens_[a].text);
      }
      written = absl::StrJoin(words, " ");
      absl::StrReplaceAll({{" 's", "'s"}}, &written);
    }
    c.text = TidyName(written);
    c.head = Lower(end - 1);
    for (size_t a = start; a < end; ++a) {
      const ClassSet cs = MatchAt(a).classes;
      place_head |= cs.Has(WC::kPlaceHead);
      furniture = cs.Has(WC::kFurniture) && !cs.Has(WC::kPlaceHead) ? true
                  : (cs.Has(WC::kPlaceHead) ? false : furniture);
      corridor |= cs.Has(WC::kCorridor) && a + 1 == end;
    }
    const ClassSet head = lexicon_.ClassesOf(c.head);
    c.furniture = (furniture || head.Has(WC::kFurniture)) && !head.Has(WC::kPlaceHead) &&
                  !is_code;
    c.place_head = head.Has(WC::kPlaceHead) || c.code || TakesCode(Lower(start));
    // "IT Help Desk", "the Front Desk": a place word of two words whose
    // last is furniture.
    if (!c.place_head && end >= start + 2 &&
        lexicon_.ClassesOf(absl::StrCat(Lower(end - 2), " ", Lower(end - 1))).Has(WC::kPlaceHead)) {
      c.place_head = true;
      c.furniture = false;
    }
    c.corridor = corridor || head.Has(WC::kCorridor);
    // "Vat Hall", "the Great Hall", "Hall of Records": a hall with a name
    // of its own is a room; "the main hall", "the hall" is the corridor.
    if (c.corridor && (SV(c.head) == "hall" || SV(c.head) == "gallery") && end >= start + 2 && tokens_[end - 2].capitalized &&
        tokens_[end - 1].capitalized) {
      static const std::set<std::string> kCorridorHalls = {
          "main", "central", "entrance", "front", "long", "lower", "upper", "east", "west",
          "north", "south", "middle", "ground", "first", "second", "top", "back"};
      if (!kCorridorHalls.count(Lower(end - 2))) {
        c.corridor = false;
        c.place_head = true;
      }
    }
    // A code names a room when it is the name's last word ("room 3D" but
    // not "3D printer").
    c.code = is_code && (IsRoomCode(tokens_[end - 1].text) || tokens_[end - 1].digits ||
                         (tokens_[end - 1].text.size() == 1 && end > start + 1));
    c.number = end == start + 1 && tokens_[start].digits;
    c.generic = door_only;
    c.capitalized = capitalized > 0 || CapitalisedInside(start);
    c.kind_word = KindOfName(c.text);
    chunks_.push_back(std::move(c));
    return end - i;
  }

  // Tidies a place name: "room room3" -> "room3", "room i-109" -> "I-109",
  // codes in upper case.
  static std::string TidyName(const std::string& name) {
    std::vector<std::string> words = absl::StrSplit(name, ' ', absl::SkipEmpty());
    for (std::string& w : words) {
      const bool mixed = IsRoomCode(w) && std::any_of(w.begin(), w.end(), ::isalpha);
      if (mixed && w.find('-') != std::string::npos) w = UpperCode(w);
    }
    if (words.size() == 2 && absl::AsciiStrToLower(words[0]) == "room") {
      const std::string second = absl::AsciiStrToLower(words[1]);
      const bool code_with_dash = IsRoomCode(words[1]) && words[1].find('-') != std::string::npos &&
                                  std::any_of(words[1].begin(), words[1].end(), ::isalpha);
      if (absl::StartsWith(second, "room") || code_with_dash) {
        words.erase(words.begin());
      }
    }
    return absl::StrJoin(words, " ");
  }

  size_t TryQuotedName(size_t i) {
    // A quoted name on one line: "the 'Den'", "\"first aid room\"".
    size_t k = i + 1;
    while (k < tokens_.size() && k < i + 10 && !IsPunct(k, Punct::kQuote) &&
           !IsPunct(k, Punct::kNewline) && !IsPunct(k, Punct::kComma) &&
           !IsPunct(k, Punct::kColon) && !IsPunct(k, Punct::kQuestion) &&
           !IsPunct(k, Punct::kSemicolon)) {
      ++k;
    }
    if (!IsPunct(k, Punct::kQuote) || k == i + 1) return 0;
    size_t first = i + 1, last = k;
    // A key in quotes ("left", "alias") is read as its class.
    const Lexicon::Match m = MatchAt(first);
    if (m.length == static_cast<int>(last - first) && !m.classes.Empty() &&
        !m.classes.Has(WC::kPlaceHead) && !m.classes.Has(WC::kFurniture)) {
      return 1;  // drop the quote; the words are chunked as usual
    }
    // Keys such as "L1".
    if (last == first + 1 && TryKeySlotText(first)) return 1;
    if (first < tokens_.size() && (SV(Lower(first)) == "the" || SV(Lower(first)) == "a")) ++first;
    if (first >= last) return 0;
    for (size_t a = first; a < last; ++a) {
      if (IsPunct(a, Punct::kPeriod) && a + 1 < last) return 0;
    }
    Chunk c = Make(ChunkKind::kName, i, k + 1);
    c.name_begin = tokens_[first].begin;
    std::string written =
        CollapseSpaces(text_.substr(tokens_[first].begin, tokens_[last - 1].end - tokens_[first].begin));
    while (!written.empty() && (written.back() == '.' || written.back() == ',')) written.pop_back();
    c.text = TidyName(written);
    c.quoted = true;
    c.has_article = first > i + 1;
    c.words = static_cast<int>(last - first);
    c.head = Lower(last - 1);
    const ClassSet head = lexicon_.ClassesOf(c.head);
    c.place_head = head.Has(WC::kPlaceHead) || IsRoomCode(tokens_[last - 1].text) ||
                   !KindOfName(written).empty();
    c.furniture = head.Has(WC::kFurniture) && !head.Has(WC::kPlaceHead);
    c.corridor = head.Has(WC::kCorridor);
    c.code = IsRoomCode(tokens_[last - 1].text);
    c.number = last == first + 1 && tokens_[first].digits;
    c.capitalized = tokens_[first].capitalized;
    c.kind_word = KindOfName(c.text);
    chunks_.push_back(std::move(c));
    return k + 1 - i;
  }
  bool TryKeySlotText(size_t k) const {
    std::string w = Lower(k);
    if (w.size() < 2 || (w[0] != 'l' && w[0] != 'r')) return false;
    return std::all_of(w.begin() + 1, w.end(), ::isdigit);
  }

  size_t StepLeftover(size_t i, const Lexicon::Match& match) {
    const size_t n = std::max<size_t>(match.length, 1);
    const ClassSet c = match.classes;
    if (c.Has(WC::kFiller) || c.Has(WC::kInterjection)) return n;
    if (c.Has(WC::kDet) || c.Has(WC::kPossessive)) {
      // A determiner with nothing after it.
      if (SV(Lower(i)) == "its" || SV(Lower(i)) == "their" || SV(Lower(i)) == "his" || SV(Lower(i)) == "her") {
        chunks_.push_back(Make(ChunkKind::kPronoun, i, i + 1));
      }
      return 1;
    }
    if (c.Has(WC::kNumberWord) || c.Has(WC::kSidePrep) || c.Has(WC::kUnit) ||
        c.Has(WC::kBy)) {
      chunks_.push_back(Make(ChunkKind::kOther, i, i + n));
      return n;
    }
    if (c.Has(WC::kNearEnd)) {
      chunks_.push_back(Make(ChunkKind::kNearEnd, i, i + n));
      return n;
    }
    if (c.Has(WC::kParity)) {
      Chunk p = Make(ChunkKind::kParity, i, i + n);
      p.value = absl::StrContains(p.lower, "odd") ? "odd" : "even";
      chunks_.push_back(std::move(p));
      return n;
    }
    if (tokens_[i].is_number) {
      Chunk number = Make(ChunkKind::kOther, i, i + 1);
      if (std::floor(tokens_[i].value) == tokens_[i].value) {
        number.count = static_cast<int>(tokens_[i].value);
      }
      chunks_.push_back(std::move(number));
      return 1;
    }
    chunks_.push_back(Make(ChunkKind::kOther, i, i + n));
    return n;
  }

  absl::string_view text_;
  const std::vector<Token>& tokens_;
  const Lexicon& lexicon_;
  std::vector<absl::string_view> words_;
  std::vector<Lexicon::Match> matches_;
  std::vector<ClassSet> single_;
  std::vector<bool> markers_;
  int last_word_key_ = 0;  // the last number word read as a list key
  std::vector<int> letter_markers_;  // "(b)": 2
  std::vector<bool> caps_line_;
  std::vector<Chunk> chunks_;
};

}  // namespace

std::vector<Chunk> ChunkTokens(absl::string_view text, const std::vector<Token>& tokens) {
  return Chunker(text, tokens).Run();
}

}  // namespace hyselam::language
