#include "server/map/words.h"

#include "server/common/text.h"
#include "server/common/time_util.h"

namespace hyselam::map {

v1::Word* FindWord(v1::Place* place, absl::string_view text) {
  for (v1::Word& word : *place->mutable_words()) {
    if (SameName(word.text(), text)) return &word;
  }
  return nullptr;
}

const v1::Word* FindWord(const v1::Place& place, absl::string_view text) {
  for (const v1::Word& word : place.words()) {
    if (SameName(word.text(), text)) return &word;
  }
  return nullptr;
}

const v1::Word* NameWord(const v1::Place& place) {
  const v1::Word* unconfirmed = nullptr;
  for (const v1::Word& word : place.words()) {
    if (word.role() != v1::WORD_ROLE_NAME) continue;
    if (word.confirmed()) return &word;
    if (unconfirmed == nullptr) unconfirmed = &word;
  }
  return unconfirmed;
}

bool IsNamed(const v1::Place& place) {
  const v1::Word* name = NameWord(place);
  return name != nullptr && !name->text().empty();
}

bool AddWord(v1::Place* place, const v1::Word& word) {
  if (v1::Word* existing = FindWord(place, word.text())) {
    bool changed = false;
    if (word.confirmed() && !existing->confirmed()) {
      const v1::WordRole role = existing->role();
      *existing = word;
      existing->set_role(role);
      changed = true;
    }
    if (word.role() == v1::WORD_ROLE_NAME &&
        existing->role() != v1::WORD_ROLE_NAME) {
      for (v1::Word& other : *place->mutable_words()) {
        if (other.role() == v1::WORD_ROLE_NAME) other.set_role(v1::WORD_ROLE_ALIAS);
      }
      existing->set_role(v1::WORD_ROLE_NAME);
      changed = true;
    }
    return changed;
  }
  v1::Word added = word;
  if (added.role() == v1::WORD_ROLE_UNSPECIFIED) added.set_role(v1::WORD_ROLE_ALIAS);
  if (added.role() == v1::WORD_ROLE_NAME) {
    for (v1::Word& other : *place->mutable_words()) {
      if (other.role() == v1::WORD_ROLE_NAME) other.set_role(v1::WORD_ROLE_ALIAS);
    }
  }
  if (!IsSet(added.created())) *added.mutable_created() = NowTimestamp();
  // The name first, so it is what people see first.
  if (added.role() == v1::WORD_ROLE_NAME) {
    place->mutable_words()->Add(std::move(added));
    for (int i = place->words_size() - 1; i > 0; --i) {
      place->mutable_words()->SwapElements(i, i - 1);
    }
  } else {
    *place->add_words() = std::move(added);
  }
  return true;
}

void SetName(v1::Place* place, const v1::Word& name) {
  auto* words = place->mutable_words();
  for (int i = words->size() - 1; i >= 0; --i) {
    if (words->Get(i).role() == v1::WORD_ROLE_NAME ||
        SameName(words->Get(i).text(), name.text())) {
      words->DeleteSubrange(i, 1);
    }
  }
  v1::Word word = name;
  word.set_role(v1::WORD_ROLE_NAME);
  AddWord(place, word);
}

bool RemoveWord(v1::Place* place, absl::string_view text) {
  auto* words = place->mutable_words();
  for (int i = 0; i < words->size(); ++i) {
    if (SameName(words->Get(i).text(), text)) {
      words->DeleteSubrange(i, 1);
      return true;
    }
  }
  return false;
}

v1::Word EditWord(absl::string_view text, v1::WordRole role) {
  v1::Word word;
  word.set_text(CollapseSpaces(text));
  word.set_role(role);
  word.set_source(v1::WORD_SOURCE_EDIT);
  word.set_confirmed(true);
  word.set_confidence(1);
  *word.mutable_created() = NowTimestamp();
  return word;
}

}  // namespace hyselam::map
