// Text helpers: name normalisation for lookups and input validation.
#ifndef HYSELAM_SERVER_COMMON_TEXT_H_
#define HYSELAM_SERVER_COMMON_TEXT_H_

#include <string>
#include "absl/strings/string_view.h"
#include <vector>

#include "absl/status/status.h"

namespace hyselam {

// Trims whitespace and collapses inner runs of whitespace to one space.
std::string CollapseSpaces(absl::string_view text);

// Drops a leading article ("the", "a", "an"), case-insensitively.
std::string StripArticle(absl::string_view text);

// The key a name is looked up by: lower case, no leading article, curly
// apostrophes made straight, whitespace collapsed, no space between a word
// and the number after it ("The Room 3" -> "room3").
std::string NameKey(absl::string_view name);

// Every key a name may be found under: NameKey(name) and, for "room X" where
// X is a code with a digit ("room I-109"), the code alone ("i-109").
std::vector<std::string> NameKeys(absl::string_view name);

// True when some key of `a` equals some key of `b`.
bool SameName(absl::string_view a, absl::string_view b);

// OK when `text` is valid UTF-8 without control characters (tab, newline and
// carriage return are allowed); INVALID_ARGUMENT saying where otherwise.
absl::Status ValidateText(absl::string_view text, absl::string_view what);

// Validates a name: non-empty after trimming, valid text, at most 200 bytes.
absl::Status ValidateName(absl::string_view name, absl::string_view what);

std::string ToLower(absl::string_view text);

}  // namespace hyselam

#endif  // HYSELAM_SERVER_COMMON_TEXT_H_
