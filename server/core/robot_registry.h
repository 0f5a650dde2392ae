// Robots and their poses (TopoState): which place each robot is in on each
// map, and the history of its visits.
//
// Poses are robot state with their own per-robot sequence: they never touch
// a map's version and never wait for map writers.
//
// Thread-safety: all methods are thread-safe. Poses of one robot are
// serialised by that robot's lock; different robots proceed in parallel.
#ifndef HYSELAM_SERVER_CORE_ROBOT_REGISTRY_H_
#define HYSELAM_SERVER_CORE_ROBOT_REGISTRY_H_

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "hyselam/v1/robot_service.pb.h"
#include "server/core/map_registry.h"

namespace hyselam::core {

struct PoseReport {
  std::string robot;  // id or name
  std::string map;    // id or name
  v1::Pose2D pose;
  v1::Covariance3 covariance;
  google::protobuf::Timestamp stamp;  // the server's clock when unset
  bool register_if_missing = false;
};

struct PoseOutcome {
  v1::RobotPose pose;
  std::optional<v1::Place> place;
  bool entered = false;
  std::string left_place_id;
};

class RobotRegistry {
 public:
  // Called after each stored pose, in order per robot, with the snapshot
  // the place was computed on.
  using PoseListener = std::function<void(const SnapshotPtr&, const PoseOutcome&)>;

  // REQUIRES: `store` and `maps` outlive the registry.
  RobotRegistry(storage::Store* store, MapRegistry* maps);

  // Loads robots and their last poses. Call once, before serving.
  absl::Status LoadAll();
  void AddPoseListener(PoseListener listener);

  // ALREADY_EXISTS when the name is taken.
  absl::StatusOr<v1::Robot> Register(const std::string& name, v1::AgentKind kind);
  // By id or name; NOT_FOUND otherwise.
  absl::StatusOr<v1::Robot> Resolve(absl::string_view ref) const;

  // INVALID_ARGUMENT for a non-finite pose or a covariance that is not 9
  // finite values; NOT_FOUND for an unknown map or robot (unless
  // register_if_missing). A pose outside every place is fine: the robot is
  // in no place.
  absl::StatusOr<PoseOutcome> ReportPose(const PoseReport& report);

  // The robot with its last pose on every map that still exists; each
  // pose's place is recomputed on the map's current snapshot.
  absl::StatusOr<v1::RobotState> State(absl::string_view ref) const;
  // Every robot, or those with a pose on map `map_id` when given.
  std::vector<v1::RobotState> List(const std::string& map_id) const;
  // The robot's last pose on a map, its place recomputed on `snapshot`.
  std::optional<v1::RobotPose> LastPose(const std::string& robot_id,
                                        const MapSnapshot& snapshot) const;
  // The robot's visits on the map open at or after `since_nanos`, newest
  // first, at most `limit` (0: no limit), from the store.
  absl::StatusOr<std::vector<v1::Visit>> ListVisits(const std::string& robot_id,
                                                    const std::string& map_id,
                                                    int64_t since_nanos, int limit) const;

 private:
  struct Entry {
    mutable absl::Mutex mutex;
    v1::Robot robot;
    int64_t sequence ABSL_GUARDED_BY(mutex) = 0;
    std::map<std::string, v1::RobotPose> poses ABSL_GUARDED_BY(mutex);  // by map id
  };

  std::shared_ptr<Entry> FindEntry(absl::string_view ref) const ABSL_LOCKS_EXCLUDED(mutex_);
  v1::RobotState StateOf(const Entry& entry, const std::string& only_map) const;

  storage::Store* const store_;
  MapRegistry* const maps_;
  mutable absl::Mutex mutex_;
  std::map<std::string, std::shared_ptr<Entry>> by_id_ ABSL_GUARDED_BY(mutex_);
  std::map<std::string, std::string> id_by_name_ ABSL_GUARDED_BY(mutex_);
  std::vector<PoseListener> listeners_ ABSL_GUARDED_BY(mutex_);
};

}  // namespace hyselam::core

#endif  // HYSELAM_SERVER_CORE_ROBOT_REGISTRY_H_
