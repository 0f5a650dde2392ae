#include "server/common/text.h"

#include <cctype>

#include "absl/container/flat_hash_map.h"
#include "absl/container/flat_hash_set.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"

namespace hyselam {
namespace {

bool IsSpace(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' ||
         c == '\v';
}

bool StartsWithWord(absl::string_view text, absl::string_view word) {
  if (text.size() <= word.size()) return false;
  for (size_t i = 0; i < word.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(text[i])) != word[i]) {
      return false;
    }
  }
  return text[word.size()] == ' ';
}

}  // namespace

std::string ToLower(absl::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string CollapseSpaces(absl::string_view text) {
  std::string out;
  out.reserve(text.size());
  bool pending_space = false;
  for (char c : text) {
    if (IsSpace(c)) {
      pending_space = !out.empty();
      continue;
    }
    if (pending_space) out.push_back(' ');
    pending_space = false;
    out.push_back(c);
  }
  return out;
}

std::string StripArticle(absl::string_view text) {
  std::string collapsed = CollapseSpaces(text);
  for (absl::string_view article : {"the", "an", "a"}) {
    if (StartsWithWord(collapsed, article)) {
      return collapsed.substr(article.size() + 1);
    }
  }
  return collapsed;
}

std::string NameKey(absl::string_view name) {
  std::string text(name);
  // U+2019 RIGHT SINGLE QUOTATION MARK and U+2018 as a straight apostrophe.
  for (const std::string curly : {"\xE2\x80\x99", "\xE2\x80\x98"}) {
    for (size_t at = text.find(curly); at != std::string::npos;
         at = text.find(curly, at)) {
      text.replace(at, curly.size(), "'");
    }
  }
  std::string lower = ToLower(StripArticle(text));
  // Trailing punctuation is never part of a name.
  while (!lower.empty() && (lower.back() == '.' || lower.back() == ',' ||
                            lower.back() == '!' || lower.back() == '?')) {
    lower.pop_back();
  }
  std::string key;
  key.reserve(lower.size());
  for (size_t i = 0; i < lower.size(); ++i) {
    if (lower[i] == ' ' && i > 0 && i + 1 < lower.size() &&
        std::isalpha(static_cast<unsigned char>(lower[i - 1])) &&
        std::isdigit(static_cast<unsigned char>(lower[i + 1]))) {
      continue;
    }
    // "the nurses' station" is "the nurses station"; "Dr. Smith" is "Dr
    // Smith".
    const bool word_end = i + 1 == lower.size() || lower[i + 1] == ' ';
    if (word_end && ((lower[i] == '\'' && i > 0 && lower[i - 1] == 's') || lower[i] == '.')) {
      continue;
    }
    key.push_back(lower[i]);
  }
  return key;
}

namespace {

std::vector<std::string> Words(absl::string_view text) {
  return absl::StrSplit(text, ' ', absl::SkipEmpty());
}

// "room one point oh seven" as "room 1.07", "lab two" as "lab 2": names
// said aloud are found by the digits written down, and the other way.
std::string SpelledNumbersAsDigits(absl::string_view lower) {
  static const auto* kDigits = new absl::flat_hash_map<std::string, int>{
      {"zero", 0}, {"oh", 0},    {"one", 1},    {"two", 2},      {"three", 3},   {"four", 4},
      {"five", 5}, {"six", 6},   {"seven", 7},  {"eight", 8},    {"nine", 9},    {"ten", 10},
      {"eleven", 11}, {"twelve", 12}, {"thirteen", 13}, {"fourteen", 14}, {"fifteen", 15},
      {"sixteen", 16}, {"seventeen", 17}, {"eighteen", 18}, {"nineteen", 19}, {"twenty", 20},
      {"thirty", 30}, {"forty", 40}, {"fifty", 50}, {"sixty", 60}, {"seventy", 70},
      {"eighty", 80}, {"ninety", 90}};
  const std::vector<std::string> words = Words(lower);
  std::vector<std::string> out;
  for (size_t i = 0; i < words.size(); ++i) {
    auto it = kDigits->find(words[i]);
    if (it == kDigits->end() || words[i] == "oh") {
      out.push_back(words[i]);
      continue;
    }
    int value = it->second;
    // "twenty five"
    if (value >= 20 && i + 1 < words.size()) {
      auto ones = kDigits->find(words[i + 1]);
      if (ones != kDigits->end() && ones->second > 0 && ones->second < 10 &&
          words[i + 1] != "oh") {
        value += ones->second;
        ++i;
      }
    }
    std::string number = absl::StrCat(value);
    // "point oh seven"
    if (i + 2 < words.size() && words[i + 1] == "point") {
      std::string fraction;
      size_t k = i + 2;
      for (; k < words.size(); ++k) {
        auto digit = kDigits->find(words[k]);
        if (digit == kDigits->end() || digit->second > 9) break;
        absl::StrAppend(&fraction, digit->second);
      }
      if (!fraction.empty()) {
        absl::StrAppend(&number, ".", fraction);
        i = k - 1;
      }
    }
    out.push_back(number);
  }
  return absl::StrJoin(out, " ");
}

// Titles dropped when people say a name short: "Halvorsen's office" for
// "Professor Halvorsen's office".
bool IsTitle(absl::string_view word) {
  static const auto* kTitles = new absl::flat_hash_set<std::string>{
      "dr", "dr.", "doctor", "prof", "prof.", "professor", "mr", "mr.", "mrs", "mrs.",
      "ms", "ms.", "miss", "mx", "mx.", "mme", "mme.", "madame", "mlle", "herr", "frau",
      "sister", "brother", "father", "sir", "dame", "lord", "lady", "captain", "capt.",
      "coach", "nurse", "rev.", "reverend"};
  return kTitles->contains(word);
}

// "office of Dr. Albrecht" and "office from Dr. Albrecht" as "Dr.
// Albrecht's office"; empty when the name is not of that form.
std::string OfAsPossessive(absl::string_view lower) {
  const std::vector<std::string> words = Words(lower);
  if (words.size() < 3 || words.size() > 6) return "";
  if (words[1] != "of" && words[1] != "from") return "";
  std::string owner = absl::StrJoin(words.begin() + 2, words.end(), " ");
  return absl::StrCat(owner, absl::EndsWith(owner, "s") ? "' " : "'s ", words[0]);
}

// "professor halvorsen's office" as "halvorsen's office".
std::string WithoutTitle(absl::string_view lower) {
  std::vector<std::string> words = Words(lower);
  size_t owner = 0;
  while (owner < words.size() && IsTitle(words[owner])) ++owner;
  if (owner == 0 || owner + 1 >= words.size()) return "";
  if (!absl::EndsWith(words[owner], "'s") && !absl::EndsWith(words[owner], "s'")) return "";
  return absl::StrJoin(words.begin() + owner, words.end(), " ");
}

void AddKey(std::vector<std::string>* keys, std::string key) {
  if (key.empty()) return;
  for (const std::string& k : *keys) {
    if (k == key) return;
  }
  keys->push_back(std::move(key));
}

}  // namespace

std::vector<std::string> NameKeys(absl::string_view name) {
  std::vector<std::string> keys{NameKey(name)};
  std::string lower = ToLower(StripArticle(name));
  for (const std::string curly : {"\xE2\x80\x99", "\xE2\x80\x98"}) {
    for (size_t at = lower.find(curly); at != std::string::npos; at = lower.find(curly, at)) {
      lower.replace(at, curly.size(), "'");
    }
  }
  std::vector<std::string> forms{lower};
  forms.push_back(SpelledNumbersAsDigits(lower));
  for (size_t i = 0, n = forms.size(); i < n; ++i) {
    const std::string possessive = OfAsPossessive(forms[i]);
    if (!possessive.empty()) forms.push_back(possessive);
  }
  for (size_t i = 0, n = forms.size(); i < n; ++i) {
    const std::string short_form = WithoutTitle(forms[i]);
    if (!short_form.empty()) forms.push_back(short_form);
  }
  for (const std::string& form : forms) {
    AddKey(&keys, NameKey(form));
    // "room 3.17", "rm 3-Q" and "room I-109" are the codes alone.
    for (absl::string_view head : {"room", "rm", "rm."}) {
      if (!StartsWithWord(form, head)) continue;
      std::string rest = NameKey(form.substr(head.size() + 1));
      // A bare number ("room 204") is not a code; "3.17", "3-Q", "I-109" are.
      bool has_digit = false, code = false;
      for (char c : rest) {
        has_digit |= std::isdigit(static_cast<unsigned char>(c)) != 0;
        code |= std::isalpha(static_cast<unsigned char>(c)) != 0 || c == '.' || c == '-';
      }
      if (has_digit && code) AddKey(&keys, rest);
    }
  }
  return keys;
}

bool SameName(absl::string_view a, absl::string_view b) {
  for (const std::string& ka : NameKeys(a)) {
    for (const std::string& kb : NameKeys(b)) {
      if (ka == kb) return true;
    }
  }
  return false;
}

absl::Status ValidateText(absl::string_view text, absl::string_view what) {
  size_t i = 0;
  while (i < text.size()) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c < 0x80) {
      if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7f) {
        return absl::InvalidArgumentError(
            absl::StrCat(what, " contains a control character at byte ", i));
      }
      ++i;
      continue;
    }
    int length = 0;
    uint32_t code = 0;
    if ((c & 0xE0) == 0xC0) {
      length = 2;
      code = c & 0x1F;
    } else if ((c & 0xF0) == 0xE0) {
      length = 3;
      code = c & 0x0F;
    } else if ((c & 0xF8) == 0xF0) {
      length = 4;
      code = c & 0x07;
    } else {
      return absl::InvalidArgumentError(
          absl::StrCat(what, " is not valid UTF-8 (byte ", i, ")"));
    }
    if (i + length > text.size()) {
      return absl::InvalidArgumentError(
          absl::StrCat(what, " is not valid UTF-8 (truncated at byte ", i, ")"));
    }
    for (int k = 1; k < length; ++k) {
      const unsigned char cont = static_cast<unsigned char>(text[i + k]);
      if ((cont & 0xC0) != 0x80) {
        return absl::InvalidArgumentError(
            absl::StrCat(what, " is not valid UTF-8 (byte ", i + k, ")"));
      }
      code = (code << 6) | (cont & 0x3F);
    }
    const bool overlong = (length == 2 && code < 0x80) ||
                          (length == 3 && code < 0x800) ||
                          (length == 4 && code < 0x10000);
    if (overlong || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) {
      return absl::InvalidArgumentError(
          absl::StrCat(what, " is not valid UTF-8 (byte ", i, ")"));
    }
    if (code >= 0x80 && code < 0xA0) {
      return absl::InvalidArgumentError(
          absl::StrCat(what, " contains a control character at byte ", i));
    }
    i += length;
  }
  return absl::OkStatus();
}

absl::Status ValidateName(absl::string_view name, absl::string_view what) {
  const std::string collapsed = CollapseSpaces(name);
  if (collapsed.empty()) {
    return absl::InvalidArgumentError(absl::StrCat(what, " is empty"));
  }
  if (name.size() > 200) {
    return absl::InvalidArgumentError(
        absl::StrCat(what, " is longer than 200 bytes"));
  }
  return ValidateText(name, what);
}

}  // namespace hyselam
