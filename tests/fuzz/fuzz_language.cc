#include <string>

#include "server/common/text.h"
#include "server/language/parser.h"
#include "tests/fuzz/fuzz_targets.h"

namespace hyselam::fuzz {

void FuzzLanguage(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // The handlers refuse what is not valid text before parsing.
  if (!ValidateText(text, "text").ok()) return;
  (void)language::Parse(text);

  language::ReadContext context;
  context.known_places = {"kitchen", "room 1.42", "Dr. Lee's office", "lab"};
  using Kind = language::Expectation::Kind;
  context.expecting = {
      {Kind::kPlaceOfName, "q1", "quiet study", language::Side::kNone, 0},
      {Kind::kNameOfRoom, "q2", "", language::Side::kLeft, 3},
      {Kind::kPlaceOfObject, "q3", "first aid kit", language::Side::kNone, 0}};
  (void)language::Parse(text, context);
}

}  // namespace hyselam::fuzz
