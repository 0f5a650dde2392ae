// Notes written as data, turned into sentences the reader reads: JSON,
// key = value and YAML lines ("left.2.aka = The Library", "left:\n  - name:
// Tangerine"), tables (markdown, CSV, tab-separated, with a header row) and
// calls ("alias(\"the fishtank\", \"the aquarium\")"). Names are carried over
// in quotes, so the reader takes them whole. Prose around the data is kept.
#ifndef HYSELAM_SERVER_LANGUAGE_NOTATION_H_
#define HYSELAM_SERVER_LANGUAGE_NOTATION_H_

#include <string>
#include <vector>

#include "absl/strings/string_view.h"

namespace hyselam::language {

struct Normalized {
  std::string text;
  // For each byte of `text`, the byte of the message it comes from (-1 for
  // words the notation reader wrote).
  std::vector<int> origin;
  bool changed = false;  // some notation was rewritten
};

// The message, with its data blocks written as sentences.
Normalized NormalizeNotation(absl::string_view message);

}  // namespace hyselam::language

#endif  // HYSELAM_SERVER_LANGUAGE_NOTATION_H_
