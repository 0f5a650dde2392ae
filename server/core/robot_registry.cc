#include "server/core/robot_registry.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "server/common/geometry.h"
#include "server/common/ids.h"
#include "server/common/status_macros.h"
#include "server/common/text.h"
#include "server/common/time_util.h"

namespace hyselam::core {

RobotRegistry::RobotRegistry(storage::Store* store, MapRegistry* maps)
    : store_(store), maps_(maps) {}

absl::Status RobotRegistry::LoadAll() {
  ASSIGN_OR_RETURN(std::vector<v1::Robot> robots, store_->ListRobots());
  ASSIGN_OR_RETURN(std::vector<v1::RobotPose> poses, store_->ListLastPoses());
  // The entries are filled before they are published, and never under the
  // registry's lock: ReportPose takes a robot's lock first, then the
  // registry's, and the two orders together are a deadlock (absl's
  // detector aborts on it).
  std::map<std::string, std::shared_ptr<Entry>> loaded;
  for (v1::Robot& robot : robots) {
    auto entry = std::make_shared<Entry>();
    entry->robot = std::move(robot);
    loaded[entry->robot.id()] = entry;
  }
  for (v1::RobotPose& pose : poses) {
    auto it = loaded.find(pose.robot_id());
    if (it == loaded.end()) continue;
    Entry& entry = *it->second;
    absl::MutexLock robot_lock(&entry.mutex);  // no one else sees it yet
    entry.sequence = std::max(entry.sequence, pose.sequence());
    entry.poses[pose.map_id()] = std::move(pose);
  }
  absl::MutexLock lock(&mutex_);
  for (auto& [id, entry] : loaded) {
    id_by_name_[entry->robot.name()] = id;
    by_id_[id] = std::move(entry);
  }
  return absl::OkStatus();
}

void RobotRegistry::AddPoseListener(PoseListener listener) {
  absl::MutexLock lock(&mutex_);
  listeners_.push_back(std::move(listener));
}

absl::StatusOr<v1::Robot> RobotRegistry::Register(const std::string& name,
                                                  v1::AgentKind kind) {
  RETURN_IF_ERROR(ValidateName(name, "the robot name"));
  v1::Robot robot;
  robot.set_id(NewId(kRobotIdPrefix));
  robot.set_name(CollapseSpaces(name));
  robot.set_kind(kind == v1::AGENT_KIND_UNSPECIFIED ? v1::AGENT_KIND_ROBOT : kind);
  *robot.mutable_registered() = NowTimestamp();
  absl::MutexLock lock(&mutex_);
  if (id_by_name_.count(robot.name()) > 0) {
    return absl::AlreadyExistsError(
        absl::StrCat("a robot named '", robot.name(), "' already exists"));
  }
  RETURN_IF_ERROR(store_->CreateRobot(robot));
  auto entry = std::make_shared<Entry>();
  entry->robot = robot;
  by_id_[robot.id()] = entry;
  id_by_name_[robot.name()] = robot.id();
  return robot;
}

std::shared_ptr<RobotRegistry::Entry> RobotRegistry::FindEntry(
    absl::string_view ref) const {
  absl::ReaderMutexLock lock(&mutex_);
  auto it = by_id_.find(std::string(ref));
  if (it != by_id_.end()) return it->second;
  auto named = id_by_name_.find(CollapseSpaces(ref));
  if (named != id_by_name_.end()) return by_id_.at(named->second);
  return nullptr;
}

absl::StatusOr<v1::Robot> RobotRegistry::Resolve(absl::string_view ref) const {
  std::shared_ptr<Entry> entry = FindEntry(ref);
  if (entry == nullptr) {
    return absl::NotFoundError(absl::StrCat("unknown robot '", ref, "'"));
  }
  return entry->robot;
}

absl::StatusOr<PoseOutcome> RobotRegistry::ReportPose(const PoseReport& report) {
  const v1::Pose2D& pose = report.pose;
  RETURN_IF_ERROR(ValidateFinite({pose.x(), pose.y(), pose.yaw()}, "the pose (x, y, yaw)"));
  const auto& covariance = report.covariance.values();
  if (!covariance.empty()) {
    if (covariance.size() != 9) {
      return absl::InvalidArgumentError(absl::StrCat(
          "the covariance must have 9 values (3x3), not ", covariance.size()));
    }
    for (double v : covariance) {
      RETURN_IF_ERROR(ValidateFinite({v}, "the covariance values"));
    }
  }
  ASSIGN_OR_RETURN(SnapshotPtr snapshot, maps_->Get(report.map));
  std::shared_ptr<Entry> entry = FindEntry(report.robot);
  if (entry == nullptr) {
    if (!report.register_if_missing) {
      return absl::NotFoundError(absl::StrCat("unknown robot '", report.robot, "'"));
    }
    absl::StatusOr<v1::Robot> robot = Register(report.robot, v1::AGENT_KIND_ROBOT);
    // Another caller may have registered it meanwhile; that is fine.
    if (!robot.ok() && !absl::IsAlreadyExists(robot.status())) return robot.status();
    entry = FindEntry(report.robot);
    if (entry == nullptr) return absl::InternalError("robot vanished after registration");
  }

  PoseOutcome outcome;
  v1::RobotPose& stored = outcome.pose;
  stored.set_robot_id(entry->robot.id());
  stored.set_map_id(snapshot->id());
  *stored.mutable_pose() = pose;
  stored.mutable_pose()->set_yaw(NormalizeAngle(pose.yaw()));
  *stored.mutable_covariance() = report.covariance;
  *stored.mutable_stamp() = IsSet(report.stamp) ? report.stamp : NowTimestamp();
  const v1::Place* place = snapshot->PlaceAt({pose.x(), pose.y()});
  if (place != nullptr) {
    stored.set_place_id(place->id());
    outcome.place = *place;
  }

  // Copied before the robot's lock: the registry's lock is never taken
  // under a robot's.
  std::vector<PoseListener> listeners;
  {
    absl::ReaderMutexLock lock(&mutex_);
    listeners = listeners_;
  }
  {
    absl::MutexLock robot_lock(&entry->mutex);
    stored.set_sequence(entry->sequence + 1);
    storage::PoseRecord record;
    record.pose = stored;
    auto previous = entry->poses.find(snapshot->id());
    const std::string previous_place =
        previous == entry->poses.end() ? "" : previous->second.place_id();
    if (previous_place != stored.place_id()) {
      const int64_t now = TimestampToNanos(stored.stamp());
      if (!previous_place.empty()) {
        record.close_visit_at = now;
        outcome.left_place_id = previous_place;
      }
      if (!stored.place_id().empty()) {
        v1::Visit visit;
        visit.set_robot_id(stored.robot_id());
        visit.set_map_id(stored.map_id());
        visit.set_place_id(stored.place_id());
        *visit.mutable_entered() = stored.stamp();
        record.open_visit = std::move(visit);
        outcome.entered = true;
      }
    }
    RETURN_IF_ERROR(store_->RecordPose(record));
    entry->sequence = stored.sequence();
    entry->poses[snapshot->id()] = stored;
    // Still under the robot's lock, so listeners see its poses in order.
    for (const PoseListener& listener : listeners) listener(snapshot, outcome);
  }
  return outcome;
}

v1::RobotState RobotRegistry::StateOf(const Entry& entry,
                                      const std::string& only_map) const {
  v1::RobotState state;
  *state.mutable_robot() = entry.robot;
  absl::MutexLock lock(&entry.mutex);
  for (const auto& [map_id, pose] : entry.poses) {
    if (!only_map.empty() && map_id != only_map) continue;
    absl::StatusOr<SnapshotPtr> snapshot = maps_->Get(map_id);
    if (!snapshot.ok()) continue;  // the map was deleted
    v1::RobotPose* out = state.add_poses();
    *out = pose;
    const v1::Place* place = (*snapshot)->PlaceAt({pose.pose().x(), pose.pose().y()});
    out->set_place_id(place == nullptr ? "" : place->id());
  }
  return state;
}

absl::StatusOr<v1::RobotState> RobotRegistry::State(absl::string_view ref) const {
  std::shared_ptr<Entry> entry = FindEntry(ref);
  if (entry == nullptr) {
    return absl::NotFoundError(absl::StrCat("unknown robot '", ref, "'"));
  }
  return StateOf(*entry, "");
}

std::vector<v1::RobotState> RobotRegistry::List(const std::string& map_id) const {
  std::vector<std::shared_ptr<Entry>> entries;
  {
    absl::ReaderMutexLock lock(&mutex_);
    for (const auto& [name, id] : id_by_name_) entries.push_back(by_id_.at(id));
  }
  std::vector<v1::RobotState> states;
  for (const auto& entry : entries) {
    v1::RobotState state = StateOf(*entry, map_id);
    if (!map_id.empty() && state.poses().empty()) continue;
    states.push_back(std::move(state));
  }
  return states;
}

std::optional<v1::RobotPose> RobotRegistry::LastPose(
    const std::string& robot_id, const MapSnapshot& snapshot) const {
  std::shared_ptr<Entry> entry = FindEntry(robot_id);
  if (entry == nullptr) return std::nullopt;
  absl::MutexLock lock(&entry->mutex);
  auto it = entry->poses.find(snapshot.id());
  if (it == entry->poses.end()) return std::nullopt;
  v1::RobotPose pose = it->second;
  const v1::Place* place = snapshot.PlaceAt({pose.pose().x(), pose.pose().y()});
  pose.set_place_id(place == nullptr ? "" : place->id());
  return pose;
}

absl::StatusOr<std::vector<v1::Visit>> RobotRegistry::ListVisits(const std::string& robot_id,
                                                                 const std::string& map_id,
                                                                 int64_t since_nanos,
                                                                 int limit) const {
  return store_->ListVisits(robot_id, map_id, since_nanos, limit);
}

}  // namespace hyselam::core
