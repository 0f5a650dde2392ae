#include "server/core/map_registry.h"

#include <chrono>

#include "absl/strings/str_cat.h"
#include "server/common/ids.h"
#include "server/common/status_macros.h"
#include "server/common/text.h"
#include "server/common/time_util.h"
#include "server/map/edits.h"

namespace hyselam::core {

MapRegistry::MapRegistry(storage::Store* store, Metrics* metrics)
    : store_(store), metrics_(metrics) {}

absl::StatusOr<SnapshotPtr> MapRegistry::BuildSnapshot(
    storage::MapContents contents) const {
  std::shared_ptr<const map::TopologyData> topology;
  if (contents.topology.has_value()) {
    ASSIGN_OR_RETURN(topology,
                     map::DecodeTopology(std::move(*contents.topology)));
  }
  return std::make_shared<const MapSnapshot>(
      std::move(contents.info), std::move(contents.places),
      std::move(contents.connections), std::move(contents.objects),
      std::move(topology));
}

absl::Status MapRegistry::LoadAll() {
  ASSIGN_OR_RETURN(std::vector<v1::MapInfo> maps, store_->ListMaps());
  absl::MutexLock lock(&mutex_);
  for (const v1::MapInfo& info : maps) {
    ASSIGN_OR_RETURN(storage::MapContents contents, store_->LoadMap(info.id()));
    ASSIGN_OR_RETURN(SnapshotPtr snapshot, BuildSnapshot(std::move(contents)));
    auto entry = std::make_shared<Entry>();
    entry->Publish(std::move(snapshot));
    by_id_[info.id()] = entry;
    id_by_name_[info.name()] = info.id();
  }
  return absl::OkStatus();
}

void MapRegistry::AddListener(Listener listener) {
  absl::MutexLock lock(&mutex_);
  listeners_.push_back(std::move(listener));
}

absl::StatusOr<SnapshotPtr> MapRegistry::Create(
    const std::string& name, const std::string& description) {
  RETURN_IF_ERROR(ValidateName(name, "the map name"));
  RETURN_IF_ERROR(ValidateText(description, "the map description"));
  v1::MapInfo info;
  info.set_id(NewId(kMapIdPrefix));
  info.set_name(CollapseSpaces(name));
  info.set_description(description);
  info.set_version(1);
  *info.mutable_created() = NowTimestamp();
  *info.mutable_updated() = info.created();
  // Holding the registry lock across the insert keeps two creates of one
  // name from racing; creating maps is rare.
  absl::MutexLock lock(&mutex_);
  if (id_by_name_.count(info.name()) > 0) {
    return absl::AlreadyExistsError(
        absl::StrCat("a map named '", info.name(), "' already exists"));
  }
  RETURN_IF_ERROR(store_->CreateMap(info));
  auto entry = std::make_shared<Entry>();
  SnapshotPtr first = std::make_shared<const MapSnapshot>(
      info, std::vector<v1::Place>{}, std::vector<v1::Connection>{},
      std::vector<v1::ObjectInstance>{}, nullptr);
  entry->Publish(first);
  by_id_[info.id()] = entry;
  id_by_name_[info.name()] = info.id();
  return first;
}

std::vector<SnapshotPtr> MapRegistry::List() const {
  absl::ReaderMutexLock lock(&mutex_);
  std::vector<SnapshotPtr> maps;
  for (const auto& [name, id] : id_by_name_) {
    maps.push_back(by_id_.at(id)->Current());
  }
  return maps;
}

std::shared_ptr<MapRegistry::Entry> MapRegistry::FindEntry(
    absl::string_view ref) const {
  absl::ReaderMutexLock lock(&mutex_);
  auto it = by_id_.find(std::string(ref));
  if (it != by_id_.end()) return it->second;
  auto named = id_by_name_.find(CollapseSpaces(ref));
  if (named != id_by_name_.end()) return by_id_.at(named->second);
  return nullptr;
}

absl::StatusOr<SnapshotPtr> MapRegistry::Get(absl::string_view ref) const {
  std::shared_ptr<Entry> entry = FindEntry(ref);
  if (entry == nullptr) {
    return absl::NotFoundError(absl::StrCat("unknown map '", ref, "'"));
  }
  return entry->Current();
}

absl::Status MapRegistry::Delete(absl::string_view ref) {
  std::shared_ptr<Entry> entry = FindEntry(ref);
  if (entry == nullptr) {
    return absl::NotFoundError(absl::StrCat("unknown map '", ref, "'"));
  }
  absl::MutexLock write(&entry->write_mutex);
  if (entry->deleted) {
    return absl::NotFoundError(absl::StrCat("unknown map '", ref, "'"));
  }
  const SnapshotPtr snapshot = entry->Current();
  RETURN_IF_ERROR(store_->DeleteMap(snapshot->id()));
  entry->deleted = true;
  absl::MutexLock lock(&mutex_);
  by_id_.erase(snapshot->id());
  // The name may already belong to the same map only.
  auto named = id_by_name_.find(snapshot->info().name());
  if (named != id_by_name_.end() && named->second == snapshot->id()) {
    id_by_name_.erase(named);
  }
  return absl::OkStatus();
}

absl::Status MapRegistry::UnderWriteLock(
    absl::string_view ref, absl::FunctionRef<absl::Status(Entry&)> write) {
  std::shared_ptr<Entry> entry = FindEntry(ref);
  if (entry == nullptr) {
    return absl::NotFoundError(absl::StrCat("unknown map '", ref, "'"));
  }
  // Called from a Mutation or Listener, this would wait for itself.
  entry->write_mutex.AssertNotHeld();
  absl::MutexLock lock(&entry->write_mutex);
  if (entry->deleted) {
    return absl::NotFoundError(absl::StrCat("unknown map '", ref, "'"));
  }
  return write(*entry);
}

absl::StatusOr<SnapshotPtr> MapRegistry::Mutate(absl::string_view ref,
                                                const Mutation& mutation) {
  SnapshotPtr result;
  RETURN_IF_ERROR(UnderWriteLock(ref, [&](Entry& entry) -> absl::Status {
    const SnapshotPtr current = entry.Current();
    ASSIGN_OR_RETURN(storage::MapChange change, mutation(*current));
    if (map::IsEmpty(change)) {
      result = current;
      return absl::OkStatus();
    }
    change.base_version = current->version();
    std::shared_ptr<const map::TopologyData> topology;
    if (change.topology.has_value()) {
      // Decoded before the commit: a topology that cannot be read back is
      // refused rather than stored.
      ASSIGN_OR_RETURN(topology, map::DecodeTopology(*change.topology));
    }
    std::optional<v1::GridmapInfo> gridmap;
    if (change.gridmap.has_value()) gridmap = change.gridmap->info;
    const auto commit_start = std::chrono::steady_clock::now();
    absl::StatusOr<v1::MapDelta> committed =
        store_->CommitMapChange(current->id(), std::move(change));
    if (metrics_ != nullptr)
      metrics_->RecordStageSince(Stage::kStoreCommit, commit_start);
    if (!committed.ok()) return committed.status();
    v1::MapDelta delta = *std::move(committed);
    SnapshotPtr next = current->Apply(delta, std::move(topology),
                                      gridmap ? &*gridmap : nullptr);
    entry.Publish(next);
    std::vector<Listener> listeners;
    {
      absl::ReaderMutexLock lock(&mutex_);
      listeners = listeners_;
    }
    for (const Listener& listener : listeners) listener(next, delta);
    result = std::move(next);
    return absl::OkStatus();
  }));
  return result;
}

absl::StatusOr<storage::GridmapBlob> MapRegistry::LoadGridmap(
    absl::string_view ref) const {
  ASSIGN_OR_RETURN(SnapshotPtr snapshot, Get(ref));
  return store_->LoadGridmap(snapshot->id());
}

absl::StatusOr<std::vector<storage::ChangeRecord>> MapRegistry::History(
    absl::string_view ref, int64_t after_version, int limit) const {
  ASSIGN_OR_RETURN(SnapshotPtr snapshot, Get(ref));
  return store_->ListChanges(snapshot->id(), after_version, limit);
}

absl::StatusOr<std::vector<v1::StoredDescription>>
MapRegistry::ListDescriptions(absl::string_view ref) const {
  ASSIGN_OR_RETURN(SnapshotPtr snapshot, Get(ref));
  return store_->ListDescriptions(snapshot->id());
}

absl::Status MapRegistry::PutDescription(absl::string_view ref,
                                         const v1::StoredDescription& told) {
  return UnderWriteLock(ref, [&](Entry& entry) {
    return store_->PutDescription(entry.Current()->id(), told);
  });
}

}  // namespace hyselam::core
