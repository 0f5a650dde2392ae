#include "server/core/object_dictionary.h"

#include <algorithm>
#include <utility>
#include <vector>

#include "server/common/text.h"

namespace hyselam::core {

std::shared_ptr<const objects::Dictionary> ObjectDictionary::Current() {
  {
    absl::ReaderMutexLock read(&mutex_);
    if (current_ != nullptr) return current_;
  }
  absl::MutexLock lock(&mutex_);
  if (current_ != nullptr) return current_;
  std::vector<v1::GenericObject> entries = objects::Dictionary::Builtin();
  absl::StatusOr<std::vector<v1::GenericObject>> stored =
      store_->ListDictionary();
  if (!stored.ok())
    return std::make_shared<const objects::Dictionary>(std::move(entries));
  for (v1::GenericObject& entry : *stored) {
    auto same = std::find_if(entries.begin(), entries.end(),
                             [&](const v1::GenericObject& e) {
                               return SameName(e.type(), entry.type());
                             });
    if (same != entries.end())
      *same = std::move(entry);
    else
      entries.push_back(std::move(entry));
  }
  current_ = std::make_shared<const objects::Dictionary>(std::move(entries));
  return current_;
}

absl::Status ObjectDictionary::Put(const v1::GenericObject& entry) {
  absl::MutexLock lock(&mutex_);
  absl::Status stored = store_->PutDictionaryEntry(entry);
  if (stored.ok()) current_.reset();
  return stored;
}

}  // namespace hyselam::core
