// The object dictionary every map shares: the built-in entries with the
// stored ones over them, read from the store once and kept in memory until
// an entry changes.
//
// Thread-safety: thread-safe.
#ifndef HYSELAM_SERVER_CORE_OBJECT_DICTIONARY_H_
#define HYSELAM_SERVER_CORE_OBJECT_DICTIONARY_H_

#include <memory>

#include "absl/base/thread_annotations.h"
#include "absl/status/status.h"
#include "absl/synchronization/mutex.h"
#include "server/objects/object_map.h"
#include "storage/store.h"

namespace hyselam::core {

class ObjectDictionary {
 public:
  // REQUIRES: `store` outlives the dictionary.
  explicit ObjectDictionary(storage::Store* store) : store_(store) {}

  // The dictionary as it is now. When the store cannot be read, the
  // built-in entries alone (not kept: the next call reads again).
  std::shared_ptr<const objects::Dictionary> Current()
      ABSL_LOCKS_EXCLUDED(mutex_);

  // Adds or replaces an entry (by type); on a store error nothing changed.
  absl::Status Put(const v1::GenericObject& entry) ABSL_LOCKS_EXCLUDED(mutex_);

 private:
  storage::Store* const store_;
  absl::Mutex mutex_;
  // Null until read, and after a Put.
  std::shared_ptr<const objects::Dictionary> current_ ABSL_GUARDED_BY(mutex_);
};

}  // namespace hyselam::core

#endif  // HYSELAM_SERVER_CORE_OBJECT_DICTIONARY_H_
