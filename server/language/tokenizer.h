// Words, numbers and punctuation of an English message, with the ordinary
// noise taken out: emoji, curly quotes, contractions, numbers written as
// words, chat spellings and typos of closed-class words (from the
// lexicon's "rewrite" entries and its typo-tolerant classes).
#ifndef HYSELAM_SERVER_LANGUAGE_TOKENIZER_H_
#define HYSELAM_SERVER_LANGUAGE_TOKENIZER_H_

#include <string>
#include <vector>

#include "absl/strings/string_view.h"

namespace hyselam::language {

enum class Punct : uint8_t {
  kNone,       // a word or a number
  kComma,
  kColon,
  kSemicolon,
  kPeriod,     // also "!" and "..."
  kQuestion,
  kNewline,
  kOpen,       // ( [ {
  kClose,      // ) ] }
  kQuote,
  kDash,       // a dash between words: " - ", "--", en and em dashes
  kEquals,
  kArrow,      // -> => ← → (side_hint says which way a side arrow points)
  kSlash,
  kPipe,
  kBullet,     // "-", "*", "•" starting a line
  kHash,       // "#" before a number
  kOther,
};

struct Token {
  std::string text;   // as written (a rewrite's words in lower case)
  std::string lower;  // lower case, straight apostrophes, after rewrites
  int begin = 0;      // byte span in the message
  int end = 0;
  Punct punct = Punct::kNone;
  bool is_number = false;  // digits or a number word ("six", "half a")
  double value = 0;
  bool digits = false;        // written with digits ("3", "3.04")
  bool capitalized = false;   // first letter upper case, as written
  bool line_start = false;    // first token of its line
  char side_hint = 0;         // 'l' or 'r' for an arrow or emoji pointing
  bool rewritten = false;     // produced by a rewrite or a typo correction
  bool keycap = false;        // a keycap digit: "1️⃣"
};

// Tokenises a message: words (with inner apostrophes, hyphens and dots of
// codes: "John's", "I-109", "3.04", "Dr."), numbers, punctuation. Splits
// "5x4m" into 5 x 4 m and "20m2" into 20 m2, reads number words ("twenty
// five", "one and a half"), expands contractions ("you're", "don't"; "'s"
// stays a token of its own), drops emoji and other symbols (arrows and
// pointing hands become kArrow with a side hint), then applies the
// lexicon's rewrites and typo corrections to lower-case words.
std::vector<Token> Tokenize(absl::string_view text);

}  // namespace hyselam::language

#endif  // HYSELAM_SERVER_LANGUAGE_TOKENIZER_H_
