#include "server/common/text.h"

#include <cctype>

#include "absl/strings/str_cat.h"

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

std::vector<std::string> NameKeys(absl::string_view name) {
  std::vector<std::string> keys{NameKey(name)};
  const std::string lower = ToLower(StripArticle(name));
  // "room 3.17", "rm 3-Q" and "room I-109" are the codes alone.
  for (absl::string_view head : {"room", "rm", "rm."}) {
    if (!StartsWithWord(lower, head)) continue;
    std::string rest = NameKey(lower.substr(head.size() + 1));
    // A bare number ("room 204") is not a code; "3.17", "3-Q", "I-109" are.
    bool has_digit = false, code = false;
    for (char c : rest) {
      has_digit |= std::isdigit(static_cast<unsigned char>(c)) != 0;
      code |= std::isalpha(static_cast<unsigned char>(c)) != 0 || c == '.' || c == '-';
    }
    if (has_digit && code && rest != keys[0]) keys.push_back(rest);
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
