// The store: where the whole semantic map lives between restarts.
//
// One small interface, implemented by SQLite (the embedded default) and later
// by PostgreSQL; both must pass tests/store_suite.h. Nothing here names a
// backend: callers see absl::Status values and the API's own messages.
//
// Error codes: NOT_FOUND for an unknown map or robot, ALREADY_EXISTS for a
// taken name, ABORTED when a change was computed on an older map version,
// FAILED_PRECONDITION for a change that would break the map's integrity (a
// connection to a missing place), INTERNAL/UNAVAILABLE for the backend.
//
// Thread-safety: every method may be called from any thread.
#ifndef HYSELAM_STORAGE_STORE_H_
#define HYSELAM_STORAGE_STORE_H_

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include "absl/strings/string_view.h"
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "hyselam/v1/conversation_service.pb.h"
#include "hyselam/v1/localization_service.pb.h"
#include "hyselam/v1/semantic_map.pb.h"

namespace hyselam::storage {

// A gridmap as it was uploaded: its metadata, the YAML text (ROS YAML
// uploads) and the file bytes (image or octree).
struct GridmapBlob {
  v1::GridmapInfo info;
  std::string yaml;
  std::string data;
};

// Everything stored for one map.
struct MapContents {
  // id, name, description, version, timestamps, gridmap info and
  // has_topology; the counts are left for the caller to fill.
  v1::MapInfo info;
  std::vector<v1::Place> places;
  std::vector<v1::Connection> connections;
  std::vector<v1::ObjectInstance> objects;
  std::optional<v1::Topology> topology;
};

// One change to one map, applied in one transaction that gives the map a new
// version.
struct MapChange {
  // REQUIRES: the map's version the change was computed from. The commit is
  // ABORTED when the map has another version by then.
  int64_t base_version = 0;
  // What to write. Places are written before connections, removals after
  // upserts; the store sets delta.version to the new version. Every place,
  // connection and object written gets that version too.
  v1::MapDelta delta;
  // What restores the state before this change, for changes that can be
  // undone (merges). Kept with the change in the map's history.
  std::optional<v1::MapDelta> undo;
  std::optional<GridmapBlob> gridmap;
  std::optional<v1::Topology> topology;
  // A description told on the map, stored with the merge it caused.
  std::optional<v1::StoredDescription> told;
};

// A committed change as kept in the map's history.
struct ChangeRecord {
  v1::MapDelta delta;
  std::optional<v1::MapDelta> undo;
};

// A pose and what it did to the robot's visits, written together.
struct PoseRecord {
  v1::RobotPose pose;
  // Close the robot's open visit on this map at this time (nanoseconds
  // since the epoch), when it left its place.
  std::optional<int64_t> close_visit_at;
  // Open a new visit (the robot entered a place).
  std::optional<v1::Visit> open_visit;
};

class Store {
 public:
  virtual ~Store() = default;

  // --- Maps ---------------------------------------------------------------
  // REQUIRES: info.id and info.name set. ALREADY_EXISTS when either is taken.
  virtual absl::Status CreateMap(const v1::MapInfo& info) = 0;
  virtual absl::StatusOr<std::vector<v1::MapInfo>> ListMaps() = 0;
  // NOT_FOUND for an unknown map.
  virtual absl::StatusOr<MapContents> LoadMap(absl::string_view map_id) = 0;
  // Deletes the map with everything on it: gridmap, places, connections,
  // objects, history, poses and visits on it, descriptions, signatures and
  // classifier. NOT_FOUND for an unknown map.
  virtual absl::Status DeleteMap(absl::string_view map_id) = 0;
  // Applies `change` in one transaction and returns its delta as written:
  // with the new version and time, and every place, connection and object in
  // it stamped with that version. On any error nothing is written.
  virtual absl::StatusOr<v1::MapDelta> CommitMapChange(absl::string_view map_id,
                                                       MapChange change) = 0;
  // The map's history: changes with a version > after_version, oldest
  // first, at most `limit`.
  virtual absl::StatusOr<std::vector<ChangeRecord>> ListChanges(
      absl::string_view map_id, int64_t after_version, int limit) = 0;
  // Drops the history up to and including `up_to_version`.
  virtual absl::Status TrimChanges(absl::string_view map_id,
                                   int64_t up_to_version) = 0;
  // NOT_FOUND when the map has no gridmap.
  virtual absl::StatusOr<GridmapBlob> LoadGridmap(absl::string_view map_id) = 0;
  virtual absl::StatusOr<std::vector<v1::StoredDescription>> ListDescriptions(
      absl::string_view map_id) = 0;
  // Stores (or replaces) a description that changed nothing on the map.
  virtual absl::Status PutDescription(absl::string_view map_id,
                                      const v1::StoredDescription& told) = 0;

  // --- Robots ---------------------------------------------------------------
  // ALREADY_EXISTS when the id or the name is taken.
  virtual absl::Status CreateRobot(const v1::Robot& robot) = 0;
  virtual absl::StatusOr<std::vector<v1::Robot>> ListRobots() = 0;
  // The last pose of every robot on every map.
  virtual absl::StatusOr<std::vector<v1::RobotPose>> ListLastPoses() = 0;
  // Stores the robot's last pose on its map and its visit changes, in one
  // transaction. NOT_FOUND for an unknown robot or map.
  virtual absl::Status RecordPose(const PoseRecord& record) = 0;
  // The robot's visits on the map that were open at or after `since_nanos`,
  // newest first, at most `limit` (0: no limit).
  virtual absl::StatusOr<std::vector<v1::Visit>> ListVisits(
      absl::string_view robot_id, absl::string_view map_id, int64_t since_nanos,
      int limit) = 0;
  // Deletes visits that ended before `before_nanos`.
  virtual absl::Status PruneVisits(int64_t before_nanos) = 0;

  // --- Object dictionary (shared by every map) -----------------------------
  virtual absl::Status PutDictionaryEntry(const v1::GenericObject& entry) = 0;
  virtual absl::StatusOr<std::vector<v1::GenericObject>> ListDictionary() = 0;

  // --- Visual signatures and classifiers ------------------------------------
  virtual absl::Status AddSignature(absl::string_view map_id,
                                    const v1::VisualSignature& signature) = 0;
  // Without images unless `with_images`.
  virtual absl::StatusOr<std::vector<v1::VisualSignature>> ListSignatures(
      absl::string_view map_id, bool with_images) = 0;
  // A trained classifier: its info and the serialised model.
  virtual absl::Status PutClassifier(absl::string_view map_id,
                                     const v1::ClassifierInfo& info,
                                     absl::string_view model) = 0;
  // NOT_FOUND when the map has no classifier.
  virtual absl::StatusOr<std::pair<v1::ClassifierInfo, std::string>>
  LoadClassifier(absl::string_view map_id) = 0;
};

// Opens (creating when missing) the SQLite database at `path` and migrates
// it to the current schema. FAILED_PRECONDITION when the file was written by
// a newer version of the server.
absl::StatusOr<std::unique_ptr<Store>> OpenSqliteStore(const std::string& path);

// The schema version this build writes.
int CurrentSchemaVersion();

}  // namespace hyselam::storage

#endif  // HYSELAM_STORAGE_STORE_H_
