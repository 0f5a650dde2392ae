// The lexicon: closed-class and frame words with their classes, read once
// from lexicon.txt (compiled into the binary). Everything else is open
// class and may be part of a name.
//
// Thread-safety: Lexicon::Get() is built once and immutable afterwards.
#ifndef HYSELAM_SERVER_LANGUAGE_LEXICON_H_
#define HYSELAM_SERVER_LANGUAGE_LEXICON_H_

#include <cstdint>
#include <string>
#include "absl/container/flat_hash_map.h"
#include <vector>

#include "absl/strings/string_view.h"

namespace hyselam::language {

// The classes of lexicon.txt (its header comment says what each means).
enum class WordClass : uint8_t {
  kDet,
  kPossessive,
  kSide,
  kSideNoun,
  kSidePrep,
  kOrdinal,
  kLast,
  kBeforeLast,
  kMiddle,
  kFarEnd,
  kNearEnd,
  kParity,
  kNumberWord,
  kDoor,
  kSequence,
  kExist,
  kCopula,
  kAlias,
  kAliasOf,
  kCalled,
  kUnit,
  kAreaUnit,
  kBy,
  kApprox,
  kSizeWord,
  kHere,
  kThisPlace,
  kCorridor,
  kBuilding,
  kPlaceHead,
  kFurniture,
  kLabel,
  kRelation,
  kOpposite,
  kBetween,
  kAfter,
  kBefore,
  kNextTo,
  kEndOf,
  kQuestion,
  kImperative,
  kLook,
  kYes,
  kNo,
  kPronoun,
  kConj,
  kNegation,
  kCountNoun,
  kHedge,
  kInterjection,
  kFiller,
  kVerb,
  kRewrite,
  kNotName,
  kPraise,
  kNumClasses,
};

// A set of classes, one bit each.
class ClassSet {
 public:
  bool Has(WordClass c) const { return (bits_ >> static_cast<int>(c)) & 1; }
  void Add(WordClass c) { bits_ |= uint64_t{1} << static_cast<int>(c); }
  bool Empty() const { return bits_ == 0; }
  void Merge(ClassSet other) { bits_ |= other.bits_; }
  void Remove(WordClass c) { bits_ &= ~(uint64_t{1} << static_cast<int>(c)); }

 private:
  uint64_t bits_ = 0;
};

struct LexiconEntry {
  WordClass word_class;
  std::string value;  // "left", "3", "0.3048", a rewrite's words...
};

class Lexicon {
 public:
  // The lexicon compiled into the binary.
  static const Lexicon& Get();

  // Parses the text of a lexicon file; unknown classes are an error
  // reported on stderr and skipped (the file is part of the source).
  explicit Lexicon(absl::string_view text);

  // The longest entry that starts at words[at]: how many words it covers
  // (0 when none) and its entries. `words` are lower case.
  struct Match {
    int length = 0;
    const std::vector<LexiconEntry>* entries = nullptr;
    ClassSet classes;
    bool by_typo = false;
  };
  Match Longest(const std::vector<absl::string_view>& words, size_t at) const {
    return Longest(words, at, words.size());
  }
  // The same, with no phrase running to words[end] or beyond.
  Match Longest(const std::vector<absl::string_view>& words, size_t at, size_t end) const;

  // The entries of one exact phrase ("on top of"), or null.
  const std::vector<LexiconEntry>* Find(absl::string_view phrase) const;
  ClassSet ClassesOf(absl::string_view phrase) const;
  bool Is(absl::string_view phrase, WordClass word_class) const {
    return ClassesOf(phrase).Has(word_class);
  }
  // The value of `phrase` in `word_class`, or "".
  std::string ValueOf(absl::string_view phrase, WordClass word_class) const;

  // The entry word a typo stands for, in a class that allows typos ("rigth"
  // -> "right"), or "".
  std::string CorrectTypo(absl::string_view word) const;

  int max_words() const { return max_words_; }
  size_t size() const { return phrases_.size(); }

 private:
  void Add(const std::string& phrase, LexiconEntry entry, bool typos);

  absl::flat_hash_map<std::string, std::vector<LexiconEntry>> phrases_;
  // Every phrase's first words ("on top" of "on top of"): a longer match
  // is looked for only while its start is some phrase's start.
  absl::flat_hash_map<std::string, bool> prefixes_;
  // Misspellings of typo-tolerant words -> the word.
  absl::flat_hash_map<std::string, std::string> typos_;
  int max_words_ = 1;
};

}  // namespace hyselam::language

#endif  // HYSELAM_SERVER_LANGUAGE_LEXICON_H_
