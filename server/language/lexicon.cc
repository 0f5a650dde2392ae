#include "server/language/lexicon.h"

#include <cstdio>
#include <map>
#include <set>

#include "absl/strings/ascii.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"

namespace hyselam::language {

extern const char kLexiconText[];  // lexicon.txt, from lexicon_text.cc

namespace {

const std::map<std::string, WordClass>& ClassNames() {
  static const auto* names = new std::map<std::string, WordClass>{
      {"det", WordClass::kDet},
      {"possessive", WordClass::kPossessive},
      {"side", WordClass::kSide},
      {"side_noun", WordClass::kSideNoun},
      {"side_prep", WordClass::kSidePrep},
      {"ordinal", WordClass::kOrdinal},
      {"last", WordClass::kLast},
      {"before_last", WordClass::kBeforeLast},
      {"middle", WordClass::kMiddle},
      {"far_end", WordClass::kFarEnd},
      {"near_end", WordClass::kNearEnd},
      {"parity", WordClass::kParity},
      {"number_word", WordClass::kNumberWord},
      {"door", WordClass::kDoor},
      {"sequence", WordClass::kSequence},
      {"exist", WordClass::kExist},
      {"copula", WordClass::kCopula},
      {"alias", WordClass::kAlias},
      {"alias_of", WordClass::kAliasOf},
      {"called", WordClass::kCalled},
      {"unit", WordClass::kUnit},
      {"area_unit", WordClass::kAreaUnit},
      {"by", WordClass::kBy},
      {"approx", WordClass::kApprox},
      {"size_word", WordClass::kSizeWord},
      {"here", WordClass::kHere},
      {"this_place", WordClass::kThisPlace},
      {"corridor", WordClass::kCorridor},
      {"building", WordClass::kBuilding},
      {"place_head", WordClass::kPlaceHead},
      {"furniture", WordClass::kFurniture},
      {"label", WordClass::kLabel},
      {"relation", WordClass::kRelation},
      {"opposite", WordClass::kOpposite},
      {"between", WordClass::kBetween},
      {"after", WordClass::kAfter},
      {"before", WordClass::kBefore},
      {"next_to", WordClass::kNextTo},
      {"end_of", WordClass::kEndOf},
      {"question", WordClass::kQuestion},
      {"imperative", WordClass::kImperative},
      {"look", WordClass::kLook},
      {"yes", WordClass::kYes},
      {"no", WordClass::kNo},
      {"pronoun", WordClass::kPronoun},
      {"conj", WordClass::kConj},
      {"negation", WordClass::kNegation},
      {"count_noun", WordClass::kCountNoun},
      {"hedge", WordClass::kHedge},
      {"interjection", WordClass::kInterjection},
      {"filler", WordClass::kFiller},
      {"verb", WordClass::kVerb},
      {"rewrite", WordClass::kRewrite},
      {"not_name", WordClass::kNotName},
      {"praise", WordClass::kPraise},
  };
  return *names;
}

// "on  top of" -> "on top of".
std::string Normalise(absl::string_view phrase) {
  std::vector<absl::string_view> words =
      absl::StrSplit(phrase, absl::ByAnyChar(" \t"), absl::SkipEmpty());
  return absl::AsciiStrToLower(absl::StrJoin(words, " "));
}

std::vector<std::string> Deletions(const std::string& word) {
  std::vector<std::string> out;
  for (size_t i = 0; i < word.size(); ++i) out.push_back(word.substr(0, i) + word.substr(i + 1));
  return out;
}

bool IsAdjacentSwap(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  size_t i = 0;
  while (i < a.size() && a[i] == b[i]) ++i;
  return i + 1 < a.size() && a[i] == b[i + 1] && a[i + 1] == b[i] &&
         a.substr(i + 2) == b.substr(i + 2);
}

bool IsOneSubstitution(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  int differences = 0;
  for (size_t i = 0; i < a.size(); ++i) differences += a[i] != b[i] ? 1 : 0;
  return differences == 1;
}

}  // namespace

const Lexicon& Lexicon::Get() {
  static const Lexicon* lexicon = new Lexicon(kLexiconText);
  return *lexicon;
}

Lexicon::Lexicon(absl::string_view text) {
  WordClass current = WordClass::kNumClasses;
  std::string value;
  bool typos = false;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    line = absl::StripAsciiWhitespace(line);
    if (line.empty() || line[0] == '#') continue;
    if (line.front() == '[' && line.back() == ']') {
      std::string header(line.substr(1, line.size() - 2));
      typos = !header.empty() && header.back() == '~';
      if (typos) header.pop_back();
      std::vector<std::string> parts =
          absl::StrSplit(header, ' ', absl::SkipWhitespace());
      auto it = parts.empty() ? ClassNames().end() : ClassNames().find(parts[0]);
      if (it == ClassNames().end()) {
        std::fprintf(stderr, "lexicon: unknown class [%s]\n", header.c_str());
        current = WordClass::kNumClasses;
        continue;
      }
      current = it->second;
      parts.erase(parts.begin());
      value = absl::StrJoin(parts, " ");
      continue;
    }
    if (current == WordClass::kNumClasses) continue;
    for (absl::string_view phrase : absl::StrSplit(line, ',')) {
      const std::string normal = Normalise(phrase);
      if (normal.empty()) continue;
      Add(normal, {current, value}, typos);
    }
  }
}

void Lexicon::Add(const std::string& phrase, LexiconEntry entry, bool typos) {
  std::vector<LexiconEntry>& entries = phrases_[phrase];
  for (const LexiconEntry& e : entries) {
    if (e.word_class == entry.word_class && e.value == entry.value) return;
  }
  entries.push_back(entry);
  for (size_t space = phrase.find(' '); space != std::string::npos;
       space = phrase.find(' ', space + 1)) {
    prefixes_[phrase.substr(0, space)] = true;
  }
  const int words = static_cast<int>(std::count(phrase.begin(), phrase.end(), ' ')) + 1;
  max_words_ = std::max(max_words_, words);
  if (typos && words == 1 && phrase.size() >= 4) {
    for (const std::string& deletion : Deletions(phrase)) {
      auto [it, inserted] = typos_.emplace(deletion, phrase);
      // Two words one letter apart from the same misspelling: neither.
      if (!inserted && it->second != phrase) it->second.clear();
    }
    typos_.emplace("=" + phrase, phrase);  // the word itself, for CorrectTypo
  }
}

const std::vector<LexiconEntry>* Lexicon::Find(absl::string_view phrase) const {
  auto it = phrases_.find(phrase);
  return it == phrases_.end() ? nullptr : &it->second;
}

ClassSet Lexicon::ClassesOf(absl::string_view phrase) const {
  ClassSet set;
  if (const auto* entries = Find(phrase)) {
    for (const LexiconEntry& entry : *entries) set.Add(entry.word_class);
  }
  return set;
}

std::string Lexicon::ValueOf(absl::string_view phrase, WordClass word_class) const {
  if (const auto* entries = Find(phrase)) {
    for (const LexiconEntry& entry : *entries) {
      if (entry.word_class == word_class) return entry.value;
    }
  }
  return "";
}

std::string Lexicon::CorrectTypo(absl::string_view word_view) const {
  const std::string word(word_view);
  if (word.size() < 3 || phrases_.count(word)) return "";
  std::set<std::string> found;
  // A letter missing: the word is a deletion of an entry of 4+ letters.
  if (auto it = typos_.find(word); it != typos_.end() && !it->second.empty()) {
    found.insert(it->second);
  }
  for (const std::string& deletion : Deletions(word)) {
    // A letter added to an entry of 6+ letters.
    if (auto it = typos_.find("=" + deletion); it != typos_.end() && deletion.size() >= 6) {
      found.insert(it->second);
    }
    // Same length: two neighbours swapped (4+ letters) or one letter
    // changed (6+ letters); both share a deletion with the entry.
    if (auto it = typos_.find(deletion); it != typos_.end() && !it->second.empty()) {
      const std::string& entry = it->second;
      if (entry.size() == word.size() &&
          (IsAdjacentSwap(entry, word) || (entry.size() >= 6 && IsOneSubstitution(entry, word)))) {
        found.insert(entry);
      }
    }
  }
  return found.size() == 1 ? *found.begin() : "";
}

Lexicon::Match Lexicon::Longest(const std::vector<absl::string_view>& words, size_t at,
                                size_t end) const {
  Match match;
  std::string phrase;
  end = std::min(end, words.size());
  for (size_t n = 0; n < static_cast<size_t>(max_words_) && at + n < end; ++n) {
    if (n > 0) {
      // No phrase goes on from here.
      if (!prefixes_.count(phrase)) break;
      phrase += ' ';
    }
    phrase.append(words[at + n].data(), words[at + n].size());
    if (const auto* entries = Find(phrase)) {
      match.length = static_cast<int>(n + 1);
      match.entries = entries;
    }
  }
  if (match.entries != nullptr) {
    for (const LexiconEntry& entry : *match.entries) match.classes.Add(entry.word_class);
  }
  return match;
}

}  // namespace hyselam::language
