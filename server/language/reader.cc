#include "server/language/reader.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <unordered_map>

#include "absl/container/flat_hash_map.h"
#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "server/common/text.h"
#include "server/language/chunker.h"
#include "server/language/lexicon.h"
#include "server/language/name_likelihood.h"
#include "server/language/notation.h"
#include "server/language/tokenizer.h"

namespace hyselam::language {
namespace {

using Chunks = std::vector<Chunk>;
using K = ChunkKind;

constexpr int kMaxRelationPasses = 8;

Side Other(Side side) {
  return side == Side::kLeft ? Side::kRight : side == Side::kRight ? Side::kLeft : side;
}

bool Is(const Chunk& c, K kind) { return c.kind == kind; }
bool IsPunct(const Chunk& c, Punct p) { return c.kind == K::kPunct && c.punct == p; }

// Punctuation that ends a segment of a clause (a list item, a remark).
bool SegmentBreak(const Chunk& c) {
  if (c.kind == K::kConj || c.kind == K::kSequence) return true;
  if (c.kind != K::kPunct) return false;
  switch (c.punct) {
    case Punct::kComma: case Punct::kColon: case Punct::kDash: case Punct::kBullet:
    case Punct::kPipe: case Punct::kArrow: case Punct::kSlash: case Punct::kEquals:
    case Punct::kOpen: case Punct::kClose:
      return true;
    default:
      return false;
  }
}

struct Sentence {
  Chunks chunks;
  bool question = false;
  bool own_line = false;  // starts a line (a list item on its own line)
  bool bulleted = false;  // starts with a bullet ("- ", "* ", "•")
  int begin = 0, end = 0;
  bool merged_question = false;  // a question the next sentence answers
  bool tagged = false;           // a statement with a question tag
};

// A place named in one sentence, before the discourse places it.
struct Item {
  std::string name;
  Span span;
  int segment = 0;
  Side side = Side::kNone;
  bool side_before = false;  // the side was said before the name
  int position = 0;
  bool position_stated = false;
  bool middle = false;
  bool door_number = false;
  bool from_robot = false;  // "nearest to you": counted from the robot, always
  bool sequence = false;  // introduced by "then", "followed by"
  std::vector<std::string> aliases;
  bool has_size = false;
  double width = 0, length = 0, area = 0;
  bool approximate = false;
  bool placed = true;  // said where it is (not only an alias or a size)
  bool after_exist = false;  // "you have X on your right"
  bool related = false;      // said after, before, opposite... another place
  bool related_before = false;  // ... before another: its mention order holds
  int numbered = 0;  // "803 is Dr. Halvorsen's office": the number on its door
  bool attribute_only = false;  // its clause gives an alias or a size, not a place
  bool single_slot = false;  // named by "third is ...": one room, no list
};

struct PendingRelation {
  RelationKind kind = RelationKind::kNextTo;
  std::string words;
  int subject = -1;  // item index, -1: the next item
  std::vector<std::string> references;
  std::vector<Span> reference_spans;
  int needed = 1;
};

// What the reader carries from sentence to sentence.
struct Discourse {
  Side side = Side::kNone;       // the side being told
  bool from_far = false;         // positions count from the far end
  int last_near[5] = {0, 0, 0, 0, 0};
  int last_far[5] = {0, 0, 0, 0, 0};
  Side odd_side = Side::kNone, even_side = Side::kNone;
  int last_place = -1;           // into Reading::places
  std::string object_place;      // where the last objects were said to be
  std::string last_object;
  bool listing = false;          // the last sentence listed places
  bool list_open = false;        // a heading or a list line: the next lines may go on
  // "no wait, sorry, I got those two backwards": the next list of a side
  // replaces the one before.
  bool correcting = false;
  bool corrected_side[5] = {false, false, false, false, false};
};

class Reader {
 public:
  Reader(absl::string_view text, const ReadContext& context)
      : text_(text), context_(context) {}

  Reading Run() {
    const std::vector<Token> tokens = Tokenize(text_);
    std::vector<Sentence> sentences = Split(ChunkTokens(text_, tokens));
    MergeAnsweredQuestions(&sentences);
    CollectRobotNames(sentences);
    CollectPlaceNames(sentences);
    KeyPlaceNames();
    for (Sentence& sentence : sentences) ReadSentence(sentence);
    Resolve();
    return std::move(reading_);
  }

 private:
  // ---------------------------------------------------------------------
  // Sentences.

  std::vector<Sentence> Split(Chunks chunks) const {
    std::vector<Sentence> out;
    Sentence current;
    int boundary = static_cast<int>(text_.size());
    bool own_line = true;
    auto flush = [&](bool question) {
      // Drop leading and trailing punctuation that carries nothing.
      Chunks& c = current.chunks;
      size_t lead = 0;
      current.bulleted = !c.empty() && IsPunct(c[0], Punct::kBullet);
      while (lead < c.size() && c[lead].kind == K::kPunct &&
             (c[lead].punct == Punct::kComma || c[lead].punct == Punct::kColon ||
              c[lead].punct == Punct::kDash || c[lead].punct == Punct::kBullet ||
              c[lead].punct == Punct::kClose || c[lead].punct == Punct::kPipe)) {
        ++lead;
      }
      c.erase(c.begin(), c.begin() + lead);
      // "You're in the hallway, yeah?": the tag (a filler, dropped) after a
      // comma makes a statement.
      current.tagged = question && !c.empty() && IsPunct(c.back(), Punct::kComma);
      while (!c.empty() && c.back().kind == K::kPunct && c.back().punct != Punct::kClose) {
        c.pop_back();
      }
      if (!c.empty()) {
        current.question = question;
        current.own_line = own_line;
        current.begin = c.front().begin;
        // To the end of the words before the boundary, dropped ones too.
        int end = std::max(boundary, c.back().end);
        while (end > current.begin &&
               (absl::ascii_isspace(static_cast<unsigned char>(text_[end - 1])))) {
          --end;
        }
        current.end = end;
        out.push_back(std::move(current));
      }
      current = Sentence();
    };
    // Where each sentence would end at the latest stop, so a sentence's
    // chunks are moved once (a long one grew by doubling, moving every
    // chunk each time).
    std::vector<size_t> next_stop(chunks.size() + 1, chunks.size());
    for (size_t k = chunks.size(); k-- > 0;) {
      const Chunk& c = chunks[k];
      const bool stop = c.kind == K::kPunct &&
                        (c.punct == Punct::kPeriod || c.punct == Punct::kNewline ||
                         c.punct == Punct::kSemicolon || c.punct == Punct::kQuestion);
      next_stop[k] = stop ? k : next_stop[k + 1];
    }
    int open_brackets = 0;
    for (size_t index = 0; index < chunks.size(); ++index) {
      Chunk& c = chunks[index];
      if (current.chunks.empty()) current.chunks.reserve(next_stop[index] - index);
      if (IsPunct(c, Punct::kOpen)) ++open_brackets;
      if (IsPunct(c, Punct::kClose) && open_brackets > 0) --open_brackets;
      // Verse and wrapped lines: a line that ends with a comma, "and then"
      // or inside brackets goes on in the next ("Copper Kettle Café,\n
      // Studio Three (some folks say\n"Echo Chamber"), then ...").
      if (IsPunct(c, Punct::kNewline) && !current.chunks.empty() &&
          (IsPunct(current.chunks.back(), Punct::kComma) || open_brackets > 0 ||
           Is(current.chunks.back(), K::kSequence))) {
        continue;
      }
      if (c.kind == K::kPunct && (c.punct == Punct::kPeriod || c.punct == Punct::kNewline ||
                                  c.punct == Punct::kSemicolon)) {
        open_brackets = 0;
        boundary = c.begin;
        flush(false);
        own_line = c.punct == Punct::kNewline || c.punct == Punct::kSemicolon;
      } else if (IsPunct(c, Punct::kQuestion)) {
        boundary = c.begin;
        flush(true);
        own_line = false;
      } else {
        if (current.chunks.empty() && IsPunct(c, Punct::kBullet)) own_line = true;
        current.chunks.push_back(std::move(c));
      }
    }
    boundary = static_cast<int>(text_.size());
    flush(false);
    return out;
  }

  // "What's on your left? The kitchen." / "How big is the lab? 5 by 4 m.":
  // a question the writer answers at once is read with its answer.
  // "..., yeah?", "..., right?", "..., ok?": the tag of a statement.
  static bool EndsWithTag(const Sentence& q) {
    if (q.tagged) return true;
    const size_t n = q.chunks.size();
    if (n < 3 || !IsPunct(q.chunks[n - 2], Punct::kComma)) return false;
    const Chunk& tag = q.chunks[n - 1];
    const absl::string_view w = tag.lower;
    return Is(tag, K::kYes) || Is(tag, K::kNo) || w == "right" || w == "ok" || w == "okay" ||
           w == "eh" || w == "correct" || w == "innit";
  }

  void MergeAnsweredQuestions(std::vector<Sentence>* sentences) const {
    for (size_t i = 0; i + 1 < sentences->size(); ++i) {
      Sentence& q = (*sentences)[i];
      Sentence& a = (*sentences)[i + 1];
      if (!q.question || a.question) continue;
      // "You're in the hallway, yeah?": a statement with a tag, no
      // question the next sentence answers.
      if (EndsWithTag(q)) continue;
      // "Does the pantry go by another name? Yes, most people say the
      // kitchenette.": the answer after the "yes".
      if (!a.chunks.empty() && Is(a.chunks[0], K::kYes) && a.chunks.size() > 2) {
        a.chunks.erase(a.chunks.begin());
        if (!a.chunks.empty() && IsPunct(a.chunks[0], Punct::kComma)) a.chunks.erase(a.chunks.begin());
      }
      if (!a.chunks.empty() && (Is(a.chunks[0], K::kYes) || Is(a.chunks[0], K::kNo))) continue;
      // "Q: Does any room have another name? A: Yes, the library nook is
      // also called the reading corner.": an answer that says it all
      // itself (a name, then another name for it or its side) needs
      // nothing of the question.
      {
        bool named = false, says = false, asks_where = false;
        for (const Chunk& c : a.chunks) {
          if (Is(c, K::kName)) named = true;
          else if (named && (Is(c, K::kAlias) || Is(c, K::kCalled) || Is(c, K::kSide))) says = true;
        }
        // "What's on your left? Two rooms: first K-3.11, which we also call
        // the print room, ...": the side is the question's.
        for (const Chunk& c : q.chunks) {
          asks_where |= Is(c, K::kSide) || Is(c, K::kPosition) || Is(c, K::kSequence) ||
                        Is(c, K::kHere) || Is(c, K::kSize);
        }
        if (says && !asks_where) continue;
      }
      // The answer is a fragment or restates: it has no question word and
      // the question asks about the floor, not the robot's map.
      // "..., look down it, isn't the light divine?": when the question is
      // a yes/no clause after a break, only that clause is the question.
      size_t asked_from = 0;
      for (size_t j = 0; j + 1 < q.chunks.size(); ++j) {
        const Chunk& c = q.chunks[j];
        if (IsPunct(c, Punct::kComma) || IsPunct(c, Punct::kDash) || IsPunct(c, Punct::kSemicolon)) {
          asked_from = j + 1;
        }
      }
      if (asked_from == 0 || asked_from >= q.chunks.size() ||
          !(Is(q.chunks[asked_from], K::kCopula) || Is(q.chunks[asked_from], K::kVerb))) {
        asked_from = 0;
      }
      bool asks_floor = false;
      for (size_t j = asked_from; j < q.chunks.size(); ++j) {
        const Chunk& c = q.chunks[j];
        if (Is(c, K::kSide) || Is(c, K::kPosition) || Is(c, K::kSequence) ||
            Is(c, K::kAlias) || Is(c, K::kCalled) || Is(c, K::kSize) || Is(c, K::kRelation) ||
            Is(c, K::kOpposite) || Is(c, K::kAfter) || Is(c, K::kBefore) ||
            c.classes.Has(WordClass::kSizeWord) || SV(c.lower) == "else" || SV(c.lower) == "next" ||
            SV(c.lower) == "big" || SV(c.lower) == "large" || SV(c.lower) == "name" || SV(c.lower) == "called" ||
            Is(c, K::kHere) || SV(c.lower) == "you" || SV(c.lower) == "we") {
          asks_floor = true;
        }
      }
      if (!asks_floor) continue;
      Chunks merged;
      for (const Chunk& c : q.chunks) {
        if (Is(c, K::kQuestion) || SV(c.lower) == "else") continue;
        merged.push_back(c);
      }
      // "Where are you? In the corridor." -> you are in the corridor.
      const bool where_you = !q.chunks.empty() && Is(q.chunks[0], K::kQuestion) &&
                             SV(q.chunks[0].lower) == "where" &&
                             std::any_of(q.chunks.begin(), q.chunks.end(), [](const Chunk& c) {
                               return SV(c.lower) == "you" || SV(c.lower) == "we" ||
                                      SV(c.lower) == "are you" || SV(c.lower) == "the robot";
                             });
      if (where_you) {
        merged.clear();
        Chunk here;
        here.kind = K::kHere;
        here.lower = "you are in";
        here.begin = q.begin;
        here.end = q.begin;
        merged.push_back(here);
      }
      Chunk comma;
      comma.kind = K::kPunct;
      comma.punct = Punct::kColon;
      comma.lower = ":";
      comma.begin = comma.end = q.end;
      merged.push_back(comma);
      for (const Chunk& c : a.chunks) {
        if (where_you && Is(c, K::kRelation) && (c.relation == v1::RELATION_IN ||
                                                 c.relation == v1::RELATION_AT)) {
          continue;
        }
        merged.push_back(c);
      }
      a.chunks = std::move(merged);
      a.begin = q.begin;
      q.merged_question = true;
    }
  }

  // Names that are places: named with a side, a position, as the robot's
  // place, with an alias, or said by the map already. Object frames use
  // them to tell a room from a desk.
  // "a little robot named Pim", "our robot, called Rolo": the robot's own
  // name, never a room's.
  void CollectRobotNames(const std::vector<Sentence>& sentences) {
    for (const Sentence& s : sentences) {
      const Chunks& c = s.chunks;
      for (size_t i = 0; i + 2 < c.size(); ++i) {
        size_t called = i + 1;
        if (IsPunct(c[called], Punct::kComma)) ++called;
        // The words before "named", those the chunker dropped too.
        const std::string robot = ToLower(
            std::string(absl::StripAsciiWhitespace(text_.substr(c[i].begin, c[called].begin - c[i].begin))));
        const bool is_robot = absl::EndsWith(robot, "robot") || absl::EndsWith(robot, " bot") ||
                              robot == "bot" || absl::EndsWith(robot, "droid") ||
                              absl::EndsWith(robot, "robot,");
        if (!is_robot || called + 1 >= c.size() || !Is(c[called], K::kCalled) ||
            !Is(c[called + 1], K::kName) || c[called + 1].place_head || c[called + 1].code) {
          continue;
        }
        robot_names_.insert(ToLower(StripArticle(c[called + 1].text)));
      }
    }
  }

  void CollectPlaceNames(const std::vector<Sentence>& sentences) {
    for (const std::string& name : context_.known_places) place_names_.push_back(name);
    for (const Sentence& s : sentences) {
      bool placing = false;
      for (const Chunk& c : s.chunks) {
        placing |= Is(c, K::kSide) || Is(c, K::kPosition) || Is(c, K::kSequence) ||
                   Is(c, K::kAlias) || Is(c, K::kHere) || Is(c, K::kThisPlace) ||
                   Is(c, K::kOpposite) || Is(c, K::kBetween);
      }
      bool parens = false;
      for (size_t i = 0; i < s.chunks.size(); ++i) {
        const Chunk& c = s.chunks[i];
        if (IsPunct(c, Punct::kOpen)) parens = true;
        if (IsPunct(c, Punct::kClose)) parens = false;
        if (!Is(c, K::kName) || c.generic) continue;
        const bool after_relation = i > 0 && Is(s.chunks[i - 1], K::kRelation);
        // "(projector on the trolley)": what stands on something is an object.
        // ("loan laptops sit on the rack": a verb of standing between.)
        const bool before_relation =
            i + 1 < s.chunks.size() &&
            (Is(s.chunks[i + 1], K::kRelation) ||
             (i + 2 < s.chunks.size() &&
              (Is(s.chunks[i + 1], K::kCopula) || Is(s.chunks[i + 1], K::kExist)) &&
              Is(s.chunks[i + 2], K::kRelation)));
        if (c.furniture || (parens && !c.place_head) || (before_relation && !c.place_head)) continue;
        // "a soldering station on the workbench": a thing, not a place.
        if (c.indefinite && (before_relation || !placing)) continue;
        if ((placing && !after_relation) || c.code ||
            (c.place_head && !c.furniture && !after_relation)) {
          place_names_.push_back(c.text);
        }
      }
    }
  }

  // NameKeys, computed once per name.
  const std::vector<std::string>& Keys(const std::string& name) const {
    auto it = keys_.find(name);
    if (it == keys_.end()) it = keys_.emplace(name, NameKeys(name)).first;
    return it->second;
  }

  void KeyPlaceNames() {
    for (const std::string& name : place_names_) {
      for (const std::string& key : Keys(name)) place_keys_.insert(key);
    }
  }
  bool KnownPlaceName(const std::string& text) const {
    for (const std::string& key : Keys(text)) {
      if (place_keys_.count(key)) return true;
    }
    return false;
  }
  bool IsPlaceText(const std::string& text) const {
    return KnownPlaceName(text) || IsRoomCode(text) || !KindOfName(text).empty();
  }

  // A name written with a capital that the message names as a place
  // elsewhere ("Turing" opening a sentence after "Hopper, Turing and
  // Babbage").
  bool NamedElsewhereInCapitals(const Chunk& c) const {
    return !c.text.empty() && absl::ascii_isupper(static_cast<unsigned char>(c.text[0])) &&
           KnownPlaceName(c.text);
  }

  // How much a chunk looks like a room's name: strong (a place word, a
  // code, a possessive, a capital, quotes), medium (an article and more
  // than a word, or two words), weak (one word in lower case), junk (words
  // that name nothing alone: "a confusing name", "the order", "standing").
  enum class Plausible : uint8_t { kJunk, kWeak, kMedium, kStrong };
  // `as_place` false judges a thing's name: "my keys" is a fine object.
  Plausible Plausibility(const Chunk& c, bool as_place = true) const {
    std::vector<std::string> words = absl::StrSplit(ToLower(c.text), ' ', absl::SkipEmpty());
    if (words.empty() || words.size() > 7) return Plausible::kJunk;
    const Lexicon& lexicon = Lexicon::Get();
    bool all_not_name = true;
    for (const std::string& w : words) {
      const ClassSet cs = lexicon.ClassesOf(w);
      if (cs.Empty() || !(cs.Has(WordClass::kNotName) || cs.Has(WordClass::kPronoun) ||
                          cs.Has(WordClass::kFiller) || cs.Has(WordClass::kVerb) ||
                          cs.Has(WordClass::kDet) || cs.Has(WordClass::kLabel))) {
        all_not_name = false;
      }
    }
    if (c.quoted) return Plausible::kStrong;
    // "door numbers", "the numbering": words that together name nothing.
    if (lexicon.Is(ToLower(c.text), WordClass::kNotName) && !c.capitalized) {
      return Plausible::kJunk;
    }
    // Capitals inside a sentence make a proper name ("Sunny Side"); one
    // such word alone is a sentence's first word ("A: Just one room").
    if (all_not_name && !c.code && !c.number &&
        (!c.capitalized || (words.size() == 1 && !c.has_article))) {
      return Plausible::kJunk;
    }
    // "1", "12": a count or a list's number, not a room's ("204" is one);
    // "J." under a note is a signature.
    if (c.number && c.text.size() <= 2) return Plausible::kJunk;
    // "a heavy iron-banded door", "the blue door": a door, not a room's name.
    if (!c.capitalized && !c.code && !c.quoted &&
        (c.head == "door" || c.head == "doors" || c.head == "doorway")) {
      return Plausible::kJunk;
    }
    // "(10,3)": a crossword's letter counts, a list of numbers; no room's.
    if (c.number && absl::StrContains(c.text, ',')) return Plausible::kJunk;
    // "numbered", "laughed", "learnt", "keeping": one word in lower case
    // that reads as a verb names no room.
    // ("Turing is also called ..." opens a sentence with a room named
    // elsewhere.)
    if (words.size() == 1 && !c.capitalized && !c.quoted && !c.code && !c.place_head &&
        LooksLikeVerb(words[0]) && (!c.has_article || absl::EndsWith(words[0], "ed")) &&
        !(as_place && NamedElsewhereInCapitals(c))) {
      return Plausible::kJunk;
    }
    // "posh name, but everybody calls it ...": a remark on the name.
    if (!c.capitalized && !c.quoted && !c.code &&
        (words.back() == "name" || words.back() == "names" || words.back() == "nickname")) {
      return Plausible::kJunk;
    }
    // "The ROBOT stands at the mouth of it": the listener, not a room.
    if (words.size() == 1 && (words[0] == "robot" || words[0] == "bot" || words[0] == "droid")) {
      return Plausible::kJunk;
    }
    if (robot_names_.count(ToLower(StripArticle(c.text)))) return Plausible::kJunk;
    // "ledgers stacked (to the ceiling)": a clause about things, no room.
    if (words.size() >= 2 && !c.capitalized && !c.quoted && !c.code && !c.place_head &&
        absl::EndsWith(words.back(), "ed") && LooksLikeVerb(words.back())) {
      return Plausible::kJunk;
    }
    if (c.text.size() == 1) return Plausible::kJunk;
    // "a long corridor" is where the robot is, not a room beside it.
    if (c.corridor && !lexicon.Is(c.head, WordClass::kPlaceHead) && words.size() <= 3 && !c.capitalized && !c.code) {
      return Plausible::kJunk;
    }
    // "your eye", "my sister-in-law", "our oldest manuscripts": the
    // speaker's things, not a room ("my office" has a place word).
    const bool proper = c.place_head || c.code || c.number || c.capitalized;
    if (as_place && c.owned && !c.place_head && !c.code && !c.number) return Plausible::kJunk;
    // "lovely classes", "the treasures": things in the plural name no room.
    // "the cabinet of curiosities": the head is before "of".
    std::string h = c.head;
    for (size_t w = 1; w + 1 < words.size(); ++w) {
      if (words[w] == "of") {
        h = words[w - 1];
        break;
      }
    }
    if (as_place && !proper && h.size() > 3 && h.back() == 's' && !absl::EndsWith(h, "ss") &&
        !absl::EndsWith(h, "us") && !absl::EndsWith(h, "is") && !absl::EndsWith(h, "'s")) {
      return Plausible::kJunk;
    }
    // "lovely space", "the big room": a word for any room with words that
    // only describe it.
    if (!c.capitalized && !c.code && words.size() >= 2 &&
        lexicon.ClassesOf(words.back()).Has(WordClass::kDoor)) {
      bool describing = true, praising = false;
      for (size_t w = 0; w + 1 < words.size(); ++w) {
        const ClassSet cs = lexicon.ClassesOf(words[w]);
        praising |= cs.Has(WordClass::kPraise);
        describing &= cs.Has(WordClass::kNotName) || cs.Has(WordClass::kSizeWord) ||
                      cs.Has(WordClass::kDet) || cs.Has(WordClass::kPraise);
      }
      // "lovely space" praises a room, "decent space" describes it: neither
      // names one.
      if (describing && (praising || c.indefinite)) return Plausible::kJunk;
      // "decent space", "small room": words of size or worth only.
      bool sizing = true;
      for (size_t w = 0; w + 1 < words.size() && sizing; ++w) {
        sizing = lexicon.ClassesOf(words[w]).Has(WordClass::kDet) || DescribesSizeOrWorth(words[w]);
      }
      if (describing && sizing) return Plausible::kJunk;
      if (describing) return Plausible::kWeak;
    }
    if ((c.place_head && !c.generic) || c.code || c.number || c.capitalized ||
        absl::StrContains(c.text, "'s ") || absl::StrContains(c.text, "s' ")) {
      return Plausible::kStrong;
    }
    // "Turing is also called the War Room": a sentence's first word, its
    // capital no sign, but named a place elsewhere in the message.
    if (as_place && NamedElsewhereInCapitals(c)) return Plausible::kStrong;
    if (words.size() >= 2 || c.has_article) return Plausible::kMedium;
    return Plausible::kWeak;
  }

  // "anything else", "somewhere": every word of a class that names nothing.
  static bool OnlyWordsThatNameNothing(const std::string& text) {
    const Lexicon& lexicon = Lexicon::Get();
    std::vector<std::string> words = absl::StrSplit(ToLower(text), ' ', absl::SkipEmpty());
    if (words.empty()) return true;
    for (const std::string& w : words) {
      if (!lexicon.ClassesOf(w).Has(WordClass::kNotName)) return false;
    }
    return true;
  }

  // Whether a name at chunk i is in a slot a place's name can take: after
  // "there is", a side, a position, "then", an alias word, a list
  // separator, or as a subject; not after "you are", a verb the lexicon
  // does not know, or inside an object frame. Weak names need a strong
  // slot.
  bool Licensed(const Chunks& c, const std::vector<bool>& used, size_t i, Plausible p) const {
    if (p == Plausible::kJunk) return false;
    size_t at = i;
    const Chunk* prev = nullptr;
    while (at-- > 0) {
      if (used[at] && !Is(c[at], K::kPunct)) continue;
      prev = &c[at];
      break;
    }
    if (prev == nullptr) {
      // A subject: a lone word needs what a place is said to be after it
      // ("Kitchen: left, first", "Lab is on the left"), not "Pasting the
      // sheet".
      if (p >= Plausible::kMedium) return true;
      for (size_t n = i + 1; n < c.size(); ++n) {
        if (used[n]) continue;
        return Is(c[n], K::kCopula) || Is(c[n], K::kSide) || Is(c[n], K::kPosition) ||
               IsPunct(c[n], Punct::kColon) || IsPunct(c[n], Punct::kDash) ||
               Is(c[n], K::kAlias) || Is(c[n], K::kSize) || Is(c[n], K::kExist);
      }
      return true;
    }
    // "He always has a biscuit for me": what a person has is no room.
    if (Is(*prev, K::kExist) && (SV(prev->lower) == "has" || SV(prev->lower) == "have" ||
                                 SV(prev->lower) == "had")) {
      size_t s = at;
      while (s-- > 0 && (Is(c[s], K::kOther) || Is(c[s], K::kVerb) || Is(c[s], K::kNegation))) {
      }
      if (s < c.size() && Is(c[s], K::kPronoun) &&
          (SV(c[s].lower) == "he" || SV(c[s].lower) == "she" || SV(c[s].lower) == "i" ||
           SV(c[s].lower) == "they" || SV(c[s].lower) == "we")) {
        return false;
      }
      // "Jerzy has a biscuit": a thing said with "a" that something has,
      // unless a side has it ("the left side has a lab").
      if (c[i].indefinite && !(s < c.size() && Is(c[s], K::kSide))) return false;
    }
    switch (prev->kind) {
      case K::kExist: case K::kSide: case K::kPosition: case K::kSequence: case K::kAlias:
      case K::kCalled: case K::kAfter: case K::kBefore: case K::kOpposite: case K::kBetween:
      case K::kNextTo: case K::kEndOf: case K::kHere: case K::kThisPlace: case K::kCount:
      case K::kLabel: case K::kLook: case K::kFarEnd: case K::kNearEnd:
        return true;
      case K::kPunct:
        return p >= Plausible::kWeak;
      case K::kConj:
        // "cosy with the fire on": what a room has is no room.
        if (SV(prev->lower) == "with") return p == Plausible::kStrong;
        return p >= Plausible::kWeak;
      case K::kCopula: {
        // The copula's subject: "you are standing" names nothing; "it is
        // room 5" needs a good name.
        size_t s = at;
        const Chunk* subject = nullptr;
        while (s-- > 0) {
          if (Is(c[s], K::kOther) || Is(c[s], K::kVerb)) continue;
          subject = &c[s];
          break;
        }
        if (subject == nullptr) return true;
        if (Is(*subject, K::kPronoun)) {
          const std::string& w = subject->lower;
          // "In order, they are Lovelace, Hopper and Babbage": rooms
          // listed, when their names are names.
          if ((SV(w) == "they" || SV(w) == "these" || SV(w) == "those") && p >= Plausible::kMedium) {
            return true;
          }
          if (SV(w) == "you" || SV(w) == "we" || SV(w) == "i" || SV(w) == "they" || SV(w) == "he" || SV(w) == "she" ||
              SV(w) == "people" || SV(w) == "someone" || SV(w) == "everyone" || SV(w) == "somebody") {
            return false;
          }
          // "on your left there is one room and that's the quiet room": the
          // room just told, named.
          const bool it = SV(subject->lower) == "that" || SV(subject->lower) == "it" ||
                          SV(subject->lower) == "this" || SV(subject->lower) == "which";
          // "It is a dreadful mess": what the room is like, no other room.
          if (it && c[i].indefinite) return false;
          if (p == Plausible::kWeak && c[i].has_article && it) {
            bool told = false;
            for (size_t b = 0; b < s; ++b) told |= Is(c[b], K::kSide) || Is(c[b], K::kExist);
            if (told) return true;
          }
          return p >= Plausible::kMedium;
        }
        if (Is(*subject, K::kQuestion)) return p >= Plausible::kMedium;
        return true;
      }
      case K::kName:
        // Two names with nothing between ("the office the lab"): the second
        // must stand on its own.
        return p >= Plausible::kMedium && !c[i].indefinite &&
               (c[i].has_article || p == Plausible::kStrong);
      case K::kVerb: case K::kOther: case K::kQuestion: case K::kImperative: case K::kYes:
      case K::kNo:
        // "the far end, where the fire exit is", "handy for storage": a
        // landmark or a use, no room of the row.
        if (Is(*prev, K::kOther) && (SV(prev->lower) == "where" || SV(prev->lower) == "for")) return false;
        // "as you go down the hall": the way the robot goes, no room.
        if (Is(*prev, K::kOther) && (SV(prev->lower) == "down" || SV(prev->lower) == "along") &&
            c[i].has_article && !c[i].capitalized && !c[i].code) {
          return false;
        }
        // "I am halfway through a quilt": a thing after a verb, no room.
        if (c[i].indefinite && (Is(*prev, K::kVerb) || Is(*prev, K::kOther))) return false;
        return p >= Plausible::kMedium;
      case K::kPronoun:
        return p == Plausible::kStrong;
      case K::kNegation:
      case K::kRelation:
        // "from the bot's POV", "on the desk": no place told here.
        return false;
      default:
        return p >= Plausible::kMedium;
    }
  }

  // "room A", "lab 3", "B-214", "204": names that are codes.
  static bool LooksLikeCode(const std::string& name) {
    std::vector<std::string> words = absl::StrSplit(name, ' ', absl::SkipEmpty());
    if (words.empty()) return false;
    const std::string& last = words.back();
    if (IsRoomCode(last)) return true;
    if (std::all_of(last.begin(), last.end(), [](char ch) { return std::isdigit(ch) || ch == '.'; })) {
      return true;
    }
    return words.size() == 2 && last.size() == 1;
  }

  static bool LooksLikeVerb(const std::string& w) {
    static const std::set<std::string> kIrregular = {
        "learnt", "burnt", "spelt", "dreamt", "meant", "went", "said", "told", "thought",
        "brought", "bought", "taught", "caught", "left", "kept", "slept", "felt", "built",
        "sent", "spent", "lent", "found", "made", "put", "let", "got", "gotten", "done",
        "gone", "seen", "known", "shown", "given", "taken", "written", "add", "keep", "ask",
        "tell", "say", "see", "look", "check", "remember", "forget", "note", "mind", "why",
        "how", "what", "when", "who", "more", "less", "most"};
    if (kIrregular.count(w)) return true;
    if (w.size() < 5) return false;
    return absl::EndsWith(w, "ed") || absl::EndsWith(w, "ing");
  }

  // "the door nearest to you", "the closest one": counted from the robot
  // even while the speaker counts from the far end.
  static bool FromRobot(const Chunk& position) {
    for (absl::string_view w : {"you", " us", "nearest", "closest", "nearer", "closer"}) {
      if (absl::StrContains(position.lower, w)) return true;
    }
    return false;
  }

  // A numbered line in capitals ("3. SPACE ALLOCATION", "5. ANY OTHER
  // BUSINESS") in a message written in mixed case, that names no side,
  // position or room word: a section's heading.
  // Returns the number of its chunks (the line's), or 0.
  size_t SectionHeading(const Sentence& s) const {
    const Chunks& c = s.chunks;
    if (!s.own_line || c.size() < 2 || !Is(c[0], K::kPosition) || !c[0].item_marker) return 0;
    size_t end = 1;
    while (end < c.size() && !IsPunct(c[end], Punct::kNewline)) ++end;
    if (end == 1) return 0;
    const absl::string_view line = text_.substr(c[1].begin, c[end - 1].end - c[1].begin);
    int upper = 0;
    for (char ch : line) {
      if (absl::ascii_islower(static_cast<unsigned char>(ch))) return 0;
      upper += absl::ascii_isupper(static_cast<unsigned char>(ch)) ? 1 : 0;
    }
    if (upper < 4) return 0;
    for (size_t i = 1; i < end; ++i) {
      // (A room's word: "3. SERVER ROOM" may be a room in capitals.)
      if (Is(c[i], K::kSide) || Is(c[i], K::kPosition) || Is(c[i], K::kSize) ||
          (Is(c[i], K::kName) && (!c[i].kind_word.empty() || c[i].code))) {
        return 0;
      }
    }
    // The writer uses lower case elsewhere: capitals here are a heading's.
    const bool mixed = std::any_of(text_.begin(), text_.end(), [](char ch) {
      return absl::ascii_islower(static_cast<unsigned char>(ch));
    });
    return mixed ? end : 0;
  }

  bool IsPlaceName(const Chunk& c) const {
    if (!Is(c, K::kName)) return false;
    if (KnownPlaceName(c.text)) return true;
    if (c.furniture) return false;
    return c.place_head || c.code || c.corridor;
  }

  // ---------------------------------------------------------------------
  // One sentence.

  void ReadSentence(Sentence& s) {
    ++reading_.sentences;
    // The place the previous sentence on this line told ("22:50 Right side,
    // 1st door: the wellness room. Found a set of car keys on the
    // beanbag."): what this sentence puts somewhere with no place is there.
    line_place_ = s.own_line ? -1 : committed_place_;
    committed_place_ = -1;
    Chunks& c = s.chunks;
    std::vector<bool> used(c.size(), false);
    const int produced_before = Produced();

    if (s.merged_question) return;  // read with its answer, the next sentence
    // Confirmations and corrections: "yes", "no, that is wrong", "no, the
    // lab is the second on the left". Only a message's first sentence
    // answers the server; "Anything else? No." inside a description
    // answers the writer's own question.
    size_t start = 0;
    if (!c.empty() && (Is(c[0], K::kYes) || Is(c[0], K::kNo)) && reading_.sentences == 1) {
      reading_.confirmations.push_back(Is(c[0], K::kYes));
      reading_.confirmation_spans.push_back({c[0].begin, c[0].end});
      used[0] = true;
      start = 1;
      if (OnlyAgreement(c, 1)) return;
    }
    // "I think you're at the end of the corridor?": a statement said
    // unsure, not a question (no question word opens it).
    if (s.question && !s.merged_question && start < c.size() && !Is(c[start], K::kQuestion) &&
        !StartsLikeQuestion(s)) {
      s.question = false;
    }
    if (s.question || (start < c.size() && Is(c[start], K::kQuestion) && !s.merged_question)) {
      if (ReadQuestion(s, start)) return;
      if (s.question) {
        NotUnderstood(s, "a question I cannot answer yet");
        return;
      }
    }
    if (s.merged_question) {
      // Read with its answer in the next sentence.
      return;
    }
    if (ReadMission(s, start)) return;
    if (ReadVirtualPlace(s)) return;
    if (ReadGlassWall(s)) return;
    const size_t heading = start == 0 ? SectionHeading(s) : 0;
    if (heading > 0) {
      // "3. SPACE ALLOCATION" in minutes written in mixed case: a section
      // of the document starts; the list before it ends. The lines after
      // it are read on their own.
      d_.list_open = false;
      if (heading >= c.size()) {
        NotUnderstood(s, kHeadingReason);
        return;
      }
      c.erase(c.begin(), c.begin() + static_cast<std::ptrdiff_t>(heading) + 1);
      used.assign(c.size(), false);
      s.own_line = true;
    }
    for (size_t i = 0; i < start; ++i) used[i] = true;
    // Notes with a key: "Object: pen, desk, room A", "Alias: room A = the
    // den", "Size: room B 5 by 4 m".
    // "4. Equipment: the headset ...": a list's marker before the key.
    if (start + 1 < c.size() && Is(c[start], K::kPosition) && c[start].item_marker &&
        Is(c[start + 1], K::kLabel)) {
      used[start] = true;
      ++start;
    }
    if (start < c.size() && Is(c[start], K::kLabel)) {
      used[start] = true;
      if (start + 1 < c.size() && Is(c[start + 1], K::kPunct)) used[start + 1] = true;
      const std::string key = c[start].value;
      if (key == "alias" && ReadAliasNote(c, &used)) return;
      if (key.empty() && ReadObjectNote(c, &used)) return;
    }
    if (CorrectsItself(s)) {
      d_.correcting = true;
      for (bool& side : d_.corrected_side) side = false;
      return;
    }
    ReadDenials(c, &used);
    ReadHere(c, &used);
    const bool list_was_open = d_.list_open;
    const size_t places_before = reading_.places.size();
    const size_t objects_before = reading_.objects.size();
    ReadObjects(c, &used);
    const Discourse before_items = d_;
    const std::vector<bool> used_before_items = used;
    ReadItems(c, &used, s);
    if (Produced() == produced_before) {
      ReadListItemWithoutRemark(s, before_items, used_before_items);
    }
    // "\item Workshop; the soldering iron sits on its stand in here" then
    // "\item Supply Closet": a sentence about an object only leaves the
    // list open.
    if (reading_.objects.size() > objects_before && reading_.places.size() == places_before) {
      d_.list_open = list_was_open;
    }
    if (Produced() > produced_before) d_.correcting = false;
    const bool unnamed_count = UnclearReason(c).rfind("places without names", 0) == 0;
    if (object_without_place_.end > 0 && Produced() == produced_before) {
      Unclear u;
      u.span = object_without_place_;
      u.text = std::string(text_.substr(u.span.begin, u.span.end - u.span.begin));
      u.reason = "where is it? say which place it is in, or what it is on";
      reading_.not_understood.push_back(u);
    } else if (Produced() == produced_before || unnamed_count) {
      NotUnderstood(s, UnclearReason(c));
    }
    object_without_place_ = {};
  }

  // "* Garden Study - quiet, leafy outlook", "3. Office 4B - a generous
  // 25 sq m": a list item whose remark the clause readers could not use is
  // read again as its room alone (a size in the remark stays with it).
  void ReadListItemWithoutRemark(const Sentence& s, const Discourse& before,
                                 const std::vector<bool>& used_before) {
    const Chunks& c = s.chunks;
    const bool marker_line =
        s.bulleted || (!c.empty() && Is(c[0], K::kPosition) && c[0].item_marker);
    if (!marker_line) return;
    size_t name = 0;
    while (name < c.size() && !(Is(c[name], K::kName) && !c[name].generic)) {
      if (!(Is(c[name], K::kPunct) || Is(c[name], K::kPosition) || Is(c[name], K::kSide))) return;
      ++name;
    }
    size_t cut = name + 1;
    if (cut >= c.size() || !(IsPunct(c[cut], Punct::kDash) || IsPunct(c[cut], Punct::kComma) ||
                             IsPunct(c[cut], Punct::kColon))) {
      return;
    }
    Sentence item = s;
    item.chunks.assign(c.begin(), c.begin() + static_cast<std::ptrdiff_t>(cut));
    for (size_t k = cut + 1; k < c.size(); ++k) {
      if (Is(c[k], K::kSize) && !used_before[k]) {
        item.chunks.push_back(c[cut]);
        item.chunks.push_back(c[k]);
        break;
      }
    }
    d_ = before;
    std::vector<bool> used(used_before.begin(),
                           used_before.begin() + static_cast<std::ptrdiff_t>(cut));
    used.resize(item.chunks.size(), false);
    ReadItems(item.chunks, &used, item);
  }

  // "no wait, sorry, I got those two backwards", "scratch that": the
  // speaker takes back what they just said, and says it again next.
  bool CorrectsItself(const Sentence& s) const {
    const std::string all = ToLower(text_.substr(s.begin, s.end - s.begin));
    for (absl::string_view cue : {"backwards", "back to front", "mixed up", "mixed them up",
                                  "got it wrong", "got that wrong", "got those wrong",
                                  "scratch that", "let me start again", "let me start over",
                                  "start again", "correction:", "i mixed", "the other way round",
                                  "the other way around"}) {
      if (absl::StrContains(all, cue)) return reading_.places.size() > 0;
    }
    return false;
  }

  // "Is there a lab?", "Do you know where the pen is?", "Can you find it?"
  bool StartsLikeQuestion(const Sentence& s) const {
    const std::string all = ToLower(text_.substr(s.begin, s.end - s.begin));
    static const std::vector<std::string> kStarts = {
        "is ", "are ", "do ", "does ", "did ", "can ", "could ", "would ", "will ", "shall ",
        "should ", "have ", "has ", "may ", "where", "what", "which", "how", "who", "why",
        "when", "tell me", "any ", "anything"};
    for (const std::string& w : kStarts) {
      if (absl::StartsWith(all, w)) return true;
    }
    return false;
  }

  int Produced() const {
    return static_cast<int>(
               reading_.places.size() + reading_.objects.size() +
               reading_.namings.size() + reading_.relations.size() +
               reading_.questions.size() + reading_.missions.size() +
               reading_.confirmations.size() + reading_.denied.size()) +
           reading_.room_count + (reading_.robot_place.empty() ? 0 : 1) +
           facts_;
  }

  bool OnlyAgreement(const Chunks& c, size_t from) const {
    for (size_t i = from; i < c.size(); ++i) {
      if (Is(c[i], K::kPunct) || Is(c[i], K::kPronoun) || Is(c[i], K::kCopula) ||
          Is(c[i], K::kYes) || Is(c[i], K::kNo) || Is(c[i], K::kNegation) ||
          Is(c[i], K::kOther) || Is(c[i], K::kVerb)) {
        continue;
      }
      if (Is(c[i], K::kSide) && SV(c[i].lower) == "right") continue;  // "that is right"
      return false;
    }
    return true;
  }

  std::string UnclearReason(const Chunks& c) const {
    int names = 0;
    bool count = false, side = false;
    for (const Chunk& k : c) {
      names += Is(k, K::kName) && !k.generic ? 1 : 0;
      count |= Is(k, K::kCount);
      side |= Is(k, K::kSide);
    }
    bool kind = false;
    for (const Chunk& k : c) {
      if (Is(k, K::kCount) && !absl::EndsWith(k.lower, "rooms") && !absl::EndsWith(k.lower, "doors") &&
          !absl::EndsWith(k.lower, " room") && !absl::EndsWith(k.lower, " door") &&
          !absl::EndsWith(k.lower, "ones") && absl::StrContains(k.lower, " ")) {
        kind = true;
      }
    }
    if (count && side && names == 0 && kind) {
      return "places without names: tell me what they are called";
    }
    return kNoStatementReason;
  }

  void NotUnderstood(const Sentence& s, const std::string& reason) {
    Unclear u;
    int begin = s.begin, end = s.end;
    // A count of unnamed places is reported by itself ("nine offices").
    if (reason.rfind("places without names", 0) == 0) {
      for (const Chunk& k : s.chunks) {
        if (Is(k, K::kCount)) {
          begin = k.begin;
          end = k.end;
        }
      }
    }
    u.text = std::string(text_.substr(begin, end - begin));
    u.reason = reason;
    u.span = {begin, end};
    reading_.not_understood.push_back(u);
  }

  // ---------------------------------------------------------------------
  // Questions.

  // The first name after `from`, or null.
  const Chunk* NameAfter(const Chunks& c, size_t from, size_t* at = nullptr) const {
    for (size_t i = from; i < c.size(); ++i) {
      if (Is(c[i], K::kName) && !c[i].generic) {
        if (at) *at = i;
        return &c[i];
      }
    }
    return nullptr;
  }

  bool Has(const Chunks& c, const std::string& lower) const {
    for (const Chunk& k : c) {
      if (k.lower == lower) return true;
    }
    return false;
  }
  bool HasWord(const Sentence& s, absl::string_view word) const {
    const std::string lower = ToLower(text_.substr(s.begin, s.end - s.begin));
    for (absl::string_view w : absl::StrSplit(lower, absl::ByAnyChar(" ,.?!:;'\"()"),
                                              absl::SkipEmpty())) {
      if (w == word) return true;
    }
    return false;
  }

  bool ReadQuestion(const Sentence& s, size_t start) {
    const Chunks& c = s.chunks;
    QuestionStatement q;
    q.span = {s.begin, s.end};
    const std::string all = ToLower(text_.substr(s.begin, s.end - s.begin));
    auto has = [&](absl::string_view w) { return HasWord(s, w); };
    const bool how_many = absl::StrContains(all, "how many");
    if (how_many) {
      q.kind = QuestionKind::kCountPlaces;
      for (const Chunk& k : c) {
        if (Is(k, K::kName) || Is(k, K::kCount) || Is(k, K::kOther)) {
          const std::vector<std::string> words = absl::StrSplit(k.lower, ' ');
          const std::string& w = words.back();
          if (absl::EndsWith(w, "s") && SV(w) != "is" && SV(w) != "does" && SV(w) != "this") {
            q.counted = w;
            break;
          }
        }
      }
      if (q.counted.empty()) q.counted = "places";
      Add(q);
      return true;
    }
    if ((has("no") && has("name")) || has("unnamed") || has("nameless") ||
        (has("without") && (has("name") || has("names"))) ||
        (absl::StrContains(all, "not have a name") || absl::StrContains(all, "n't have a name") ||
         absl::StrContains(all, "not have names") || absl::StrContains(all, "have no name"))) {
      q.kind = QuestionKind::kUnnamedPlaces;
      Add(q);
      return true;
    }
    // Routes: "how do I get to X (from Y)", "how can I reach X", "the way
    // to X".
    if ((has("how") && (has("get") || has("reach") || has("go"))) || has("route") ||
        absl::StrContains(all, "way to")) {
      size_t at = 0;
      std::vector<const Chunk*> names;
      for (size_t i = start; i < c.size(); ++i) {
        if (Is(c[i], K::kName) && !c[i].generic) names.push_back(&c[i]);
      }
      if (!names.empty()) {
        q.kind = QuestionKind::kRoute;
        // "from X to Y" or "to Y from X".
        const size_t from_at = all.find(" from ");
        const size_t to_at = all.find(" to ");
        std::string first = names[0]->text, second = names.size() > 1 ? names[1]->text : "";
        if (!second.empty()) {
          if (from_at != std::string::npos && (to_at == std::string::npos || from_at < to_at)) {
            q.from = first;
            q.to = second;
          } else {
            q.to = first;
            q.from = second;
          }
        } else {
          q.to = first;
        }
        (void)at;
        Add(q);
        return true;
      }
    }
    const bool where = has("where");
    const bool what = has("what") || has("which");
    // "Where am I", "where are we", "where are you (right now)", "which
    // room are you in", "what is this place".
    const bool you = has("you") || has("we") || has("i") || has("am");
    const bool this_place = (has("this") && (has("place") || has("room") || has("where"))) ||
                            (what && (has("room") || has("place")) && you && has("in"));
    if (this_place && !NameAfterSkippingGeneric(c, start)) {
      q.kind = (what && you && has("in") && !has("this")) ? QuestionKind::kWhereAmI
                                                           : QuestionKind::kWhatIsThisPlace;
      Add(q);
      return true;
    }
    if (where && you && !NameAfterSkippingGeneric(c, start)) {
      q.kind = QuestionKind::kWhereAmI;
      Add(q);
      return true;
    }
    if (where && has("robot")) {
      // "where is robot r2"
      const std::vector<std::string> words = absl::StrSplit(all, ' ', absl::SkipEmpty());
      for (size_t i = 0; i + 1 < words.size(); ++i) {
        if (words[i] == "robot") {
          std::string id(absl::StripSuffix(words[i + 1], "?"));
          // Keep the id as written.
          const size_t at = ToLower(text_).find(id, s.begin);
          q.kind = QuestionKind::kWhereIsRobot;
          q.subject = at == std::string::npos ? id : std::string(text_.substr(at, id.size()));
          Add(q);
          return true;
        }
      }
    }
    if (what && (has("in") || has("inside")) && !you) {
      if (const Chunk* name = NameAfter(c, start)) {
        q.kind = QuestionKind::kWhatIsIn;
        q.subject = name->text;
        Add(q);
        return true;
      }
    }
    if (where || absl::StrContains(all, "find") || absl::StrContains(all, "look for")) {
      if (const Chunk* name = NameAfter(c, start)) {
        q.kind = QuestionKind::kWhereIs;
        q.subject = name->text;
        Add(q);
        return true;
      }
    }
    return false;
  }
  bool NameAfterSkippingGeneric(const Chunks& c, size_t from) const {
    const Chunk* n = NameAfter(c, from);
    return n != nullptr && !n->corridor && ToLower(n->text) != "place" && ToLower(n->text) != "room";
  }

  void Add(const QuestionStatement& q) { reading_.questions.push_back(q); }

  // ---------------------------------------------------------------------
  // Missions: "go to X and then to Y", "bring me the mug", "find the
  // stapler".

  bool ReadMission(const Sentence& s, size_t start) {
    const Chunks& c = s.chunks;
    size_t i = start;
    // "Turn left and go to the kitchen": the turn is part of the way.
    while (i < c.size() && (Is(c[i], K::kConj) || Is(c[i], K::kPunct) || Is(c[i], K::kLook) ||
                            Is(c[i], K::kSide))) {
      ++i;
    }
    if (i >= c.size() || !Is(c[i], K::kImperative)) return false;
    // "Turn left and you will find the kitchen": a side to look at, read
    // as a description.
    MissionStatement mission;
    mission.span = {s.begin, s.end};
    std::string last_object;
    for (size_t k = i; k < c.size(); ++k) {
      if (!Is(c[k], K::kImperative)) continue;
      const std::string verb = c[k].lower;
      size_t at = 0;
      // The next imperative bounds this goal.
      size_t bound = c.size();
      for (size_t b = k + 1; b < c.size(); ++b) {
        if (Is(c[b], K::kImperative)) {
          bound = b;
          break;
        }
      }
      const Chunks part(c.begin() + k + 1, c.begin() + bound);
      const Chunk* name = NameAfter(part, 0, &at);
      // "bring it to Anna" after "pick up the red mug".
      if (verb == "bring" && !part.empty() && Is(part[0], K::kPronoun) &&
          (SV(part[0].lower) == "it" || SV(part[0].lower) == "them") && !last_object.empty()) {
        Goal to;
        to.action = GoalAction::kBring;
        to.target = "speaker";
        if (const Chunk* who = NameAfter(part, 1)) to.target = who->text;
        mission.goals.push_back(to);
        continue;
      }
      const bool fetch = verb == "bring" || verb == "fetch" || verb == "get" ||
                         verb == "pick up" || verb == "grab" || verb == "collect" ||
                         verb == "retrieve" || verb == "carry" || verb == "go get" ||
                         verb == "go and get" || verb == "go fetch" || verb == "deliver";
      const bool find = verb == "find" || verb == "look for" || verb == "search for";
      if (fetch || find) {
        Goal goal;
        goal.action = find ? GoalAction::kFind : GoalAction::kFetch;
        const bool me = absl::StrContains(c[k].lower, "me") ||
                        (!part.empty() && (SV(part[0].lower) == "me" || SV(part[0].lower) == "us"));
        size_t object_at = at;
        if (name != nullptr) {
          goal.object = name->text;
          last_object = name->text;
          // "the keys that are in the drawer"
          for (size_t r = object_at + 1; r < part.size(); ++r) {
            if (Is(part[r], K::kRelation)) {
              size_t t = 0;
              if (const Chunk* target = NameAfter(part, r + 1, &t)) {
                goal.relation = part[r].relation;
                goal.support = target->text;
              }
              break;
            }
            if (Is(part[r], K::kConj) || Is(part[r], K::kImperative)) break;
          }
        } else if (!last_object.empty() && Has(part, "it")) {
          goal.object = last_object;
        }
        if (goal.object.empty()) continue;
        mission.goals.push_back(goal);
        // "bring me X" / "bring X to Anna".
        if (verb == "bring" || verb == "deliver" || verb == "carry" || me) {
          Goal to;
          to.action = GoalAction::kBring;
          to.target = "speaker";
          for (size_t r = 0; r < part.size(); ++r) {
            if (SV(part[r].lower) == "to" || (Is(part[r], K::kOther) && SV(part[r].lower) == "to")) {
              if (const Chunk* who = NameAfter(part, r + 1)) to.target = who->text;
            }
          }
          if (verb != "bring" && !me && to.target == "speaker") continue;
          mission.goals.push_back(to);
        }
        continue;
      }
      if (verb == "bring" || verb == "take me" || verb == "go" || verb == "navigate" ||
          verb == "drive" || verb == "move" || verb == "head" || verb == "come" ||
          verb == "go back" || verb == "come back" || verb == "head back" ||
          verb == "drive to" || verb == "move to" || verb == "head to" || verb == "head over to" ||
          verb == "make your way to" || verb == "go over to" || verb == "return" ||
          verb == "visit" || verb == "guide me" || verb == "lead me" || verb == "escort me" ||
          verb == "proceed" || verb == "travel" || verb == "roll" || verb == "run to" ||
          verb == "hurry to" || verb == "show me the way to") {
        if (name == nullptr) continue;
        // "bring it to Anna" after a fetch.
        if (Has(part, "it") && !last_object.empty() && verb == "bring") {
          Goal to;
          to.action = GoalAction::kBring;
          to.target = name->text;
          mission.goals.push_back(to);
          continue;
        }
        Goal goal;
        goal.action = GoalAction::kGo;
        goal.target = name->text;
        mission.goals.push_back(goal);
        // "go to room 204 and then (go) to the lab": a second target.
        for (size_t r = at + 1; r < part.size(); ++r) {
          if (Is(part[r], K::kName) && !part[r].generic && r > at + 1 &&
              (Is(part[r - 1], K::kOther) || Is(part[r - 1], K::kSequence) ||
               Is(part[r - 1], K::kConj))) {
            bool after_to = SV(part[r - 1].lower) == "to" ||
                            (r >= 2 && SV(part[r - 2].lower) == "to");
            if (!after_to) break;
            Goal more;
            more.action = GoalAction::kGo;
            more.target = part[r].text;
            mission.goals.push_back(more);
          }
        }
      }
    }
    if (mission.goals.empty()) return false;
    // "come to the room Y, which is near to room X": the description too.
    for (size_t k = i; k + 2 < c.size(); ++k) {
      if (Is(c[k], K::kName) && (Is(c[k + 1], K::kNextTo) || Is(c[k + 1], K::kRelation) ||
                                 (Is(c[k + 1], K::kPunct) && k + 3 < c.size()))) {
        size_t n = k + 1;
        while (n < c.size() && (Is(c[n], K::kPunct) || Is(c[n], K::kPronoun) ||
                                Is(c[n], K::kCopula))) {
          ++n;
        }
        if (n < c.size() && (Is(c[n], K::kNextTo) ||
                             (Is(c[n], K::kRelation) && c[n].relation == v1::RELATION_NEAR))) {
          if (const Chunk* other = NameAfter(c, n + 1)) {
            AddPlace(c[k].text, {c[k].begin, c[k].end});
            AddPlace(other->text, {other->begin, other->end});
            reading_.relations.push_back({c[k].text, other->text, RelationKind::kNear, "near"});
          }
        }
      }
    }
    reading_.missions.push_back(mission);
    return true;
  }

  // ---------------------------------------------------------------------
  // PlaceMan: virtual places and glass walls.

  bool ReadVirtualPlace(const Sentence& s) {
    const std::string all = ToLower(text_.substr(s.begin, s.end - s.begin));
    const bool is_virtual = absl::StrContains(all, "virtual") ||
                            (absl::StrContains(all, "circle") && absl::StrContains(all, "around"));
    if (!is_virtual) return false;
    VirtualPlace place;
    place.span = {s.begin, s.end};
    const Chunks& c = s.chunks;
    // The radius: the number in the sentence, with its unit.
    {
      Chunk whole;
      whole.begin = s.begin;
      whole.end = s.end;
      double value = 0;
      if (RadiusIn(whole, &value)) place.radius = value;
    }
    // A name: "called X", "this spot is X".
    for (size_t i = 0; i < c.size(); ++i) {
      if (Is(c[i], K::kCalled) || Is(c[i], K::kThisPlace)) {
        if (const Chunk* name = NameAfter(c, i + 1)) {
          if (!absl::StrContains(ToLower(name->text), "virtual") &&
              !absl::StrContains(ToLower(name->text), "circle")) {
            place.name = name->text;
          }
        }
      }
    }
    if (place.radius <= 0) return false;
    reading_.virtual_places.push_back(place);
    return true;
  }

  // A radius in the words of a chunk ("2 meters", "50 cm", "half a meter").
  bool RadiusIn(const Chunk& k, double* metres) const {
    const std::vector<Token> tokens = Tokenize(text_.substr(k.begin, k.end - k.begin));
    for (size_t i = 0; i < tokens.size(); ++i) {
      if (!tokens[i].is_number) continue;
      double factor = 1;
      if (i + 1 < tokens.size()) {
        const std::string unit = tokens[i + 1].lower;
        if (unit == "cm" || unit == "centimeters" || unit == "centimetres") factor = 0.01;
      }
      *metres = tokens[i].value * factor;
      return true;
    }
    // Number chunks of their own.
    return false;
  }

  bool ReadGlassWall(const Sentence& s) {
    const std::string all = ToLower(text_.substr(s.begin, s.end - s.begin));
    if (!absl::StrContains(all, "glass wall") && !absl::StrContains(all, "glass partition") &&
        !absl::StrContains(all, "window wall")) {
      return false;
    }
    GlassWall wall;
    wall.span = {s.begin, s.end};
    for (const Chunk& k : s.chunks) {
      if (Is(k, K::kSide)) wall.side = k.side;
      // "first right is the fishtank (... bc glass walls) and after that
      // the study": rooms told, the glass is a remark about one.
      if (Is(k, K::kPosition) || Is(k, K::kSequence) || Is(k, K::kAlias) || Is(k, K::kCalled)) {
        return false;
      }
    }
    if (wall.side == Side::kNone) {
      if (absl::StrContains(all, "front")) wall.side = Side::kFront;
      if (absl::StrContains(all, "behind")) wall.side = Side::kBehind;
    }
    if (wall.side == Side::kNone) return false;
    reading_.glass_walls.push_back(wall);
    return true;
  }

  // ---------------------------------------------------------------------
  // The robot's place and namings of it.

  // "the first on the right is not the lift", "Shubb ain't a room", "the
  // lobby is not a room on the left", "there is no Parlour here", "the
  // Parlour isn't on this floor": a name said not to be there is denied
  // (the server takes it off the room a merge put it on) and read as
  // nothing else. "The kitchen is not big" denies nothing.
  // "it", "that": the name said just before.
  static bool Pointer(const Chunk& k) {
    return Is(k, K::kPronoun) &&
           (k.lower == "it" || k.lower == "that" || k.lower == "this");
  }

  void ReadDenials(const Chunks& c, std::vector<bool>* used) {
    auto clause_end = [](const Chunk& k) {
      return Is(k, K::kPunct) || Is(k, K::kConj);
    };
    for (size_t i = 1; i + 1 < c.size(); ++i) {
      if (!Is(c[i], K::kNegation) || (*used)[i]) continue;
      size_t from = i;
      while (from > 0 && !clause_end(c[from - 1])) --from;
      size_t to = i + 1;
      while (to < c.size() && !clause_end(c[to])) ++to;
      const bool copula = Is(c[i - 1], K::kCopula);
      const Chunk& after = c[i + 1];
      Denial denial;
      size_t denied = c.size();
      // The subject: a door by side and position, or a name.
      Side side = Side::kNone;
      int order = 0;
      size_t subject = c.size();
      for (size_t k = from; k + 1 < i; ++k) {
        if (Is(c[k], K::kSide)) side = c[k].side;
        if (Is(c[k], K::kPosition)) order = c[k].position;
        if (Is(c[k], K::kName) && subject == c.size()) subject = k;
      }
      const bool subject_is_door = side != Side::kNone && subject == c.size();
      if (copula && Is(after, K::kName) && !after.generic && subject_is_door) {
        // "the first on the right is not the lift"
        denied = i + 1;
        denial.side = side;
        denial.order = order;
      } else if (Is(c[i - 1], K::kExist) &&
                 absl::StartsWith(c[i - 1].lower, "there") &&
                 Is(after, K::kName) && !after.generic && c[i].lower == "no") {
        // "there is no Parlour here"
        denied = i + 1;
      } else if (copula && i >= 2 && (subject + 2 == i || Pointer(c[i - 2]))) {
        // "Shubb is not a room", "the lobby is not a room on the left",
        // "the Parlour isn't on this floor", "the Atrium is not on the left",
        // "the lift isn't one of the rooms", "the Atrium is behind you,
        // it's not a door".
        if (Pointer(c[i - 2])) {
          subject = c.size();
          for (size_t k = i - 2; k-- > 0;) {
            if (Is(c[k], K::kName) && !c[k].corridor) {
              subject = k;
              break;
            }
          }
          if (subject == c.size()) continue;
        }
        if (c[subject].generic) continue;
        bool place_denied =
            (Is(after, K::kName) && after.generic && after.indefinite) ||
            (Is(after, K::kCount) && i + 3 < c.size() &&
             c[i + 2].lower == "of" && Is(c[i + 3], K::kName) &&
             c[i + 3].generic);
        for (size_t k = i + 1; k < to && !place_denied; ++k) {
          place_denied =
              Is(c[k], K::kSide) ||
              (Is(c[k], K::kOther) && (absl::StrContains(c[k].lower, "floor") ||
                                       c[k].lower == "here"));
          if (!Is(c[k], K::kRelation) && !Is(c[k], K::kSide) &&
              !Is(c[k], K::kOther))
            break;
        }
        if (place_denied) {
          denied = subject;
          for (size_t k = i + 1; k < to; ++k) {
            if (Is(c[k], K::kSide)) denial.side = c[k].side;
          }
        }
      }
      if (denied == c.size()) continue;
      denial.name = c[denied].text;
      denial.span = {c[denied].begin, c[denied].end};
      reading_.denied.push_back(denial);
      // The door said before the negation stays free for what follows
      // ("... is not English, is the canteen").
      (*used)[denied] = true;
      for (size_t k = i - 1; k < to; ++k) (*used)[k] = true;
    }
  }

  void ReadHere(const Chunks& c, std::vector<bool>* used) {
    // "Corridor." as a note: where the robot is.
    {
      int names = 0, others = 0;
      size_t at = 0;
      for (size_t i = 0; i < c.size(); ++i) {
        if (Is(c[i], K::kName)) {
          ++names;
          at = i;
        } else if (!Is(c[i], K::kPunct)) {
          ++others;
        }
      }
      if (names == 1 && others == 0 && c[at].corridor && !c[at].indefinite) {
        Naming naming;
        naming.name = c[at].text;
        naming.span = {c[at].name_begin, c[at].end};
        (*used)[at] = true;
        here_.push_back({naming, true});
        ++facts_;
        return;
      }
    }
    // "In this corridor, the first door ...": where the robot is.
    // "in corridor." alone, as a note.
    if (c.size() >= 2 && Is(c[0], K::kRelation) &&
        (c[0].relation == v1::RELATION_IN || c[0].relation == v1::RELATION_AT) &&
        Is(c[1], K::kName) && c[1].corridor && (c.size() == 2 || Is(c[2], K::kPunct))) {
      Naming naming;
      naming.name = c[1].text;
      naming.span = {c[1].name_begin, c[1].end};
      (*used)[0] = (*used)[1] = true;
      here_.push_back({naming, true});
      ++facts_;
    }
    for (size_t i = 0; i < c.size(); ++i) {
      if ((*used)[i]) continue;
      const bool here = Is(c[i], K::kHere);
      const bool this_place = Is(c[i], K::kThisPlace);
      if (!here && !this_place) continue;
      size_t n = i + 1;
      while (n < c.size() && (Is(c[n], K::kPunct) || Is(c[n], K::kRelation) ||
                              Is(c[n], K::kCopula) || Is(c[n], K::kOther)) &&
             !IsPunct(c[n], Punct::kPeriod)) {
        if (Is(c[n], K::kRelation) && c[n].relation != v1::RELATION_IN &&
            c[n].relation != v1::RELATION_AT && c[n].relation != v1::RELATION_ON &&
            c[n].relation != v1::RELATION_INSIDE) {
          break;
        }
        ++n;
      }
      if (n >= c.size() || !Is(c[n], K::kName)) continue;
      // "This is the first door on your left": a description, not a naming.
      if (this_place && n + 1 < c.size() && (Is(c[n + 1], K::kSide) || Is(c[n + 1], K::kPosition))) {
        continue;
      }
      if ((c[n].generic && !c[n].place_head) || c[n].indefinite) continue;
      Naming naming;
      naming.name = c[n].text;
      naming.span = {c[n].name_begin, c[n].end};
      (*used)[i] = true;
      (*used)[n] = true;
      // "you are in room 3, also known as Sam's office".
      size_t a = n + 1;
      while (a < c.size() && Is(c[a], K::kPunct) && c[a].punct == Punct::kComma) ++a;
      if (a + 1 < c.size() && Is(c[a], K::kAlias) && Is(c[a + 1], K::kName)) {
        naming.aliases.push_back(c[a + 1].text);
        (*used)[a] = (*used)[a + 1] = true;
      } else if (a + 1 < c.size() && IsPunct(c[a], Punct::kOpen) && Is(c[a + 1], K::kName)) {
        naming.aliases.push_back(c[a + 1].text);
        (*used)[a] = (*used)[a + 1] = true;
      }
      here_.push_back({naming, here || c[n].corridor});
      ++facts_;
      if (here) UseRobotsQualifiers(c, n + 1, used);
    }
  }

  // After "you are in the hallway": where in it and which way the robot
  // looks ("at the end", "facing down it", "looking towards the windows")
  // are the robot's, not the next room's.
  void UseRobotsQualifiers(const Chunks& c, size_t from, std::vector<bool>* used) const {
    auto boundary = [&](size_t k) {
      return k >= c.size() || Is(c[k], K::kSide) || Is(c[k], K::kExist) ||
             Is(c[k], K::kSequence) || Is(c[k], K::kHere) || Is(c[k], K::kLabel) ||
             (Is(c[k], K::kPunct) && c[k].punct != Punct::kComma);
    };
    auto heading = [&](size_t k) {
      for (absl::string_view w : {"facing", "looking", "heading", "pointing", "pointed",
                                  "oriented", "turned", "with your back", "your back"}) {
        if (absl::StartsWith(c[k].lower, w)) return true;
      }
      return false;
    };
    size_t k = from;
    while (k < c.size()) {
      if ((*used)[k] || (Is(c[k], K::kPunct) && c[k].punct == Punct::kComma)) {
        ++k;
        continue;
      }
      if (Is(c[k], K::kPosition) && !c[k].door_number && !c[k].item_marker &&
          (absl::StrContains(c[k].lower, "end") || absl::StrContains(c[k].lower, "start"))) {
        size_t next = k + 1;
        while (next < c.size() && IsPunct(c[next], Punct::kComma)) ++next;
        if (!boundary(next) && !heading(next)) return;
        (*used)[k] = true;
        k = next;
        continue;
      }
      if (heading(k) || Is(c[k], K::kLook)) {
        (*used)[k] = true;
        for (++k; !boundary(k); ++k) (*used)[k] = true;
        continue;
      }
      // "at the top of the stairs", "by the lifts" before the way it looks.
      if ((Is(c[k], K::kEndOf) || Is(c[k], K::kNextTo) ||
           (Is(c[k], K::kRelation) && (c[k].relation == v1::RELATION_AT ||
                                       c[k].relation == v1::RELATION_NEAR ||
                                       c[k].relation == v1::RELATION_NEXT_TO))) &&
          k + 2 < c.size() && Is(c[k + 1], K::kName) && !c[k + 1].indefinite &&
          (heading(k + 2) || Is(c[k + 2], K::kLook))) {
        (*used)[k] = (*used)[k + 1] = true;
        k += 2;
        continue;
      }
      return;
    }
  }

  // ---------------------------------------------------------------------
  // Objects: "in the kitchen there is a mug on the table", "the stapler is
  // on the desk in Anna's office", "Lab 3 has a fridge", "pen on desk in
  // room A". Any noun phrase can be an object; places are told apart by
  // the names the text (or the map) gives places, and by their words.

  struct Np {
    size_t at = 0;
    std::string text;
    bool place = false;
    bool pronoun = false;
    int count = 1;
  };

  void ReadObjects(const Chunks& c, std::vector<bool>* used) {
    // Relations with a target after them.
    bool any = false;
    for (size_t i = 0; i < c.size(); ++i) {
      if ((*used)[i] || !Is(c[i], K::kRelation)) continue;
      size_t t = i + 1;
      if (t < c.size() && (Is(c[t], K::kName) || Is(c[t], K::kPronoun))) any = true;
    }
    // "Lab 3 has a fridge": a place that has something.
    bool has_frame = false;
    for (size_t i = 0; i + 2 <= c.size(); ++i) {
      if (Is(c[i], K::kName) && IsPlaceName(c[i]) && i + 1 < c.size() && Is(c[i + 1], K::kExist) &&
          (SV(c[i + 1].lower) == "has" || SV(c[i + 1].lower) == "have" || SV(c[i + 1].lower) == "contains" ||
           SV(c[i + 1].lower) == "holds" || SV(c[i + 1].lower) == "houses" || SV(c[i + 1].lower) == "hosts" ||
           SV(c[i + 1].lower) == "features" || SV(c[i + 1].lower) == "includes")) {
        has_frame = true;
      }
    }
    if (!any && !has_frame) {
      // "There is also a toaster." after a sentence that put things in a
      // place: the same place.
      ReadObjectsInContext(c, used);
      return;
    }
    // The noun phrases in order, with the relation that links each to the
    // one before it.
    std::vector<Np> nps;
    std::vector<v1::RelationWord> links;  // links[k]: relation of nps[k] to what follows
    std::vector<int> relation_to(c.size(), -1);
    std::string place_context;
    Span span{c.empty() ? 0 : c.front().begin, c.empty() ? 0 : c.back().end};

    // Segment the sentence into a chain: NP REL NP REL NP ..., with
    // "there is" / "is" / "has" between the parts.
    struct Link {
      int from = -1;  // np index, -1: the subjects
      v1::RelationWord relation = v1::RELATION_WORD_UNSPECIFIED;
      int to = -1;
    };
    std::vector<Link> chain;
    std::vector<int> subjects;  // nps introduced by "there is" or before "is"
    int last_np = -1;
    bool prefix = true;  // still in "in the kitchen, on the shelf, ..."
    v1::RelationWord pending = v1::RELATION_WORD_UNSPECIFIED;
    int pending_from = -1;
    bool pending_prefix = false;
    std::vector<int> prefix_places;
    std::vector<int> prefix_links;
    std::vector<int> group;  // subjects joined by "and" before a relation
    int with_owner = -1;     // "a cabinet with a TV on top": the cabinet
    auto close_pending = [&]() {
      // "with a TV screen on top": on top of the owner.
      if (pending != v1::RELATION_WORD_UNSPECIFIED && with_owner >= 0 && pending_from >= 0 &&
          pending_from != with_owner) {
        chain.push_back({pending_from, pending, with_owner});
      }
      pending = v1::RELATION_WORD_UNSPECIFIED;
    };
    for (size_t i = 0; i < c.size(); ++i) {
      if ((*used)[i]) continue;
      const Chunk& k = c[i];
      if (Is(k, K::kRelation)) {
        close_pending();
        pending = k.relation;
        pending_from = prefix ? -1 : last_np;
        pending_prefix = prefix && last_np < 0;
        if (!prefix && last_np < 0) pending_from = -1;
        continue;
      }
      if (Is(k, K::kName) || (Is(k, K::kPronoun) && (SV(k.lower) == "it" || SV(k.lower) == "them" ||
                                                     SV(k.lower) == "this" || SV(k.lower) == "that"))) {
        if (Is(k, K::kName) && k.generic && SV(k.lower) != "one") continue;
        // "In what order?": words that name nothing are no objects.
        if (Is(k, K::kName) && Plausibility(k, /*as_place=*/false) == Plausible::kJunk) continue;
        // "on Thursday 7 December": a date, no thing.
        if (Is(k, K::kName) && NameLikelihood(k.text) <= 0.1 && !k.quoted) continue;
        Np np;
        np.at = i;
        np.pronoun = Is(k, K::kPronoun);
        np.text = np.pronoun ? "" : k.text;
        np.place = !np.pronoun && IsPlaceName(k);
        // "there is a soldering station on the workbench", "a scale model
        // of the pavilion": a thing said with "a" is an object, whatever its
        // last word, unless the text names it as a place.
        if (np.place && k.indefinite && !KnownPlaceName(k.text)) np.place = false;
        // "two chairs": the count before.
        if (i > 0 && (Is(c[i - 1], K::kCount) || Is(c[i - 1], K::kOther)) &&
            c[i - 1].count > 1) {
          np.count = c[i - 1].count;
        }
        // "the reception's table": a table in the reception.
        int owner_place = -1;
        if (!np.pronoun && !np.place) {
          const size_t mark = np.text.find("'s ");
          if (mark != std::string::npos && IsPlaceText(np.text.substr(0, mark))) {
            Np owner;
            owner.at = i;
            owner.text = np.text.substr(0, mark);
            owner.place = true;
            np.text = np.text.substr(mark + 3);
            nps.push_back(owner);
            owner_place = static_cast<int>(nps.size()) - 1;
          }
        }
        // "the office 12 shelf": a place said right before a support.
        int back_link = -1;  // a non-prefix link to the place right before
        bool back_prefix = false;
        for (size_t n = 0; n < chain.size(); ++n) {
          if (chain[n].to == static_cast<int>(nps.size()) - 1) {
            back_link = static_cast<int>(n);
            back_prefix = chain[n].from < 0 ||
                          std::find(prefix_links.begin(), prefix_links.end(), static_cast<int>(n)) !=
                              prefix_links.end();
          }
        }
        if (!np.pronoun && !np.place && k.furniture && !nps.empty() && nps.back().place &&
            !nps.back().pronoun && nps.back().at + 1 == i && owner_place < 0 && !back_prefix &&
            pending == v1::RELATION_WORD_UNSPECIFIED) {
          owner_place = static_cast<int>(nps.size()) - 1;
          subjects.erase(std::remove(subjects.begin(), subjects.end(), owner_place), subjects.end());
          group.erase(std::remove(group.begin(), group.end(), owner_place), group.end());
          // "a book is on the office 12 shelf": on the shelf, in office 12.
          if (back_link >= 0) chain[back_link].to = static_cast<int>(nps.size());
        }
        nps.push_back(np);
        const int index = static_cast<int>(nps.size()) - 1;
        if (owner_place >= 0) chain.push_back({index, v1::RELATION_IN, owner_place});
        if (pending != v1::RELATION_WORD_UNSPECIFIED) {
          // "a lamp and one notebook over the desk": both over it, in the
          // order said.
          if (pending_from >= 0 && !group.empty() && group.back() == pending_from) {
            for (int member : group) {
              if (member == pending_from) continue;
              bool own = false;
              for (const Link& l : chain) own |= l.from == member;
              if (!own) chain.push_back({member, pending, index});
            }
          }
          chain.push_back({pending_from, pending, index});
          if (pending_prefix) prefix_links.push_back(static_cast<int>(chain.size()) - 1);
          group.clear();
          pending = v1::RELATION_WORD_UNSPECIFIED;
          if (!pending_prefix) last_np = index;
        } else {
          subjects.push_back(index);
          last_np = index;
          prefix = false;
          group.push_back(index);
        }
        continue;
      }
      if (Is(k, K::kCount) && i + 1 < c.size() && Is(c[i + 1], K::kName)) continue;
      if (Is(k, K::kCount)) {
        // "two chairs" chunked as a count: an object with no words.
        const std::string noun = CountNoun(k);
        if (!noun.empty()) {
          Np np;
          np.at = i;
          np.text = noun;
          np.count = k.count;
          nps.push_back(np);
          subjects.push_back(static_cast<int>(nps.size()) - 1);
          last_np = static_cast<int>(nps.size()) - 1;
          prefix = false;
        }
        continue;
      }
      if (Is(k, K::kExist) || Is(k, K::kCopula) || Is(k, K::kVerb)) {
        close_pending();
        prefix = false;
        group.clear();
        continue;
      }
      if (Is(k, K::kOther) && SV(k.lower) == "of" && last_np >= 0 &&
          pending == v1::RELATION_WORD_UNSPECIFIED) {
        // "the desk of the reception"
        pending = v1::RELATION_IN;
        pending_from = last_np;
        pending_prefix = false;
        continue;
      }
      if (Is(k, K::kConj) || IsPunct(k, Punct::kComma) || IsPunct(k, Punct::kColon)) {
        close_pending();
        if (SV(k.lower) == "with" && last_np >= 0) {
          with_owner = last_np;
          group.clear();
        }
        // "Kettle on fridge, nook.", "a wet vac, in the cleaning cupboard,
        // Wellness room": a place closing the sentence is where the last
        // thing is.
        if (IsPunct(k, Punct::kComma) && pending == v1::RELATION_WORD_UNSPECIFIED &&
            last_np >= 0 && !(nps[last_np].place && KnownPlaceName(nps[last_np].text)) &&
            !nps[last_np].pronoun && i + 1 < c.size() && Is(c[i + 1], K::kName) &&
            (IsPlaceName(c[i + 1]) || KnownPlaceName(c[i + 1].text)) && !c[i + 1].indefinite &&
            (i + 2 == c.size() || Is(c[i + 2], K::kPunct))) {
          pending = v1::RELATION_IN;
          pending_from = last_np;
          pending_prefix = false;
          continue;
        }
        // "a mug on the table and a fridge": the next NP is a subject.
        if (pending == v1::RELATION_WORD_UNSPECIFIED) last_np = -1;
        continue;
      }
    }
    close_pending();
    if (nps.empty()) return;
    // Resolve pronouns: "in it" after a place is the place; "on it" is the
    // last object.
    std::vector<std::vector<int>> links_from(nps.size());
    std::vector<int> link_to(nps.size(), -1);
    for (size_t n = 0; n < chain.size(); ++n) {
      if (chain[n].from >= 0) links_from[chain[n].from].push_back(static_cast<int>(n));
      if (chain[n].to >= 0) link_to[chain[n].to] = static_cast<int>(n);
    }
    // "in the bottom cupboard in the Greenhouse": a place word that is
    // itself in a place is a piece of furniture there.
    for (size_t n = 0; n < nps.size(); ++n) {
      if (!nps[n].place || nps[n].pronoun || KnownPlaceName(nps[n].text)) continue;
      for (int m : links_from[n]) {
        const int to = chain[m].to;
        if (to >= 0 && nps[to].place && KnownPlaceName(nps[to].text)) nps[n].place = false;
      }
    }
    // The objects and places before each noun phrase (the last two, so that
    // one can be skipped).
    std::vector<std::pair<int, int>> objects_before(nps.size(), {-1, -1});
    std::vector<int> place_before(nps.size(), -1);
    for (size_t n = 1; n < nps.size(); ++n) {
      objects_before[n] = objects_before[n - 1];
      place_before[n] = place_before[n - 1];
      const Np& prev = nps[n - 1];
      if (prev.pronoun) continue;
      if (prev.place) {
        place_before[n] = static_cast<int>(n - 1);
      } else {
        objects_before[n] = {static_cast<int>(n - 1), objects_before[n].first};
      }
    }
    for (size_t n = 0; n < nps.size(); ++n) {
      if (!nps[n].pronoun) continue;
      v1::RelationWord via = v1::RELATION_WORD_UNSPECIFIED;
      int subject = -1;
      if (link_to[n] >= 0) {
        via = chain[link_to[n]].relation;
        subject = chain[link_to[n]].from;
      }
      // "a fridge next to it": not the fridge itself.
      std::string prior_object, prior_place;
      const auto [last, second] = objects_before[n];
      const int object = last == subject ? second : last;
      if (object >= 0) prior_object = nps[object].text;
      if (place_before[n] >= 0) prior_place = nps[place_before[n]].text;
      const bool into = via == v1::RELATION_IN || via == v1::RELATION_INSIDE ||
                        via == v1::RELATION_AT;
      if (!prior_object.empty() && !into) {
        nps[n].text = prior_object;
      } else if (!prior_place.empty()) {
        nps[n].text = prior_place;
        nps[n].place = true;
      } else if (d_.last_place >= 0 && into) {
        nps[n].text = reading_.places[d_.last_place].name;
        nps[n].place = true;
      } else if (!d_.last_object.empty()) {
        nps[n].text = d_.last_object;
      }
    }
    // The place of the sentence: a prefix place ("in the kitchen, ..."), or
    // the last place a chain ends in.
    std::string place;
    for (const Link& l : chain) {
      if (l.to >= 0 && nps[l.to].place && !nps[l.to].text.empty()) place = nps[l.to].text;
    }
    for (int s : subjects) {
      if (nps[s].place && place.empty() && has_frame) place = nps[s].text;
    }
    if (place.empty() && has_frame) {
      for (const Np& np : nps) {
        if (np.place) {
          place = np.text;
          break;
        }
      }
    }
    // "the study, ..., where an hourglass sat on the mantelpiece": the
    // place said before the objects.
    if (place.empty()) {
      for (size_t n = 0; n < nps.size(); ++n) {
        if (!nps[n].place || nps[n].pronoun) continue;
        bool before_objects = true;
        for (size_t m = 0; m < n; ++m) before_objects &= nps[m].place;
        if (before_objects) place = nps[n].text;
      }
    }
    if (place.empty() && line_place_ >= 0) place = reading_.places[line_place_].name;
    // An object whose target is a place may stand in an unnamed place told
    // in the sentence before.
    std::vector<ObjectStatement> facts;
    std::set<std::string> located;  // objects with an AT fact already
    auto object_at_place = [&](const Np& np, const std::string& where,
                               v1::RelationWord via = v1::RELATION_AT) {
      if (located.count(ToLower(np.text))) return;
      located.insert(ToLower(np.text));
      // An object is AT its place; "next to the door of room X" stays next
      // to it.
      const bool beside = via == v1::RELATION_NEXT_TO || via == v1::RELATION_NEAR ||
                          via == v1::RELATION_BEHIND || via == v1::RELATION_IN_FRONT_OF ||
                          via == v1::RELATION_LEFT || via == v1::RELATION_RIGHT;
      facts.push_back(MakeObject(np, beside ? via : v1::RELATION_AT, where, true, span));
    };
    // Each link between two things: object relation object, or object in
    // place.
    std::set<int> described;
    for (const Link& l : chain) {
      if (l.to < 0) continue;
      const Np& target = nps[l.to];
      std::vector<int> froms;
      if (l.from >= 0) {
        froms.push_back(l.from);
      } else if (target.place) {
        // "In the kitchen, ...": the sentence's place, for what has no
        // relation of its own.
        continue;
      } else {
        // "On the shelf there are some books": the subjects with no
        // relation of their own.
        for (int s : subjects) {
          if (links_from[s].empty()) froms.push_back(s);
        }
      }
      for (int f : froms) {
        const Np& from = nps[f];
        if (from.text.empty() || target.text.empty()) continue;
        if (from.place && target.place) continue;  // places beside places
        if (from.place) continue;
        described.insert(f);
        if (target.place) {
          object_at_place(from, target.text, l.relation);
        } else {
          // The support in its place first: "table AT kitchen", then "mug
          // ON table".
          if (!located.count(ToLower(target.text))) {
            // The support's own place ("the desk in Anna's office"), else
            // the sentence's.
            std::string own;
            for (int m : links_from[l.to]) {
              if (chain[m].to >= 0 && nps[chain[m].to].place) own = nps[chain[m].to].text;
            }
            if (!own.empty()) {
              object_at_place(target, own);
            } else if (!place.empty()) {
              object_at_place(target, place);
            }
          }
          v1::RelationWord rel = l.relation;
          if (rel == v1::RELATION_AT) rel = v1::RELATION_NEXT_TO;
          facts.push_back(MakeObject(from, rel, target.text, false, span));
          located.insert(ToLower(from.text));
        }
      }
    }
    // Subjects with no relation of their own are in the place ("in the lab
    // you will find a robot arm and a 3D printer", "Lab 3 has a fridge").
    for (int s : subjects) {
      const Np& np = nps[s];
      if (np.place || np.text.empty() || described.count(s) || located.count(ToLower(np.text))) {
        continue;
      }
      if (!links_from[s].empty()) continue;
      if (!place.empty()) object_at_place(np, place);
    }
    if (facts.empty()) return;
    for (const ObjectStatement& f : facts) reading_.objects.push_back(f);
    // Mark what the object frame used; the places it named are mentions.
    for (size_t n = 0; n < nps.size(); ++n) {
      const bool subject_place = nps[n].place &&
                                 std::find(subjects.begin(), subjects.end(),
                                           static_cast<int>(n)) != subjects.end() &&
                                 !has_frame;
      if (!subject_place) (*used)[nps[n].at] = true;
    }
    for (size_t i = 0; i < c.size(); ++i) {
      if (Is(c[i], K::kRelation) || Is(c[i], K::kExist) || Is(c[i], K::kCount)) (*used)[i] = true;
    }
    if (!place.empty()) d_.object_place = place;
    d_.last_object = facts.back().object;
  }

  // "Object: pen, desk, room A": the object, what it is on, its place.
  bool ReadObjectNote(const Chunks& c, std::vector<bool>* used) {
    std::vector<size_t> names;
    for (size_t i = 0; i < c.size(); ++i) {
      if ((*used)[i]) continue;
      if (Is(c[i], K::kRelation)) return false;  // an ordinary sentence: read as one
      if (Is(c[i], K::kName) && !c[i].generic) names.push_back(i);
    }
    if (names.size() < 2) return false;
    const Span span{c.front().begin, c.back().end};
    Np object;
    object.text = c[names[0]].text;
    object.at = names[0];
    const Chunk& last = c[names.back()];
    const bool last_is_place = IsPlaceName(last);
    std::vector<ObjectStatement> facts;
    if (names.size() >= 3 && last_is_place) {
      Np support;
      support.text = c[names[1]].text;
      support.at = names[1];
      facts.push_back(MakeObject(support, v1::RELATION_AT, last.text, true, span));
      facts.push_back(MakeObject(object, v1::RELATION_ON, support.text, false, span));
    } else if (last_is_place) {
      facts.push_back(MakeObject(object, v1::RELATION_AT, last.text, true, span));
    } else {
      Np support;
      support.text = c[names[1]].text;
      facts.push_back(MakeObject(object, v1::RELATION_ON, support.text, false, span));
    }
    for (const ObjectStatement& f : facts) reading_.objects.push_back(f);
    for (size_t n : names) (*used)[n] = true;
    d_.last_object = object.text;
    if (last_is_place) d_.object_place = last.text;
    return true;
  }

  // "Alias: room A = the den": the first name, and its other names.
  bool ReadAliasNote(const Chunks& c, std::vector<bool>* used) {
    std::vector<size_t> names;
    for (size_t i = 0; i < c.size(); ++i) {
      if ((*used)[i]) continue;
      if (Is(c[i], K::kName) && !c[i].generic) names.push_back(i);
      if (Is(c[i], K::kSide) || Is(c[i], K::kPosition) || Is(c[i], K::kSize)) return false;
    }
    if (names.size() < 2) return false;
    const int index = AddPlace(c[names[0]].text, {c[names[0]].begin, c[names[0]].end});
    for (size_t n = 1; n < names.size(); ++n) AddAliasToPlace(index, c[names[n]].text);
    for (size_t n : names) (*used)[n] = true;
    ++facts_;
    return true;
  }

  // "There is also a toaster." after objects were put in a place.
  void ReadObjectsInContext(const Chunks& c, std::vector<bool>* used) {
    if (d_.object_place.empty()) return;
    size_t i = 0;
    while (i < c.size() && (Is(c[i], K::kConj) || Is(c[i], K::kPunct))) ++i;
    if (i >= c.size() || !Is(c[i], K::kExist)) return;
    if (c[i].lower.find("there") == std::string::npos) return;
    std::vector<ObjectStatement> facts;
    for (size_t k = i + 1; k < c.size(); ++k) {
      if (Is(c[k], K::kName) && !c[k].generic && !IsPlaceName(c[k])) {
        Np np;
        np.at = k;
        np.text = c[k].text;
        facts.push_back(MakeObject(np, v1::RELATION_AT, d_.object_place, true,
                                   {c[k].begin, c[k].end}));
        (*used)[k] = true;
      } else if (!Is(c[k], K::kConj) && !Is(c[k], K::kPunct)) {
        return;
      }
    }
    for (auto& f : facts) reading_.objects.push_back(f);
    if (!facts.empty()) (*used)[i] = true;
  }

  std::string CountNoun(const Chunk& k) const {
    std::vector<std::string> words = absl::StrSplit(k.lower, ' ', absl::SkipEmpty());
    if (words.size() < 2) return "";
    const std::string noun = words.back();
    if (Lexicon::Get().Is(noun, WordClass::kCountNoun) &&
        (noun == "rooms" || noun == "doors" || noun == "offices" || noun == "places")) {
      return "";
    }
    // "have 4 room": the chunker counts a singular room word after a
    // number above one only for a writer with no plural.
    if (noun == "room" || noun == "door" || noun == "office") return "";
    return Singular(noun);
  }

  static std::string Singular(const std::string& word) {
    static const std::set<std::string> kKeep = {"glass", "grass", "boss", "bus", "lens",
                                                "series", "news", "species", "chess", "press",
                                                "scissors", "glasses", "pants"};
    if (kKeep.count(ToLower(word)) || word.size() < 4) return word;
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

  ObjectStatement MakeObject(const Np& np, v1::RelationWord relation, const std::string& target,
                             bool target_is_place, Span span) const {
    ObjectStatement o;
    std::vector<std::string> words = absl::StrSplit(np.text, ' ', absl::SkipEmpty());
    o.count = np.count;
    std::string head = words.empty() ? np.text : words.back();
    const std::string singular = Singular(ToLower(head));
    if (np.count > 1 && !words.empty()) {
      // "two chairs" -> chair
      words.back() = Singular(words.back());
    }
    o.object = absl::StrJoin(words, " ");
    o.type = singular;
    for (size_t i = 0; i + 1 < words.size(); ++i) o.attributes.push_back(words[i]);
    o.relation = relation;
    o.target = target;
    o.target_is_place = target_is_place;
    o.span = span;
    return o;
  }

  // ---------------------------------------------------------------------
  // Places: sides, positions, aliases, sizes, relations, counts.

  void ReadItems(const Chunks& c, std::vector<bool>* used, const Sentence& s) {
    last_reference_chunk_ = -1;
    std::vector<Item> items;
    std::vector<PendingRelation> relations;
    int segment = 0;
    int clause_segment = 0;  // the first segment after the last colon
    std::set<int> trailing_sides;  // segments whose side closed the names before it
    std::map<int, Side> segment_side;
    const Chunk* pending_position = nullptr;
    bool pending_placeholder = false;
    Side placeholder_side = Side::kNone;
    std::optional<Chunk> pending_size;
    int alias_of = -1;          // item index waiting for its alias
    bool called = false;        // "a room called X"
    int pronoun_item = -1;      // "it": the last place
    bool in_parens = false;
    int parens_item = -1;
    bool parens_after_name = false;
    bool sequence_next = false;
    bool placing = false;       // the sentence says where places are
    bool equation_pending = false;
    int equation_item = -1;
    std::string parity;
    int pending_count = 0;
    bool count_total = false;
    bool sentence_far = false;
    bool saw_side = false;
    bool exist = false;
    bool call_pending = false;
    bool alias_pending = false;
    // A line that starts with a list marker or a key ("L-01", "3)", "- "):
    // one room per line.
    // "803 is Dr. Halvorsen's office", "809, the last door on the left, is
    // the Atrium Annex": a door's number, then the room's name.
    int door_number = 0;
    size_t number_at = c.size();
    size_t first_name = 0;
    while (first_name < c.size() &&
           (Is(c[first_name], K::kSide) || Is(c[first_name], K::kPunct) ||
            (Is(c[first_name], K::kPosition) && c[first_name].item_marker))) {
      ++first_name;
    }
    if (first_name + 2 < c.size() && Is(c[first_name], K::kName) && c[first_name].number &&
        !(*used)[first_name]) {
      int value = 0;
      if (absl::SimpleAtoi(c[first_name].text, &value) && value > 0) {
        for (size_t n = first_name + 1; n < c.size(); ++n) {
          if (Is(c[n], K::kName) && !c[n].generic) {
            door_number = value;
            number_at = first_name;
            break;
          }
          if (!(Is(c[n], K::kCopula) || Is(c[n], K::kPunct) || Is(c[n], K::kPosition) ||
                Is(c[n], K::kSide) || Is(c[n], K::kOther))) {
            break;
          }
        }
      }
    }
    // (A key such as "L-01" or "R2" is a side and a position of one word.)
    const bool marker_line = s.bulleted ||
                             (!c.empty() && Is(c[0], K::kPosition) && c[0].item_marker) ||
                             (c.size() > 1 && Is(c[0], K::kSide) && Is(c[1], K::kPosition) &&
                              c[0].first == c[1].first);
    // "- Right-hand side: Severn, Tamar, Wye": a side and its list on a
    // bullet's line; its commas separate rooms, not remarks.
    bool side_list_line = false;
    for (size_t n = 0, side = 0; n < c.size() && !Is(c[n], K::kName); ++n) {
      if (Is(c[n], K::kSide)) side = 1;
      if (side && IsPunct(c[n], Punct::kColon)) side_list_line = true;
    }
    int pair_position = 0;      // "pair two": the second on both sides
    // Which segment each chunk is in.
    std::vector<int> segment_of(c.size(), 0);
    {
      int seg = 0;
      bool parens = false;
      for (size_t n = 0; n < c.size(); ++n) {
        if (SegmentBreak(c[n])) {
          if (IsPunct(c[n], Punct::kOpen)) parens = true;
          if (IsPunct(c[n], Punct::kClose)) parens = false;
          if (!parens) ++seg;
        }
        segment_of[n] = seg;
      }
    }
    int call_subject = -1;
    int reverse_of = -1;

    auto last_item = [&](bool same_segment) -> int {
      if (items.empty()) return -1;
      if (same_segment && items.back().segment != segment) return -1;
      return static_cast<int>(items.size()) - 1;
    };
    auto previous_significant = [&](size_t i) -> const Chunk* {
      for (size_t p = i; p-- > 0;) {
        if ((*used)[p]) continue;
        if (Is(c[p], K::kOther) || Is(c[p], K::kVerb)) continue;
        return &c[p];
      }
      return nullptr;
    };
    // "opposite it", "before that": the last relation's reference is the
    // place told before (the last item unless it is the relation's own
    // subject, else the last place of the text); false when there is none.
    auto refer_to_place_before = [&](const Chunk& k, int subject) -> bool {
      std::string ref;
      if (!items.empty() && (subject < 0 || subject != static_cast<int>(items.size()) - 1)) {
        ref = items.back().name;
      } else if (d_.last_place >= 0) {
        ref = reading_.places[d_.last_place].name;
      }
      if (ref.empty()) return false;
      relations.back().references.push_back(ref);
      relations.back().reference_spans.push_back({k.begin, k.end});
      return true;
    };
    // Is there a name ahead in this clause before the segment ends (for a
    // position said before its name: "the first door on the left is X")?
    auto name_ahead = [&](size_t i) -> bool {
      for (size_t n = i + 1; n < c.size(); ++n) {
        if ((*used)[n]) continue;
        const Chunk& k = c[n];
        if (Is(k, K::kName)) return !k.generic || n + 1 < c.size();
        if (Is(k, K::kSide) || Is(k, K::kCopula) || Is(k, K::kExist) || Is(k, K::kVerb) ||
            Is(k, K::kCalled) || Is(k, K::kOther) || Is(k, K::kFarEnd) ||
            Is(k, K::kNearEnd) || Is(k, K::kLook) || Is(k, K::kSequence) ||
            Is(k, K::kPronoun)) {
          continue;
        }
        if (Is(k, K::kPunct) && (k.punct == Punct::kColon || k.punct == Punct::kDash ||
                                 k.punct == Punct::kEquals || k.punct == Punct::kArrow ||
                                 k.punct == Punct::kComma)) {
          // "Left first: the boiler room" / "number four, is the quiet zone".
          continue;
        }
        return false;
      }
      return false;
    };

    clause_starts_.clear();
    for (size_t i = 0; i < c.size(); ++i) {
      if ((*used)[i]) {
        // "so forgive the punctuation you are standing in the hallway ...
        // on your left": the robot's clause starts another; no side
        // crosses it.
        if (Is(c[i], K::kHere) && !in_parens) clause_starts_.insert(++segment);
        continue;
      }
      const Chunk& k = c[i];
      if (SegmentBreak(k)) {
        if (IsPunct(k, Punct::kOpen)) {
          in_parens = true;
          parens_item = last_item(false);
          // "Boardroom East (the Annex)" names it again; "Boardroom East
          // - door slams (D2)" tells a remark's label.
          parens_after_name = parens_item >= 0 && i > 0 && Is(c[i - 1], K::kName) &&
                              c[i - 1].end == items[parens_item].span.end;
        }
        if (IsPunct(k, Punct::kClose)) in_parens = false;
        if (Is(k, K::kSequence)) {
          sequence_next = true;
          placing = true;
        }
        // A colon after a name is "is": "Reception: left, first".
        if (!in_parens) ++segment;
        if (IsPunct(k, Punct::kColon)) clause_segment = segment;
        continue;
      }
      switch (k.kind) {
        case K::kName: {
          // "we call it the hatch", "aka the office": after a naming word a
          // word for a door or a room is the other name ("we call it the
          // room" is none).
          static const std::set<std::string> kBare = {"room", "rooms", "door", "doors", "one",
                                                      "ones", "place", "space", "area", "bit"};
          const Chunk* named_by = previous_significant(i);
          const bool named = k.generic && !kBare.count(ToLower(k.text)) &&
                             (alias_pending || (named_by != nullptr && (Is(*named_by, K::kAlias) ||
                                                                        Is(*named_by, K::kCalled))));
          if (k.generic && !named) {
            // "the room on the left is ...", "the next one".
            pending_placeholder = true;
            break;
          }
          const Chunk* prev = previous_significant(i);
          // "We call room A John's office": the first name, then its alias.
          if (call_pending) {
            if (call_subject < 0) {
              Item item;
              item.name = k.text;
              item.span = {k.name_begin, k.end};
              item.segment = segment;
              item.placed = false;
              items.push_back(item);
              call_subject = static_cast<int>(items.size()) - 1;
            } else {
              items[call_subject].aliases.push_back(k.text);
              call_pending = false;
              call_subject = -1;
              ++facts_;
            }
            break;
          }
          // "The quiet room is another name for room A".
          if (reverse_of >= 0 && prev != nullptr && Is(*prev, K::kAlias)) {
            Item item;
            item.name = k.text;
            item.span = {k.name_begin, k.end};
            item.segment = segment;
            item.placed = false;
            item.aliases.push_back(items[reverse_of].name);
            for (const std::string& a : items[reverse_of].aliases) item.aliases.push_back(a);
            items.erase(items.begin() + reverse_of);
            items.push_back(item);
            reverse_of = -1;
            ++facts_;
            break;
          }
          // "the box room, handy for storage or a little office": a thing
          // said with "a" after "or" is a use, no other name.
          if (prev != nullptr && Is(*prev, K::kAlias) && SV(prev->lower) == "or" && k.indefinite) {
            alias_pending = false;
            break;
          }
          // "we never had the heart to call it anything else": no name.
          if (prev != nullptr && absl::StrContains(prev->lower, "call") && !k.quoted &&
              !k.capitalized && !k.code && OnlyWordsThatNameNothing(k.text)) {
            alias_pending = false;
            break;
          }
          const bool after_alias = (prev != nullptr && Is(*prev, K::kAlias)) || alias_pending;
          alias_pending = false;
          const bool after_called = prev != nullptr && Is(*prev, K::kCalled);
          if ((after_alias || (after_called && !pending_placeholder && !pending_position)) &&
              (alias_of >= 0 || last_item(false) >= 0 || pronoun_item >= 0)) {
            const int target = alias_of >= 0 ? alias_of
                               : pronoun_item >= 0 && last_item(true) < 0 ? -2
                                                                          : last_item(false);
            if (target == -2) {
              AddAliasToPlace(d_.last_place, k.text);
            } else {
              items[target].aliases.push_back(k.text);
            }
            alias_of = -1;
            ++facts_;
            break;
          }
          if (after_alias && pronoun_item >= 0) {
            AddAliasToPlace(pronoun_item, k.text);
            ++facts_;
            break;
          }
          if (after_alias && d_.last_place >= 0 && items.empty()) {
            AddAliasToPlace(d_.last_place, k.text);
            ++facts_;
            break;
          }
          if (!relations.empty() && relations.back().references.size() <
                                        static_cast<size_t>(relations.back().needed)) {
            relations.back().references.push_back(k.text);
            relations.back().reference_spans.push_back({k.name_begin, k.end});
            last_reference_chunk_ = static_cast<int>(i);
            break;
          }
          // "the art people call it the pottery", "(the kids call it the
          // fort)": who calls it so, no name.
          if (i + 1 < c.size() && (Is(c[i + 1], K::kAlias) || Is(c[i + 1], K::kCalled)) &&
              absl::StrContains(c[i + 1].lower, "call") &&
              !absl::StartsWith(c[i + 1].lower, "which") &&
              !absl::StartsWith(c[i + 1].lower, "that") &&
              !absl::StartsWith(c[i + 1].lower, "what") && !k.capitalized && !k.code &&
              !k.place_head) {
            break;
          }
          if (in_parens && parens_item >= 0) {
            // "(John's office)" is another name; "(long story)" is not, nor
            // the things of a remark ("(we keep the fridge there)").
            bool opens = prev != nullptr && (Is(*prev, K::kAlias) || Is(*prev, K::kCalled));
            for (size_t b = i; !opens && parens_after_name && b-- > 0;) {
              if (IsPunct(c[b], Punct::kOpen)) {
                opens = true;
              } else if (c[b].lower == "not" || c[b].lower == "never") {
                break;  // "(not 10.02 as on the plan)"
              } else if (Is(c[b], K::kName) || Is(c[b], K::kVerb) || Is(c[b], K::kPronoun) ||
                         Is(c[b], K::kExist) || Is(c[b], K::kCopula) || Is(c[b], K::kYes)) {
                break;
              }
            }
            // "(our big square rehearsal room, 5 x 5)" describes it.
            static const std::set<std::string> kGenericHeads = {"room", "space", "area", "place",
                                                                "one", "spot"};
            bool owned = k.owned || k.indefinite;
            for (size_t b = i; b-- > 0 && !owned;) {
              if (!IsPunct(c[b], Punct::kOpen)) continue;
              const std::string before = ToLower(std::string(text_.substr(c[b].end, k.begin - c[b].end)));
              for (absl::string_view det : {"our ", "my ", "a ", "an ", "their ", "your "}) {
                owned |= absl::StartsWith(absl::StripLeadingAsciiWhitespace(before), det);
              }
              break;
            }
            // "Helsinki (meeting room)": a bare kind in lower case, too.
            const bool bare_kind = !k.has_article && k.words >= 2 && SV(k.head) == "room";
            const bool describes = !k.quoted && !k.capitalized && !k.code &&
                                   (owned || bare_kind) && kGenericHeads.count(k.head) > 0;
            // With no word that names ("aka", "we call it"), brackets hold a
            // remark as often as a name: a plain word in lower case there
            // ("(grey carpet)", "(older nameplate ...)") is the remark.
            const bool marked = prev != nullptr && (Is(*prev, K::kAlias) || Is(*prev, K::kCalled));
            const bool plain = !marked && !k.quoted && !k.capitalized && !k.code &&
                               NameLikelihood(k.text) < kPlainWord;
            if (opens && !describes && !plain && Plausibility(k) >= Plausible::kMedium) {
              items[parens_item].aliases.push_back(k.text);
              ++facts_;
            }
            break;
          }
          // "Anna's office is room A": two names for one room.
          if (prev != nullptr && Is(*prev, K::kCopula) && !pending_position &&
              !pending_placeholder && last_item(true) >= 0 &&
              items[last_item(true)].position == 0 && !saw_side_in_segment(segment_side, segment) &&
              !k.indefinite && Plausibility(k) >= Plausible::kMedium &&
              // ("the lab is cosy": a plain word says what it is like.)
              !(!k.quoted && !k.capitalized && !k.code && NameLikelihood(k.text) < kPlainWord)) {
            Item& first = items[last_item(true)];
            // "Anna's office is room A": the code is the room's name.
            if (LooksLikeCode(k.text) && !LooksLikeCode(first.name)) {
              first.aliases.push_back(first.name);
              first.name = k.text;
              first.span = {k.begin, k.end};
            } else {
              first.aliases.push_back(k.text);
            }
            ++facts_;
            break;
          }
          if (i == number_at) break;  // the door's number, not a name
          // A word that names nothing, or a name where no place is said
          // ("it's not my fault", "as you walk away").
          const Plausible plausible = Plausibility(k);
          if (!Licensed(c, *used, i, plausible)) break;
          // "the Marigold Lounge - a generous space", "the study is a fine
          // square room": a description of the place before, no name.
          if (k.indefinite && prev != nullptr && !items.empty() &&
              (Is(*prev, K::kCopula) || IsPunct(*prev, Punct::kDash) ||
               IsPunct(*prev, Punct::kComma) || IsPunct(*prev, Punct::kOpen) ||
               IsPunct(*prev, Punct::kColon))) {
            break;
          }
          // "Third is the second lounge, lovely space, about 5 by 5": after
          // the one room a position names, a name that is no proper name
          // describes it.
          if (prev != nullptr && IsPunct(*prev, Punct::kComma) && !items.empty() &&
              items.back().single_slot && items.back().segment == segment - 1 &&
              plausible < Plausible::kStrong && !sequence_next && pending_position == nullptr) {
            size_t next = i + 1;
            while (next < c.size() && (*used)[next]) ++next;
            const bool subject = next < c.size() && (Is(c[next], K::kCopula) ||
                                                     Is(c[next], K::kSide) ||
                                                     Is(c[next], K::kPosition));
            if (!subject) break;
          }
          // In a list line with a marker ("L-01 Plant Room 2B - HVAC,
          // restricted access"), what follows the room after a dash or a
          // comma is a remark.
          if (marker_line && !side_list_line && !items.empty() && pending_position == nullptr &&
              !sequence_next && prev != nullptr &&
              (IsPunct(*prev, Punct::kDash) || IsPunct(*prev, Punct::kComma) ||
               IsPunct(*prev, Punct::kColon))) {
            break;
          }
          Item item;
          item.name = k.text;
          item.span = {k.name_begin, k.end};
          item.segment = segment;
          if (auto it = segment_side.find(segment); it != segment_side.end()) {
            item.side = it->second;
            item.side_before = true;
          }
          if (pending_placeholder && placeholder_side != Side::kNone) {
            item.side = placeholder_side;
            item.side_before = true;
          }
          if (pending_position != nullptr) {
            item.position = pending_position->position;
            item.middle = pending_position->middle;
            item.door_number = pending_position->door_number;
            item.from_robot = FromRobot(*pending_position);
            item.position_stated = true;
            // "Third is X", "The first one, nearest to us, is X": one room.
            item.single_slot = i > 0 && Is(c[i - 1], K::kCopula) && !pending_position->item_marker;
            pending_position = nullptr;
          }
          if (pending_size.has_value()) {
            SetSize(&item, *pending_size);
            pending_size.reset();
          }
          item.sequence = sequence_next;
          item.after_exist = exist;
          if (door_number > 0 && items.empty()) {
            item.numbered = door_number;
            // "805 is just 805": the number is its name.
            (void)0;
          }
          sequence_next = false;
          pending_placeholder = false;
          placeholder_side = Side::kNone;
          items.push_back(item);
          if (!relations.empty() && relations.back().subject == -1 &&
              relations.back().references.size() >= static_cast<size_t>(relations.back().needed)) {
            relations.back().subject = static_cast<int>(items.size()) - 1;
          }
          pronoun_item = -1;
          break;
        }
        case K::kSide: {
          placing = true;
          saw_side = true;
          Side side = k.side;
          if (k.value == "other" || k.value == "same") {
            // "on the other side": across from the side being told; "on the
            // same side": that side.
            const Side told = !segment_side.empty() ? segment_side.rbegin()->second : d_.side;
            side = k.value == "other" ? Other(told) : told;
            if (side == Side::kNone) break;
          }
          // "... the corner lab at the very end on your right side there are
          // two rooms": a side before "there are" opens what follows.
          const size_t next = i + 1;
          // "... on your right side the first one is room 904": so does a
          // position said as the subject of what follows.
          bool position_subject = false;
          if (next < c.size() && Is(c[next], K::kPosition) && !c[next].item_marker) {
            size_t after = next + 1;
            while (after < c.size() && Is(c[after], K::kName) && c[after].generic) ++after;
            position_subject = after < c.size() && Is(c[after], K::kCopula);
          }
          const bool opens = next < c.size() && (Is(c[next], K::kExist) || Is(c[next], K::kCount) ||
                                                  IsPunct(c[next], Punct::kColon) ||
                                                  position_subject);
          if (opens) {
            bool before = false;
            for (const Item& item : items) before |= item.segment == segment;
            if (before) ++segment;
          }
          segment_side[segment] = side;
          if (pending_placeholder) placeholder_side = side;
          if (!parity.empty()) {
            (parity == "odd" ? d_.odd_side : d_.even_side) = side;
            (parity == "odd" ? d_.even_side : d_.odd_side) = Other(side);
            parity.clear();
          }
          // Items of this segment said before the side ("the kitchen is on
          // your left").
          int trailing = -1;
          for (size_t n = 0; n < items.size() && !opens; ++n) {
            Item& item = items[n];
            if (item.segment == segment && (item.side == Side::kNone || !item.side_before)) {
              item.side = side;
              item.side_before = false;
              if (trailing < 0) trailing = static_cast<int>(n);
            }
          }
          // "301, 303, 305 on the left": the side closes a run of names with
          // none of their own.
          if (trailing >= 0) trailing_sides.insert(segment);
          for (int n = trailing - 1; n >= 0; --n) {
            Item& item = items[n];
            if (item.side != Side::kNone || item.segment != items[n + 1].segment - 1 ||
                item.sequence || items[n + 1].sequence) {
              break;
            }
            bool side_before = false;
            for (const auto& [seg, told] : segment_side) {
              side_before |= seg >= clause_segment && seg < item.segment &&
                             !trailing_sides.count(seg);
            }
            if (side_before) break;
            item.side = side;
          }
          if (in_parens && parens_item >= 0 && items[parens_item].side == Side::kNone) {
            items[parens_item].side = side;
          }
          // "the kitchen, on your left, ...": a remark on the item before.
          if (!opens && last_item(true) < 0 && !items.empty() &&
              items.back().side == Side::kNone && items.back().segment == segment - 1 &&
              !name_ahead(i)) {
            items.back().side = side;
          }
          if (pending_count > 0) {
            reading_.side_counts[static_cast<int>(side)] = pending_count;
            pending_count = 0;
            ++facts_;
          }
          break;
        }
        case K::kPosition: {
          placing = true;
          // "the fourth and last door": one place, said twice.
          if (i >= 2 && Is(c[i - 1], K::kConj) && Is(c[i - 2], K::kPosition)) break;
          if (k.item_marker) {
            pending_position = &k;
            break;
          }
          const int back = last_item(true) >= 0 ? last_item(true)
                           : (!items.empty() && items.back().segment == segment - 1 &&
                              !name_ahead(i))
                               ? static_cast<int>(items.size()) - 1
                               : -1;
          const bool forward = name_ahead(i) &&
                               (back < 0 || items[back].position_stated ||
                                NextIsCopulaThenName(c, *used, i));
          // "the first door on your right, closest to you": said twice, and
          // the second says it counts from the robot.
          if (!forward && back >= 0 && items[back].position_stated && FromRobot(k) &&
              std::abs(items[back].position) == std::abs(k.position)) {
            items[back].from_robot = true;
            items[back].position = k.position;
          }
          if (!forward && back >= 0 && !items[back].position_stated) {
            items[back].position = k.position;
            items[back].middle = k.middle;
            items[back].door_number = k.door_number;
            items[back].from_robot = FromRobot(k);
            items[back].position_stated = true;
          } else if (in_parens && parens_item >= 0 && !items[parens_item].position_stated) {
            items[parens_item].position = k.position;
            items[parens_item].position_stated = true;
          } else if (k.value == "pair") {
            pair_position = k.position;
          } else if (pending_position == nullptr) {
            pending_position = &k;
          } else if (FromRobot(k) && std::abs(pending_position->position) == std::abs(k.position)) {
            pending_position = &k;  // "the first door, closest to you, is ..."
          } else if (pending_position->item_marker && !k.item_marker && !k.door_number &&
                     k.position > 0) {
            // "3. Left, second: B-19": the list counts both sides, the
            // words count this one.
            pending_position = &k;
          }
          break;
        }
        case K::kSize: {
          const int target = in_parens && parens_item >= 0 ? parens_item
                             : last_item(false) >= 0       ? last_item(false)
                                                           : -1;
          if (pronoun_item >= 0 && last_item(true) < 0) {
            SetSizeOfPlace(pronoun_item, k);
          } else if (target >= 0) {
            SetSize(&items[target], k);
          } else if (d_.last_place >= 0 && !name_ahead(i)) {
            SetSizeOfPlace(d_.last_place, k);
          } else {
            pending_size = k;
          }
          ++facts_;
          break;
        }
        case K::kCount: {
          // "three rooms on the left", "divided into six rooms".
          if (!segment_side.empty()) {
            // "on the right, where there are two rooms"
            reading_.side_counts[static_cast<int>(segment_side.rbegin()->second)] = k.count;
            ++facts_;
          } else {
            pending_count = k.count;
            count_total = true;
          }
          break;
        }
        case K::kAlias: {
          if (k.value == "same") {
            // "Room 2.05 and Dr. Okafor's office are the same room": the
            // second is another name of the first. "(we call it the
            // playroom, it's the same room)" only says so again.
            const bool pronoun_subject = i > 0 && Is(c[i - 1], K::kPronoun);
            if (items.size() >= 2 && !pronoun_subject) {
              Item second = items.back();
              items.pop_back();
              items.back().aliases.push_back(second.name);
              for (const std::string& a : second.aliases) items.back().aliases.push_back(a);
              ++facts_;
            }
            break;
          }
          if (k.value == "reverse" && last_item(false) < 0 && pronoun_item < 0) {
            // "Another name for X is Y", "alias for X: Y".
            call_pending = true;
            call_subject = -1;
            break;
          }
          if (k.value == "reverse") {
            reverse_of = last_item(false);
            if (reverse_of < 0 && pronoun_item >= 0) {
              // "It is another name for X": the place before.
              Item item;
              item.name = reading_.places[pronoun_item].name;
              item.segment = segment;
              item.placed = false;
              items.push_back(item);
              reverse_of = static_cast<int>(items.size()) - 1;
            }
            break;
          }
          alias_pending = true;
          alias_of = pronoun_item >= 0 && last_item(true) < 0 ? -1 : last_item(false);
          // "the Dragon Cave but the grownups call it the library": who
          // calls it so is no place; the name goes to the place before.
          if (absl::StartsWith(k.lower, "call") && items.size() >= 2 && i > 0 &&
              Is(c[i - 1], K::kName) && c[i - 1].text == items.back().name) {
            items.pop_back();
            alias_of = static_cast<int>(items.size()) - 1;
          }
          if (alias_of < 0 && pronoun_item < 0 && !items.empty()) alias_of = last_item(false);
          break;
        }
        case K::kCalled: {
          called = true;
          const bool call = absl::StrContains(k.lower, "call ") || absl::EndsWith(k.lower, " call") ||
                            absl::StrContains(k.lower, "calls") ||
                            absl::StrContains(k.lower, "refer");
          // "K-114, which the staff call the ink closet", "9.03, but we all
          // call it the Armory": another name of the place before.
          const Chunk* before = previous_significant(i);
          const bool relative = before != nullptr &&
                                (Is(*before, K::kPronoun) || Is(*before, K::kConj) ||
                                 IsPunct(*before, Punct::kComma)) &&
                                !items.empty();
          const bool it_follows = i + 1 < c.size() && Is(c[i + 1], K::kPronoun) &&
                                  (SV(c[i + 1].lower) == "it" || SV(c[i + 1].lower) == "them");
          if (call && (relative || it_follows) && !items.empty()) {
            alias_pending = true;
            alias_of = static_cast<int>(items.size()) - 1;
          } else if (call) {
            call_pending = true;
            call_subject = -1;
          }
          break;
        }
        case K::kPronoun: {
          // "people might call it that": the other name was said before.
          // "we called it that": the same, with the "it".
          const bool after_call =
              i > 0 && (Is(c[i - 1], K::kAlias) || Is(c[i - 1], K::kCalled) ||
                        (i > 1 && Is(c[i - 1], K::kPronoun) && SV(c[i - 1].lower) == "it" &&
                         (Is(c[i - 2], K::kAlias) || Is(c[i - 2], K::kCalled))));
          if ((alias_pending || call_pending) && after_call &&
              (SV(k.lower) == "that" || SV(k.lower) == "this" || SV(k.lower) == "so" ||
               SV(k.lower) == "the same")) {
            alias_pending = false;
            call_pending = false;
            alias_of = -1;
            break;
          }
          // "Between them is the gym": the two places told last.
          if ((SV(k.lower) == "them" || SV(k.lower) == "these" || SV(k.lower) == "those" ||
               SV(k.lower) == "both" || SV(k.lower) == "the two") &&
              !relations.empty() && relations.back().kind == RelationKind::kBetween &&
              relations.back().references.empty()) {
            std::vector<std::string> last_two;
            for (auto it = recent_places_.rbegin(); it != recent_places_.rend() && last_two.size() < 2;
                 ++it) {
              if (std::find(last_two.begin(), last_two.end(), *it) == last_two.end()) {
                last_two.push_back(*it);
              }
            }
            for (auto it = last_two.rbegin(); it != last_two.rend(); ++it) {
              relations.back().references.push_back(*it);
              relations.back().reference_spans.push_back({k.begin, k.end});
            }
            break;
          }
          // "before that the sluice room", "after that, the gym": the place
          // told before is the reference, the next one the subject.
          if ((SV(k.lower) == "that" || SV(k.lower) == "this" || SV(k.lower) == "it") && i > 0 &&
              (Is(c[i - 1], K::kBefore) || Is(c[i - 1], K::kAfter)) && !relations.empty() &&
              relations.back().references.empty()) {
            if (refer_to_place_before(k, -1)) {
              relations.back().subject = static_cast<int>(items.size());
              break;
            }
          }
          // "..., the gym, which is the last room": the reference goes on
          // being described.
          if ((SV(k.lower) == "which" || SV(k.lower) == "that") && last_reference_chunk_ >= 0 &&
              last_reference_chunk_ + 2 >= static_cast<int>(i)) {
            const Chunk& ref = c[last_reference_chunk_];
            Item item;
            item.name = ref.text;
            item.span = {ref.begin, ref.end};
            item.segment = segment;
            items.push_back(item);
            last_reference_chunk_ = -1;
            break;
          }
          if (SV(k.lower) == "it" || SV(k.lower) == "its" || SV(k.lower) == "this one" ||
              SV(k.lower) == "that one" || SV(k.lower) == "that room" || SV(k.lower) == "this room" ||
              SV(k.lower) == "the latter" || SV(k.lower) == "which" || SV(k.lower) == "that") {
            if (!items.empty() && (SV(k.lower) == "which" || SV(k.lower) == "that")) {
              pronoun_item = -1;  // "the kitchen, which is ..." -> the item
            } else if (!relations.empty() && relations.back().references.size() <
                                                  static_cast<size_t>(relations.back().needed)) {
              // "opposite it", "after it"
              // "The lab comes after it": the place told before the lab.
              refer_to_place_before(k, relations.back().subject);
            } else if (items.empty()) {
              // "it" after a comma is the item told before it in this
              // sentence ("the second is the fishbowl, it is 4 by 5 m").
              pronoun_item = d_.last_place;
            }
          }
          break;
        }
        case K::kAfter: case K::kBefore: case K::kOpposite: case K::kBetween:
        case K::kNextTo: case K::kEndOf: {
          PendingRelation r;
          r.kind = Is(k, K::kAfter)      ? RelationKind::kAfter
                   : Is(k, K::kBefore)   ? RelationKind::kBefore
                   : Is(k, K::kOpposite) ? RelationKind::kOpposite
                   : Is(k, K::kBetween)  ? RelationKind::kBetween
                   : Is(k, K::kEndOf)    ? RelationKind::kAtEndOf
                                         : RelationKind::kNextTo;
          r.words = Is(k, K::kAfter)      ? "after"
                    : Is(k, K::kBefore)   ? "before"
                    : Is(k, K::kOpposite) ? "opposite"
                    : Is(k, K::kBetween)  ? "between"
                    : Is(k, K::kEndOf)    ? "at the end of"
                    : SV(k.lower) == "connects to" || SV(k.lower) == "connected to" ? "connects to"
                                                                           : "next to";
          r.needed = Is(k, K::kBetween) ? 2 : 1;
          r.subject = last_item(true) >= 0 ? last_item(true) : -1;
          relations.push_back(r);
          placing = true;
          break;
        }
        case K::kRelation: {
          // A relation between places ("next to the lab", "in front of
          // the archive") that the object reader left.
          if (k.relation == v1::RELATION_NEXT_TO || k.relation == v1::RELATION_NEAR ||
              k.relation == v1::RELATION_IN_FRONT_OF || k.relation == v1::RELATION_BEHIND) {
            PendingRelation r;
            r.kind = k.relation == v1::RELATION_NEAR ? RelationKind::kNear
                     : k.relation == v1::RELATION_NEXT_TO ? RelationKind::kNextTo
                                                          : RelationKind::kOpposite;
            r.words = k.relation == v1::RELATION_NEAR      ? "near"
                      : k.relation == v1::RELATION_NEXT_TO ? "next to"
                                                           : "opposite";
            r.subject = last_item(true) >= 0 ? last_item(true) : -1;
            relations.push_back(r);
          }
          break;
        }
        case K::kFarEnd:
          d_.from_far = true;
          sentence_far = true;
          placing = true;
          break;
        case K::kNearEnd:
          d_.from_far = false;
          break;
        case K::kParity:
          parity = k.value;
          break;
        case K::kSequence:
          sequence_next = true;
          placing = true;
          break;
        case K::kExist:
          exist = true;
          break;
        case K::kLook:
          break;
        default:
          break;
      }
      (void)called;
      (void)equation_pending;
      (void)equation_item;
    }
    (void)count_total;
    (void)sentence_far;
    // "There is the lab": a place in the side being told, or a place by its
    // words; "there is a plant" says nothing about where.
    if (exist && !placing) {
      bool place_like = false;
      for (const Item& item : items) {
        for (size_t n = 0; n < c.size(); ++n) {
          if (Is(c[n], K::kName) && c[n].text == item.name && IsPlaceName(c[n])) place_like = true;
        }
      }
      placing = d_.side != Side::kNone || place_like;
      if (!placing && !items.empty()) {
        for (size_t n = 0; n < c.size(); ++n) {
          if (Is(c[n], K::kName) && !c[n].generic && !(*used)[n]) {
            object_without_place_ = {c[n].begin, c[n].end};
            break;
          }
        }
      }
    }
    // A count said with no side is the floor's: "this floor has five rooms".
    if (pending_count > 0) {
      reading_.room_count = pending_count;
    }
    // A position with no name after it: "Last is the gym." has the name
    // before; "door 2." alone names nothing.
    if (pending_position != nullptr && !items.empty() && !items.back().position_stated) {
      items.back().position = pending_position->position;
      items.back().from_robot = FromRobot(*pending_position);
      items.back().position_stated = true;
    } else if (pending_position != nullptr && !pending_position->item_marker && !items.empty() &&
               !(items.back().position_stated &&
                 items.back().position == pending_position->position)) {
      // ("2. Library Lounge (second left)" says the place's position twice.)
      Unclear u;
      u.span = {pending_position->begin, pending_position->end};
      u.text = std::string(text_.substr(u.span.begin, u.span.end - u.span.begin));
      u.reason = "a door without a name: what is it called?";
      reading_.not_understood.push_back(u);
    }
    if (pair_position > 0) {
      for (Item& item : items) {
        if (!item.position_stated) {
          item.position = pair_position;
          item.position_stated = true;
        }
      }
    }
    // A sentence of names alone continues the list told before ("Left
    // side." then "The kitchen." "The lab.").
    bool only_names = !items.empty();
    int remark_depth = 0;  // inside brackets: a remark about the item
    for (size_t i = 0; i < c.size(); ++i) {
      if (IsPunct(c[i], Punct::kOpen)) ++remark_depth;
      if (IsPunct(c[i], Punct::kClose) && remark_depth > 0) --remark_depth;
      if (remark_depth > 0 && !items.empty() && !Is(c[i], K::kSide) && !Is(c[i], K::kPosition)) {
        continue;
      }
      // "* Office 4B - perfect for a team of four": after a list item's one
      // room and a dash, a remark.
      if (marker_line && items.size() == 1 && i > 0 && Is(c[i - 1], K::kName) &&
          (IsPunct(c[i], Punct::kDash) ||
           (IsPunct(c[i], Punct::kComma) &&
            std::none_of(c.begin() + static_cast<std::ptrdiff_t>(i), c.end(), [](const Chunk& k) {
              return Is(k, K::kSide) || Is(k, K::kPosition);
            })))) {
        break;
      }
      if ((*used)[i]) continue;
      const bool remark = i > 0 && (IsPunct(c[i - 1], Punct::kOpen) ||
                                    IsPunct(c[i - 1], Punct::kComma) ||
                                    IsPunct(c[i - 1], Punct::kDash) ||
                                    // "Office 4B - a generous 25 sq m"
                                    (Is(c[i - 1], K::kName) && c[i - 1].indefinite));
      // "Clear your desk.": a thing of the listener's, no room of the list.
      if (Is(c[i], K::kName) && c[i].owned) only_names = false;
      const bool parenthesised = i > 0 && IsPunct(c[i - 1], Punct::kOpen);
      if (!(Is(c[i], K::kName) || Is(c[i], K::kPunct) || Is(c[i], K::kConj) ||
            Is(c[i], K::kPosition) || (Is(c[i], K::kOther) && c[i].count > 0) ||
            (Is(c[i], K::kSize) && remark) ||
            // "- Kiosk 4 / aka "snack hatch"": a list item's other name.
            (Is(c[i], K::kAlias) && (parenthesised || (marker_line && items.size() == 1))))) {
        only_names = false;
      }
    }
    // Only a list item on its own line, or a lone name after a heading,
    // goes on with the list ("Flibber the jabberwock." does not).
    const bool list_open = d_.list_open;
    d_.list_open = false;
    // "Left side! ONE room! The Engine Room!": a count or "nearest first"
    // after a heading keeps the list open.
    if (list_open && items.empty() && !c.empty() &&
        std::all_of(c.begin(), c.end(), [](const Chunk& k) {
          return Is(k, K::kCount) || Is(k, K::kNearEnd) || Is(k, K::kFarEnd) ||
                 Is(k, K::kPunct);
        })) {
      d_.list_open = true;
      ++facts_;
      return;
    }
    if (only_names && d_.side != Side::kNone && list_open &&
        (s.own_line || items.size() == 1)) {
      placing = true;
      d_.list_open = true;  // the next line may go on with it
    }
    // "Left side:" or "Left: the kitchen, the lab" opens a list the next
    // lines may go on with.
    // So does "left side, nearest first: the Hatchery".
    if (!c.empty() && Is(c[0], K::kSide)) {
      for (size_t n = 1; n < c.size() && !Is(c[n], K::kName); ++n) {
        if (IsPunct(c[n], Punct::kColon)) {
          d_.list_open = true;
          break;
        }
      }
    }
    // A name with nothing said about it, in a sentence that places
    // nothing, is not a place fact ("The weather is nice today").
    std::vector<Item> kept;
    std::set<int> relation_subjects;
    for (const PendingRelation& r : relations) {
      if (r.references.empty()) continue;
      relation_subjects.insert(r.subject >= 0 ? r.subject : static_cast<int>(items.size()) - 1);
    }
    for (size_t n = 0; n < items.size(); ++n) {
      const Item& item = items[n];
      const bool related = relation_subjects.count(static_cast<int>(n)) > 0;
      if (placing || related || item.has_size || !item.aliases.empty() ||
          item.position_stated || item.side != Side::kNone || item.numbered > 0) {
        kept.push_back(item);
      }
    }
    const bool dropped = kept.size() < items.size();
    (void)dropped;
    // Mark the places said relative to others.
    std::vector<PlaceRelation> resolved_now;
    for (const PendingRelation& r : relations) {
      if (r.references.empty()) continue;
      if (r.kind == RelationKind::kAtEndOf || r.kind == RelationKind::kNear ||
          r.words == "connects to") {
        continue;
      }
      const std::string* subject = nullptr;
      if (r.subject >= 0 && r.subject < static_cast<int>(items.size())) {
        subject = &items[r.subject].name;
      } else if (r.subject == -1 && !items.empty()) {
        subject = &items.back().name;
      }
      for (Item& item : kept) {
        if (subject != nullptr && item.name == *subject) {
          item.related = true;
          item.related_before = r.kind == RelationKind::kBefore;
        }
      }
      if (subject != nullptr) {
        resolved_now.push_back({*subject, r.references[0], r.kind, r.words});
      }
    }
    // "..., and room 3 is also known as X": an alias, not a place told.
    std::vector<bool> in_parens_at(c.size(), false);
    for (size_t n = 0, depth = 0; n < c.size(); ++n) {
      if (IsPunct(c[n], Punct::kOpen)) ++depth;
      if (IsPunct(c[n], Punct::kClose) && depth > 0) --depth;
      in_parens_at[n] = depth > 0;
    }
    std::map<int, std::pair<bool, bool>> segment_words;  // segment -> (place word, attribute)
    for (size_t n = 0; n < c.size(); ++n) {
      if (in_parens_at[n]) continue;
      auto& [place_word, attribute] = segment_words[segment_of[n]];
      place_word |= Is(c[n], K::kSide) || Is(c[n], K::kPosition) || Is(c[n], K::kSequence) ||
                    Is(c[n], K::kExist);
      attribute |= Is(c[n], K::kAlias) || Is(c[n], K::kCalled) || Is(c[n], K::kSize);
    }
    for (Item& item : kept) {
      if (item.position_stated || !item.placed) continue;
      const auto [place_word, attribute] = segment_words[item.segment];
      if (attribute && !place_word && item.segment > 0 && item.side == Side::kNone) {
        item.attribute_only = true;
      }
    }
    items = std::move(kept);
    if (items.empty() && !segment_side.empty()) {
      // "Left side:", "Look to the left.": the side the next sentences tell.
      d_.side = segment_side.rbegin()->second;
      d_.listing = true;
      d_.list_open = true;
      ++facts_;
    }
    CommitItems(items, segment_side, placing, saw_side, resolved_now);
    for (PendingRelation& r : relations) {
      if (r.references.empty()) continue;
      std::string subject;
      if (r.subject >= 0 && r.subject < static_cast<int>(items.size())) {
        subject = items[r.subject].name;
      } else if (r.subject == -1 && !items.empty()) {
        subject = items.back().name;
      }
      if (subject.empty()) continue;
      for (size_t n = 0; n < r.references.size(); ++n) {
        if (SameName(subject, r.references[n])) continue;
        AddPlace(r.references[n], r.reference_spans[n]);
        PlaceRelation rel;
        rel.a = subject;
        rel.b = r.references[n];
        rel.kind = r.kind;
        rel.words = r.words;
        if (r.kind == RelationKind::kBetween && n > 0) {
          rel.kind = RelationKind::kBetween;
          rel.words = "next to";
        }
        // "after" and "before" only order places.
        if (rel.kind == RelationKind::kAfter || rel.kind == RelationKind::kBefore) {
          order_relations_.push_back(rel);
        } else {
          reading_.relations.push_back(rel);
        }
      }
    }
    (void)s;
  }

  // Segments of the sentence being read that start a clause of their own.
  std::set<int> clause_starts_;

  static bool saw_side_in_segment(const std::map<int, Side>& sides, int segment) {
    return sides.count(segment) > 0;
  }

  bool NextIsCopulaThenName(const Chunks& c, const std::vector<bool>& used, size_t i) const {
    for (size_t n = i + 1; n < c.size(); ++n) {
      if (used[n]) continue;
      if (Is(c[n], K::kSide) || Is(c[n], K::kOther)) continue;
      if (Is(c[n], K::kCopula) || Is(c[n], K::kExist) || IsPunct(c[n], Punct::kColon) ||
          IsPunct(c[n], Punct::kDash) || IsPunct(c[n], Punct::kEquals)) {
        for (size_t m = n + 1; m < c.size(); ++m) {
          if (used[m]) continue;
          if (Is(c[m], K::kName)) return !c[m].generic;
          if (Is(c[m], K::kOther) || Is(c[m], K::kVerb)) continue;
          return false;
        }
        return false;
      }
      return false;
    }
    return false;
  }

  void SetSize(Item* item, const Chunk& k) const {
    item->has_size = true;
    item->width = k.width;
    item->length = k.length;
    item->area = k.area;
    item->approximate = k.approximate;
  }

  void SetSizeOfPlace(int index, const Chunk& k) {
    if (index < 0) return;
    PlaceFact& p = reading_.places[index];
    p.has_size = true;
    p.width = k.width;
    p.length = k.length;
    p.area = k.area;
    p.size_approximate = k.approximate;
  }

  void AddAliasToPlace(int index, const std::string& alias) {
    if (index < 0 || IsFloorLabel(alias)) return;
    PlaceFact& p = reading_.places[index];
    for (const std::string& a : p.aliases) {
      if (SameName(a, alias)) return;
    }
    if (SameName(p.name, alias)) return;
    p.aliases.push_back(alias);
    IndexName(alias, index);
  }

  // The place of this name (or alias), added when new.
  int AddPlace(const std::string& name, Span span) {
    int i = FindPlace(name);
    if (i < 0) i = ShortFormOf(name);
    if (i >= 0) {
      PlaceFact& p = reading_.places[i];
      // The first mention orders the places.
      if (span.end > 0 && (p.span.end == 0 || span.begin < p.span.begin)) p.span = span;
      return i;
    }
    IndexName(name, static_cast<int>(reading_.places.size()));
    PlaceFact p;
    p.name = name;
    p.kind = KindOfName(name);
    p.span = span;
    reading_.places.push_back(p);
    return static_cast<int>(reading_.places.size()) - 1;
  }

  // "301, 303, 305 on the left. 301 is the sewing room": the door told by
  // its number gets its name, where it was told.
  int NameNumberedDoor(const Item& item) {
    const std::string number = absl::StrCat(item.numbered);
    const int door = FindPlace(number);
    if (door < 0 || FindPlace(item.name) >= 0 || reading_.places[door].name != number) {
      return AddPlace(item.name, item.span);
    }
    PlaceFact& p = reading_.places[door];
    p.name = item.name;
    p.kind = KindOfName(item.name);
    IndexName(item.name, door);
    return door;
  }

  void CommitItems(const std::vector<Item>& items, const std::map<int, Side>& segment_side,
                   bool placing, bool saw_side,
                   const std::vector<PlaceRelation>& pending_relations = {}) {
    // The side of a segment with none: the one before it in the sentence,
    // else (for a subject before its predicate) the one after it, else the
    // side being told.
    // `first`: the side was said before the name (a heading, a list).
    auto side_for = [&](const Item& item, bool* first) -> Side {
      *first = item.side_before;
      if (item.side != Side::kNone) return item.side;
      if (!placing || item.attribute_only || !item.placed) return Side::kNone;
      Side before = Side::kNone, after = Side::kNone;
      auto crosses_clause = [&](int from, int to) {  // a clause starts in (from, to]
        auto it = clause_starts_.upper_bound(from);
        return it != clause_starts_.end() && *it <= to;
      };
      for (const auto& [seg, side] : segment_side) {
        if (seg < item.segment && !crosses_clause(seg, item.segment)) before = side;
        if (seg > item.segment && after == Side::kNone && !crosses_clause(item.segment, seg)) {
          after = side;
        }
      }
      *first = true;
      if (before != Side::kNone) return before;
      if (item.sequence && d_.side != Side::kNone) return d_.side;
      *first = false;
      if (after != Side::kNone) return after;
      *first = true;
      // A place said relative to another takes its side from that one.
      return item.related ? Side::kNone : d_.side;
    };
    Side last_side = d_.side;
    for (const Item& item : items) {
      const int index = item.numbered > 0 ? NameNumberedDoor(item) : AddPlace(item.name, item.span);
      committed_place_ = index;
      ++facts_;
      PlaceFact& p = reading_.places[index];
      for (const std::string& alias : item.aliases) AddAliasToPlace(index, alias);
      if (item.has_size) {
        p.has_size = true;
        p.width = item.width;
        p.length = item.length;
        p.area = item.area;
        p.size_approximate = item.approximate;
      }
      d_.last_place = index;
      recent_places_.push_back(p.name);
      bool side_first = false;
      Side side = side_for(item, &side_first);
      // "X comes after Y" with Y placed already: X's side and order now,
      // so that "then Z" counts on from X.
      if (item.related && !item.position_stated) {
        for (const PlaceRelation& r : pending_relations) {
          if (r.a != item.name) continue;
          if (&r - pending_relations.data() > 64) break;  // a sane sentence has a few
          const int b = FindPlace(r.b);
          if (b < 0) continue;
          const PlaceFact& ref = reading_.places[b];
          if (ref.side == Side::kNone) continue;
          int order = 0;
          Side s2 = ref.side;
          if (r.kind == RelationKind::kAfter && ref.order > 0) order = ref.order + 1;
          if (r.kind == RelationKind::kBefore && ref.order > 1) order = ref.order - 1;
          if (r.kind == RelationKind::kOpposite) {
            s2 = Other(ref.side);
            order = ref.order;
          }
          if (r.kind != RelationKind::kAfter && r.kind != RelationKind::kBefore &&
              r.kind != RelationKind::kOpposite) {
            continue;
          }
          if (side == Side::kNone || side == s2) {
            side = s2;
            if (order != 0) {
              p.order = order;
              p.order_source = OrderSource::kRelation;
              if (order > 0) d_.last_near[static_cast<int>(side)] = std::max(d_.last_near[static_cast<int>(side)], order);
            }
          }
        }
      }
      // Odd and even door numbers: the number says the side.
      int position = item.position;
      if (item.door_number && position > 0 && d_.odd_side != Side::kNone &&
          (side == Side::kNone || !item.side_before)) {
        const bool odd = position % 2 == 1;
        side = odd ? d_.odd_side : d_.even_side;
        position = (position + 1) / 2;
      }
      if (item.numbered > 0) {
        // A room numbered on its door: its order comes from the numbers
        // (Resolve), its side from odd and even when they were said.
        if (d_.odd_side != Side::kNone) {
          side = item.numbered % 2 == 1 ? d_.odd_side : d_.even_side;
        }
        door_numbers_[index] = item.numbered;
      }
      if (side == Side::kNone) continue;
      if (p.side != Side::kNone && p.side != side) {
        // Said again on another side: the later, stated one wins when the
        // first was only carried over.
        if (item.side == Side::kNone) continue;
        p.contradicted = p.order_source == OrderSource::kStated;
      }
      p.side = side;
      last_side = side;
      const int s = static_cast<int>(side);
      // Told again after "I got those backwards": the side's count starts
      // over and the new order wins.
      const bool retold = d_.correcting;
      if (retold && !d_.corrected_side[s]) {
        d_.corrected_side[s] = true;
        d_.last_near[s] = 0;
        d_.last_far[s] = 0;
      }
      if (retold && !item.position_stated && p.order != 0) {
        p.order = 0;
        p.order_source = OrderSource::kNone;
        p.contradicted = false;
      }
      if (item.position_stated && (position != 0 || item.middle)) {
        int order = position;
        if (d_.from_far && order > 0 && !item.door_number && !item.from_robot) order = -order;
        if (p.order != 0 && p.order != order && p.order_source == OrderSource::kStated) {
          p.contradicted = true;
        }
        p.order = order;
        p.middle = item.middle;
        p.order_source = OrderSource::kStated;
        if (order > 0) d_.last_near[s] = order;
        if (order < 0) d_.last_far[s] = order;
      } else if (p.order == 0 && !p.middle && item.numbered == 0 &&
                 (!item.related || item.related_before)) {
        // Its place in the list told.
        if (d_.from_far) {
          p.order = d_.last_far[s] - 1;
          d_.last_far[s] = p.order;
        } else if (d_.last_far[s] < 0 && d_.last_near[s] == 0) {
          // After "the last one is X": the one before it.
          p.order = d_.last_far[s] - 1;
          d_.last_far[s] = p.order;
        } else {
          p.order = d_.last_near[s] + 1;
          d_.last_near[s] = p.order;
        }
        p.order_source = OrderSource::kSequence;
      }
      p.confidence = item.side != Side::kNone ? 1.0 : 0.8;
      side_first_[index] = side_first || item.sequence || item.after_exist;
      (void)saw_side;
    }
    if (last_side != Side::kNone && placing) d_.side = last_side;
    d_.listing = placing;
  }

  // ---------------------------------------------------------------------
  // After the whole text.

  // Rooms numbered on their doors, in the order of their numbers along
  // each side (numbers go up away from the robot).
  void OrderDoorNumbers() {
    for (Side side : {Side::kLeft, Side::kRight}) {
      std::vector<std::pair<int, int>> numbered;  // number, place
      for (const auto& [index, number] : door_numbers_) {
        if (reading_.places[index].side == side) numbered.emplace_back(number, index);
      }
      // Doors told by their number alone ("302, 304, 306 on the right").
      for (size_t i = 0; i < reading_.places.size(); ++i) {
        const PlaceFact& p = reading_.places[i];
        int number = 0;
        if (numbered.empty() || p.side != side || door_numbers_.count(static_cast<int>(i)) ||
            p.name.size() < 3 || !absl::SimpleAtoi(p.name, &number)) {
          continue;
        }
        numbered.emplace_back(number, static_cast<int>(i));
      }
      if (numbered.size() < 2) continue;
      std::sort(numbered.begin(), numbered.end());
      for (size_t n = 0; n < numbered.size(); ++n) {
        PlaceFact& p = reading_.places[numbered[n].second];
        if (p.order_source == OrderSource::kStated && p.order > 0) continue;
        if (p.order_source == OrderSource::kStated && p.order == -1 && n + 1 == numbered.size()) {
          continue;  // "809, the last door", the highest number: both agree
        }
        p.order = static_cast<int>(n) + 1;
        p.order_source = OrderSource::kSequence;
      }
    }
  }

  // "tiptoe", "the report", "Monday planning session" read as a side's
  // room: a word that names no room keeps no place in the side's order
  // (the rooms after it move up one), and is said not understood, so it
  // is asked about rather than put on a room.
  // "Level 2", "Floor 3", "2nd floor": which floor, never a room's other
  // name ("Osprey Room, Level 2").
  static bool IsFloorLabel(const std::string& name) {
    const std::vector<std::string> words = absl::StrSplit(ToLower(name), ' ', absl::SkipEmpty());
    if (words.size() != 2) return false;
    const Lexicon& lexicon = Lexicon::Get();
    return (lexicon.Is(words[0], WordClass::kBuilding) &&
            std::any_of(words[1].begin(), words[1].end(), ::isdigit)) ||
           (lexicon.Is(words[1], WordClass::kBuilding) &&
            std::any_of(words[0].begin(), words[0].end(), ::isdigit));
  }

  // Whether the name at `span` follows "the", "a", "our"...
  bool ArticleBefore(Span span) const {
    if (span.begin <= 0 || span.begin > static_cast<int>(text_.size())) return false;
    size_t b = static_cast<size_t>(span.begin);
    while (b > 0 && text_[b - 1] == ' ') --b;
    size_t a = b;
    while (a > 0 && absl::ascii_isalpha(static_cast<unsigned char>(text_[a - 1]))) --a;
    const std::string word = ToLower(std::string(text_.substr(a, b - a)));
    static const std::set<std::string> kArticles = {"the", "a", "an", "our", "my", "your",
                                                    "their", "his", "her", "its"};
    return kArticles.count(word) > 0;
  }

  // Whether the text speaks of the one word `name` as a person elsewhere:
  // "Maureen's desk", "Maureen says", "ask Tom" (so "then Maureen" is
  // whom one meets there, not the room's name).
  bool NamedAsPerson(const PlaceFact& p) const {
    if (p.name.empty() || absl::StrContains(p.name, ' ') ||
        !absl::ascii_isupper(static_cast<unsigned char>(p.name[0])) ||
        NameLikelihood(p.name) >= 1) {
      return false;
    }
    static const std::vector<std::string> kAfter = {
        "'s ",     "\xE2\x80\x99s ", " said",  " says",     " told",  " tells", " reckons",
        " thinks", " wants",      " asked", " asks", " mentioned", " knows", " will ", " is off",
        " sits ",  " works "};
    static const std::vector<std::string> kBefore = {"ask ", "tell ", "thanks ", "thank ",
                                                     "with ", "hi ", "hello ", "by "};
    return AnyOccurrence(p.name, [&](size_t at, size_t end) {
      if (static_cast<int>(at) == p.span.begin) return false;
      const std::string& lower = lower_text_;
      for (const std::string& a : kAfter) {
        if (lower.compare(end, a.size(), a) == 0) return true;
      }
      for (const std::string& b : kBefore) {
        if (at >= b.size() && lower.compare(at - b.size(), b.size(), b) == 0) return true;
      }
      return false;
    });
  }

  // Whether `test(at, end)` holds for one of the first 64 places the text
  // (in lower case, `lower_text_`) has `word` as a whole word.
  template <typename Test>
  bool AnyOccurrence(const std::string& word, Test test) const {
    if (lower_text_.empty()) lower_text_ = ToLower(std::string(text_));
    const std::string& lower = lower_text_;
    const std::string needle = ToLower(word);
    if (needle.empty()) return false;
    int seen = 0;
    for (size_t at = lower.find(needle); at != std::string::npos && ++seen <= 64;
         at = lower.find(needle, at + 1)) {
      const size_t end = at + needle.size();
      if ((at > 0 && absl::ascii_isalnum(static_cast<unsigned char>(lower[at - 1]))) ||
          (end < lower.size() && absl::ascii_isalnum(static_cast<unsigned char>(lower[end])))) {
        continue;
      }
      if (test(at, end)) return true;
    }
    return false;
  }

  // Whether every word of a name that title case capitalises starts with a
  // capital or a digit: "Kestrel", "Room 2.11", "Hall of the Ninth Lantern"
  // (not "the meeting room", "Nice panelling", "Lab coats").
  static bool TitleCased(const std::string& name) {
    static const std::set<std::string> kMinorWords = {
        "a", "an", "the", "of", "and", "or", "in", "on", "at", "for", "to", "by", "with", "de",
        "du", "la", "le", "van", "von", "&", "+", "-", "/"};
    bool any = false;
    for (absl::string_view word : absl::StrSplit(name, ' ', absl::SkipEmpty())) {
      const unsigned char first = static_cast<unsigned char>(word[0]);
      if (absl::ascii_isupper(first) || absl::ascii_isdigit(first)) {
        any = true;
      } else if (kMinorWords.count(ToLower(std::string(word))) == 0 && absl::ascii_isalpha(first)) {
        return false;
      }
    }
    return any;
  }

  // Whether a name shouts: four letters or more, all capitals ("FINISH",
  // "HAZARDS IDENTIFIED"; not "HR").
  static bool AllCapitals(const std::string& name) {
    int letters = 0;
    for (char ch : name) {
      if (!absl::ascii_isalpha(static_cast<unsigned char>(ch))) continue;
      if (!absl::ascii_isupper(static_cast<unsigned char>(ch))) return false;
      ++letters;
    }
    return letters >= 4;
  }

  // Another name is dropped: a person ("Mrs Achterberg"), a number alone
  // ("12"), or one plain word that no article makes a noun anywhere in the
  // text ("cancel", "requests"; "we call it the hatch" stays). A wrong word
  // on a room misleads as much as a wrong name.
  void DropUnlikelyAliases() {
    const auto is_alpha = [](char ch) { return absl::ascii_isalpha(static_cast<unsigned char>(ch)); };
    for (PlaceFact& p : reading_.places) {
      p.aliases.erase(std::remove_if(p.aliases.begin(), p.aliases.end(),
                                     [&](const std::string& alias) {
                                       return std::none_of(alias.begin(), alias.end(), is_alpha) ||
                                              NamesPerson(alias) ||
                                              (!absl::StrContains(alias, ' ') &&
                                               NameLikelihood(alias) < kPlainWord &&
                                               !WithArticleSomewhere(alias));
                                     }),
                      p.aliases.end());
    }
  }

  // Names the reading doubts keep their slot and are asked about rather
  // than put on a room (PlaceFact::weak_name):
  // - a number alone ("206", "07.43": a door's number, an extension, a
  //   count or a date of another column; "Room 206" names), or before
  //   words or with a unit ("2 pcs", "5.1.1 Sample Receipt", "4am"; "4-A"
  //   may be a door's code);
  // - where the writer gives the rooms' names in title case ("Kestrel",
  //   "Room 2.11"), a name in lower or sentence case ("the meeting room",
  //   "Lab coats": they describe or pass a room) or in capitals (a form's
  //   caption or a shout: "HAZARDS IDENTIFIED", "FINISH"). On ten rounds of
  //   testers' texts, 194 phrases in lower or sentence case and 23 in
  //   capitals were placed so, and not one of them was a room's name.
  // "left: 1 QA Lab, 2 Armoury, 3 Room 11-C", as the server lists doors:
  // where two or more names of a side open with the number of their own
  // position, the numbers mark the list and are no part of the names.
  void DropListNumbers() {
    for (Side side : {Side::kLeft, Side::kRight}) {
      std::vector<PlaceFact*> numbered;
      bool all = true;
      for (PlaceFact& p : reading_.places) {
        if (p.side != side || p.robot_here) continue;
        const size_t space = p.name.find(' ');
        const std::string first = p.name.substr(0, space);
        const bool marked = space != std::string::npos && p.order > 0 &&
                            first == std::to_string(p.order);
        if (marked) numbered.push_back(&p);
        all &= marked;
      }
      if (numbered.size() < 2 || !all) continue;
      for (PlaceFact* p : numbered) {
        const size_t number = p->name.find(' ');
        p->name =
            std::string(absl::StripAsciiWhitespace(p->name.substr(number)));
        p->kind = KindOfName(p->name);
        const size_t at =
            text_.find(p->name, static_cast<size_t>(p->span.begin));
        if (at != std::string::npos && at < static_cast<size_t>(p->span.end)) {
          p->span.begin = static_cast<int>(at);
        }
      }
    }
  }

  void MarkWeakNames() {
    const auto is_alpha = [](char ch) { return absl::ascii_isalpha(static_cast<unsigned char>(ch)); };
    const auto is_lower = [](char ch) { return absl::ascii_islower(static_cast<unsigned char>(ch)); };
    int titled = 0, untitled = 0;
    for (const PlaceFact& p : reading_.places) {
      if (p.side == Side::kNone || std::none_of(p.name.begin(), p.name.end(), is_alpha)) continue;
      ++(TitleCased(p.name) && !AllCapitals(p.name) ? titled : untitled);
    }
    const bool writer_capitalises = titled >= 2 && titled > untitled;
    for (PlaceFact& p : reading_.places) {
      if (p.side == Side::kNone || p.robot_here || p.name.empty()) continue;
      const bool has_letter = std::any_of(p.name.begin(), p.name.end(), is_alpha);
      const bool number_first =
          absl::ascii_isdigit(static_cast<unsigned char>(p.name[0])) &&
          (absl::StrContains(p.name, ' ') || std::any_of(p.name.begin(), p.name.end(), is_lower));
      // (One capitalised word that is no noun at all, "Ask", "Exhale",
      // "Adjust", opens an instruction; "Legal" is the one department
      // among 13 such on the testers' rounds.)
      const bool no_noun = !absl::StrContains(p.name, ' ') && NameLikelihood(ToLower(p.name)) < kNoName;
      p.weak_name = !has_letter || number_first || no_noun ||
                    (writer_capitalises && (!TitleCased(p.name) || AllCapitals(p.name)));
    }
  }

  // Whether the one word `word` follows an article somewhere in the text.
  bool WithArticleSomewhere(const std::string& word) const {
    return AnyOccurrence(word, [&](size_t at, size_t end) {
      return ArticleBefore({static_cast<int>(at), static_cast<int>(end)});
    });
  }

  void DropPlainWords() {
    std::vector<PlaceFact> kept;
    bool dropped = false;
    // What the text holds as things: "the kettle" on a shelf is no room.
    std::set<std::string> things;
    for (const ObjectStatement& o : reading_.objects) {
      things.insert(ToLower(o.object));
      things.insert(ToLower(o.type));
      if (!o.target_is_place) things.insert(ToLower(o.target));
    }
    for (const PlaceFact& p : reading_.places) {
      const double likelihood = NameLikelihood(p.name);
      // With an article a plain word may be a room's homely name ("the
      // pickle jar", "the bilge"), unless it is a thing of the text.
      // (A date, a title alone, a word of grammar, in capitals or not.)
      const bool lower_case = std::none_of(p.name.begin(), p.name.end(), [](char ch) {
        return absl::ascii_isupper(static_cast<unsigned char>(ch));
      });
      const bool plain_word =
          likelihood < kPlainWord && p.kind.empty() &&
          (likelihood < 0.3 ||
           (lower_case &&
            (!ArticleBefore(p.span) || (likelihood < 0.5 && things.count(ToLower(p.name))))));
      // A person ("then Dr. Varga", "Maureen" of "Maureen says") is whom one
      // meets behind a door, so the door keeps its slot and is asked about.
      const bool person = p.kind.empty() && (NamesPerson(p.name) || NamedAsPerson(p));
      // "Nearest the lift is Interview Room A", "face down the hall": the
      // lift, the stairs, the corridor itself are what one counts from,
      // never a room of the side (in lower case; "the Lift Lobby" is one).
      bool landmark = false;
      if (lower_case && p.kind != "lobby" && (p.side == Side::kLeft || p.side == Side::kRight)) {
        static const std::set<std::string> kLandmarks = {
            "lift",     "lifts",     "elevator", "elevators", "stairs",    "stairwell", "staircase",
            "stairway", "escalator", "fire exit", "fire door", "fire doors", "wall",     "walls"};
        std::string head = ToLower(p.name);
        landmark = kLandmarks.count(head) > 0 ||
                   Lexicon::Get().Is(head, WordClass::kCorridor);
        const size_t space = head.rfind(' ');
        if (!landmark && space != std::string::npos) landmark = kLandmarks.count(head.substr(space + 1)) > 0;
      }
      const bool plain = p.side != Side::kNone && !p.robot_here && p.aliases.empty() &&
                         !p.has_size && (plain_word || person || landmark);
      if (!plain) {
        kept.push_back(p);
        continue;
      }
      dropped = true;
      // It held a slot of the side's order only if no other place holds it
      // ("planted closer together: the pantry first, then the den").
      bool slot_shared = false;
      for (const PlaceFact& q : reading_.places) {
        slot_shared |= &q != &p && q.side == p.side && q.order == p.order &&
                       NameLikelihood(q.name) >= kPlainWord;
      }
      // (A landmark told first, "nearest the lift is X", counts no room.)
      if (p.order > 0 && (p.order_source == OrderSource::kSequence || landmark) && !slot_shared &&
          !person) {
        for (PlaceFact& q : reading_.places) {
          if (q.side == p.side && q.order > p.order && q.order_source == OrderSource::kSequence) {
            --q.order;
          }
        }
        for (PlaceFact& q : kept) {
          if (q.side == p.side && q.order > p.order && q.order_source == OrderSource::kSequence) {
            --q.order;
          }
        }
      }
      Unclear u;
      u.span = p.span;
      u.text = p.name;
      u.reason = person     ? "a person, not the name of a room: what is the room called?"
                 : landmark ? "a landmark of the corridor, not a room"
                            : "a word that names no room here";
      reading_.not_understood.push_back(u);
    }
    if (!dropped) return;
    reading_.places = std::move(kept);
    Reindex();
  }

  // "Two rooms on the right: Lockers and Showers, then Head of
  // Operations": when a side has more names in order than the text says it
  // has rooms, and as many pairs of them are joined by a bare "and" as
  // there are names too many, each such pair is one room's name.
  void JoinNamesSplitAtAnd() {
    for (const Side side : {Side::kLeft, Side::kRight}) {
      const int stated = reading_.side_counts[static_cast<int>(side)];
      std::vector<size_t> in_order;
      for (size_t i = 0; i < reading_.places.size(); ++i) {
        const PlaceFact& p = reading_.places[i];
        if (p.side == side && p.order > 0 && p.order_source != OrderSource::kRelation) {
          in_order.push_back(i);
        }
      }
      // "First right is Lockers and Showers, second right is Head of
      // Operations": the name after "and" takes the slot another name is
      // told to have, so the two are one.
      std::set<int> stated_slots;
      for (const PlaceFact& c : reading_.places) {
        if (c.side == side && c.order_source == OrderSource::kStated) stated_slots.insert(c.order);
      }
      auto slot_told = [&](const PlaceFact& b) {
        return b.order_source != OrderSource::kStated && stated_slots.count(b.order) > 0;
      };
      const int extra = stated > 0 ? static_cast<int>(in_order.size()) - stated : 0;
      std::sort(in_order.begin(), in_order.end(), [&](size_t a, size_t b) {
        return reading_.places[a].order < reading_.places[b].order;
      });
      std::vector<std::pair<size_t, size_t>> pairs;
      for (size_t k = 0; k + 1 < in_order.size(); ++k) {
        const PlaceFact& a = reading_.places[in_order[k]];
        const PlaceFact& b = reading_.places[in_order[k + 1]];
        if (b.order != a.order + 1 || b.order_source != OrderSource::kSequence ||
            a.span.end <= 0 || b.span.begin < a.span.end ||
            b.span.begin > static_cast<int>(text_.size()) || !a.aliases.empty() || a.has_size) {
          continue;
        }
        const std::string between = ToLower(std::string(absl::StripAsciiWhitespace(
            text_.substr(static_cast<size_t>(a.span.end),
                         static_cast<size_t>(b.span.begin - a.span.end)))));
        if (between == "and" || between == "&") pairs.emplace_back(in_order[k], in_order[k + 1]);
      }
      std::vector<std::pair<size_t, size_t>> told;
      for (const auto& pair : pairs) {
        if (slot_told(reading_.places[pair.second])) told.push_back(pair);
      }
      if (!told.empty()) {
        pairs = told;
      } else if (extra <= 0 || static_cast<int>(pairs.size()) != extra) {
        continue;  // no names too many, or which ones is unclear
      }
      const bool shift = told.empty();
      std::vector<bool> gone(reading_.places.size(), false);
      for (auto it = pairs.rbegin(); it != pairs.rend(); ++it) {
        PlaceFact& a = reading_.places[it->first];
        const PlaceFact& b = reading_.places[it->second];
        a.name = std::string(text_.substr(static_cast<size_t>(a.span.begin),
                                          static_cast<size_t>(b.span.end - a.span.begin)));
        a.span.end = b.span.end;
        a.kind = b.kind;
        for (const std::string& alias : b.aliases) a.aliases.push_back(alias);
        if (b.has_size) {
          a.has_size = true;
          a.width = b.width, a.length = b.length, a.area = b.area;
          a.size_approximate = b.size_approximate;
        }
        if (shift) {
          for (PlaceFact& q : reading_.places) {
            if (q.side == side && q.order_source == OrderSource::kSequence && q.order > b.order) {
              --q.order;
            }
          }
        }
        gone[it->second] = true;
      }
      std::vector<PlaceFact> kept;
      decltype(side_first_) side_first;
      for (size_t i = 0; i < reading_.places.size(); ++i) {
        if (gone[i]) continue;
        side_first[static_cast<int>(kept.size())] = side_first_[static_cast<int>(i)];
        kept.push_back(std::move(reading_.places[i]));
      }
      reading_.places = std::move(kept);
      side_first_ = std::move(side_first);
      Reindex();
    }
  }

  void Resolve() {
    OrderDoorNumbers();
    ResolveRelations();
    // Places in the order the text first names them.
    std::vector<std::pair<PlaceFact, bool>> ordered;
    for (size_t i = 0; i < reading_.places.size(); ++i) {
      ordered.emplace_back(reading_.places[i], side_first_[static_cast<int>(i)]);
    }
    std::stable_sort(ordered.begin(), ordered.end(), [](const auto& a, const auto& b) {
      return a.first.span.begin < b.first.span.begin;
    });
    side_first_.clear();
    for (size_t i = 0; i < ordered.size(); ++i) {
      reading_.places[i] = ordered[i].first;
      side_first_[static_cast<int>(i)] = ordered[i].second;
    }
    Reindex();
    JoinNamesSplitAtAnd();
    DropListNumbers();
    DropPlainWords();
    DropUnlikelyAliases();
    MarkWeakNames();
    // "The middle one": the side's count.
    for (PlaceFact& p : reading_.places) {
      if (!p.middle || p.side == Side::kNone) continue;
      int n = reading_.side_counts[static_cast<int>(p.side)];
      if (n == 0) {
        for (const PlaceFact& q : reading_.places) n += q.side == p.side ? 1 : 0;
      }
      if (n % 2 == 1) p.order = (n + 1) / 2;
      p.middle = false;
    }
    // A place alone on its side, said after its name ("room 7 is on the
    // right"), gets no order: nothing was counted.
    for (size_t i = 0; i < reading_.places.size(); ++i) {
      PlaceFact& p = reading_.places[i];
      if (p.side == Side::kNone || p.order_source != OrderSource::kSequence) continue;
      int on_side = 0;
      for (const PlaceFact& q : reading_.places) on_side += q.side == p.side ? 1 : 0;
      if (on_side == 1 && !side_first_[i] &&
          reading_.side_counts[static_cast<int>(p.side)] == 0) {
        p.order = 0;
        p.order_source = OrderSource::kNone;
      }
    }
    // The robot's place, or namings of it.
    bool described = !reading_.relations.empty() || reading_.room_count > 0;
    for (const PlaceFact& p : reading_.places) {
      described |= p.side != Side::kNone || p.has_size || !p.aliases.empty();
    }
    for (const auto& [naming, here] : here_) {
      const bool corridor = Lexicon::Get().Is(ToLower(KindOfName(naming.name)), WordClass::kCorridor);
      if ((described || corridor) && here) {
        if (reading_.robot_place.empty()) reading_.robot_place = naming.name;
        const int index = AddPlace(naming.name, naming.span);
        reading_.places[index].robot_here = true;
        for (const std::string& a : naming.aliases) AddAliasToPlace(index, a);
        // The robot's place goes last, as the graph's anchor.
        PlaceFact moved = reading_.places[index];
        reading_.places.erase(reading_.places.begin() + index);
        reading_.places.push_back(moved);
        Reindex();
      } else {
        reading_.namings.push_back(naming);
      }
    }
  }

  // "Interview One" after "Interview Room One", "Diaz's office" after
  // "Sergeant Diaz's Office": a name said short, the words it drops head
  // words or titles, never a number or a letter that tells rooms apart
  // ("Lab" is not "Lab 2"). The one earlier place it fits, or -1.
  int ShortFormOf(const std::string& name) const {
    const std::vector<std::string> short_words = ContentWords(name);
    const bool possessive = absl::StrContains(name, "'s") || absl::StrContains(name, "s'");
    if (short_words.empty() || (short_words.size() < 2 && !possessive)) return -1;
    const Lexicon& lexicon = Lexicon::Get();
    int found = -1;
    for (size_t p = 0; p < reading_.places.size(); ++p) {
      const std::vector<std::string> long_words = ContentWords(reading_.places[p].name);
      if (long_words.size() <= short_words.size()) continue;
      size_t k = 0;
      bool fits = true;
      for (const std::string& w : long_words) {
        if (k < short_words.size() && w == short_words[k]) {
          ++k;
          continue;
        }
        // A dropped word that tells rooms apart.
        const ClassSet cs = lexicon.ClassesOf(w);
        if (w.size() == 1 || std::any_of(w.begin(), w.end(), ::isdigit) ||
            cs.Has(WordClass::kNumberWord) || cs.Has(WordClass::kOrdinal) ||
            cs.Has(WordClass::kSide) || cs.Has(WordClass::kSizeWord)) {
          fits = false;
          break;
        }
      }
      if (!fits || k != short_words.size()) continue;
      if (found >= 0) return -1;  // fits two: say which
      found = static_cast<int>(p);
    }
    return found;
  }
  static std::vector<std::string> ContentWords(const std::string& name) {
    std::vector<std::string> words = absl::StrSplit(ToLower(StripArticle(name)), ' ', absl::SkipEmpty());
    for (std::string& w : words) {
      const std::string curly = "\xE2\x80\x99";
      if (const size_t at = w.find(curly); at != std::string::npos) w.replace(at, curly.size(), "'");
    }
    return words;
  }

  int FindPlace(const std::string& name) const {
    for (const std::string& key : Keys(name)) {
      if (auto it = place_index_.find(key); it != place_index_.end()) return it->second;
    }
    return -1;
  }
  void IndexName(const std::string& name, int index) {
    for (const std::string& key : Keys(name)) place_index_.emplace(key, index);
  }
  void Reindex() {
    place_index_.clear();
    for (size_t i = 0; i < reading_.places.size(); ++i) {
      IndexName(reading_.places[i].name, static_cast<int>(i));
      for (const std::string& a : reading_.places[i].aliases) IndexName(a, static_cast<int>(i));
    }
  }

  void ResolveRelations() {
    std::vector<PlaceRelation> all = reading_.relations;
    all.insert(all.end(), order_relations_.begin(), order_relations_.end());
    for (int pass = 0; pass < kMaxRelationPasses; ++pass) {
      bool changed = false;
      for (const PlaceRelation& r : all) {
        const int a = FindPlace(r.a), b = FindPlace(r.b);
        if (a < 0 || b < 0 || a == b) continue;
        PlaceFact& pa = reading_.places[a];
        PlaceFact& pb = reading_.places[b];
        auto set = [&](PlaceFact& p, Side side, int order) {
          if (p.side == Side::kNone && side != Side::kNone) {
            p.side = side;
            changed = true;
          }
          if (p.order == 0 && order != 0 && p.side == side) {
            p.order = order;
            p.order_source = OrderSource::kRelation;
            changed = true;
          }
        };
        switch (r.kind) {
          case RelationKind::kAfter:
            if (pb.side != Side::kNone) {
              set(pa, pb.side, pb.order > 0 ? pb.order + 1 : pb.order < -1 ? pb.order + 1 : 0);
            }
            if (pa.side != Side::kNone) set(pb, pa.side, pa.order > 1 ? pa.order - 1 : 0);
            break;
          case RelationKind::kBefore:
            if (pb.side != Side::kNone) {
              set(pa, pb.side, pb.order > 1 ? pb.order - 1 : pb.order < 0 ? pb.order - 1 : 0);
            }
            if (pa.side != Side::kNone) set(pb, pa.side, pa.order > 0 ? pa.order + 1 : 0);
            break;
          case RelationKind::kOpposite:
            if (pb.side == Side::kLeft || pb.side == Side::kRight) {
              set(pa, Other(pb.side), pb.order);
            }
            if (pa.side == Side::kLeft || pa.side == Side::kRight) {
              set(pb, Other(pa.side), pa.order);
            }
            break;
          case RelationKind::kNextTo:
            // "Next to the lab is the library": the door after it, or
            // before it when that one is told.
            if (pb.side != Side::kNone && pb.order > 0 && pa.order == 0) {
              const bool taken = std::any_of(
                  reading_.places.begin(), reading_.places.end(), [&](const PlaceFact& q) {
                    return q.side == pb.side && q.order == pb.order + 1;
                  });
              set(pa, pb.side, taken ? (pb.order > 1 ? pb.order - 1 : 0) : pb.order + 1);
            }
            [[fallthrough]];
          case RelationKind::kBetween:
          case RelationKind::kNear:
            if (pb.side != Side::kNone) set(pa, pb.side, 0);
            if (pa.side != Side::kNone && pb.side == Side::kNone && r.kind != RelationKind::kNear) {
              set(pb, pa.side, 0);
            }
            break;
          default:
            break;
        }
      }
      // "Between the lab and the gym": the order between theirs.
      for (size_t i = 0; i < reading_.relations.size(); ++i) {
        const PlaceRelation& r = reading_.relations[i];
        if (r.kind != RelationKind::kBetween || r.words != "between") continue;
        if (i + 1 >= reading_.relations.size()) continue;
        const PlaceRelation& r2 = reading_.relations[i + 1];
        if (r2.a != r.a) continue;
        const int a = FindPlace(r.a), b = FindPlace(r.b), c = FindPlace(r2.b);
        if (a < 0 || b < 0 || c < 0) continue;
        PlaceFact& pa = reading_.places[a];
        const PlaceFact& pb = reading_.places[b];
        const PlaceFact& pc = reading_.places[c];
        if (pa.order == 0 && pb.order > 0 && pc.order > 0 && std::abs(pb.order - pc.order) == 2) {
          pa.order = (pb.order + pc.order) / 2;
          pa.order_source = OrderSource::kRelation;
          changed = true;
        }
        if (pa.order == 0 && ((pb.order > 0 && pc.order == -1) || (pc.order > 0 && pb.order == -1))) {
          // "between lab 3 and the gym, which is the last": after lab 3.
          pa.order = std::max(pb.order, pc.order) + 1;
          pa.order_source = OrderSource::kRelation;
          changed = true;
        }
        // One end known: the place between is next to it, the other end
        // after that ("between the library and room K, with the library
        // nearest").
        PlaceFact& pc_mutable = reading_.places[c];
        PlaceFact& pb_mutable = reading_.places[b];
        for (auto [known, unknown] : {std::pair<PlaceFact*, PlaceFact*>{&pb_mutable, &pc_mutable},
                                      std::pair<PlaceFact*, PlaceFact*>{&pc_mutable, &pb_mutable}}) {
          if (pa.order == 0 && known->order == 1 && unknown->order == 0) {
            pa.order = 2;
            pa.order_source = OrderSource::kRelation;
            if (unknown->side == Side::kNone || unknown->side == known->side) {
              unknown->side = known->side;
              unknown->order = 3;
              unknown->order_source = OrderSource::kRelation;
            }
            changed = true;
          }
        }
      }
      if (!changed) break;
    }
  }

  absl::string_view text_;
  const ReadContext& context_;
  Reading reading_;
  Discourse d_;
  std::vector<std::string> place_names_;
  std::set<std::string> place_keys_;            // NameKeys of place_names_
  std::set<std::string> robot_names_;           // "a robot named Pim", lower case
  std::unordered_map<std::string, int> place_index_;  // NameKeys -> places
  mutable absl::flat_hash_map<std::string, std::vector<std::string>> keys_;
  std::vector<std::pair<Naming, bool>> here_;  // the naming, and whether "you are in"
  std::map<int, bool> side_first_;
  mutable std::string lower_text_;  // the text in lower case, made when first needed
  std::map<int, int> door_numbers_;  // place -> its door's number
  int committed_place_ = -1;  // the last place the current sentence told
  int line_place_ = -1;       // ... the previous sentence on the same line
  Span object_without_place_;
  // Places said after or before others: they order, they are no
  // connections.
  std::vector<PlaceRelation> order_relations_;
  std::vector<std::string> recent_places_;  // every place committed, in order
  int last_reference_chunk_ = -1;           // the last relation reference, in its sentence
  int facts_ = 0;
};

}  // namespace

namespace {

// A span of the rewritten text back on the message.
Span BackToMessage(Span span, const std::vector<int>& origin) {
  auto at = [&](int i) { return i >= 0 && i < static_cast<int>(origin.size()) ? origin[i] : -1; };
  int begin = -1, end = -1;
  for (int i = span.begin; i < span.end && begin < 0; ++i) begin = at(i);
  for (int i = span.end - 1; i >= span.begin && end < 0; --i) end = at(i) >= 0 ? at(i) + 1 : -1;
  if (begin < 0 || end < begin) return {0, 0};
  return {begin, end};
}

}  // namespace

namespace {

std::string Lowered(absl::string_view s) { return ToLower(CollapseSpaces(s)); }

constexpr const char* kOrdinalWords[] = {"first", "second", "third", "fourth", "fifth",
                                        "sixth", "seventh", "eighth", "ninth", "tenth"};

// "I don't know", "it has no name": the speaker declines the question.
bool Declines(absl::string_view answer) {
  const std::string a = Lowered(answer);
  for (const char* phrase :
       {"don't know", "do not know", "dont know", "no idea", "not sure", "no name",
        "doesn't have a name", "does not have a name", "has no name", "nobody knows",
        "no clue", "dunno", "can't remember", "cannot remember", "don't remember",
        "not named", "unnamed", "no one knows", "never named", "not a room", "isn't a room",
        "is not a room", "aren't rooms", "are not rooms", "not one of the rooms",
        "isn't one of the rooms", "no such room", "not a place", "isn't a place",
        "never mind", "nevermind", "ignore that", "forget it", "forget that"}) {
    if (absl::StrContains(a, phrase)) return true;
  }
  // A bare "no" says the last merge is wrong; it declines nothing.
  return a == "skip" || a == "pass";
}

// "the first one", "the last door": a position, not the name a question
// about a door asked for.
bool NamesARoom(const std::string& name) {
  const Lexicon& lexicon = Lexicon::Get();
  for (absl::string_view word : absl::StrSplit(name, ' ', absl::SkipEmpty())) {
    const ClassSet classes = lexicon.ClassesOf(ToLower(word));
    if (!(classes.Has(WordClass::kOrdinal) || classes.Has(WordClass::kDoor) ||
          classes.Has(WordClass::kLast) || classes.Has(WordClass::kDet) ||
          classes.Has(WordClass::kSide))) {
      return true;
    }
  }
  return false;
}

// The reading has what the question asked for.
bool Answers(const Reading& r, const Expectation& e) {
  switch (e.kind) {
    case Expectation::Kind::kPlaceOfName:
      for (const PlaceFact& p : r.places) {
        bool same = SameName(p.name, e.subject);
        for (const std::string& a : p.aliases) same |= SameName(a, e.subject);
        if (same && (p.side != Side::kNone || p.order != 0)) return true;
      }
      return false;
    case Expectation::Kind::kNameOfRoom:
      for (const PlaceFact& p : r.places) {
        // "Fourth is Ms Lin's office" to "the fourth door on your right?"
        const bool that_door =
            (p.side == e.side && (e.order == 0 || p.order == e.order)) ||
            (p.side == Side::kNone && e.order != 0 && p.order == e.order);
        if (that_door && !p.robot_here && NamesARoom(p.name)) return true;
      }
      return false;
    case Expectation::Kind::kPlaceOfObject:
      for (const ObjectStatement& o : r.objects) {
        if (SameName(o.object, e.subject) || SameName(o.target, e.subject)) return true;
      }
      return false;
    case Expectation::Kind::kNamesOfSide:
      for (const PlaceFact& p : r.places) {
        if (p.side == e.side && !p.robot_here && NamesARoom(p.name))
          return true;
      }
      return false;
  }
  return false;
}

// A span of the completed answer back on the answer itself.
void ShiftSpans(Reading* r, int prefix, int length) {
  auto shift = [&](Span& s) {
    s.begin = std::clamp(s.begin - prefix, 0, length);
    s.end = std::clamp(s.end - prefix, 0, length);
  };
  for (PlaceFact& p : r->places) shift(p.span);
  for (Naming& n : r->namings) shift(n.span);
  for (ObjectStatement& o : r->objects) shift(o.span);
  for (Unclear& u : r->not_understood) shift(u.span);
  for (QuestionStatement& q : r->questions) shift(q.span);
  for (MissionStatement& m : r->missions) shift(m.span);
  for (Span& s : r->confirmation_spans) shift(s);
  for (Denial& d : r->denied) shift(d.span);
}

Reading ReadData(absl::string_view text, const ReadContext& context);

}  // namespace

std::string CompleteAnswer(absl::string_view answer, const Expectation& e) {
  std::string a(absl::StripAsciiWhitespace(answer));
  std::string lower = Lowered(a);
  if (!e.subject.empty() && absl::StrContains(lower, Lowered(e.subject))) return "";
  // What only points at the subject: "it's called X", "that's X".
  static const std::vector<std::string> kPointers = {
      "it's called ", "it is called ", "it's named ", "it is named ", "that's called ",
      "that one is called ", "that one's called ", "that one is ", "the name is ",
      "its name is ", "it's name is ", "we call it ", "they call it ", "people call it ",
      "everyone calls it ", "that would be ", "that'd be ", "that's ", "that is ", "it's ",
      "it is ", "its ", "called ", "named ", "it was ", "this is ", "that was ",
      "there is a room called ", "there's a room called ", "there is a room named ",
      "there's a room named ", "a room called ", "a room named ", "the room is called ",
      "the room's called ", "that room is called ", "that room's called ", "it's a room called "};
  for (int pass = 0; pass < 2; ++pass) {
    for (const std::string& p : kPointers) {
      if (absl::StartsWith(lower, p)) {
        a = a.substr(p.size());
        lower = lower.substr(p.size());
        break;
      }
    }
    // "Oh, ", "Yes, ", "Sure - ".
    for (const char* lead : {"oh ", "oh, ", "yes, ", "yes ", "yeah, ", "sure, ", "ok, ",
                             "okay, ", "um, ", "well, ", "hmm, ", "ah, ", "right, "}) {
      if (absl::StartsWith(lower, lead) && e.kind != Expectation::Kind::kPlaceOfName) {
        a = a.substr(std::string(lead).size());
        lower = lower.substr(std::string(lead).size());
      }
    }
  }
  if (a.empty()) return "";
  switch (e.kind) {
    case Expectation::Kind::kPlaceOfName: {
      // "the second one" to "which door on your right is the gym?".
      std::string said = absl::StrCat("The ", e.subject, " is ", a);
      const bool has_side = absl::StrContains(lower, "left") || absl::StrContains(lower, "right");
      if (!has_side && (e.side == Side::kLeft || e.side == Side::kRight)) {
        while (!said.empty() && (said.back() == '.' || said.back() == '!')) said.pop_back();
        absl::StrAppend(&said, e.side == Side::kLeft ? " on your left." : " on your right.");
      }
      return said;
    }
    case Expectation::Kind::kNameOfRoom: {
      std::string room = "The room";
      if (e.order > 0 && e.order <= 10) room = absl::StrCat("The ", kOrdinalWords[e.order - 1], " room");
      if (e.order == -1) room = "The last room";
      const char* side = e.side == Side::kLeft ? " on your left" : e.side == Side::kRight ? " on your right" : "";
      // A name in quotes is taken whole; "Fourth is Ms Lin's office", "the
      // third one is the archive" say the door again first.
      std::string name = CollapseSpaces(a);
      {
        std::vector<std::string> words =
            absl::StrSplit(Lowered(name), ' ', absl::SkipEmpty());
        size_t w = 0, skip = 0;
        if (w < words.size() && words[w] == "the")
          skip += words[w++].size() + 1;
        if (w < words.size() &&
            Lexicon::Get().ClassesOf(words[w]).Has(WordClass::kOrdinal)) {
          skip += words[w++].size() + 1;
          if (w < words.size() && (words[w] == "one" || words[w] == "door")) {
            skip += words[w++].size() + 1;
          }
          if (w < words.size() && words[w] == "is") {
            skip += words[w++].size() + 1;
            if (skip < name.size()) name = name.substr(skip);
          }
        }
      }
      while (!name.empty() && (name.back() == '.' || name.back() == '!')) name.pop_back();
      return absl::StrCat(room, side, " is \"", name, "\".");
    }
    case Expectation::Kind::kPlaceOfObject:
      return absl::StrCat("The ", e.subject, " is ", a);
    case Expectation::Kind::kNamesOfSide:
      // "Reception, then the Family Rest Area" to "which rooms are on your
      // left?"
      return absl::StrCat(
          e.side == Side::kLeft ? "On your left: " : "On your right: ", a);
  }
  return "";
}

namespace {

Reading ReadData(absl::string_view text, const ReadContext& context) {
  // Data (JSON, key = value, tables) is read as the sentences it stands for.
  const Normalized normalized = NormalizeNotation(text);
  if (!normalized.changed) return Reader(text, context).Run();
  Reading reading = Reader(normalized.text, context).Run();
  auto map = [&](Span& span) { span = BackToMessage(span, normalized.origin); };
  for (PlaceFact& p : reading.places) map(p.span);
  for (Naming& n : reading.namings) map(n.span);
  for (VirtualPlace& v : reading.virtual_places) map(v.span);
  for (GlassWall& g : reading.glass_walls) map(g.span);
  for (ObjectStatement& o : reading.objects) map(o.span);
  for (QuestionStatement& q : reading.questions) map(q.span);
  for (MissionStatement& m : reading.missions) map(m.span);
  for (Span& s : reading.confirmation_spans) map(s);
  for (Unclear& u : reading.not_understood) map(u.span);
  return reading;
}

}  // namespace

// While the speaker has questions open, a "no" inside a longer message
// ("no, the bicycle room is on your right", "nah, 4 is not a room") is
// about the question, not the last merge: only "no" said alone (or nearly)
// takes the merge back.
static void KeepNoForTheQuestion(absl::string_view text, const ReadContext& context, Reading* r) {
  if (context.expecting.empty()) return;
  const std::string a = Lowered(text);
  const bool alone = std::count(a.begin(), a.end(), ' ') < 4;
  if (alone && r->answered.empty() && r->declined.empty()) return;
  std::vector<bool> kept;
  std::vector<Span> spans;
  for (size_t i = 0; i < r->confirmations.size(); ++i) {
    if (!r->confirmations[i]) continue;
    kept.push_back(true);
    if (i < r->confirmation_spans.size()) spans.push_back(r->confirmation_spans[i]);
  }
  r->confirmations = std::move(kept);
  r->confirmation_spans = std::move(spans);
}

static Reading ReadAnswering(absl::string_view text, const ReadContext& context);

Reading Read(absl::string_view text, const ReadContext& context) {
  Reading reading = ReadAnswering(text, context);
  KeepNoForTheQuestion(text, context, &reading);
  return reading;
}

static Reading ReadAnswering(absl::string_view text, const ReadContext& context) {
  Reading reading = ReadData(text, context);
  // A question asks; it answers nothing ("where is the ukulele?").
  const absl::string_view trimmed = absl::StripAsciiWhitespace(text);
  if (!reading.questions.empty() || absl::EndsWith(trimmed, "?")) return reading;
  // An answer to a question the speaker was asked: as said, or completed
  // with what it is about.
  for (const Expectation& e : context.expecting) {
    if (Answers(reading, e)) {
      reading.answered.push_back(e.id);
      return reading;
    }
  }
  for (const Expectation& e : context.expecting) {
    if (Declines(text)) {
      // "No idea, sorry" is about the questions, not the last merge; "the
      // audience isn't a room" about the one question on the audience.
      const std::string lowered = Lowered(text);
      for (const Expectation& asked : context.expecting) {
        if (!asked.subject.empty() && absl::StrContains(lowered, Lowered(asked.subject))) {
          reading.declined.push_back(asked.id);
        }
      }
      if (reading.declined.empty()) {
        for (const Expectation& asked : context.expecting) reading.declined.push_back(asked.id);
      }
      reading.confirmations.clear();
      reading.confirmation_spans.clear();
      reading.not_understood.clear();
      return reading;
    }
    // A short answer is completed (a list of a side's rooms may be
    // longer); a long message says what it says, and "no, wrong" is about
    // the last merge.
    const long words_at_most =
        e.kind == Expectation::Kind::kNamesOfSide ? 40 : 8;
    if (std::count(trimmed.begin(), trimmed.end(), ' ') >= words_at_most)
      continue;
    if (reading.places.empty() && std::find(reading.confirmations.begin(),
                                            reading.confirmations.end(),
                                            false) != reading.confirmations.end()) {
      break;
    }
    // "Medical Room is the third on the left" places a room of its own: it
    // is no completion of "where is the stair lobby?".
    const bool places_its_own = std::any_of(
        reading.places.begin(), reading.places.end(), [](const PlaceFact& p) {
          return !p.robot_here && p.side != Side::kNone && p.order != 0 &&
                 NamesARoom(p.name);
        });
    if (places_its_own) break;
    const std::string completed = CompleteAnswer(text, e);
    if (completed.empty()) continue;
    ReadContext plain = context;
    plain.expecting.clear();
    Reading answer = ReadData(completed, plain);
    if (!Answers(answer, e)) continue;
    // The completion's words before the answer are not the speaker's.
    const size_t at = completed.find(std::string(absl::StripAsciiWhitespace(text)).substr(0, 1));
    (void)at;
    ShiftSpans(&answer, static_cast<int>(completed.size() - text.size()),
               static_cast<int>(text.size()));
    answer.answered.push_back(e.id);
    answer.sentences = reading.sentences;
    return answer;
  }
  return reading;
}

}  // namespace hyselam::language
