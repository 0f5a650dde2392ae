// Sentences and words of an English message, with the ordinary noise taken
// out: greetings, contractions, numbers written as words, curly quotes.
#ifndef HYSELAM_SERVER_LANGUAGE_TOKENIZER_H_
#define HYSELAM_SERVER_LANGUAGE_TOKENIZER_H_

#include <string>
#include <vector>

#include "absl/strings/string_view.h"

namespace hyselam::language {

struct Token {
  std::string text;   // as written (a contraction's parts get their own)
  std::string lower;  // lower case, straight apostrophes
  int begin = 0;      // byte span in the message
  int end = 0;
  bool is_number = false;
  double value = 0;
  bool is_punctuation = false;  // "," or ":"
};

struct Sentence {
  int begin = 0;
  int end = 0;
  std::vector<Token> tokens;
  bool question = false;  // ended with '?'
};

// Splits a message into sentences ('.', '!', '?', ';' and line ends; not a
// '.' inside a number or after "Dr", "Mr"...), tokenises each, expands
// contractions ("you're" -> "you are"), reads numbers written as words
// ("six", "half a", "one and a half"), and drops greetings and politeness
// at the start ("Robot,", "Hi robot!", "hello", "please"). Sentences left
// empty (a greeting alone) are dropped.
std::vector<Sentence> Tokenize(absl::string_view text);

}  // namespace hyselam::language

#endif  // HYSELAM_SERVER_LANGUAGE_TOKENIZER_H_
