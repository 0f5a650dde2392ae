// The maps the server holds: their current snapshots in memory, and the one
// way to change them (Mutate), which commits to the store and publishes the
// new snapshot atomically.
//
// Thread-safety: all methods are thread-safe. Writers of one map are
// serialised by that map's write lock; readers never wait for writers: they
// take the current snapshot and keep it as long as they like.
#ifndef HYSELAM_SERVER_CORE_MAP_REGISTRY_H_
#define HYSELAM_SERVER_CORE_MAP_REGISTRY_H_

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/functional/function_ref.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/synchronization/mutex.h"
#include "server/core/metrics.h"
#include "server/map/map_snapshot.h"
#include "storage/store.h"

namespace hyselam::core {

using map::MapSnapshot;
using SnapshotPtr = std::shared_ptr<const MapSnapshot>;

class MapRegistry {
 public:
  // Called after every committed change, in version order per map, with the
  // new snapshot and the delta as written. Must not call Mutate.
  using Listener = std::function<void(const SnapshotPtr&, const v1::MapDelta&)>;
  // Computes a change on the current snapshot; an empty change commits
  // nothing.
  using Mutation = std::function<absl::StatusOr<storage::MapChange>(const MapSnapshot&)>;

  // REQUIRES: `store` outlives the registry, and so does `metrics` when
  // given (commit times are recorded there).
  explicit MapRegistry(storage::Store* store, Metrics* metrics = nullptr);

  // Loads every stored map. Call once, before serving.
  absl::Status LoadAll();

  void AddListener(Listener listener);

  // ALREADY_EXISTS when the name is taken; INVALID_ARGUMENT for a bad name.
  absl::StatusOr<SnapshotPtr> Create(const std::string& name,
                                     const std::string& description);
  // Every map, by name.
  std::vector<SnapshotPtr> List() const;
  // By id or name. NOT_FOUND otherwise.
  absl::StatusOr<SnapshotPtr> Get(absl::string_view ref) const;
  absl::Status Delete(absl::string_view ref);

  // Runs `mutation` on the map's current snapshot under its write lock,
  // commits the change in one transaction and publishes the new snapshot.
  // Returns the snapshot after the change (the current one when the change
  // was empty). On error nothing changed.
  absl::StatusOr<SnapshotPtr> Mutate(absl::string_view ref, const Mutation& mutation);

  // What the store keeps of a map besides its snapshot; handlers reach it
  // only through here. NOT_FOUND for an unknown map.
  //
  // The gridmap last uploaded; NOT_FOUND when there is none.
  absl::StatusOr<storage::GridmapBlob> LoadGridmap(absl::string_view ref) const;
  // Committed changes with a version > `after_version`, oldest first, at
  // most `limit`. May be called from a Mutation.
  absl::StatusOr<std::vector<storage::ChangeRecord>> History(absl::string_view ref,
                                                             int64_t after_version,
                                                             int limit) const;
  // The descriptions told on the map, and storing one that changed nothing
  // on it (its status, reason or open questions), serialised with the map's
  // commits by its write lock. A description that caused a change is
  // written with it, by Mutate (MapChange::told). REQUIRES: not called from
  // a Mutation or a Listener of this map (the lock is not reentrant).
  absl::StatusOr<std::vector<v1::StoredDescription>> ListDescriptions(
      absl::string_view ref) const;
  absl::Status PutDescription(absl::string_view ref, const v1::StoredDescription& told);

 private:
  struct Entry {
    absl::Mutex write_mutex;  // serialises Mutate and Delete of this map
    mutable absl::Mutex snapshot_mutex;
    SnapshotPtr snapshot ABSL_GUARDED_BY(snapshot_mutex);
    bool deleted ABSL_GUARDED_BY(write_mutex) = false;

    SnapshotPtr Current() const ABSL_LOCKS_EXCLUDED(snapshot_mutex) {
      absl::MutexLock lock(&snapshot_mutex);
      return snapshot;
    }
    void Publish(SnapshotPtr next) ABSL_LOCKS_EXCLUDED(snapshot_mutex) {
      absl::MutexLock lock(&snapshot_mutex);
      snapshot = std::move(next);
    }
  };

  std::shared_ptr<Entry> FindEntry(absl::string_view ref) const ABSL_LOCKS_EXCLUDED(mutex_);
  // Runs `write` under the map's write lock; NOT_FOUND for an unknown or
  // deleted map.
  absl::Status UnderWriteLock(absl::string_view ref,
                              absl::FunctionRef<absl::Status(Entry&)> write);
  absl::StatusOr<SnapshotPtr> BuildSnapshot(storage::MapContents contents) const;

  storage::Store* const store_;
  Metrics* const metrics_;
  mutable absl::Mutex mutex_;
  std::map<std::string, std::shared_ptr<Entry>> by_id_ ABSL_GUARDED_BY(mutex_);
  std::map<std::string, std::string> id_by_name_ ABSL_GUARDED_BY(mutex_);
  std::vector<Listener> listeners_ ABSL_GUARDED_BY(mutex_);
};

}  // namespace hyselam::core

#endif  // HYSELAM_SERVER_CORE_MAP_REGISTRY_H_
