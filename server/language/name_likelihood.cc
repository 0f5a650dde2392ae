#include "server/language/name_likelihood.h"

#include <algorithm>
#include <cctype>
#include <set>
#include <string>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/container/flat_hash_set.h"
#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_split.h"
#include "server/language/lexicon.h"

namespace hyselam::language {

extern const char kWordSensesText[];

namespace {

const absl::flat_hash_map<std::string, char>& Senses() {
  static const auto* senses = [] {
    auto* table = new absl::flat_hash_map<std::string, char>();
    for (absl::string_view line :
         absl::StrSplit(kWordSensesText, '\n', absl::SkipEmpty())) {
      if (line.size() < 3 || line[line.size() - 2] != ' ') continue;
      (*table)[line.substr(0, line.size() - 2)] = line.back();
    }
    return table;
  }();
  return *senses;
}

char Lookup(absl::string_view word) {
  const auto& senses = Senses();
  auto it = senses.find(word);
  return it == senses.end() ? 0 : it->second;
}

bool HasUpper(absl::string_view word) {
  return std::any_of(word.begin(), word.end(),
                     [](unsigned char c) { return std::isupper(c) != 0; });
}

bool HasDigit(absl::string_view word) {
  return std::any_of(word.begin(), word.end(),
                     [](unsigned char c) { return std::isdigit(c) != 0; });
}

absl::string_view StripPunctuation(absl::string_view word) {
  constexpr absl::string_view kPunctuation = ",;:!?()[]{}\"'`*_";
  while (!word.empty() && absl::StrContains(kPunctuation, word.front()))
    word.remove_prefix(1);
  while (!word.empty() &&
         (absl::StrContains(kPunctuation, word.back()) || word.back() == '.')) {
    word.remove_suffix(1);
  }
  return word;
}

// Words of grammar, which WordNet does not list: no name ends in one ("known
// unto"), and one inside a name ("smells like toner") makes it a clause.
// Kept here, not in the lexicon, since the chunker reads every lexicon word
// as closed class, and some of these open names ("Over the Moon").
bool IsGrammarWord(absl::string_view word) {
  static const auto* words = new absl::flat_hash_set<std::string>{
      "about",   "above",      "across",  "after",   "against",  "along",
      "amid",    "among",      "around",  "as",      "at",       "before",
      "behind",  "below",      "beneath", "beside",  "besides",  "between",
      "beyond",  "but",        "by",      "despite", "down",     "during",
      "except",  "for",        "from",    "in",      "inside",   "into",
      "like",    "near",       "off",     "on",      "onto",     "out",
      "outside", "over",       "past",    "per",     "since",    "than",
      "through", "throughout", "till",    "to",      "toward",   "towards",
      "under",   "until",      "unto",    "up",      "upon",     "via",
      "with",    "within",     "without", "and",     "or",       "nor",
      "so",      "yet",        "if",      "because", "though",   "although",
      "while",   "whereas",    "unless",  "whether", "that",     "which",
      "who",     "whom",       "whose",   "what",    "whatever", "whichever",
      "whoever", "it",         "its",     "they",    "them",     "their",
      "this",    "these",      "those",   "he",      "she",      "him",
      "her",     "his",        "we",      "us",      "our",      "you",
      "your",    "i",          "me",      "my",      "is",       "are",
      "was",     "were",       "be",      "been",    "being",    "am",
      "do",      "does",       "did",     "have",    "has",      "had",
      "will",    "would",      "shall",   "should",  "can",      "could",
      "may",     "might",      "must",    "not",     "there",    "here",
      "then",    "also",       "too",     "very",    "just",     "only",
      "even",    "still",      "known",   "called",  "named",    "a",
      "an",      "the",        "some",    "any",     "each",     "every",
      "no",      "all",        "both",    "either",  "neither",  "such"};
  return words->contains(word);
}

// Words that may sit inside a name without making it a clause.
bool IsNameParticle(absl::string_view word) {
  static const auto* words = new absl::flat_hash_set<std::string>{
      "of",  "the", "and", "&",   "a",   "an", "de", "du", "la", "le", "les",
      "von", "van", "der", "den", "del", "da", "di", "in", "on", "at"};
  return words->contains(word);
}

// A title alone ("Cmdr") is what opens a person's name, not a place's.
bool IsTitle(absl::string_view word) {
  static const auto* words = new absl::flat_hash_set<std::string>{
      "dr", "mr",  "mrs", "ms",  "mx", "prof", "cmdr", "capt", "sgt",
      "lt", "col", "gen", "rev", "fr", "st",   "sr",   "jr"};
  return words->contains(word);
}

// Words that open what one calls a person, or greets one with: "Uncle
// Mike", "Ma'am Connie", "Dad", "Hi Priya", "welcome Kemi". Before a name
// without a place's head word they tell a person, not a room.
bool OpensPerson(absl::string_view word) {
  static const auto* words = new absl::flat_hash_set<std::string>{
      "ma'am", "madam", "sir",   "miss",   "mister", "missus",  "uncle", "aunt",  "auntie",
      "aunty", "grandma", "grandpa", "granny", "grandad", "nan", "nana", "gran", "dad",
      "daddy", "mum",   "mummy", "mom",    "mommy",  "mam",     "mamma", "mama",  "papa",
      "god",   "hi",    "hello", "hey",    "dear",   "welcome", "thanks", "cheers", "bye"};
  return words->contains(word) || IsTitle(word);
}

// The words of a phrase without the punctuation around them.
std::vector<absl::string_view> WordsOf(absl::string_view name) {
  std::vector<absl::string_view> words;
  for (absl::string_view word :
       absl::StrSplit(name, absl::ByAnyChar(" \t\n"), absl::SkipEmpty())) {
    word = StripPunctuation(word);
    if (!word.empty()) words.push_back(word);
  }
  return words;
}

// "Ito's", "the twins'", "Ito’s".
bool IsPossessive(absl::string_view word) {
  return absl::EndsWith(word, "'s") || absl::EndsWith(word, "s'") ||
         absl::EndsWith(word, "\xE2\x80\x99s");
}

bool IsPlaceWord(const Lexicon& lexicon, absl::string_view phrase) {
  const ClassSet classes = lexicon.ClassesOf(phrase);
  return classes.Has(WordClass::kPlaceHead) ||
         classes.Has(WordClass::kCorridor) || classes.Has(WordClass::kBuilding);
}

}  // namespace

WordSense SenseOf(absl::string_view word) {
  char sense = Lookup(word);
  // A plural: "quarters" is listed, "labs" is read as "lab".
  if (sense == 0 && absl::EndsWith(word, "ies")) {
    sense = Lookup(std::string(word.substr(0, word.size() - 3)) + "y");
  }
  if (sense == 0 && absl::EndsWith(word, "es"))
    sense = Lookup(word.substr(0, word.size() - 2));
  if (sense == 0 && absl::EndsWith(word, "s"))
    sense = Lookup(word.substr(0, word.size() - 1));
  return static_cast<WordSense>(sense);
}

bool DescribesSizeOrWorth(absl::string_view word) {
  static const auto* kDescribing = new std::set<std::string, std::less<>>{
      "small", "little", "compact", "tiny", "huge", "same", "other", "whole", "entire", "noble",
      "wee", "best", "biggest", "smallest", "largest", "bigger", "smaller", "separate",
      "nice", "good", "empty", "modest", "decent", "decent-sized", "medium", "medium-sized",
      "biggish", "largish", "smallish", "very", "quite", "rather", "pretty", "really", "super"};
  const Lexicon& lexicon = Lexicon::Get();
  return kDescribing->count(word) > 0 || lexicon.Is(word, WordClass::kSizeWord) ||
         lexicon.Is(word, WordClass::kPraise);
}

bool NamesPerson(absl::string_view name) {
  const std::vector<absl::string_view> words = WordsOf(name);
  if (words.empty()) return false;
  std::string first = absl::AsciiStrToLower(words[0]);
  if (!first.empty() && first.back() == '.') first.pop_back();
  const size_t curly = first.find("\xE2\x80\x99");  // "ma’am"
  if (curly != std::string::npos) first.replace(curly, 3, "'");
  // "Dr. Ito's office", "Dad's Den", "Uncle Mike's": a place of the person.
  if (std::any_of(words.begin(), words.end(), [](absl::string_view w) {
        return IsPossessive(absl::AsciiStrToLower(w));  // "UNCLE BOB'S" too
      })) {
    return false;
  }
  const std::string last = absl::AsciiStrToLower(words.back());
  return OpensPerson(first) && !IsPlaceWord(Lexicon::Get(), last) &&
         SenseOf(last) != WordSense::kPlace;
}

// Whether the first `count` words only tell a size or a worth, in lower
// case ("big", "wee", "lovely").
static bool OnlyDescribe(const std::vector<absl::string_view>& words, size_t count) {
  for (size_t i = 0; i < count; ++i) {
    if (HasUpper(words[i]) || !DescribesSizeOrWorth(absl::AsciiStrToLower(words[i]))) return false;
  }
  return true;
}

double NameLikelihood(absl::string_view name) {
  const std::vector<absl::string_view> words = WordsOf(name);
  if (words.empty()) return 0;
  // Dates and days ("Thursday 7 December", "Monday planning session",
  // "3 March 2024") name no room; "the Monday Room" does.
  {
    static const auto* kDays = new absl::flat_hash_set<std::string>{
        "monday", "tuesday", "wednesday", "thursday", "friday", "saturday", "sunday",
        "mondays", "tuesdays", "wednesdays", "thursdays", "fridays", "saturdays", "sundays"};
    static const auto* kMonths = new absl::flat_hash_set<std::string>{
        "january", "february", "march", "april", "may", "june", "july", "august",
        "september", "october", "november", "december", "jan", "feb", "mar", "apr",
        "jun", "jul", "aug", "sep", "sept", "oct", "nov", "dec"};
    bool day = false, month = false, number = false, place = false;
    for (absl::string_view word : words) {
      const std::string lower = absl::AsciiStrToLower(word);
      day |= kDays->contains(lower);
      month |= kMonths->contains(lower);
      number |= HasDigit(word);
      place |= IsPlaceWord(Lexicon::Get(), lower);
    }
    if (!place && (day || (month && number))) return 0.1;
  }
  // Codes and numbers ("B-214", "Lab 2", "3.04") and possessives ("Dr.
  // Ito's office") are names whatever their words.
  for (absl::string_view word : words) {
    if (HasDigit(word)) return 1;
  }
  // A number word after a place word: "lab two", "Studio Eleven".
  static const auto* kSpelled = new absl::flat_hash_set<std::string>{
      "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten",
      "eleven", "twelve", "thirteen", "fourteen", "fifteen", "sixteen", "seventeen",
      "eighteen", "nineteen", "twenty"};
  if (words.size() > 1 && kSpelled->contains(absl::AsciiStrToLower(words.back())) &&
      (IsPlaceWord(Lexicon::Get(), absl::AsciiStrToLower(words[words.size() - 2])) ||
       HasUpper(words.back()))) {
    return 1;
  }
  // A label letter after a word: "Bay A", "Meeting Room B".
  if (words.size() > 1 && words.back().size() == 1 &&
      std::isupper(static_cast<unsigned char>(words.back()[0]))) {
    return 1;
  }
  if (std::any_of(words.begin(), words.end(), IsPossessive)) return 0.95;
  // "incident-room", "snack-hatch": the last part of a hyphened word is
  // its head.
  {
    const std::string last = absl::AsciiStrToLower(words.back());
    const size_t hyphen = last.rfind('-');
    if (hyphen != std::string::npos && hyphen + 1 < last.size() &&
        IsPlaceWord(Lexicon::Get(), last.substr(hyphen + 1))) {
      return 1;
    }
  }
  if (NamesPerson(name)) {
    // A title alone ("Cmdr") opens a name and ends none.
    return words.size() == 1 && IsTitle(absl::AsciiStrToLower(words[0])) ? 0.15 : 0.25;
  }
  size_t head = words.size() - 1;
  for (size_t i = 1; i + 1 < words.size(); ++i) {
    if (absl::AsciiStrToLower(words[i]) == "of") {
      head = i - 1;  // "the vault of second editions"
      break;
    }
  }
  const Lexicon& lexicon = Lexicon::Get();
  const std::string head_word = absl::AsciiStrToLower(words[head]);
  // "big room", "same room", "compact little space": a generic room word
  // with words of size or praise only describes a room (written in lower
  // case; "the Big Room" may be its name).
  static const auto* kGeneric =
      new std::set<std::string>{"room", "rooms", "space", "place", "area", "spot"};
  if (kGeneric->count(head_word) && head > 0 && head + 1 == words.size()) {
    if (OnlyDescribe(words, head)) return 0.1;
  }
  // "big meeting room", "separate waiting rooms", "wee office": a kind of
  // room with words of size or praise only, in lower case, describes a
  // room more than it names one; a name the text gives it ranks above.
  if (head > 0 && head + 1 == words.size() && !HasUpper(words[head])) {
    size_t kind_start = head;
    if (head > 1 && IsPlaceWord(lexicon, absl::AsciiStrToLower(absl::StrCat(
                                             words[head - 1], " ", words[head])))) {
      kind_start = head - 1;
    }
    if (kind_start > 0 && IsPlaceWord(lexicon, head_word) && OnlyDescribe(words, kind_start)) {
      return 0.6;
    }
  }
  double likelihood;
  const WordSense sense = SenseOf(head_word);
  const bool place_word =
      IsPlaceWord(lexicon, head_word) ||
      (head > 0 &&
       IsPlaceWord(lexicon, absl::AsciiStrToLower(absl::StrCat(
                                words[head - 1], " ", words[head]))));
  if (place_word || sense == WordSense::kPlace) {
    likelihood = 1;
  } else if (IsGrammarWord(head_word) && head > 0 && HasUpper(words[head]) &&
             HasUpper(words[head - 1])) {
    likelihood = 0.9;  // in capitals, a name's: "Goods In", "Drop In"
  } else if (IsGrammarWord(head_word) ||
             (words.size() == 1 && IsTitle(head_word))) {
    likelihood = 0.15;
  } else if (HasUpper(words[head]) || (head > 0 && HasUpper(words[head - 1]))) {
    likelihood = 0.9;  // a proper name: "Narnia", "the Blue Lagoon"
  } else if (absl::StrContains(head_word, '.')) {
    likelihood = 0.15;  // "i.e.", "etc."
  } else if (lexicon.Is(head_word, WordClass::kFurniture)) {
    likelihood = 0.35;  // what objects stand on: "the bed", "the desk"
  } else {
    switch (sense) {
      case WordSense::kThing:
        likelihood = 0.45;
        break;
      case WordSense::kPerson:
        likelihood = 0.3;
        break;
      case WordSense::kAdverbOrVerb:
      case WordSense::kAdjective:
        likelihood = 0.15;
        break;
      default:
        likelihood = 0.65;  // any noun, or a word nobody listed
    }
  }
  // A verb or an adverb before the head ("smells like toner", "just
  // past the lab") makes it a clause more than a name.
  // Not in capitals: "Think Tank", "Merge Conflict Room", "IT Helpdesk"
  // are names.
  for (size_t i = 0; i < head; ++i) {
    const std::string word = absl::AsciiStrToLower(words[i]);
    if (HasUpper(words[i]) && HasUpper(words[head])) continue;
    if (lexicon.Is(word, WordClass::kVerb) ||
        SenseOf(word) == WordSense::kAdverbOrVerb ||
        (IsGrammarWord(word) && !IsNameParticle(word))) {
      likelihood *= 0.6;
      break;
    }
  }
  return likelihood;
}

}  // namespace hyselam::language
