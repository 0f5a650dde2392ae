// Rules for the words (names and aliases) of a place.
#ifndef HYSELAM_SERVER_MAP_WORDS_H_
#define HYSELAM_SERVER_MAP_WORDS_H_

#include "absl/strings/string_view.h"
#include "hyselam/v1/semantic_map.pb.h"

namespace hyselam::map {

// The place's word equal to `text` under NameKeys, or null.
v1::Word* FindWord(v1::Place* place, absl::string_view text);
const v1::Word* FindWord(const v1::Place& place, absl::string_view text);
inline bool HasWord(const v1::Place& place, absl::string_view text) {
  return FindWord(place, text) != nullptr;
}

// The place's name word (confirmed first), or null.
const v1::Word* NameWord(const v1::Place& place);

// True when the place has a name word with some text.
bool IsNamed(const v1::Place& place);

// Adds `word` to the place. A word already there under another spelling is
// updated instead (confirmed wins over unconfirmed, NAME over ALIAS). A new
// NAME turns the previous name into an alias. Returns false when nothing
// changed.
bool AddWord(v1::Place* place, const v1::Word& word);

// Makes `text` the place's only name, dropping the previous name(s).
void SetName(v1::Place* place, const v1::Word& name);

// Removes the word; false when the place has no such word.
bool RemoveWord(v1::Place* place, absl::string_view text);

// A word made by the editing API: confirmed, source EDIT.
v1::Word EditWord(absl::string_view text, v1::WordRole role);

}  // namespace hyselam::map

#endif  // HYSELAM_SERVER_MAP_WORDS_H_
